//! A bounded load test of `slipmap serve` on loopback: requests per second on the one-stride
//! endpoint (the page's request: four maps, 80 samples per path) and on the two grid endpoints
//! (a viability grid of the page's default size, a smaller stable region) over kept-alive
//! connections, with malformed and oversized requests mixed in, the server's resident memory
//! before and after, and a check that every answer is the expected one.
//!
//! `cargo bench --bench serve_load [-- REQUESTS CONNECTIONS]` (default 4000 stride requests over
//! 4 connections, a twentieth of that of viability grids and a hundredth of stable regions, each
//! in two rounds to show that memory stays flat). Only 127.0.0.1 is contacted.

#[path = "../tests/http_client/mod.rs"]
mod http_client;

use std::time::Instant;

use http_client::{Connection, Server};

const STRIDE: &str = r#"{"condition": {"setup": {"apex_height": 1.2, "apex_speed": 4,
  "stiffness": 500, "mass": 1, "leg_length": 1, "gravity": 9.81}, "touchdown_angle": 0.2,
  "angle_from": "neutral", "methods": ["geyer", "gravity-corrected", "schwind",
  "gravity-averaged"]}, "samples": 80}"#;
const SETUP: &str = r#""setup": {"apex_height": 1.2, "apex_speed": 4, "stiffness": 500,
  "mass": 1, "leg_length": 1, "gravity": 9.81}"#;
/// The page's default viability grid: 60 apex heights × 41 touchdown angles, one step each.
const VIABILITY_GRID: &str = r#""state": {"min": 0.1, "max": 0.995, "count": 60},
  "touchdown_angle": {"min": 0, "max": 0.6, "count": 41}"#;
/// A stable region of 12 stiffnesses × 16 touchdown angles, each a fixed-point search and a
/// survival count of 24 strides (the page's default grid is 19 × 41).
const STABLE_REGION_GRID: &str = r#""stiffness": {"min": 200, "max": 2000, "count": 12},
  "touchdown_angle": {"min": 0, "max": 0.6, "count": 16}, "survival_limit": 24"#;

/// One endpoint under load: its path, its request and how many per round (per 4000 strides).
struct Load {
    path: &'static str,
    body: String,
    per_4000: usize,
}

/// Every this many requests a connection sends a malformed one (answered 400, kept alive).
const MALFORMED_EVERY: usize = 10;

/// Resident memory of a process (kB), from /proc.
fn rss_kb(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}

/// CPU time the process has used (s), user and system, from /proc (clock ticks of 1/100 s).
fn cpu_seconds(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    // Fields after the command name, which is in parentheses and may hold spaces.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of the line: 11 and 12 after the name.
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}

#[derive(Default)]
struct Tally {
    ok: usize,
    malformed_400: usize,
    oversized_413: usize,
    wrong: Vec<String>,
}

/// One round: `requests` spread over `connections` threads, each on its own connection;
/// each thread also sends one oversized request on a fresh connection.
fn round(
    server: &Server,
    load: &Load,
    requests: usize,
    connections: usize,
    expected: &str,
) -> (Tally, f64) {
    let start = Instant::now();
    let tallies: Vec<Tally> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..connections)
            .map(|c| {
                scope.spawn(move || {
                    let mut tally = Tally::default();
                    let mut conn = Connection::open(server.address).unwrap();
                    let share = requests / connections + usize::from(c < requests % connections);
                    for i in 0..share {
                        let malformed = i % MALFORMED_EVERY == MALFORMED_EVERY - 1;
                        let body = if malformed {
                            &load.body[..40]
                        } else {
                            &load.body
                        };
                        match conn.request("POST", load.path, body.as_bytes()) {
                            Ok((200, text)) if !malformed && text == expected => tally.ok += 1,
                            Ok((400, _)) if malformed => tally.malformed_400 += 1,
                            other => tally.wrong.push(format!("{other:?}")),
                        }
                    }
                    let huge = format!("{{\"pad\": \"{}\"}}", "x".repeat(64 << 10));
                    match Connection::open(server.address)
                        .and_then(|mut c| c.request("POST", load.path, huge.as_bytes()))
                    {
                        Ok((413, _)) => tally.oversized_413 += 1,
                        other => tally.wrong.push(format!("oversized: {other:?}")),
                    }
                    tally
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let seconds = start.elapsed().as_secs_f64();
    let mut all = Tally::default();
    for t in tallies {
        all.ok += t.ok;
        all.malformed_400 += t.malformed_400;
        all.oversized_413 += t.oversized_413;
        all.wrong.extend(t.wrong);
    }
    (all, seconds)
}

fn main() {
    // `cargo bench` passes `--bench`; the numbers, when given, come first.
    let numbers: Vec<usize> = std::env::args().filter_map(|a| a.parse().ok()).collect();
    let requests = numbers.first().copied().unwrap_or(4000).clamp(1, 100_000);
    let connections = numbers.get(1).copied().unwrap_or(4).clamp(1, 64);
    let server = Server::start(env!("CARGO_BIN_EXE_slipmap"), &[]);
    let loads = [
        Load {
            path: "/api/stride",
            body: STRIDE.to_string(),
            per_4000: 4000,
        },
        Load {
            path: "/api/viability",
            body: format!("{{{SETUP}, {VIABILITY_GRID}}}"),
            per_4000: 200,
        },
        Load {
            path: "/api/stable-region",
            body: format!("{{{SETUP}, {STABLE_REGION_GRID}}}"),
            per_4000: 40,
        },
    ];
    println!(
        "slipmap serve on {} over {connections} connections, one request in {MALFORMED_EVERY} \
         malformed, one oversized (64 KiB) per connection and round",
        server.address
    );
    for load in &loads {
        let (status, expected) = server.request("POST", load.path, load.body.as_bytes());
        assert_eq!(status, 200, "{expected}");
        let count = (requests * load.per_4000 / 4000).max(connections);
        println!(
            "{}: {count} requests per round; resident memory after the first: {} kB",
            load.path,
            rss_kb(server.pid())
        );
        for r in 1..=2 {
            let cpu = cpu_seconds(server.pid());
            let (tally, seconds) = round(&server, load, count, connections, &expected);
            let cpu = cpu_seconds(server.pid()) - cpu;
            println!(
                "  round {r}: {} ok (identical answers) in {seconds:.2} s = {:.1} requests/s, \
                 server CPU {:.2} ms per request; {} malformed -> 400, {} oversized -> 413, {} \
                 unexpected; resident {} kB",
                tally.ok,
                tally.ok as f64 / seconds,
                1000.0 * cpu / (tally.ok + tally.malformed_400 + tally.oversized_413) as f64,
                tally.malformed_400,
                tally.oversized_413,
                tally.wrong.len(),
                rss_kb(server.pid())
            );
            for w in tally.wrong.iter().take(5) {
                println!("    unexpected: {w}");
            }
        }
    }
    let (status, _) = server.request("GET", "/api/info", b"");
    println!("after the load: GET /api/info -> {status}");
}
