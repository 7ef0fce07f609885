//! Figures of the gaits and viability studies: the stable region in the `(k, α0)` plane with
//! each approximate map's prediction drawn over the exact one, the multiplier map, and the
//! state–action grid of each map's viability study.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::axes::{cell_edges, chart, mesh};
use super::style::{legend, stroke, titled, Palette, Swatch, LINE};
use super::{register_dejavu, write_figure, Draw, Drawn, Root};
use crate::error::SlipError;
use crate::experiments::gaits::{GaitRecord, GaitsConfig};
use crate::experiments::grid::Axis;
use crate::experiments::viability::{MethodViability, ViabilityResult};

/// Reference cells that hold a stable gait.
const STABLE: RGBColor = RGBColor(150, 150, 150);
/// Cells with gaits, none of them stable.
const UNSTABLE: RGBColor = RGBColor(225, 225, 225);
/// Failing state–action pairs.
const FAILS: RGBColor = RGBColor(90, 90, 90);

/// A blue–white–red colour for `t` in `[−1, 1]`.
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let mix = |a: (f64, f64, f64), u: f64| {
        let c = |x: f64| (255.0 + (x - 255.0) * u).round() as u8;
        RGBColor(c(a.0), c(a.1), c(a.2))
    };
    if t < 0.0 {
        mix((33.0, 102.0, 172.0), -t)
    } else {
        mix((178.0, 24.0, 43.0), t)
    }
}

/// A light-to-dark blue for `t` in `[0, 1]`.
fn sequential(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let c = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(c(198.0, 8.0), c(219.0, 48.0), c(239.0, 107.0))
}

/// The plot range of a grid axis: its cells' outer edges.
fn range(axis: &Axis) -> std::ops::Range<f64> {
    cell_edges(axis, axis.min).0..cell_edges(axis, axis.max).1
}

/// The stiffness axis in kN/m.
fn kilo(axis: &Axis) -> Axis {
    Axis::new(axis.min / 1000.0, axis.max / 1000.0, axis.count)
}

enum Figure<'a> {
    Region(&'a GaitsConfig, &'a [GaitRecord], &'a Palette),
    Multiplier(&'a GaitsConfig, &'a [GaitRecord]),
    Viability(&'a ViabilityResult, &'a MethodViability),
}

impl Draw for Figure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Root<DB>, title: &str) -> Drawn<DB> {
        root.fill(&WHITE)?;
        let area = titled(root, title)?;
        match *self {
            Figure::Region(c, r, p) => draw_region(&area, c, r, p),
            Figure::Multiplier(c, r) => draw_multiplier(&area, c, r),
            Figure::Viability(r, m) => draw_viability(&area, r, m),
        }
    }
}

/// Renders `stable_region` and `multiplier` into `out_dir` (PNG and SVG), returning the
/// `(stem, caption)` pairs.
pub(crate) fn render_gaits(
    config: &GaitsConfig,
    records: &[GaitRecord],
    out_dir: &Path,
) -> Result<Vec<(&'static str, &'static str)>, SlipError> {
    register_dejavu()?;
    let palette = Palette(config.methods.iter().map(|m| m.name.clone()).collect());
    let reference = &config.methods[0].name;
    write_figure(
        out_dir,
        "stable_region",
        &format!("Self-stable gaits: {reference} and each approximation"),
        &Figure::Region(config, records, &palette),
    )?;
    write_figure(
        out_dir,
        "multiplier",
        &format!("Multiplier of the stable gait: {reference}"),
        &Figure::Multiplier(config, records),
    )?;
    Ok(vec![
        (
            "stable_region",
            "Self-stable running at fixed energy: grey cells hold a stable gait of the \
             reference (first) map, each outline encloses the cells where an approximate map \
             predicts one.",
        ),
        (
            "multiplier",
            "The multiplier λ of the reference map's stable gait (blue: λ < 0, red: λ > 0); \
             light grey: gaits exist but none is stable; white: no gait.",
        ),
    ])
}

/// Renders one `viability_<method>` figure per method into `out_dir`.
pub(crate) fn render_viability(
    result: &ViabilityResult,
    out_dir: &Path,
) -> Result<Vec<(String, String)>, SlipError> {
    register_dejavu()?;
    let mut done = Vec::new();
    for m in &result.methods {
        let stem = format!("viability_{}", m.name);
        write_figure(
            out_dir,
            &stem,
            &format!("Viability: {}", m.name),
            &Figure::Viability(result, m),
        )?;
        done.push((
            stem,
            format!(
                "State–action grid of `{}`: dark grey pairs fail, light grey pairs do not fail \
                 but leave the viability kernel, coloured pairs are viable (darker: a higher \
                 measure of the state they lead to).",
                m.name
            ),
        ));
    }
    Ok(done)
}

/// The cells of `method`, stiffness-major, with their grid indices.
fn cells<'a>(
    config: &GaitsConfig,
    records: &'a [GaitRecord],
    method: &'a str,
) -> impl Iterator<Item = (usize, usize, &'a GaitRecord)> {
    let n = config.grid.angle_of_attack_deg.count;
    records
        .iter()
        .filter(move |r| r.method == method)
        .enumerate()
        .map(move |(i, r)| (i / n, i % n, r))
}

fn gaits_chart<'a, DB: DrawingBackend>(
    area: &'a Root<DB>,
    config: &GaitsConfig,
) -> Drawn<DB, super::Chart<'a, DB, RangedCoordf64, RangedCoordf64>> {
    let mut chart = chart(
        area,
        range(&kilo(&config.grid.stiffness)),
        range(&config.grid.angle_of_attack_deg),
    )?;
    mesh(&mut chart)
        .x_desc("leg stiffness k (kN/m)")
        .y_desc("angle of attack α0 (°)")
        .draw()?;
    Ok(chart)
}

/// The rectangle of cell `(i, j)` in chart coordinates.
fn cell(config: &GaitsConfig, i: usize, j: usize) -> [(f64, f64); 2] {
    let k = kilo(&config.grid.stiffness);
    let a = &config.grid.angle_of_attack_deg;
    let (x0, x1) = cell_edges(&k, k.value(i));
    let (y0, y1) = cell_edges(a, a.value(j));
    [(x0, y0), (x1, y1)]
}

fn draw_region<DB: DrawingBackend>(
    root: &Root<DB>,
    config: &GaitsConfig,
    records: &[GaitRecord],
    palette: &Palette,
) -> Drawn<DB> {
    let reference = &config.methods[0].name;
    let mut entries = vec![(
        Swatch::Block(STABLE.to_rgba()),
        format!("{reference}: stable"),
    )];
    for m in &config.methods[1..] {
        entries.push((Swatch::Line(palette.look(&m.name), false), m.name.clone()));
    }
    let area = legend(root, &entries)?;
    let mut chart = gaits_chart(&area, config)?;
    chart.draw_series(
        cells(config, records, reference)
            .filter(|(_, _, r)| r.stable().is_some())
            .map(|(i, j, _)| Rectangle::new(cell(config, i, j), STABLE.filled())),
    )?;
    let (nk, na) = (
        config.grid.stiffness.count,
        config.grid.angle_of_attack_deg.count,
    );
    for m in &config.methods[1..] {
        let mut stable = vec![vec![false; na]; nk];
        for (i, j, r) in cells(config, records, &m.name) {
            stable[i][j] = r.stable().is_some();
        }
        let inside = |i: isize, j: isize| {
            i >= 0
                && j >= 0
                && (i as usize) < nk
                && (j as usize) < na
                && stable[i as usize][j as usize]
        };
        // The outline: every edge between a stable cell and a cell that is not.
        let mut edges = Vec::new();
        for i in 0..nk as isize {
            for j in 0..na as isize {
                if !inside(i, j) {
                    continue;
                }
                let [(x0, y0), (x1, y1)] = cell(config, i as usize, j as usize);
                for (di, dj, a, b) in [
                    (-1, 0, (x0, y0), (x0, y1)),
                    (1, 0, (x1, y0), (x1, y1)),
                    (0, -1, (x0, y0), (x1, y0)),
                    (0, 1, (x0, y1), (x1, y1)),
                ] {
                    if !inside(i + di, j + dj) {
                        edges.push(vec![a, b]);
                    }
                }
            }
        }
        let look = palette.look(&m.name);
        chart.draw_series(
            edges
                .into_iter()
                .map(|e| PathElement::new(e, stroke(look.color, LINE))),
        )?;
    }
    Ok(())
}

fn draw_multiplier<DB: DrawingBackend>(
    root: &Root<DB>,
    config: &GaitsConfig,
    records: &[GaitRecord],
) -> Drawn<DB> {
    let entries: Vec<(Swatch, String)> = [-1.0, -0.5, 0.0, 0.5, 1.0]
        .iter()
        .map(|&l| (Swatch::Block(diverging(l).to_rgba()), format!("λ = {l}")))
        .chain([(Swatch::Block(UNSTABLE.to_rgba()), "unstable".to_string())])
        .collect();
    let area = legend(root, &entries)?;
    let mut chart = gaits_chart(&area, config)?;
    let reference = &config.methods[0].name;
    chart.draw_series(cells(config, records, reference).filter_map(|(i, j, r)| {
        let color = match r.stable() {
            Some(g) => diverging(g.multiplier.unwrap_or(0.0)),
            None if !r.gaits.is_empty() => UNSTABLE,
            None => return None,
        };
        Some(Rectangle::new(cell(config, i, j), color.filled()))
    }))?;
    Ok(())
}

fn draw_viability<DB: DrawingBackend>(
    root: &Root<DB>,
    result: &ViabilityResult,
    m: &MethodViability,
) -> Drawn<DB> {
    let entries = vec![
        (Swatch::Block(FAILS.to_rgba()), "fails".to_string()),
        (
            Swatch::Block(UNSTABLE.to_rgba()),
            "leaves the kernel".into(),
        ),
        (
            Swatch::Block(sequential(0.2).to_rgba()),
            "viable, low measure".into(),
        ),
        (
            Swatch::Block(sequential(1.0).to_rgba()),
            "viable, high measure".into(),
        ),
    ];
    let area = legend(root, &entries)?;
    let axes = &result.config.grid;
    let mut chart = chart(&area, range(&axes.touchdown_angle_deg), range(&axes.state))?;
    mesh(&mut chart)
        .x_desc("touchdown angle θ_td (° from the vertical)")
        .y_desc("normalised apex height s = m g y / E")
        .draw()?;
    // The measure a viable pair leads to: the mean over the states bounding its bin (vibly's
    // map_S2Q).
    let measure = &m.kernel.measure;
    let n = measure.len();
    let reached = |b: usize| {
        let bounds: Vec<f64> = [b.wrapping_sub(1), b]
            .into_iter()
            .filter(|&i| i < n)
            .map(|i| measure[i])
            .collect();
        bounds.iter().sum::<f64>() / bounds.len().max(1) as f64
    };
    let top = measure
        .iter()
        .cloned()
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut rects = Vec::new();
    for (si, row) in m.kernel.viable.iter().enumerate() {
        for (ai, &viable) in row.iter().enumerate() {
            let color = if m.failed[si][ai] {
                FAILS
            } else if viable {
                sequential(reached(m.kernel.next_bin[si][ai].unwrap_or(0)) / top)
            } else {
                UNSTABLE
            };
            let (x0, x1) = cell_edges(
                &axes.touchdown_angle_deg,
                axes.touchdown_angle_deg.value(ai),
            );
            let (y0, y1) = cell_edges(&axes.state, axes.state.value(si));
            rects.push(Rectangle::new([(x0, y0), (x1, y1)], color.filled()));
        }
    }
    chart.draw_series(rects)?;
    Ok(())
}
