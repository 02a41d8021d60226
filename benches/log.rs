//! Criterion benchmarks for the `log` stage: a 1200 s run at 100 Hz (120 001 samples, 4
//! actuators, 4 loops, all topics including the 10 Hz wave profile) of synthetic samples,
//! without a log (`NullObserver`, the baseline) and with the MCAP log written to a file.
//! The difference is the cost of logging (target ≤ 1 s); the file size is printed once
//! (target ≤ 40 MB).
//!
//! `cargo bench --bench log`
//!
//! Measured 2026-12-13 on the shared 2-core project machine (load average 8–9, so wall
//! times are inflated), old and new binaries back to back: old (the `mcap` crate's writer,
//! plain numbers) no log 0.20 s, with the log 4.60 s, file 62.3 MB; new no log 0.20 s, with
//! the log 3.13 s (writer thread) and 2.80 s (no writer thread: on a loaded machine the
//! thread only competes for the same cores), file 55.1 MB (28.8 MB logging every 2nd
//! step, 61.9 MB with the plain number layout). See `src/log/mod.rs` ("Size and speed").
//!
//! 2026-12-13 23:05 UTC, machine lightly loaded (load average 1–2): no log
//! 86 ms; default (writer thread) 0.82 s; no writer thread 1.17 s; `lazy2` match finder
//! 3.42 s, file 46.7 MB (default 55.1 MB; the default layout's files are byte-identical to those of
//! the writer before the match-finder option).

use criterion::{criterion_group, criterion_main, Criterion};
use ridecontrol::log::{synthetic, LogOptions, McapLogger};
use ridecontrol::sim::{NullObserver, Observer};
use std::collections::BTreeMap;
use std::hint::black_box;

const DT_S: f64 = 0.01;
const DURATION_S: f64 = 1200.0;

fn steps() -> u64 {
    (DURATION_S / DT_S).round() as u64
}

fn run(observer: &mut dyn Observer) {
    for k in 0..=steps() {
        let s = synthetic::sample(k, DT_S);
        observer.record(black_box(&s)).unwrap();
    }
    observer.finish(None).unwrap();
}

fn log_to_file(dir: &std::path::Path, options: LogOptions) -> u64 {
    let path = dir.join("bench.mcap");
    let info = synthetic::run_info(DURATION_S, DT_S, 1);
    let mut log = McapLogger::create(&path, true, &info, &synthetic::scene(), options).unwrap();
    run(&mut log);
    log.close(&BTreeMap::new()).unwrap();
    std::fs::metadata(&path).unwrap().len()
}

fn inline() -> LogOptions {
    LogOptions {
        compression_threads: 0,
        ..LogOptions::default()
    }
}

fn lazy() -> LogOptions {
    LogOptions {
        lazy_match_finder: true,
        ..LogOptions::default()
    }
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    for (name, opts) in [
        (
            "default (zstd 1, writer thread, aligned)",
            LogOptions::default(),
        ),
        (
            "unaligned numbers",
            LogOptions {
                aligned: false,
                ..LogOptions::default()
            },
        ),
        ("lazy2 match finder", lazy()),
        (
            "log every 2nd step",
            LogOptions {
                log_every: 2,
                ..LogOptions::default()
            },
        ),
    ] {
        let size = log_to_file(dir.path(), opts);
        eprintln!("log file size, {name}: {:.1} MB", size as f64 / 1e6);
    }
    let mut g = c.benchmark_group("log_1200s_100hz");
    g.sample_size(10);
    g.bench_function("no log (NullObserver)", |b| {
        b.iter(|| run(&mut NullObserver))
    });
    g.bench_function("mcap log to file", |b| {
        b.iter(|| log_to_file(dir.path(), LogOptions::default()))
    });
    g.bench_function("mcap log to file, no writer thread", |b| {
        b.iter(|| log_to_file(dir.path(), inline()))
    });
    g.bench_function("mcap log to file, lazy2 match finder", |b| {
        b.iter(|| log_to_file(dir.path(), lazy()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
