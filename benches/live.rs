//! Criterion benchmark of `run --live` against the plain logged run of the main scenario
//! (`scenarios/wpc_sea_state5_rcs.json`, 600 s at dt = 0.01 s, log written), as child
//! processes of the release binary: the whole command (database, plant fit, run, log),
//! wall time.
//!
//! - `logged`: `run SCENARIO --out TMP` (the reference);
//! - `live_inf_no_client`: `--live --port 0 --realtime-factor inf`, nobody connected;
//! - `live_inf_one_client`: the same with one WebSocket client (in this process, protocol
//!   `foxglove.sdk.v1`) subscribed to every topic and reading every message until the run
//!   ends.
//!
//! - `interleaved_logged_then_live_one_client`: both back to back in each iteration (the
//!   load of a shared machine changes between the groups above); the ratio goes to stderr.
//!
//! `cargo bench --bench live` (`-- interleaved` for the last one only). The live view should
//! add at most 30 % to `logged`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::Message;

const SCENARIO: &str = "scenarios/wpc_sea_state5_rcs.json";

fn cmd(out: &std::path::Path, live: bool) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ridecontrol"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", SCENARIO, "--force", "--out"])
        .arg(out)
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    if live {
        c.args(["--live", "--port", "0", "--realtime-factor", "inf"]);
    }
    c
}

/// One run; with `client`, a WebSocket client subscribed to every topic reads until the
/// server closes. Returns the wall time and the messages the client read.
fn one(out: &std::path::Path, live: bool, client: bool) -> (Duration, u64) {
    let t0 = Instant::now();
    let mut child = cmd(out, live).spawn().expect("run");
    let mut read = 0;
    if client {
        let stdout = child.stdout.take().unwrap();
        let mut lines = BufReader::new(stdout).lines();
        let port: u16 = loop {
            let l = lines.next().expect("address line").unwrap();
            if let Some(rest) = l.strip_prefix("live: ws://127.0.0.1:") {
                break rest.split_whitespace().next().unwrap().parse().unwrap();
            }
        };
        let stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(30)))
            .unwrap();
        let mut req = format!("ws://127.0.0.1:{port}")
            .into_client_request()
            .unwrap();
        req.headers_mut()
            .insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
        let (mut ws, _) = tungstenite::client(req, stream).unwrap();
        let mut sub = 0;
        while let Ok(m) = ws.read() {
            match m {
                Message::Text(t) => {
                    let v: serde_json::Value = serde_json::from_str(&t).unwrap();
                    if v["op"] == "advertise" {
                        let subs: Vec<serde_json::Value> = v["channels"]
                            .as_array()
                            .unwrap()
                            .iter()
                            .map(|c| {
                                sub += 1;
                                serde_json::json!({"id": sub, "channelId": c["id"]})
                            })
                            .collect();
                        let msg = serde_json::json!({"op": "subscribe", "subscriptions": subs});
                        ws.send(Message::text(msg.to_string())).unwrap();
                    }
                }
                Message::Binary(_) => read += 1,
                Message::Close(_) => break,
                _ => {}
            }
        }
        // Drain what is left of stdout.
        for _ in lines {}
    }
    assert!(child.wait().unwrap().success());
    (t0.elapsed(), read)
}

fn bench(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bench.mcap");
    let mut g = c.benchmark_group("run_main_scenario");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(60));
    for (id, live, client) in [
        ("logged", false, false),
        ("live_inf_no_client", true, false),
        ("live_inf_one_client", true, true),
    ] {
        g.bench_function(id, |b| {
            b.iter_custom(|iters| {
                let mut total = Duration::ZERO;
                let mut msgs = 0;
                for _ in 0..iters {
                    let (t, n) = one(&out, live, client);
                    total += t;
                    msgs += n;
                }
                if client {
                    eprintln!("  {id}: {} messages read per run", msgs / iters.max(1));
                }
                total
            })
        });
    }
    // The same comparison interleaved (a shared machine's load changes between groups):
    // each iteration runs `logged` and `live_inf_one_client` back to back; the ratio of the
    // summed times goes to stderr.
    g.bench_function("interleaved_logged_then_live_one_client", |b| {
        b.iter_custom(|iters| {
            let (mut plain, mut live) = (Duration::ZERO, Duration::ZERO);
            for _ in 0..iters {
                plain += one(&out, false, false).0;
                live += one(&out, true, true).0;
            }
            eprintln!(
                "  interleaved over {iters} pair(s): logged {:.3} s, live with a client {:.3} s per run: +{:.1} %",
                plain.as_secs_f64() / iters as f64,
                live.as_secs_f64() / iters as f64,
                100.0 * (live.as_secs_f64() / plain.as_secs_f64() - 1.0)
            );
            plain + live
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
