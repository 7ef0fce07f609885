//! The study's figures (paper Figs. 4–8, and one stride through every map), each written as
//! PNG and SVG.
//!
//! Plotting only: everything here reads a [`Summary`] or a [`StrideExample`] and nothing else.
//! Each figure is drawn once by a function generic over the plotters backend, so the PNG and
//! the SVG always show the same thing. Text uses the DejaVu Sans font embedded in the binary,
//! so rendering needs no system font and gives the same bytes on every machine.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::register_font;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::example::{Curve, StrideExample};
use super::grid::Axis;
use super::stats::{BinStats, Cell, MethodSummary, Moments, Summary};
use crate::error::SlipError;
use crate::io::AtomicFile;

/// Image size (px): a figure at paper-column width.
const SIZE: (u32, u32) = (1000, 700);
/// The one font family, registered from the embedded DejaVu Sans.
const FAMILY: &str = "sans-serif";
/// Text sizes (plotters units; DejaVu's em is about 0.86 of this).
const TICK_TEXT: f64 = 24.0;
const LABEL_TEXT: f64 = 26.0;
const LEGEND_TEXT: f64 = 24.0;
/// Chart layout (px).
const MARGIN: u32 = 14;
const X_LABEL_AREA: u32 = 70;
const Y_LABEL_AREA: u32 = 100;
/// Marker half-size (px).
const MARKER: i32 = 7;
/// Tick labels asked of plotters on a linear axis.
const LINEAR_LABELS: usize = 10;
/// Line widths (px).
const LINE: u32 = 3;
const THIN: u32 = 2;
/// Fill of regions without data.
const EMPTY: RGBColor = RGBColor(215, 215, 215);
const GRID: RGBColor = RGBColor(200, 200, 200);
const MINOR_GRID: RGBColor = RGBColor(235, 235, 235);

type Root<DB> = DrawingArea<DB, Shift>;
type Drawn<DB, T = ()> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;
type Chart<'a, DB, X, Y> = ChartContext<'a, DB, Cartesian2d<X, Y>>;

/// Renders every figure into `out_dir` as `<stem>.png` and `<stem>.svg`, returning the
/// `(stem, caption)` pairs in order, for the report.
///
/// `example = None` skips `stride_example`. Methods without data in a bin are left out of
/// it, and a summary without valid conditions still gives every figure (with empty axes).
/// Each file appears complete or not at all; the same inputs give the same bytes.
pub fn render_all(
    summary: &Summary,
    example: Option<&StrideExample>,
    out_dir: &Path,
) -> Result<Vec<(&'static str, &'static str)>, SlipError> {
    register_dejavu()?;
    let mut keys = summary.method_order.clone();
    for curve in example.iter().flat_map(|e| &e.methods) {
        if !keys.contains(&curve.key) {
            keys.push(curve.key.clone());
        }
    }
    let palette = Palette(keys);
    let mut done = Vec::new();
    let mut render = |stem: &'static str, caption: &'static str, figure: Fig| {
        write_figure(out_dir, stem, &figure)?;
        done.push((stem, caption));
        Ok::<_, SlipError>(())
    };
    render("fig4_summary", FIG4, Fig::Summary(summary, &palette))?;
    for metric in [Metric::Ap, Metric::Lov] {
        let log = angle_log_scale(summary, metric);
        let figure = Fig::Angle(summary, &palette, metric, log);
        render(metric.angle_stem(), metric.angle_caption(log), figure)?;
    }
    for metric in [Metric::Ap, Metric::Lov] {
        let figure = Fig::Best(summary, &palette, metric);
        render(metric.best_stem(), metric.best_caption(), figure)?;
    }
    if let Some(example) = example {
        render("stride_example", STRIDE, Fig::Stride(example, &palette))?;
    }
    Ok(done)
}

const FIG4: &str = "Errors of each method over all valid conditions: mean (empty marker), \
    standard deviation (coloured bar, drawn from the axis floor) and maximum (filled marker) of \
    the apex position error PE_ap (left) and the liftoff velocity error PE_lov (right). The error \
    axis is logarithmic so that means and maxima orders of magnitude apart are both readable.";
const STRIDE: &str = "One stride from the example's non-symmetric touchdown: the flight from \
    the apex (x = 0) to touchdown, the body path in stance (solid; maps that predict only the \
    liftoff state have none), the leg at touchdown (grey) and at each map's liftoff (thin), the \
    flight to the next apex (dashed) and the next apex (marker; the true one ringed), for the \
    exact stance (black) and each method. Equal scales on both axes; when the predicted apexes \
    are too close to the true one to tell apart, an inset magnifies them (with a scale bar).";

/// Which error a figure shows.
#[derive(Clone, Copy)]
enum Metric {
    Ap,
    Lov,
}

impl Metric {
    fn label(self) -> &'static str {
        match self {
            Metric::Ap => "PE_ap (%)",
            Metric::Lov => "PE_lov (%)",
        }
    }

    fn moments(self, m: &MethodSummary) -> &Moments {
        match self {
            Metric::Ap => &m.pe_ap,
            Metric::Lov => &m.pe_lov,
        }
    }

    /// Mean and standard deviation in a bin.
    fn bin(self, s: &BinStats) -> Option<(f64, f64)> {
        let (mean, std) = match self {
            Metric::Ap => (s.pe_ap_mean, s.pe_ap_std),
            Metric::Lov => (s.pe_lov_mean, s.pe_lov_std),
        };
        mean.map(|m| (m, std.unwrap_or(0.0)))
    }

    fn best(self, cell: &Cell) -> Option<&str> {
        match self {
            Metric::Ap => cell.best_pe_ap.as_deref(),
            Metric::Lov => cell.best_pe_lov.as_deref(),
        }
    }

    fn angle_stem(self) -> &'static str {
        match self {
            Metric::Ap => "fig5_pe_ap_vs_angle",
            Metric::Lov => "fig6_pe_lov_vs_angle",
        }
    }

    fn angle_caption(self, log: bool) -> &'static str {
        macro_rules! caption {
            ($error:literal, linear) => {
                caption!($error, "Linear error axis; a bar without a lower cap is cut at zero.")
            };
            ($error:literal, log) => {
                caption!(
                    $error,
                    "The means span more than two decades, so the error axis is logarithmic; \
                     a bar without a lower cap reaches below the axis."
                )
            };
            ($error:literal, $axis:literal) => {
                concat!(
                    "Mean ",
                    $error,
                    " against the relative touchdown angle θ_rel, one line per method, with \
                     bars of ± one standard deviation (each method shifted slightly in θ_rel so \
                     that the bars do not overlap). ",
                    $axis
                )
            };
        }
        match (self, log) {
            (Metric::Ap, false) => caption!("apex position error PE_ap", linear),
            (Metric::Ap, true) => caption!("apex position error PE_ap", log),
            (Metric::Lov, false) => caption!("liftoff velocity error PE_lov", linear),
            (Metric::Lov, true) => caption!("liftoff velocity error PE_lov", log),
        }
    }

    fn best_stem(self) -> &'static str {
        match self {
            Metric::Ap => "fig7_best_pe_ap",
            Metric::Lov => "fig8_best_pe_lov",
        }
    }

    fn best_caption(self) -> &'static str {
        macro_rules! caption {
            ($error:literal) => {
                concat!(
                    "The method with the lowest mean ",
                    $error,
                    " in each cell of the (relative touchdown angle θ_rel, stiffness k) plane, \
                     over all apex heights and speeds of the cell; grey cells have no valid \
                     condition."
                )
            };
        }
        match self {
            Metric::Ap => caption!("apex position error PE_ap"),
            Metric::Lov => caption!("liftoff velocity error PE_lov"),
        }
    }
}

/// A figure and what it reads.
enum Fig<'a> {
    Summary(&'a Summary, &'a Palette),
    Angle(&'a Summary, &'a Palette, Metric, bool),
    Best(&'a Summary, &'a Palette, Metric),
    Stride(&'a StrideExample, &'a Palette),
}

impl Fig<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Root<DB>) -> Drawn<DB> {
        root.fill(&WHITE)?;
        match *self {
            Fig::Summary(s, p) => draw_summary(root, s, p),
            Fig::Angle(s, p, metric, log) => draw_angle(root, s, p, metric, log),
            Fig::Best(s, p, metric) => draw_best(root, s, p, metric),
            Fig::Stride(e, p) => draw_stride(root, e, p),
        }
    }
}

fn register_dejavu() -> Result<(), SlipError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_ok());
    if ok {
        Ok(())
    } else {
        Err(SlipError::file(
            "dejavu::sans::regular",
            "the embedded font could not be parsed",
        ))
    }
}

fn io_error(path: &Path, message: impl std::fmt::Display) -> SlipError {
    SlipError::file(path.display(), message)
}

/// Writes `<stem>.svg` and `<stem>.png`, each under a temporary name renamed when complete.
fn write_figure(out_dir: &Path, stem: &str, fig: &Fig) -> Result<(), SlipError> {
    let svg_path = out_dir.join(format!("{stem}.svg"));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present())
            .map_err(|e| io_error(&svg_path, e))?;
    }
    let mut file = AtomicFile::create(&svg_path)?;
    file.write_all(svg.as_bytes())
        .map_err(|e| io_error(&svg_path, e))?;
    file.commit()?;

    let png_path = out_dir.join(format!("{stem}.png"));
    // The encoder picks the format from the extension, so the temporary name ends in `.png`.
    let partial: PathBuf = out_dir.join(format!(".{stem}.partial-{}.png", std::process::id()));
    let drawn = {
        let root = BitMapBackend::new(&partial, SIZE).into_drawing_area();
        fig.draw(&root).and_then(|()| root.present())
    };
    match drawn {
        Ok(()) => std::fs::rename(&partial, &png_path).map_err(|e| io_error(&png_path, e)),
        Err(e) => {
            // The backend saves what it has when dropped; that file is incomplete.
            let _ = std::fs::remove_file(&partial);
            Err(io_error(&png_path, e))
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Shared styling

fn text(size: f64) -> TextStyle<'static> {
    (FAMILY, size).into_font().color(&BLACK)
}

fn anchored(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    text(size).pos(Pos::new(h, v))
}

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    Circle,
    Square,
    Triangle,
    Diamond,
    Down,
}

/// Colour and marker of one map, the same in every figure.
#[derive(Clone, Copy)]
struct Look {
    color: RGBColor,
    shape: Shape,
}

const TRUTH: Look = Look {
    color: BLACK,
    shape: Shape::Circle,
};

/// Okabe & Ito's colour-blind-safe palette (without its yellow, too light on white).
const COLORS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];
const SHAPES: [Shape; 5] = [
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
    Shape::Down,
    Shape::Circle,
];

/// Method keys in the study's order; a method's look follows from its position.
struct Palette(Vec<String>);

impl Palette {
    fn look(&self, key: &str) -> Look {
        let i = self.0.iter().position(|k| k == key).unwrap_or(self.0.len());
        Look {
            color: COLORS[i % COLORS.len()],
            shape: SHAPES[i % SHAPES.len()],
        }
    }
}

fn stroke(color: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: width,
    }
}

/// A marker centred at the pixel `at`: filled, or white inside a coloured outline.
fn marker<DB: DrawingBackend>(
    root: &Root<DB>,
    at: (i32, i32),
    look: Look,
    filled: bool,
) -> Drawn<DB> {
    let inside = if filled {
        look.color.filled()
    } else {
        WHITE.filled()
    };
    let edge = stroke(look.color, THIN);
    if look.shape == Shape::Circle {
        root.draw(&Circle::new(at, MARKER, inside))?;
        return root.draw(&Circle::new(at, MARKER, edge));
    }
    let (x, y, r) = (at.0, at.1, MARKER);
    let mut corners = match look.shape {
        Shape::Square => vec![
            (x - r, y - r),
            (x + r, y - r),
            (x + r, y + r),
            (x - r, y + r),
        ],
        Shape::Triangle => vec![(x, y - r - 1), (x + r + 1, y + r), (x - r - 1, y + r)],
        Shape::Down => vec![(x, y + r + 1), (x + r + 1, y - r), (x - r - 1, y - r)],
        _ => vec![
            (x, y - r - 2),
            (x + r + 1, y),
            (x, y + r + 2),
            (x - r - 1, y),
        ],
    };
    root.draw(&Polygon::new(corners.clone(), inside))?;
    corners.push(corners[0]);
    root.draw(&PathElement::new(corners, edge))
}

/// A sample of a line style in a legend.
enum Swatch {
    /// A line, with the map's marker on it or not.
    Line(Look, bool),
    /// A marker alone, filled or hollow.
    Marker(Look, bool),
    /// A filled block.
    Block(RGBAColor),
}

const SWATCH: i32 = 44;
const LEGEND_ROW: i32 = 36;
const LEGEND_GAP: i32 = 30;

/// Draws `entries` in centred rows across the top of `root` and returns the area below, so
/// that no legend ever covers data.
fn legend<DB: DrawingBackend>(
    root: &Root<DB>,
    entries: &[(Swatch, String)],
) -> Drawn<DB, Root<DB>> {
    if entries.is_empty() {
        return Ok(root.clone());
    }
    let style = anchored(LEGEND_TEXT, HPos::Left, VPos::Center);
    let (width, _) = root.dim_in_pixel();
    let available = width as i32 - 2 * MARGIN as i32;
    let mut rows: Vec<Vec<(usize, i32)>> = vec![Vec::new()];
    let mut used = 0;
    for (i, (_, label)) in entries.iter().enumerate() {
        let w = SWATCH + 8 + root.estimate_text_size(label, &style)?.0 as i32;
        if used > 0 && used + LEGEND_GAP + w > available {
            rows.push(Vec::new());
            used = 0;
        }
        used += if used == 0 { w } else { LEGEND_GAP + w };
        rows.last_mut().expect("one row at least").push((i, w));
    }
    let height = rows.len() as i32 * LEGEND_ROW + 12;
    for (r, row) in rows.iter().enumerate() {
        let widths: i32 = row.iter().map(|(_, w)| w).sum();
        let total = widths + LEGEND_GAP * (row.len() as i32 - 1);
        let mut x = (width as i32 - total) / 2;
        let y = 10 + r as i32 * LEGEND_ROW + LEGEND_ROW / 2;
        for &(i, w) in row {
            let (swatch, label) = &entries[i];
            let mid = (x + SWATCH / 2, y);
            match *swatch {
                Swatch::Line(look, with_marker) => {
                    let line = vec![(x, y), (x + SWATCH, y)];
                    root.draw(&PathElement::new(line, stroke(look.color, LINE)))?;
                    if with_marker {
                        marker(root, mid, look, true)?;
                    }
                }
                Swatch::Marker(look, filled) => marker(root, mid, look, filled)?,
                Swatch::Block(color) => root.draw(&Rectangle::new(
                    [(x + 4, y - 11), (x + SWATCH - 4, y + 11)],
                    color.filled(),
                ))?,
            }
            root.draw(&Text::new(
                label.as_str(),
                (x + SWATCH + 8, y),
                style.clone(),
            ))?;
            x += w + LEGEND_GAP;
        }
    }
    Ok(root.split_vertically(height).1)
}

/// A chart with the shared margins and label areas on `area`.
fn chart<'a, DB: DrawingBackend, X: AsRangedCoord, Y: AsRangedCoord>(
    area: &'a Root<DB>,
    x: X,
    y: Y,
    y_label_area: u32,
) -> Drawn<DB, Chart<'a, DB, X::CoordDescType, Y::CoordDescType>> {
    ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_right(2 * MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(x, y)
}

/// The shared axis style; the caller adds descriptions and formatters and draws it.
fn mesh<'a, 'b, DB, X, Y>(chart: &'b mut Chart<'a, DB, X, Y>) -> MeshStyle<'a, 'b, X, Y, DB>
where
    DB: DrawingBackend,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    let mut mesh = chart.configure_mesh();
    mesh.label_style(text(TICK_TEXT))
        .axis_desc_style(text(LABEL_TEXT))
        .bold_line_style(GRID)
        .light_line_style(MINOR_GRID)
        .axis_style(stroke(BLACK, 1))
        .max_light_lines(0)
        .set_all_tick_mark_size(6);
    mesh
}

/// Writes `message` in the middle of a chart's plotting area (for a chart without data).
fn note<DB: DrawingBackend, X: Ranged, Y: Ranged>(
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
fn positive_bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold(None, |acc, v| match acc {
            Some((lo, hi)) => Some((v.min(lo), v.max(hi))),
            None => Some((v, v)),
        })
}

/// Whole decades `[10^a, 10^b]` around the positive `values`.
fn decades(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = positive_bounds(values)?;
    let lo = lo.log10().floor();
    let hi = hi.log10().ceil().max(lo + 1.0);
    Some((10f64.powf(lo), 10f64.powf(hi)))
}

/// A logarithmic axis over whole decades.
struct LogAxis<F> {
    /// Nudged outwards so that rounding does not cost the first decade its tick.
    range: LogCoord<f64>,
    /// Labels to ask for: every decade up to six, every other beyond, so that none collide.
    labels: usize,
    /// Minor grid lines per label (2, 3, … 9 between decades; none when decades are skipped).
    minor: usize,
    /// Plain decimals when every decade is near 1, `10⁻⁵`-style otherwise.
    label: F,
}

fn log_axis((lo, hi): (f64, f64)) -> LogAxis<impl Fn(&f64) -> String> {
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
fn linear_labels(range: &std::ops::Range<f64>) -> impl Fn(&f64) -> String {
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
fn cell_edges(axis: &Axis, value: f64) -> (f64, f64) {
    let half = if axis.count > 1 {
        (axis.max - axis.min) / (axis.count - 1) as f64 / 2.0
    } else {
        (0.1 * value.abs()).max(0.05)
    };
    (value - half, value + half)
}

fn axis_range(axis: &Axis) -> (f64, f64) {
    (cell_edges(axis, axis.min).0, cell_edges(axis, axis.max).1)
}

// ---------------------------------------------------------------------------------------------
// Fig. 4

fn draw_summary<DB: DrawingBackend>(root: &Root<DB>, s: &Summary, palette: &Palette) -> Drawn<DB> {
    let grey = Look {
        color: RGBColor(90, 90, 90),
        shape: Shape::Circle,
    };
    let area = legend(
        root,
        &[
            (Swatch::Marker(grey, false), "mean".into()),
            (
                Swatch::Block(grey.color.mix(0.4)),
                "standard deviation".into(),
            ),
            (Swatch::Marker(grey, true), "maximum".into()),
        ],
    )?;
    // Each row is labelled with the method's key and, below it, its failure count.
    let names: Vec<(String, Option<String>)> = s
        .method_order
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
    let label_area = (name_width + 16).min(width / 3);
    let plot = (width - label_area - 6 * MARGIN) / 2;
    let (left, right) = area.split_horizontally(label_area + 3 * MARGIN + plot);
    let rows = s.method_order.len().max(1) as f64;
    for (panel, metric, label_area) in [(left, Metric::Ap, label_area), (right, Metric::Lov, 0)] {
        let moments: Vec<Option<Moments>> = s
            .method_order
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
        let mut chart = chart(&panel, x.range, -0.6..rows - 0.4, label_area)?;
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
        for (row, (key, m)) in s.method_order.iter().zip(&moments).enumerate() {
            let y = rows - 1.0 - row as f64;
            if label_area > 0 {
                let (x0, _) = chart.plotting_area().get_pixel_range();
                let (name, failed) = &names[row];
                let (x, y) = (x0.start - 10, chart.backend_coord(&(lo, y)).1);
                let line = (TICK_TEXT * 0.6) as i32;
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
                    [(a.0, a.1 - 14), (b.0, b.1 + 14)],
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

// ---------------------------------------------------------------------------------------------
// Figs. 5–6

/// A logarithmic error axis when the methods' positive means span more than two decades.
fn angle_log_scale(s: &Summary, metric: Metric) -> bool {
    let means = s
        .by_relative_angle
        .iter()
        .flat_map(|b| b.methods.values())
        .filter_map(|m| metric.bin(m).map(|(mean, _)| mean));
    positive_bounds(means).is_some_and(|(lo, hi)| hi / lo > 100.0)
}

fn method_entries(s: &Summary, palette: &Palette) -> Vec<(Swatch, String)> {
    s.method_order
        .iter()
        .map(|k| (Swatch::Line(palette.look(k), true), k.clone()))
        .collect()
}

fn draw_angle<DB: DrawingBackend>(
    root: &Root<DB>,
    s: &Summary,
    palette: &Palette,
    metric: Metric,
    log: bool,
) -> Drawn<DB> {
    let area = legend(root, &method_entries(s, palette))?;
    let angles = &s.grid.relative_angle;
    let (x0, x1) = axis_range(angles);
    let series: Vec<Series> = s
        .method_order
        .iter()
        .enumerate()
        .map(|(i, key)| {
            // Spread the methods over a third of the bin spacing, centred on the bin.
            let spread = (cell_edges(angles, angles.min).1 - angles.min) * 2.0 / 3.0;
            let n = s.method_order.len();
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
        let (lo, hi) =
            decades(points().flat_map(|p| [p.mean, p.mean + p.std])).unwrap_or((0.1, 1.0));
        let y = log_axis((lo, hi));
        let mut chart = chart(&area, x0..x1, y.range, Y_LABEL_AREA)?;
        mesh(&mut chart)
            .x_desc("θ_rel (rad)")
            .y_desc(metric.label())
            .x_label_formatter(&linear_labels(&(x0..x1)))
            .y_labels(y.labels)
            .y_max_light_lines(y.minor)
            .y_label_formatter(&y.label)
            .draw()?;
        draw_mean_lines(root, &chart, &series, (lo, hi))
    } else {
        let top = points().map(|p| p.mean + p.std).fold(0.0, f64::max);
        let hi = if top > 0.0 { top * 1.05 } else { 1.0 };
        let mut chart = chart(&area, x0..x1, 0.0..hi, Y_LABEL_AREA)?;
        mesh(&mut chart)
            .x_desc("θ_rel (rad)")
            .y_desc(metric.label())
            .x_label_formatter(&linear_labels(&(x0..x1)))
            .y_label_formatter(&linear_labels(&(0.0..hi)))
            .draw()?;
        if points().next().is_none() {
            note(root, &chart, "no valid conditions")?;
        }
        draw_mean_lines(root, &chart, &series, (0.0, hi))
    }
}

/// One method's means against θ_rel, `None` where its bin has no data.
struct Series {
    look: Look,
    points: Vec<Option<Mean>>,
}

#[derive(Clone, Copy)]
struct Mean {
    x: f64,
    mean: f64,
    std: f64,
}

/// Each method's line of means with its standard deviation bars, clipped to `[lo, hi]`; a
/// clipped end has no cap. Gaps (no data in a bin) break the line.
fn draw_mean_lines<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    root: &Root<DB>,
    chart: &Chart<DB, RangedCoordf64, Y>,
    series: &[Series],
    (lo, hi): (f64, f64),
) -> Drawn<DB> {
    for Series { look, points } in series {
        let bar = stroke(look.color, THIN);
        for p in points.iter().flatten() {
            let (a, b) = ((p.mean - p.std).max(lo), (p.mean + p.std).min(hi));
            let (pa, pb) = (
                chart.backend_coord(&(p.x, a)),
                chart.backend_coord(&(p.x, b)),
            );
            root.draw(&PathElement::new(vec![pa, pb], bar))?;
            for (value, (x, y)) in [(a, pa), (b, pb)] {
                if value > lo && value < hi {
                    root.draw(&PathElement::new(vec![(x - 6, y), (x + 6, y)], bar))?;
                }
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

// ---------------------------------------------------------------------------------------------
// Figs. 7–8

fn draw_best<DB: DrawingBackend>(
    root: &Root<DB>,
    s: &Summary,
    palette: &Palette,
    metric: Metric,
) -> Drawn<DB> {
    let mut entries: Vec<(Swatch, String)> = s
        .method_order
        .iter()
        .map(|k| (Swatch::Block(palette.look(k).color.to_rgba()), k.clone()))
        .collect();
    entries.push((Swatch::Block(EMPTY.to_rgba()), "no valid condition".into()));
    let area = legend(root, &entries)?;
    let (angles, stiffness) = (&s.grid.relative_angle, &s.grid.stiffness);
    let (x0, x1) = axis_range(angles);
    let (y0, y1) = axis_range(stiffness);
    let mut chart = chart(&area, x0..x1, y0..y1, Y_LABEL_AREA)?;
    mesh(&mut chart)
        .x_desc("θ_rel (rad)")
        .y_desc("k (N/m)")
        .x_label_formatter(&linear_labels(&(x0..x1)))
        .y_label_formatter(&linear_labels(&(y0..y1)))
        .disable_mesh()
        .draw()?;
    chart.draw_series(s.by_stiffness_and_angle.iter().map(|cell| {
        let color = match metric.best(cell) {
            Some(key) if cell.count > 0 => palette.look(key).color,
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

// ---------------------------------------------------------------------------------------------
// Stride example

fn draw_stride<DB: DrawingBackend>(
    root: &Root<DB>,
    e: &StrideExample,
    palette: &Palette,
) -> Drawn<DB> {
    let mut entries = vec![(Swatch::Line(TRUTH, false), "exact (truth)".to_string())];
    entries.extend(
        e.methods
            .iter()
            .map(|c| (Swatch::Line(palette.look(&c.key), true), c.key.clone())),
    );
    let area = legend(root, &entries)?;
    // Every point drawn, the legs sampled along their length: for the ranges and for placing
    // the inset where it covers nothing.
    let toe = (e.toe_x, 0.0);
    let leg = |(x, y): (f64, f64)| {
        (0..=20).map(move |i| {
            let s = i as f64 / 20.0;
            (toe.0 + s * (x - toe.0), s * y)
        })
    };
    let mut points: Vec<(f64, f64)> = e.approach.iter().copied().chain(leg(e.touchdown)).collect();
    for c in curves(e) {
        points.extend(c.stance.iter().chain(&c.flight).chain(&c.next_apex));
        points.extend(c.liftoff.into_iter().flat_map(leg));
    }
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for &(x, y) in points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
    {
        (x0, x1, y1) = (x0.min(x), x1.max(x), y1.max(y));
    }
    // Equal scales: stretch whichever range is short of the plotting area's aspect ratio.
    let (w, h) = area.dim_in_pixel();
    // (A legend of very many methods may leave no room; the figure is then merely empty.)
    let px = w.saturating_sub(3 * MARGIN + Y_LABEL_AREA).max(1) as f64;
    let py = h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1) as f64;
    let pad = 0.05 * (x1 - x0).max(y1).max(e.leg_length);
    let (mut x0, mut x1, y0, mut y1) = (x0 - pad, x1 + pad, -0.6 * pad, y1 + pad);
    let scale = ((x1 - x0) / px).max((y1 - y0) / py);
    let grow = (scale * px - (x1 - x0)) / 2.0;
    (x0, x1, y1) = (x0 - grow, x1 + grow, y0 + scale * py);
    let mut chart = chart(&area, x0..x1, y0..y1, Y_LABEL_AREA)?;
    mesh(&mut chart)
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&linear_labels(&(x0..x1)))
        .y_label_formatter(&linear_labels(&(y0..y1)))
        .draw()?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let main = View {
        window: (x0, y0, x1, y1),
        pixels: (xs.start, ys.start, xs.end, ys.end),
    };
    // The ground, hatched below.
    let ((gx0, gy), (gx1, _)) = (main.pixel((x0, 0.0)), main.pixel((x1, 0.0)));
    root.draw(&PathElement::new(
        vec![(gx0, gy), (gx1, gy)],
        stroke(BLACK, THIN),
    ))?;
    let depth = (ys.end - gy).min(12);
    for x in (gx0..gx1 - depth).step_by(14) {
        root.draw(&PathElement::new(
            vec![(x + depth, gy), (x, gy + depth)],
            stroke(RGBColor(120, 120, 120), 1),
        ))?;
    }
    draw_paths(root, &main, e, palette)?;
    match zoom(e, &main, &points) {
        Some(zoom) => draw_zoom(root, &main, &zoom, e, palette),
        None => Ok(()),
    }
}

/// The truth's curve, then each method's.
fn curves(e: &StrideExample) -> impl Iterator<Item = &Curve> {
    std::iter::once(&e.truth).chain(&e.methods)
}

/// A window `(x0, y0, x1, y1)` of the x–y plane (m) shown at equal scales in the pixel
/// rectangle `(left, top, right, bottom)`.
struct View {
    window: (f64, f64, f64, f64),
    pixels: (i32, i32, i32, i32),
}

impl View {
    fn exact(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (x0, y0, x1, y1) = self.window;
        let (l, t, r, b) = self.pixels;
        (
            l as f64 + (x - x0) / (x1 - x0) * (r - l) as f64,
            b as f64 - (y - y0) / (y1 - y0) * (b - t) as f64,
        )
    }

    fn pixel(&self, p: (f64, f64)) -> (i32, i32) {
        let (x, y) = self.exact(p);
        (x.round() as i32, y.round() as i32)
    }

    fn contains(&self, p: (f64, f64)) -> bool {
        let (x0, y0, x1, y1) = self.window;
        (x0..=x1).contains(&p.0) && (y0..=y1).contains(&p.1)
    }

    /// `path` cut to the window (Liang–Barsky on each segment), as pixel polylines.
    fn clip(&self, path: &[(f64, f64)]) -> Vec<Vec<(i32, i32)>> {
        let (l, t, r, b) = self.pixels;
        let (l, t, r, b) = (l as f64, t as f64, r as f64, b as f64);
        let mut runs: Vec<Vec<(i32, i32)>> = Vec::new();
        let mut open = false;
        for pair in path.windows(2) {
            let (p, q) = (self.exact(pair[0]), self.exact(pair[1]));
            let (dx, dy) = (q.0 - p.0, q.1 - p.1);
            let (mut t0, mut t1) = (0.0f64, 1.0f64);
            let visible = [(-dx, p.0 - l), (dx, r - p.0), (-dy, p.1 - t), (dy, b - p.1)]
                .into_iter()
                .all(|(den, num)| {
                    if den == 0.0 {
                        return num >= 0.0;
                    }
                    let at = num / den;
                    if den < 0.0 {
                        t0 = t0.max(at);
                    } else {
                        t1 = t1.min(at);
                    }
                    t0 <= t1
                });
            if !visible {
                open = false;
                continue;
            }
            let at = |s: f64| ((p.0 + s * dx).round() as i32, (p.1 + s * dy).round() as i32);
            if !open || t0 > 0.0 {
                runs.push(vec![at(t0)]);
            }
            runs.last_mut().expect("just pushed").push(at(t1));
            open = t1 >= 1.0;
        }
        runs
    }

    fn line<DB: DrawingBackend>(
        &self,
        root: &Root<DB>,
        path: &[(f64, f64)],
        style: ShapeStyle,
        dashed: bool,
    ) -> Drawn<DB> {
        for run in self.clip(path) {
            if dashed {
                root.draw(&DashedPathElement::new(run, 10, 7, style))?;
            } else {
                root.draw(&PathElement::new(run, style))?;
            }
        }
        Ok(())
    }
}

/// The stride of every map in `view`: the approach, the legs, the stances, the flights and
/// the apexes (a marker only when its centre is in the window).
fn draw_paths<DB: DrawingBackend>(
    root: &Root<DB>,
    view: &View,
    e: &StrideExample,
    palette: &Palette,
) -> Drawn<DB> {
    let toe = (e.toe_x, 0.0);
    view.line(root, &e.approach, stroke(BLACK, THIN), false)?;
    view.line(
        root,
        &[toe, e.touchdown],
        stroke(RGBColor(140, 140, 140), LINE),
        false,
    )?;
    // The truth first and thickest, so that every prediction stays visible on top of it.
    for c in curves(e) {
        let (look, width) = if std::ptr::eq(c, &e.truth) {
            (TRUTH, LINE + 2)
        } else {
            (palette.look(&c.key), LINE)
        };
        view.line(root, &c.stance, stroke(look.color, width), false)?;
        if let Some(lo) = c.liftoff {
            view.line(root, &[toe, lo], stroke(look.color, THIN), false)?;
        }
        view.line(root, &c.flight, stroke(look.color, width), true)?;
    }
    let apex = (0.0, e.approach.first().map_or(0.0, |p| p.1));
    for (p, look, filled) in [(apex, TRUTH, false), (toe, TRUTH, true)] {
        if view.contains(p) {
            marker(root, view.pixel(p), look, filled)?;
        }
    }
    for c in &e.methods {
        if let Some(p) = c.next_apex.filter(|p| view.contains(*p)) {
            marker(root, view.pixel(p), palette.look(&c.key), true)?;
        }
    }
    // The true apex as a ring around the predictions, which may sit right on it.
    if let Some(p) = e.truth.next_apex.filter(|p| view.contains(*p)) {
        root.draw(&Circle::new(view.pixel(p), MARKER + 5, stroke(BLACK, THIN)))?;
    }
    Ok(())
}

/// Inset size (px).
const INSET: (i32, i32) = (300, 210);
/// Predictions farther than this (px) from the true apex are told apart without an inset.
const INSET_WHEN_CLOSER: f64 = 60.0;

/// A magnified view of the true next apex and the predictions too close to it to tell apart
/// in `main` (`None` when there are none), placed in the corner above the ground that covers
/// the fewest points of the stride and not the region it magnifies.
fn zoom(e: &StrideExample, main: &View, points: &[(f64, f64)]) -> Option<View> {
    let truth = e.truth.next_apex?;
    let t = main.exact(truth);
    let predicted: Vec<(f64, f64)> = e
        .methods
        .iter()
        .filter_map(|c| c.next_apex)
        .filter(|&p| {
            let q = main.exact(p);
            (q.0 - t.0).hypot(q.1 - t.1) < INSET_WHEN_CLOSER
        })
        .collect();
    if predicted.is_empty() {
        return None;
    }
    let (mut x0, mut y0, mut x1, mut y1) = (truth.0, truth.1, truth.0, truth.1);
    for &(x, y) in &predicted {
        (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
    }
    // A margin around the apexes, at least a few centimetres of the leg's scale.
    let least = 0.03 * e.leg_length;
    let hx = (0.7 * (x1 - x0)).max(least);
    let hy = (0.7 * (y1 - y0)).max(least);
    let scale = (2.0 * hx / INSET.0 as f64).max(2.0 * hy / INSET.1 as f64);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (scale * INSET.0 as f64 / 2.0, scale * INSET.1 as f64 / 2.0);
    let window = (cx - hx, cy - hy, cx + hx, cy + hy);
    // Above the ground, which stays in sight.
    let (l, t, r, b) = main.pixels;
    let b = b.min(main.pixel((0.0, 0.0)).1);
    let (w, h, gap) = (INSET.0, INSET.1, 14);
    let marked = {
        let (a, b) = (
            main.pixel((window.0, window.1)),
            main.pixel((window.2, window.3)),
        );
        (a.0, b.1, b.0, a.1)
    };
    let overlaps = |p: (i32, i32, i32, i32), q: (i32, i32, i32, i32)| {
        p.0 < q.2 + gap && q.0 < p.2 + gap && p.1 < q.3 + gap && q.1 < p.3 + gap
    };
    let pixels = [
        (r - gap - w, b - gap - h),
        (l + gap, b - gap - h),
        (l + gap, t + gap),
        (r - gap - w, t + gap),
    ]
    .into_iter()
    .map(|(x, y)| (x, y, x + w, y + h))
    .filter(|rect| !overlaps(*rect, marked))
    .min_by_key(|rect| {
        points
            .iter()
            .filter(|&&p| {
                let (x, y) = main.pixel(p);
                x >= rect.0 && x <= rect.2 && y >= rect.1 && y <= rect.3
            })
            .count()
    })?;
    Some(View { window, pixels })
}

/// The inset: the region it magnifies marked in `main`, the magnified stride and a scale bar.
fn draw_zoom<DB: DrawingBackend>(
    root: &Root<DB>,
    main: &View,
    zoom: &View,
    e: &StrideExample,
    palette: &Palette,
) -> Drawn<DB> {
    let (x0, y0, x1, y1) = zoom.window;
    let frame = stroke(RGBColor(90, 90, 90), 1);
    root.draw(&Rectangle::new(
        [main.pixel((x0, y1)), main.pixel((x1, y0))],
        frame,
    ))?;
    let (l, t, r, b) = zoom.pixels;
    root.draw(&Rectangle::new([(l, t), (r, b)], WHITE.filled()))?;
    draw_paths(root, zoom, e, palette)?;
    root.draw(&Rectangle::new([(l, t), (r, b)], frame))?;
    root.draw(&Text::new(
        "next apex",
        (l + 10, t + 8),
        anchored(TICK_TEXT, HPos::Left, VPos::Top),
    ))?;
    // The longest 1, 2 or 5 × 10ⁿ m that fits in a third of the inset.
    let most = (x1 - x0) / 3.0;
    let decade = 10f64.powf(most.log10().floor());
    let length = [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|v| *v <= most)
        .unwrap_or(decade);
    let bar = (length / (x1 - x0) * (r - l) as f64).round() as i32;
    let (bx, by) = (l + 14, b - 14);
    let style = stroke(BLACK, THIN);
    root.draw(&PathElement::new(vec![(bx, by), (bx + bar, by)], style))?;
    for x in [bx, bx + bar] {
        root.draw(&PathElement::new(vec![(x, by - 5), (x, by + 5)], style))?;
    }
    let label = if length >= 1.0 {
        format!("{} m", length)
    } else if length >= 0.01 {
        format!("{} cm", (length * 100.0).round())
    } else {
        format!("{} mm", (length * 1e4).round() / 10.0)
    };
    root.draw(&Text::new(
        label,
        (bx + bar + 8, by),
        anchored(TICK_TEXT, HPos::Left, VPos::Center),
    ))
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use crate::experiments::example::ExampleCondition;
    use crate::experiments::grid::Grid;
    use crate::experiments::stats::Parameters;
    use crate::experiments::study::{
        Condition, InvalidReason, MethodResult, NamedMap, Study, Validity,
    };
    use crate::model::Outcome;
    use crate::stance::ExactStance;

    const METHODS: [&str; 3] = ["geyer", "gravity-correction", "schwind-turning-point"];

    const GRID: Grid = Grid {
        apex_height: Axis::new(1.2, 1.2, 1),
        apex_speed: Axis::new(2.0, 4.0, 2),
        stiffness: Axis::new(200.0, 800.0, 5),
        relative_angle: Axis::new(-0.4, 0.4, 9),
    };

    fn parameters() -> Parameters {
        Parameters {
            mass: 1.0,
            leg_length: 1.0,
            gravity: 9.81,
            validity: Validity::default(),
        }
    }

    /// Errors shaped like the paper's: two methods best near symmetry, one flat; the last
    /// method fails at the largest angle (a bin without its data) and soft legs at large
    /// angles are invalid (empty cells).
    fn summary(valid: bool) -> Summary {
        let conditions: Vec<Condition> = (0..GRID.len())
            .map(|index| {
                let g = GRID.index(index);
                let (k, a) = (
                    GRID.stiffness.value(g.stiffness),
                    GRID.relative_angle.value(g.angle),
                );
                let invalid = !valid || (g.stiffness == 0 && a.abs() > 0.3);
                let result = |pe: f64, fails: bool| {
                    Some(MethodResult {
                        outcome: if fails {
                            Outcome::NoSolution
                        } else {
                            Outcome::Ok
                        },
                        pe_ap: (!fails).then_some(pe),
                        pe_lov: (!fails).then_some(0.7 * pe),
                    })
                };
                let speed = 1.0 + 0.1 * g.speed as f64;
                Condition {
                    index,
                    apex_height: GRID.apex_height.value(g.height),
                    apex_speed: GRID.apex_speed.value(g.speed),
                    stiffness: k,
                    relative_angle: a,
                    neutral_angle: Some(0.2),
                    touchdown_angle: Some(0.2 + a),
                    truth: None,
                    invalid: invalid.then_some(InvalidReason::OverCompressed),
                    methods: vec![
                        result(speed * (0.4 + 40.0 * a * a + 1e5 / (k * k)), false),
                        result(speed * (0.3 + 12.0 * a * a), false),
                        result(speed * (1.1 + 0.5 * a), g.angle == 8),
                    ],
                }
            })
            .collect();
        let order: Vec<String> = METHODS.iter().map(|m| m.to_string()).collect();
        Summary::from_conditions(&GRID, parameters(), &order, &conditions, BTreeMap::new())
    }

    fn example() -> StrideExample {
        let named = |key: &str, tolerance| NamedMap {
            key: key.into(),
            map: Box::new(ExactStance::new(tolerance).unwrap()),
        };
        let study = Study {
            grid: GRID,
            mass: 1.0,
            leg_length: 1.0,
            gravity: 9.81,
            validity: Validity::default(),
            truth: Box::new(ExactStance::default()),
            methods: vec![named(METHODS[0], 1e-2), named(METHODS[1], 1e-4)],
        };
        study
            .stride_example(&ExampleCondition::default())
            .unwrap()
            .expect("the default example has a neutral angle")
    }

    const STEMS: [&str; 6] = [
        "fig4_summary",
        "fig5_pe_ap_vs_angle",
        "fig6_pe_lov_vs_angle",
        "fig7_best_pe_ap",
        "fig8_best_pe_lov",
        "stride_example",
    ];

    fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                let name = e.file_name().to_string_lossy().into_owned();
                (name, std::fs::read(e.path()).unwrap())
            })
            .collect()
    }

    #[test]
    fn renders_every_figure_as_png_and_svg_identically_twice() {
        let (summary, example) = (summary(true), example());
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let figures = render_all(&summary, Some(&example), a.path()).unwrap();
        let stems: Vec<&str> = figures.iter().map(|f| f.0).collect();
        assert_eq!(stems, STEMS);
        assert!(figures.iter().all(|f| !f.1.is_empty()));
        let first = files(a.path());
        assert_eq!(first.len(), 2 * STEMS.len(), "no temporary files left");
        let labels = [
            ["PE_ap (%)", "PE_lov (%)"].as_slice(),
            &["θ_rel (rad)", "PE_ap (%)"],
            &["θ_rel (rad)", "PE_lov (%)"],
            &["θ_rel (rad)", "k (N/m)"],
            &["θ_rel (rad)", "k (N/m)"],
            &["x (m)", "y (m)"],
        ];
        for (stem, labels) in STEMS.iter().zip(labels) {
            let png = &first[&format!("{stem}.png")];
            assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{stem}.png");
            let svg = String::from_utf8(first[&format!("{stem}.svg")].clone()).unwrap();
            assert!(svg.starts_with("<svg"), "{stem}.svg");
            for label in labels.iter().chain(&["geyer", "gravity-correction"]) {
                assert!(svg.contains(label), "{stem}.svg lacks {label:?}");
            }
        }
        render_all(&summary, Some(&example), b.path()).unwrap();
        assert!(first == files(b.path()), "a second rendering differs");
    }

    #[test]
    fn an_empty_summary_still_gives_every_figure_but_the_example() {
        let summary = summary(false);
        assert_eq!(summary.valid, 0);
        let dir = tempfile::tempdir().unwrap();
        let figures = render_all(&summary, None, dir.path()).unwrap();
        assert_eq!(figures.len(), STEMS.len() - 1);
        let written = files(dir.path());
        for stem in &STEMS[..5] {
            assert!(!written[&format!("{stem}.png")].is_empty());
            let svg = String::from_utf8(written[&format!("{stem}.svg")].clone()).unwrap();
            assert!(svg.contains("θ_rel (rad)") || svg.contains("PE_ap (%)"));
        }
        assert!(!written.contains_key("stride_example.png"));
    }

    #[test]
    fn a_missing_directory_is_an_io_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing");
        match render_all(&summary(true), None, &missing) {
            Err(SlipError::Io { path, .. }) => assert!(path.contains("fig4_summary"), "{path}"),
            other => panic!("expected an I/O error, got {other:?}"),
        }
    }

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
}
