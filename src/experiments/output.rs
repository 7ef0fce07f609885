//! Study files: `conditions.csv` (written and read back, exactly), `summary.json` and
//! `report.md`.

use std::io::{Read, Write};

use super::stats::Summary;
use super::study::{Condition, InvalidReason, MethodResult, Truth};
use crate::apex_map::NextApex;
use crate::error::SlipError;
use crate::io::IoSource;
use crate::model::Outcome;

/// The columns of `conditions.csv` before the per-method ones; a study that varies the leg
/// damping has [`DAMPING_COLUMN`] after `relative_angle` as well.
pub const CONDITION_COLUMNS: [&str; 16] = [
    "index",
    "apex_height",
    "apex_speed",
    "stiffness",
    "relative_angle",
    "neutral_angle",
    "touchdown_angle",
    "valid",
    "invalid_reason",
    "true_outcome",
    "true_next_apex_x",
    "true_next_apex_height",
    "true_next_apex_speed",
    "true_liftoff_vx",
    "true_liftoff_vy",
    "true_max_compression",
];

/// The column of the damping ratio `ζ`, in the studies that vary it.
pub const DAMPING_COLUMN: &str = "damping_ratio";

/// Position of [`DAMPING_COLUMN`] among the condition columns.
const DAMPING_POSITION: usize = 5;

/// Per-method column suffixes.
pub const METHOD_COLUMNS: [&str; 3] = ["outcome", "pe_ap", "pe_lov"];

fn io_err(e: impl IoSource) -> SlipError {
    SlipError::io("conditions.csv", e.into_io())
}

/// The condition columns, with the damping ratio when `damped`.
fn condition_columns(damped: bool) -> Vec<&'static str> {
    let mut columns = CONDITION_COLUMNS.to_vec();
    if damped {
        columns.insert(DAMPING_POSITION, DAMPING_COLUMN);
    }
    columns
}

/// The header of `conditions.csv` for the given method keys, with the damping ratio column
/// when `damped`.
pub fn conditions_header(methods: &[String], damped: bool) -> Vec<String> {
    let mut h: Vec<String> = condition_columns(damped)
        .iter()
        .map(|s| s.to_string())
        .collect();
    for m in methods {
        for suffix in METHOD_COLUMNS {
            h.push(format!("{m}_{suffix}"));
        }
    }
    h
}

/// Appends one row of `conditions.csv` for `c` (with its line end) to `out`. Every cell is a
/// number, a name or empty, so none needs CSV quoting; numbers are the shortest decimals that
/// parse back to the same bits. `damped` adds the damping ratio column.
pub fn push_condition_row(out: &mut Vec<u8>, c: &Condition, damped: bool) {
    use crate::io::number::{push_cells, push_opt};
    let t = c.truth;
    let next = t.and_then(|t| t.next_apex);
    let v = t.and_then(|t| t.liftoff_velocity);
    crate::io::number::push_usize(out, c.index);
    let damping = damped.then_some(c.damping_ratio);
    for x in [c.apex_height, c.apex_speed, c.stiffness, c.relative_angle]
        .into_iter()
        .chain(damping)
    {
        out.push(b',');
        crate::io::number::push_f64(out, x);
    }
    for x in [c.neutral_angle, c.touchdown_angle] {
        out.push(b',');
        push_opt(out, x);
    }
    out.push(b',');
    out.extend_from_slice(if c.is_valid() { b"true" } else { b"false" });
    for name in [
        c.invalid.map_or("", InvalidReason::as_str),
        t.map_or("", |t| t.outcome.as_str()),
    ] {
        out.push(b',');
        out.extend_from_slice(name.as_bytes());
    }
    let [x, height, speed, vx, vy] = crate::io::next_apex_cells(next, v);
    let compression = t.and_then(|t| t.max_compression);
    push_cells(out, &[x, height, speed, vx, vy, compression]);
    for r in &c.methods {
        out.push(b',');
        out.extend_from_slice(r.map_or("", |r| r.outcome.as_str()).as_bytes());
        for x in [r.and_then(|r| r.pe_ap), r.and_then(|r| r.pe_lov)] {
            out.push(b',');
            push_opt(out, x);
        }
    }
    out.push(b'\n');
}

/// The header line of `conditions.csv` (CSV bytes with its line end).
pub fn header_line(methods: &[String], damped: bool) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(conditions_header(methods, damped))
        .expect("writing to memory cannot fail");
    w.into_inner().expect("writing to memory cannot fail")
}

/// The rows of `conditions.csv` for `conditions`, formatted in parallel and concatenated in
/// their order.
pub fn condition_rows(conditions: &[Condition], damped: bool) -> Vec<u8> {
    use rayon::prelude::*;
    let pieces: Vec<Vec<u8>> = conditions
        .par_chunks(64)
        .map(|part| {
            let mut bytes = Vec::with_capacity(part.len() * 400);
            part.iter()
                .for_each(|c| push_condition_row(&mut bytes, c, damped));
            bytes
        })
        .collect();
    pieces.concat()
}

/// Writes `conditions` as CSV rows, with the header when `header` is set and the damping
/// ratio column when `damped`.
pub fn write_conditions<W: Write>(
    mut out: W,
    methods: &[String],
    conditions: &[Condition],
    header: bool,
    damped: bool,
) -> Result<(), SlipError> {
    if header {
        out.write_all(&header_line(methods, damped))
            .map_err(io_err)?;
    }
    out.write_all(&condition_rows(conditions, damped))
        .map_err(io_err)?;
    out.flush().map_err(io_err)
}

/// Reads `conditions.csv` back (with or without the damping ratio column): the method keys
/// and the conditions, bit for bit as written.
pub fn read_conditions<R: Read>(input: R) -> Result<(Vec<String>, Vec<Condition>), SlipError> {
    let mut r = csv::Reader::from_reader(input);
    let header = r.headers().map_err(io_err)?.clone();
    let malformed = |line: u64, column: &str, message: String| SlipError::MalformedInput {
        line,
        column: column.to_string(),
        message,
    };
    let damped = header.get(DAMPING_POSITION) == Some(DAMPING_COLUMN);
    let columns = condition_columns(damped);
    let fixed = columns.len();
    if header.len() < fixed
        || header.iter().zip(&columns).any(|(a, b)| a != *b)
        || !(header.len() - fixed).is_multiple_of(METHOD_COLUMNS.len())
    {
        return Err(malformed(1, "-", "not a conditions.csv header".into()));
    }
    let methods: Vec<String> = header
        .iter()
        .skip(fixed)
        .step_by(METHOD_COLUMNS.len())
        .map(|h| h.trim_end_matches("_outcome").to_string())
        .collect();
    let mut conditions = Vec::new();
    for record in r.records() {
        let record = record.map_err(io_err)?;
        let line = record.position().map_or(0, |p| p.line());
        let field = |i: usize| record.get(i).unwrap_or("");
        let opt = |i: usize| -> Result<Option<f64>, SlipError> {
            let s = field(i);
            if s.is_empty() {
                return Ok(None);
            }
            s.parse()
                .map(Some)
                .map_err(|_| malformed(line, &header[i], format!("{s:?} is not a number")))
        };
        let req = |i: usize| -> Result<f64, SlipError> {
            opt(i)?.ok_or_else(|| malformed(line, &header[i], "empty cell".into()))
        };
        let outcome = |i: usize| -> Result<Option<Outcome>, SlipError> {
            let s = field(i);
            if s.is_empty() {
                return Ok(None);
            }
            s.parse::<Outcome>()
                .map(Some)
                .map_err(|_| malformed(line, &header[i], format!("unknown outcome {s:?}")))
        };
        let pair = |a: Option<f64>, b: Option<f64>| a.zip(b);
        // Column `i` of the lossless layout.
        let at = |i: usize| i + usize::from(damped && i >= DAMPING_POSITION);
        let truth = outcome(at(9))?.map(|o| -> Result<Truth, SlipError> {
            Ok(Truth {
                outcome: o,
                next_apex: match (opt(at(10))?, opt(at(11))?, opt(at(12))?) {
                    (Some(x), Some(height), Some(speed)) => Some(NextApex { x, height, speed }),
                    _ => None,
                },
                liftoff_velocity: pair(opt(at(13))?, opt(at(14))?),
                max_compression: opt(at(15))?,
            })
        });
        let invalid =
            match field(at(8)) {
                "" => None,
                s => Some(s.parse::<InvalidReason>().map_err(|_| {
                    malformed(line, "invalid_reason", format!("unknown reason {s:?}"))
                })?),
            };
        let mut method_results = Vec::with_capacity(methods.len());
        for m in 0..methods.len() {
            let i = fixed + m * METHOD_COLUMNS.len();
            method_results.push(match outcome(i)? {
                None => None,
                Some(o) => Some(MethodResult {
                    outcome: o,
                    pe_ap: opt(i + 1)?,
                    pe_lov: opt(i + 2)?,
                }),
            });
        }
        conditions.push(Condition {
            index: req(0)? as usize,
            apex_height: req(1)?,
            apex_speed: req(2)?,
            stiffness: req(3)?,
            relative_angle: req(4)?,
            damping_ratio: if damped { req(DAMPING_POSITION)? } else { 0.0 },
            neutral_angle: opt(at(5))?,
            touchdown_angle: opt(at(6))?,
            truth: truth.transpose()?,
            invalid,
            methods: method_results,
        });
    }
    Ok((methods, conditions))
}

/// `summary.json`, pretty-printed.
pub fn summary_json(summary: &Summary) -> String {
    serde_json::to_string_pretty(summary).expect("a summary always serializes") + "\n"
}

fn pct(v: Option<f64>) -> String {
    v.map_or_else(|| "–".to_string(), |v| format!("{v:.3}"))
}

/// The paper's count of valid conditions (Sec. IV-A).
pub const PAPER_VALID: (usize, usize) = (10264, 25500);

/// The paper's count of valid conditions when `summary` is of the paper's study (its grid,
/// `m`, `l0`, `g` and validity limits), so that the two counts can be compared; `None` for
/// any other study, whose count the paper does not give.
pub fn paper_valid(summary: &Summary) -> Option<(usize, usize)> {
    let p = &summary.parameters;
    let defaults = super::config::StudyParameters::default();
    let paper = summary.grid == super::grid::Grid::PAPER
        && (p.mass, p.leg_length, p.gravity)
            == (defaults.mass, defaults.leg_length, defaults.gravity)
        && p.validity == super::study::Validity::default();
    paper.then_some(PAPER_VALID)
}

/// `report.md`: the tables, the figures and how the run was made.
pub fn report_markdown(summary: &Summary, figures: &[(String, String)], command: &str) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Accuracy of approximate SLIP stance maps\n\nReproduction of Section IV of Arslan, \
         Saranlı & Morgül, *An Approximate Stance Map of the Spring Mass Hopper with Gravity \
         Correction for Nonsymmetric Locomotions*, ICRA 2009, by `slipmap` {}.\n",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(s, "## Conditions\n");
    let _ = write!(
        s,
        "{} of {} grid conditions are valid ({:.1} %)",
        summary.valid,
        summary.total,
        100.0 * summary.valid as f64 / summary.total.max(1) as f64,
    );
    match paper_valid(summary) {
        Some((valid, total)) => {
            let share = 100.0 * valid as f64 / total as f64;
            let _ = writeln!(s, "; the paper found {valid} of {total} ({share:.1} %).\n");
        }
        None => {
            let _ = writeln!(s, ".\n");
        }
    }
    let _ = writeln!(s, "| left out because | conditions |\n|---|---:|");
    for (reason, n) in &summary.invalid_reasons {
        let _ = writeln!(s, "| {reason} | {n} |");
    }
    let _ = writeln!(
        s,
        "\n## Errors over the valid conditions (%)\n\n| method | failures | PE_ap mean | PE_ap std | \
         PE_ap max | PE_lov mean | PE_lov std | PE_lov max |\n|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for key in &summary.method_order {
        let m = &summary.methods[key];
        // A map that does not model leg losses is measured on the lossless conditions only.
        let only = if m.not_evaluated > 0 {
            format!(
                " (ζ = 0 only: {} of {})",
                m.pe_ap.count + m.failures,
                summary.valid
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "| {key}{only} | {} | {} | {} | {} | {} | {} | {} |",
            m.failures,
            pct(m.pe_ap.mean),
            pct(m.pe_ap.std),
            pct(m.pe_ap.max),
            pct(m.pe_lov.mean),
            pct(m.pe_lov.std),
            pct(m.pe_lov.max)
        );
    }
    // Figs. 5 and 6 of the paper as tables.
    type BinMean = fn(&super::stats::BinStats) -> Option<f64>;
    let measures: [(&str, BinMean); 2] =
        [("PE_ap", |m| m.pe_ap_mean), ("PE_lov", |m| m.pe_lov_mean)];
    for (measure, mean) in measures {
        let _ = writeln!(s, "\n## Mean {measure} by relative touchdown angle (%)\n");
        bin_table_header(&mut s, "θ_rel (rad)", &summary.method_order, &[""]);
        for bin in &summary.by_relative_angle {
            let _ = write!(s, "| {:.3} | {} |", bin.relative_angle, bin.count);
            for key in &summary.method_order {
                let _ = write!(s, " {} |", pct(mean(&bin.methods[key])));
            }
            s.push('\n');
        }
    }
    if !summary.by_damping_ratio.is_empty() {
        damping_tables(&mut s, summary);
    }
    s.push('\n');
    if !figures.is_empty() {
        let _ = writeln!(s, "\n## Figures\n");
        for (file, caption) in figures {
            let _ = writeln!(s, "**{caption}**\n\n![{caption}]({file}.png)\n");
        }
    }
    let g = &summary.grid;
    let p = &summary.parameters;
    let axis = |a: &super::grid::Axis| format!("{} values in [{}, {}]", a.count, a.min, a.max);
    let damping = if g.is_damped() {
        format!("- leg damping ratio ζ: {}\n", axis(&g.damping_ratio))
    } else {
        String::new()
    };
    let _ = writeln!(
        s,
        "## Setup\n\n- apex height y_a: {} m\n- apex speed ẋ_a: {} m/s\n- stiffness k: {} N/m\n\
         - relative touchdown angle θ_rel: {} rad\n{damping}- m = {} kg, l0 = {} m, g = {} m/s²\n\
         - valid: a true neutral angle exists, the true step is ok, the true next apex is at \
         least {} l0 and the true compression at most {} l0\n- methods: {}\n",
        axis(&g.apex_height),
        axis(&g.apex_speed),
        axis(&g.stiffness),
        axis(&g.relative_angle),
        p.mass,
        p.leg_length,
        p.gravity,
        p.validity.min_next_apex,
        p.validity.max_compression,
        summary.method_order.join(", ")
    );
    let _ = writeln!(s, "Produced by:\n\n```sh\n{command}\n```");
    s
}

/// The header of a table by bin: the bin's column and its count of valid conditions, then for
/// each method one column per suffix in `columns` (`{method}{suffix}`), all right-aligned.
fn bin_table_header(s: &mut String, bin: &str, methods: &[String], columns: &[&str]) {
    use std::fmt::Write as _;
    let _ = write!(s, "| {bin} | valid |");
    for key in methods {
        for column in columns {
            let _ = write!(s, " {key}{column} |");
        }
    }
    s.push_str("\n|---:|---:|");
    for _ in 0..methods.len() * columns.len() {
        s.push_str("---:|");
    }
    s.push('\n');
}

/// The tables by damping ratio: per method the mean and maximum `PE_ap` and the failures; a
/// method that does not model leg losses shows `–` where it was not evaluated.
fn damping_tables(s: &mut String, summary: &Summary) {
    use std::fmt::Write as _;
    let _ = writeln!(
        s,
        "\n## PE_ap by leg damping ratio (%)\n\nMean / maximum PE_ap and failures (valid \
         conditions on which the method reached no next apex) at each ζ. A method that does not \
         model leg losses is evaluated on the lossless conditions (ζ = 0) only.\n"
    );
    bin_table_header(s, "ζ", &summary.method_order, &[" mean / max", " failures"]);
    for bin in &summary.by_damping_ratio {
        let _ = write!(s, "| {:.3} | {} |", bin.damping_ratio, bin.count);
        for key in &summary.method_order {
            let m = &bin.methods[key];
            if m.not_evaluated > 0 && m.pe_ap.count == 0 && m.failures == 0 {
                let _ = write!(s, " – | – |");
            } else {
                let _ = write!(
                    s,
                    " {} / {} | {} |",
                    pct(m.pe_ap.mean),
                    pct(m.pe_ap.max),
                    m.failures
                );
            }
        }
        s.push('\n');
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::grid::{Axis, Grid};
    use crate::experiments::stats::Parameters;
    use crate::experiments::study::Validity;

    fn summary(grid: Grid, gravity: f64) -> Summary {
        let parameters = Parameters {
            mass: 1.0,
            leg_length: 1.0,
            gravity,
            validity: Validity::default(),
        };
        Summary::from_conditions(&grid, parameters, &[], &[], Default::default())
    }

    #[test]
    fn conditions_read_back_with_and_without_the_damping_column() {
        let c = |index: usize, zeta: f64, evaluated: bool| Condition {
            index,
            apex_height: 1.2,
            apex_speed: 3.0,
            stiffness: 500.0,
            relative_angle: -0.1,
            damping_ratio: zeta,
            neutral_angle: Some(0.25),
            touchdown_angle: Some(0.15),
            truth: Some(Truth {
                outcome: Outcome::Ok,
                next_apex: Some(NextApex {
                    x: 1.5,
                    height: 1.1,
                    speed: 2.9,
                }),
                liftoff_velocity: Some((2.8, 1.4)),
                max_compression: Some(0.1),
            }),
            invalid: None,
            methods: vec![evaluated.then_some(MethodResult {
                outcome: Outcome::Ok,
                pe_ap: Some(0.3),
                pe_lov: Some(0.2),
            })],
        };
        let methods = vec!["geyer".to_string()];
        for (damped, rows) in [
            (false, vec![c(0, 0.0, true)]),
            (true, vec![c(0, 0.0, true), c(1, 0.15, false)]),
        ] {
            let mut bytes = Vec::new();
            write_conditions(&mut bytes, &methods, &rows, true, damped).unwrap();
            let text = String::from_utf8(bytes.clone()).unwrap();
            assert_eq!(
                text.contains("relative_angle,damping_ratio,"),
                damped,
                "{text}"
            );
            let (read_methods, read_rows) = read_conditions(bytes.as_slice()).unwrap();
            assert_eq!((read_methods, read_rows), (methods.clone(), rows));
        }
    }

    #[test]
    fn the_paper_count_is_quoted_only_for_the_paper_study() {
        let paper = summary(Grid::PAPER, 9.81);
        assert_eq!(paper_valid(&paper), Some((10264, 25500)));
        assert!(report_markdown(&paper, &[], "x").contains("the paper found 10264 of 25500"));
        let mut grid = Grid::PAPER;
        grid.stiffness = Axis::new(125.0, 1000.0, 3);
        for other in [summary(grid, 9.81), summary(Grid::PAPER, 1.62)] {
            assert_eq!(paper_valid(&other), None);
            let report = report_markdown(&other, &[], "x");
            assert!(!report.contains("paper found"), "{report}");
            assert!(
                report.contains("grid conditions are valid (0.0 %)."),
                "{report}"
            );
        }
    }
}
