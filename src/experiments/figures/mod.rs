//! The study's figures (paper Figs. 4–8, and one stride through every map), each written as
//! PNG and SVG.
//!
//! Plotting only: everything here reads a [`Summary`] or a [`StrideExample`] and nothing else.
//! Each figure is drawn once by a function generic over the plotters backend, so the PNG and
//! the SVG always show the same thing. Text uses the DejaVu Sans font embedded in the binary,
//! so rendering needs no system font and gives the same bytes on every machine.

mod angle;
mod axes;
mod best;
mod damping;
mod encode;
pub(crate) mod gaits;
mod raster;
mod simulation;
pub mod speed_control;
mod stride;
mod style;
mod summary;
pub(crate) mod terrain;

use std::io::Write;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;
use rayon::prelude::*;

use super::example::StrideExample;
use super::stats::{best_method, BinStats, Cell, MethodSummary, Moments, Summary};
use crate::error::SlipError;
use crate::io::AtomicFile;
use angle::{angle_log_scale, draw_angle};
use best::draw_best;
use damping::draw_damping;
use encode::encode_rgb;
use raster::Raster;
use stride::{draw_stride, draw_strides, StridePaths};
use style::{scaled, titled, Palette, Swatch, FAMILY, SVG_SCALE, TRUTH};
use summary::draw_summary;

pub use simulation::render_simulation;

/// Image size (px): a figure at paper-column width.
const SIZE: (u32, u32) = (1000, 700);
type Root<DB> = DrawingArea<DB, Shift>;
type Drawn<DB, T = ()> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;
type Chart<'a, DB, X, Y> = ChartContext<'a, DB, Cartesian2d<X, Y>>;

/// What the figures of a study's summary draw: the summary, the methods' looks and the keys
/// of the methods shown, in order.
#[derive(Clone, Copy)]
struct SummaryFigure<'a> {
    summary: &'a Summary,
    palette: &'a Palette,
    keys: &'a [String],
}

/// The methods a figure shows, and how its title names them.
struct MethodSet<'a> {
    keys: &'a [String],
    name: String,
}

impl MethodSet<'_> {
    /// The set as the caption's first sentence: "The paper's methods."
    fn heading(&self) -> String {
        let mut chars = self.name.chars();
        let first = chars.next().map(|c| c.to_uppercase().collect::<String>());
        format!("{}{}.", first.unwrap_or_default(), chars.as_str())
    }
}

/// Renders every figure into `out_dir` as `<stem>.png` and `<stem>.svg`, returning the
/// `(stem, caption)` pairs in order, for the report.
///
/// `new_methods` are the study's methods that the paper does not have (the gravity-averaged
/// map): Figs. 5–8 are drawn over the paper's methods, as in the paper, and again over all
/// methods (stems ending in `_all`), because a map that wins every cell flattens Figs. 7–8 and
/// forces Figs. 5–6 onto a logarithmic axis. Without such methods, or without any of the
/// paper's, each figure is drawn once over all methods. `example = None` skips
/// `stride_example`. Methods without data in a bin are left out of it, and a summary without
/// valid conditions still gives every figure (with empty axes). Each file appears complete or
/// not at all; the same inputs give the same bytes.
pub(crate) fn render_all(
    summary: &Summary,
    example: Option<&StrideExample>,
    new_methods: &[String],
    out_dir: &Path,
) -> Result<Vec<(String, String)>, SlipError> {
    register_dejavu()?;
    let mut keys = summary.method_order.clone();
    for curve in example.iter().flat_map(|e| &e.stride.methods) {
        if !keys.contains(&curve.key) {
            keys.push(curve.key.clone());
        }
    }
    let palette = Palette(keys);
    let all = &summary.method_order;
    let paper: Vec<String> = all
        .iter()
        .filter(|k| !new_methods.contains(k))
        .cloned()
        .collect();
    let all_name = if new_methods.iter().any(|k| all.contains(k)) {
        let new: Vec<&str> = all
            .iter()
            .filter(|k| new_methods.contains(k))
            .map(String::as_str)
            .collect();
        format!("all methods, with {}", new.join(", "))
    } else {
        "all methods".to_string()
    };
    let sets: Vec<(&str, MethodSet)> = if paper.is_empty() || paper.len() == all.len() {
        let name = if paper.is_empty() {
            "all methods".to_string()
        } else {
            "the paper's methods".to_string()
        };
        vec![("", MethodSet { keys: all, name })]
    } else {
        vec![
            (
                "",
                MethodSet {
                    keys: &paper,
                    name: "the paper's methods".into(),
                },
            ),
            (
                "_all",
                MethodSet {
                    keys: all,
                    name: all_name.clone(),
                },
            ),
        ]
    };
    // Collected first, then drawn and encoded in parallel: each figure is independent.
    let mut jobs: Vec<(String, String, String, Fig)> = Vec::new();
    let everything = MethodSet {
        keys: all,
        name: all_name,
    };
    let figure = |keys| SummaryFigure {
        summary,
        palette: &palette,
        keys,
    };
    jobs.push((
        "fig4_summary".into(),
        FIG4.into(),
        format!(
            "Fig. 4 · {}: PE_ap and PE_lov over all valid conditions",
            everything.name
        ),
        Fig::Summary(figure(everything.keys)),
    ));
    for metric in [Metric::Ap, Metric::Lov] {
        for (suffix, set) in &sets {
            let log = angle_log_scale(summary, set.keys, metric);
            jobs.push((
                format!("{}{suffix}", metric.angle_stem()),
                format!("{} {}", set.heading(), metric.angle_caption(log)),
                format!(
                    "Fig. {} · {}: mean {} by θ_rel",
                    metric.angle_fig(),
                    set.name,
                    metric.name()
                ),
                Fig::Angle(figure(set.keys), metric, log),
            ));
        }
    }
    for metric in [Metric::Ap, Metric::Lov] {
        for (suffix, set) in &sets {
            jobs.push((
                format!("{}{suffix}", metric.best_stem()),
                format!("{} {}", set.heading(), metric.best_caption()),
                format!(
                    "Fig. {} · {}: lowest mean {} per cell",
                    metric.angle_fig() + 2,
                    set.name,
                    metric.name()
                ),
                Fig::Best(figure(set.keys), metric),
            ));
        }
    }
    if !summary.by_damping_ratio.is_empty() {
        jobs.push((
            "pe_ap_vs_damping".into(),
            DAMPING.into(),
            format!(
                "{}: PE_ap and failures by leg damping ratio ζ",
                everything.name
            ),
            Fig::Damping(figure(everything.keys)),
        ));
    }
    if let Some(e) = example {
        let c = &e.condition;
        let title = format!(
            "Stride example · y_a = {} m, ẋ_a = {} m/s, k = {} N/m, θ_rel = {} rad (θ_td = {:.3} rad)",
            c.apex_height, c.apex_speed, c.stiffness, c.relative_angle, e.stride.touchdown_angle
        );
        jobs.push((
            "stride_example".into(),
            STRIDE.into(),
            title,
            Fig::Stride(e, &palette),
        ));
    }
    let written: Vec<Result<(), SlipError>> = jobs
        .par_iter()
        .map(|(stem, _, title, figure)| write_figure(out_dir, stem, title, figure))
        .collect();
    // The first error in the figures' order, whichever thread met it first.
    written.into_iter().collect::<Result<(), SlipError>>()?;
    Ok(jobs
        .into_iter()
        .map(|(stem, caption, _, _)| (stem, caption))
        .collect())
}

const FIG4: &str = "Errors of each method over all valid conditions: mean (empty marker), \
    standard deviation (coloured bar, drawn from the axis floor) and maximum (filled marker) of \
    the apex position error PE_ap (left) and the liftoff velocity error PE_lov (right). The error \
    axis is logarithmic so that means and maxima orders of magnitude apart are both readable; \
    its decades are chosen to hold every value with a margin.";
const DAMPING: &str = "Left: mean (thick line, hollow markers) and maximum (thin line, filled \
    markers) of the apex position error PE_ap over the valid conditions at each leg damping ratio \
    ζ, on a logarithmic axis. Right: the failures (valid conditions on which the method reached \
    no next apex) as a share of the conditions the method was evaluated on. A method that does \
    not model leg losses is evaluated at ζ = 0 only and shows a single point.";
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

    fn name(self) -> &'static str {
        match self {
            Metric::Ap => "PE_ap",
            Metric::Lov => "PE_lov",
        }
    }

    fn long_name(self) -> &'static str {
        match self {
            Metric::Ap => "apex position error PE_ap",
            Metric::Lov => "liftoff velocity error PE_lov",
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

    /// The method of `keys` with the lowest mean in `cell` (the first of equals).
    fn best(self, cell: &Cell, keys: &[String]) -> Option<String> {
        match self {
            Metric::Ap => best_method(&cell.methods, keys, |s| s.pe_ap_mean),
            Metric::Lov => best_method(&cell.methods, keys, |s| s.pe_lov_mean),
        }
    }

    /// The paper's number of the figure against θ_rel (Figs. 7–8 are two more).
    fn angle_fig(self) -> u32 {
        match self {
            Metric::Ap => 5,
            Metric::Lov => 6,
        }
    }

    fn angle_stem(self) -> &'static str {
        match self {
            Metric::Ap => "fig5_pe_ap_vs_angle",
            Metric::Lov => "fig6_pe_lov_vs_angle",
        }
    }

    fn angle_caption(self, log: bool) -> String {
        let axis = if log {
            "The means span more than two decades, so the error axis is logarithmic. There a \
             bar whose lower end (mean − std) lies more than half a decade below the mean, or \
             below zero, would dominate the figure: it is cut half a decade below the mean and \
             ends in an arrowhead."
        } else {
            "Linear error axis; a bar without a lower cap is cut at zero."
        };
        format!(
            "Mean {} against the relative touchdown angle θ_rel, one line per method, with bars \
             of ± one standard deviation (each method shifted slightly in θ_rel so that the bars \
             do not overlap). {axis}",
            self.long_name()
        )
    }

    fn best_stem(self) -> &'static str {
        match self {
            Metric::Ap => "fig7_best_pe_ap",
            Metric::Lov => "fig8_best_pe_lov",
        }
    }

    fn best_caption(self) -> String {
        format!(
            "The method with the lowest mean {} in each cell of the (relative touchdown angle \
             θ_rel, stiffness k) plane, over all apex heights and speeds of the cell; grey cells \
             have no valid condition.",
            self.long_name()
        )
    }
}

/// A figure and what it reads.
enum Fig<'a> {
    Summary(SummaryFigure<'a>),
    Angle(SummaryFigure<'a>, Metric, bool),
    Best(SummaryFigure<'a>, Metric),
    Damping(SummaryFigure<'a>),
    Stride(&'a StrideExample, &'a Palette),
    /// A simulation's strides, each with its map's curve, and the legend's label.
    Strides(&'a [StridePaths<'a>], &'a str, f64, &'a Palette),
    /// A figure of the terrain experiment.
    Terrain(terrain::TerrainFig<'a>),
    /// The speed-control run.
    SpeedControl(&'a speed_control::SpeedControlFig),
}

impl Fig<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Root<DB>, title: &str) -> Drawn<DB> {
        root.fill(&WHITE)?;
        let area = titled(root, title)?;
        match *self {
            Fig::Summary(f) => draw_summary(root, &area, &f),
            Fig::Angle(f, metric, log) => draw_angle(root, &area, &f, metric, log),
            Fig::Best(f, metric) => draw_best(&area, &f, metric),
            Fig::Damping(f) => draw_damping(root, &area, &f),
            Fig::Stride(e, p) => draw_stride(root, &area, e, p),
            Fig::Strides(strides, label, leg_length, p) => {
                let entries = [(Swatch::Line(TRUTH, false), label.to_string())];
                draw_strides(root, &area, strides, &entries, leg_length, p, false)
            }
            Fig::Terrain(ref t) => t.draw(root, &area),
            Fig::SpeedControl(f) => f.draw(root, &area),
        }
    }
}

/// Something drawn the same way on every backend, under a title (from any thread: the PNG
/// and the SVG of a figure, and the figures themselves, are drawn in parallel).
trait Draw: Sync {
    fn draw<DB: DrawingBackend>(&self, root: &Root<DB>, title: &str) -> Drawn<DB>;
}

impl Draw for Fig<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Root<DB>, title: &str) -> Drawn<DB> {
        Fig::draw(self, root, title)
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

/// Writes `<stem>.svg` and `<stem>.png` (in parallel), each under a temporary name renamed
/// when complete.
fn write_figure(out_dir: &Path, stem: &str, title: &str, fig: &impl Draw) -> Result<(), SlipError> {
    let (svg, png) = rayon::join(
        || write_svg(&out_dir.join(format!("{stem}.svg")), SIZE, title, fig),
        || write_png(&out_dir.join(format!("{stem}.png")), SIZE, title, fig),
    );
    svg.and(png)
}

fn write_svg(path: &Path, size: (u32, u32), title: &str, fig: &impl Draw) -> Result<(), SlipError> {
    let mut svg = String::new();
    let s = SVG_SCALE as u32;
    let inner = (size.0 * s, size.1 * s);
    scaled(SVG_SCALE, || {
        let root = SVGBackend::with_string(&mut svg, inner).into_drawing_area();
        fig.draw(&root, title).and_then(|()| root.present())
    })
    .map_err(|e| io_error(path, e))?;
    // Drawn at `inner`, shown at `size`: the viewBox keeps the drawing's coordinates.
    let drawn = format!(r#"<svg width="{}" height="{}" "#, inner.0, inner.1);
    let shown = format!(r#"<svg width="{}" height="{}" "#, size.0, size.1);
    if !svg.starts_with(&drawn) {
        return Err(io_error(
            path,
            "unexpected SVG header from the plotting backend",
        ));
    }
    let svg = svg.replacen(&drawn, &shown, 1);
    let mut file = AtomicFile::create(path)?;
    file.write_all(svg.as_bytes())
        .map_err(|e| io_error(path, e))?;
    file.commit()
}

/// Draws into memory and encodes the PNG with the encoder's fast deflate and one fixed filter
/// (`Paeth`) for every row: plotters' own file output tries all five filters on each row,
/// which costs twice as much in encoding for files only about 4 % smaller on these plots.
/// Renamed into place when complete, without a sync (as plotters' own output was).
fn write_png(path: &Path, size: (u32, u32), title: &str, fig: &impl Draw) -> Result<(), SlipError> {
    thread_local! {
        /// The last figure's pixels on this thread, reused: a figure is megabytes, which
        /// would otherwise be zeroed (or mapped afresh) only to be painted white.
        static PIXELS: std::cell::Cell<Vec<u8>> = const { std::cell::Cell::new(Vec::new()) };
    }
    let len = size.0 as usize * size.1 as usize * 3;
    let mut pixels = PIXELS.take();
    if pixels.len() != len {
        pixels = vec![0; len];
    }
    let written = write_pixels(path, size, title, fig, &mut pixels);
    PIXELS.set(pixels);
    written
}

/// Draws the figure on white `pixels` and writes them as a PNG file.
fn write_pixels(
    path: &Path,
    size: (u32, u32),
    title: &str,
    fig: &impl Draw,
    pixels: &mut [u8],
) -> Result<(), SlipError> {
    {
        let root = Raster::with_background(pixels, size, WHITE.rgb()).into_drawing_area();
        fig.draw(&root, title)
            .and_then(|()| root.present())
            .map_err(|e| io_error(path, e))?;
    }
    let mut file = AtomicFile::create(path)?;
    encode_rgb(pixels, size, &mut file).map_err(|e| io_error(path, e))?;
    file.commit_without_sync()
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use crate::experiments::example::ExampleCondition;
    use crate::experiments::grid::{Axis, Grid};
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
        damping_ratio: Axis::LOSSLESS,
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
                    damping_ratio: 0.0,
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
            losses: Default::default(),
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
        let figures = render_all(&summary, Some(&example), &[], a.path()).unwrap();
        let stems: Vec<&str> = figures.iter().map(|f| f.0.as_str()).collect();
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
        render_all(&summary, Some(&example), &[], b.path()).unwrap();
        assert!(first == files(b.path()), "a second rendering differs");
    }

    /// `fig`'s pixels from plotters' bitmap backend and from the PNG figures' own.
    fn pixels_both_ways(fig: &Fig) -> (Vec<u8>, Vec<u8>) {
        let title = "θ_rel and k: a title long enough to be set in smaller type, as a stride's is";
        let mut plotters = vec![0u8; SIZE.0 as usize * SIZE.1 as usize * 3];
        let root = BitMapBackend::with_buffer(&mut plotters, SIZE).into_drawing_area();
        fig.draw(&root, title).unwrap();
        drop(root);
        let mut ours = vec![0u8; plotters.len()];
        let root = Raster::with_background(&mut ours, SIZE, WHITE.rgb()).into_drawing_area();
        fig.draw(&root, title).unwrap();
        drop(root);
        (plotters, ours)
    }

    #[test]
    fn png_figures_have_the_pixels_of_plotters_bitmap_backend() {
        register_dejavu().unwrap();
        let (summary, example) = (summary(true), example());
        let palette = Palette(summary.method_order.clone());
        let figure = SummaryFigure {
            summary: &summary,
            palette: &palette,
            keys: &summary.method_order,
        };
        let figs = [
            Fig::Summary(figure),
            Fig::Angle(figure, Metric::Ap, false),
            Fig::Angle(figure, Metric::Lov, true),
            Fig::Best(figure, Metric::Ap),
            Fig::Stride(&example, &palette),
        ];
        for (i, fig) in figs.iter().enumerate() {
            let (plotters, ours) = pixels_both_ways(fig);
            assert!(plotters.iter().any(|&v| v != 255), "figure {i} is blank");
            let differ = plotters.iter().zip(&ours).filter(|(a, b)| a != b).count();
            assert_eq!(differ, 0, "figure {i}: bytes that differ");
        }
    }

    #[test]
    fn an_empty_summary_still_gives_every_figure_but_the_example() {
        let summary = summary(false);
        assert_eq!(summary.valid, 0);
        let dir = tempfile::tempdir().unwrap();
        let figures = render_all(&summary, None, &[], dir.path()).unwrap();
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
    fn a_damped_summary_adds_the_figure_against_the_damping_ratio() {
        let grid = Grid {
            damping_ratio: Axis::new(0.0, 0.3, 4),
            ..GRID
        };
        let conditions: Vec<Condition> = (0..grid.len())
            .map(|index| {
                let g = grid.index(index);
                let zeta = grid.damping_ratio.value(g.damping);
                let result = |pe: f64| {
                    Some(MethodResult {
                        outcome: Outcome::Ok,
                        pe_ap: Some(pe),
                        pe_lov: Some(pe),
                    })
                };
                Condition {
                    index,
                    apex_height: 1.2,
                    apex_speed: 3.0,
                    stiffness: 500.0,
                    relative_angle: grid.relative_angle.value(g.angle),
                    damping_ratio: zeta,
                    neutral_angle: Some(0.2),
                    touchdown_angle: Some(0.2),
                    truth: None,
                    invalid: None,
                    // The second method does not model losses: evaluated at ζ = 0 only.
                    methods: vec![
                        result(0.1 + zeta),
                        if zeta == 0.0 { result(2.0) } else { None },
                    ],
                }
            })
            .collect();
        let order: Vec<String> = METHODS[..2].iter().map(|m| m.to_string()).collect();
        let summary =
            Summary::from_conditions(&grid, parameters(), &order, &conditions, BTreeMap::new());
        assert_eq!(summary.by_damping_ratio.len(), 4);
        let last = &summary.by_damping_ratio[3].methods;
        assert_eq!(last[METHODS[1]].not_evaluated, grid.len() / 4);
        assert_eq!(last[METHODS[0]].pe_ap.count, grid.len() / 4);
        assert_eq!(
            summary.methods[METHODS[1]].not_evaluated,
            3 * grid.len() / 4
        );
        let dir = tempfile::tempdir().unwrap();
        let figures = render_all(&summary, None, &[], dir.path()).unwrap();
        assert!(figures.iter().any(|f| f.0 == "pe_ap_vs_damping"));
        let svg = svg_text(dir.path(), "pe_ap_vs_damping");
        for label in [
            "damping ratio ζ",
            "PE_ap (%)",
            "failures (% of evaluated)",
            METHODS[1],
        ] {
            assert!(svg.contains(label), "lacks {label:?}");
        }
        let report = crate::experiments::output::report_markdown(&summary, &figures, "x");
        assert!(report.contains("## PE_ap by leg damping ratio"), "{report}");
        assert!(
            report.contains("| 0.300 | 90 | 0.400 / 0.400 | 0 | – | – |"),
            "{report}"
        );
    }

    #[test]
    fn a_missing_directory_is_an_io_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing");
        match render_all(&summary(true), None, &[], &missing) {
            Err(SlipError::Io { path, .. }) => assert!(path.contains("fig4_summary"), "{path}"),
            other => panic!("expected an I/O error, got {other:?}"),
        }
    }

    /// Text drawn in an SVG (plotters writes each string as the content of a `<text>`).
    fn svg_text(dir: &Path, stem: &str) -> String {
        std::fs::read_to_string(dir.join(format!("{stem}.svg"))).unwrap()
    }

    #[test]
    fn new_methods_get_figures_of_their_own_beside_the_papers() {
        let (summary, example) = (summary(true), example());
        let dir = tempfile::tempdir().unwrap();
        let new = vec![METHODS[2].to_string()];
        let figures = render_all(&summary, Some(&example), &new, dir.path()).unwrap();
        let stems: Vec<&str> = figures.iter().map(|f| f.0.as_str()).collect();
        assert_eq!(
            stems,
            [
                "fig4_summary",
                "fig5_pe_ap_vs_angle",
                "fig5_pe_ap_vs_angle_all",
                "fig6_pe_lov_vs_angle",
                "fig6_pe_lov_vs_angle_all",
                "fig7_best_pe_ap",
                "fig7_best_pe_ap_all",
                "fig8_best_pe_lov",
                "fig8_best_pe_lov_all",
                "stride_example",
            ]
        );
        for stem in ["fig5_pe_ap_vs_angle", "fig7_best_pe_ap", "fig8_best_pe_lov"] {
            let paper = svg_text(dir.path(), stem);
            assert!(
                paper.contains("the paper&apos;s methods") || paper.contains("the paper's methods"),
                "{stem}"
            );
            assert!(!paper.contains(METHODS[2]), "{stem} shows the new method");
            let all = svg_text(dir.path(), &format!("{stem}_all"));
            assert!(
                all.contains(&format!("all methods, with {}", METHODS[2])),
                "{stem}_all"
            );
        }
        // Every figure is titled with its error measure; the stride with its condition.
        for (stem, measure) in [
            ("fig4_summary", "PE_ap and PE_lov"),
            ("fig6_pe_lov_vs_angle", "mean PE_lov by θ_rel"),
            ("fig8_best_pe_lov_all", "lowest mean PE_lov per cell"),
        ] {
            assert!(svg_text(dir.path(), stem).contains(measure), "{stem}");
        }
        let stride = svg_text(dir.path(), "stride_example");
        let c = ExampleCondition::default();
        for part in [
            format!("y_a = {} m", c.apex_height),
            format!("ẋ_a = {} m/s", c.apex_speed),
            format!("k = {} N/m", c.stiffness),
            format!("θ_rel = {} rad", c.relative_angle),
        ] {
            assert!(stride.contains(&part), "stride title lacks {part:?}");
        }
    }

    #[test]
    fn svgs_have_sub_pixel_coordinates_in_a_view_box_of_their_size() {
        let dir = tempfile::tempdir().unwrap();
        render_all(&summary(true), Some(&example()), &[], dir.path()).unwrap();
        let svg = svg_text(dir.path(), "stride_example");
        let (w, h) = SIZE;
        let scale = SVG_SCALE as u32;
        let header = format!(
            r#"<svg width="{w}" height="{h}" viewBox="0 0 {} {}""#,
            w * scale,
            h * scale
        );
        assert!(svg.starts_with(&header), "{}", &svg[..120]);
        // The curves' vertices, in figure pixels: some fall between whole pixels.
        let vertices: Vec<i64> = svg
            .split(r#"points=""#)
            .skip(1)
            .flat_map(|s| s.split('"').next().unwrap().split([' ', ',']))
            .filter_map(|v| v.parse().ok())
            .collect();
        assert!(vertices.len() > 1000, "{} vertices", vertices.len());
        let between = vertices
            .iter()
            .filter(|v| *v % SVG_SCALE as i64 != 0)
            .count();
        assert!(
            between > vertices.len() / 2,
            "{between} of {} between pixels",
            vertices.len()
        );
    }
}
