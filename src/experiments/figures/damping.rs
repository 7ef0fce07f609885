//! The damped study's figure: each method's mean and maximum `PE_ap` and its failures against
//! the leg damping ratio.

use plotters::prelude::*;

use super::angle::method_entries;
use super::axes::{
    axis_range, chart, decades, linear_chart, linear_labels, log_axis, mesh, note, Y_LABEL_AREA,
};
use super::style::{legend, marker, stroke, upx, Look, Swatch, LINE, STATISTIC, THIN};
use super::{Chart, Drawn, Root, SummaryFigure};
use crate::experiments::stats::{MethodSummary, Summary};

/// `(ζ, value)` of one method in every damping bin where `value` has one.
fn points(
    s: &Summary,
    key: &str,
    value: impl Fn(&MethodSummary) -> Option<f64>,
) -> Vec<(f64, f64)> {
    s.by_damping_ratio
        .iter()
        .filter_map(|b| Some((b.damping_ratio, value(b.methods.get(key)?)?)))
        .collect()
}

/// A method's failures in a bin as a share (%) of the conditions it was evaluated on.
fn failure_share(m: &MethodSummary) -> Option<f64> {
    let evaluated = m.pe_ap.count + m.failures;
    (evaluated > 0).then(|| 100.0 * m.failures as f64 / evaluated as f64)
}

/// A line through `points` with a marker on each.
fn draw_line<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    root: &Root<DB>,
    chart: &Chart<DB, plotters::coord::types::RangedCoordf64, Y>,
    points: &[(f64, f64)],
    look: Look,
    (width, filled): (u32, bool),
) -> Drawn<DB> {
    let pixels: Vec<(i32, i32)> = points.iter().map(|p| chart.backend_coord(p)).collect();
    root.draw(&PathElement::new(pixels.clone(), stroke(look.color, width)))?;
    for p in pixels {
        marker(root, p, look, filled)?;
    }
    Ok(())
}

pub(super) fn draw_damping<DB: DrawingBackend>(
    root: &Root<DB>,
    area: &Root<DB>,
    figure: &SummaryFigure,
) -> Drawn<DB> {
    let (s, palette, keys) = (figure.summary, figure.palette, figure.keys);
    let mut entries = method_entries(keys, palette);
    entries.push((Swatch::Marker(STATISTIC, false), "mean (thick)".into()));
    entries.push((Swatch::Marker(STATISTIC, true), "maximum (thin)".into()));
    let area = legend(area, &entries)?;
    let (x0, x1) = axis_range(&s.grid.damping_ratio);
    let (width, _) = area.dim_in_pixel();
    let (left, right) = area.split_horizontally(width / 2 + upx(Y_LABEL_AREA) / 4);
    let means: Vec<Vec<(f64, f64)>> = keys
        .iter()
        .map(|k| points(s, k, |m| m.pe_ap.mean))
        .collect();
    let maxima: Vec<Vec<(f64, f64)>> = keys.iter().map(|k| points(s, k, |m| m.pe_ap.max)).collect();
    let range = decades(means.iter().chain(&maxima).flatten().map(|p| p.1));
    let y = log_axis(range.unwrap_or((0.1, 1.0)));
    let mut errors = chart(&left, x0..x1, y.range)?;
    mesh(&mut errors)
        .x_desc("damping ratio ζ")
        .y_desc("PE_ap (%)")
        .x_label_formatter(&linear_labels(&(x0..x1)))
        .y_labels(y.labels)
        .y_max_light_lines(y.minor)
        .y_label_formatter(&y.label)
        .draw()?;
    if range.is_none() {
        note(root, &errors, "no valid conditions")?;
    }
    for (key, (mean, max)) in keys.iter().zip(means.iter().zip(&maxima)) {
        let look = palette.look(key);
        draw_line(root, &errors, max, look, (THIN, true))?;
        draw_line(root, &errors, mean, look, (LINE, false))?;
    }
    let shares: Vec<Vec<(f64, f64)>> = keys.iter().map(|k| points(s, k, failure_share)).collect();
    let top = shares.iter().flatten().map(|p| p.1).fold(0.0, f64::max);
    let hi = if top > 0.0 { top * 1.1 } else { 1.0 };
    let failures = linear_chart(
        &right,
        (x0..x1, 0.0..hi),
        ("damping ratio ζ", "failures (% of evaluated)"),
    )?;
    for (key, share) in keys.iter().zip(&shares) {
        draw_line(root, &failures, share, palette.look(key), (LINE, true))?;
    }
    Ok(())
}
