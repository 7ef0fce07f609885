//! The batch `map` format, the interface other tools use to call any stance map.
//!
//! Input: CSV with a header row and the columns `apex_height`, `apex_speed`,
//! `touchdown_angle` (rad, SPEC convention) and `stiffness`, optionally `mass`, `leg_length`
//! and `gravity` (defaults 1, 1, 9.81; an empty cell takes the default) and the leg's losses
//! [`LOSS_COLUMNS`] (defaults from [`BatchOptions::losses`]), in any order; other columns are
//! copied through. Output: the input columns, then [`OUTPUT_COLUMNS`]. Cells that
//! are not defined for a row's outcome are empty.
//!
//! Rows are read and written in chunks of bounded size, each chunk evaluated in parallel;
//! output order equals input order and does not depend on the number of threads.

use crate::names::named_enum;
use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::ops::Range;

use csv::StringRecord;
use rayon::prelude::*;

use crate::apex_map::{apex_return_map, apex_return_maps, Step};
use crate::error::SlipError;
use crate::io::rows::{Record, RecordReader};
use crate::io::IoSource;
use crate::model::{ApexState, LiftoffRule, Losses, SlipParams};
use crate::stance::StanceMap;

/// Required input columns.
pub const REQUIRED_COLUMNS: [&str; 4] =
    ["apex_height", "apex_speed", "touchdown_angle", "stiffness"];

/// Optional input columns and their defaults (the paper's `m`, `l0`, `g`).
pub const OPTIONAL_COLUMNS: [(&str, f64); 3] = [
    ("mass", SlipParams::PAPER_MASS),
    ("leg_length", SlipParams::PAPER_LEG_LENGTH),
    ("gravity", SlipParams::PAPER_GRAVITY),
];

/// Optional input columns of the leg's losses and actuation (SPEC §7): `damping` (N·s/m) or
/// `damping_ratio`, `energy_input` (J) and `liftoff` (`rest-length` or `zero-force`). A row's
/// cell replaces the batch's default ([`BatchOptions::losses`]); an empty cell keeps it. A
/// row's `damping` replaces a default `damping_ratio` and the other way round; a row with
/// both is invalid input.
pub const LOSS_COLUMNS: [&str; 4] = ["damping", "damping_ratio", "energy_input", "liftoff"];

/// Columns appended to each row.
pub const OUTPUT_COLUMNS: [&str; 10] = [
    "outcome",
    "next_apex_x",
    "next_apex_height",
    "next_apex_speed",
    "liftoff_vx",
    "liftoff_vy",
    "liftoff_angle",
    "stance_time",
    "max_compression",
    "message",
];

/// Outcome written for a row whose values break a rule (the message says which).
pub const INVALID_INPUT: &str = "invalid_input";
/// Outcome written for a row on which the map failed numerically (the message says how).
pub const FAILED: &str = "error";

named_enum! {
    /// What the batch does with a malformed row (an unparsable number, an empty required
    /// cell, a ragged row, invalid UTF-8).
    #[derive(Default)]
    pub enum OnMalformed as "on_malformed" {
        /// Stop with [`SlipError::MalformedInput`] naming line and column (the default).
        #[default]
        Fail => "fail",
        /// Write the row as [`INVALID_INPUT`] with the line, column and reason in its message,
        /// and go on. The row keeps the header's width: missing fields are empty, extra ones
        /// dropped, invalid UTF-8 replaced by U+FFFD.
        Invalid => "invalid",
    }
}

/// How a batch reads its input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchOptions {
    /// Rows read, evaluated in parallel and written at a time ([`DEFAULT_CHUNK_ROWS`]).
    pub chunk_rows: usize,
    /// What to do with a malformed row.
    pub on_malformed: OnMalformed,
    /// The leg's losses of rows that do not give their own ([`LOSS_COLUMNS`]).
    pub losses: Losses,
}

impl Default for BatchOptions {
    fn default() -> Self {
        BatchOptions {
            chunk_rows: DEFAULT_CHUNK_ROWS,
            on_malformed: OnMalformed::default(),
            losses: Losses::default(),
        }
    }
}

/// Rows per chunk by default: large enough to keep every core busy, small enough for flat
/// memory.
pub const DEFAULT_CHUNK_ROWS: usize = 16_384;

/// One parsed input row: `apex_height, apex_speed, touchdown_angle, stiffness, mass,
/// leg_length, gravity`.
pub type Inputs = [f64; 7];

/// The computed part of one output row.
#[derive(Debug, Clone, PartialEq)]
pub struct RowResult {
    /// An [`crate::Outcome`] name, [`INVALID_INPUT`] or [`FAILED`].
    pub outcome: &'static str,
    /// `next_apex_x` … `max_compression`, in the order of [`OUTPUT_COLUMNS`].
    pub values: [Option<f64>; 8],
    /// Why the row is invalid or failed; empty otherwise.
    pub message: String,
}

impl RowResult {
    /// A row that breaks a rule or is malformed: [`INVALID_INPUT`] with the error as message.
    fn invalid_input(e: &SlipError) -> Self {
        RowResult {
            outcome: INVALID_INPUT,
            values: [None; 8],
            message: e.to_string(),
        }
    }
}

/// Evaluates one row with `map` and the leg's `losses`. Never fails: invalid values (also
/// losses that `map` does not model) become [`INVALID_INPUT`].
pub fn evaluate<M: StanceMap + ?Sized>(map: &M, inputs: &Inputs, losses: &Losses) -> RowResult {
    row_result(
        step_inputs(inputs, losses)
            .and_then(|(params, apex, angle)| apex_return_map(map, &params, &apex, angle)),
    )
}

/// [`evaluate`] on every row of `rows` (inputs and losses), in order, with the stances
/// computed together ([`apex_return_maps`]: the exact map integrates lossless ones in
/// lockstep). The same results.
pub fn evaluate_all<M: StanceMap + ?Sized>(map: &M, rows: &[(Inputs, Losses)]) -> Vec<RowResult> {
    let inputs: Vec<_> = rows
        .iter()
        .map(|(inputs, losses)| step_inputs(inputs, losses))
        .collect();
    let mut valid = Vec::with_capacity(inputs.len());
    valid.extend(inputs.iter().filter_map(|i| i.as_ref().ok().copied()));
    let mut steps = apex_return_maps(map, &valid).into_iter();
    inputs
        .into_iter()
        .map(|i| row_result(i.and_then(|_| steps.next().expect("one step per valid row"))))
        .collect()
}

/// The parameters, apex and touchdown angle of a row.
fn step_inputs(
    inputs: &Inputs,
    losses: &Losses,
) -> Result<(SlipParams, ApexState, f64), SlipError> {
    let [height, speed, angle, stiffness, mass, leg_length, gravity] = *inputs;
    let builder = SlipParams::builder(stiffness)
        .mass(mass)
        .leg_length(leg_length)
        .gravity(gravity);
    let params = losses.apply(builder)?.build()?;
    Ok((params, ApexState::new(height, speed)?, angle))
}

/// The output of a row from its step.
fn row_result(step: Result<Step, SlipError>) -> RowResult {
    match step {
        Ok(step) => {
            let [x, height, speed, vx, vy] =
                super::next_apex_cells(step.next_apex, step.liftoff_velocity);
            RowResult {
                outcome: step.outcome.as_str(),
                values: [
                    x,
                    height,
                    speed,
                    vx,
                    vy,
                    step.stance.liftoff().map(|lo| lo.angle),
                    step.stance.stance_time(),
                    step.stance.max_compression(),
                ],
                message: String::new(),
            }
        }
        // Inputs so large that a result overflows are invalid input too.
        Err(e @ (SlipError::InvalidValue { .. } | SlipError::Overflow { .. })) => {
            RowResult::invalid_input(&e)
        }
        Err(e) => RowResult {
            outcome: FAILED,
            values: [None; 8],
            message: e.to_string(),
        },
    }
}

/// `cell` without surrounding white space; a cell that starts and ends with a visible ASCII
/// character, as numbers do, is returned as it is without looking at its characters.
fn trim(cell: &str) -> &str {
    match cell.as_bytes() {
        [first, .., last] if first.is_ascii_graphic() && last.is_ascii_graphic() => cell,
        _ => cell.trim(),
    }
}

/// Cell `index` of `row` when it is not a plain decimal: empty (`None`), a number in another
/// form, or malformed. Out of line, so that the plain decimals of data files take no call.
#[cold]
#[inline(never)]
fn other_cell(
    rows: &Chunk,
    row: usize,
    index: usize,
    name: &str,
) -> Result<Option<f64>, SlipError> {
    let text = trim(rows.field(row, index));
    if text.is_empty() {
        return Ok(None);
    }
    super::number::parse_f64(text)
        .map(Some)
        .map_err(|_| SlipError::MalformedInput {
            line: rows.rows[row].line,
            column: name.to_string(),
            message: format!("{text:?} is not a number"),
        })
}

/// Where each input column is.
struct Layout {
    required: [usize; 4],
    optional: [Option<usize>; 3],
    losses: [Option<usize>; 4],
}

impl Layout {
    fn from_header(header: &StringRecord) -> Result<Self, SlipError> {
        let malformed = |column: &str, message: String| SlipError::MalformedInput {
            line: 1,
            column: column.to_string(),
            message,
        };
        let find = |name: &str| -> Result<Option<usize>, SlipError> {
            let mut hits = header
                .iter()
                .enumerate()
                .filter(|(_, h)| h.trim() == name)
                .map(|(i, _)| i);
            let first = hits.next();
            if hits.next().is_some() {
                return Err(malformed(name, "column appears more than once".into()));
            }
            Ok(first)
        };
        for name in OUTPUT_COLUMNS {
            if find(name)?.is_some() {
                return Err(malformed(
                    name,
                    "is an output column name; rename or drop it in the input".into(),
                ));
            }
        }
        let mut required = [0; 4];
        for (slot, name) in required.iter_mut().zip(REQUIRED_COLUMNS) {
            *slot = find(name)?.ok_or_else(|| {
                malformed(
                    name,
                    format!(
                        "required column is missing (the header needs {})",
                        REQUIRED_COLUMNS.join(", ")
                    ),
                )
            })?;
        }
        let mut optional = [None; 3];
        for (slot, (name, _)) in optional.iter_mut().zip(OPTIONAL_COLUMNS) {
            *slot = find(name)?;
        }
        let mut losses = [None; 4];
        for (slot, name) in losses.iter_mut().zip(LOSS_COLUMNS) {
            *slot = find(name)?;
        }
        Ok(Layout {
            required,
            optional,
            losses,
        })
    }

    /// The row's inputs and its losses, those it leaves out taken from `defaults`.
    fn parse(
        &self,
        rows: &Chunk,
        row: usize,
        defaults: &Losses,
    ) -> Result<(Inputs, Losses), SlipError> {
        let line = rows.rows[row].line;
        let text = |index: Option<usize>| index.map_or("", |i| trim(rows.field(row, i)));
        // A plain decimal needs no trimming, and its bytes no check of char boundaries.
        let plain = |index: usize| super::number::parse_plain(rows.field_bytes(row, index));
        let cell = |index: usize, name: &str| match plain(index) {
            Some(v) => Ok(Some(v)),
            None => other_cell(rows, row, index, name),
        };
        let loss = |i: usize| self.losses[i].map_or(Ok(None), |index| cell(index, LOSS_COLUMNS[i]));
        let mut losses = *defaults;
        match (loss(0)?, loss(1)?) {
            (None, None) => {}
            (damping, damping_ratio) => {
                (losses.damping, losses.damping_ratio) = (damping, damping_ratio);
            }
        }
        if let Some(e) = loss(2)? {
            losses.energy_input = e;
        }
        let rule = text(self.losses[3]);
        if !rule.is_empty() {
            losses.liftoff =
                rule.parse::<LiftoffRule>()
                    .map_err(|e| SlipError::MalformedInput {
                        line,
                        column: LOSS_COLUMNS[3].to_string(),
                        message: e.to_string(),
                    })?;
        }
        let mut out = [0.0; 7];
        for (i, (&index, name)) in self.required.iter().zip(REQUIRED_COLUMNS).enumerate() {
            // `cell` without its `Result` for the plain decimal: four of every row's cells, where
            // going through `cell` costs about 130 instructions a row (callgrind).
            let value = match plain(index) {
                Some(v) => Some(v),
                None => other_cell(rows, row, index, name)?,
            };
            out[i] = value.ok_or_else(|| SlipError::MalformedInput {
                line,
                column: name.to_string(),
                message: "empty cell in a required column".into(),
            })?;
        }
        for (i, (index, (name, default))) in self.optional.iter().zip(OPTIONAL_COLUMNS).enumerate()
        {
            out[4 + i] = match index {
                Some(index) => cell(*index, name)?.unwrap_or(default),
                None => default,
            };
        }
        Ok((out, losses))
    }
}

/// A field of `line` that is not valid UTF-8.
fn not_utf8(line: u64, field: u64, header: Option<&StringRecord>) -> SlipError {
    SlipError::MalformedInput {
        line,
        column: header
            .and_then(|h| h.get(field as usize))
            .map_or_else(|| format!("#{}", field + 1), str::to_string),
        message: "not valid UTF-8".into(),
    }
}

/// A row of `len` fields under a header of `expected_len`.
fn ragged(line: u64, len: u64, expected_len: u64) -> SlipError {
    SlipError::MalformedInput {
        line,
        column: format!("#{}", len.min(expected_len) + 1),
        message: format!("row has {len} fields but the header has {expected_len}"),
    }
}

/// Input rows of one chunk, each of the header's width.
#[derive(Default)]
struct Chunk {
    /// The header's width.
    width: usize,
    /// Every row's fields joined by commas.
    text: String,
    /// Where each field ends in `text`, `width` per row.
    ends: Vec<usize>,
    rows: Vec<ChunkRow>,
}

struct ChunkRow {
    line: u64,
    /// Where the row starts in `text`.
    start: usize,
    /// A field holds a comma, quote or line break, so the fields must be quoted on output.
    quoted: bool,
    /// What is wrong with the row read leniently; boxed, as it is rare and the row is moved
    /// and read for every row.
    flaw: Option<Box<SlipError>>,
}

impl Chunk {
    fn clear(&mut self) {
        self.text.clear();
        self.ends.clear();
        self.rows.clear();
    }

    fn len(&self) -> usize {
        self.rows.len()
    }

    /// Field `i` of `row`.
    fn field(&self, row: usize, i: usize) -> &str {
        &self.text[self.field_range(row, i)]
    }

    /// The bytes of field `i` of `row`.
    #[inline]
    fn field_bytes(&self, row: usize, i: usize) -> &[u8] {
        &self.text.as_bytes()[self.field_range(row, i)]
    }

    fn field_range(&self, row: usize, i: usize) -> Range<usize> {
        let first = row * self.width;
        let start = if i == 0 {
            self.rows[row].start
        } else {
            self.ends[first + i - 1] + 1
        };
        start..self.ends[first + i]
    }

    /// Appends `record`. Strictly, a ragged row or one that is not UTF-8 is an error; leniently
    /// it is made a row of the header's width (missing fields empty, extra ones dropped,
    /// invalid UTF-8 replaced) with what was wrong with it as its flaw.
    fn push(
        &mut self,
        record: &Record,
        lenient: bool,
        header: &StringRecord,
    ) -> Result<(), SlipError> {
        let (line, fields) = (record.line, record.fields);
        let field = |i: usize| &record.bytes[fields[i].clone()];
        let ragged = (fields.len() != self.width)
            .then(|| ragged(line, fields.len() as u64, self.width as u64));
        let start = self.text.len();
        let mut flaw = None;
        // The common case: a plain line of the right width is the row as written.
        let plain = (record.plain && ragged.is_none())
            .then(|| match record.ascii {
                // SAFETY: ASCII is valid UTF-8.
                true => Some(unsafe { std::str::from_utf8_unchecked(record.bytes) }),
                false => std::str::from_utf8(record.bytes).ok(),
            })
            .flatten();
        if let Some(text) = plain {
            self.text.push_str(text);
            self.ends
                .extend(fields[1..].iter().map(|f| start + f.start - 1));
        } else {
            let not_utf8 = (0..fields.len())
                .find(|&i| std::str::from_utf8(field(i)).is_err())
                .map(|i| not_utf8(line, i as u64, Some(header)));
            // The `csv` crate checks the width before the encoding; the lenient reading looks
            // at the encoding first.
            if lenient {
                flaw = not_utf8.or(ragged).map(Box::new);
            } else if let Some(e) = ragged.or(not_utf8) {
                return Err(e);
            }
            for i in 0..self.width {
                if i > 0 {
                    self.ends.push(self.text.len());
                    self.text.push(',');
                }
                if i < fields.len() {
                    self.text.push_str(&String::from_utf8_lossy(field(i)));
                }
            }
        }
        self.ends.push(self.text.len());
        let row = self.rows.len();
        self.rows.push(ChunkRow {
            line,
            start,
            quoted: false,
            flaw,
        });
        self.rows[row].quoted = !record.plain
            && (0..self.width).any(|i| {
                self.field(row, i)
                    .bytes()
                    .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
            });
        Ok(())
    }

    /// Appends `row`'s fields as the `csv` crate writes them, each followed by a comma.
    fn write_fields(&self, row: usize, out: &mut Vec<u8>) {
        let first = row * self.width;
        if self.rows[row].quoted {
            for i in 0..self.width {
                push_field(out, self.field(row, i).as_bytes());
                out.push(b',');
            }
        } else {
            let end = self.ends[first + self.width - 1];
            out.extend_from_slice(&self.text.as_bytes()[self.rows[row].start..end]);
            out.push(b',');
        }
    }
}

/// Reads the header row.
fn read_header<R: Read>(reader: &mut RecordReader<R>) -> Result<StringRecord, SlipError> {
    let Some(record) = reader.next_record()? else {
        return Ok(StringRecord::new());
    };
    let mut header = StringRecord::new();
    for (i, field) in record.fields.iter().enumerate() {
        let text = std::str::from_utf8(&record.bytes[field.clone()])
            .map_err(|_| not_utf8(record.line, i as u64, None))?;
        header.push_field(text);
    }
    Ok(header)
}

/// Counts of a finished batch.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct BatchSummary {
    /// Rows evaluated by this call.
    pub rows: u64,
    /// Rows per outcome, of those evaluated by this call.
    pub outcomes: BTreeMap<String, u64>,
    /// Rows skipped because an interrupted run had finished them.
    pub resumed_rows: u64,
}

/// Rows formatted by one parallel task.
const ROWS_PER_TASK: usize = 256;

/// Where [`map_chunks`] puts its output.
pub trait BatchSink {
    /// The header row (CSV bytes), before any chunk.
    fn header(&mut self, bytes: &[u8]) -> Result<(), SlipError>;
    /// Chunk `index` (0-based, counting skipped chunks): `rows` rows of CSV bytes, the
    /// concatenation of `pieces`.
    fn chunk(&mut self, index: usize, pieces: &[Vec<u8>], rows: u64) -> Result<(), SlipError>;
}

/// A sink that writes everything to one stream.
struct StreamSink<W, P> {
    out: W,
    progress: P,
    rows: u64,
}

fn write_error(e: impl IoSource) -> SlipError {
    SlipError::io("output", e.into_io())
}

impl<W: Write, P: FnMut(u64)> BatchSink for StreamSink<W, P> {
    fn header(&mut self, bytes: &[u8]) -> Result<(), SlipError> {
        self.out.write_all(bytes).map_err(write_error)
    }

    fn chunk(&mut self, _index: usize, pieces: &[Vec<u8>], rows: u64) -> Result<(), SlipError> {
        for piece in pieces {
            self.out.write_all(piece).map_err(write_error)?;
        }
        self.rows += rows;
        (self.progress)(self.rows);
        Ok(())
    }
}

/// Streams `input` through `map` into `output`, `options.chunk_rows` rows at a time, calling
/// `progress` with the number of rows done after each chunk.
///
/// A malformed header (missing column, no header) stops with [`SlipError::MalformedInput`]
/// naming line and column; so does a malformed row (unparsable number or liftoff rule, ragged
/// row, invalid UTF-8) unless `options.on_malformed` is [`OnMalformed::Invalid`]. Rows
/// already written stay in `output`, so write to an [`super::AtomicFile`] to leave nothing
/// behind.
pub fn map_csv<M, R, W>(
    map: &M,
    input: R,
    output: W,
    options: &BatchOptions,
    progress: impl FnMut(u64),
) -> Result<BatchSummary, SlipError>
where
    M: StanceMap + ?Sized,
    R: Read,
    W: Write,
{
    let mut sink = StreamSink {
        out: output,
        progress,
        rows: 0,
    };
    let summary = map_chunks(map, input, options, 0, &mut sink)?;
    sink.out.flush().map_err(write_error)?;
    Ok(summary)
}

/// The engine of the batch format: reads `input` in chunks of `options.chunk_rows` rows, skips
/// the first `skip_chunks` chunks (already done by an interrupted run), and hands each further
/// chunk's output to `sink`.
///
/// Parsing, evaluation and formatting run in parallel; reading and writing bytes are the only
/// sequential parts, and memory holds one chunk.
pub fn map_chunks<M, R>(
    map: &M,
    input: R,
    options: &BatchOptions,
    skip_chunks: usize,
    sink: &mut dyn BatchSink,
) -> Result<BatchSummary, SlipError>
where
    M: StanceMap + ?Sized,
    R: Read,
{
    let lenient = options.on_malformed == OnMalformed::Invalid;
    let mut reader = RecordReader::new(input);
    let header = read_header(&mut reader)?;
    if header.is_empty() || header.iter().all(|h| h.trim().is_empty()) {
        return Err(SlipError::MalformedInput {
            line: 1,
            column: "-".into(),
            message: "the file is empty or has no header row".into(),
        });
    }
    let layout = Layout::from_header(&header)?;
    let mut head = csv::Writer::from_writer(Vec::new());
    head.write_record(header.iter().chain(OUTPUT_COLUMNS))
        .map_err(write_error)?;
    sink.header(&head.into_inner().map_err(write_error)?)?;
    let chunk_rows = options.chunk_rows.max(1);
    let mut summary = BatchSummary::default();
    let mut outcomes = BTreeMap::<&'static str, u64>::new();
    // Kept from chunk to chunk: reading, evaluating and formatting a chunk allocates nothing
    // once the first chunk has sized them.
    let mut rows = Chunk {
        width: header.len(),
        ..Chunk::default()
    };
    let mut pieces: Vec<Vec<u8>> = Vec::new();
    // Each task's rows per outcome: a handful of outcomes, searched linearly.
    let mut piece_outcomes: Vec<Vec<(&'static str, u64)>> = Vec::new();
    for chunk in 0.. {
        rows.clear();
        while rows.len() < chunk_rows {
            let Some(record) = reader.next_record()? else {
                break;
            };
            rows.push(&record, lenient, &header)?;
        }
        if rows.len() == 0 {
            break;
        }
        let filled = rows.len();
        if chunk < skip_chunks {
            summary.resumed_rows += filled as u64;
            continue;
        }
        let tasks = filled.div_ceil(ROWS_PER_TASK);
        pieces.resize_with(tasks, Vec::new);
        piece_outcomes.resize_with(tasks, Vec::new);
        let rows = &rows;
        let together = map.computes_stances_together();
        pieces
            .par_iter_mut()
            .zip(piece_outcomes.par_iter_mut())
            .enumerate()
            .map(|(task, (bytes, outcomes))| {
                let task = task * ROWS_PER_TASK..((task + 1) * ROWS_PER_TASK).min(filled);
                bytes.clear();
                outcomes.clear();
                // A row's inputs, or its result when that is decided before evaluation.
                let read = |row: usize| match &rows.rows[row].flaw {
                    Some(e) => Ok(Err(RowResult::invalid_input(e))),
                    None => match layout.parse(rows, row, &options.losses) {
                        Ok(input) => Ok(Ok(input)),
                        Err(e) if lenient => Ok(Err(RowResult::invalid_input(&e))),
                        Err(e) => Err(e),
                    },
                };
                let mut write = |row: usize, result: &RowResult| {
                    rows.write_fields(row, bytes);
                    push_result(bytes, result);
                    // By address, not by text: the names are statics, and two statics of one
                    // name would meet in `outcomes`' map below.
                    match outcomes
                        .iter_mut()
                        .find(|(o, _)| std::ptr::eq(*o, result.outcome))
                    {
                        Some((_, n)) => *n += 1,
                        None => outcomes.push((result.outcome, 1)),
                    }
                };
                if !together {
                    for row in task {
                        let result = match read(row)? {
                            Ok((inputs, losses)) => evaluate(map, &inputs, &losses),
                            Err(decided) => decided,
                        };
                        write(row, &result);
                    }
                    return Ok(());
                }
                // The inputs of the rows not decided yet, evaluated together.
                let mut decided = Vec::with_capacity(task.len());
                let mut inputs = Vec::with_capacity(task.len());
                for row in task.clone() {
                    decided.push(read(row)?.map_or_else(Some, |input| {
                        inputs.push(input);
                        None
                    }));
                }
                let mut evaluated = evaluate_all(map, &inputs).into_iter();
                for (row, result) in task.zip(decided) {
                    let result =
                        result.unwrap_or_else(|| evaluated.next().expect("one result per row"));
                    write(row, &result);
                }
                Ok(())
            })
            // The first error in row order, whatever the threads.
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<Result<(), SlipError>>()?;
        for &(outcome, n) in piece_outcomes[..tasks].iter().flatten() {
            *outcomes.entry(outcome).or_default() += n;
        }
        summary.rows += filled as u64;
        sink.chunk(chunk, &pieces[..tasks], filled as u64)?;
    }
    summary.outcomes = outcomes
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    Ok(summary)
}

/// Appends `field` to `out` as the `csv` crate writes it by default: quoted (with quotes
/// doubled) when it holds a comma, a quote or a line break.
fn push_field(out: &mut Vec<u8>, field: &[u8]) {
    if field
        .iter()
        .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
    {
        out.push(b'"');
        for &b in field {
            if b == b'"' {
                out.push(b'"');
            }
            out.push(b);
        }
        out.push(b'"');
    } else {
        out.extend_from_slice(field);
    }
}

/// Appends the computed part of an output row (numbers and outcome names never need quoting)
/// and the line break.
fn push_result(out: &mut Vec<u8>, result: &RowResult) {
    out.extend_from_slice(result.outcome.as_bytes());
    // Shortest representations that round-trip exactly.
    super::number::push_cells(out, &result.values);
    out.push(b',');
    push_field(out, result.message.as_bytes());
    out.push(b'\n');
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stance::StanceResult;
    use proptest::prelude::*;

    /// `map` with its stances gathered for [`StanceMap::liftoffs`] whatever it says.
    struct Together(Box<dyn StanceMap>);

    impl StanceMap for Together {
        fn name(&self) -> &str {
            self.0.name()
        }

        fn models_losses(&self) -> bool {
            self.0.models_losses()
        }

        fn liftoff(
            &self,
            params: &SlipParams,
            touchdown: &crate::model::PolarState,
        ) -> Result<StanceResult, SlipError> {
            self.0.liftoff(params, touchdown)
        }

        fn computes_stances_together(&self) -> bool {
            true
        }
    }

    #[test]
    fn maps_evaluated_row_by_row_write_what_gathered_stances_give() {
        // Outcomes of every kind, invalid rows and a malformed one among them.
        let mut input = String::from("apex_height,apex_speed,touchdown_angle,stiffness,note\n");
        for i in 0..600 {
            let f = f64::from(i);
            input += &format!(
                "{},{},{},{},n{i}\n",
                0.9 + (f * 0.37) % 0.8,
                (f * 1.3) % 9.0 - 0.5,
                (f * 0.11) % 0.9 - 0.2,
                125.0 + (f * 37.0) % 900.0,
            );
        }
        input += "1.2,x,0.2,500,bad\n";
        let options = BatchOptions {
            chunk_rows: 300,
            on_malformed: OnMalformed::Invalid,
            ..BatchOptions::default()
        };
        for name in [
            "geyer",
            "gravity-corrected",
            "gravity-averaged",
            "schwind",
            "damped",
        ] {
            let spec = crate::stance::MethodSpec::from_name(name).unwrap();
            let map = spec.build().unwrap();
            assert!(!map.computes_stances_together(), "{name}");
            let mut row_by_row = Vec::new();
            let summary =
                map_csv(&*map, input.as_bytes(), &mut row_by_row, &options, |_| {}).unwrap();
            assert!(
                summary.outcomes.len() >= 4,
                "{name}: {:?}",
                summary.outcomes
            );
            let together = Together(spec.build().unwrap());
            let mut gathered = Vec::new();
            map_csv(&together, input.as_bytes(), &mut gathered, &options, |_| {}).unwrap();
            assert_eq!(
                String::from_utf8(row_by_row).unwrap(),
                String::from_utf8(gathered).unwrap(),
                "{name}"
            );
        }
    }

    proptest! {
        #[test]
        fn rows_are_written_as_the_csv_crate_writes_them(
            fields in proptest::collection::vec("[a-z ,\"\r\n0-9.é]{0,6}", 1..4),
            message in "[a-z ,\"\n]{0,8}",
            value in proptest::option::of(-1e3f64..1e3),
        ) {
            let mut bytes = Vec::new();
            let mut ranges = Vec::new();
            for field in &fields {
                ranges.push(bytes.len()..bytes.len() + field.len());
                bytes.extend_from_slice(field.as_bytes());
            }
            let record = Record { line: 2, bytes: &bytes, fields: &ranges, plain: false, ascii: false };
            let mut chunk = Chunk { width: fields.len(), ..Chunk::default() };
            chunk.push(&record, false, &StringRecord::from(fields.clone())).unwrap();
            let result = RowResult {
                outcome: "ok",
                values: [value, None, Some(1.5), None, None, None, None, value],
                message: message.clone(),
            };
            let mut ours = Vec::new();
            chunk.write_fields(0, &mut ours);
            push_result(&mut ours, &result);
            let mut w = csv::Writer::from_writer(Vec::new());
            let mut expected: Vec<String> = fields;
            expected.push("ok".into());
            expected.extend(result.values.iter().map(|v| v.map_or(String::new(), |v| v.to_string())));
            expected.push(message);
            w.write_record(&expected).unwrap();
            prop_assert_eq!(String::from_utf8(ours).unwrap(), String::from_utf8(w.into_inner().unwrap()).unwrap());
        }
    }
}
