//! Figs. 7–8: the best method per (θ_rel, k) cell.

use plotters::prelude::*;

use super::axes::{axis_range, cell_edges, chart, linear_labels, mesh};
use super::style::{legend, stroke, Swatch, EMPTY};
use super::{Drawn, Metric, Root, SummaryFigure};

pub(super) fn draw_best<DB: DrawingBackend>(
    area: &Root<DB>,
    figure: &SummaryFigure,
    metric: Metric,
) -> Drawn<DB> {
    let (s, palette, keys) = (figure.summary, figure.palette, figure.keys);
    let mut entries: Vec<(Swatch, String)> = keys
        .iter()
        .map(|k| (Swatch::Block(palette.look(k).color.to_rgba()), k.clone()))
        .collect();
    entries.push((Swatch::Block(EMPTY.to_rgba()), "no valid condition".into()));
    let area = legend(area, &entries)?;
    let (angles, stiffness) = (&s.grid.relative_angle, &s.grid.stiffness);
    let (x0, x1) = axis_range(angles);
    let (y0, y1) = axis_range(stiffness);
    let mut chart = chart(&area, x0..x1, y0..y1)?;
    mesh(&mut chart)
        .x_desc("θ_rel (rad)")
        .y_desc("k (N/m)")
        .x_label_formatter(&linear_labels(&(x0..x1)))
        .y_label_formatter(&linear_labels(&(y0..y1)))
        .disable_mesh()
        .draw()?;
    chart.draw_series(s.by_stiffness_and_angle.iter().map(|cell| {
        let color = match metric.best(cell, keys) {
            Some(key) if cell.count > 0 => palette.look(&key).color,
            _ => EMPTY,
        };
        let (a0, a1) = cell_edges(angles, cell.relative_angle);
        let (k0, k1) = cell_edges(stiffness, cell.stiffness);
        Rectangle::new([(a0, k0), (a1, k1)], color.filled())
    }))?;
    // Thin white seams make single cells countable.
    chart.draw_series(s.by_stiffness_and_angle.iter().map(|cell| {
        let (a0, a1) = cell_edges(angles, cell.relative_angle);
        let (k0, k1) = cell_edges(stiffness, cell.stiffness);
        Rectangle::new([(a0, k0), (a1, k1)], stroke(WHITE, 1))
    }))?;
    Ok(())
}
