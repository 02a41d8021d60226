//! The per-step messages of a run as the log writes them: the JSON text of `/sim/motion`,
//! `/sim/actuators`, `/sim/controller`, `/sim/wave`, `/sim/forces`, `/tf/hull` and
//! `/tf/actuators` for one [`Sample`], and the optional `/viz/wave` profile, formatted into
//! reused buffers ([`StepMessages`]). The MCAP logger writes them to its file; the live view
//! (`ridecontrol run --live`) sends the same bytes to its viewers, so both carry the same
//! messages. [`topic_schemas`] gives every topic's schema name and text.

use super::info::{LogOptions, RunInfo, SceneGeometry};
use super::json::{JsonBuf, QUATERNION_DECIMALS, QUATERNION_DIGITS};
use super::writer::{
    TOPIC_ACTUATORS, TOPIC_CONTROLLER, TOPIC_FORCES, TOPIC_LOG, TOPIC_MOTION, TOPIC_TF_ACTUATORS,
    TOPIC_TF_HULL, TOPIC_VIZ_HULL, TOPIC_VIZ_WAVE, TOPIC_WAVE,
};
use super::{scene, schema, LogError};
use crate::sim::Sample;
use crate::units::rad_to_deg;

/// Field names of one actuator / loop, built once.
#[derive(Debug)]
struct Names {
    act: Vec<[String; 6]>,
    lp: Vec<[String; 6]>,
    wave: Vec<String>,
    force: Vec<[String; 2]>,
}

/// Resolution of signal values by unit, as decimals: each is written with
/// `LogOptions::significant_digits` but no finer than 10^-decimals of its unit (unless
/// `LogOptions::unit_resolution` is off). These steps lie far below what the model resolves,
/// yet they trim the digits that carry no information (and that zstd cannot compress) from
/// values of ordinary size: a heave of 0.241117 m is written 0.24112.
pub(super) const DEC_M: i32 = 5; // 0.01 mm
const DEC_MPS: i32 = 5; // 0.01 mm/s
const DEC_MPS2: i32 = 4; // 0.1 mm/s² (1e-5 g)
const DEC_DEG: i32 = 4; // 1e-4 deg (1.7 µrad)
const DEC_DPS: i32 = 4; // 1e-4 deg/s
const DEC_DPS2: i32 = 3; // 1e-3 deg/s²
const DEC_N: i32 = 1; // 0.1 N
const DEC_NM: i32 = 0; // 1 N·m
const DEC_SI: i32 = 6; // loop signals in SI units (m, m/s, rad, rad/s): 1e-6

/// Per-step message slots, in write order.
const SLOT_MOTION: usize = 0;
const SLOT_ACTUATORS: usize = 1;
const SLOT_CONTROLLER: usize = 2;
const SLOT_WAVE: usize = 3;
const SLOT_FORCES: usize = 4;
const SLOT_TF_HULL: usize = 5;
const SLOT_TF_ACTUATORS: usize = 6;
/// Number of per-step topics (one message each per logged step).
pub(super) const PER_STEP_TOPICS: usize = 7;

/// The topics of the per-step messages, in the order of [`StepMessages::messages`].
pub const PER_STEP: [&str; PER_STEP_TOPICS] = [
    TOPIC_MOTION,
    TOPIC_ACTUATORS,
    TOPIC_CONTROLLER,
    TOPIC_WAVE,
    TOPIC_FORCES,
    TOPIC_TF_HULL,
    TOPIC_TF_ACTUATORS,
];

/// One topic of a run's log: its name, the name of its schema and the schema's JSON text
/// (encoding `jsonschema`; messages `json`).
#[derive(Debug, Clone, PartialEq)]
pub struct TopicSchema {
    /// Topic (`/sim/motion`).
    pub topic: &'static str,
    /// Schema name (`catamaran.Motion`, `foxglove.FrameTransform`).
    pub schema_name: &'static str,
    /// Schema text (JSON).
    pub schema: Vec<u8>,
}

/// The schema of every topic of a run's log, in channel order: the seven per-step topics,
/// `/viz/hull`, `/viz/wave` (when `options.wave_profile_hz` is set) and `/log`.
pub fn topic_schemas(info: &RunInfo, options: &LogOptions) -> Vec<TopicSchema> {
    let a = &info.actuators;
    let text = |v: serde_json::Value| serde_json::to_vec(&v).expect("schema serialises");
    let t = |topic, schema_name, v| TopicSchema {
        topic,
        schema_name,
        schema: text(v),
    };
    let mut out = vec![
        t(TOPIC_MOTION, schema::MOTION, schema::motion()),
        t(TOPIC_ACTUATORS, schema::ACTUATORS, schema::actuators(a)),
        t(
            TOPIC_CONTROLLER,
            schema::CONTROLLER,
            schema::controller(&info.loops),
        ),
        t(TOPIC_WAVE, schema::WAVE, schema::wave(a)),
        t(TOPIC_FORCES, schema::FORCES, schema::forces(a)),
        t(
            TOPIC_TF_HULL,
            schema::FRAME_TRANSFORM,
            schema::frame_transform(),
        ),
        t(
            TOPIC_TF_ACTUATORS,
            schema::FRAME_TRANSFORMS,
            schema::frame_transforms(),
        ),
        t(TOPIC_VIZ_HULL, schema::SCENE_UPDATE, schema::scene_update()),
    ];
    if options.wave_profile_hz.is_some() {
        out.push(t(
            TOPIC_VIZ_WAVE,
            schema::SCENE_UPDATE,
            schema::scene_update(),
        ));
    }
    out.push(t(TOPIC_LOG, schema::LOG, schema::log()));
    out
}

/// The `/viz/hull` message of a scene (`foxglove.SceneUpdate` at t = 0), as the log writes it.
pub fn hull_scene_json(scene: &SceneGeometry) -> Vec<u8> {
    serde_json::to_vec(&scene::hull_scene(scene, 0)).expect("scene serialises")
}

/// One `/log` message (`foxglove.Log`) at `t_ns` with `level` (2 info, 3 warning, 4 error),
/// as the log writes it.
pub fn log_json(t_ns: u64, level: u64, message: &str) -> Vec<u8> {
    let mut j = JsonBuf::default();
    j.begin();
    j.stamp("timestamp", t_ns);
    j.uint("level", level);
    j.string("message", message);
    j.string("name", "ridecontrol");
    j.string("file", "");
    j.uint("line", 0);
    j.end();
    j.buf
}

fn t_to_ns(t_s: f64) -> Option<u64> {
    let ns = (t_s * 1e9).round();
    (t_s.is_finite() && t_s >= 0.0 && ns < 1.8e19).then_some(ns as u64)
}

/// The per-step messages of one run, formatted into reused buffers (see the module docs of
/// [`crate::log`] for the number layout).
#[derive(Debug)]
pub struct StepMessages {
    names: Names,
    actuators: Vec<String>,
    tf_translation: Vec<[f64; 3]>,
    /// Wave-profile points: (x, y, source) with source 0 bow, 1 CG, 2 stern, 3 + i actuator i.
    profile: Vec<(f64, f64, usize)>,
    /// `/viz/wave` every this many logged steps (`u64::MAX`: none).
    wave_every: u64,
    bufs: Vec<JsonBuf>,
    /// The `/viz/wave` message.
    wave_buf: JsonBuf,
}

impl StepMessages {
    /// The buffers and field names of a run described by `info` and `scene` (validated by
    /// the caller, as [`crate::log::McapLogger::new`] does), written with `options`.
    pub fn new(info: &RunInfo, scene: &SceneGeometry, options: &LogOptions) -> Self {
        let a = &info.actuators;
        let tf_translation = a
            .iter()
            .map(|n| {
                let s = scene.surface(n).expect("validated: a surface per actuator");
                [s.x_m, s.y_m, s.z_m]
            })
            .collect();
        let mut profile = vec![
            (scene.bow_x_m, 0.0, 0),
            (0.0, 0.0, 1),
            (scene.stern_x_m, 0.0, 2),
        ];
        for (i, n) in a.iter().enumerate() {
            let s = scene.surface(n).expect("validated");
            profile.push((s.x_m, s.y_m, 3 + i));
        }
        profile.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
        let logged_dt = info.dt_s * options.log_every as f64;
        let wave_every = match options.wave_profile_hz {
            Some(hz) => ((1.0 / hz) / logged_dt - 1e-9).ceil().max(1.0) as u64,
            None => u64::MAX,
        };
        let names = Names {
            act: a
                .iter()
                .map(|n| schema::ACTUATOR_FIELDS.map(|f| format!("{n}_{f}")))
                .collect(),
            lp: info
                .loops
                .iter()
                .map(|n| schema::LOOP_FIELDS.map(|f| format!("{n}_{f}")))
                .collect(),
            wave: a.iter().map(|n| format!("{n}_elevation_m")).collect(),
            force: a
                .iter()
                .map(|n| [format!("{n}_force_n"), format!("{n}_pitch_moment_nm")])
                .collect(),
        };
        let buf = || {
            let mut b = JsonBuf::new(options.significant_digits);
            b.resolution = options.unit_resolution;
            b.aligned = options.aligned;
            b
        };
        Self {
            names,
            actuators: a.clone(),
            tf_translation,
            profile,
            wave_every,
            bufs: (0..PER_STEP_TOPICS).map(|_| buf()).collect(),
            wave_buf: buf(),
        }
    }

    /// `/viz/wave` every this many logged steps (`u64::MAX` without a profile).
    pub fn wave_every(&self) -> u64 {
        self.wave_every
    }

    /// Format the per-step messages of `s` (whose numbers were checked finite, as the
    /// logger checks every sample). A value the text cannot hold is reported with its topic
    /// and field ([`LogError::NonFinite`]).
    pub fn format(&mut self, s: &Sample) -> Result<(), LogError> {
        self.format_step(s);
        for (slot, b) in self.bufs.iter().enumerate() {
            if let Some(e) = &b.error {
                return Err(LogError::NonFinite {
                    topic: PER_STEP[slot].to_string(),
                    field: e.field.clone(),
                    value: e.value,
                    step: s.step,
                    t_s: s.t_s,
                });
            }
        }
        Ok(())
    }

    /// The messages of the last [`StepMessages::format`], as (topic, JSON text), in the
    /// order of [`PER_STEP`].
    pub fn messages(&self) -> impl Iterator<Item = (&'static str, &[u8])> + '_ {
        PER_STEP
            .iter()
            .zip(&self.bufs)
            .map(|(t, b)| (*t, b.buf.as_slice()))
    }

    /// The `/viz/wave` message of the last [`StepMessages::format_wave`].
    pub fn wave_message(&self) -> &[u8] {
        &self.wave_buf.buf
    }

    /// Format the `/viz/wave` profile of `s` (whose elevations were checked finite) at
    /// `t_ns` ([`StepMessages::wave_message`]).
    pub fn format_wave(&mut self, s: &Sample, t_ns: u64) {
        let points = self.profile.iter().map(|&(x, y, src)| {
            let z = match src {
                0 => s.wave_bow_m,
                1 => s.wave_cg_m,
                2 => s.wave_stern_m,
                k => s.actuators[k - 3].wave_elevation_m,
            };
            [x, y, z]
        });
        let j = &mut self.wave_buf;
        fill(j, |j| {
            scene::write_wave_scene(j, t_ns, points.clone(), DEC_M)
        });
    }

    /// Format every per-step message of `s` into the buffers.
    fn format_step(&mut self, s: &Sample) {
        let d = rad_to_deg;
        // t_s is the log time in seconds (exact to the nanosecond, shortest text).
        let t_ns = t_to_ns(s.t_s).unwrap_or(0);
        let names = &self.names;
        fill(&mut self.bufs[SLOT_MOTION], |j| {
            j.begin();
            j.time_s("t_s", t_ns);
            j.num_res("heave_m", s.heave_m, DEC_M);
            j.num_res("heave_vel_mps", s.heave_vel_mps, DEC_MPS);
            j.num_res("heave_acc_mps2", s.heave_acc_mps2, DEC_MPS2);
            j.num_res("pitch_deg", -d(s.pitch_rad), DEC_DEG);
            j.num_res("pitch_rate_dps", -d(s.pitch_rate_rad_s), DEC_DPS);
            j.num_res("pitch_acc_dps2", -d(s.pitch_acc_rad_s2), DEC_DPS2);
            j.num_res("accel_bow_mps2", s.accel_bow_mps2, DEC_MPS2);
            j.num_res("accel_cg_mps2", s.accel_cg_mps2, DEC_MPS2);
            j.num_res("accel_stern_mps2", s.accel_stern_mps2, DEC_MPS2);
            j.end();
        });
        fill(&mut self.bufs[SLOT_ACTUATORS], |j| {
            j.begin();
            j.time_s("t_s", t_ns);
            for (a, n) in s.actuators.iter().zip(&names.act) {
                j.num_res(&n[0], d(a.command_rad), DEC_DEG);
                j.num_res(&n[1], d(a.actual_rad), DEC_DEG);
                j.num_res(&n[2], d(a.rate_rad_s), DEC_DPS);
                j.num_res(&n[3], d(a.alpha_eff_rad), DEC_DEG);
                j.boolean(&n[4], a.at_angle_limit);
                j.boolean(&n[5], a.at_rate_limit);
            }
            j.end();
        });
        fill(&mut self.bufs[SLOT_CONTROLLER], |j| {
            j.begin();
            j.time_s("t_s", t_ns);
            for (l, n) in s.loops.iter().zip(&names.lp) {
                j.num_res(&n[0], l.measured, DEC_SI);
                j.num_res(&n[1], l.error, DEC_SI);
                j.num_res(&n[2], d(l.p), DEC_DEG);
                j.num_res(&n[3], d(l.i), DEC_DEG);
                j.num_res(&n[4], d(l.d), DEC_DEG);
                j.num_res(&n[5], d(l.output), DEC_DEG);
            }
            j.end();
        });
        fill(&mut self.bufs[SLOT_WAVE], |j| {
            j.begin();
            j.time_s("t_s", t_ns);
            j.num_res("elevation_bow_m", s.wave_bow_m, DEC_M);
            j.num_res("elevation_cg_m", s.wave_cg_m, DEC_M);
            j.num_res("elevation_stern_m", s.wave_stern_m, DEC_M);
            for (a, n) in s.actuators.iter().zip(&names.wave) {
                j.num_res(n, a.wave_elevation_m, DEC_M);
            }
            j.end();
        });
        fill(&mut self.bufs[SLOT_FORCES], |j| {
            j.begin();
            j.time_s("t_s", t_ns);
            j.num_res("wave_force_n", s.wave_force_n, DEC_N);
            j.num_res("wave_pitch_moment_nm", -s.wave_moment_nm, DEC_NM);
            j.num_res("radiation_force_n", s.radiation_force_n, DEC_N);
            j.num_res("radiation_pitch_moment_nm", -s.radiation_moment_nm, DEC_NM);
            // Per-actuator fields first, so a non-finite input is reported by its own name.
            for (a, n) in s.actuators.iter().zip(&names.force) {
                j.num_res(&n[0], a.force_n, DEC_N);
                j.num_res(&n[1], -a.moment_nm, DEC_NM);
            }
            let f: f64 = s.actuators.iter().map(|a| a.force_n).sum();
            let m: f64 = s.actuators.iter().map(|a| a.moment_nm).sum();
            j.num_res("actuator_force_total_n", f, DEC_N);
            j.num_res("actuator_pitch_moment_total_nm", -m, DEC_NM);
            j.end();
        });
        // world → hull: z = heave; rotation by the internal pitch θ (bow-down positive) about
        // +y, q = (0, sin θ/2, 0, cos θ/2): in x-forward, z-up axes a positive rotation about
        // +y takes +x towards −z, i.e. bow down — the same attitude.
        fill(&mut self.bufs[SLOT_TF_HULL], |j| {
            j.begin();
            write_tf(j, t_ns, "world", "hull", [0.0, 0.0, s.heave_m], s.pitch_rad);
            j.end();
        });
        let (actuators, translation) = (&self.actuators, &self.tf_translation);
        fill(&mut self.bufs[SLOT_TF_ACTUATORS], |j| {
            j.begin();
            j.open_array("transforms");
            for (i, a) in s.actuators.iter().enumerate() {
                // A positive actuator angle lifts the leading edge (the lift-producing sense),
                // i.e. a negative rotation about +y.
                j.element();
                write_tf(
                    j,
                    t_ns,
                    "hull",
                    &actuators[i],
                    translation[i],
                    -a.actual_rad,
                );
                j.close();
            }
            j.close_array();
            j.end();
        });
    }
}

/// Write one message into `j` with `write`: as a refill of the previous message's template
/// where it fits, else (a value outgrew its slot, or the first message) in full.
fn fill(j: &mut JsonBuf, write: impl Fn(&mut JsonBuf)) {
    j.clear();
    write(j);
    if j.overflow {
        j.reset();
        write(j);
    }
}

/// The fields of one `foxglove.FrameTransform` (rotation `theta` about +y) into the object
/// the caller opened.
fn write_tf(j: &mut JsonBuf, t_ns: u64, parent: &str, child: &str, xyz: [f64; 3], theta: f64) {
    let (s, c) = (0.5 * theta).sin_cos();
    j.stamp("timestamp", t_ns);
    j.string("parent_frame_id", parent);
    j.string("child_frame_id", child);
    j.open("translation");
    j.num_res("x", xyz[0], DEC_M);
    j.num_res("y", xyz[1], DEC_M);
    j.num_res("z", xyz[2], DEC_M);
    j.close();
    j.open("rotation");
    j.raw("x", "0.0");
    j.num_digits_res("y", s, QUATERNION_DIGITS, QUATERNION_DECIMALS);
    j.raw("z", "0.0");
    j.num_digits_res("w", c, QUATERNION_DIGITS, QUATERNION_DECIMALS);
    j.close();
}
