//! `ridecontrol run SCENARIO --live`: the run streamed to Foxglove over its WebSocket protocol
//! (the Foxglove SDK's server, subprotocol `foxglove.sdk.v1`), paced at a multiple of real
//! time, with the controller gains and actuator biases tunable from Foxglove's Parameters
//! panel while it runs.
//!
//! - **Topics**: exactly the log's (same names, schema names and texts, JSON messages, times
//!   = simulated time in ns from 0: [`ridecontrol::log::topic_schemas`]): the per-step
//!   topics, `/viz/hull` (sent again to each client that subscribes later), `/viz/wave`,
//!   `/log`, plus `/sim/parameters` (`catamaran.Parameters`: every tunable value after each
//!   change, first at t = 0), which the MCAP log carries too. With a log, the bytes sent are
//!   the bytes the log writes ([`McapLogger::step_messages`]). The server advertises the
//!   `time` capability and broadcasts the simulated time with every frame.
//! - **Parameters** ([`ridecontrol::scenario::tunable`]): `controller.loops.<loop>.kp|ki|kd`,
//!   `actuators.tfoil|trimtab.bias_deg` and `sim.realtime_factor` (0 = as fast as possible).
//!   A set request is validated at once like the scenario field; a refused value is answered
//!   with the value in force and a warning status to that client, and recorded on `/log`.
//!   An accepted one is applied by the simulation thread before the next step (so at the
//!   controller's next sample), recorded on `/log` and `/sim/parameters`, and published to
//!   every client.
//! - **Frames**: every logged step while the run is paced at most at 100 frames per wall
//!   second (dt = 0.01 s at F ≤ 1), else every n-th logged step so that at most one frame goes
//!   out per 10 ms of wall time (at `F = inf`: one per 10 ms of wall time); the log keeps
//!   every step. `/viz/wave` goes with the frames, its latest profile once.
//! - **Pacing**: the sample of simulated time t goes out at wall time `w0 + (t − t0)/F`
//!   (sleeping until then; `F = inf` never sleeps); a change of F re-anchors (w0, t0) at the
//!   current step, and so does falling more than 0.5 s behind (a loaded machine), so a late
//!   stretch is not followed by a burst. The lateness of each frame is measured and printed
//!   at the end (`pacing: ...`).

mod server;

use super::signals;
use anyhow::{anyhow, Context as _};
use foxglove::websocket::Parameter;
use ridecontrol::log::{
    log_json, LogFile, LogOptions, McapLogger, RunInfo, SceneGeometry, StepMessages, TOPIC_LOG,
    TOPIC_VIZ_WAVE,
};
use ridecontrol::scenario::tunable::TunableSet;
use ridecontrol::sim::{
    ClosedLoop, Integrator, LoopHook, Measure, Observer, ObserverError, Sample, SampleDetail,
    StepError,
};
pub use server::LiveServer;
use server::Request;
use std::cell::RefCell;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// The topic of the parameter record.
pub const TOPIC_PARAMETERS: &str = "/sim/parameters";
/// Its schema name.
pub const PARAMETERS_SCHEMA: &str = "catamaran.Parameters";
/// The realtime-factor parameter.
pub const REALTIME_FACTOR: &str = "sim.realtime_factor";
/// Wall time between live frames at most \[s\] (100 per second: every step of a
/// real-time run at dt = 0.01 s).
const FRAME_S: f64 = 0.01;
/// The largest realtime factor accepted (beyond it, use `inf`).
pub(crate) const MAX_FACTOR: f64 = 1e6;

/// The `--live` options of `run`.
#[derive(Debug, Clone, clap::Args)]
pub struct LiveArgs {
    /// Stream the run to Foxglove (WebSocket, protocol `foxglove.sdk.v1`) and take gain and
    /// bias changes from its Parameters panel.
    #[arg(long)]
    pub live: bool,
    /// Port of the live server (0 = any free port; the address is printed).
    #[arg(long, default_value_t = 8765, requires = "live")]
    pub port: u16,
    /// Address the live server listens on (127.0.0.1: this machine only; 0.0.0.0 exposes it
    /// to the network, without authentication or TLS).
    #[arg(long, default_value = "127.0.0.1", requires = "live")]
    pub bind: String,
    /// Simulated seconds per wall-clock second (`inf`: as fast as possible).
    #[arg(long, default_value = "1", value_parser = parse_factor, requires = "live")]
    pub realtime_factor: f64,
    /// On exit, write the scenario with the gains and biases as last set to this file.
    #[arg(long, requires = "live")]
    pub save_tuned: Option<PathBuf>,
}

impl Default for LiveArgs {
    fn default() -> Self {
        Self {
            live: false,
            port: 8765,
            bind: "127.0.0.1".into(),
            realtime_factor: 1.0,
            save_tuned: None,
        }
    }
}

/// A realtime factor: a number in (0, 1e6] or `inf`.
fn parse_factor(s: &str) -> Result<f64, String> {
    let v: f64 = match s.trim() {
        "inf" | "infinity" | "Inf" => f64::INFINITY,
        t => t
            .parse()
            .map_err(|_| format!("`{s}`: expected a number > 0 or `inf`"))?,
    };
    if v.is_nan() || v <= 0.0 || (v.is_finite() && v > MAX_FACTOR) {
        return Err(format!(
            "`{s}`: expected a number in (0, {MAX_FACTOR:e}] or `inf`"
        ));
    }
    Ok(if v > MAX_FACTOR { f64::INFINITY } else { v })
}

/// The realtime factor as a parameter value (0 = unpaced: JSON has no infinity).
fn factor_param(f: f64) -> f64 {
    if f.is_finite() {
        f
    } else {
        0.0
    }
}

/// One accepted change, as the simulation thread applied it (or could not).
#[derive(Debug)]
pub enum Change {
    Applied {
        t_ns: u64,
        name: String,
        old: f64,
        new: f64,
        client: u32,
    },
    Factor {
        t_ns: u64,
        new: f64,
        client: u32,
    },
    Refused {
        t_ns: u64,
        text: String,
        client: u32,
    },
}

/// The `/sim/parameters` field of a parameter name.
fn field_of(name: &str) -> String {
    name.replace('.', "_")
}

/// The `catamaran.Parameters` schema for these parameter names.
pub fn parameters_schema(names: &[String]) -> serde_json::Value {
    let mut props = serde_json::Map::new();
    props.insert(
        "t_s".into(),
        serde_json::json!({"type": "number", "description": "simulated time [s]"}),
    );
    props.insert(
        "changed".into(),
        serde_json::json!({"type": "string", "description": "the parameter set at t_s (empty: the values the run started with)"}),
    );
    props.insert(
        "source".into(),
        serde_json::json!({"type": "string", "description": "`scenario`, or the live client that set it"}),
    );
    for n in names {
        props.insert(
            field_of(n),
            serde_json::json!({"type": "number", "description": format!("`{n}`")}),
        );
    }
    props.insert(
        "realtime_factor".into(),
        serde_json::json!({"type": "number", "description": "simulated seconds per wall second (0: as fast as possible)"}),
    );
    let required: Vec<String> = props.keys().cloned().collect();
    serde_json::json!({
        "title": PARAMETERS_SCHEMA,
        "description": "The tunable parameters of a live run after each change (`ridecontrol run --live`)",
        "type": "object",
        "properties": props,
        "required": required,
    })
}

fn parameters_json(t_ns: u64, changed: &str, source: &str, t: &TunableSet, factor: f64) -> Vec<u8> {
    let mut m = serde_json::Map::new();
    m.insert("t_s".into(), serde_json::json!(t_ns as f64 * 1e-9));
    m.insert("changed".into(), changed.into());
    m.insert("source".into(), source.into());
    for (n, v) in t.values() {
        m.insert(field_of(&n), serde_json::json!(v));
    }
    m.insert(
        "realtime_factor".into(),
        serde_json::json!(factor_param(factor)),
    );
    serde_json::to_vec(&serde_json::Value::Object(m)).expect("finite values")
}

/// The closed loop with live changes applied before each step (the simulation thread
/// drains the request queue when the handler flagged it: one atomic load per step).
pub struct LiveHook<'a> {
    inner: &'a mut ClosedLoop,
    server: &'a LiveServer,
    /// The values applied so far.
    applied: TunableSet,
    changes: &'a RefCell<Vec<Change>>,
}

impl<'a> LiveHook<'a> {
    /// Live changes for `inner` (built from the sections `start` describes).
    pub fn new(
        inner: &'a mut ClosedLoop,
        server: &'a LiveServer,
        start: TunableSet,
        changes: &'a RefCell<Vec<Change>>,
    ) -> Self {
        Self {
            inner,
            server,
            applied: start,
            changes,
        }
    }

    /// The values applied so far.
    pub fn applied(&self) -> &TunableSet {
        &self.applied
    }

    #[cold]
    fn drain(&mut self, t_s: f64) {
        let t_ns = (t_s * 1e9).round().max(0.0) as u64;
        let mut out = self.changes.borrow_mut();
        while let Ok(r) = self.server.rx.try_recv() {
            match r {
                Request::Set {
                    name,
                    value,
                    client,
                } => {
                    let old = self.applied.value(&name).unwrap_or(f64::NAN);
                    let done = self
                        .applied
                        .with(&name, value)
                        .and_then(|next| next.apply(self.inner).map(|_| next));
                    match done {
                        Ok(next) => {
                            self.applied = next;
                            out.push(Change::Applied {
                                t_ns,
                                name,
                                old,
                                new: value,
                                client,
                            });
                        }
                        Err(e) => out.push(Change::Refused {
                            t_ns,
                            text: format!("`{name}` = {value} could not be applied: {e}"),
                            client,
                        }),
                    }
                }
                Request::Factor { value, client } => out.push(Change::Factor {
                    t_ns,
                    new: value,
                    client,
                }),
                Request::Refused { text, client } => {
                    out.push(Change::Refused { t_ns, text, client })
                }
            }
        }
    }
}

impl LoopHook for LiveHook<'_> {
    #[inline]
    fn forces(&mut self, t_s: f64, m: &Measure<'_>, u: &mut [f64; 2]) {
        if self.server.shared.pending.load(Ordering::Acquire) {
            self.server.shared.pending.store(false, Ordering::Release);
            self.drain(t_s);
        }
        self.inner.forces(t_s, m, u);
    }
    fn fill_sample(&self, sample: &mut Sample) {
        self.inner.fill_sample(sample)
    }
    fn fill_sample_motion(&self, sample: &mut Sample) {
        self.inner.fill_sample_motion(sample)
    }
    fn outputs_used(&self) -> Vec<usize> {
        self.inner.outputs_used()
    }
    fn prepare(
        &mut self,
        stepper: &mut Integrator,
        detail: SampleDetail,
    ) -> Result<Vec<usize>, StepError> {
        self.inner.prepare(stepper, detail)
    }
}

/// Wall-clock pacing of the published frames and its measured lateness.
#[derive(Debug)]
pub struct Pacer {
    factor: f64,
    anchor: Option<(Instant, f64)>,
    /// Frames paced, their summed and largest lateness \[s\] (wall time after the wait minus
    /// the frame's due time).
    pub frames: u64,
    pub late_sum_s: f64,
    pub late_max_s: f64,
}

impl Pacer {
    fn new(factor: f64) -> Self {
        Self {
            factor,
            anchor: None,
            frames: 0,
            late_sum_s: 0.0,
            late_max_s: 0.0,
        }
    }

    fn set_factor(&mut self, f: f64) {
        self.factor = f;
        self.anchor = None;
    }

    /// Wait until the frame of simulated time `t_s` is due.
    fn wait(&mut self, t_s: f64) {
        if !self.factor.is_finite() {
            return;
        }
        let now = Instant::now();
        let (w0, t0) = *self.anchor.get_or_insert((now, t_s));
        let due = w0 + Duration::from_secs_f64(((t_s - t0) / self.factor).max(0.0));
        if due > now {
            std::thread::sleep(due - now);
        }
        let after = Instant::now();
        let late = after.saturating_duration_since(due).as_secs_f64();
        if late > 0.5 {
            // Far behind (a loaded machine): start again from here, no burst.
            self.anchor = Some((after, t_s));
        }
        self.frames += 1;
        self.late_sum_s += late;
        self.late_max_s = self.late_max_s.max(late);
    }
}

/// What the live observer reports at the end.
#[derive(Debug)]
pub struct LiveReport {
    /// Pacing statistics.
    pub pacer: Pacer,
    /// Accepted changes and refusals.
    pub changes: u64,
    pub refusals: u64,
}

/// The observer of a live run: the log (if any), then the frame to the live server (paced),
/// the record of parameter changes, and the stop check.
pub struct LiveObserver<'a> {
    log: Option<&'a mut McapLogger<LogFile>>,
    /// The messages when there is no log.
    own: Option<StepMessages>,
    log_every: u64,
    server: &'a LiveServer,
    changes: &'a RefCell<Vec<Change>>,
    /// The values applied so far (for the `/sim/parameters` snapshots).
    values: TunableSet,
    params_channel: Option<u16>,
    params_seq: u32,
    logged: u64,
    pacer: Pacer,
    accepted: u64,
    refused: u64,
    last_time_broadcast: Option<Instant>,
    /// Time of the last sample \[ns\].
    last_t_ns: u64,
    /// Wall time and simulated time of the last frame sent.
    last_frame: Option<(Instant, f64)>,
    /// Time of the last `/viz/wave` sent, and the logged-step count then (no log).
    last_wave_sent: Option<u64>,
    wave_at: u64,
}

impl<'a> LiveObserver<'a> {
    /// The observer; with a log, `/sim/parameters` is added to it and written at t = 0.
    pub fn new(
        mut log: Option<&'a mut McapLogger<LogFile>>,
        info: &RunInfo,
        scene: &SceneGeometry,
        options: &LogOptions,
        server: &'a LiveServer,
        changes: &'a RefCell<Vec<Change>>,
        start: TunableSet,
    ) -> anyhow::Result<Self> {
        let names: Vec<String> = start.params().iter().map(|p| p.name.clone()).collect();
        let params_channel = match log.as_mut() {
            Some(l) => {
                l.keep_log_lines();
                Some(
                    l.add_topic(
                        TOPIC_PARAMETERS,
                        PARAMETERS_SCHEMA,
                        &parameters_schema(&names),
                    )
                    .map_err(|e| anyhow!("cannot start the log: {e}"))?,
                )
            }
            None => None,
        };
        let own = if log.is_none() {
            info.validate()
                .and_then(|_| scene.validate(info))
                .map_err(|e| anyhow!("live view: {e}"))?;
            Some(StepMessages::new(info, scene, options))
        } else {
            None
        };
        let mut o = Self {
            log,
            own,
            log_every: options.log_every,
            server,
            changes,
            values: start,
            params_channel,
            params_seq: 0,
            logged: 0,
            pacer: Pacer::new(server.factor),
            accepted: 0,
            refused: 0,
            last_time_broadcast: None,
            last_t_ns: 0,
            last_frame: None,
            last_wave_sent: None,
            wave_at: 0,
        };
        o.snapshot(0, "", "scenario")
            .map_err(|e| anyhow!("cannot start the log: {}", e.message))?;
        Ok(o)
    }

    /// Write the current values to `/sim/parameters` (log and live).
    fn snapshot(&mut self, t_ns: u64, changed: &str, source: &str) -> Result<(), ObserverError> {
        let factor = self.pacer.factor;
        let bytes = parameters_json(t_ns, changed, source, &self.values, factor);
        if let (Some(l), Some(ch)) = (self.log.as_mut(), self.params_channel) {
            l.write_message(ch, self.params_seq, t_ns, &bytes)
                .map_err(obs_err)?;
        }
        self.params_seq += 1;
        self.server.publish(TOPIC_PARAMETERS, t_ns, &bytes);
        if let Some(ch) = self.server.channels.get(TOPIC_PARAMETERS) {
            *self.server.shared.last_params.lock().expect("parameters") =
                Some((ch.clone(), bytes, t_ns));
        }
        Ok(())
    }

    /// A `/log` line (into the log, whose kept lines are forwarded; else straight out).
    fn line(&mut self, t_ns: u64, warning: bool, text: &str) -> Result<(), ObserverError> {
        match self.log.as_mut() {
            Some(l) => {
                if warning {
                    l.warn(text).map_err(obs_err)
                } else {
                    l.write_log(t_ns, ridecontrol::log::LogLevel::Info, text)
                        .map_err(obs_err)
                }
            }
            None => {
                let level = if warning { 3 } else { 2 };
                self.server
                    .publish(TOPIC_LOG, t_ns, &log_json(t_ns, level, text));
                Ok(())
            }
        }
    }

    fn handle_changes(&mut self) -> Result<(), ObserverError> {
        let changes: Vec<Change> = std::mem::take(&mut *self.changes.borrow_mut());
        for c in changes {
            match c {
                Change::Applied {
                    t_ns,
                    name,
                    old,
                    new,
                    client,
                } => {
                    self.accepted += 1;
                    if let Ok(next) = self.values.with(&name, new) {
                        self.values = next;
                    }
                    let text = format!(
                        "live change at t = {:.3} s: `{name}` {old} -> {new} (client {client})",
                        t_ns as f64 * 1e-9
                    );
                    self.line(t_ns, false, &text)?;
                    self.snapshot(t_ns, &name, &format!("client {client}"))?;
                    if let Some(s) = &self.server.server {
                        s.publish_parameter_values(vec![Parameter::float64(name, new)]);
                    }
                }
                Change::Factor { t_ns, new, client } => {
                    self.accepted += 1;
                    let old = self.pacer.factor;
                    self.pacer.set_factor(new);
                    let text = format!(
                        "live change at t = {:.3} s: `{REALTIME_FACTOR}` {} -> {} (client {client})",
                        t_ns as f64 * 1e-9,
                        factor_param(old),
                        factor_param(new)
                    );
                    self.line(t_ns, false, &text)?;
                    self.snapshot(t_ns, REALTIME_FACTOR, &format!("client {client}"))?;
                    if let Some(s) = &self.server.server {
                        s.publish_parameter_values(vec![Parameter::float64(
                            REALTIME_FACTOR,
                            factor_param(new),
                        )]);
                    }
                }
                Change::Refused { t_ns, text, client } => {
                    self.refused += 1;
                    self.line(
                        t_ns,
                        true,
                        &format!("live request refused (client {client}): {text}"),
                    )?;
                }
            }
        }
        Ok(())
    }

    /// Whether the logged step at `t_s` goes out as a frame: at most one frame per
    /// [`FRAME_S`] of wall time (of due time when paced), the first always. At dt = 0.01 s and
    /// a factor ≤ 1 that is every step; faster runs send every n-th logged step (the log keeps
    /// them all).
    fn frame_due(&mut self, t_s: f64) -> bool {
        let due = match self.last_frame {
            None => true,
            Some((wall, t)) => {
                if self.pacer.factor.is_finite() {
                    (t_s - t) / self.pacer.factor >= FRAME_S * (1.0 - 1e-6)
                } else {
                    wall.elapsed().as_secs_f64() >= FRAME_S
                }
            }
        };
        if due {
            self.last_frame = Some((Instant::now(), t_s));
        }
        due
    }

    /// Pace and send the frame of sample `s` (a logged step).
    fn publish_frame(&mut self, s: &Sample) -> Result<(), ObserverError> {
        let t_ns = (s.t_s * 1e9).round().max(0.0) as u64;
        self.pacer.wait(s.t_s);
        let srv = self.server;
        match (&mut self.log, &mut self.own) {
            (Some(l), _) => {
                if let Some(msgs) = l.step_messages() {
                    for (topic, bytes) in msgs {
                        if topic != TOPIC_VIZ_WAVE {
                            srv.publish(topic, t_ns, bytes);
                        }
                    }
                }
                // The latest wave profile, once.
                if let Some((t, bytes)) = l.last_wave_message() {
                    if self.last_wave_sent != Some(t) {
                        srv.publish(TOPIC_VIZ_WAVE, t, bytes);
                        self.last_wave_sent = Some(t);
                    }
                }
                for (t, line) in l.take_log_lines() {
                    srv.publish(TOPIC_LOG, t, &line);
                }
            }
            (None, Some(m)) => {
                m.format(s).map_err(live_err)?;
                for (topic, bytes) in m.messages() {
                    srv.publish(topic, t_ns, bytes);
                }
                let since = self.logged - self.wave_at;
                if self.last_wave_sent.is_none() || since >= m.wave_every() {
                    m.format_wave(s, t_ns);
                    srv.publish(TOPIC_VIZ_WAVE, t_ns, m.wave_message());
                    self.last_wave_sent = Some(t_ns);
                    self.wave_at = self.logged;
                }
            }
            (None, None) => {}
        }
        // The viewer's clock follows the simulated time (at most every 20 ms of wall time).
        let now = Instant::now();
        if self
            .last_time_broadcast
            .is_none_or(|b| now.duration_since(b) >= Duration::from_millis(20))
        {
            if let Some(h) = &srv.server {
                h.broadcast_time(t_ns);
            }
            self.last_time_broadcast = Some(now);
        }
        Ok(())
    }

    /// The report (pacing, counts).
    pub fn report(self) -> LiveReport {
        LiveReport {
            pacer: self.pacer,
            changes: self.accepted,
            refusals: self.refused,
        }
    }
}

fn obs_err(e: ridecontrol::log::LogError) -> ObserverError {
    ObserverError {
        observer: "mcap".into(),
        message: e.to_string(),
    }
}

fn live_err(e: impl std::fmt::Display) -> ObserverError {
    ObserverError {
        observer: "live".into(),
        message: e.to_string(),
    }
}

impl Observer for LiveObserver<'_> {
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        if let Some(l) = self.log.as_mut() {
            l.record(s)?;
        }
        self.last_t_ns = (s.t_s * 1e9).round().max(0.0) as u64;
        if !self.changes.borrow().is_empty() {
            self.handle_changes()?;
        }
        let logged = match &self.log {
            Some(l) => l.step_messages().is_some(),
            None => s.step.is_multiple_of(self.log_every),
        };
        if logged {
            self.logged += 1;
            if self.frame_due(s.t_s) {
                self.publish_frame(s)?;
            }
        }
        if signals::flag().load(Ordering::Relaxed) {
            let sig = signals::requested().unwrap_or(signals::StopSignal::Int);
            if let Some(l) = self.log.as_mut() {
                l.mark_interrupted(&format!("{} received", sig.name()));
            }
            return Err(signals::stop_error(sig));
        }
        Ok(())
    }

    fn finish(&mut self, failure: Option<&str>) -> Result<(), ObserverError> {
        let r = match self.log.as_mut() {
            Some(l) => {
                let r = l.finish(failure);
                for (t, line) in l.take_log_lines() {
                    self.server.publish(TOPIC_LOG, t, &line);
                }
                r
            }
            None => {
                let t = self.last_t_ns;
                let text = match failure {
                    None => format!("run finished at t = {:.3} s", t as f64 * 1e-9),
                    Some(f) => format!("run ended at t = {:.3} s: {f}", t as f64 * 1e-9),
                };
                self.server.publish(TOPIC_LOG, t, &log_json(t, 2, &text));
                Ok(())
            }
        };
        r
    }
}

/// Write the scenario file `text` (from `scenario_dir`) with the values of `tuned` that
/// differ from `start` put in, to `path` (atomic; a relative `vessel.hull_file` made absolute
/// when `path` is in another folder; a note appended to `notes`).
pub fn save_tuned(
    path: &std::path::Path,
    text: &str,
    scenario_dir: &std::path::Path,
    start: &TunableSet,
    tuned: &TunableSet,
) -> anyhow::Result<()> {
    use ridecontrol::scenario::tunable::Field;
    let mut v: serde_json::Value = serde_json::from_str(text).context("scenario JSON")?;
    for p in tuned.params() {
        let value = tuned.field_value(p.field);
        if start.field_value(p.field).to_bits() == value.to_bits() {
            continue;
        }
        let ptr = match p.field {
            Field::Gain { loop_index, gain } => {
                format!("/controller/loops/{loop_index}/{}", gain.key())
            }
            Field::Bias { kind } => match kind {
                ridecontrol::actuators::ActuatorKind::Tfoil => "/actuators/tfoil/bias_deg".into(),
                ridecontrol::actuators::ActuatorKind::Trimtab => {
                    "/actuators/trimtab/bias_deg".into()
                }
            },
        };
        let (parent, key) = ptr.rsplit_once('/').expect("pointer has a parent");
        let obj = v
            .pointer_mut(parent)
            .and_then(|o| o.as_object_mut())
            .ok_or_else(|| anyhow!("scenario has no `{parent}`"))?;
        obj.insert(key.to_string(), serde_json::json!(value));
    }
    let out_dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let same = std::fs::canonicalize(out_dir).ok() == std::fs::canonicalize(scenario_dir).ok();
    if !same {
        if let Some(x) = v.pointer_mut("/vessel/hull_file") {
            if let Some(rel) = x.as_str() {
                if std::path::Path::new(rel).is_relative() {
                    let base =
                        std::fs::canonicalize(scenario_dir).unwrap_or(scenario_dir.to_path_buf());
                    *x = serde_json::Value::String(base.join(rel).to_string_lossy().into_owned());
                }
            }
        }
    }
    if let Some(o) = v.as_object_mut() {
        let old = o
            .get("notes")
            .and_then(|n| n.as_str())
            .unwrap_or("")
            .to_string();
        let note =
            "Gains and biases as last set in a live run (`ridecontrol run --live --save-tuned`).";
        if !old.contains(note) {
            o.insert(
                "notes".into(),
                serde_json::Value::String(format!("{old} {note}").trim().to_string()),
            );
        }
    }
    super::io::write_json(path, &v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameters_schema_passes_the_viewer_rules_and_describes_its_messages() {
        let names = vec![
            "controller.loops.tfoil_pitch.kp".to_string(),
            "actuators.trimtab.bias_deg".to_string(),
        ];
        let schema = parameters_schema(&names);
        let v = ridecontrol::log::schema::viewer_rule_violations(&schema);
        assert!(v.is_empty(), "{v:?}");
        let c: ridecontrol::control::ControllerConfig = serde_json::from_str(
            r#"{"type": "pid", "loops": [{"name": "tfoil_pitch", "actuators": ["tfoil"], "signal": "pitch_rate", "kp": -0.3}]}"#,
        )
        .unwrap();
        let a = serde_json::from_str(
            r#"{"demihulls": 1, "tfoil": {"lt_m": 1.0, "area_per_foil_m2": 0.02, "aspect_ratio": 3.0},
                "trimtab": {"x_m": -1.7, "area_per_foil_m2": 0.02, "aspect_ratio": 4.0}}"#,
        )
        .unwrap();
        let t = TunableSet::new(Some(&a), &c).unwrap();
        let names: Vec<String> = t.params().iter().map(|p| p.name.clone()).collect();
        let schema = parameters_schema(&names);
        let msg: serde_json::Value = serde_json::from_slice(&parameters_json(
            10_000_000,
            "",
            "scenario",
            &t,
            f64::INFINITY,
        ))
        .unwrap();
        for k in schema["required"].as_array().unwrap() {
            assert!(msg.get(k.as_str().unwrap()).is_some(), "{k} missing");
        }
        assert_eq!(msg["t_s"], serde_json::json!(0.01));
        assert_eq!(msg["realtime_factor"], serde_json::json!(0.0));
        assert_eq!(
            msg["controller_loops_tfoil_pitch_kp"],
            serde_json::json!(-0.3)
        );
    }

    #[test]
    fn realtime_factors() {
        assert_eq!(parse_factor("inf"), Ok(f64::INFINITY));
        assert_eq!(parse_factor("2.5"), Ok(2.5));
        assert!(parse_factor("0").is_err());
        assert!(parse_factor("-1").is_err());
        assert!(parse_factor("nan").is_err());
        assert!(parse_factor("1e9").is_err());
    }
}
