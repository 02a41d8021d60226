//! # Metrics
//!
//! Streaming summaries of a simulation, computed per step without allocation: RMS heave, pitch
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

use comfort::WfFilterLanes;
pub use comfort::{
    gaussian_mean_abs, msi_from_spectrum, msi_iso, msi_ohanlon_mccauley, normal_cdf, wf_parameters,
    wf_response, wf_weighted_rms, WfFilter,
};

use crate::actuators::{ActuatorInfo, ActuatorKind};
use crate::sim::{Observer, ObserverError, Sample, SampleDetail};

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
#[derive(Debug, Clone, PartialEq)]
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
    #[inline]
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

    #[inline]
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

/// Streaming accumulator of the run statistics: feed it every step (as an [`Observer`] or
/// through [`MetricsAccumulator::add_motion`] and [`MetricsAccumulator::add_actuator`]), read
/// [`MetricsAccumulator::summary`] at the end.
#[derive(Debug, Clone, PartialEq)]
pub struct MetricsAccumulator {
    config: MetricsConfig,
    n: u64,
    t_first: f64,
    t_last: f64,
    sum_heave_sq: f64,
    sum_pitch_sq: f64,
    accel: AccelChannels,
    actuators: Vec<ActuatorChannel>,
    recording: bool,
}

impl MetricsAccumulator {
    /// A fresh accumulator.
    pub fn new(config: MetricsConfig) -> Self {
        let dt = config.dt_s;
        let actuators = config.actuators.iter().map(ActuatorChannel::new).collect();
        Self {
            config,
            n: 0,
            t_first: 0.0,
            t_last: 0.0,
            sum_heave_sq: 0.0,
            sum_pitch_sq: 0.0,
            accel: AccelChannels::new(dt),
            actuators,
            recording: false,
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
        self.recording = t_s >= self.config.start_time_s;
        let rec = self.recording;
        self.accel
            .add([accel_bow_mps2, accel_cg_mps2, accel_stern_mps2, 0.0], rec);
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
        if !self.recording {
            return;
        }
        if let Some(ch) = self.actuators.get_mut(i) {
            ch.add(command_rad, actual_rad, at_angle_limit, at_rate_limit);
        }
    }

    /// Number of recorded steps.
    pub fn samples(&self) -> u64 {
        self.n
    }

    /// The summary so far (all zeros before the first recorded step; never NaN).
    pub fn summary(&self) -> Metrics {
        let n = self.n.max(1) as f64;
        let g = self.config.g;
        let duration = self.n as f64 * self.config.dt_s;
        let rms = |s: f64| (s / n).sqrt();
        let point = |l: usize| {
            let (sum_sq, sum_abs, up_crossings, sum_aw_sq) = self.accel.channel(l);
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
            .zip(&self.actuators)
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
            samples: self.n,
            heave_rms_m: rms(self.sum_heave_sq),
            pitch_rms_deg: rms(self.sum_pitch_sq).to_degrees(),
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
        self.add_motion(
            s.t_s,
            s.heave_m,
            s.pitch_rad,
            s.accel_bow_mps2,
            s.accel_cg_mps2,
            s.accel_stern_mps2,
        );
        if self.recording {
            for (ch, a) in self.actuators.iter_mut().zip(&s.actuators) {
                ch.add(
                    a.command_rad,
                    a.actual_rad,
                    a.at_angle_limit,
                    a.at_rate_limit,
                );
            }
        }
        Ok(())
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
