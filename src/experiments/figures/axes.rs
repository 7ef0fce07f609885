//! Charts and their axes: margins, logarithmic and linear tick labels, grid cells.

use std::ops::Range;

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::style::{anchored, px, stroke, text, upx, GRID, LABEL_TEXT, MINOR_GRID, TICK_TEXT};
use super::{Chart, Drawn, Root};
use crate::experiments::grid::Axis;

/// Chart layout (px).
pub(super) const MARGIN: u32 = 14;
pub(super) const X_LABEL_AREA: u32 = 70;
pub(super) const Y_LABEL_AREA: u32 = 100;
/// Tick labels asked of plotters on a linear axis.
const LINEAR_LABELS: usize = 10;

/// A chart with the shared margins and label areas on `area`, in backend pixels ([`upx`]).
pub(super) fn chart<'a, DB: DrawingBackend, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &'a Root<DB>,
    x: X,
    y: Y,
) -> Drawn<DB, Chart<'a, DB, X::CoordDescType, Y::CoordDescType>> {
    chart_with_y_labels(area, x, y, upx(Y_LABEL_AREA))
}

/// [`chart`] with a y label area of its own, `y_label_area` backend pixels wide.
pub(super) fn chart_with_y_labels<'a, DB: DrawingBackend, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &'a Root<DB>,
    x: X,
    y: Y,
    y_label_area: u32,
) -> Drawn<DB, Chart<'a, DB, X::CoordDescType, Y::CoordDescType>> {
    ChartBuilder::on(area)
        .margin(upx(MARGIN))
        .margin_right(2 * upx(MARGIN))
        .x_label_area_size(upx(X_LABEL_AREA))
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(x, y)
}

/// The shared axis style; the caller adds descriptions and formatters and draws it.
pub(super) fn mesh<'a, 'b, DB, X, Y>(
    chart: &'b mut Chart<'a, DB, X, Y>,
) -> MeshStyle<'a, 'b, X, Y, DB>
where
    DB: DrawingBackend,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    let mut mesh = chart.configure_mesh();
    mesh.label_style(text(TICK_TEXT))
        .axis_desc_style(text(LABEL_TEXT))
        .bold_line_style(stroke(GRID, 1))
        .light_line_style(stroke(MINOR_GRID, 1))
        .axis_style(stroke(BLACK, 1))
        .max_light_lines(0)
        .set_all_tick_mark_size(px(6));
    mesh
}

/// A chart on `area` over the linear ranges `x` and `y` with the shared label areas, its axes
/// described `x_desc` and `y_desc` and labelled by [`linear_labels`], drawn with its grid.
pub(super) fn linear_chart<'a, DB: DrawingBackend>(
    area: &'a Root<DB>,
    (x, y): (Range<f64>, Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> Drawn<DB, Chart<'a, DB, RangedCoordf64, RangedCoordf64>> {
    let mut chart = chart(area, x.clone(), y.clone())?;
    mesh(&mut chart)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&linear_labels(&x))
        .y_label_formatter(&linear_labels(&y))
        .draw()?;
    Ok(chart)
}

/// Writes `message` in the middle of a chart's plotting area (for a chart without data).
pub(super) fn note<DB: DrawingBackend, X: Ranged, Y: Ranged>(
    root: &Root<DB>,
    chart: &Chart<DB, X, Y>,
    message: &str,
) -> Drawn<DB> {
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let at = ((xs.start + xs.end) / 2, (ys.start + ys.end) / 2);
    root.draw(&Text::new(
        message,
        at,
        anchored(LABEL_TEXT, HPos::Center, VPos::Center).color(&RGBColor(110, 110, 110)),
    ))
}

/// The smallest and largest of the positive `values` (`None` when there are none).
pub(super) fn positive_bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold(None, |acc, v| match acc {
            Some((lo, hi)) => Some((v.min(lo), v.max(hi))),
            None => Some((v, v)),
        })
}

/// Whole decades `[10^a, 10^b]` around the positive `values`, with room for a marker: the
/// extremes stay a factor `LOG_ROOM` (a tenth of a decade) inside, so that no marker sits on
/// the axis and is half clipped.
pub(super) fn decades(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = positive_bounds(values)?;
    let lo = (lo / LOG_ROOM).log10().floor();
    let hi = (hi * LOG_ROOM).log10().ceil().max(lo + 1.0);
    Some((10f64.powf(lo), 10f64.powf(hi)))
}

/// A tenth of a decade.
const LOG_ROOM: f64 = 1.2589254117941673;

/// A logarithmic axis over whole decades.
pub(super) struct LogAxis<F> {
    /// Nudged outwards so that rounding does not cost the first decade its tick.
    pub(super) range: LogCoord<f64>,
    /// Labels to ask for: every decade up to six, every other beyond, so that none collide.
    pub(super) labels: usize,
    /// Minor grid lines per label (2, 3, … 9 between decades; none when decades are skipped).
    pub(super) minor: usize,
    /// Plain decimals when every decade is near 1, `10⁻⁵`-style otherwise.
    pub(super) label: F,
}

pub(super) fn log_axis((lo, hi): (f64, f64)) -> LogAxis<impl Fn(&f64) -> String> {
    let (a, b) = (lo.log10().round() as i32, hi.log10().round() as i32);
    let n = (b - a) as usize;
    let plain = a >= -2 && b <= 3;
    LogAxis {
        range: (lo * (1.0 - 1e-9)..hi * (1.0 + 1e-9)).log_scale().into(),
        labels: if n > 6 { n / 2 + 1 } else { n + 1 },
        minor: if n > 6 { 0 } else { 10 },
        label: move |v: &f64| {
            let e = v.log10().round() as i32;
            if plain {
                return format!("{:.*}", (-e).max(0) as usize, 10f64.powi(e));
            }
            const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
            let mut s = String::from("10");
            if e < 0 {
                s.push('⁻');
            }
            for d in e.unsigned_abs().to_string().bytes() {
                s.push(SUPERSCRIPT[(d - b'0') as usize]);
            }
            s
        },
    }
}

/// Labels for the ticks plotters puts on the linear axis `range`, all with the same number
/// of decimals (`1.0`, not `1`, beside `1.2`) and a true minus sign.
pub(super) fn linear_labels(range: &Range<f64>) -> impl Fn(&f64) -> String {
    let ticks = RangedCoordf64::from(range.clone()).key_points(LINEAR_LABELS);
    let step = match ticks.as_slice() {
        [a, b, ..] => b - a,
        _ => 1.0,
    };
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    move |v: &f64| {
        let s = format!("{v:.decimals$}");
        let zero = s
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.');
        if zero {
            s.trim_start_matches('-').to_string()
        } else {
            s.replace('-', "−")
        }
    }
}

/// The edges of the cell around `value` on a grid axis: halfway to its neighbours (for a
/// single value, a tenth of it, at least 0.05, either side).
pub(super) fn cell_edges(axis: &Axis, value: f64) -> (f64, f64) {
    let half = if axis.count > 1 {
        (axis.max - axis.min) / (axis.count - 1) as f64 / 2.0
    } else {
        (0.1 * value.abs()).max(0.05)
    };
    (value - half, value + half)
}

pub(super) fn axis_range(axis: &Axis) -> (f64, f64) {
    (cell_edges(axis, axis.min).0, cell_edges(axis, axis.max).1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decade_and_linear_labels() {
        let plain = log_axis((0.01, 100.0));
        assert_eq!((plain.labels, plain.minor), (5, 10));
        assert_eq!((plain.label)(&0.01), "0.01");
        assert_eq!((plain.label)(&100.0), "100");
        let wide = log_axis((1e-6, 1e2));
        assert_eq!((wide.labels, wide.minor), (5, 0));
        assert_eq!((wide.label)(&1e-6), "10⁻⁶");
        assert_eq!((wide.label)(&1e2), "10²");
        let label = linear_labels(&(-0.45..0.45));
        assert_eq!(label(&-0.2), "−0.2");
        assert_eq!(label(&1.0), "1.0");
        assert_eq!(label(&-0.0), "0.0");
    }

    #[test]
    fn log_axes_leave_room_for_markers_at_the_extremes() {
        // Fig. 4's PE_ap on the paper's grid: the smallest mean 0.105 %, the largest max 40.6 %.
        assert_eq!(decades([0.105, 40.64]), Some((0.01, 100.0)));
        // Values well inside their decades keep them.
        assert_eq!(decades([0.2, 50.0]), Some((0.1, 100.0)));
        assert_eq!(decades([0.0, f64::NAN]), None);
    }
}
