//! # Waves
//!
//! Long-crested seas for the time-domain simulator: a regular wave, or an irregular sea from a
//! spectrum (the paper's Pierson-Moskowitz, ITTC two-parameter, JONSWAP) realised as a seeded
//! sum of harmonic components at absolute frequency ω, seen from the ship moving at speed U on
//! heading β (π = head seas):
//!
//! $$ \eta(x, y, t) = \sum_i a_i \cos\big(\omega_{e,i} t - k_i (x\cos\beta + y\sin\beta)
//!    \;+\; \varepsilon_i\big), \quad a_i = \sqrt{2 S(\omega_i)\Delta\omega_i},
//!    \quad \omega_{e,i} = \omega_i - k_i U \cos\beta, \quad k_i = \omega_i^2/g $$
//!
//! (x forward, y to port, in the ship frame; deep water). This is Eq. 19-22 of Zhu & Ma
//! (2020) with random phases ε_i uniform in [0, 2π).
//!
//! ## Design choices
//!
//! - **Never transform S to S_e.** Components stay at absolute ω; their phase advances at the
//!   *signed* ω_e. In following seas ω_e folds at `ω = g/(2U cos β)` and turns negative beyond
//!   `g/(U cos β)`; nothing divides by ω_e, so nothing is NaN there. A transfer function is
//!   applied as `H(ω_e)`, i.e. `conj(H(|ω_e|))` when ω_e < 0 ([`signed_transfer`]).
//! - **Band.** By default `[ω_lo, ω_hi]` holds the central 99.5 % of m0 (0.25 % cut in each
//!   tail, from the cumulative spectrum; for the ω⁻⁵ shapes this is 0.68 ω_p … 4.73 ω_p). Note
//!   the ω⁻⁵ tail makes m2 converge slowly: the band keeps ~94 % of the continuous m2, so the
//!   record's Tz is ~3 % above the continuous spectrum's (the discrete components' own Tz is
//!   exact, see [`WaveField::zero_crossing_period`]).
//! - **Spacing.** Jittered bins (default, MSS practice) or equal-energy bins make the record
//!   non-repeating; equal spacing repeats after `2π/Δω` and is for tests. Amplitudes are
//!   deterministic (`sqrt(2 S Δω)`), which gives low-variance RMS comparisons between designs
//!   on a common seed; Tucker, Challenor & Carter (1984) note this under-represents group and
//!   extreme statistics.
//! - **Seeds.** One RNG stream per purpose ([`STREAM_PHASES`], [`STREAM_JITTER`]).
//! - **Speed.** For the simulator loop, precompute a [`WaveChannel`] per signal (elevation at a
//!   point, orbital velocity at a foil, a force with its complex transfer function) and advance
//!   a [`PhasorBank`] once per step: each channel then costs two multiply-adds per component
//!   and the step no sin/cos at all.
//!
//! ## Use in a fixed-step loop
//!
//! ```
//! use ridecontrol::waves::{signed_transfer, Sea, SeaConfig};
//! use num_complex::Complex64;
//!
//! let cfg: SeaConfig =
//!     serde_json::from_str(r#"{"type": "pierson_moskowitz", "hs_m": 2.5}"#).unwrap();
//! let sea = Sea::from_config(&cfg, None, 9.81).unwrap();
//! let field = sea.realise(42, 20.6); // seed, ship speed [m/s]
//! // Once per run: one channel per signal.
//! let f3 = field.channel(|c| signed_transfer(c.omega_e, Complex64::new(1e5, 0.0)), 0.0, 0.0);
//! let eta_bow = field.elevation_channel(40.0, 0.0);
//! let w_foil = field.vertical_velocity_channel(35.0, 5.0, -2.0);
//! let mut bank = field.phasor_bank(0.01);
//! // t = 0: evaluate before the first advance.
//! let f3_0 = bank.evaluate(&f3);
//! for _ in 0..1000 {
//!     // Step to t + dt and read the channels there, without sin/cos.
//!     let [f, w] = bank.advance_and_evaluate([&f3, &w_foil]);
//!     assert!(f.is_finite() && w.is_finite());
//! }
//! // Logged signals only on logged steps.
//! let eta = bank.evaluate(&eta_bow);
//! assert!((eta - field.elevation(bank.time(), 40.0, 0.0)).abs() < 1e-9);
//! # let _ = f3_0;
//! ```
//!
//! ## References
//!
//! 1. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *J. Hydrodynamics* 32 (2020), Eq. 19-22.
//! 2. ITTC, "Report of the Seakeeping Committee", Proc. 15th ITTC (1978) (two-parameter
//!    spectrum); T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
//!    2nd ed., Wiley (2021), §10.2 (spectra, encounter frequency, MSS `waveSpectrum.m`).
//! 3. K. Hasselmann et al., "Measurements of wind-wave growth and swell decay during the Joint
//!    North Sea Wave Project (JONSWAP)", *Dtsch. Hydrogr. Z.* A8(12) (1973).
//! 4. Y. Goda, *Random Seas and Design of Maritime Structures*, World Scientific (2000)
//!    (JONSWAP normalisation `1 − 0.287 ln γ`); DNV-RP-C205 (2019) §3.5.5.
//! 5. M. J. Tucker, P. G. Challenor, D. J. T. Carter, "Numerical simulation of a random sea: a
//!    common error and its effect upon wave group statistics", *Appl. Ocean Res.* 6 (1984)
//!    118-122, doi:10.1016/0141-1187(84)90050-6.

mod field;
mod phasor;
mod spectrum;

pub use field::{
    encounter_frequency, signed_transfer, Spacing, WaveComponent, WaveField, STREAM_JITTER,
    STREAM_PHASES,
};
pub use phasor::{PhasorBank, WaveChannel};
pub use spectrum::{IttcPeriod, JonswapNormalisation, Spectrum};

use crate::error::{finite, in_range, InvalidInput};
use crate::limits::{
    WAVELENGTH_M, WAVELENGTH_OVER_LENGTH, WAVE_AMPLITUDE_M, WAVE_FREQUENCY_RAD_S, WAVE_PERIOD_S,
};

/// Start-up ramp on the wave forcing, `R(t) = ½(1 + cos(π + π t/t_r))` for `t < t_r` and 1
/// after (the WEC-Sim form, timedomain.md §1.1; about 5 peak periods is common). Multiply the
/// wave channels by it to avoid the start-up transient; exclude the ramp from the metrics with
/// `MetricsConfig::start_time_s`. `ramp_s ≤ 0` gives 1.
#[inline]
pub fn ramp_factor(t_s: f64, ramp_s: f64) -> f64 {
    if ramp_s <= 0.0 || t_s >= ramp_s {
        1.0
    } else if t_s <= 0.0 {
        0.0
    } else {
        0.5 * (1.0 + (std::f64::consts::PI + std::f64::consts::PI * t_s / ramp_s).cos())
    }
}

/// Default number of components of an irregular sea.
pub const DEFAULT_COMPONENTS: usize = 200;
/// Fraction of m0 the default band captures.
pub const DEFAULT_ENERGY_FRACTION: f64 = 0.995;

/// Most wave components of one irregular sea (200 resolve a spectrum well; the cost of a run
/// grows with the count).
pub const MAX_COMPONENTS: usize = 10_000;

fn default_heading_deg() -> f64 {
    180.0
}
fn default_components() -> usize {
    DEFAULT_COMPONENTS
}
fn default_gamma() -> f64 {
    3.3
}

/// Component-synthesis options shared by the irregular seas (file form).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthesisConfig {
    /// Number of components (default 200).
    #[serde(default = "default_components")]
    pub components: usize,
    /// Lower band edge \[rad/s\] (default: 0.25 % of m0 below it).
    #[serde(default)]
    pub omega_min_rad_s: Option<f64>,
    /// Upper band edge \[rad/s\] (default: 0.25 % of m0 above it).
    #[serde(default)]
    pub omega_max_rad_s: Option<f64>,
    /// Frequency spacing (default `jittered`).
    #[serde(default)]
    pub spacing: Spacing,
}

/// Sea state as written in a scenario file: `{"type": "jonswap", "hs_m": 2.5, "tp_s": 8, ...}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum SeaConfig {
    /// A regular wave: `amplitude_m` and exactly one of `wavelength_over_length`,
    /// `wavelength_m`, `omega_rad_s`, `period_s`.
    Regular {
        /// Wave amplitude ζa \[m\].
        amplitude_m: f64,
        /// λ/L (needs the ship length).
        #[serde(default)]
        wavelength_over_length: Option<f64>,
        /// Wavelength λ \[m\].
        #[serde(default)]
        wavelength_m: Option<f64>,
        /// Absolute circular frequency ω \[rad/s\].
        #[serde(default)]
        omega_rad_s: Option<f64>,
        /// Absolute period \[s\].
        #[serde(default)]
        period_s: Option<f64>,
        /// Phase ε \[deg\] (default 0).
        #[serde(default)]
        phase_deg: f64,
        /// Heading β \[deg\] (180 = head seas, default).
        #[serde(default = "default_heading_deg")]
        heading_deg: f64,
    },
    /// The paper's Pierson-Moskowitz spectrum (one parameter, Hs).
    PiersonMoskowitz {
        /// Significant wave height \[m\].
        hs_m: f64,
        /// Heading β \[deg\] (180 = head seas, default).
        #[serde(default = "default_heading_deg")]
        heading_deg: f64,
        /// Number of components (default 200).
        #[serde(default = "default_components")]
        components: usize,
        /// Lower band edge \[rad/s\].
        #[serde(default)]
        omega_min_rad_s: Option<f64>,
        /// Upper band edge \[rad/s\].
        #[serde(default)]
        omega_max_rad_s: Option<f64>,
        /// Frequency spacing.
        #[serde(default)]
        spacing: Spacing,
    },
    /// ITTC two-parameter spectrum: `hs_m` and exactly one of `tp_s`, `tz_s`, `t1_s`.
    Ittc {
        /// Significant wave height \[m\].
        hs_m: f64,
        /// Peak period \[s\].
        #[serde(default)]
        tp_s: Option<f64>,
        /// Mean zero-crossing period \[s\].
        #[serde(default)]
        tz_s: Option<f64>,
        /// Mean period T1 \[s\].
        #[serde(default)]
        t1_s: Option<f64>,
        /// Heading β \[deg\] (180 = head seas, default).
        #[serde(default = "default_heading_deg")]
        heading_deg: f64,
        /// Number of components (default 200).
        #[serde(default = "default_components")]
        components: usize,
        /// Lower band edge \[rad/s\].
        #[serde(default)]
        omega_min_rad_s: Option<f64>,
        /// Upper band edge \[rad/s\].
        #[serde(default)]
        omega_max_rad_s: Option<f64>,
        /// Frequency spacing.
        #[serde(default)]
        spacing: Spacing,
    },
    /// JONSWAP spectrum.
    Jonswap {
        /// Significant wave height \[m\].
        hs_m: f64,
        /// Peak period \[s\].
        tp_s: f64,
        /// Peak-enhancement factor γ (default 3.3; 1 ≤ γ ≤ 10).
        #[serde(default = "default_gamma")]
        gamma: f64,
        /// Normalisation (`exact`, default, or `goda`).
        #[serde(default)]
        normalisation: JonswapNormalisation,
        /// Heading β \[deg\] (180 = head seas, default).
        #[serde(default = "default_heading_deg")]
        heading_deg: f64,
        /// Number of components (default 200).
        #[serde(default = "default_components")]
        components: usize,
        /// Lower band edge \[rad/s\].
        #[serde(default)]
        omega_min_rad_s: Option<f64>,
        /// Upper band edge \[rad/s\].
        #[serde(default)]
        omega_max_rad_s: Option<f64>,
        /// Frequency spacing.
        #[serde(default)]
        spacing: Spacing,
    },
}

/// A validated regular wave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularWave {
    /// Amplitude \[m\].
    pub amplitude: f64,
    /// Absolute circular frequency \[rad/s\].
    pub omega: f64,
    /// Phase \[rad\].
    pub phase: f64,
}

/// Validated synthesis options of an irregular sea.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Synthesis {
    /// Number of components.
    pub components: usize,
    /// Band `[ω_lo, ω_hi]` \[rad/s\].
    pub omega_lo: f64,
    /// Upper band edge \[rad/s\].
    pub omega_hi: f64,
    /// Spacing.
    pub spacing: Spacing,
}

/// What kind of sea.
#[derive(Debug, Clone, PartialEq)]
pub enum SeaKind {
    /// One harmonic component.
    Regular(RegularWave),
    /// A spectrum and how to realise it.
    Irregular {
        /// The spectrum.
        spectrum: Spectrum,
        /// The synthesis options.
        synthesis: Synthesis,
    },
}

/// A validated sea state (SI, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct Sea {
    /// Heading β \[rad\] (π = head seas).
    pub heading_rad: f64,
    /// The sea.
    pub kind: SeaKind,
    /// Gravity \[m/s²\].
    pub g: f64,
}

impl Sea {
    /// Validate a file sea state. `ship_length_m` is needed only for `wavelength_over_length`.
    /// Field paths in errors are relative to the sea object (prefix them with
    /// [`InvalidInput::within`]).
    pub fn from_config(
        cfg: &SeaConfig,
        ship_length_m: Option<f64>,
        g: f64,
    ) -> Result<Self, InvalidInput> {
        let heading_deg = match cfg {
            SeaConfig::Regular { heading_deg, .. }
            | SeaConfig::PiersonMoskowitz { heading_deg, .. }
            | SeaConfig::Ittc { heading_deg, .. }
            | SeaConfig::Jonswap { heading_deg, .. } => *heading_deg,
        };
        let heading_rad = in_range("heading_deg", heading_deg, -360.0, 360.0)?.to_radians();
        let kind = match cfg {
            SeaConfig::Regular {
                amplitude_m,
                wavelength_over_length,
                wavelength_m,
                omega_rad_s,
                period_s,
                phase_deg,
                ..
            } => {
                let amplitude = WAVE_AMPLITUDE_M.check("amplitude_m", *amplitude_m)?;
                let given = [
                    wavelength_over_length.is_some(),
                    wavelength_m.is_some(),
                    omega_rad_s.is_some(),
                    period_s.is_some(),
                ];
                if given.iter().filter(|&&b| b).count() != 1 {
                    return Err(InvalidInput::new(
                        "wavelength_over_length",
                        format!("{} of 4 given", given.iter().filter(|&&b| b).count()),
                        "exactly one of wavelength_over_length, wavelength_m, omega_rad_s, period_s",
                    ));
                }
                let omega = if let Some(r) = wavelength_over_length {
                    let r = WAVELENGTH_OVER_LENGTH.check("wavelength_over_length", *r)?;
                    let l = match ship_length_m {
                        Some(l) if l.is_finite() && l > 0.0 => l,
                        _ => {
                            return Err(InvalidInput::new(
                                "wavelength_over_length",
                                r,
                                "a ship length to refer to (use wavelength_m instead)",
                            ))
                        }
                    };
                    (g * std::f64::consts::TAU / (r * l)).sqrt()
                } else if let Some(lam) = wavelength_m {
                    let lam = WAVELENGTH_M.check("wavelength_m", *lam)?;
                    (g * std::f64::consts::TAU / lam).sqrt()
                } else if let Some(w) = omega_rad_s {
                    WAVE_FREQUENCY_RAD_S.check("omega_rad_s", *w)?
                } else {
                    let t = WAVE_PERIOD_S.check("period_s", period_s.unwrap_or(f64::NAN))?;
                    std::f64::consts::TAU / t
                };
                let phase = finite("phase_deg", *phase_deg)?.to_radians();
                SeaKind::Regular(RegularWave {
                    amplitude,
                    omega,
                    phase,
                })
            }
            SeaConfig::PiersonMoskowitz {
                hs_m,
                components,
                omega_min_rad_s,
                omega_max_rad_s,
                spacing,
                ..
            } => {
                let spectrum = Spectrum::pierson_moskowitz(*hs_m, g)?;
                irregular(
                    spectrum,
                    *components,
                    *omega_min_rad_s,
                    *omega_max_rad_s,
                    *spacing,
                )?
            }
            SeaConfig::Ittc {
                hs_m,
                tp_s,
                tz_s,
                t1_s,
                components,
                omega_min_rad_s,
                omega_max_rad_s,
                spacing,
                ..
            } => {
                let period = match (tp_s, tz_s, t1_s) {
                    (Some(tp), None, None) => IttcPeriod::Peak(*tp),
                    (None, Some(tz), None) => IttcPeriod::ZeroCrossing(*tz),
                    (None, None, Some(t1)) => IttcPeriod::Mean(*t1),
                    _ => {
                        return Err(InvalidInput::new(
                            "tp_s",
                            "none or several periods",
                            "exactly one of tp_s, tz_s, t1_s",
                        ))
                    }
                };
                let spectrum = Spectrum::ittc(*hs_m, period)?;
                irregular(
                    spectrum,
                    *components,
                    *omega_min_rad_s,
                    *omega_max_rad_s,
                    *spacing,
                )?
            }
            SeaConfig::Jonswap {
                hs_m,
                tp_s,
                gamma,
                normalisation,
                components,
                omega_min_rad_s,
                omega_max_rad_s,
                spacing,
                ..
            } => {
                let spectrum = Spectrum::jonswap(*hs_m, *tp_s, *gamma, *normalisation)?;
                irregular(
                    spectrum,
                    *components,
                    *omega_min_rad_s,
                    *omega_max_rad_s,
                    *spacing,
                )?
            }
        };
        Ok(Self {
            heading_rad,
            kind,
            g,
        })
    }

    /// Realise the sea for a ship at `speed_mps` with `seed` (the seed is unused for a regular
    /// wave).
    pub fn realise(&self, seed: u64, speed_mps: f64) -> WaveField {
        match &self.kind {
            SeaKind::Regular(r) => WaveField::from_components(
                vec![WaveComponent::new(
                    r.omega,
                    r.amplitude,
                    r.phase,
                    0.0,
                    speed_mps,
                    self.heading_rad,
                    self.g,
                )],
                speed_mps,
                self.heading_rad,
                self.g,
            ),
            SeaKind::Irregular {
                spectrum,
                synthesis,
            } => WaveField::synthesise(
                spectrum,
                synthesis.components,
                synthesis.omega_lo,
                synthesis.omega_hi,
                synthesis.spacing,
                seed,
                speed_mps,
                self.heading_rad,
                self.g,
            ),
        }
    }
}

fn irregular(
    spectrum: Spectrum,
    components: usize,
    omega_min: Option<f64>,
    omega_max: Option<f64>,
    spacing: Spacing,
) -> Result<SeaKind, InvalidInput> {
    if !(1..=MAX_COMPONENTS).contains(&components) {
        return Err(InvalidInput::new(
            "components",
            components,
            format!("an integer in [1, {MAX_COMPONENTS}] (wave components of one sea)"),
        ));
    }
    let (lo_default, hi_default) = spectrum.energy_band(DEFAULT_ENERGY_FRACTION);
    let lo = match omega_min {
        Some(w) => WAVE_FREQUENCY_RAD_S.check("omega_min_rad_s", w)?,
        None => lo_default,
    };
    let hi = match omega_max {
        Some(w) => WAVE_FREQUENCY_RAD_S.check("omega_max_rad_s", w)?,
        None => hi_default,
    };
    if hi <= lo {
        return Err(InvalidInput::new(
            "omega_max_rad_s",
            hi,
            format!("> omega_min_rad_s ({lo})"),
        ));
    }
    Ok(SeaKind::Irregular {
        spectrum,
        synthesis: Synthesis {
            components,
            omega_lo: lo,
            omega_hi: hi,
            spacing,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_rises_smoothly_from_zero_to_one() {
        assert!(ramp_factor(0.0, 10.0).abs() < 1e-15);
        assert!((ramp_factor(5.0, 10.0) - 0.5).abs() < 1e-15);
        assert!((ramp_factor(10.0, 10.0) - 1.0).abs() < 1e-15);
        assert!((ramp_factor(3.0, 0.0) - 1.0).abs() < 1e-15);
        let mut prev = 0.0;
        for i in 0..=100 {
            let r = ramp_factor(0.1 * i as f64, 10.0);
            assert!(r >= prev);
            prev = r;
        }
    }

    #[test]
    fn config_parses_and_rejects_unknown_fields() {
        let c: SeaConfig =
            serde_json::from_str(r#"{"type": "jonswap", "hs_m": 2.5, "tp_s": 8.0}"#).unwrap();
        let sea = Sea::from_config(&c, None, 9.81).unwrap();
        assert!(matches!(sea.kind, SeaKind::Irregular { .. }));
        assert!(serde_json::from_str::<SeaConfig>(
            r#"{"type": "jonswap", "hs_m": 2.5, "tp_s": 8.0, "hs": 1}"#
        )
        .is_err());
    }
}
