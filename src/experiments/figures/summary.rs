//! Fig. 4: each method's mean, standard deviation and maximum error.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::axes::{chart_with_y_labels, decades, log_axis, mesh, note, MARGIN};
use super::style::{anchored, fpx, legend, marker, px, upx, Swatch, STATISTIC, TICK_TEXT};
use super::{Drawn, Metric, Root, SummaryFigure};
use crate::experiments::stats::Moments;

pub(super) fn draw_summary<DB: DrawingBackend>(
    root: &Root<DB>,
    area: &Root<DB>,
    figure: &SummaryFigure,
) -> Drawn<DB> {
    let (s, palette, keys) = (figure.summary, figure.palette, figure.keys);
    let area = legend(
        area,
        &[
            (Swatch::Marker(STATISTIC, false), "mean".into()),
            (
                Swatch::Block(STATISTIC.color.mix(0.4)),
                "standard deviation".into(),
            ),
            (Swatch::Marker(STATISTIC, true), "maximum".into()),
        ],
    )?;
    // Each row is labelled with the method's key and, below it, its failure count.
    let names: Vec<(String, Option<String>)> = keys
        .iter()
        .map(|k| match s.methods.get(k).map_or(0, |m| m.failures) {
            0 => (k.clone(), None),
            n => (k.clone(), Some(format!("{n} failed"))),
        })
        .collect();
    let name_style = anchored(TICK_TEXT, HPos::Right, VPos::Center);
    let note_style =
        anchored(TICK_TEXT * 0.8, HPos::Right, VPos::Center).color(&RGBColor(110, 110, 110));
    let mut name_width = 0;
    for (n, failed) in &names {
        name_width = name_width.max(area.estimate_text_size(n, &name_style)?.0);
        if let Some(f) = failed {
            name_width = name_width.max(area.estimate_text_size(f, &note_style)?.0);
        }
    }
    // Equal plotting widths: the left panel also holds the method names (a third of the
    // figure at most; longer names run off its edge).
    let (width, _) = area.dim_in_pixel();
    let label_area = (name_width + upx(16)).min(width / 3);
    let plot = (width - label_area - 6 * upx(MARGIN)) / 2;
    let (left, right) = area.split_horizontally(label_area + 3 * upx(MARGIN) + plot);
    let rows = keys.len().max(1) as f64;
    for (panel, metric, label_area) in [(left, Metric::Ap, label_area), (right, Metric::Lov, 0)] {
        let moments: Vec<Option<Moments>> = keys
            .iter()
            .map(|k| s.methods.get(k).map(|m| *metric.moments(m)))
            .collect();
        let range = decades(
            moments
                .iter()
                .flatten()
                .flat_map(|m| [m.mean, m.std, m.max].into_iter().flatten()),
        );
        let (lo, hi) = range.unwrap_or((0.1, 100.0));
        let x = log_axis((lo, hi));
        let mut chart = chart_with_y_labels(&panel, x.range, -0.6..rows - 0.4, label_area)?;
        mesh(&mut chart)
            .x_desc(metric.label())
            .x_labels(x.labels)
            .x_max_light_lines(x.minor)
            .x_label_formatter(&x.label)
            .y_labels(0)
            .disable_y_mesh()
            .draw()?;
        if range.is_none() {
            note(root, &chart, "no valid conditions")?;
        }
        for (row, (key, m)) in keys.iter().zip(&moments).enumerate() {
            let y = rows - 1.0 - row as f64;
            if label_area > 0 {
                let (x0, _) = chart.plotting_area().get_pixel_range();
                let (name, failed) = &names[row];
                let (x, y) = (x0.start - px(10), chart.backend_coord(&(lo, y)).1);
                let line = fpx(TICK_TEXT * 0.6) as i32;
                let dy = if failed.is_some() { line } else { 0 };
                root.draw(&Text::new(name.as_str(), (x, y - dy), name_style.clone()))?;
                if let Some(f) = failed {
                    root.draw(&Text::new(f.as_str(), (x, y + dy), note_style.clone()))?;
                }
            }
            let (Some(m), look) = (m, palette.look(key)) else {
                continue;
            };
            if let Some(std) = m.std.filter(|v| *v > lo) {
                let a = chart.backend_coord(&(lo, y));
                let b = chart.backend_coord(&(std.min(hi), y));
                root.draw(&Rectangle::new(
                    [(a.0, a.1 - px(14)), (b.0, b.1 + px(14))],
                    look.color.mix(0.4).filled(),
                ))?;
            }
            for (value, filled) in [(m.max, true), (m.mean, false)] {
                if let Some(v) = value.filter(|v| *v >= lo && *v <= hi) {
                    marker(root, chart.backend_coord(&(v, y)), look, filled)?;
                }
            }
        }
    }
    Ok(())
}
