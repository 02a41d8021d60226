//! # Accepted ranges of the physical inputs
//!
//! The tool is meant for fast craft from tank models to full scale: waterline lengths from a
//! 0.5 m model to a 300 m ship, speeds up to 40 m/s (78 kn), waves from model-scale ripples to
//! ocean swell. Every number of a scenario or hull file is checked against the range below when
//! the file is validated, so that a mistyped unit or a stray exponent (a 3·10⁹ m hull, a
//! 10⁶ s step) is refused with the accepted range instead of driving the solvers into regimes
//! they are not built for (matrices whose eigen-decompositions do not converge, runs of
//! billions of steps). The error names the field, the value and the range with its meaning:
//!
//! ```text
//! `vessel.hull.demihull.length_m` = 3000000000: expected a number in [0.5, 300] m
//! (waterline length: 0.5 m tank model to 300 m ship)
//! ```
//!
//! | quantity | range | why |
//! |---|---|---|
//! | waterline length L | 0.5-300 m | tank models to the largest fast ships |
//! | demihull waterline beam B | 0.01-60 m and 0.02-0.5 L | slender hulls (strip theory); catamaran demihulls ~0.08 L, fast monohulls ≤ 0.3 L |
//! | draught T | 0.005-20 m and 0.005-0.2 L | slender hulls; the WPC at 0.03 L, Wigley at 0.06 L |
//! | demihull spacing | 0 (monohull) or from the demihull beam to 1.0 L | catamarans at 0.15-0.4 L |
//! | mass | 0.5-2 × the displaced mass | a hull far from its design draught is not the hull modelled |
//! | k_yy | 0.1-0.5 L | 0.25 L typical (a uniform slender beam: 0.29 L) |
//! | water density | 950-1100 kg/m³ | fresh to dense sea water |
//! | gravity | 9.7-9.9 m/s² | the Earth's surface |
//! | speed | 0-40 m/s (0-78 kn), Fn 0-3 | to the fastest passenger catamarans |
//! | wave frequency | 0.05-60 rad/s | ocean swell (λ 25 km) to a 0.5 m model's shortest waves (λ 2 cm) |
//! | significant height | 0.001-30 m | tank seas to extreme ocean seas |
//! | wave periods | 0.2-30 s | model-scale seas to swell |
//! | regular amplitude | 0.0001-15 m | |
//! | simulated duration | 0.01-86400 s | up to one day of simulated time |
//! | time step | 0.0001-1 s | and at most 10⁸ steps per run |
//! | foil / tab area (per surface) | 0.0001-50 m² | a model's few cm² to a 300 m ship's foils |
//! | aspect ratio | 0.2-20 | |
//! | actuator rate limit | 0.01-1000 deg/s | |
//! | actuator time constant | 0-10 s | |
//! | controller sample rate | 0.1-10000 Hz | |

use crate::error::InvalidInput;

/// The accepted range `[lo, hi]` of one physical quantity, with its unit and what it covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// Smallest accepted value.
    pub lo: f64,
    /// Largest accepted value.
    pub hi: f64,
    /// Unit as printed after the range (`"m"`, `"rad/s"`, `""`).
    pub unit: &'static str,
    /// What the range covers, printed with it.
    pub meaning: &'static str,
}

impl Limit {
    /// `value` if it is finite and within the range, else an [`InvalidInput`] for `field`
    /// naming the range, its unit and its meaning.
    pub fn check(&self, field: &str, value: f64) -> Result<f64, InvalidInput> {
        self.check_scaled(field, value, 1.0, "")
    }

    /// Like [`Limit::check`] for a range given relative to a reference (`B/L`): the range
    /// `[lo, hi] × reference` is accepted, and the error prints both forms
    /// (`[0.06, 1.5] m = [0.02, 0.5] L (…)` with `reference_name = "L"`).
    pub fn check_relative(
        &self,
        field: &str,
        value: f64,
        reference: f64,
        reference_name: &str,
    ) -> Result<f64, InvalidInput> {
        self.check_scaled(field, value, reference, reference_name)
    }

    fn check_scaled(
        &self,
        field: &str,
        value: f64,
        reference: f64,
        reference_name: &str,
    ) -> Result<f64, InvalidInput> {
        let (lo, hi) = (self.lo * reference, self.hi * reference);
        if value.is_finite() && value >= lo && value <= hi {
            return Ok(value);
        }
        Err(InvalidInput::new(
            field,
            value,
            self.describe(reference, reference_name),
        ))
    }

    /// The range as the error messages print it.
    pub fn describe(&self, reference: f64, reference_name: &str) -> String {
        let unit = |u: &str| {
            if u.is_empty() {
                String::new()
            } else {
                format!(" {u}")
            }
        };
        let range = if reference_name.is_empty() {
            format!("[{}, {}]{}", self.lo, self.hi, unit(self.unit))
        } else {
            format!(
                "[{}, {}]{} = [{}, {}] {reference_name}",
                fmt_g(self.lo * reference),
                fmt_g(self.hi * reference),
                unit(self.unit),
                self.lo,
                self.hi
            )
        };
        format!("a number in {range} ({})", self.meaning)
    }
}

/// A short decimal form of a derived bound (4 significant digits).
fn fmt_g(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Waterline length of a hull \[m\].
pub const HULL_LENGTH_M: Limit = Limit {
    lo: 0.5,
    hi: 300.0,
    unit: "m",
    meaning: "waterline length: 0.5 m tank model to 300 m ship",
};

/// Demihull waterline beam \[m\].
pub const BEAM_M: Limit = Limit {
    lo: 0.01,
    hi: 60.0,
    unit: "m",
    meaning: "demihull waterline beam",
};

/// Demihull waterline beam over the waterline length.
pub const BEAM_OVER_LENGTH: Limit = Limit {
    lo: 0.02,
    hi: 0.5,
    unit: "m",
    meaning: "slender demihull for strip theory: beam 0.02-0.5 of the waterline length",
};

/// Draught \[m\].
pub const DRAUGHT_M: Limit = Limit {
    lo: 0.005,
    hi: 20.0,
    unit: "m",
    meaning: "draught",
};

/// Draught over the waterline length.
pub const DRAUGHT_OVER_LENGTH: Limit = Limit {
    lo: 0.005,
    hi: 0.2,
    unit: "m",
    meaning: "slender hull: draught 0.005-0.2 of the waterline length",
};

/// Largest demihull centre spacing, over the waterline length (the smallest is the demihull
/// beam: the hulls must not overlap).
pub const MAX_SPACING_OVER_LENGTH: f64 = 1.0;

/// Coordinates of hull offsets (|x|, y, |z|) \[m\].
pub const OFFSET_COORDINATE_M: Limit = Limit {
    lo: -600.0,
    hi: 600.0,
    unit: "m",
    meaning: "hull offsets within 600 m of the origin",
};

/// Mass over the displaced mass of the hull at its design draught.
pub const MASS_OVER_DISPLACEMENT: Limit = Limit {
    lo: 0.5,
    hi: 2.0,
    unit: "kg",
    meaning: "0.5-2 times the displaced mass at the design draught: the hull floats near it",
};

/// Pitch radius of gyration over the waterline length.
pub const KYY_OVER_LENGTH: Limit = Limit {
    lo: 0.1,
    hi: 0.5,
    unit: "m",
    meaning: "pitch radius of gyration 0.1-0.5 of the waterline length (0.25 typical)",
};

/// Water density \[kg/m³\].
pub const WATER_DENSITY_KG_M3: Limit = Limit {
    lo: 950.0,
    hi: 1100.0,
    unit: "kg/m3",
    meaning: "fresh to dense sea water",
};

/// Gravity \[m/s²\].
pub const GRAVITY_M_S2: Limit = Limit {
    lo: 9.7,
    hi: 9.9,
    unit: "m/s2",
    meaning: "gravity at the Earth's surface",
};

/// Forward speed \[m/s\].
pub const SPEED_MPS: Limit = Limit {
    lo: 0.0,
    hi: 40.0,
    unit: "m/s",
    meaning: "0 to 40 m/s = 78 kn, the fastest passenger craft",
};

/// Forward speed \[kn\].
pub const SPEED_KN: Limit = Limit {
    lo: 0.0,
    hi: 77.75,
    unit: "kn",
    meaning: "0 to 40 m/s = 78 kn, the fastest passenger craft",
};

/// Froude number on the waterline length.
pub const FROUDE: Limit = Limit {
    lo: 0.0,
    hi: 3.0,
    unit: "",
    meaning: "Froude number on the waterline length",
};

/// Circular wave frequency \[rad/s\].
pub const WAVE_FREQUENCY_RAD_S: Limit = Limit {
    lo: 0.05,
    hi: 60.0,
    unit: "rad/s",
    meaning: "wave frequencies from ocean swell (25 km waves) to a tank model's 2 cm waves",
};

/// Wave length \[m\] (the frequency range above in deep water).
pub const WAVELENGTH_M: Limit = Limit {
    lo: 0.017,
    hi: 24_000.0,
    unit: "m",
    meaning: "deep-water waves of 0.05-60 rad/s",
};

/// Wave length over the ship length (regular waves).
pub const WAVELENGTH_OVER_LENGTH: Limit = Limit {
    lo: 0.05,
    hi: 50.0,
    unit: "",
    meaning: "wave length over ship length",
};

/// Wave period \[s\] (regular waves, spectrum periods).
pub const WAVE_PERIOD_S: Limit = Limit {
    lo: 0.2,
    hi: 30.0,
    unit: "s",
    meaning: "wave periods from model-scale seas to swell",
};

/// Significant wave height \[m\].
pub const HS_M: Limit = Limit {
    lo: 0.001,
    hi: 30.0,
    unit: "m",
    meaning: "significant wave height from tank seas to extreme ocean seas",
};

/// Regular wave amplitude \[m\].
pub const WAVE_AMPLITUDE_M: Limit = Limit {
    lo: 1e-4,
    hi: 15.0,
    unit: "m",
    meaning: "regular wave amplitude",
};

/// Simulated duration \[s\].
pub const DURATION_S: Limit = Limit {
    lo: 0.01,
    hi: 86_400.0,
    unit: "s",
    meaning: "simulated time up to one day",
};

/// Fixed time step \[s\].
pub const TIME_STEP_S: Limit = Limit {
    lo: 1e-4,
    hi: 1.0,
    unit: "s",
    meaning: "fixed time step",
};

/// Largest number of fixed steps of one run (duration / dt).
pub const MAX_STEPS: f64 = 1e8;

/// Planform area of one foil or tab \[m²\].
pub const FOIL_AREA_M2: Limit = Limit {
    lo: 1e-4,
    hi: 50.0,
    unit: "m2",
    meaning: "area of one foil or tab: a tank model's 1 cm2 to a 300 m ship's foils",
};

/// Foil or tab aspect ratio.
pub const ASPECT_RATIO: Limit = Limit {
    lo: 0.2,
    hi: 20.0,
    unit: "",
    meaning: "aspect ratio of a foil or tab",
};

/// Foil or tab span \[m\].
pub const SPAN_M: Limit = Limit {
    lo: 0.005,
    hi: 40.0,
    unit: "m",
    meaning: "span of a foil or tab",
};

/// Actuator rate limit \[deg/s\].
pub const RATE_LIMIT_DEG_S: Limit = Limit {
    lo: 0.01,
    hi: 1000.0,
    unit: "deg/s",
    meaning: "actuator rate limit",
};

/// Actuator time constant \[s\] (0 = no lag).
pub const TIME_CONSTANT_S: Limit = Limit {
    lo: 0.0,
    hi: 10.0,
    unit: "s",
    meaning: "actuator lag time constant (0 = none)",
};

/// Controller sample rate \[Hz\].
pub const SAMPLE_RATE_HZ: Limit = Limit {
    lo: 0.1,
    hi: 10_000.0,
    unit: "Hz",
    meaning: "controller sample rate",
};

/// Positions along or across the ship relative to the hull (foils, tabs, reference points)
/// \[m\].
pub const POSITION_M: Limit = Limit {
    lo: -600.0,
    hi: 600.0,
    unit: "m",
    meaning: "position within 600 m of the LCG",
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_names_range_unit_and_meaning() {
        let e = HULL_LENGTH_M.check("length_m", 3e9).unwrap_err();
        assert_eq!(
            e.to_string(),
            "`length_m` = 3000000000: expected a number in [0.5, 300] m (waterline length: \
             0.5 m tank model to 300 m ship)"
        );
        assert!(HULL_LENGTH_M
            .check("length_m", 3.9)
            .is_ok_and(|l| l.to_bits() == 3.9f64.to_bits()));
        assert!(HULL_LENGTH_M.check("length_m", f64::NAN).is_err());
        let e = BEAM_OVER_LENGTH
            .check_relative("beam_m", 2.0, 3.0, "L")
            .unwrap_err();
        assert!(
            e.to_string().contains("[0.06, 1.5] m = [0.02, 0.5] L"),
            "{e}"
        );
    }
}
