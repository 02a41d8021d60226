//! `ridecontrol run --live`: a child run streams the main scenario on a free port of
//! 127.0.0.1; a WebSocket client speaking the Foxglove SDK protocol (`foxglove.sdk.v1`) reads
//! the advertised channels, subscribes, checks the messages against their schemas, reads and
//! sets parameters: a gain change reaches the commanded angle from the sample it is applied
//! at and every client hears of it, an invalid value is refused with the reason and the run
//! goes on, a late subscriber still gets `/viz/hull`. Bounded in time; the child is killed
//! when the test ends.

use serde_json::{json, Value};
use std::collections::{BTreeMap, HashMap};
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::{Message, WebSocket};

/// The child run, killed when dropped.
struct Run(Child);

impl Drop for Run {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_ridecontrol")
}

/// Start a live run of `duration` simulated seconds and return it with the port it
/// printed and its further stdout lines.
fn start(duration: &str, extra: &[&str]) -> (Run, u16, mpsc::Receiver<String>) {
    let mut cmd = Command::new(bin());
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "run",
            "scenarios/wpc_sea_state5_rcs.json",
            "--live",
            "--port",
            "0",
            "--duration-s",
            duration,
        ])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    let mut child = cmd.spawn().expect("start ridecontrol");
    let out = child.stdout.take().expect("stdout");
    let run = Run(child);
    let (tx, rx) = mpsc::channel();
    let (ltx, lrx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines().map_while(Result::ok) {
            if let Some(rest) = line.strip_prefix("live: ws://127.0.0.1:") {
                let port: u16 = rest
                    .split_whitespace()
                    .next()
                    .and_then(|p| p.parse().ok())
                    .expect("port");
                let _ = tx.send(port);
            } else {
                let _ = ltx.send(line);
            }
        }
    });
    let port = rx
        .recv_timeout(Duration::from_secs(60))
        .expect("the run prints its address");
    (run, port, lrx)
}

struct Ws {
    ws: WebSocket<TcpStream>,
    /// Advertised channels by topic: (id, schema).
    channels: HashMap<String, (u64, Value)>,
    /// Subscription id -> topic.
    subs: HashMap<u32, String>,
    /// Received messages per topic: (log time, JSON).
    msgs: BTreeMap<String, Vec<(u64, Value)>>,
    /// JSON ops received (parameterValues, status, ...).
    ops: Vec<Value>,
}

impl Ws {
    fn connect(port: u16) -> Ws {
        let stream = TcpStream::connect(("127.0.0.1", port)).expect("connect");
        stream
            .set_read_timeout(Some(Duration::from_millis(50)))
            .unwrap();
        let mut req = format!("ws://127.0.0.1:{port}")
            .into_client_request()
            .unwrap();
        req.headers_mut()
            .insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
        let (ws, resp) = tungstenite::client(req, stream).expect("handshake");
        assert_eq!(
            resp.headers()
                .get("Sec-WebSocket-Protocol")
                .and_then(|v| v.to_str().ok()),
            Some("foxglove.sdk.v1")
        );
        Ws {
            ws,
            channels: HashMap::new(),
            subs: HashMap::new(),
            msgs: BTreeMap::new(),
            ops: Vec::new(),
        }
    }

    fn send(&mut self, v: Value) {
        self.ws.send(Message::text(v.to_string())).expect("send");
    }

    /// Read for up to `d` or until `done` holds.
    fn pump_until(&mut self, d: Duration, done: impl Fn(&Ws) -> bool) -> bool {
        let end = Instant::now() + d;
        while Instant::now() < end {
            if done(self) {
                return true;
            }
            match self.ws.read() {
                Ok(Message::Text(t)) => {
                    let v: Value = serde_json::from_str(&t).expect("JSON op");
                    if v["op"] == "advertise" {
                        for c in v["channels"].as_array().unwrap() {
                            let schema: Value =
                                serde_json::from_str(c["schema"].as_str().unwrap()).unwrap();
                            assert_eq!(c["encoding"], "json");
                            assert_eq!(c["schemaEncoding"], "jsonschema");
                            self.channels.insert(
                                c["topic"].as_str().unwrap().to_string(),
                                (c["id"].as_u64().unwrap(), schema),
                            );
                        }
                    }
                    self.ops.push(v);
                }
                Ok(Message::Binary(b)) => {
                    if b[0] == 1 {
                        let sub = u32::from_le_bytes(b[1..5].try_into().unwrap());
                        let t = u64::from_le_bytes(b[5..13].try_into().unwrap());
                        let v: Value = serde_json::from_slice(&b[13..]).expect("JSON message");
                        let topic = self.subs[&sub].clone();
                        self.msgs.entry(topic).or_default().push((t, v));
                    }
                }
                Ok(_) => {}
                Err(tungstenite::Error::Io(e))
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) => {}
                Err(e) => panic!("websocket: {e}"),
            }
        }
        done(self)
    }

    fn subscribe(&mut self, id: u32, topic: &str) {
        let ch = self.channels[topic].0;
        self.subs.insert(id, topic.to_string());
        self.send(json!({"op": "subscribe", "subscriptions": [{"id": id, "channelId": ch}]}));
    }

    fn count(&self, topic: &str) -> usize {
        self.msgs.get(topic).map_or(0, Vec::len)
    }

    fn reply(&self, id: &str) -> Option<&Value> {
        self.ops
            .iter()
            .find(|v| v["op"] == "parameterValues" && v["id"] == id)
    }
}

/// Check `v` against a JSON schema of the log's kind: every required property present, and
/// each property of its declared type (objects and arrays recursively).
fn validate(v: &Value, schema: &Value, path: &str) {
    let ty = schema["type"].as_str().unwrap_or("");
    let ok = match ty {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "number" => v.is_number(),
        "integer" => v.is_u64() || v.is_i64(),
        "boolean" => v.is_boolean(),
        "string" => v.is_string(),
        _ => true,
    };
    assert!(ok, "{path}: {v} is not of type {ty}");
    if let Some(req) = schema["required"].as_array() {
        for r in req {
            assert!(
                v.get(r.as_str().unwrap()).is_some(),
                "{path}: required `{r}` missing"
            );
        }
    }
    if let (Some(props), Some(obj)) = (schema["properties"].as_object(), v.as_object()) {
        for (k, s) in props {
            if let Some(x) = obj.get(k) {
                validate(x, s, &format!("{path}.{k}"));
            }
        }
    }
    if let (Some(items), Some(arr)) = (schema.get("items"), v.as_array()) {
        for (i, x) in arr.iter().enumerate() {
            validate(x, items, &format!("{path}[{i}]"));
        }
    }
}

const GAIN: &str = "controller.loops.tfoil_pitch.kp";

#[test]
fn live_run_streams_validates_and_takes_gain_changes() {
    let t0 = Instant::now();
    let dir = tempfile::tempdir().unwrap();
    let tuned = dir.path().join("tuned.json");
    let tuned_arg = tuned.to_str().unwrap().to_string();
    let (mut run, port, _lines) = start("600", &["--no-log", "--save-tuned", &tuned_arg]);
    let mut a = Ws::connect(port);
    let mut b = Ws::connect(port);
    assert!(
        a.pump_until(Duration::from_secs(5), |w| w.channels.len() >= 11),
        "{:?} {:?}",
        a.channels.keys().collect::<Vec<_>>(),
        a.ops
    );
    assert!(b.pump_until(Duration::from_secs(5), |w| w.channels.len() >= 11));
    assert!(a.ops.iter().any(|v| v["op"] == "serverInfo"
        && v["capabilities"]
            .as_array()
            .is_some_and(|c| c.iter().any(|x| x == "parameters"))));
    for t in [
        "/sim/motion",
        "/sim/actuators",
        "/sim/controller",
        "/sim/wave",
        "/sim/forces",
        "/tf/hull",
        "/tf/actuators",
        "/viz/hull",
        "/viz/wave",
        "/log",
        "/sim/parameters",
    ] {
        assert!(a.channels.contains_key(t), "`{t}` advertised");
    }
    a.subscribe(1, "/sim/motion");
    a.subscribe(2, "/sim/actuators");
    a.subscribe(3, "/sim/parameters");
    a.subscribe(4, "/log");
    b.send(json!({"op": "subscribeParameterUpdates", "parameterNames": [GAIN]}));
    assert!(
        a.pump_until(Duration::from_secs(5), |w| w.count("/sim/actuators") >= 30
            && w.count("/sim/motion") >= 30)
    );

    // Every message validates against its advertised schema, times increase and match t_s.
    for topic in ["/sim/motion", "/sim/actuators"] {
        let schema = a.channels[topic].1.clone();
        let mut last = None;
        for (t, v) in &a.msgs[topic] {
            validate(v, &schema, topic);
            let ts = v["t_s"].as_f64().unwrap();
            assert_eq!((ts * 1e9).round() as u64, *t, "{topic}: log time = t_s");
            assert!(last.is_none_or(|l| *t > l), "{topic}: times increase");
            last = Some(*t);
        }
    }

    // Parameters: all listed, the gain at its scenario value.
    a.send(json!({"op": "getParameters", "parameterNames": [], "id": "g1"}));
    assert!(a.pump_until(Duration::from_secs(3), |w| w.reply("g1").is_some()));
    let params = a.reply("g1").unwrap()["parameters"]
        .as_array()
        .unwrap()
        .clone();
    let value = |name: &str| {
        params
            .iter()
            .find(|p| p["name"] == name)
            .and_then(|p| p["value"].as_f64())
    };
    assert_eq!(value(GAIN), Some(-0.3));
    assert_eq!(value("actuators.tfoil.bias_deg"), Some(0.0));
    assert_eq!(value("actuators.trimtab.bias_deg"), Some(7.5));
    assert_eq!(value("sim.realtime_factor"), Some(1.0));

    // Both T-foil loops to zero gain (the heave loop's gain is 0 already; sent as an integer):
    // from the sample the change is applied at, the foils are commanded exactly their bias.
    let commanded = |w: &Ws| -> Vec<(f64, f64)> {
        w.msgs["/sim/actuators"]
            .iter()
            .map(|(_, v)| {
                (
                    v["t_s"].as_f64().unwrap(),
                    v["tfoil_port_command_deg"].as_f64().unwrap(),
                )
            })
            .collect()
    };
    assert!(
        commanded(&a).iter().any(|&(_, c)| c != 0.0),
        "the pitch-rate loop commands the foils before the change"
    );
    a.send(json!({"op": "setParameters", "parameters": [{"name": GAIN, "value": 0}], "id": "s1"}));
    assert!(a.pump_until(Duration::from_secs(3), |w| w.reply("s1").is_some()));
    assert_eq!(a.reply("s1").unwrap()["parameters"][0]["value"], json!(0.0));
    // The change is recorded on /sim/parameters with the time it was applied at.
    let applied_at = |w: &Ws| {
        w.msgs.get("/sim/parameters").and_then(|m| {
            m.iter()
                .find(|(_, v)| v["changed"] == GAIN)
                .map(|(_, v)| v["t_s"].as_f64().unwrap())
        })
    };
    assert!(a.pump_until(Duration::from_secs(3), |w| applied_at(w).is_some()));
    let t_change = applied_at(&a).unwrap();
    let rec = a.msgs["/sim/parameters"]
        .iter()
        .find(|(_, v)| v["changed"] == GAIN)
        .unwrap()
        .1
        .clone();
    validate(&rec, &a.channels["/sim/parameters"].1, "/sim/parameters");
    assert_eq!(rec["controller_loops_tfoil_pitch_kp"], json!(0.0));
    assert!(a.pump_until(Duration::from_secs(3), |w| commanded(w)
        .iter()
        .filter(|&&(t, _)| t >= t_change)
        .count()
        >= 20));
    let cmds = commanded(&a);
    let after: Vec<f64> = cmds
        .iter()
        .filter(|&&(t, _)| t >= t_change)
        .map(|p| p.1)
        .collect();
    assert!(
        after.iter().all(|&c| c == 0.0),
        "commanded 0 from t = {t_change} s on: {:?}",
        &after[..after.len().min(5)]
    );
    // The other client heard of the change.
    assert!(
        b.pump_until(Duration::from_secs(3), |w| w.ops.iter().any(|v| v["op"]
            == "parameterValues"
            && v["parameters"].as_array().is_some_and(|p| p
                .iter()
                .any(|p| p["name"] == GAIN && p["value"] == json!(0.0)))))
    );
    // And /log says so.
    assert!(
        a.pump_until(Duration::from_secs(3), |w| w.msgs.get("/log").is_some_and(
            |m| m.iter().any(|(_, v)| v["message"]
                .as_str()
                .is_some_and(|s| s.contains(GAIN) && s.contains("live change")))
        ))
    );

    // An invalid bias (the foil's range is ±15°) and a string are refused with the reason;
    // the answer carries the value in force and the run goes on.
    a.send(json!({"op": "setParameters", "parameters": [
        {"name": "actuators.tfoil.bias_deg", "value": 30.0},
        {"name": GAIN, "value": "fast"}], "id": "s2"}));
    assert!(
        a.pump_until(Duration::from_secs(3), |w| w.reply("s2").is_some()
            && w.ops.iter().filter(|v| v["op"] == "status").count() >= 2)
    );
    let r = a.reply("s2").unwrap()["parameters"]
        .as_array()
        .unwrap()
        .clone();
    assert!(r
        .iter()
        .any(|p| p["name"] == "actuators.tfoil.bias_deg" && p["value"] == json!(0.0)));
    assert!(r
        .iter()
        .any(|p| p["name"] == GAIN && p["value"] == json!(0.0)));
    let warnings: Vec<String> = a
        .ops
        .iter()
        .filter(|v| v["op"] == "status")
        .map(|v| v["message"].as_str().unwrap_or("").to_string())
        .collect();
    assert!(
        warnings
            .iter()
            .any(|m| m.contains("bias_deg") && m.contains("[-15, 15]")),
        "{warnings:?}"
    );
    let n = a.count("/sim/motion");
    assert!(
        a.pump_until(Duration::from_secs(3), |w| w.count("/sim/motion") >= n + 20),
        "the run goes on after a refused value"
    );

    // A late subscriber still gets the hull scene.
    b.subscribe(9, "/viz/hull");
    assert!(b.pump_until(Duration::from_secs(3), |w| w.count("/viz/hull") == 1));
    let (_, scene) = &b.msgs["/viz/hull"][0];
    validate(scene, &b.channels["/viz/hull"].1, "/viz/hull");

    // Ctrl-C: the run stops after the step, exits 130 and writes the gains as last set.
    let ok = Command::new("kill")
        .args(["-INT", &run.0.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok);
    let end = Instant::now() + Duration::from_secs(10);
    let status = loop {
        if let Some(s) = run.0.try_wait().unwrap() {
            break s;
        }
        assert!(Instant::now() < end, "the live run did not stop on SIGINT");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(status.code(), Some(130));
    let saved: Value = serde_json::from_str(&std::fs::read_to_string(&tuned).unwrap()).unwrap();
    let loops = saved["controller"]["loops"].as_array().unwrap();
    assert_eq!(loops[0]["name"], "tfoil_pitch");
    assert_eq!(loops[0]["kp"], json!(0.0));
    assert_eq!(loops[2]["kp"], json!(0.3), "unchanged gains stay");
    assert!(
        saved["actuators"]["tfoil"].get("bias_deg").is_none(),
        "refused bias not saved"
    );
    assert!(
        t0.elapsed() < Duration::from_secs(40),
        "took {:?}",
        t0.elapsed()
    );
}

/// Every message of `topic` in an MCAP file, (log time, bytes), chunk CRCs checked.
fn mcap_messages(path: &std::path::Path) -> BTreeMap<String, Vec<(u64, Vec<u8>)>> {
    let buf = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, Vec<(u64, Vec<u8>)>> = BTreeMap::new();
    for m in
        mcap::MessageStream::new_with_options(&buf, mcap::read::Options::ValidateChunkCrcs.into())
            .unwrap()
    {
        let m = m.unwrap();
        out.entry(m.channel.topic.clone())
            .or_default()
            .push((m.log_time, m.data.to_vec()));
    }
    out
}

#[test]
fn live_run_without_changes_logs_the_same_run() {
    let d = tempfile::tempdir().unwrap();
    let (a, b) = (d.path().join("a.mcap"), d.path().join("b.mcap"));
    let common = [
        "run",
        "scenarios/wpc_sea_state5_rcs.json",
        "--duration-s",
        "20",
    ];
    let o = Command::new(bin())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(common)
        .arg("--out")
        .arg(&a)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = Command::new(bin())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(common)
        .args(["--live", "--port", "0", "--realtime-factor", "inf", "--out"])
        .arg(&b)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (ma, mb) = (mcap_messages(&a), mcap_messages(&b));
    for topic in [
        "/sim/motion",
        "/sim/actuators",
        "/sim/controller",
        "/sim/wave",
        "/sim/forces",
        "/tf/hull",
        "/tf/actuators",
        "/viz/hull",
        "/viz/wave",
    ] {
        let n = match topic {
            "/viz/hull" => 1,
            "/viz/wave" => 201,
            _ => 2001,
        };
        assert_eq!(ma[topic].len(), n, "{topic}");
        assert!(
            ma[topic] == mb[topic],
            "{topic}: the live run logged other bytes"
        );
    }
    // The live run's parameter record: the starting values at t = 0.
    let p = &mb["/sim/parameters"];
    assert_eq!(p.len(), 1);
    assert_eq!(p[0].0, 0);
    let v: Value = serde_json::from_slice(&p[0].1).unwrap();
    assert_eq!(v["source"], "scenario");
    assert_eq!(v["controller_loops_tfoil_pitch_kp"], json!(-0.3));
    assert!(!ma.contains_key("/sim/parameters"));
}

#[test]
fn live_run_is_paced_at_real_time() {
    // 1.5 s of simulated time at factor 1: the frames go out on time (loosely: a shared
    // machine; the measured figures are in the README).
    let (mut run, _port, lines) = start("1.5", &["--no-log"]);
    let t0 = Instant::now();
    let status = run.0.wait().unwrap();
    let wall = t0.elapsed().as_secs_f64();
    assert!(status.success());
    let text: Vec<String> = lines.try_iter().collect();
    let line = text
        .iter()
        .find(|l| l.contains("pacing at"))
        .unwrap_or_else(|| panic!("no pacing line in {text:?}"));
    let ms = |key: &str| -> f64 {
        let i = line.find(key).unwrap();
        line[..i]
            .split_whitespace()
            .last()
            .unwrap()
            .parse()
            .unwrap()
    };
    assert!(line.contains("151 frames"), "{line}");
    let (mean, max) = (ms(" ms on average"), ms(" ms at most"));
    assert!(mean < 5.0 && max < 100.0, "{line}");
    assert!(
        wall >= 1.45,
        "1.5 s of simulation took {wall} s of wall time"
    );
}
