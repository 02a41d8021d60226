//! The MCAP observer: schemas and channels per run, metadata and attachment first, one
//! message per logged step on every per-step topic, events on `/log`, summary at the end.

use super::file::{LogFile, LogSink};
use super::info::{LogOptions, RunInfo, SceneGeometry, CRATE_VERSION};
use super::mcap_out::McapOut;
use super::messages::{hull_scene_json, log_json, topic_schemas, StepMessages};
use super::LogError;
use crate::sim::{Observer, ObserverError, Sample};
use crate::units::rad_to_deg;
use mcap::Summary;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

/// Topic of the hull motions.
pub const TOPIC_MOTION: &str = "/sim/motion";
/// Topic of the actuator states.
pub const TOPIC_ACTUATORS: &str = "/sim/actuators";
/// Topic of the control loops.
pub const TOPIC_CONTROLLER: &str = "/sim/controller";
/// Topic of the wave elevations.
pub const TOPIC_WAVE: &str = "/sim/wave";
/// Topic of the forces and moments.
pub const TOPIC_FORCES: &str = "/sim/forces";
/// Topic of the world → hull transform.
pub const TOPIC_TF_HULL: &str = "/tf/hull";
/// Topic of the hull → actuator transforms (one `foxglove.FrameTransforms` per step).
pub const TOPIC_TF_ACTUATORS: &str = "/tf/actuators";
/// Topic of the 3-D hull scene (once, at t = 0).
pub const TOPIC_VIZ_HULL: &str = "/viz/hull";
/// Topic of the optional wave profile.
pub const TOPIC_VIZ_WAVE: &str = "/viz/wave";
/// Topic of the run's log lines.
pub const TOPIC_LOG: &str = "/log";

/// `foxglove.Log` levels used here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogLevel {
    /// Information (start, end, end of a saturation episode).
    Info = 2,
    /// Warning (start of a saturation episode, caller warnings).
    Warning = 3,
    /// Error (failed run).
    Error = 4,
}

/// Outcome of a closed log.
#[derive(Debug)]
pub struct ClosedLog<W> {
    /// The sink, completed (for a [`LogFile`], renamed into place).
    pub sink: W,
    /// The MCAP summary as written (statistics, channels, indexes).
    pub summary: Summary,
    /// `None` for a run that completed, else the failure reason.
    pub failure: Option<String>,
    /// Why the run was interrupted ([`McapLogger::mark_interrupted`]), if it was.
    pub interrupted: Option<String>,
    /// Number of steps logged on each per-step topic.
    pub logged_steps: u64,
}

#[derive(Debug, Default, Clone, Copy)]
struct Saturation {
    angle: bool,
    rate: bool,
    angle_since_s: f64,
    rate_since_s: f64,
    angle_episodes: u64,
    rate_episodes: u64,
}

/// MCAP logger of one simulation run (implements [`Observer`]).
///
/// Life cycle: [`McapLogger::new`] (or [`McapLogger::create`] for a file) writes the header,
/// schemas, channels, the `scenario` metadata, the scenario attachment, `/viz/hull` and the
/// start line on `/log`; [`Observer::record`] logs each sample (every `log_every`-th step);
/// [`Observer::finish`] writes the end (or failure) line; [`McapLogger::close`] writes the
/// `summary` metadata with the caller's metrics, finishes the MCAP file (summary section,
/// indexes, footer) and completes the sink. A logger dropped without `close` (panic,
/// interruption) still finishes its file, marked failed.
///
/// A sample with a non-finite number is an error: nothing of that step is written, the
/// failure goes to `/log` and the run should stop (the simulator stops on an observer error).
pub struct McapLogger<W: LogSink> {
    writer: Option<McapOut<W>>,
    channels: Vec<u16>,
    viz_wave_channel: Option<u16>,
    log_channel: u16,
    actuators: Vec<String>,
    loops: Vec<String>,
    /// The per-step messages (the live view reads them too).
    msgs: StepMessages,
    log_every: u64,
    /// Whether the last recorded sample was logged (its messages are in `msgs`), and with a
    /// `/viz/wave` message.
    step_logged: bool,
    wave_logged: bool,
    /// Time of the last `/viz/wave` message \[ns\].
    last_wave_ns: Option<u64>,
    /// Set by [`McapLogger::mark_interrupted`]: why the run stopped early.
    interrupted: Option<String>,
    /// `/log` messages written since the last [`McapLogger::take_log_lines`], when kept.
    kept_lines: Option<Vec<(u64, Vec<u8>)>>,
    last_step: Option<u64>,
    last_t_ns: Option<u64>,
    last_t_s: f64,
    last_log_ns: Option<u64>,
    log_seq: u32,
    viz_seq: u32,
    logged_steps: u64,
    sat: Vec<Saturation>,
    warnings: u64,
    finished: bool,
    failure: Option<String>,
}

impl<W: LogSink> std::fmt::Debug for McapLogger<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapLogger")
            .field("actuators", &self.actuators)
            .field("loops", &self.loops)
            .field("logged_steps", &self.logged_steps)
            .field("finished", &self.finished)
            .field("failure", &self.failure)
            .finish_non_exhaustive()
    }
}

fn mcap_err(context: &'static str) -> impl FnOnce(std::io::Error) -> LogError {
    move |source| LogError::Write { context, source }
}

/// Uncompressed size past which a chunk is closed: the `mcap` crate's default, 1 MiB, which
/// every MCAP library uses (foxglove/mcap PR #1659). 4 MiB and 8 MiB chunks made the file
/// only 0.3 % smaller; readers load whole chunks, so smaller is kinder to them.
const CHUNK_SIZE: usize = 1 << 20;

fn t_to_ns(t_s: f64) -> Option<u64> {
    let ns = (t_s * 1e9).round();
    (t_s.is_finite() && t_s >= 0.0 && ns < 1.8e19).then_some(ns as u64)
}

/// Hex SHA-256 of `text`.
pub fn sha256_hex(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

impl McapLogger<LogFile> {
    /// Open a log file at `path` (see [`LogFile`]: no overwrite unless `force`, temporary
    /// name until closed) and start the log in it.
    pub fn create(
        path: &Path,
        force: bool,
        info: &RunInfo,
        scene: &SceneGeometry,
        options: LogOptions,
    ) -> Result<Self, LogError> {
        let file = LogFile::create(path, force)?;
        Self::new(file, info, scene, options)
    }
}

impl<W: LogSink> McapLogger<W> {
    /// Start a log in `sink`: validate the inputs, write the header (profile `""`, library
    /// `ridecontrol/<version>`), the schemas and channels, the `scenario` metadata, the
    /// scenario attachment, the `/viz/hull` scene and the start line on `/log`.
    pub fn new(
        sink: W,
        info: &RunInfo,
        scene: &SceneGeometry,
        options: LogOptions,
    ) -> Result<Self, LogError> {
        info.validate()?;
        scene.validate(info)?;
        options.validate()?;
        let mut w = McapOut::new(
            sink,
            "",
            &format!("ridecontrol/{CRATE_VERSION}"),
            options.compression_level as i32,
            options.lazy_match_finder,
            CHUNK_SIZE,
            options.compression_threads == 1,
        )
        .map_err(mcap_err("header"))?;

        let schemas = topic_schemas(info, &options);
        let mut channels = Vec::new();
        let mut viz_hull = 0;
        let mut viz_wave_channel = None;
        let mut log_channel = 0;
        // Every schema once, in the order of first use, then the channels.
        let mut sids: Vec<(&str, u16)> = Vec::new();
        for t in &schemas {
            if !sids.iter().any(|(n, _)| *n == t.schema_name) {
                let sid = w
                    .add_schema(t.schema_name, "jsonschema", &t.schema)
                    .map_err(mcap_err("schema"))?;
                sids.push((t.schema_name, sid));
            }
        }
        for t in &schemas {
            let sid = sids
                .iter()
                .find(|(n, _)| *n == t.schema_name)
                .map(|p| p.1)
                .expect("added above");
            let ch = w
                .add_channel(sid, t.topic, "json")
                .map_err(mcap_err("channel"))?;
            match t.topic {
                TOPIC_VIZ_HULL => viz_hull = ch,
                TOPIC_VIZ_WAVE => viz_wave_channel = Some(ch),
                TOPIC_LOG => log_channel = ch,
                _ => channels.push(ch),
            }
        }

        // Metadata and attachment before the first message (both close the current chunk).
        let mut m = BTreeMap::new();
        let mut put = |k: &str, v: String| {
            m.insert(k.to_string(), v);
        };
        put("scenario", info.scenario_name.clone());
        put("scenario_sha256", sha256_hex(&info.scenario_text));
        put("seed", info.seed.to_string());
        put("dt_s", format!("{:?}", info.dt_s));
        put("duration_s", format!("{:?}", info.duration_s));
        put("speed_kn", format!("{:?}", info.speed_kn));
        put("sea", info.sea.clone());
        put("controller", info.controller.clone());
        put("crate_version", info.crate_version.clone());
        put(
            "git_commit",
            info.git_commit.clone().unwrap_or_else(|| "unknown".into()),
        );
        put("log_every", options.log_every.to_string());
        put("actuators", info.actuators.join(","));
        put("loops", info.loops.join(","));
        put(
            "pitch_convention",
            "/sim/* report pitch, pitch rates and pitch moments bow-up positive; /tf/hull \
             rotates by the internal pitch (bow-down positive) about +y, which is the same \
             attitude in the viewer's x-forward, z-up frame"
                .into(),
        );
        put(
            "actuator_frames",
            "/tf/actuators: one transform per actuator, hull -> <actuator>, translation = \
             pivot or hinge, rotation = -actual angle about +y (a positive angle lifts the \
             leading edge)"
                .into(),
        );
        w.metadata("scenario", &m)
            .map_err(mcap_err("scenario metadata"))?;
        w.attachment(
            0,
            0,
            &format!("{}.json", info.scenario_name),
            "application/json",
            info.scenario_text.as_bytes(),
        )
        .map_err(mcap_err("scenario attachment"))?;

        let hull = hull_scene_json(scene);
        w.message(viz_hull, 0, 0, 0, &hull)
            .map_err(mcap_err("/viz/hull"))?;

        let msgs = StepMessages::new(info, scene, &options);
        let mut logger = Self {
            writer: Some(w),
            channels,
            viz_wave_channel,
            log_channel,
            actuators: info.actuators.clone(),
            loops: info.loops.clone(),
            msgs,
            log_every: options.log_every,
            step_logged: false,
            wave_logged: false,
            last_wave_ns: None,
            interrupted: None,
            kept_lines: None,
            last_step: None,
            last_t_ns: None,
            last_t_s: 0.0,
            last_log_ns: None,
            log_seq: 0,
            viz_seq: 0,
            logged_steps: 0,
            sat: vec![Saturation::default(); info.actuators.len()],
            warnings: 0,
            finished: false,
            failure: None,
        };
        logger.write_log(
            0,
            LogLevel::Info,
            &format!(
                "run started: scenario `{}`, seed {}, dt {} s, duration {} s, logging every {} step(s)",
                info.scenario_name, info.seed, info.dt_s, info.duration_s, options.log_every
            ),
        )?;
        Ok(logger)
    }

    /// The per-step messages of the last recorded sample, as (topic, JSON text) in the order
    /// of [`crate::log::PER_STEP`], then `/viz/wave` when one was written at that step; `None`
    /// when that sample was not logged (`log_every`). The live view sends these bytes.
    pub fn step_messages(&self) -> Option<impl Iterator<Item = (&'static str, &[u8])> + '_> {
        self.step_logged.then(|| {
            let wave = self
                .wave_logged
                .then(|| (TOPIC_VIZ_WAVE, self.msgs.wave_message()));
            self.msgs.messages().chain(wave)
        })
    }

    /// The last `/viz/wave` message written (its time \[ns\] and text), if any.
    pub fn last_wave_message(&self) -> Option<(u64, &[u8])> {
        self.last_wave_ns.map(|t| (t, self.msgs.wave_message()))
    }

    /// Add a topic with a JSON schema (`jsonschema`, messages `json`) to the log, e.g. a
    /// record of live parameter changes; returns its channel for
    /// [`McapLogger::write_message`]. Allowed at any time before the log is finished.
    pub fn add_topic(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &serde_json::Value,
    ) -> Result<u16, LogError> {
        let text = serde_json::to_vec(schema).expect("schema serialises");
        let w = self.writer()?;
        let sid = w
            .add_schema(schema_name, "jsonschema", &text)
            .map_err(mcap_err("schema"))?;
        w.add_channel(sid, topic, "json")
            .map_err(mcap_err("channel"))
    }

    /// Write one JSON message on a channel from [`McapLogger::add_topic`] at `t_ns` (log and
    /// publish time) with sequence number `sequence`.
    pub fn write_message(
        &mut self,
        channel: u16,
        sequence: u32,
        t_ns: u64,
        json: &[u8],
    ) -> Result<(), LogError> {
        if self.finished {
            return Err(LogError::Closed("the run was finished".into()));
        }
        self.writer()?
            .message(channel, sequence, t_ns, t_ns, json)
            .map_err(mcap_err("message"))
    }

    /// Keep every `/log` message written from now on for [`McapLogger::take_log_lines`]
    /// (the live view forwards them).
    pub fn keep_log_lines(&mut self) {
        self.kept_lines.get_or_insert_with(Vec::new);
    }

    /// The `/log` messages (time \[ns\], JSON text) written since the last call, when
    /// [`McapLogger::keep_log_lines`] was called.
    pub fn take_log_lines(&mut self) -> Vec<(u64, Vec<u8>)> {
        self.kept_lines
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }

    /// Time of the last recorded sample \[ns\] (0 before the first).
    pub fn last_t_ns(&self) -> u64 {
        self.last_t_ns.unwrap_or(0)
    }

    /// Mark the run as interrupted (a signal, a user's stop) before it is finished: the end
    /// line on `/log` and the `summary` metadata then say `interrupted` with `reason` and
    /// the simulated time reached, instead of a failure, whatever failure
    /// [`Observer::finish`] is given (the stop itself). A failure recorded earlier stays.
    pub fn mark_interrupted(&mut self, reason: &str) {
        if self.interrupted.is_none() {
            self.interrupted = Some(reason.to_string());
        }
    }

    /// Steps logged so far on each per-step topic.
    pub fn logged_steps(&self) -> u64 {
        self.logged_steps
    }

    /// Failure recorded so far (a rejected sample, or the reason given to `finish`).
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    fn writer(&mut self) -> Result<&mut McapOut<W>, LogError> {
        self.writer
            .as_mut()
            .ok_or_else(|| LogError::Closed("the log is closed".into()))
    }

    /// Write one `/log` line at `t_ns` (moved 1 ns past the previous line if needed, so
    /// `/log` times stay strictly increasing).
    pub fn write_log(&mut self, t_ns: u64, level: LogLevel, message: &str) -> Result<(), LogError> {
        let t = match self.last_log_ns {
            Some(last) if t_ns <= last => last + 1,
            _ => t_ns,
        };
        let text = log_json(t, level as u64, message);
        let (ch, seq) = (self.log_channel, self.log_seq);
        self.writer()?
            .message(ch, seq, t, t, &text)
            .map_err(mcap_err("/log"))?;
        if let Some(kept) = &mut self.kept_lines {
            kept.push((t, text));
        }
        self.log_seq += 1;
        self.last_log_ns = Some(t);
        Ok(())
    }

    /// A warning on `/log` at the time of the last sample (counted in the summary).
    pub fn warn(&mut self, message: &str) -> Result<(), LogError> {
        self.warnings += 1;
        let t = self.last_t_ns.unwrap_or(0);
        self.write_log(t, LogLevel::Warning, message)
    }

    fn bad(&self, s: &Sample, message: String) -> LogError {
        LogError::BadSample {
            step: s.step,
            t_s: s.t_s,
            message,
        }
    }

    fn check_sample(&self, s: &Sample) -> Result<u64, LogError> {
        let t_ns = t_to_ns(s.t_s)
            .ok_or_else(|| self.bad(s, format!("time {} s is not a finite time ≥ 0", s.t_s)))?;
        if let (Some(step), Some(t)) = (self.last_step, self.last_t_ns) {
            if s.step <= step || t_ns <= t {
                return Err(self.bad(
                    s,
                    format!(
                        "steps and times must increase (previous step {step} at {} ns, \
                         this {t_ns} ns)",
                        t
                    ),
                ));
            }
        }
        if s.step > u64::from(u32::MAX) {
            return Err(self.bad(s, "step index beyond the MCAP sequence range (u32)".into()));
        }
        let act_ok = s.actuators.len() == self.actuators.len()
            && s.actuators
                .iter()
                .zip(&self.actuators)
                .all(|(a, n)| &a.name == n);
        if !act_ok {
            let got: Vec<&str> = s.actuators.iter().map(|a| a.name.as_str()).collect();
            return Err(self.bad(
                s,
                format!("actuators {got:?}, expected {:?}", self.actuators),
            ));
        }
        let loops_ok = s.loops.len() == self.loops.len()
            && s.loops.iter().zip(&self.loops).all(|(l, n)| &l.name == n);
        if !loops_ok {
            let got: Vec<&str> = s.loops.iter().map(|l| l.name.as_str()).collect();
            return Err(self.bad(s, format!("loops {got:?}, expected {:?}", self.loops)));
        }
        Ok(t_ns)
    }

    /// Edge-triggered saturation episodes, checked on every step (logged or not).
    fn saturation_events(&mut self, s: &Sample, t_ns: u64) -> Result<(), LogError> {
        for i in 0..s.actuators.len() {
            let a = &s.actuators[i];
            let st = self.sat[i];
            let mut lines: Vec<(LogLevel, String)> = Vec::new();
            let mut new = st;
            if a.at_angle_limit && !st.angle {
                new.angle = true;
                new.angle_since_s = s.t_s;
                new.angle_episodes += 1;
                lines.push((
                    LogLevel::Warning,
                    format!(
                        "{}: angle limit reached at t = {:.3} s (actual {:.2} deg)",
                        a.name,
                        s.t_s,
                        rad_to_deg(a.actual_rad)
                    ),
                ));
            } else if !a.at_angle_limit && st.angle {
                new.angle = false;
                lines.push((
                    LogLevel::Info,
                    format!(
                        "{}: angle limit released at t = {:.3} s after {:.3} s",
                        a.name,
                        s.t_s,
                        s.t_s - st.angle_since_s
                    ),
                ));
            }
            if a.at_rate_limit && !st.rate {
                new.rate = true;
                new.rate_since_s = s.t_s;
                new.rate_episodes += 1;
                lines.push((
                    LogLevel::Warning,
                    format!(
                        "{}: rate limit reached at t = {:.3} s ({:.1} deg/s)",
                        a.name,
                        s.t_s,
                        rad_to_deg(a.rate_rad_s)
                    ),
                ));
            } else if !a.at_rate_limit && st.rate {
                new.rate = false;
                lines.push((
                    LogLevel::Info,
                    format!(
                        "{}: rate limit released at t = {:.3} s after {:.3} s",
                        a.name,
                        s.t_s,
                        s.t_s - st.rate_since_s
                    ),
                ));
            }
            self.sat[i] = new;
            for (level, line) in lines {
                self.write_log(t_ns, level, &line)?;
            }
        }
        Ok(())
    }

    fn record_inner(&mut self, s: &Sample) -> Result<(), LogError> {
        if let Some(f) = &self.failure {
            return Err(LogError::Closed(format!("the run failed earlier: {f}")));
        }
        if self.finished {
            return Err(LogError::Closed("the run was finished".into()));
        }
        let t_ns = self.check_sample(s)?;
        // Every step, logged or not: a non-finite value stops the run before anything of the
        // step is written.
        if let Some((field, value)) = first_non_finite(s) {
            return Err(LogError::NonFinite {
                topic: "(sample)".into(),
                field,
                value,
                step: s.step,
                t_s: s.t_s,
            });
        }
        self.saturation_events(s, t_ns)?;
        self.last_step = Some(s.step);
        self.last_t_ns = Some(t_ns);
        self.last_t_s = s.t_s;
        if !s.step.is_multiple_of(self.log_every) {
            self.step_logged = false;
            return Ok(());
        }
        self.step_logged = false;
        self.wave_logged = false;
        self.msgs.format(s)?;
        let wave = match self.viz_wave_channel {
            // Finite: the same elevations passed the /sim/wave check above.
            Some(ch) if self.logged_steps.is_multiple_of(self.msgs.wave_every()) => {
                self.msgs.format_wave(s, t_ns);
                Some(ch)
            }
            _ => None,
        };
        let seq = s.step as u32;
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| LogError::Closed("the log is closed".into()))?;
        for ((_, b), &ch) in self.msgs.messages().zip(&self.channels) {
            w.message(ch, seq, t_ns, t_ns, b)
                .map_err(mcap_err("per-step message"))?;
        }
        if let Some(ch) = wave {
            w.message(ch, self.viz_seq, t_ns, t_ns, self.msgs.wave_message())
                .map_err(mcap_err("/viz/wave"))?;
            self.viz_seq += 1;
            self.wave_logged = true;
            self.last_wave_ns = Some(t_ns);
        }
        self.logged_steps += 1;
        self.step_logged = true;
        Ok(())
    }

    fn finish_inner(&mut self, failure: Option<&str>) -> Result<(), LogError> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        if let Some(f) = failure {
            if self.failure.is_none() && self.interrupted.is_none() {
                self.failure = Some(f.to_string());
            }
        }
        let t = self.last_t_ns.unwrap_or(0);
        let line = match (&self.failure, &self.interrupted) {
            (None, Some(why)) => (
                LogLevel::Warning,
                format!(
                    "run INTERRUPTED at t = {:.3} s ({why}): {} steps logged",
                    self.last_t_s, self.logged_steps
                ),
            ),
            (None, None) => (
                LogLevel::Info,
                format!(
                    "run finished at t = {:.3} s: {} steps logged",
                    self.last_t_s, self.logged_steps
                ),
            ),
            (Some(f), _) => (
                LogLevel::Error,
                format!(
                    "run FAILED at t = {:.3} s ({} steps logged): {f}",
                    self.last_t_s, self.logged_steps
                ),
            ),
        };
        self.write_log(t, line.0, &line.1)
    }

    /// Write the `summary` metadata (the caller's `metrics`, plus `status` = `ok` / `failed` /
    /// `interrupted` (with `interrupted_reason` and `interrupted_at_t_s`), `failure_reason`, `logged_steps`, `log_every`, `last_t_s`, `wave_profile_every_steps`,
    /// `warnings` and saturation-episode counts `saturation.<actuator>.angle_episodes` /
    /// `.rate_episodes`), finish the MCAP file and complete the sink. A metric whose name
    /// collides with one of those keys is stored as `metric.<name>`. Metric values are
    /// written as text (`{:?}` of the f64, so a non-finite metric reads `NaN`).
    ///
    /// If [`Observer::finish`] was not called, the run is marked failed ("ended without
    /// finish").
    ///
    /// `close` takes `&mut self`, so a caller holding only a mutable reference (the simulator
    /// owning the logger as an observer) can close it; a second call is an error.
    pub fn close(&mut self, metrics: &BTreeMap<String, f64>) -> Result<ClosedLog<W>, LogError> {
        self.finalize(metrics)
    }

    fn summary_metadata(&self, metrics: &BTreeMap<String, f64>) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        let status = match (&self.failure, &self.interrupted) {
            (Some(_), _) => "failed",
            (None, Some(_)) => "interrupted",
            (None, None) => "ok",
        };
        m.insert("status".to_string(), status.to_string());
        m.insert(
            "failure_reason".to_string(),
            self.failure.clone().unwrap_or_default(),
        );
        if let (None, Some(why)) = (&self.failure, &self.interrupted) {
            m.insert("interrupted_reason".to_string(), why.clone());
            m.insert(
                "interrupted_at_t_s".to_string(),
                format!("{:?}", self.last_t_s),
            );
        }
        m.insert("logged_steps".into(), self.logged_steps.to_string());
        m.insert("log_every".into(), self.log_every.to_string());
        m.insert("last_t_s".into(), format!("{:?}", self.last_t_s));
        let wave_every = match self.viz_wave_channel {
            Some(_) => self.msgs.wave_every().to_string(),
            None => "none".to_string(),
        };
        m.insert("wave_profile_every_steps".into(), wave_every);
        m.insert("warnings".into(), self.warnings.to_string());
        for (n, s) in self.actuators.iter().zip(&self.sat) {
            m.insert(
                format!("saturation.{n}.angle_episodes"),
                s.angle_episodes.to_string(),
            );
            m.insert(
                format!("saturation.{n}.rate_episodes"),
                s.rate_episodes.to_string(),
            );
        }
        for (k, v) in metrics {
            let key = if m.contains_key(k) {
                format!("metric.{k}")
            } else {
                k.clone()
            };
            m.insert(key, format!("{v:?}"));
        }
        m
    }

    fn finalize(&mut self, metrics: &BTreeMap<String, f64>) -> Result<ClosedLog<W>, LogError> {
        if self.writer.is_none() {
            return Err(LogError::Closed("the log is closed".into()));
        }
        if !self.finished {
            self.finish_inner(Some("the run ended without Observer::finish (interrupted)"))?;
        }
        let meta = self.summary_metadata(metrics);
        let mut w = self.writer.take().expect("checked above");
        w.metadata("summary", &meta)
            .map_err(mcap_err("summary metadata"))?;
        let (mut sink, summary) = w.finish().map_err(mcap_err("finish"))?;
        sink.complete().map_err(|source| LogError::Io {
            action: "cannot complete the log",
            path: "<sink>".into(),
            source,
        })?;
        Ok(ClosedLog {
            sink,
            summary,
            failure: self.failure.clone(),
            interrupted: self.interrupted.clone().filter(|_| self.failure.is_none()),
            logged_steps: self.logged_steps,
        })
    }
}

/// The first non-finite number in `s`, with its field path (`actuators[2].force_n`).
fn first_non_finite(s: &Sample) -> Option<(String, f64)> {
    let top = [
        ("heave_m", s.heave_m),
        ("heave_vel_mps", s.heave_vel_mps),
        ("heave_acc_mps2", s.heave_acc_mps2),
        ("pitch_rad", s.pitch_rad),
        ("pitch_rate_rad_s", s.pitch_rate_rad_s),
        ("pitch_acc_rad_s2", s.pitch_acc_rad_s2),
        ("accel_bow_mps2", s.accel_bow_mps2),
        ("accel_cg_mps2", s.accel_cg_mps2),
        ("accel_stern_mps2", s.accel_stern_mps2),
        ("wave_bow_m", s.wave_bow_m),
        ("wave_cg_m", s.wave_cg_m),
        ("wave_stern_m", s.wave_stern_m),
        ("wave_force_n", s.wave_force_n),
        ("wave_moment_nm", s.wave_moment_nm),
        ("radiation_force_n", s.radiation_force_n),
        ("radiation_moment_nm", s.radiation_moment_nm),
    ];
    if let Some(&(f, v)) = top.iter().find(|(_, v)| !v.is_finite()) {
        return Some((f.to_string(), v));
    }
    for a in &s.actuators {
        let fields = [
            ("command_rad", a.command_rad),
            ("actual_rad", a.actual_rad),
            ("rate_rad_s", a.rate_rad_s),
            ("alpha_eff_rad", a.alpha_eff_rad),
            ("force_n", a.force_n),
            ("moment_nm", a.moment_nm),
            ("wave_elevation_m", a.wave_elevation_m),
        ];
        if let Some(&(f, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            return Some((format!("actuators[{}].{f}", a.name), v));
        }
    }
    for l in &s.loops {
        let fields = [
            ("measured", l.measured),
            ("error", l.error),
            ("p", l.p),
            ("i", l.i),
            ("d", l.d),
            ("output", l.output),
        ];
        if let Some(&(f, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            return Some((format!("loops[{}].{f}", l.name), v));
        }
    }
    None
}

impl<W: LogSink> Observer for McapLogger<W> {
    fn record(&mut self, sample: &Sample) -> Result<(), ObserverError> {
        self.record_inner(sample).map_err(|e| {
            let message = e.to_string();
            if self.failure.is_none() && !matches!(e, LogError::Closed(_)) {
                self.failure = Some(message.clone());
                let t = self.last_t_ns.unwrap_or(0);
                let _ = self.write_log(t, LogLevel::Error, &message);
            }
            ObserverError {
                observer: "mcap".into(),
                message,
            }
        })
    }

    /// Write the end line (or the failure line) on `/log`. The file stays open for
    /// [`McapLogger::close`], which adds the metrics.
    fn finish(&mut self, failure: Option<&str>) -> Result<(), ObserverError> {
        self.finish_inner(failure).map_err(|e| ObserverError {
            observer: "mcap".into(),
            message: e.to_string(),
        })
    }
}

impl<W: LogSink> Drop for McapLogger<W> {
    /// A logger dropped before `close` (panic, early return) still leaves a finished,
    /// readable file marked failed. Errors are ignored here.
    fn drop(&mut self) {
        if self.writer.is_some() {
            if !self.finished {
                let _ = self.finish_inner(Some(
                    "the log was dropped before the run finished (interrupted or panicked)",
                ));
            }
            let _ = self.finalize(&BTreeMap::new());
        }
    }
}
