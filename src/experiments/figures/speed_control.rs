//! The speed-control run's figure: commanded against actual apex speed and height, and the
//! energy input of every stride. Plotting only: it reads the run's trial and schedule.

use std::path::Path;

use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::axes::{chart, linear_labels, mesh};
use super::style::{legend, marker, stroke, upx, Look, Swatch, COLORS, LINE, THIN, TRUTH};
use super::{register_dejavu, write_figure, Drawn, Fig, Root};
use crate::control::closed_loop::Trial;
use crate::error::SlipError;
use crate::experiments::speed_control::Experiment;

const CAPTION: &str = "The speed controller following its schedule against the exact damped \
    plant, apex by apex: the apex speed (top) and height (middle) reached after each stride \
    (markers; apex 0 is the start) against the commanded values (dashed steps), and the energy \
    input the controller commanded for each stride's stance (bottom: positive adds, negative \
    removes energy).";

/// What the figure draws, read from the run.
pub(super) struct SpeedControlFig {
    /// `(apex index, speed, height)` from the start apex on.
    apexes: Vec<(f64, f64, f64)>,
    /// `(apex index, commanded speed, commanded height)` for every apex after the start.
    targets: Vec<(f64, f64, f64)>,
    /// `(apex index reached by the stride, energy input)` of every stride decided.
    energy: Vec<(f64, f64)>,
    /// The model map's name.
    model: String,
}

impl SpeedControlFig {
    fn new(experiment: &Experiment, trial: &Trial) -> Self {
        let schedule = experiment.schedule();
        let start = experiment.config().start;
        let mut apexes = vec![(0.0, start.apex_speed, start.apex_height)];
        apexes.extend(trial.strides.iter().enumerate().filter_map(|(i, s)| {
            let n = s.step.next?;
            Some(((i + 1) as f64, n.speed, n.height))
        }));
        let targets = (0..schedule.strides())
            .map(|i| {
                let t = schedule.target(i);
                ((i + 1) as f64, t.speed, t.height)
            })
            .collect();
        let energy = trial
            .strides
            .iter()
            .enumerate()
            .map(|(i, s)| ((i + 1) as f64, s.command.energy_input))
            .collect();
        SpeedControlFig {
            apexes,
            targets,
            energy,
            model: experiment.config().controller.model.name().to_string(),
        }
    }

    /// Draws on `area`, the figure below its title on `root`.
    pub(super) fn draw<DB: DrawingBackend>(&self, root: &Root<DB>, area: &Root<DB>) -> Drawn<DB> {
        let look = Look {
            color: COLORS[0],
            ..TRUTH
        };
        let entries = [
            (
                Swatch::Line(look, true),
                format!("reached (plant: exact; model: {})", self.model),
            ),
            (Swatch::Line(TRUTH, false), "commanded (dashed)".to_string()),
        ];
        let area = legend(area, &entries)?;
        let (_, h) = area.dim_in_pixel();
        let (top, rest) = area.split_vertically(h / 3);
        let (middle, bottom) = rest.split_vertically(h / 3);
        let x = -0.5..self.targets.len() as f64 + 0.5;
        // The commanded value of each apex, held over the apex's width.
        let steps = |pick: fn(&(f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
            self.targets
                .iter()
                .flat_map(|t| [(t.0 - 0.5, pick(t)), (t.0 + 0.5, pick(t))])
                .collect()
        };
        let reached = |pick: fn(&(f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
            self.apexes.iter().map(|a| (a.0, pick(a))).collect()
        };
        let speed = |p: &(f64, f64, f64)| p.1;
        let height = |p: &(f64, f64, f64)| p.2;
        let panels = [
            (top, "apex speed (m/s)", reached(speed), steps(speed)),
            (middle, "apex height (m)", reached(height), steps(height)),
            (bottom, "energy input (J)", self.energy.clone(), Vec::new()),
        ];
        for (i, (area, label, values, commanded)) in panels.iter().enumerate() {
            panel(root, area, &x, label, values, commanded, look, i == 2)?;
        }
        Ok(())
    }
}

/// One panel on `area` over the apex index: `values` (line and markers, drawn on `root` in
/// its pixels) against the dashed `commanded` steps; the bottom panel labels the index axis
/// and keeps 0 in view.
#[allow(clippy::too_many_arguments)]
fn panel<DB: DrawingBackend>(
    root: &Root<DB>,
    area: &Root<DB>,
    x: &std::ops::Range<f64>,
    label: &str,
    values: &[(f64, f64)],
    commanded: &[(f64, f64)],
    look: Look,
    bottom: bool,
) -> Drawn<DB> {
    let (lo, hi) = values
        .iter()
        .chain(commanded)
        .chain(bottom.then_some(&(0.0, 0.0)))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let pad = ((hi - lo) * 0.08).max(1e-3 * hi.abs().max(1.0));
    let y = lo - pad..hi + pad;
    let mut c = chart(area, x.clone(), y.clone())?;
    let y_labels = linear_labels(&y);
    let x_labels = |v: &f64| format!("{v:.0}");
    let mut m = mesh(&mut c);
    m.y_desc(label)
        .x_label_formatter(&x_labels)
        .y_label_formatter(&y_labels);
    if bottom {
        m.x_desc("apex (after stride)");
    }
    m.draw()?;
    if !commanded.is_empty() {
        c.draw_series(std::iter::once(DashedPathElement::new(
            commanded.to_vec(),
            upx(8),
            upx(6),
            stroke(BLACK, THIN),
        )))?;
    }
    let points: Vec<(i32, i32)> = values.iter().map(|p| c.backend_coord(p)).collect();
    root.draw(&PathElement::new(points.clone(), stroke(look.color, LINE)))?;
    for at in points {
        marker(root, at, look, true)?;
    }
    Ok(())
}

/// Renders `speed_control` into `out_dir` as PNG and SVG, returning `(stem, caption)`. The
/// files appear complete or not at all; the same run gives the same bytes.
pub fn render_speed_control(
    experiment: &Experiment,
    trial: &Trial,
    out_dir: &Path,
) -> Result<(&'static str, &'static str), SlipError> {
    register_dejavu()?;
    let c = experiment.config();
    let title = format!(
        "Speed control · m = {} kg, k = {} N/m, ζ = {}: {}",
        c.body.mass,
        experiment.params().stiffness(),
        experiment.damping_ratio(),
        c.schedule
            .iter()
            .map(|s| format!("{} m/s", s.speed))
            .collect::<Vec<_>>()
            .join(" → ")
    );
    let figure = SpeedControlFig::new(experiment, trial);
    write_figure(
        out_dir,
        "speed_control",
        &title,
        &Fig::SpeedControl(&figure),
    )?;
    Ok(("speed_control", CAPTION))
}
