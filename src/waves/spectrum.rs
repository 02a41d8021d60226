//! Wave spectra: the paper's Pierson-Moskowitz form, the ITTC two-parameter form and JONSWAP.
//!
//! All three are one-sided spectra of the elevation `S(ω)` \[m² s/rad\] over the absolute
//! (earth-fixed) circular frequency ω \[rad/s\], with `m_n = ∫ ω^n S(ω) dω`, `Hs = 4 sqrt(m0)`.

use crate::error::InvalidInput;
use crate::limits::{HS_M, WAVE_PERIOD_S};

/// The period that fixes an ITTC two-parameter spectrum together with Hs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IttcPeriod {
    /// Peak (modal) period `Tp = 2π/ω_p` \[s\].
    Peak(f64),
    /// Mean zero-crossing period `Tz = 2π sqrt(m0/m2)` \[s\].
    ZeroCrossing(f64),
    /// Mean period `T1 = 2π m0/m1` \[s\].
    Mean(f64),
}

/// How a JONSWAP spectrum is normalised to its Hs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JonswapNormalisation {
    /// Scale numerically so that `4 sqrt(m0) = Hs` exactly (default).
    #[default]
    Exact,
    /// Goda's approximate factor `1 − 0.287 ln γ` (DNV-RP-C205, WEC-Sim, MSS); m0 is then
    /// off by up to 2 % for 1 ≤ γ ≤ 7 (−0.3 % at γ = 1.5, +0.2 % at 3.3, −1.75 % at 7, with
    /// σ = 0.07/0.09; test `jonswap_normalisation_and_peak`).
    Goda,
}

/// A one-sided wave-elevation spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spectrum {
    /// `S(ω) = A ω⁻⁵ exp(−B ω⁻⁴)`: the paper's Pierson-Moskowitz form
    /// (`A = 8.1e-3 g²`, `B = 3.11/Hs²`) and the ITTC two-parameter form share this shape.
    Bretschneider {
        /// Significant wave height the spectrum was built for \[m\].
        hs: f64,
        /// `A` \[m² rad⁴/s⁴ · s/rad\].
        a: f64,
        /// `B` \[rad⁴/s⁴\].
        b: f64,
    },
    /// JONSWAP: `S = c · S_B(ω; Hs, ω_p) · γ^r`, `r = exp(−(ω−ω_p)²/(2σ²ω_p²))`,
    /// σ = 0.07 for ω ≤ ω_p and 0.09 above (Hasselmann et al. 1973).
    Jonswap {
        /// Significant wave height \[m\].
        hs: f64,
        /// Peak frequency \[rad/s\].
        omega_p: f64,
        /// Peak-enhancement factor γ (1 gives the two-parameter PM shape).
        gamma: f64,
        /// Normalisation factor `c`.
        scale: f64,
    },
}

impl Spectrum {
    /// The paper's (ITTC one-parameter) Pierson-Moskowitz spectrum,
    /// `S(ω) = 8.1e-3 g²/ω⁵ exp(−3.11/(Hs² ω⁴))` (Zhu & Ma 2020, Eq. 19). Its constants assume
    /// g = 9.81 m/s²; `4 sqrt(m0)` is then 1.0013 Hs.
    pub fn pierson_moskowitz(hs_m: f64, g: f64) -> Result<Self, InvalidInput> {
        let hs = HS_M.check("hs_m", hs_m)?;
        Ok(Self::Bretschneider {
            hs,
            a: 8.1e-3 * g * g,
            b: 3.11 / (hs * hs),
        })
    }

    /// ITTC two-parameter (Bretschneider) spectrum `A ω⁻⁵ exp(−B ω⁻⁴)` with `A = B Hs²/4`, so
    /// that `m0 = A/(4B) = Hs²/16` exactly, and B from the exact moment relations of this shape:
    /// `Tp`: `B = (5/4)(2π/Tp)⁴`; `Tz`: `B = 16π³/Tz⁴` (= 496.1/Tz⁴); `T1`:
    /// `B = (2π/(Γ(3/4) T1))⁴` (= 691.3/T1⁴). The ITTC (1978) tables round these to
    /// 1949/T0⁴, 495/Tz⁴ and 691/T1⁴ (as in MSS `waveSpectrum.m`); the difference is < 0.2 %.
    pub fn ittc(hs_m: f64, period: IttcPeriod) -> Result<Self, InvalidInput> {
        let hs = HS_M.check("hs_m", hs_m)?;
        let b = match period {
            IttcPeriod::Peak(tp) => {
                let tp = WAVE_PERIOD_S.check("tp_s", tp)?;
                1.25 * (std::f64::consts::TAU / tp).powi(4)
            }
            IttcPeriod::ZeroCrossing(tz) => {
                let tz = WAVE_PERIOD_S.check("tz_s", tz)?;
                16.0 * std::f64::consts::PI.powi(3) / tz.powi(4)
            }
            IttcPeriod::Mean(t1) => {
                let t1 = WAVE_PERIOD_S.check("t1_s", t1)?;
                (std::f64::consts::TAU / (GAMMA_3_4 * t1)).powi(4)
            }
        };
        Ok(Self::Bretschneider {
            hs,
            a: b * hs * hs / 4.0,
            b,
        })
    }

    /// JONSWAP spectrum with peak period `tp_s` and peak-enhancement `gamma` (1 ≤ γ ≤ 10).
    pub fn jonswap(
        hs_m: f64,
        tp_s: f64,
        gamma: f64,
        normalisation: JonswapNormalisation,
    ) -> Result<Self, InvalidInput> {
        let hs = HS_M.check("hs_m", hs_m)?;
        let tp = WAVE_PERIOD_S.check("tp_s", tp_s)?;
        let gamma = crate::error::in_range("gamma", gamma, 1.0, 10.0)?;
        let omega_p = std::f64::consts::TAU / tp;
        let mut s = Self::Jonswap {
            hs,
            omega_p,
            gamma,
            scale: 1.0,
        };
        let scale = match normalisation {
            JonswapNormalisation::Goda => 1.0 - 0.287 * gamma.ln(),
            JonswapNormalisation::Exact => hs * hs / 16.0 / s.moment(0),
        };
        if let Self::Jonswap { scale: c, .. } = &mut s {
            *c = scale;
        }
        Ok(s)
    }

    /// Spectral density `S(ω)` \[m² s/rad\]; 0 for ω ≤ 0.
    #[inline]
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 || !omega.is_finite() {
            return 0.0;
        }
        match *self {
            Self::Bretschneider { a, b, .. } => {
                let w4 = (omega * omega) * (omega * omega);
                a / (w4 * omega) * (-b / w4).exp()
            }
            Self::Jonswap {
                hs,
                omega_p,
                gamma,
                scale,
            } => {
                let b = 1.25 * omega_p.powi(4);
                let a = b * hs * hs / 4.0;
                let w4 = (omega * omega) * (omega * omega);
                let sigma = if omega <= omega_p { 0.07 } else { 0.09 };
                let x = (omega - omega_p) / (sigma * omega_p);
                let r = (-0.5 * x * x).exp();
                scale * a / (w4 * omega) * (-b / w4).exp() * gamma.powf(r)
            }
        }
    }

    /// The significant wave height the spectrum was built for \[m\].
    pub fn hs(&self) -> f64 {
        match *self {
            Self::Bretschneider { hs, .. } | Self::Jonswap { hs, .. } => hs,
        }
    }

    /// Peak frequency ω_p \[rad/s\] (`(4B/5)^{1/4}` for the Bretschneider shape).
    pub fn peak_frequency(&self) -> f64 {
        match *self {
            Self::Bretschneider { b, .. } => (0.8 * b).powf(0.25),
            Self::Jonswap { omega_p, .. } => omega_p,
        }
    }

    /// Spectral moment `m_n = ∫_0^∞ ω^n S(ω) dω` for n < 4 (numerical: composite Simpson on a
    /// logarithmic grid from 0.2 ω_p to 50 ω_p plus the analytic ω⁻⁵ tail; relative error
    /// below 1e-9 for these shapes).
    pub fn moment(&self, n: i32) -> f64 {
        let wp = self.peak_frequency();
        let hi = 50.0 * wp;
        self.moment_between(n, 0.2 * wp, hi) + self.tail_moment(n, hi)
    }

    /// `∫_lo^hi ω^n S(ω) dω` by composite Simpson in ln ω (4000 intervals).
    pub fn moment_between(&self, n: i32, lo: f64, hi: f64) -> f64 {
        if hi <= lo || lo <= 0.0 {
            return 0.0;
        }
        let m = 4000;
        let (u0, u1) = (lo.ln(), hi.ln());
        let h = (u1 - u0) / m as f64;
        let f = |u: f64| {
            let w = u.exp();
            w.powi(n + 1) * self.density(w)
        };
        let mut sum = f(u0) + f(u1);
        for i in 1..m {
            let c = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += c * f(u0 + h * i as f64);
        }
        sum * h / 3.0
    }

    /// High-frequency tail `∫_hi^∞ ω^n S dω ≈ S(hi) hi^{n+1}/(4−n)` (pure ω⁻⁵ decay).
    fn tail_moment(&self, n: i32, hi: f64) -> f64 {
        if n >= 4 {
            return f64::INFINITY;
        }
        self.density(hi) * hi.powi(n + 1) / f64::from(4 - n)
    }

    /// Frequency band `[ω_lo, ω_hi]` holding the central `fraction` of m0 (equal tails).
    /// With `fraction = 0.995` it is the default synthesis band.
    pub fn energy_band(&self, fraction: f64) -> (f64, f64) {
        let tail = 0.5 * (1.0 - fraction);
        let cdf = CumulativeTable::new(self);
        (cdf.quantile(tail), cdf.quantile(1.0 - tail))
    }
}

/// Γ(3/4).
const GAMMA_3_4: f64 = 1.225_416_702_465_178;

/// Cumulative energy of a spectrum tabulated on a log grid, for quantiles (band edges,
/// equal-energy bins).
#[derive(Debug, Clone)]
pub(crate) struct CumulativeTable {
    omega: Vec<f64>,
    /// Fraction of the total m0 below `omega[i]`.
    cum: Vec<f64>,
}

impl CumulativeTable {
    pub(crate) fn new(s: &Spectrum) -> Self {
        let wp = s.peak_frequency();
        let (lo, hi) = (0.2 * wp, 50.0 * wp);
        let m = 20_000;
        let (u0, u1) = (lo.ln(), hi.ln());
        let h = (u1 - u0) / m as f64;
        let mut omega = Vec::with_capacity(m + 1);
        let mut cum = Vec::with_capacity(m + 1);
        let f = |u: f64| {
            let w = u.exp();
            w * s.density(w)
        };
        let mut acc = 0.0;
        let mut prev = f(u0);
        omega.push(lo);
        cum.push(0.0);
        for i in 1..=m {
            let u = u0 + h * i as f64;
            let mid = f(u - 0.5 * h);
            let cur = f(u);
            acc += h / 6.0 * (prev + 4.0 * mid + cur);
            prev = cur;
            omega.push(u.exp());
            cum.push(acc);
        }
        let total = acc + s.tail_moment(0, hi);
        for c in &mut cum {
            *c /= total;
        }
        Self { omega, cum }
    }

    pub(crate) fn parts(&self) -> (&[f64], &[f64]) {
        (&self.omega, &self.cum)
    }

    /// ω at which the cumulative fraction reaches `p` (linear interpolation; clamped to the
    /// table).
    pub(crate) fn quantile(&self, p: f64) -> f64 {
        let i = self.cum.partition_point(|&c| c < p);
        if i == 0 {
            return self.omega[0];
        }
        if i >= self.cum.len() {
            return *self.omega.last().expect("table is not empty");
        }
        let (c0, c1) = (self.cum[i - 1], self.cum[i]);
        let t = if c1 > c0 { (p - c0) / (c1 - c0) } else { 0.0 };
        self.omega[i - 1] + t * (self.omega[i] - self.omega[i - 1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn bretschneider_cdf_is_closed_form() {
        // For A ω⁻⁵ exp(−B ω⁻⁴) the cumulative fraction is exp(−B ω⁻⁴).
        let s = Spectrum::ittc(3.0, IttcPeriod::Peak(9.0)).unwrap();
        let Spectrum::Bretschneider { b, .. } = s else {
            unreachable!()
        };
        let (lo, hi) = s.energy_band(0.995);
        assert_relative_eq!((-b / lo.powi(4)).exp(), 0.0025, max_relative = 1e-4);
        assert_relative_eq!((-b / hi.powi(4)).exp(), 0.9975, max_relative = 1e-6);
    }
}
