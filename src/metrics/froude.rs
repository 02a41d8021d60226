//! Froude scaling of a simulated record to the full-size vessel.
//!
//! A model of geometric scale λ (full-scale length over model length) run at the same Froude
//! number in the same water and gravity is dynamically similar to the ship in the motions
//! (viscous effects aside): lengths scale by λ, times by √λ, frequencies by 1/√λ, linear
//! velocities by √λ, linear accelerations by 1, angles by 1, angular rates by 1/√λ, angular
//! accelerations by 1/λ, forces by λ³ and moments by λ⁴ (ITTC Recommended Procedure
//! 7.5-02-07-02.1, seakeeping experiments, §3: Froude scaling of the model results; the
//! standard laws of similitude). [`FroudeScale::sample`] maps one [`Sample`] of a
//! model-scale run to full scale, and [`FullScale`] is an [`Observer`] that forwards the
//! scaled samples to another one — a [`crate::metrics::MetricsAccumulator`] configured with
//! [`FroudeScale::metrics_config`] (full-scale step, warm-up and exposure) then computes the
//! metrics of the full-size vessel: its MSI (O'Hanlon-McCauley, whose characteristic
//! frequency and so whose result depend on the scale: model-scale accelerations are those of
//! the ship, at frequencies √λ times higher, where the formula gives almost 0 %) and its
//! ISO 2631-1 MSI (the Wf weighting applied at the ship's frequencies over the ship's
//! exposure). Angles, actuator commands and saturation fractions are scale-free.
//!
//! What does not scale this way: friction (Reynolds number), so appendage drag stays a model
//! quantity; and cavitation/ventilation, which depend on the ambient pressure.
//!
//! ## References
//!
//! 1. ITTC, *Recommended Procedures and Guidelines* 7.5-02-07-02.1, "Seakeeping experiments"
//!    (Froude scaling of model results).

use crate::sim::{Observer, ObserverError, Sample, SampleDetail};

/// The Froude scale λ = full-scale length / model length (1: the record is at full scale).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FroudeScale {
    /// λ.
    pub lambda: f64,
    sqrt_lambda: f64,
}

impl FroudeScale {
    /// The scale λ (> 0, finite); `None` otherwise.
    pub fn new(lambda: f64) -> Option<Self> {
        (lambda.is_finite() && lambda > 0.0).then(|| Self {
            lambda,
            sqrt_lambda: lambda.sqrt(),
        })
    }

    /// A length \[m\] at full scale.
    pub fn length(&self, x: f64) -> f64 {
        x * self.lambda
    }

    /// A time \[s\] at full scale.
    pub fn time(&self, t: f64) -> f64 {
        t * self.sqrt_lambda
    }

    /// A (circular) frequency at full scale.
    pub fn frequency(&self, w: f64) -> f64 {
        w / self.sqrt_lambda
    }

    /// A linear velocity \[m/s\] at full scale.
    pub fn velocity(&self, v: f64) -> f64 {
        v * self.sqrt_lambda
    }

    /// A linear acceleration \[m/s²\] at full scale (unchanged).
    pub fn acceleration(&self, a: f64) -> f64 {
        a
    }

    /// An angular rate \[rad/s\] at full scale.
    pub fn angular_rate(&self, q: f64) -> f64 {
        q / self.sqrt_lambda
    }

    /// An angular acceleration \[rad/s²\] at full scale.
    pub fn angular_acceleration(&self, q: f64) -> f64 {
        q / self.lambda
    }

    /// A force \[N\] at full scale (same water density).
    pub fn force(&self, f: f64) -> f64 {
        f * self.lambda * self.lambda * self.lambda
    }

    /// A moment \[N·m\] at full scale.
    pub fn moment(&self, m: f64) -> f64 {
        self.force(m) * self.lambda
    }

    /// `s` at full scale into `out` (every field; names, step and flags copied).
    pub fn sample(&self, s: &Sample, out: &mut Sample) {
        out.step = s.step;
        out.t_s = self.time(s.t_s);
        out.heave_m = self.length(s.heave_m);
        out.heave_vel_mps = self.velocity(s.heave_vel_mps);
        out.heave_acc_mps2 = self.acceleration(s.heave_acc_mps2);
        out.pitch_rad = s.pitch_rad;
        out.pitch_rate_rad_s = self.angular_rate(s.pitch_rate_rad_s);
        out.pitch_acc_rad_s2 = self.angular_acceleration(s.pitch_acc_rad_s2);
        out.accel_bow_mps2 = s.accel_bow_mps2;
        out.accel_cg_mps2 = s.accel_cg_mps2;
        out.accel_stern_mps2 = s.accel_stern_mps2;
        out.wave_bow_m = self.length(s.wave_bow_m);
        out.wave_cg_m = self.length(s.wave_cg_m);
        out.wave_stern_m = self.length(s.wave_stern_m);
        out.wave_force_n = self.force(s.wave_force_n);
        out.wave_moment_nm = self.moment(s.wave_moment_nm);
        out.radiation_force_n = self.force(s.radiation_force_n);
        out.radiation_moment_nm = self.moment(s.radiation_moment_nm);
        if out.actuators.len() != s.actuators.len() {
            out.actuators = s.actuators.clone();
        }
        for (o, a) in out.actuators.iter_mut().zip(&s.actuators) {
            if o.name != a.name {
                o.name.clone_from(&a.name);
            }
            o.command_rad = a.command_rad;
            o.actual_rad = a.actual_rad;
            o.rate_rad_s = self.angular_rate(a.rate_rad_s);
            o.at_angle_limit = a.at_angle_limit;
            o.at_rate_limit = a.at_rate_limit;
            o.alpha_eff_rad = a.alpha_eff_rad;
            o.force_n = self.force(a.force_n);
            o.moment_nm = self.moment(a.moment_nm);
            o.wave_elevation_m = self.length(a.wave_elevation_m);
        }
        if out.loops.len() != s.loops.len() {
            out.loops = s.loops.clone();
        } else {
            out.loops.clone_from_slice(&s.loops);
        }
    }

    /// `cfg` of the model-scale run at full scale: step and warm-up × √λ (`exposure_s` is
    /// taken as a full-scale exposure and kept).
    pub fn metrics_config(&self, mut cfg: super::MetricsConfig) -> super::MetricsConfig {
        cfg.dt_s = self.time(cfg.dt_s);
        cfg.start_time_s = self.time(cfg.start_time_s);
        cfg
    }
}

/// An observer that hands the full-scale version of every sample to `inner` (or, without a
/// scale, every sample as it is).
pub struct FullScale<O> {
    /// The observer of the full-scale samples.
    pub inner: O,
    scale: Option<FroudeScale>,
    scratch: Sample,
}

impl<O> FullScale<O> {
    /// Wrap `inner`; `scale` None passes the samples through unchanged.
    pub fn new(inner: O, scale: Option<FroudeScale>) -> Self {
        Self {
            inner,
            scale,
            scratch: Sample::default(),
        }
    }
}

impl<O: Observer> Observer for FullScale<O> {
    fn detail(&self) -> SampleDetail {
        self.inner.detail()
    }
    #[inline]
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        match &self.scale {
            None => self.inner.record(s),
            Some(f) => {
                f.sample(s, &mut self.scratch);
                self.inner.record(&self.scratch)
            }
        }
    }
    fn finish(&mut self, failure: Option<&str>) -> Result<(), ObserverError> {
        self.inner.finish(failure)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn froude_laws_known_answers() {
        // λ = 25: √λ = 5 exactly, so every law is exact in floating point.
        let f = FroudeScale::new(25.0).unwrap();
        let same = |a: f64, b: f64| assert_eq!(a.to_bits(), b.to_bits(), "{a} vs {b}");
        same(f.time(2.0), 10.0);
        same(f.length(0.1), 2.5);
        same(f.acceleration(1.5), 1.5);
        same(f.velocity(2.0), 10.0);
        same(f.frequency(5.0), 1.0);
        same(f.angular_rate(0.5), 0.1);
        same(f.angular_acceleration(2.5), 0.1);
        same(f.force(1.0), 15625.0);
        same(f.moment(1.0), 390625.0);
        assert!(FroudeScale::new(0.0).is_none());
        assert!(FroudeScale::new(f64::NAN).is_none());
    }
}
