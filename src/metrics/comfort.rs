//! Motion-sickness measures: O'Hanlon & McCauley's MSI and the ISO 2631-1 Wf weighting.

use num_complex::Complex64;
use std::f64::consts::{PI, TAU};

/// Standard normal cumulative distribution Φ(x), from erfc by Abramowitz & Stegun (1964)
/// Eq. 7.1.26 (|error of erf| ≤ 1.5e-7, so Φ is good to 1e-7: 1e-5 percentage points of MSI).
pub fn normal_cdf(x: f64) -> f64 {
    let z = x / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * z.abs());
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erfc_abs = poly * (-z * z).exp();
    let erf = 1.0 - erfc_abs;
    let erf = if z >= 0.0 { erf } else { -erf };
    0.5 * (1.0 + erf)
}

/// Motion-sickness incidence \[%\] for a 2-hour exposure, O'Hanlon & McCauley (1974) as given by
/// Lloyd (1989) and MSS `HMmsi.m`:
/// `MSI = 100 Φ((log10(ā/g) − μ)/0.4)`, `μ = −0.819 + 2.32 (log10 ω_e)²`,
/// with ā the mean absolute vertical acceleration \[m/s²\] and ω_e \[rad/s\] its characteristic
/// frequency. Returns 0 for ā ≤ 0 or ω_e ≤ 0 (no motion).
pub fn msi_ohanlon_mccauley(mean_abs_acc_mps2: f64, omega_rad_s: f64, g: f64) -> f64 {
    if !(mean_abs_acc_mps2 > 0.0 && omega_rad_s > 0.0) {
        return 0.0;
    }
    let mu = -0.819 + 2.32 * omega_rad_s.log10().powi(2);
    100.0 * normal_cdf(((mean_abs_acc_mps2 / g).log10() - mu) / 0.4)
}

/// ISO 2631-1 (1997) Table 3, weighting Wf (motion sickness): band limits f1 = 0.08 Hz,
/// f2 = 0.63 Hz (Q1 = 0.71), acceleration-velocity transition f3 = ∞, f4 = 0.25 Hz
/// (Q4 = 0.86), upward step f5 = 0.0625 Hz (Q5 = 0.80), f6 = 0.1 Hz (Q6 = 0.80).
pub mod wf_parameters {
    /// f1 \[Hz\].
    pub const F1_HZ: f64 = 0.08;
    /// f2 \[Hz\].
    pub const F2_HZ: f64 = 0.63;
    /// f4 \[Hz\].
    pub const F4_HZ: f64 = 0.25;
    /// f5 \[Hz\].
    pub const F5_HZ: f64 = 0.0625;
    /// f6 \[Hz\].
    pub const F6_HZ: f64 = 0.1;
    /// Q1 (both band-limiting sections).
    pub const Q1: f64 = 0.71;
    /// Q4.
    pub const Q4: f64 = 0.86;
    /// Q5.
    pub const Q5: f64 = 0.80;
    /// Q6.
    pub const Q6: f64 = 0.80;
}

/// The four second-order sections of Wf as `(b2, b1, b0, a2, a1, a0)` of
/// `(b2 s² + b1 s + b0)/(a2 s² + a1 s + a0)`, with their characteristic frequency \[rad/s\].
///
/// - high-pass `s²/(s² + ω1 s/Q1 + ω1²)`; low-pass `ω2²/(s² + ω2 s/Q1 + ω2²)`;
/// - transition `1/(1 + s/(Q4 ω4) + s²/ω4²)`;
/// - upward step `(s² + ω5 s/Q5 + ω5²)/(s² + ω6 s/Q6 + ω6²)`.
///
/// The step is written **without** the `(ω6/ω5)²` factor, which gives the ISO table's
/// normalisation (peak ≈ 1.0 near 0.16 Hz); BS 6841 instead carries an overall factor ≈ 0.4
/// (timedomain.md §3 "normalisation trap").
fn sections() -> [([f64; 6], f64); 4] {
    use wf_parameters::*;
    let (w1, w2, w4, w5, w6) = (
        TAU * F1_HZ,
        TAU * F2_HZ,
        TAU * F4_HZ,
        TAU * F5_HZ,
        TAU * F6_HZ,
    );
    [
        ([1.0, 0.0, 0.0, 1.0, w1 / Q1, w1 * w1], w1),
        ([0.0, 0.0, w2 * w2, 1.0, w2 / Q1, w2 * w2], w2),
        ([0.0, 0.0, 1.0, 1.0 / (w4 * w4), 1.0 / (Q4 * w4), 1.0], w4),
        (
            [1.0, w5 / Q5, w5 * w5, 1.0, w6 / Q6, w6 * w6],
            (w5 * w6).sqrt(),
        ),
    ]
}

/// Continuous Wf(s) at frequency `f_hz` (complex; |Wf| is the ISO weighting factor).
pub fn wf_response(f_hz: f64) -> Complex64 {
    let s = Complex64::new(0.0, TAU * f_hz);
    sections()
        .iter()
        .map(|(c, _)| {
            let num = c[0] * s * s + c[1] * s + c[2];
            let den = c[3] * s * s + c[4] * s + c[5];
            num / den
        })
        .product()
}

/// One digital biquad (transposed direct form II).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    s1: f64,
    s2: f64,
}

impl Biquad {
    /// Bilinear transform of `(b2 s² + b1 s + b0)/(a2 s² + a1 s + a0)` at step `dt`, prewarped
    /// at `omega_w`: `s = K (z − 1)/(z + 1)`, `K = ω_w / tan(ω_w dt/2)`.
    fn bilinear(c: [f64; 6], omega_w: f64, dt: f64) -> Self {
        let k = omega_w / (0.5 * omega_w * dt).tan();
        let k2 = k * k;
        let (b2, b1, b0, a2, a1, a0) = (c[0], c[1], c[2], c[3], c[4], c[5]);
        let n0 = b2 * k2 + b1 * k + b0;
        let n1 = 2.0 * (b0 - b2 * k2);
        let n2 = b2 * k2 - b1 * k + b0;
        let d0 = a2 * k2 + a1 * k + a0;
        let d1 = 2.0 * (a0 - a2 * k2);
        let d2 = a2 * k2 - a1 * k + a0;
        Self {
            b: [n0 / d0, n1 / d0, n2 / d0],
            a: [d1 / d0, d2 / d0],
            s1: 0.0,
            s2: 0.0,
        }
    }

    #[inline]
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s1;
        self.s1 = self.b[1] * x - self.a[0] * y + self.s2;
        self.s2 = self.b[2] * x - self.a[1] * y;
        y
    }

    fn response(&self, z: Complex64) -> Complex64 {
        let zi = z.inv();
        (self.b[0] + self.b[1] * zi + self.b[2] * zi * zi)
            / (1.0 + self.a[0] * zi + self.a[1] * zi * zi)
    }
}

/// The Wf weighting as a time-domain filter at a fixed sample step: the cascade of the four
/// sections, each bilinear-transformed with prewarping at its own characteristic frequency.
/// At dt ≤ 0.02 s the digital response is within 0.5 % of the continuous Wf over 0.05-1 Hz,
/// at dt = 0.05 s within 1 % (bilinear warping grows as (ω dt)²; tests
/// `wf_filter_matches_the_continuous_weighting`, `validate_iso2631_wf_table`).
#[derive(Debug, Clone, PartialEq)]
pub struct WfFilter {
    stages: [Biquad; 4],
    dt: f64,
}

impl WfFilter {
    /// A filter for sample step `dt` \[s\] (dt < 0.5 s so that the Nyquist frequency exceeds
    /// 1 Hz).
    pub fn new(dt: f64) -> Self {
        let secs = sections();
        Self {
            stages: secs.map(|(c, w)| Biquad::bilinear(c, w, dt)),
            dt,
        }
    }

    /// Sample step \[s\].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Filter one sample of vertical acceleration \[m/s²\]; returns a_w \[m/s²\].
    #[inline]
    pub fn step(&mut self, a: f64) -> f64 {
        let mut x = a;
        for s in &mut self.stages {
            x = s.step(x);
        }
        x
    }

    /// Zero the state.
    pub fn reset(&mut self) {
        for s in &mut self.stages {
            s.s1 = 0.0;
            s.s2 = 0.0;
        }
    }

    /// Digital frequency response at `f_hz`.
    pub fn response(&self, f_hz: f64) -> Complex64 {
        let z = Complex64::from_polar(1.0, TAU * f_hz * self.dt);
        self.stages.iter().map(|s| s.response(z)).product()
    }
}

/// [`WfFilter`] on several channels at once (struct of arrays, `LANES` lanes, the same
/// coefficients for all): lane l gives bitwise what a [`WfFilter`] fed with lane l's samples
/// gives (the same operations in the same order, per lane), in about half the instructions
/// (the lanes pair up in vector registers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct WfFilterLanes<const LANES: usize> {
    /// Per section: `b0, b1, b2, a1, a2` of its biquad.
    coef: [[f64; 5]; 4],
    s1: [[f64; LANES]; 4],
    s2: [[f64; LANES]; 4],
}

impl<const LANES: usize> WfFilterLanes<LANES> {
    /// Filters for sample step `dt` \[s\] (as [`WfFilter::new`]).
    pub(crate) fn new(dt: f64) -> Self {
        let f = WfFilter::new(dt);
        Self {
            coef: f.stages.map(|q| [q.b[0], q.b[1], q.b[2], q.a[0], q.a[1]]),
            s1: [[0.0; LANES]; 4],
            s2: [[0.0; LANES]; 4],
        }
    }

    /// Filter one sample per lane (as [`WfFilter::step`] per lane).
    #[inline(always)]
    pub(crate) fn step(&mut self, a: [f64; LANES]) -> [f64; LANES] {
        let mut x = a;
        for ((c, s1), s2) in self.coef.iter().zip(&mut self.s1).zip(&mut self.s2) {
            let mut y = [0.0; LANES];
            for l in 0..LANES {
                y[l] = c[0] * x[l] + s1[l];
                s1[l] = c[1] * x[l] - c[3] * y[l] + s2[l];
                s2[l] = c[2] * x[l] - c[4] * y[l];
            }
            x = y;
        }
        x
    }
}

/// ISO 2631-1 motion-sickness incidence \[%\] from the dose value, `MSI = K_m MSDV_z` with
/// `K_m = 1/3` (mixed population of adults).
pub fn msi_iso(msdv_m_s1_5: f64) -> f64 {
    msdv_m_s1_5 / 3.0
}

/// Mean absolute value of a zero-mean Gaussian signal of standard deviation σ: `sqrt(2/π) σ`.
pub fn gaussian_mean_abs(sigma: f64) -> f64 {
    (2.0 / PI).sqrt() * sigma
}

/// Wf-weighted RMS of a vertical acceleration given by its one-sided spectrum `S_a(ω)`
/// [m²/s⁴ per rad/s] on an increasing grid `omega` \[rad/s\] (trapezoid rule):
/// `a_w,rms = sqrt(∫ |Wf(ω/2π)|² S_a(ω) dω)`. The dose over T is `a_w,rms sqrt(T)`.
pub fn wf_weighted_rms(omega: &[f64], s_a: &[f64]) -> f64 {
    let f = |i: usize| wf_response(omega[i] / TAU).norm_sqr() * s_a[i];
    let mut sum = 0.0;
    for i in 1..omega.len().min(s_a.len()) {
        sum += 0.5 * (f(i - 1) + f(i)) * (omega[i] - omega[i - 1]);
    }
    sum.max(0.0).sqrt()
}

/// O'Hanlon-McCauley MSI \[%\] of a Gaussian vertical acceleration from its spectrum (the
/// frequency-domain route, e.g. with Eq. 23 of Zhu & Ma 2020): `ā = sqrt(2/π) sqrt(m0)`,
/// characteristic `ω = sqrt(m2/m0)` (the zero-crossing frequency, the time-domain choice of
/// [`crate::metrics::MetricsAccumulator`]).
pub fn msi_from_spectrum(omega: &[f64], s_a: &[f64], g: f64) -> f64 {
    let (mut m0, mut m2) = (0.0, 0.0);
    for i in 1..omega.len().min(s_a.len()) {
        let dw = omega[i] - omega[i - 1];
        m0 += 0.5 * (s_a[i - 1] + s_a[i]) * dw;
        m2 += 0.5 * (omega[i - 1].powi(2) * s_a[i - 1] + omega[i].powi(2) * s_a[i]) * dw;
    }
    if m0 <= 0.0 {
        return 0.0;
    }
    msi_ohanlon_mccauley(gaussian_mean_abs(m0.sqrt()), (m2 / m0).sqrt(), g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane of [`WfFilterLanes`] is bitwise a [`WfFilter`] on that lane's samples.
    #[test]
    fn lanes_are_bitwise_single_filters() {
        for dt in [0.005, 0.01, 0.02] {
            let mut lanes = WfFilterLanes::<4>::new(dt);
            let mut single: Vec<WfFilter> = (0..4).map(|_| WfFilter::new(dt)).collect();
            let mut rng = crate::rng::Rng::new(5);
            for _ in 0..5000 {
                let a = [
                    rng.normal(),
                    3.0 * rng.normal(),
                    rng.uniform_in(-1.0, 1.0),
                    0.0,
                ];
                let got = lanes.step(a);
                for ((f, &x), &g) in single.iter_mut().zip(&a).zip(&got) {
                    assert_eq!(f.step(x).to_bits(), g.to_bits());
                }
            }
        }
    }
}
