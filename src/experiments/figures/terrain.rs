//! The terrain experiment's figures: success rate and apex-height error against roughness
//! per controller, and one example run over its terrain. Plotting only: everything here reads
//! a summary or a [`TerrainExample`].

use std::path::Path;

use plotters::prelude::*;

use super::axes::{chart, decades, linear_chart, linear_labels, log_axis, mesh, note};
use super::style::{legend, marker, stroke, upx, Look, Palette, Swatch, EMPTY, LINE, THIN, TRUTH};
use super::{register_dejavu, write_figure, Drawn, Fig, Root};
use crate::error::SlipError;
use crate::experiments::terrain::example::{TerrainExample, DRAWN_STRIDES};
use crate::experiments::terrain::output::PointSummary;

const SUCCESS: &str = "Share of trials that completed every stride, against the roughness \
    (the largest height change between neighbouring ground levels, in % of the leg length), \
    one line per controller; each deadbeat controller is named after its model map, and the \
    exact map (black) is the oracle.";
const ERROR: &str = "RMS of the apex-height error (height above the ground under each apex \
    reached, minus the target) over every apex of every trial, against the roughness. \
    Logarithmic axis; a point on the floor of the axis is below it.";
const EXAMPLE: &str = "The example trial: the body path (flight thin, stance thick) over the \
    ground (grey) with the leg at each touchdown, for its first strides (top); the height above \
    the ground of every apex of the trial against the target (dashed, bottom).";

/// The controllers' looks: the exact model in black, the others in the shared palette.
pub(super) struct Looks(Palette);

impl Looks {
    fn new(summary: &[PointSummary]) -> Self {
        let mut keys: Vec<String> = Vec::new();
        for p in summary {
            if !keys.contains(&p.controller) && !is_oracle(&p.controller) {
                keys.push(p.controller.clone());
            }
        }
        Looks(Palette(keys))
    }

    fn look(&self, key: &str) -> Look {
        if is_oracle(key) {
            TRUTH
        } else {
            self.0.look(key)
        }
    }
}

fn is_oracle(key: &str) -> bool {
    key == "deadbeat-exact"
}

/// What a figure over the roughness shows per controller.
#[derive(Clone, Copy)]
pub(super) enum Quantity {
    /// The share of trials that completed every stride.
    Success,
    /// The RMS apex-height error.
    Error,
}

/// A figure of the terrain experiment and what it reads.
pub(super) enum TerrainFig<'a> {
    OverRoughness(&'a [PointSummary], &'a Looks, Quantity),
    Example(&'a TerrainExample, &'a Looks),
}

impl TerrainFig<'_> {
    /// Draws on `area`, the figure below its title on `root`.
    pub(super) fn draw<DB: DrawingBackend>(&self, root: &Root<DB>, area: &Root<DB>) -> Drawn<DB> {
        match *self {
            TerrainFig::OverRoughness(s, l, q) => draw_over_roughness(root, area, s, l, q),
            TerrainFig::Example(e, l) => draw_example(root, area, e, l),
        }
    }
}

/// Renders the three figures into `out_dir` as PNG and SVG, returning `(stem, caption)` in
/// order. Each file appears complete or not at all; the same inputs give the same bytes.
pub(crate) fn render_terrain(
    summary: &[PointSummary],
    example: &TerrainExample,
    out_dir: &Path,
) -> Result<Vec<(&'static str, &'static str)>, SlipError> {
    register_dejavu()?;
    let looks = Looks::new(summary);
    let figures = [
        (
            "terrain_success",
            "Success rate against roughness",
            SUCCESS,
            TerrainFig::OverRoughness(summary, &looks, Quantity::Success),
        ),
        (
            "terrain_apex_error",
            "Apex-height error against roughness",
            ERROR,
            TerrainFig::OverRoughness(summary, &looks, Quantity::Error),
        ),
        (
            "terrain_example",
            "One run over its terrain",
            EXAMPLE,
            TerrainFig::Example(example, &looks),
        ),
    ];
    let mut done = Vec::new();
    for (stem, title, caption, figure) in figures {
        write_figure(out_dir, stem, title, &Fig::Terrain(figure))?;
        done.push((stem, caption));
    }
    Ok(done)
}

fn keys(summary: &[PointSummary]) -> Vec<&str> {
    let mut keys: Vec<&str> = Vec::new();
    for p in summary {
        if !keys.contains(&p.controller.as_str()) {
            keys.push(&p.controller);
        }
    }
    keys
}

fn entries(summary: &[PointSummary], looks: &Looks) -> Vec<(Swatch, String)> {
    keys(summary)
        .into_iter()
        .map(|k| (Swatch::Line(looks.look(k), true), k.to_string()))
        .collect()
}

/// The roughness axis (%), with half a spacing of room either side.
fn roughness_range(summary: &[PointSummary]) -> std::ops::Range<f64> {
    let (lo, hi) = summary
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(100.0 * p.roughness), b.max(100.0 * p.roughness))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let pad = if hi > lo { 0.04 * (hi - lo) } else { 1.0 };
    lo - pad..hi + pad
}

/// One line with markers per controller through `(roughness %, value)`, `value` clamped to
/// `[lo, hi]`.
fn draw_lines<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    root: &Root<DB>,
    chart: &ChartContext<DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    summary: &[PointSummary],
    looks: &Looks,
    value: impl Fn(&PointSummary) -> Option<f64>,
    (lo, hi): (f64, f64),
) -> Drawn<DB> {
    for key in keys(summary) {
        let look = looks.look(key);
        let points: Vec<(i32, i32)> = summary
            .iter()
            .filter(|p| p.controller == key)
            .filter_map(|p| {
                Some(chart.backend_coord(&(100.0 * p.roughness, value(p)?.clamp(lo, hi))))
            })
            .collect();
        root.draw(&PathElement::new(points.clone(), stroke(look.color, LINE)))?;
        for at in points {
            marker(root, at, look, true)?;
        }
    }
    Ok(())
}

fn draw_over_roughness<DB: DrawingBackend>(
    root: &Root<DB>,
    area: &Root<DB>,
    s: &[PointSummary],
    looks: &Looks,
    quantity: Quantity,
) -> Drawn<DB> {
    let area = legend(area, &entries(s, looks))?;
    let x = roughness_range(s);
    match quantity {
        Quantity::Success => {
            let mut chart = chart(&area, x.clone(), -2.0..102.0)?;
            mesh(&mut chart)
                .x_desc("roughness (% of l0)")
                .y_desc("trials completed (%)")
                .x_label_formatter(&linear_labels(&x))
                .y_label_formatter(&linear_labels(&(0.0..100.0)))
                .draw()?;
            let percent = |p: &PointSummary| Some(100.0 * p.success_rate);
            draw_lines(root, &chart, s, looks, percent, (0.0, 100.0))
        }
        Quantity::Error => {
            let mm = |p: &PointSummary| p.rms_apex_error.map(|e| 1e3 * e);
            let (lo, hi) = decades(s.iter().filter_map(mm)).unwrap_or((0.1, 1.0));
            let y = log_axis((lo, hi));
            let mut chart = chart(&area, x.clone(), y.range)?;
            mesh(&mut chart)
                .x_desc("roughness (% of l0)")
                .y_desc("RMS apex-height error (mm)")
                .x_label_formatter(&linear_labels(&x))
                .y_labels(y.labels)
                .y_max_light_lines(y.minor)
                .y_label_formatter(&y.label)
                .draw()?;
            if s.iter().all(|p| p.rms_apex_error.is_none()) {
                note(root, &chart, "no apex reached")?;
            }
            draw_lines(root, &chart, s, looks, mm, (lo, hi))
        }
    }
}

fn draw_example<DB: DrawingBackend>(
    _root: &Root<DB>,
    area: &Root<DB>,
    e: &TerrainExample,
    looks: &Looks,
) -> Drawn<DB> {
    let look = looks.look(&e.controller);
    let title = format!(
        "{} at {:.0} % roughness: {} ({} apexes)",
        e.controller,
        100.0 * e.roughness,
        e.outcome,
        e.apex_heights.len().saturating_sub(1)
    );
    let entries = [(Swatch::Line(look, false), title)];
    let area = legend(area, &entries)?;
    let (top, bottom) = area.split_vertically(area.dim_in_pixel().1 * 3 / 5);
    // Top: the path over the ground, equal scales are impossible over metres of running, so
    // the height axis is stretched; it says so in its label.
    let xs = e.ground.iter().map(|p| p.0);
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    let ys = e
        .ground
        .iter()
        .map(|p| p.1)
        .chain(e.path.iter().flatten().map(|p| p.1));
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    });
    let (y0, y1) = (y0 - 0.1, y1 + 0.1);
    let x_desc = format!("x (m), first {DRAWN_STRIDES} strides");
    let mut upper = linear_chart(&top, (x0..x1, y0..y1), (&x_desc, "y (m)"))?;
    let ground: Vec<(f64, f64)> = e.ground.clone();
    let mut fill = ground.clone();
    fill.push((x1, y0));
    fill.push((x0, y0));
    upper.draw_series(std::iter::once(Polygon::new(fill, EMPTY.filled())))?;
    upper.draw_series(std::iter::once(PathElement::new(
        ground,
        stroke(RGBColor(90, 90, 90), THIN),
    )))?;
    for leg in &e.legs {
        upper.draw_series(std::iter::once(PathElement::new(
            leg.to_vec(),
            stroke(RGBColor(120, 120, 120), THIN),
        )))?;
    }
    for (i, phase) in e.path.iter().enumerate() {
        // Phases alternate flight, stance, flight, … within each stride; stance is drawn
        // thick.
        let width = if i % 3 == 1 { LINE + 1 } else { THIN };
        upper.draw_series(std::iter::once(PathElement::new(
            phase.clone(),
            stroke(look.color, width),
        )))?;
    }
    // Bottom: every apex height against the target.
    let n = e.apex_heights.len().max(2) as f64;
    let hs = e.apex_heights.iter().copied().chain([e.target]);
    let (h0, h1) = hs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), h| {
        (a.min(h), b.max(h))
    });
    let pad = ((h1 - h0) * 0.1).max(1e-3);
    let (h0, h1) = (h0 - pad, h1 + pad);
    let mut lower = chart(&bottom, -0.5..n - 0.5, h0..h1)?;
    mesh(&mut lower)
        .x_desc("apex")
        .y_desc("apex height (m)")
        .x_label_formatter(&|v: &f64| format!("{v:.0}"))
        .y_label_formatter(&linear_labels(&(h0..h1)))
        .draw()?;
    lower.draw_series(std::iter::once(plotters::element::DashedPathElement::new(
        vec![(-0.5, e.target), (n - 0.5, e.target)],
        upx(8),
        upx(6),
        stroke(BLACK, THIN),
    )))?;
    let points: Vec<(i32, i32)> = e
        .apex_heights
        .iter()
        .enumerate()
        .map(|(i, &h)| lower.backend_coord(&(i as f64, h)))
        .collect();
    bottom.draw(&PathElement::new(points.clone(), stroke(look.color, THIN)))?;
    for at in points {
        marker(&bottom, at, look, true)?;
    }
    Ok(())
}
