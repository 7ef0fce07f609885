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
mod stride;
mod style;
mod summary;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::register_font;

use super::example::StrideExample;
use super::stats::{BinStats, Cell, MethodSummary, Moments, Summary};
use crate::error::SlipError;
use crate::io::AtomicFile;
use angle::{angle_log_scale, draw_angle};
use best::draw_best;
use stride::draw_stride;
use style::{Palette, FAMILY};
use summary::draw_summary;

/// Image size (px): a figure at paper-column width.
const SIZE: (u32, u32) = (1000, 700);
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
        Err(SlipError::Io {
            path: "dejavu::sans::regular".into(),
            message: "the embedded font could not be parsed".into(),
        })
    }
}

fn io_error(path: &Path, message: impl std::fmt::Display) -> SlipError {
    SlipError::Io {
        path: path.display().to_string(),
        message: message.to_string(),
    }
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
}
