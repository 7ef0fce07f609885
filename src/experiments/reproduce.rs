//! `slipmap reproduce` and `slipmap merge` as library calls.
//!
//! The grid is cut into chunks of whole neutral-angle triples (so no neutral search is shared
//! between chunks). Each finished chunk is written to `OUT/chunks/` at once, as its rows of
//! `conditions.csv` (`chunk-NNNNN.csv`) and the few numbers the statistics need
//! (`chunk-NNNNN.stats`), so an interrupted run loses at most the chunks in progress:
//! `--resume` checks the chunks there and redoes only the missing or incomplete ones. A shard
//! (`--shard I/N`) computes a contiguous slice of the chunks and stops there; [`merge`]
//! assembles shards. A complete run assembles its chunks into the final files and removes the
//! chunk directory.
//!
//! Assembly streams, in grid order: `conditions.csv` is the chunks' rows concatenated as bytes,
//! and the statistics are two passes over the chunks' statistics input, the first fed as each
//! chunk is assembled, the second over the `.stats` files, so memory holds a few chunks
//! whatever the size of the grid. A run assembles each chunk as soon as the ones before it
//! are in, while it computes the later ones. Because every file is a function of the condition
//! records alone (the timings in `summary.json` aside), resumed, sharded and uninterrupted runs
//! give the same bytes.

use std::collections::BTreeMap;
use std::io::Write;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, PoisonError};
use std::time::Instant;

use rayon::prelude::*;

use serde::{Deserialize, Serialize};

use super::chunks::{chunk_dir_of, common_config, figure_paths};
use super::config::{ConfigFile, StudyConfig};
use super::output::{header_line, push_condition_row, report_markdown, summary_json};
use super::stats::{method_errors, MethodErrors, Parameters, Summary, SummaryBuilder};
use super::study::{Condition, InvalidReason, Study};
use crate::error::SlipError;
use crate::io::checkpoint::{open_chunk_dir, read_manifest, stage_chunk, write_atomic};
use crate::io::{io_error, AtomicFile};

/// Neutral-angle triples per chunk: 64 × 20 = 1280 conditions on the paper's grid, 20 chunks.
pub const CHUNK_TRIPLES: usize = 64;

/// Name of the directory of finished chunks inside the output directory.
pub const CHUNK_DIR: &str = "chunks";

/// One of `count` slices of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The contiguous slice of `total` chunks that `shard` computes (all of them without a
    /// shard); the slices of `0/N … N−1/N` cover every chunk once.
    pub fn slice(shard: Option<Shard>, total: usize) -> std::ops::Range<usize> {
        match shard {
            None => 0..total,
            Some(s) => s.index * total / s.count..(s.index + 1) * total / s.count,
        }
    }
}

impl std::str::FromStr for Shard {
    type Err = SlipError;

    /// Parses `I/N` with `0 ≤ I < N`.
    fn from_str(s: &str) -> Result<Self, SlipError> {
        let bad = |rule: &str| SlipError::InvalidOption {
            name: "shard",
            value: s.to_string(),
            rule: rule.to_string(),
        };
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| bad("must be I/N, e.g. 0/3"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| bad("I must be a whole number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| bad("N must be a whole number"))?;
        if count == 0 || index >= count {
            return Err(bad("needs 0 ≤ I < N"));
        }
        Ok(Shard { index, count })
    }
}

/// How to run.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunOptions {
    /// Continue from the chunks an earlier, interrupted run left in the output directory.
    pub resume: bool,
    /// Compute only this slice and leave its chunks for [`merge`].
    pub shard: Option<Shard>,
}

/// The record of a chunk directory: which study, which chunks belong to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Manifest {
    config: StudyConfig,
    chunk_triples: usize,
    shard: Option<Shard>,
}

/// Seconds per phase of one chunk.
type PhaseTimes = BTreeMap<String, f64>;

/// What a finished call of a chunked run (`reproduce`, `terrain`) produced.
pub struct ChunkedRun<S> {
    /// The results (also in the run's files); `None` for a shard.
    pub summary: Option<S>,
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// Chunks computed by this call (not resumed or merged).
    pub computed_chunks: usize,
}

/// What a finished [`reproduce`] or [`merge`] produced: the statistics of `summary.json`.
pub type Reproduction = ChunkedRun<Summary>;

fn write_file(path: PathBuf, bytes: &[u8]) -> Result<PathBuf, SlipError> {
    write_atomic(&path, bytes)?;
    Ok(path)
}

fn chunk_count(study: &Study) -> usize {
    study.grid.neutral_len().div_ceil(CHUNK_TRIPLES)
}

fn chunk_range(study: &Study, chunk: usize) -> std::ops::Range<usize> {
    let per = CHUNK_TRIPLES * study.grid.relative_angle.count;
    chunk * per..((chunk + 1) * per).min(study.grid.len())
}

fn chunk_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("chunk-{chunk:05}.csv"))
}

fn timing_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("chunk-{chunk:05}.timing.json"))
}

fn stats_path(dir: &Path, chunk: usize) -> PathBuf {
    dir.join(format!("chunk-{chunk:05}.stats"))
}

/// First bytes of a `.stats` file (the format's version).
const STATS_MAGIC: &[u8; 8] = b"SLIPST01";

/// A chunk's statistics input: the magic, the first condition index, the number of conditions
/// and of methods (u64 little-endian each), then per condition one byte, `0` when valid or
/// `1 + i` for reason `InvalidReason::ALL[i]`, and for a valid one per method a byte of how
/// many of `PE_ap`, `PE_lov` follow (0: the method failed; 3: none, the method was not
/// evaluated) and those values (f64 LE).
fn encode_stats(conditions: &[Condition], methods: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(32 + conditions.len() * (1 + 17 * methods));
    out.extend_from_slice(STATS_MAGIC);
    let first = conditions.first().map_or(0, |c| c.index);
    for n in [first, conditions.len(), methods] {
        out.extend_from_slice(&(n as u64).to_le_bytes());
    }
    for c in conditions {
        let Some(reason) = c.invalid else {
            out.push(0);
            for e in method_errors(c) {
                match e {
                    MethodErrors::Failed => out.push(0),
                    MethodErrors::NotEvaluated => out.push(3),
                    MethodErrors::Reached(ap, lov) => {
                        out.push(1 + u8::from(lov.is_some()));
                        out.extend_from_slice(&ap.to_le_bytes());
                        lov.inspect(|v| out.extend_from_slice(&v.to_le_bytes()));
                    }
                }
            }
            continue;
        };
        let code = InvalidReason::ALL.iter().position(|&r| r == reason);
        out.push(1 + code.expect("every reason is in ALL") as u8);
    }
    out
}

/// Calls `each(index, invalid, errors)` for every condition of a `.stats` file, which must hold
/// exactly the conditions `range` with `methods` methods each.
fn decode_stats(
    bytes: &[u8],
    range: std::ops::Range<usize>,
    methods: usize,
    mut each: impl FnMut(usize, Option<InvalidReason>, &[MethodErrors]),
) -> Result<(), &'static str> {
    const BAD: &str = "is incomplete or not a statistics file of this study";
    struct Cursor<'a>(&'a [u8]);
    impl Cursor<'_> {
        fn take<const N: usize>(&mut self) -> Result<[u8; N], &'static str> {
            let (head, tail) = self.0.split_first_chunk::<N>().ok_or(BAD)?;
            self.0 = tail;
            Ok(*head)
        }
        fn word(&mut self) -> Result<u64, &'static str> {
            self.take().map(u64::from_le_bytes)
        }
        fn value(&mut self) -> Result<f64, &'static str> {
            self.take().map(f64::from_le_bytes)
        }
        fn byte(&mut self) -> Result<u8, &'static str> {
            self.take::<1>().map(|[b]| b)
        }
    }
    let mut cursor = Cursor(bytes.strip_prefix(STATS_MAGIC).ok_or(BAD)?);
    let head = [cursor.word()?, cursor.word()?, cursor.word()?];
    if head != [range.start as u64, range.len() as u64, methods as u64] {
        return Err(BAD);
    }
    let mut errors = Vec::with_capacity(methods);
    for index in range {
        let code = cursor.byte()? as usize;
        if code > 0 {
            let reason = *InvalidReason::ALL.get(code - 1).ok_or(BAD)?;
            each(index, Some(reason), &[]);
            continue;
        }
        errors.clear();
        for _ in 0..methods {
            errors.push(match cursor.byte()? {
                0 => MethodErrors::Failed,
                1 => MethodErrors::Reached(cursor.value()?, None),
                2 => MethodErrors::Reached(cursor.value()?, Some(cursor.value()?)),
                3 => MethodErrors::NotEvaluated,
                _ => return Err(BAD),
            });
        }
        each(index, None, &errors);
    }
    if cursor.0.is_empty() {
        Ok(())
    } else {
        Err(BAD)
    }
}

fn read(path: &Path) -> Result<Vec<u8>, SlipError> {
    std::fs::read(path).map_err(|e| io_error(path, e))
}

/// Chunk `chunk` in `dir`, checked: its CSV (from `header` on), its `.stats` file and its
/// phase times ([`read_times`]). The `.stats` file must hold exactly this chunk's conditions and the CSV start with `header` and
/// have one line per condition. Chunks are written without a sync, so this is what tells a
/// chunk cut short by a crash of the machine from a finished one.
fn read_chunk(
    dir: &Path,
    study: &Study,
    chunk: usize,
    header: &[u8],
    methods: usize,
) -> Result<ChunkFiles, SlipError> {
    let range = chunk_range(study, chunk);
    let stats_file = stats_path(dir, chunk);
    let stats = read(&stats_file)?;
    decode_stats(&stats, range.clone(), methods, |_, _, _| {})
        .map_err(|e| io_error(&stats_file, e))?;
    let path = chunk_path(dir, chunk);
    let csv = read(&path)?;
    if !csv.starts_with(header)
        || count_lines(&csv) != range.len() + 1
        || csv.last() != Some(&b'\n')
    {
        return Err(io_error(
            &path,
            "does not hold this chunk of this study, or is incomplete",
        ));
    }
    Ok(ChunkFiles {
        csv,
        stats,
        times: read_times(dir, chunk),
    })
}

/// The number of line ends in `bytes`, counted in blocks whose count fits in a byte (which the
/// compiler vectorises).
fn count_lines(bytes: &[u8]) -> usize {
    bytes
        .chunks(255)
        .map(|block| block.iter().map(|&b| u8::from(b == b'\n')).sum::<u8>() as usize)
        .sum()
}

fn method_names(config: &StudyConfig) -> Vec<String> {
    config.methods.iter().map(|m| m.name.clone()).collect()
}

/// The study's parameters as the summary records them.
fn parameters(config: &StudyConfig) -> Parameters {
    let p = &config.parameters;
    Parameters {
        mass: p.mass,
        leg_length: p.leg_length,
        gravity: p.gravity,
        validity: config.validity,
    }
}

/// The summary of finished `conditions` under `config`, with the given phase timings.
pub fn summarize(
    config: &StudyConfig,
    conditions: &[Condition],
    timing_s: BTreeMap<String, f64>,
) -> Summary {
    Summary::from_conditions(
        &config.grid,
        parameters(config),
        &method_names(config),
        conditions,
        timing_s,
    )
}

/// Chunks held in memory at most while they wait for the ones before them to be assembled;
/// beyond that a waiting chunk is read back from its files at its turn, so that memory stays
/// flat whatever order the chunks finish in.
const HELD_CHUNKS: usize = 8;

/// Bytes reserved per row of `conditions.csv` (rows of the paper's study are about 400).
const ROW_BYTES: usize = 448;

/// A chunk's files: its CSV (from the header on), its `.stats` bytes and its phase times.
struct ChunkFiles {
    csv: Vec<u8>,
    stats: Vec<u8>,
    times: PhaseTimes,
}

/// The phase times of chunk `chunk` in `dir`; none when its file is missing or unreadable
/// (they only inform `timing_s`).
fn read_times(dir: &Path, chunk: usize) -> PhaseTimes {
    std::fs::read_to_string(timing_path(dir, chunk))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default()
}

/// A chunk that waits for the ones before it: in memory, or on disk, to be read at its turn.
enum Waiting {
    Held(ChunkFiles),
    OnDisk,
}

/// What the chunks of a run are handed to, one at a time.
struct RunState<'a> {
    on_chunk: &'a mut (dyn FnMut(usize) + Send),
    /// Chunks computed by this run.
    computed: usize,
    /// The final files, fed in grid order while the run goes on; `None` for a shard.
    assembly: Option<Assembly>,
    /// Finished chunks that come after the next one to assemble.
    waiting: BTreeMap<usize, Waiting>,
}

impl RunState<'_> {
    /// Chunk `chunk` of `dir` is finished, its files in hand: assembles it and every waiting
    /// one that follows it in grid order. Beyond [`HELD_CHUNKS`] waiting, its files are dropped
    /// and read again at its turn.
    fn finished(
        &mut self,
        dir: &Path,
        study: &Study,
        chunk: usize,
        files: ChunkFiles,
    ) -> Result<(), SlipError> {
        let Some(assembly) = &mut self.assembly else {
            return Ok(());
        };
        let held = self
            .waiting
            .values()
            .filter(|w| matches!(w, Waiting::Held(_)))
            .count();
        let waiting = if held < HELD_CHUNKS || chunk == assembly.chunks() {
            Waiting::Held(files)
        } else {
            Waiting::OnDisk
        };
        self.waiting.insert(chunk, waiting);
        while let Some(next) = self.waiting.remove(&assembly.chunks()) {
            let files = match next {
                Waiting::Held(files) => files,
                Waiting::OnDisk => {
                    let (header, methods) = (&assembly.header, assembly.methods);
                    read_chunk(dir, study, assembly.chunks(), header, methods)?
                }
            };
            assembly.add(study, dir, &files)?;
        }
        Ok(())
    }
}

/// Runs the study of `config` into `out_dir`: its chunks, and then (unless a shard) the final
/// `conditions.csv`, `summary.json`, figures, `report.md` and `study.toml` (the configuration,
/// which `slipmap reproduce --config study.toml` reruns). `progress` receives units of
/// [`Study::work`]; `on_chunk` is called after each chunk is safely on disk, one call at a
/// time, in the order the chunks finish (they run in parallel).
pub fn reproduce(
    config: &StudyConfig,
    out_dir: &Path,
    options: RunOptions,
    progress: &(dyn Fn(u64) + Sync),
    on_chunk: &mut (dyn FnMut(usize) + Send),
) -> Result<Reproduction, SlipError> {
    let study = config.study()?;
    let dir = out_dir.join(CHUNK_DIR);
    let manifest = Manifest {
        config: config.clone(),
        chunk_triples: CHUNK_TRIPLES,
        shard: options.shard,
    };
    let resumed = open_chunk_dir(&dir, &manifest, options.resume, "configuration or shard")?;
    let names = method_names(config);
    let header = header_line(&names, config.grid.is_damped());
    // A complete run writes conditions.csv as its chunks finish, under a temporary name in
    // the chunk directory: what a killed run leaves there is cleared with the chunks.
    let assembly = match options.shard {
        Some(_) => None,
        None => {
            let csv = AtomicFile::create_in(out_dir.join("conditions.csv"), &dir)?;
            Some(Assembly::new(config, csv)?)
        }
    };
    // Chunks run in parallel as well as within themselves, so that no core waits at the end
    // of a chunk's phases, and are handed out in grid order, so that few wait to be
    // assembled. A chunk's files are written in parallel and put in place and reported under
    // the lock, and none after `on_chunk` panics: what is on disk then is what a kill at that
    // moment would leave (the chunks reported so far, each complete).
    let stopped = AtomicBool::new(false);
    let state = Mutex::new(RunState {
        on_chunk,
        computed: 0,
        assembly,
        waiting: BTreeMap::new(),
    });
    let lock = || state.lock().unwrap_or_else(PoisonError::into_inner);
    let slice: Vec<usize> = Shard::slice(options.shard, chunk_count(&study)).collect();
    slice.into_iter().par_bridge().try_for_each(|chunk| {
        if stopped.load(Ordering::Relaxed) {
            return Ok(());
        }
        if resumed {
            // A chunk found on disk and checked is handed on as read, not read again.
            if let Ok(files) = read_chunk(&dir, &study, chunk, &header, names.len()) {
                progress(study.work(&chunk_range(&study, chunk)));
                return lock().finished(&dir, &study, chunk, files);
            }
        }
        let (conditions, timing) = study.run(chunk_range(&study, chunk), progress)?;
        let mut times = PhaseTimes::new();
        times.insert("neutral_angles".into(), timing.neutral);
        times.insert("truth".into(), timing.truth);
        for (name, t) in names.iter().zip(&timing.methods) {
            times.insert(format!("method_{name}"), *t);
        }
        let timing = serde_json::to_string(&times).expect("timings serialize");
        let stats = encode_stats(&conditions, names.len());
        // Formatted straight into the chunk's buffer (chunks already run in parallel).
        let mut csv = Vec::with_capacity(header.len() + conditions.len() * ROW_BYTES);
        csv.extend_from_slice(&header);
        for c in &conditions {
            push_condition_row(&mut csv, c, config.grid.is_damped());
        }
        let staged = [
            stage_chunk(&timing_path(&dir, chunk), timing.as_bytes())?,
            stage_chunk(&stats_path(&dir, chunk), &stats)?,
            stage_chunk(&chunk_path(&dir, chunk), &csv)?,
        ];
        let mut state = lock();
        if stopped.load(Ordering::Relaxed) {
            return Ok(());
        }
        // The conditions last: a chunk counts as done once they are there (and check out).
        for file in staged {
            file.commit_without_sync()?;
        }
        state.computed += 1;
        if let Err(panic) = catch_unwind(AssertUnwindSafe(|| (state.on_chunk)(chunk))) {
            stopped.store(true, Ordering::Relaxed);
            resume_unwind(panic);
        }
        let files = ChunkFiles { csv, stats, times };
        state.finished(&dir, &study, chunk, files)
    })?;
    let state = state.into_inner().unwrap_or_else(PoisonError::into_inner);
    let Some(assembly) = state.assembly else {
        return Ok(Reproduction {
            summary: None,
            files: vec![dir],
            computed_chunks: state.computed,
        });
    };
    let mut done = assembly.finish(config, &study, out_dir)?;
    std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    done.computed_chunks = state.computed;
    Ok(done)
}

/// Combines the chunk directories of shards (`DIR/chunks`, or the chunk directories
/// themselves) into the final files in `out_dir`, exactly as a single run would have written
/// them. Errors when the shards are of different studies or chunks are missing.
pub fn merge(dirs: &[PathBuf], out_dir: &Path) -> Result<Reproduction, SlipError> {
    let chunk_dirs: Vec<PathBuf> = dirs.iter().map(|d| chunk_dir_of(d)).collect();
    let config = common_config(&chunk_dirs, "study configuration", |d| {
        let m: Manifest = read_manifest(d)?.ok_or_else(|| {
            io_error(d, "no manifest.json: not the output of `reproduce --shard`")
        })?;
        if m.chunk_triples != CHUNK_TRIPLES {
            return Err(io_error(d, "written by a version with another chunk size"));
        }
        Ok(m.config)
    })?;
    let study = config.study()?;
    std::fs::create_dir_all(out_dir).map_err(|e| io_error(out_dir, e))?;
    let mut assembly = Assembly::new(&config, AtomicFile::create(out_dir.join("conditions.csv"))?)?;
    // The chunks are read and checked a few at a time in parallel, and assembled in order.
    let chunks = chunk_count(&study);
    let window = 2 * rayon::current_num_threads();
    for first in (0..chunks).step_by(window) {
        let read: Vec<Result<_, SlipError>> = (first..(first + window).min(chunks))
            .into_par_iter()
            .map(|chunk| {
                let found = chunk_dirs.iter().find(|d| chunk_path(d, chunk).exists());
                let dir = found.ok_or_else(|| {
                    io_error(
                        &chunk_path(Path::new("<shards>"), chunk),
                        "missing: no shard directory holds this chunk",
                    )
                })?;
                let (header, methods) = (&assembly.header, assembly.methods);
                Ok((dir, read_chunk(dir, &study, chunk, header, methods)?))
            })
            .collect();
        // The first error in grid order, whichever thread met it first.
        for read in read {
            let (dir, files) = read?;
            assembly.add(&study, dir, &files)?;
        }
    }
    assembly.finish(&config, &study, out_dir)
}

/// Decodes the `.stats` file of chunk `chunk` in `dir` (see [`decode_stats`]).
fn for_each_stat(
    dir: &Path,
    study: &Study,
    chunk: usize,
    methods: usize,
    each: impl FnMut(usize, Option<InvalidReason>, &[MethodErrors]),
) -> Result<(), SlipError> {
    let path = stats_path(dir, chunk);
    decode_stats(&read(&path)?, chunk_range(study, chunk), methods, each)
        .map_err(|e| io_error(&path, e))
}

/// The final files of a study, built from its chunks fed in grid order: each chunk's rows
/// are appended to `conditions.csv` and its conditions summed into the statistics' first pass
/// as it comes, so that memory holds no more than a chunk, and a run assembles its chunks
/// while it computes the later ones.
struct Assembly {
    header: Vec<u8>,
    methods: usize,
    builder: SummaryBuilder,
    csv: AtomicFile,
    timing_s: BTreeMap<String, f64>,
    /// The directory of each chunk added, whose `.stats` the second pass reads again.
    sources: Vec<PathBuf>,
}

impl Assembly {
    /// An empty assembly of `config`'s study into `csv` (the temporary `conditions.csv`).
    fn new(config: &StudyConfig, mut csv: AtomicFile) -> Result<Self, SlipError> {
        let names = method_names(config);
        let header = header_line(&names, config.grid.is_damped());
        csv.write_all(&header)
            .map_err(|e| io_error(csv.destination(), e))?;
        Ok(Assembly {
            header,
            methods: names.len(),
            builder: SummaryBuilder::new(&config.grid, parameters(config), &names),
            csv,
            timing_s: BTreeMap::new(),
            sources: Vec::new(),
        })
    }

    /// Number of chunks added: the next to add is this one.
    fn chunks(&self) -> usize {
        self.sources.len()
    }

    /// Adds the next chunk, read from or written to `dir`.
    fn add(&mut self, study: &Study, dir: &Path, files: &ChunkFiles) -> Result<(), SlipError> {
        let chunk = self.chunks();
        self.csv
            .write_all(&files.csv[self.header.len()..])
            .map_err(|e| io_error(self.csv.destination(), e))?;
        let builder = &mut self.builder;
        decode_stats(
            &files.stats,
            chunk_range(study, chunk),
            self.methods,
            |i, invalid, errors| builder.add(i, invalid, errors.iter().copied()),
        )
        .map_err(|e| io_error(&stats_path(dir, chunk), e))?;
        for (phase, t) in &files.times {
            *self.timing_s.entry(phase.clone()).or_insert(0.0) += t;
        }
        self.sources.push(dir.to_path_buf());
        Ok(())
    }

    /// The statistics' second pass over the chunks' `.stats` files, then the remaining
    /// files into `out_dir`.
    fn finish(
        self,
        config: &StudyConfig,
        study: &Study,
        out_dir: &Path,
    ) -> Result<Reproduction, SlipError> {
        let Assembly {
            methods,
            mut builder,
            mut csv,
            mut timing_s,
            sources,
            ..
        } = self;
        let clock = Instant::now();
        builder.end_first_pass();
        for (chunk, dir) in sources.iter().enumerate() {
            for_each_stat(dir, study, chunk, methods, |i, invalid, errors| {
                if invalid.is_none() {
                    builder.add_deviations(i, errors.iter().copied());
                }
            })?;
        }
        let mut summary = builder.finish(BTreeMap::new());
        timing_s.insert("statistics".into(), clock.elapsed().as_secs_f64());
        let clock = Instant::now();
        let csv_path = csv.destination().to_path_buf();
        // conditions.csv is complete: its sync (the longest, the file is large) waits for the
        // disk on a thread of its own while the figures are drawn.
        let (committed, figures) = std::thread::scope(|scope| {
            let committed = scope.spawn(move || {
                csv.flush().map_err(|e| io_error(csv.destination(), e))?;
                csv.commit()
            });
            let figures = render_figures(config, study, &summary, out_dir);
            (
                committed.join().expect("the commit does not panic"),
                figures,
            )
        });
        let figures = figures?;
        committed?;
        timing_s.insert("figures".into(), clock.elapsed().as_secs_f64());
        let computed: f64 = timing_s.values().sum();
        timing_s.insert("total".into(), computed);
        summary.timing_s = timing_s;
        // The report names the command that reruns this study from its own files, whatever
        // argv produced it (a single run, a resumed one or merged shards).
        let command = config.rerun_command(
            "slipmap reproduce   # or: cargo run --release -- reproduce",
            "slipmap reproduce --config study.toml",
        );
        let mut files = figure_paths(out_dir, figures.iter().map(|(stem, _)| stem));
        files.push(csv_path);
        let texts = [
            ("summary.json", summary_json(&summary)),
            ("study.toml", config.to_toml()),
            ("report.md", report_markdown(&summary, &figures, command)),
        ];
        // Written and synced at once, so that the disk waits overlap.
        let written: Vec<Result<PathBuf, SlipError>> = std::thread::scope(|scope| {
            let writers: Vec<_> = texts
                .iter()
                .map(|(name, text)| {
                    scope.spawn(move || write_file(out_dir.join(name), text.as_bytes()))
                })
                .collect();
            writers
                .into_iter()
                .map(|w| w.join().expect("writing a file does not panic"))
                .collect()
        });
        for path in written {
            files.push(path?);
        }
        Ok(Reproduction {
            summary: Some(summary),
            files,
            computed_chunks: 0,
        })
    }
}

/// Draws the study's figures into `out_dir` and returns their `(stem, caption)` pairs; none
/// without the `figures` feature (the study writes its tables and report only).
#[cfg(feature = "figures")]
fn render_figures(
    config: &StudyConfig,
    study: &Study,
    summary: &Summary,
    out_dir: &Path,
) -> Result<Vec<(String, String)>, SlipError> {
    use crate::stance::MethodSpec;
    let example = study.stride_example(&config.example)?;
    // The maps that are not the paper's get figures of their own beside the paper's.
    let new_methods: Vec<String> = config
        .methods
        .iter()
        .filter(|m| {
            matches!(
                m.spec,
                MethodSpec::GravityAveraged(_) | MethodSpec::Damped(_)
            )
        })
        .map(|m| m.name.clone())
        .collect();
    super::figures::render_all(summary, example.as_ref(), &new_methods, out_dir)
}

#[cfg(not(feature = "figures"))]
fn render_figures(
    _: &StudyConfig,
    _: &Study,
    _: &Summary,
    _: &Path,
) -> Result<Vec<(String, String)>, SlipError> {
    Ok(Vec::new())
}
