//! # Metrics
//!
//! Streaming summaries of a simulation, computed without allocation per step (the steps are
//! buffered and summed a block of [`BLOCK_STEPS`] at a time, bitwise as step by step): RMS heave, pitch
//! and vertical accelerations at the bow, CG and stern reference points; motion-sickness
//! incidence by O'Hanlon & McCauley (1974) and by the ISO 2631-1 (1997) Wf-weighted dose; and,
//! per actuator, the fraction of time at the angle and rate limits, the peak command and the
//! RMS excess of the command beyond the angle limits (the optimiser's violation measure).
//!
//! $$ \mathrm{MSI}_{OM} = 100\,\Phi\!\left(\frac{\log_{10}(\bar a/g) - \mu}{0.4}\right),\quad
//!    \mu = -0.819 + 2.32 \log_{10}^2 \omega_e, \qquad
//!    \mathrm{MSDV}_z = \Big(\int_0^T a_w^2\,dt\Big)^{1/2},\quad
//!    \mathrm{MSI}_{ISO} = \mathrm{MSDV}_z / 3 $$
//!
//! ## Design choices
//!
//! - **Characteristic frequency** for O'Hanlon-McCauley in irregular motion: the mean
//!   zero-up-crossing frequency of a(t), `2π N_up/T` (for a Gaussian signal `sqrt(m2/m0)` of
//!   its spectrum; timedomain.md §3 \[D\]). ā is the time mean of |a|.
//! - **ISO dose**: a(t) through the Wf filter ([`WfFilter`], bilinear with prewarping) and
//!   integrated; MSDV is reported over the recorded window, and `msi_iso_*` extrapolates it to
//!   `exposure_s` (default 2 h, the exposure of O'Hanlon-McCauley) as
//!   `MSDV(T_exp) = a_w,rms sqrt(T_exp)` (ISO 2631-1 §D.2 for exposures longer than the
//!   measurement), so both MSI measures refer to the same exposure.
//! - **`msi_percent`** is the worst of the three reference points (passengers sit everywhere).
//! - **RMS** values are about zero (the plant is linearised about the running equilibrium).
//! - **Actuators**: "at the angle limit" and "at the rate limit" are the servo's flags of each
//!   step; the command is the absolute commanded angle (bias + demand) before the servo; the
//!   excess is `max(0, δ_c − δ_max) + max(0, δ_min − δ_c)`, RMS over all steps. Per-kind
//!   summaries (`tfoil_*`, `trimtab_*`) are the worst actuator of that kind (0 when none).
//!   Also per actuator: entries into the angle limit per hour and the 3σ ratio
//!   `3σ_δ/(room to the nearer limit)` (timedomain.md §3 "actuator violation metrics").
//! - A warm-up (`start_time_s`) is excluded from every statistic; the Wf filter still runs
//!   through it so its transient is gone when recording starts.
//!
//! ## References
//!
//! 1. J. F. O'Hanlon, M. E. McCauley, "Motion sickness incidence as a function of the frequency
//!    and acceleration of vertical sinusoidal motion", *Aerospace Medicine* 45(4) (1974)
//!    366-369; as used by A. R. J. M. Lloyd, *Seakeeping: Ship Behaviour in Rough Weather*,
//!    Ellis Horwood (1989), and in MSS `HMmsi.m` (Fossen & Perez).
//! 2. ISO 2631-1:1997, *Mechanical vibration and shock — Evaluation of human exposure to
//!    whole-body vibration — Part 1*, Annex A (Wf) and Annex D (motion sickness).
//! 3. M. Abramowitz, I. A. Stegun, *Handbook of Mathematical Functions* (1964), Eq. 7.1.26.

mod comfort;
pub mod froude;

use comfort::WfFilterLanes;
pub use comfort::{
    gaussian_mean_abs, msi_from_spectrum, msi_iso, msi_ohanlon_mccauley, normal_cdf, wf_parameters,
    wf_response, wf_weighted_rms, WfFilter,
};

use crate::actuators::{ActuatorInfo, ActuatorKind};
use crate::sim::{ActuatorSample, Observer, ObserverError, Sample, SampleDetail};

/// Settings of a [`MetricsAccumulator`].
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsConfig {
    /// Sample step of the recorded signal \[s\] (every simulation step: do not decimate).
    pub dt_s: f64,
    /// Samples with `t_s < start_time_s` are excluded (warm-up, ramp) \[s\].
    pub start_time_s: f64,
    /// Exposure the ISO MSI refers to \[s\] (default 7200).
    pub exposure_s: f64,
    /// Gravity \[m/s²\].
    pub g: f64,
    /// The actuators, in the order of [`Sample::actuators`].
    pub actuators: Vec<ActuatorInfo>,
}

impl MetricsConfig {
    /// Defaults: no warm-up, 2-h exposure, g = 9.81.
    pub fn new(dt_s: f64, actuators: Vec<ActuatorInfo>) -> Self {
        Self {
            dt_s,
            start_time_s: 0.0,
            exposure_s: 7200.0,
            g: crate::units::G_M_S2,
            actuators,
        }
    }
}

/// Lanes of the acceleration channels: bow, CG, stern, and a padding lane fed 0 (four lanes
/// pair up in vector registers).
const ACCEL_LANES: usize = 4;

/// Running sums of the three vertical-acceleration channels (bow, CG, stern), as arrays over
/// the channels: per channel exactly the sums one channel on its own would form.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AccelChannels {
    sum_sq: [f64; ACCEL_LANES],
    sum_abs: [f64; ACCEL_LANES],
    up_crossings: [u64; ACCEL_LANES],
    prev: [f64; ACCEL_LANES],
    /// A previous recorded sample exists (the same for every channel).
    has_prev: bool,
    wf: WfFilterLanes<ACCEL_LANES>,
    sum_aw_sq: [f64; ACCEL_LANES],
}

impl AccelChannels {
    fn new(dt: f64) -> Self {
        Self {
            sum_sq: [0.0; ACCEL_LANES],
            sum_abs: [0.0; ACCEL_LANES],
            up_crossings: [0; ACCEL_LANES],
            prev: [0.0; ACCEL_LANES],
            has_prev: false,
            wf: WfFilterLanes::new(dt),
            sum_aw_sq: [0.0; ACCEL_LANES],
        }
    }

    /// The Wf filter always runs (through the warm-up too); the sums only when `record`.
    #[inline(always)]
    fn add(&mut self, a: [f64; ACCEL_LANES], record: bool) {
        let aw = self.wf.step(a);
        if record {
            let has_prev = self.has_prev;
            for l in 0..ACCEL_LANES {
                self.sum_sq[l] += a[l] * a[l];
                self.sum_abs[l] += a[l].abs();
                self.sum_aw_sq[l] += aw[l] * aw[l];
                let up = has_prev && self.prev[l] < 0.0 && a[l] >= 0.0;
                self.up_crossings[l] += u64::from(up);
            }
            self.prev = a;
            self.has_prev = true;
        }
    }

    /// Channel `l`'s sums `(sum_sq, sum_abs, up_crossings, sum_aw_sq)`.
    fn channel(&self, l: usize) -> (f64, f64, u64, f64) {
        (
            self.sum_sq[l],
            self.sum_abs[l],
            self.up_crossings[l],
            self.sum_aw_sq[l],
        )
    }
}

/// Running sums for one actuator, with the limits they are measured against (copied from its
/// [`ActuatorInfo`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ActuatorChannel {
    at_angle: u64,
    entries: u64,
    was_at_angle: bool,
    at_rate: u64,
    peak_cmd: f64,
    sum_excess_sq: f64,
    sum_dev_sq: f64,
    min_rad: f64,
    max_rad: f64,
    bias_rad: f64,
}

impl ActuatorChannel {
    fn new(info: &ActuatorInfo) -> Self {
        Self {
            min_rad: info.limits.min_rad,
            max_rad: info.limits.max_rad,
            bias_rad: info.limits.bias_rad,
            ..Self::default()
        }
    }

    #[inline(always)]
    fn add(
        &mut self,
        command_rad: f64,
        actual_rad: f64,
        at_angle_limit: bool,
        at_rate_limit: bool,
    ) {
        self.at_angle += u64::from(at_angle_limit);
        self.entries += u64::from(at_angle_limit && !self.was_at_angle);
        self.was_at_angle = at_angle_limit;
        self.at_rate += u64::from(at_rate_limit);
        self.peak_cmd = self.peak_cmd.max(command_rad.abs());
        let excess = (command_rad - self.max_rad).max(0.0) + (self.min_rad - command_rad).max(0.0);
        self.sum_excess_sq += excess * excess;
        let dev = actual_rad - self.bias_rad;
        self.sum_dev_sq += dev * dev;
    }
}

/// Actuator channels per [`ActuatorGroup`] (their sums fill vector registers).
const ACTUATOR_LANES: usize = 4;

/// The running sums of [`ACTUATOR_LANES`] actuator channels as arrays over the channels
/// (struct of arrays; lanes beyond the configured channels are padding): lane l takes exactly
/// the updates [`ActuatorChannel::add`] makes, in the same order.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct ActuatorGroup {
    at_angle: [u64; ACTUATOR_LANES],
    entries: [u64; ACTUATOR_LANES],
    was_at_angle: [bool; ACTUATOR_LANES],
    at_rate: [u64; ACTUATOR_LANES],
    peak_cmd: [f64; ACTUATOR_LANES],
    sum_excess_sq: [f64; ACTUATOR_LANES],
    sum_dev_sq: [f64; ACTUATOR_LANES],
    min_rad: [f64; ACTUATOR_LANES],
    max_rad: [f64; ACTUATOR_LANES],
    bias_rad: [f64; ACTUATOR_LANES],
}

impl ActuatorGroup {
    /// Groups for `channels`, in order (the last one padded).
    fn for_channels(channels: &[ActuatorChannel]) -> Vec<Self> {
        channels
            .chunks(ACTUATOR_LANES)
            .map(|c| {
                let mut g = Self::default();
                for (l, ch) in c.iter().enumerate() {
                    g.set(l, ch);
                }
                g
            })
            .collect()
    }

    /// Lane `l` as one channel.
    fn get(&self, l: usize) -> ActuatorChannel {
        ActuatorChannel {
            at_angle: self.at_angle[l],
            entries: self.entries[l],
            was_at_angle: self.was_at_angle[l],
            at_rate: self.at_rate[l],
            peak_cmd: self.peak_cmd[l],
            sum_excess_sq: self.sum_excess_sq[l],
            sum_dev_sq: self.sum_dev_sq[l],
            min_rad: self.min_rad[l],
            max_rad: self.max_rad[l],
            bias_rad: self.bias_rad[l],
        }
    }

    fn set(&mut self, l: usize, ch: &ActuatorChannel) {
        self.at_angle[l] = ch.at_angle;
        self.entries[l] = ch.entries;
        self.was_at_angle[l] = ch.was_at_angle;
        self.at_rate[l] = ch.at_rate;
        self.peak_cmd[l] = ch.peak_cmd;
        self.sum_excess_sq[l] = ch.sum_excess_sq;
        self.sum_dev_sq[l] = ch.sum_dev_sq;
        self.min_rad[l] = ch.min_rad;
        self.max_rad[l] = ch.max_rad;
        self.bias_rad[l] = ch.bias_rad;
    }

    /// One step of lane `l` only ([`ActuatorChannel::add`]).
    fn add_lane(
        &mut self,
        l: usize,
        command_rad: f64,
        actual_rad: f64,
        at_angle_limit: bool,
        at_rate_limit: bool,
    ) {
        let mut ch = self.get(l);
        ch.add(command_rad, actual_rad, at_angle_limit, at_rate_limit);
        self.set(l, &ch);
    }

    /// One step of every lane: per lane the operations of [`ActuatorChannel::add`].
    #[inline(always)]
    fn add(&mut self, e: &ActuatorRow) {
        for l in 0..ACTUATOR_LANES {
            let (command_rad, actual_rad) = (e.command_rad[l], e.actual_rad[l]);
            let at_angle_limit = e.at_angle_limit[l];
            self.at_angle[l] += u64::from(at_angle_limit);
            self.entries[l] += u64::from(at_angle_limit && !self.was_at_angle[l]);
            self.was_at_angle[l] = at_angle_limit;
            self.at_rate[l] += u64::from(e.at_rate_limit[l]);
            self.peak_cmd[l] = self.peak_cmd[l].max(command_rad.abs());
            let excess =
                (command_rad - self.max_rad[l]).max(0.0) + (self.min_rad[l] - command_rad).max(0.0);
            self.sum_excess_sq[l] += excess * excess;
            let dev = actual_rad - self.bias_rad[l];
            self.sum_dev_sq[l] += dev * dev;
        }
    }
}

/// Steps a [`MetricsAccumulator`] buffers before it runs its sums over them in one pass.
pub const BLOCK_STEPS: usize = 64;

/// The motion sums of a run (everything but the actuators): a `Copy` value, so a block pass
/// works on a local copy the compiler keeps in registers.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MotionSums {
    n: u64,
    t_first: f64,
    t_last: f64,
    sum_heave_sq: f64,
    sum_pitch_sq: f64,
    accel: AccelChannels,
    /// The last step added was at or after the warm-up.
    recording: bool,
}

impl MotionSums {
    fn new(dt: f64) -> Self {
        Self {
            n: 0,
            t_first: 0.0,
            t_last: 0.0,
            sum_heave_sq: 0.0,
            sum_pitch_sq: 0.0,
            accel: AccelChannels::new(dt),
            recording: false,
        }
    }

    /// One step (`accel`: bow, CG, stern, 0): the Wf filter always, the sums from
    /// `start_time_s` on.
    #[inline(always)]
    fn add(
        &mut self,
        start_time_s: f64,
        t_s: f64,
        heave_m: f64,
        pitch_rad: f64,
        accel: [f64; ACCEL_LANES],
    ) {
        self.recording = t_s >= start_time_s;
        let rec = self.recording;
        self.accel.add(accel, rec);
        if !rec {
            return;
        }
        if self.n == 0 {
            self.t_first = t_s;
        }
        self.t_last = t_s;
        self.n += 1;
        self.sum_heave_sq += heave_m * heave_m;
        self.sum_pitch_sq += pitch_rad * pitch_rad;
    }
}

/// One buffered step's motion (one cache line).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(64))]
struct MotionRow {
    t_s: f64,
    heave_m: f64,
    pitch_rad: f64,
    /// How many actuator entries the step carries (at most the channels).
    n_actuators: usize,
    accel: [f64; ACCEL_LANES],
}

/// One buffered step's entries of one [`ActuatorGroup`].
#[derive(Debug, Clone, Copy, Default)]
struct ActuatorRow {
    command_rad: [f64; ACTUATOR_LANES],
    actual_rad: [f64; ACTUATOR_LANES],
    at_angle_limit: [bool; ACTUATOR_LANES],
    at_rate_limit: [bool; ACTUATOR_LANES],
}

/// Steps recorded but not yet in the sums, step-major: a step's motion in one row, its
/// actuator entries next to each other (`groups` rows per step).
#[derive(Debug, Clone)]
struct Pending {
    len: usize,
    channels: usize,
    groups: usize,
    motion: [MotionRow; BLOCK_STEPS],
    actuators: Vec<ActuatorRow>,
}

impl Pending {
    fn new(channels: usize) -> Self {
        let groups = channels.div_ceil(ACTUATOR_LANES);
        Self {
            len: 0,
            channels,
            groups,
            motion: [MotionRow::default(); BLOCK_STEPS],
            actuators: vec![ActuatorRow::default(); groups * BLOCK_STEPS],
        }
    }
}

/// Streaming accumulator of the run statistics: feed it every step (as an [`Observer`] or
/// through [`MetricsAccumulator::add_motion`] and [`MetricsAccumulator::add_actuator`]), read
/// [`MetricsAccumulator::summary`] at the end.
///
/// Steps fed as samples are buffered ([`BLOCK_STEPS`] of them) and run through the filters
/// and sums in one pass per block, on copies of the running sums held in registers: per
/// sum exactly the additions in exactly the order a step-by-step update performs, so the
/// result is bitwise that of feeding one step at a time (and of any other block boundary:
/// [`MetricsAccumulator::flush`]). [`MetricsAccumulator::summary`] and
/// [`MetricsAccumulator::samples`] include the buffered steps.
#[derive(Debug, Clone)]
pub struct MetricsAccumulator {
    config: MetricsConfig,
    motion: MotionSums,
    /// The actuator channels in groups (channel i: lane i % 4 of group i / 4).
    actuators: Vec<ActuatorGroup>,
    pending: Box<Pending>,
}

impl PartialEq for MetricsAccumulator {
    /// Equal statistics (buffered steps included) and settings.
    fn eq(&self, other: &Self) -> bool {
        let (a, b) = (self.flushed(), other.flushed());
        a.config == b.config && a.motion == b.motion && a.actuators == b.actuators
    }
}

impl MetricsAccumulator {
    /// A fresh accumulator.
    pub fn new(config: MetricsConfig) -> Self {
        let dt = config.dt_s;
        let channels: Vec<ActuatorChannel> =
            config.actuators.iter().map(ActuatorChannel::new).collect();
        let pending = Box::new(Pending::new(channels.len()));
        Self {
            config,
            motion: MotionSums::new(dt),
            actuators: ActuatorGroup::for_channels(&channels),
            pending,
        }
    }

    /// Record the motion at one step: heave \[m\], pitch \[rad\], vertical accelerations at the
    /// bow, CG and stern \[m/s²\]. Call [`MetricsAccumulator::add_actuator`] for the same step
    /// after this.
    #[inline]
    pub fn add_motion(
        &mut self,
        t_s: f64,
        heave_m: f64,
        pitch_rad: f64,
        accel_bow_mps2: f64,
        accel_cg_mps2: f64,
        accel_stern_mps2: f64,
    ) {
        let accel = [accel_bow_mps2, accel_cg_mps2, accel_stern_mps2, 0.0];
        self.push(t_s, heave_m, pitch_rad, accel, &[]);
    }

    /// Record actuator `i` at the step last passed to `add_motion`: absolute command and actual
    /// angle \[rad\], and the servo's limit flags.
    #[inline]
    pub fn add_actuator(
        &mut self,
        i: usize,
        command_rad: f64,
        actual_rad: f64,
        at_angle_limit: bool,
        at_rate_limit: bool,
    ) {
        // In order after the buffered steps (the last one is the step this belongs to).
        self.flush();
        if !self.motion.recording {
            return;
        }
        if i < self.pending.channels {
            self.actuators[i / ACTUATOR_LANES].add_lane(
                i % ACTUATOR_LANES,
                command_rad,
                actual_rad,
                at_angle_limit,
                at_rate_limit,
            );
        }
    }

    /// Buffer one step (the actuators beyond the configured ones are ignored); a full buffer
    /// is run through the sums.
    #[inline]
    fn push(
        &mut self,
        t_s: f64,
        heave_m: f64,
        pitch_rad: f64,
        accel: [f64; ACCEL_LANES],
        actuators: &[ActuatorSample],
    ) {
        let p = &mut *self.pending;
        // < BLOCK_STEPS: a full buffer is run at once (below).
        let r = p.len;
        let n = actuators.len().min(p.channels);
        p.motion[r] = MotionRow {
            t_s,
            heave_m,
            pitch_rad,
            n_actuators: n,
            accel,
        };
        let o = r * p.groups;
        for (dst, a) in p.actuators[o..o + p.groups]
            .iter_mut()
            .zip(actuators[..n].chunks(ACTUATOR_LANES))
        {
            for (l, a) in a.iter().enumerate() {
                dst.command_rad[l] = a.command_rad;
                dst.actual_rad[l] = a.actual_rad;
                dst.at_angle_limit[l] = a.at_angle_limit;
                dst.at_rate_limit[l] = a.at_rate_limit;
            }
        }
        p.len = r + 1;
        if p.len == BLOCK_STEPS {
            self.flush();
        }
    }

    /// Run the buffered steps through the sums now (the statistics do not depend on when:
    /// the steps are added in order either way). [`Observer::finish`] calls it.
    pub fn flush(&mut self) {
        let len = self.pending.len;
        if len == 0 {
            return;
        }
        run_block(
            self.config.start_time_s,
            &self.pending,
            &mut self.motion,
            &mut self.actuators,
        );
        self.pending.len = 0;
    }

    /// This accumulator with no step buffered (a copy only when some are).
    fn flushed(&self) -> std::borrow::Cow<'_, Self> {
        if self.pending.len == 0 {
            std::borrow::Cow::Borrowed(self)
        } else {
            let mut m = self.clone();
            m.flush();
            std::borrow::Cow::Owned(m)
        }
    }

    /// Number of recorded steps.
    pub fn samples(&self) -> u64 {
        self.flushed().motion.n
    }

    /// The summary so far (all zeros before the first recorded step; never NaN).
    pub fn summary(&self) -> Metrics {
        self.flushed().summary_of_sums()
    }

    /// Actuator channel `i` (< the configured channels).
    fn channel(&self, i: usize) -> ActuatorChannel {
        self.actuators[i / ACTUATOR_LANES].get(i % ACTUATOR_LANES)
    }

    /// The summary of the sums (the buffered steps not included).
    fn summary_of_sums(&self) -> Metrics {
        let n = self.motion.n.max(1) as f64;
        let g = self.config.g;
        let duration = self.motion.n as f64 * self.config.dt_s;
        let rms = |s: f64| (s / n).sqrt();
        let point = |l: usize| {
            let (sum_sq, sum_abs, up_crossings, sum_aw_sq) = self.motion.accel.channel(l);
            let mean_abs = sum_abs / n;
            let omega = if duration > 0.0 {
                std::f64::consts::TAU * up_crossings as f64 / duration
            } else {
                0.0
            };
            let msi = msi_ohanlon_mccauley(mean_abs, omega, g);
            let msdv = (sum_aw_sq * self.config.dt_s).sqrt();
            let aw_rms = rms(sum_aw_sq);
            let msi_iso = msi_iso(aw_rms * self.config.exposure_s.sqrt());
            (rms(sum_sq), msi, msdv, msi_iso, omega)
        };
        let [bow, cg, stern] = [0, 1, 2].map(point);
        let actuators: Vec<ActuatorMetrics> = self
            .config
            .actuators
            .iter()
            .enumerate()
            .map(|(i, info)| (info, self.channel(i)))
            .map(|(info, ch)| ActuatorMetrics {
                name: info.name.clone(),
                kind: info.kind,
                limit_fraction: ch.at_angle as f64 / n,
                limit_excursions_per_hour: if duration > 0.0 {
                    ch.entries as f64 * 3600.0 / duration
                } else {
                    0.0
                },
                three_sigma_ratio: {
                    let l = &info.limits;
                    let room = (l.max_rad - l.bias_rad).min(l.bias_rad - l.min_rad);
                    if room > 0.0 {
                        3.0 * rms(ch.sum_dev_sq) / room
                    } else {
                        0.0
                    }
                },
                rate_limit_fraction: ch.at_rate as f64 / n,
                peak_command_deg: ch.peak_cmd.to_degrees(),
                excess_rms_deg: rms(ch.sum_excess_sq).to_degrees(),
                angle_rms_deg: rms(ch.sum_dev_sq).to_degrees(),
            })
            .collect();
        let worst = |kind: ActuatorKind, f: fn(&ActuatorMetrics) -> f64| {
            actuators
                .iter()
                .filter(|a| a.kind == kind)
                .map(f)
                .fold(0.0, f64::max)
        };
        Metrics {
            duration_s: duration,
            samples: self.motion.n,
            heave_rms_m: rms(self.motion.sum_heave_sq),
            pitch_rms_deg: rms(self.motion.sum_pitch_sq).to_degrees(),
            accel_bow_rms_mps2: bow.0,
            accel_cg_rms_mps2: cg.0,
            accel_stern_rms_mps2: stern.0,
            accel_bow_omega_rad_s: bow.4,
            accel_cg_omega_rad_s: cg.4,
            accel_stern_omega_rad_s: stern.4,
            msi_percent: bow.1.max(cg.1).max(stern.1),
            msi_bow_percent: bow.1,
            msi_cg_percent: cg.1,
            msi_stern_percent: stern.1,
            msdv_bow_m_s1_5: bow.2,
            msdv_cg_m_s1_5: cg.2,
            msdv_stern_m_s1_5: stern.2,
            msi_iso_percent: bow.3.max(cg.3).max(stern.3),
            msi_iso_bow_percent: bow.3,
            msi_iso_cg_percent: cg.3,
            msi_iso_stern_percent: stern.3,
            exposure_s: self.config.exposure_s,
            tfoil_limit_fraction: worst(ActuatorKind::Tfoil, |a| a.limit_fraction),
            tfoil_rate_limit_fraction: worst(ActuatorKind::Tfoil, |a| a.rate_limit_fraction),
            tfoil_peak_command_deg: worst(ActuatorKind::Tfoil, |a| a.peak_command_deg),
            tfoil_excess_rms_deg: worst(ActuatorKind::Tfoil, |a| a.excess_rms_deg),
            tfoil_three_sigma_ratio: worst(ActuatorKind::Tfoil, |a| a.three_sigma_ratio),
            trimtab_limit_fraction: worst(ActuatorKind::Trimtab, |a| a.limit_fraction),
            trimtab_rate_limit_fraction: worst(ActuatorKind::Trimtab, |a| a.rate_limit_fraction),
            trimtab_peak_command_deg: worst(ActuatorKind::Trimtab, |a| a.peak_command_deg),
            trimtab_excess_rms_deg: worst(ActuatorKind::Trimtab, |a| a.excess_rms_deg),
            trimtab_three_sigma_ratio: worst(ActuatorKind::Trimtab, |a| a.three_sigma_ratio),
            actuators,
        }
    }
}

impl Observer for MetricsAccumulator {
    fn detail(&self) -> SampleDetail {
        SampleDetail::Metrics
    }

    #[inline]
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        let accel = [s.accel_bow_mps2, s.accel_cg_mps2, s.accel_stern_mps2, 0.0];
        self.push(s.t_s, s.heave_m, s.pitch_rad, accel, &s.actuators);
        Ok(())
    }

    fn finish(&mut self, _failure: Option<&str>) -> Result<(), ObserverError> {
        self.flush();
        Ok(())
    }
}

/// Run the `pending` steps through the sums, in order: per step the motion update, then (at
/// or after the warm-up) its actuator entries: every sum sees exactly its per-step additions
/// in step order (the motion and the channels do not depend on each other).
fn run_block(
    start_time_s: f64,
    pending: &Pending,
    motion: &mut MotionSums,
    actuators: &mut [ActuatorGroup],
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above).
            unsafe { run_block_avx2(start_time_s, pending, motion, actuators) };
            return;
        }
    }
    run_block_any(start_time_s, pending, motion, actuators);
}

/// [`run_block_any`] compiled for AVX2 (four lanes in one register). Plain IEEE multiplies
/// and adds in both (no fused multiply-add): the same bits as the baseline build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_block_avx2(
    start_time_s: f64,
    pending: &Pending,
    motion: &mut MotionSums,
    actuators: &mut [ActuatorGroup],
) {
    run_block_any(start_time_s, pending, motion, actuators);
}

/// Up to two actuator groups (eight channels, as many as an actuator set holds) in one pass
/// with the motion, on local copies held in registers; more in a second pass.
#[inline(always)]
fn run_block_any(
    start_time_s: f64,
    pending: &Pending,
    motion: &mut MotionSums,
    actuators: &mut [ActuatorGroup],
) {
    match actuators {
        [] => {
            run_rows::<0>(start_time_s, pending, motion, &mut []);
        }
        [a] => {
            let mut g = [*a];
            run_rows(start_time_s, pending, motion, &mut g);
            *a = g[0];
        }
        [a, b] => {
            let mut g = [*a, *b];
            run_rows(start_time_s, pending, motion, &mut g);
            [*a, *b] = g;
        }
        _ => {
            let recorded = run_rows::<0>(start_time_s, pending, motion, &mut []);
            for (k, group) in actuators.iter_mut().enumerate() {
                for (r, row) in pending.motion[..pending.len].iter().enumerate() {
                    if recorded[r] {
                        add_entries(
                            k,
                            row.n_actuators,
                            pending.channels,
                            &pending.actuators[r * pending.groups + k],
                            group,
                        );
                    }
                }
            }
        }
    }
}

/// The pending steps through the motion sums and `G` actuator groups (the first `G` of the
/// pending rows' groups); returns which steps were recorded (at or after the warm-up).
#[inline(always)]
fn run_rows<const G: usize>(
    start_time_s: f64,
    pending: &Pending,
    motion: &mut MotionSums,
    groups: &mut [ActuatorGroup; G],
) -> [bool; BLOCK_STEPS] {
    let len = pending.len.min(BLOCK_STEPS);
    let stride = pending.groups;
    let mut recorded = [false; BLOCK_STEPS];
    let mut m = *motion;
    for (r, row) in pending.motion[..len].iter().enumerate() {
        m.add(start_time_s, row.t_s, row.heave_m, row.pitch_rad, row.accel);
        recorded[r] = m.recording;
        if G > 0 && m.recording {
            let entries = &pending.actuators[r * stride..r * stride + G];
            for (k, (g, e)) in groups.iter_mut().zip(entries).enumerate() {
                add_entries(k, row.n_actuators, pending.channels, e, g);
            }
        }
    }
    *motion = m;
    recorded
}

/// Group `k`'s entries of one step that carries `n` actuator entries (of `channels`): all
/// lanes at once when the step carries every channel, else lane by lane the ones it has.
#[inline(always)]
fn add_entries(k: usize, n: usize, channels: usize, e: &ActuatorRow, g: &mut ActuatorGroup) {
    if n == channels {
        g.add(e);
    } else {
        let lanes = n.saturating_sub(k * ACTUATOR_LANES).min(ACTUATOR_LANES);
        for l in 0..lanes {
            g.add_lane(
                l,
                e.command_rad[l],
                e.actual_rad[l],
                e.at_angle_limit[l],
                e.at_rate_limit[l],
            );
        }
    }
}

/// Statistics of one actuator over the recorded window.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActuatorMetrics {
    /// Actuator name.
    pub name: String,
    /// Kind.
    pub kind: ActuatorKind,
    /// Fraction of steps at the angle limit.
    pub limit_fraction: f64,
    /// Entries into the angle limit per hour of recorded time.
    pub limit_excursions_per_hour: f64,
    /// `3 σ_δ / (distance from the bias to the nearer limit)`, σ_δ the RMS angle about the
    /// bias: ≤ 1 keeps a Gaussian response within its limits 99.7 % of the time
    /// (timedomain.md §2.2 limit sizing).
    pub three_sigma_ratio: f64,
    /// Fraction of steps at the rate limit.
    pub rate_limit_fraction: f64,
    /// Largest |absolute command| \[deg\].
    pub peak_command_deg: f64,
    /// RMS of the command's excess beyond the angle limits \[deg\].
    pub excess_rms_deg: f64,
    /// RMS of the actual angle about the bias \[deg\].
    pub angle_rms_deg: f64,
}

/// Summary of a run (edge units in the field names; pitch RMS is sign-free).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Metrics {
    /// Recorded duration \[s\].
    pub duration_s: f64,
    /// Recorded steps.
    pub samples: u64,
    /// RMS heave \[m\].
    pub heave_rms_m: f64,
    /// RMS pitch \[deg\].
    pub pitch_rms_deg: f64,
    /// RMS vertical acceleration at the bow reference point \[m/s²\].
    pub accel_bow_rms_mps2: f64,
    /// RMS vertical acceleration at the CG \[m/s²\].
    pub accel_cg_rms_mps2: f64,
    /// RMS vertical acceleration at the stern reference point \[m/s²\].
    pub accel_stern_rms_mps2: f64,
    /// Zero-up-crossing frequency of the bow acceleration \[rad/s\] (MSI's ω_e).
    pub accel_bow_omega_rad_s: f64,
    /// Zero-up-crossing frequency of the CG acceleration \[rad/s\].
    pub accel_cg_omega_rad_s: f64,
    /// Zero-up-crossing frequency of the stern acceleration \[rad/s\].
    pub accel_stern_omega_rad_s: f64,
    /// O'Hanlon-McCauley MSI (2 h), worst reference point \[%\].
    pub msi_percent: f64,
    /// O'Hanlon-McCauley MSI at the bow \[%\].
    pub msi_bow_percent: f64,
    /// O'Hanlon-McCauley MSI at the CG \[%\].
    pub msi_cg_percent: f64,
    /// O'Hanlon-McCauley MSI at the stern \[%\].
    pub msi_stern_percent: f64,
    /// ISO 2631-1 motion-sickness dose value over the recorded window, bow \[m/s^1.5\].
    pub msdv_bow_m_s1_5: f64,
    /// MSDV at the CG \[m/s^1.5\].
    pub msdv_cg_m_s1_5: f64,
    /// MSDV at the stern \[m/s^1.5\].
    pub msdv_stern_m_s1_5: f64,
    /// ISO 2631-1 MSI for `exposure_s`, worst reference point \[%\].
    pub msi_iso_percent: f64,
    /// ISO MSI at the bow \[%\].
    pub msi_iso_bow_percent: f64,
    /// ISO MSI at the CG \[%\].
    pub msi_iso_cg_percent: f64,
    /// ISO MSI at the stern \[%\].
    pub msi_iso_stern_percent: f64,
    /// Exposure of the ISO MSI \[s\].
    pub exposure_s: f64,
    /// Worst T-foil: fraction of time at the angle limit.
    pub tfoil_limit_fraction: f64,
    /// Worst T-foil: fraction of time at the rate limit.
    pub tfoil_rate_limit_fraction: f64,
    /// Worst T-foil: peak |command| \[deg\].
    pub tfoil_peak_command_deg: f64,
    /// Worst T-foil: RMS command excess beyond the limits \[deg\].
    pub tfoil_excess_rms_deg: f64,
    /// Worst T-foil: 3σ ratio (see [`ActuatorMetrics::three_sigma_ratio`]).
    pub tfoil_three_sigma_ratio: f64,
    /// Worst trim tab: fraction of time at the angle limit.
    pub trimtab_limit_fraction: f64,
    /// Worst trim tab: fraction of time at the rate limit.
    pub trimtab_rate_limit_fraction: f64,
    /// Worst trim tab: peak |command| \[deg\].
    pub trimtab_peak_command_deg: f64,
    /// Worst trim tab: RMS command excess beyond the limits \[deg\].
    pub trimtab_excess_rms_deg: f64,
    /// Worst trim tab: 3σ ratio.
    pub trimtab_three_sigma_ratio: f64,
    /// Per actuator.
    pub actuators: Vec<ActuatorMetrics>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuators::ServoLimits;
    use crate::rng::Rng;

    fn infos(n: usize) -> Vec<ActuatorInfo> {
        (0..n)
            .map(|i| ActuatorInfo {
                name: format!("a{i}"),
                kind: if i % 2 == 0 {
                    ActuatorKind::Tfoil
                } else {
                    ActuatorKind::Trimtab
                },
                limits: ServoLimits {
                    min_rad: -0.2 - 0.01 * i as f64,
                    max_rad: 0.25,
                    rate_rad_s: 1.0,
                    time_constant_s: 0.02,
                    bias_rad: 0.01 * i as f64,
                },
                x_m: 0.0,
                y_m: 0.0,
            })
            .collect()
    }

    /// A random sample with `n` actuator entries.
    fn sample(rng: &mut Rng, k: u64, dt: f64, n: usize) -> Sample {
        Sample {
            step: k,
            t_s: k as f64 * dt,
            heave_m: rng.normal(),
            pitch_rad: 0.1 * rng.normal(),
            accel_bow_mps2: rng.normal(),
            accel_cg_mps2: 0.5 * rng.normal(),
            // exact zeros and sign changes for the up-crossings
            accel_stern_mps2: if k.is_multiple_of(7) {
                0.0
            } else {
                rng.normal()
            },
            actuators: (0..n)
                .map(|_| ActuatorSample {
                    command_rad: 0.2 * rng.normal(),
                    actual_rad: 0.1 * rng.normal(),
                    at_angle_limit: rng.uniform() < 0.3,
                    at_rate_limit: rng.uniform() < 0.2,
                    ..ActuatorSample::default()
                })
                .collect(),
            ..Sample::default()
        }
    }

    /// The exact text of every number of a summary (`{:?}` of an f64 round-trips its bits).
    fn bits(m: &Metrics) -> String {
        format!("{m:?}")
    }

    /// Each lane of an [`ActuatorGroup`] is bitwise an [`ActuatorChannel`] fed that lane.
    #[test]
    fn actuator_group_lanes_are_bitwise_channels() {
        let chans: Vec<ActuatorChannel> = infos(4).iter().map(ActuatorChannel::new).collect();
        let mut group = ActuatorGroup::for_channels(&chans)[0];
        let mut single = chans.clone();
        let mut rng = Rng::new(11);
        for _ in 0..5000 {
            let mut e = ActuatorRow::default();
            for l in 0..ACTUATOR_LANES {
                e.command_rad[l] = 0.3 * rng.normal();
                e.actual_rad[l] = 0.2 * rng.normal();
                e.at_angle_limit[l] = rng.uniform() < 0.4;
                e.at_rate_limit[l] = rng.uniform() < 0.4;
            }
            group.add(&e);
            for (l, ch) in single.iter_mut().enumerate() {
                ch.add(
                    e.command_rad[l],
                    e.actual_rad[l],
                    e.at_angle_limit[l],
                    e.at_rate_limit[l],
                );
            }
        }
        for (l, ch) in single.iter().enumerate() {
            let g = group.get(l);
            assert_eq!(format!("{g:?}"), format!("{ch:?}"));
        }
    }

    /// Buffered blocks give bitwise the statistics of step-by-step updates (a flush after
    /// every step), for runs shorter than a block, of whole blocks and not, with the warm-up
    /// ending inside a block, with 0 to 9 actuators (no group, one, two, and the separate
    /// pass for more) and with steps that carry fewer actuator entries than configured.
    #[test]
    fn blocks_are_bitwise_step_by_step() {
        let dt = 0.01;
        for channels in [0, 1, 3, 4, 5, 8, 9] {
            for steps in [0u64, 1, 63, 64, 65, 130, 1031] {
                let mut cfg = MetricsConfig::new(dt, infos(channels));
                cfg.start_time_s = 0.3; // step 30 (inside the first block)
                let mut buffered = MetricsAccumulator::new(cfg.clone());
                let mut stepwise = MetricsAccumulator::new(cfg);
                let mut rng = Rng::new(steps + 100 * channels as u64);
                for k in 0..steps {
                    // now and then a step with fewer (or more) actuator entries
                    let n = match k % 97 {
                        5 => channels.saturating_sub(2),
                        6 => channels + 1,
                        _ => channels,
                    };
                    let s = sample(&mut rng, k, dt, n);
                    buffered.record(&s).unwrap();
                    stepwise.record(&s).unwrap();
                    stepwise.flush();
                    assert_eq!(stepwise.pending.len, 0);
                }
                // the summary and the count include the buffered steps
                assert_eq!(buffered.samples(), stepwise.samples());
                assert_eq!(bits(&buffered.summary()), bits(&stepwise.summary()));
                assert!(buffered == stepwise);
                buffered.finish(None).unwrap();
                assert_eq!(buffered.pending.len, 0);
                assert_eq!(bits(&buffered.summary()), bits(&stepwise.summary()));
            }
        }
    }

    /// `add_motion`/`add_actuator` and samples mixed: the same statistics as samples alone.
    #[test]
    fn direct_calls_and_samples_mix_in_order() {
        let dt = 0.02;
        let cfg = MetricsConfig::new(dt, infos(4));
        let mut mixed = MetricsAccumulator::new(cfg.clone());
        let mut samples = MetricsAccumulator::new(cfg);
        let mut rng = Rng::new(3);
        for k in 0..500 {
            let s = sample(&mut rng, k, dt, 4);
            samples.record(&s).unwrap();
            if k % 3 == 0 {
                mixed.add_motion(
                    s.t_s,
                    s.heave_m,
                    s.pitch_rad,
                    s.accel_bow_mps2,
                    s.accel_cg_mps2,
                    s.accel_stern_mps2,
                );
                for (i, a) in s.actuators.iter().enumerate() {
                    mixed.add_actuator(
                        i,
                        a.command_rad,
                        a.actual_rad,
                        a.at_angle_limit,
                        a.at_rate_limit,
                    );
                }
            } else {
                mixed.record(&s).unwrap();
            }
        }
        assert_eq!(bits(&mixed.summary()), bits(&samples.summary()));
    }

    /// The block pass against the per-sample update as it was before blocks existed (the
    /// motion sums and one [`ActuatorChannel`] per actuator, updated sample by sample).
    #[test]
    fn blocks_match_the_per_sample_update() {
        let dt = 0.01;
        for channels in [0, 2, 4, 6, 9] {
            let mut cfg = MetricsConfig::new(dt, infos(channels));
            cfg.start_time_s = 1.234;
            let start = cfg.start_time_s;
            let mut acc = MetricsAccumulator::new(cfg.clone());
            let mut motion = MotionSums::new(dt);
            let mut chans: Vec<ActuatorChannel> =
                cfg.actuators.iter().map(ActuatorChannel::new).collect();
            let mut rng = Rng::new(9 + channels as u64);
            for k in 0..777 {
                let s = sample(&mut rng, k, dt, channels);
                acc.record(&s).unwrap();
                let a = [s.accel_bow_mps2, s.accel_cg_mps2, s.accel_stern_mps2, 0.0];
                motion.add(start, s.t_s, s.heave_m, s.pitch_rad, a);
                if motion.recording {
                    for (ch, a) in chans.iter_mut().zip(&s.actuators) {
                        ch.add(
                            a.command_rad,
                            a.actual_rad,
                            a.at_angle_limit,
                            a.at_rate_limit,
                        );
                    }
                }
            }
            acc.flush();
            assert_eq!(format!("{:?}", acc.motion), format!("{motion:?}"));
            for (i, ch) in chans.iter().enumerate() {
                assert_eq!(format!("{:?}", acc.channel(i)), format!("{ch:?}"));
            }
        }
    }
}
