//! Functions shared by the MCAP log tests: write a synthetic run, read a file back.

#![allow(dead_code)]

use mcap::read::Options;
use mcap::{MessageStream, Summary};
use ridecontrol::log::{synthetic, ClosedLog, LogOptions, LogSink, McapLogger};
use ridecontrol::sim::{Observer, Sample};
use std::collections::BTreeMap;
use std::io::Cursor;

pub const DT_S: f64 = 0.01;

/// Topics with one message per logged step.
pub fn per_step_topics() -> Vec<String> {
    [
        "/sim/motion",
        "/sim/actuators",
        "/sim/controller",
        "/sim/wave",
        "/sim/forces",
        "/tf/hull",
        "/tf/actuators",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// Feed `samples` to `log`, finish and close with one metric.
pub fn run_into<W: LogSink>(
    mut log: McapLogger<W>,
    samples: impl Iterator<Item = Sample>,
) -> ClosedLog<W> {
    let mut failure = None;
    for s in samples {
        if let Err(e) = log.record(&s) {
            failure = Some(e.to_string());
            break;
        }
    }
    log.finish(failure.as_deref()).unwrap();
    let mut metrics = BTreeMap::new();
    metrics.insert("rms_heave_m".to_string(), 0.25);
    metrics.insert("status".to_string(), 1.0); // collides with a reserved key
    log.close(&metrics).unwrap()
}

/// A synthetic run of `steps` + 1 samples (t = 0 ..= steps·dt), in memory.
pub fn synthetic_bytes(steps: u64, options: LogOptions) -> (Vec<u8>, ClosedLog<Cursor<Vec<u8>>>) {
    let info = synthetic::run_info(steps as f64 * DT_S, DT_S, 3);
    let log =
        McapLogger::new(Cursor::new(Vec::new()), &info, &synthetic::scene(), options).unwrap();
    let closed = run_into(log, (0..=steps).map(|k| synthetic::sample(k, DT_S)));
    (closed.sink.get_ref().clone(), closed)
}

/// Every message, read with chunk-CRC validation.
pub fn messages(buf: &[u8]) -> Vec<mcap::Message<'static>> {
    MessageStream::new_with_options(buf, Options::ValidateChunkCrcs.into())
        .unwrap()
        .collect::<Result<Vec<_>, _>>()
        .unwrap()
}

pub fn summary(buf: &[u8]) -> Summary {
    Summary::read(buf).unwrap().expect("summary present")
}

pub fn metadata(buf: &[u8], name: &str) -> Option<BTreeMap<String, String>> {
    let s = summary(buf);
    s.metadata_indexes
        .iter()
        .find(|m| m.name == name)
        .map(|m| mcap::read::metadata(buf, m).unwrap().metadata)
}

pub fn json(m: &mcap::Message) -> serde_json::Value {
    serde_json::from_slice(&m.data).unwrap()
}
