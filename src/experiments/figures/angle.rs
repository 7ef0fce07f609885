//! Figs. 5–6: the mean errors against the relative touchdown angle.

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::axes::{
    axis_range, cell_edges, chart, decades, linear_chart, linear_labels, log_axis, mesh, note,
    positive_bounds,
};
use super::style::{legend, marker, px, stroke, Look, Palette, Swatch, LINE, THIN};
use super::{Chart, Drawn, Metric, Root, SummaryFigure};
use crate::experiments::stats::Summary;

/// A logarithmic error axis when the methods' positive means span more than two decades.
pub(super) fn angle_log_scale(s: &Summary, keys: &[String], metric: Metric) -> bool {
    let means = s
        .by_relative_angle
        .iter()
        .flat_map(|b| keys.iter().filter_map(|k| b.methods.get(k)))
        .filter_map(|m| metric.bin(m).map(|(mean, _)| mean));
    positive_bounds(means).is_some_and(|(lo, hi)| hi / lo > 100.0)
}

pub(super) fn method_entries(keys: &[String], palette: &Palette) -> Vec<(Swatch, String)> {
    keys.iter()
        .map(|k| (Swatch::Line(palette.look(k), true), k.clone()))
        .collect()
}

pub(super) fn draw_angle<DB: DrawingBackend>(
    root: &Root<DB>,
    area: &Root<DB>,
    figure: &SummaryFigure,
    metric: Metric,
    log: bool,
) -> Drawn<DB> {
    let (s, palette, keys) = (figure.summary, figure.palette, figure.keys);
    let area = legend(area, &method_entries(keys, palette))?;
    let angles = &s.grid.relative_angle;
    let (x0, x1) = axis_range(angles);
    let series: Vec<Series> = keys
        .iter()
        .enumerate()
        .map(|(i, key)| {
            // Spread the methods over a third of the bin spacing, centred on the bin.
            let spread = (cell_edges(angles, angles.min).1 - angles.min) * 2.0 / 3.0;
            let n = keys.len();
            let shift = if n > 1 {
                spread * (i as f64 / (n - 1) as f64 - 0.5)
            } else {
                0.0
            };
            let points = s
                .by_relative_angle
                .iter()
                .map(|b| {
                    let (mean, std) = metric.bin(b.methods.get(key)?)?;
                    Some(Mean {
                        x: b.relative_angle + shift,
                        mean,
                        std,
                    })
                })
                .collect();
            Series {
                look: palette.look(key),
                points,
            }
        })
        .collect();
    let points = || series.iter().flat_map(|s| s.points.iter().flatten());
    if log {
        let (lo, hi) = decades(points().flat_map(|p| {
            [
                p.mean,
                p.mean + p.std,
                (p.mean - p.std).max(p.mean / HALF_DECADE),
            ]
        }))
        .unwrap_or((0.1, 1.0));
        let y = log_axis((lo, hi));
        let mut chart = chart(&area, x0..x1, y.range)?;
        mesh(&mut chart)
            .x_desc("θ_rel (rad)")
            .y_desc(metric.label())
            .x_label_formatter(&linear_labels(&(x0..x1)))
            .y_labels(y.labels)
            .y_max_light_lines(y.minor)
            .y_label_formatter(&y.label)
            .draw()?;
        draw_mean_lines(root, &chart, &series, (lo, hi), true)
    } else {
        let top = points().map(|p| p.mean + p.std).fold(0.0, f64::max);
        let hi = if top > 0.0 { top * 1.05 } else { 1.0 };
        let chart = linear_chart(&area, (x0..x1, 0.0..hi), ("θ_rel (rad)", metric.label()))?;
        if points().next().is_none() {
            note(root, &chart, "no valid conditions")?;
        }
        draw_mean_lines(root, &chart, &series, (0.0, hi), false)
    }
}

/// √10: half a decade on a log axis.
const HALF_DECADE: f64 = 3.1622776601683795;

/// One method's means against θ_rel, `None` where its bin has no data.
pub(super) struct Series {
    look: Look,
    points: Vec<Option<Mean>>,
}

#[derive(Clone, Copy)]
pub(super) struct Mean {
    x: f64,
    mean: f64,
    std: f64,
}

/// Each method's line of means with its standard deviation bars, clipped to `[lo, hi]`; a
/// clipped end has no cap. Gaps (no data in a bin) break the line.
pub(super) fn draw_mean_lines<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    root: &Root<DB>,
    chart: &Chart<DB, RangedCoordf64, Y>,
    series: &[Series],
    (lo, hi): (f64, f64),
    log: bool,
) -> Drawn<DB> {
    for Series { look, points } in series {
        let bar = stroke(look.color, THIN);
        for p in points.iter().flatten() {
            // On a log axis a lower end far below the mean (or at zero) would draw a long line
            // to the floor: such a bar stops half a decade below the mean, with an arrowhead.
            let cut = log && p.mean - p.std < p.mean / HALF_DECADE;
            let low = if cut {
                p.mean / HALF_DECADE
            } else {
                p.mean - p.std
            };
            let (a, b) = (low.max(lo), (p.mean + p.std).min(hi));
            let (pa, pb) = (
                chart.backend_coord(&(p.x, a)),
                chart.backend_coord(&(p.x, b)),
            );
            root.draw(&PathElement::new(vec![pa, pb], bar))?;
            for (value, (x, y)) in [(a, pa), (b, pb)] {
                if value > lo && value < hi && !(cut && value == a) {
                    root.draw(&PathElement::new(vec![(x - px(6), y), (x + px(6), y)], bar))?;
                }
            }
            if cut && a > lo {
                let (x, y) = pa;
                let head = vec![(x - px(6), y - px(8)), (x, y), (x + px(6), y - px(8))];
                root.draw(&PathElement::new(head, bar))?;
            }
        }
        for run in points.split(Option::is_none) {
            let pixels: Vec<(i32, i32)> = run
                .iter()
                .flatten()
                .map(|p| chart.backend_coord(&(p.x, p.mean.clamp(lo, hi))))
                .collect();
            root.draw(&PathElement::new(pixels, stroke(look.color, LINE)))?;
        }
        for p in points
            .iter()
            .flatten()
            .filter(|p| (lo..=hi).contains(&p.mean))
        {
            marker(root, chart.backend_coord(&(p.x, p.mean)), *look, true)?;
        }
    }
    Ok(())
}
