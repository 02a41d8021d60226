//! # MCAP logging
//!
//! An MCAP observer of simulation runs, for Foxglove-type viewers (Foxglove, Lichtblick,
//! PlotJuggler): [`McapLogger`] implements [`crate::sim::Observer`] and writes JSON messages
//! with `jsonschema` schemas, zstd-compressed, with summary, chunk, message, metadata and
//! attachment indexes. The file is written by the logger's own MCAP writer (`mcap_out`:
//! chunks built in memory and compressed on a writer thread) and read back, in the tests
//! and by `ridecontrol inspect`, with the `mcap` crate.
//!
//! - Time: `log_time = publish_time = round(t·1e9)` ns of simulated time from 0; `sequence`
//!   = step index on the per-step topics.
//! - Per logged step, one message on each of `/sim/motion`, `/sim/actuators`,
//!   `/sim/controller`, `/sim/wave`, `/sim/forces` (flat `catamaran.*` objects, `t_s` in
//!   each, units in the field names, pitch bow-up positive), `/tf/hull`
//!   (`foxglove.FrameTransform`, world → hull) and `/tf/actuators` (`foxglove.FrameTransforms`:
//!   one transform hull → actuator per actuator, in the order of `RunInfo::actuators`,
//!   rotation = actual angle; an empty list when the run has no actuators, so the topic
//!   layout never depends on the run).
//!
//!   The actuator frames share one topic instead of one `/tf/<actuator>` topic each: every
//!   message costs a 16-byte message-index entry that Foxglove's reader needs (and a
//!   31-byte record header), and the four frames change together at every step. The 3-D
//!   panel takes `foxglove.FrameTransforms` like `foxglove.FrameTransform` (Foxglove schema
//!   docs, "FrameTransforms ... is used in the 3D and Image panels"), so the viewer shows
//!   the same frames; plots address `/tf/actuators.transforms[0].rotation.y`.
//! - Once at t = 0: `/viz/hull` (`foxglove.SceneUpdate`: demihull meshes from the sections,
//!   deck, foils and tabs); optionally `/viz/wave` (line-strip profile, ≤ 10 Hz).
//! - `/log` (`foxglove.Log`): start, end or failure, saturation episodes (edge-triggered),
//!   warnings.
//! - Metadata `scenario` before the first message, the scenario file as an attachment, and
//!   metadata `summary` (metrics, `status`, failure reason) at the end.
//!
//! Numbers are written by hand into reused buffers. Signal values keep
//! `LogOptions::significant_digits` (6) significant digits but no finer than the resolution
//! of their unit (`LogOptions::unit_resolution`: 0.01 mm, 0.01 mm/s, 0.1 mm/s², 1e-4 deg,
//! 1e-4 deg/s, 1e-3 deg/s², 0.1 N, 1 N·m, 1e-6 for the SI loop signals), which trims the
//! incompressible low digits of ordinary-sized values (0.241117 m is written 0.24112). Times
//! are exact to the nanosecond (`t_s` reads back as `log_time / 1e9`, so
//! `round(t_s·1e9) == log_time`); quaternion components keep 10 significant digits and at
//! most 10 decimals (norm within 1e-10 of 1, ten times inside the 1e-9 the checks allow). A
//! non-finite value is an error that stops the run, never a `null`.
//!
//! The per-step messages use an *aligned layout* (`LogOptions::aligned`, on by default):
//! each value keeps its trailing zeros (`15.0000`, `0.24100`) and is right-aligned with
//! leading spaces (JSON whitespace) to the widest text written so far for that field, so a
//! message keeps its length and every field its byte offset from one step to the next. The
//! numbers are exactly those of the plain layout (tests compare them); only the text differs.
//! Every JSON reader accepts it.
//!
//! ## Use
//!
//! ```
//! use ridecontrol::log::{synthetic, LogOptions, McapLogger};
//! use ridecontrol::sim::Observer;
//! use std::collections::BTreeMap;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let info = synthetic::run_info(1.0, 0.01, 7); // a RunInfo: names, seed, dt, scenario text...
//! let scene = synthetic::scene(); // a SceneGeometry: sections, deck, foils and tabs
//! // A file: McapLogger::create(&path, force, &info, &scene, options) (temporary name, renamed
//! // into place on close; `default_log_path(scenario, seed)` gives the default path).
//! let mut log = McapLogger::new(std::io::Cursor::new(Vec::new()), &info, &scene,
//!                               LogOptions::default())?;
//! for k in 0..=100 {
//!     log.record(&synthetic::sample(k, 0.01))?; // the simulator calls this each step
//! }
//! log.finish(None)?; // the simulator calls this at the end (Some(reason) if it failed)
//! let metrics = BTreeMap::from([("rms_heave_m".to_string(), 0.31)]);
//! let closed = log.close(&metrics)?; // summary metadata, MCAP summary and footer
//! assert_eq!(closed.logged_steps, 101);
//! # Ok(())
//! # }
//! ```
//!
//! ## Size and speed
//!
//! A 1200 s run at 100 Hz with 4 actuators and 4 loops (`benches/log.rs`,
//! `examples/synthetic_log --duration-s 1200`) writes 7 per-step topics and `/viz/wave` at
//! 10 Hz: 857 739 messages. Measured 2026-12-13 on the shared 2-core machine (load average
//! 7–9, so wall times are inflated; CPU times are steadier), old = the crate writer with the
//! plain layout, new = this code:
//!
//! | | file | CPU (`time`, user) | bench wall, under load |
//! |---|---|---|---|
//! | old | 62.3 MB | 1.83–1.99 s | 4.60 s (no log: 0.20 s) |
//! | new, inline (`compression_threads` 0) | 55.1 MB | 1.20–1.23 s | 2.80 s |
//! | new, writer thread (default) | 55.1 MB | 1.15–1.22 s | 3.13 s |
//!
//! With the writer thread the CPU splits about 52 % (caller: checks, formatting, record
//! building) to 48 % (writer: zstd, CRCs, output) in `perf`, so on two idle cores the wall
//! time of logging should be about 0.6 s; on a loaded machine the thread only competes for
//! the same cores (hence the inline row is faster there). The lead's idle-machine figures
//! supersede these.
//!
//! What each lever gave (same machine, back to back):
//!
//! - **Aligned layout**: 62.3 → 55.6 MB. zstd at level 1 finds most matches through its
//!   repeat offsets; when every message keeps its length, the previous step's copy of a
//!   field is always at the same distance, so each field costs a cheap repeat match plus
//!   the digits that changed. It also made zstd faster (fewer, longer matches).
//! - **Own MCAP writer** (module doc of `log::mcap_out`): same chunks, 0.95 → 0.60 s of CPU for
//!   chunking and compression, and the only way to overlap compression with formatting
//!   (the crate's zstdmt never overlaps at 1 MiB chunks).
//! - **Refilling the message templates** (the aligned text of the previous step, with only
//!   the value slots rewritten), a faster number-to-text path and `/viz/wave` without
//!   serde_json values: 1.55 → 1.2 s of CPU. `/viz/wave` at the unit resolution: −0.5 MB.
//! - **Fewer digits**: little. With the unit resolution most fields are already at their
//!   resolution: 5, 4 and 3 significant digits gave 61.0, 57.2 and 50.8 MB (old layout).
//!   The numbers were already written with 6 significant digits, not 17.
//! - **zstd level**: 1 stays (level 2: 56.9 MB, 3: 62.4 MB, 5: 59.8 MB, 7: 58.2 MB at 1.2,
//!   1.4, 3.2, 4.2 s of CPU; level 9 and above are 4–40× slower). lz4 was not tried again: it
//!   compresses these logs worse than zstd (72 vs 45 MB in mcap.md §5).
//! - **Chunk size**: 0.5–8 MiB chunks change the file by < 0.1 % (zstd's window at level 1
//!   is 512 KiB); 1 MiB stays, as in every MCAP library.
//! - **Per-channel chunks** (tried and dropped): one open chunk per channel, each
//!   chunk holding one topic only, sealed past 1 MiB. The file grew to 63.6 MB (chunks 41.2
//!   → 49.7 MB; levels 2–5: 64.2, 66.4, 66.4, 64.7 MB against 56.9, 62.4, 62.5, 59.8 MB
//!   interleaved). Interleaving is what helps: the topics of one step share the time digits
//!   (`t_s`, the record header, the `timestamp`) and several values (pitch in `/sim/motion`
//!   and in `/tf/hull`, actuator angles in `/sim/actuators` and `/tf/actuators`), and those
//!   matches are only a few hundred bytes away in an interleaved chunk. The premise that
//!   zstd must reach back a whole step to match a topic's previous message does not hurt
//!   at level 1: the window (512 KiB) holds about 130 steps.
//! - **Match finder** (`LogOptions::lazy_match_finder`, off by default): level 1's
//!   `fast` finder loses many of the repeat-offset matches of the aligned layout (a hash hit
//!   at another distance replaces the repeat offset). On 30 sample chunks of 1 MiB (zstd
//!   1.5.4 CLI, `-1 --zstd=...`): `fast` 2.73 MB; shorter minimum match 5 / 4: 2.83 / 3.13 MB;
//!   larger hash tables: worse; `dfast` 3.11, `greedy` 2.71, `lazy` 2.59, **`lazy2` 2.18 MB
//!   (search log 2, minimum match 6; −20 %)**, `btlazy2` 2.25, `btopt` 2.60, level 19 1.97 MB
//!   (17 s). But `lazy2` compresses at about 100–110 MB/s against 480 MB/s for `fast`
//!   (`zstd -b`, 1 MiB blocks, under load; 170 MB/s and 2.28 MB without the row match
//!   finder, which zstd-safe does not expose). On the 1200 s run: 46.7 MB (chunks 32.8 MB),
//!   CPU 3.3 s against 1.1 s for the default (`time synthetic_log`, back to back, load
//!   average 1; wall 2.7 against 0.6 s); `benches/log.rs` 23:05 UTC, load 1–2: 3.42 s
//!   against 0.82 s with the log, 0.09 s without. The writer thread
//!   alone then needs about 2–4 s, far over the 1 s budget, so it stays opt-in for runs where
//!   size matters more than time. It still does not reach 40 MB.
//! - **Message indexes** (16 B per message, not compressed: 13.8 MB here) stay. Foxglove's
//!   reader needs them: `@mcap/core` 2.2.2 (`McapIndexedReader`, used by Foxglove and
//!   Lichtblick), `ChunkCursor`'s constructor throws "Encountered a chunk index without
//!   message indexes and non-zero start and end times", and it finds a chunk's messages only
//!   through the message index records its chunk index lists. The Python `mcap` 1.6.0
//!   reader and the Rust crate scan chunks and do not need them. Verified on this machine:
//!   `@mcap/core` reads every message of the new files.
//!
//! **Targets.** The ≤ 1 s extra is met on a machine with two free cores by the estimate
//! above (to be confirmed idle). The ≤ 40 MB is *not* met (per-channel chunks and
//! other zstd match finders were tried, above: the best within the time budget is still
//! level 1 `fast`; `lazy2` gives 46.7 MB at about 2 s more CPU): 55.1 MB = 13.8 MB of message
//! indexes (fixed by the message count) + 41.2 MB of chunks, about 343 B per step for about
//! 80 changing numbers (3–5 B each after compression: the digits that change every step do
//! not compress, whatever the layout). 40 MB would leave 218 B per step. What would reach
//! it: `log_every` = 2 (28.8 MB), fewer per-step topics (each costs 1.9 MB of message index
//! plus its payload), fewer fields, or a binary encoding (protobuf, 2–3× smaller payloads).
//! Each of those changes what a log holds, so none is done here.
//!
//! References: the MCAP specification (foxglove/mcap `website/docs/spec`), the Foxglove
//! well-known schemas (`@foxglove/schemas`), and the viewer rules of Lichtblick's
//! `parseJsonSchema` (see `schema`).

mod file;
mod info;
mod json;
mod mcap_out;
mod messages;
mod scene;
pub mod schema;
pub mod synthetic;
mod writer;

pub use file::{default_log_path, log_path_at, utc_compact, LogFile, LogSink};
pub use info::{
    DemihullSections, LogOptions, RunInfo, SceneGeometry, Station, SurfaceGeometry, CRATE_VERSION,
};
pub use messages::{hull_scene_json, log_json, topic_schemas, StepMessages, TopicSchema, PER_STEP};
pub use writer::{
    sha256_hex, ClosedLog, LogLevel, McapLogger, TOPIC_ACTUATORS, TOPIC_CONTROLLER, TOPIC_FORCES,
    TOPIC_LOG, TOPIC_MOTION, TOPIC_TF_ACTUATORS, TOPIC_TF_HULL, TOPIC_VIZ_HULL, TOPIC_VIZ_WAVE,
    TOPIC_WAVE,
};

use std::path::PathBuf;

/// Errors of the MCAP log.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// Invalid run description, geometry or options.
    #[error(transparent)]
    Invalid(#[from] crate::error::InvalidInput),
    /// Writing the MCAP file failed (the sink's IO error, or the writer thread's).
    #[error("MCAP write failed ({context}): {source}")]
    Write {
        /// What was being written.
        context: &'static str,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// A file operation failed.
    #[error("{action} `{}`: {source}", path.display())]
    Io {
        /// What was attempted.
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The IO error.
        #[source]
        source: std::io::Error,
    },
    /// The output exists and overwriting was not forced.
    #[error("`{}` exists already; pass --force to overwrite it", path.display())]
    Exists {
        /// The existing file.
        path: PathBuf,
    },
    /// A non-finite number in a sample (the run must stop; nothing of the step is written).
    #[error("non-finite value {value} in `{topic}` field `{field}` at step {step} (t = {t_s} s)")]
    NonFinite {
        /// Topic of the message.
        topic: String,
        /// Field that held it.
        field: String,
        /// The value.
        value: f64,
        /// Step index.
        step: u64,
        /// Simulated time \[s\].
        t_s: f64,
    },
    /// A sample that does not fit the run (names, order of times).
    #[error("sample at step {step} (t = {t_s} s) rejected: {message}")]
    BadSample {
        /// Step index.
        step: u64,
        /// Simulated time \[s\].
        t_s: f64,
        /// What is wrong.
        message: String,
    },
    /// The log was closed or the run failed before.
    #[error("{0}")]
    Closed(String),
}
