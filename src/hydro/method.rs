//! Which provider builds the database: strip theory (Frank sections + STF) or 2.5-D
//! high-speed theory ([`crate::hydro::highspeed`]), and the `"auto"` criterion between them.
//!
//! **Auto criterion.** 2.5-D when all of
//! 1. head seas, |β − π| ≤ [`HEAD_SEAS_TOLERANCE_DEG`] (1°): the only heading the 2.5-D
//!    solver supports (it is then run at β = π exactly);
//! 2. length Froude number Fn = U/√(gL) ≥ [`AUTO_MIN_FROUDE`] (0.4): the method's established
//!    range (highspeed.md §4); below it the waves run ahead of the bow over much of the
//!    encounter band (τ = Uω_e/g small) and the march, which neglects upstream influence,
//!    loses its basis;
//! 3. the hull can start the march: the bow section area is at most
//!    [`MAX_BOW_AREA_RATIO`] of the largest section's (the solver's own check);
//!
//! strip theory otherwise. The reason names the failed condition with its numbers.
//! A forced `"2.5d"` is refused for a heading other than head seas, a hull whose march cannot
//! start, and Fn < [`FORCED_MIN_FROUDE`] (0.2), where the march's neglect of upstream
//! influence is wrong over the whole encounter band and its cost grows like 1/Fn.

use super::highspeed::{bow_area_ratio, MAX_BOW_AREA_RATIO};
use crate::hull::Hull;
use std::f64::consts::PI;

/// Largest |β − π| \[deg\] counted as head seas by the criterion.
pub const HEAD_SEAS_TOLERANCE_DEG: f64 = 1.0;

/// Lowest Froude number at which `"auto"` picks 2.5-D.
pub const AUTO_MIN_FROUDE: f64 = 0.4;

/// Lowest Froude number a forced `"2.5d"` accepts.
pub const FORCED_MIN_FROUDE: f64 = 0.2;

/// Rounding allowed at the Froude thresholds (a scenario giving `"froude": 0.4` meets the
/// 0.4 of the criterion after the round trip through the speed).
pub const FROUDE_ROUNDING: f64 = 1e-9;

/// A resolved hydrodynamic provider.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HydroMethod {
    /// Strip theory: Frank close-fit sections, STF speed terms.
    Strip,
    /// 2.5-D (high-speed strip) theory, head seas.
    HighSpeed,
}

impl HydroMethod {
    /// The name used in scenario files, databases and the CLI: `"strip"`, `"2.5d"`.
    pub fn name(self) -> &'static str {
        match self {
            HydroMethod::Strip => "strip",
            HydroMethod::HighSpeed => "2.5d",
        }
    }
}

impl std::fmt::Display for HydroMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The numbers the criterion looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodCriterion {
    /// |β − π| \[deg\].
    pub heading_offset_deg: f64,
    /// Fn = U/√(gL).
    pub froude: f64,
    /// Bow section area over the largest section area.
    pub bow_area_ratio: f64,
}

impl MethodCriterion {
    /// Evaluate the criterion's numbers for `hull` at `speed_mps`, heading `heading_rad`.
    pub fn new(hull: &Hull, speed_mps: f64, heading_rad: f64, g_m_s2: f64) -> Self {
        let d = (heading_rad - PI).rem_euclid(2.0 * PI);
        MethodCriterion {
            heading_offset_deg: d.min(2.0 * PI - d).to_degrees(),
            froude: speed_mps / (g_m_s2 * hull.length_m()).sqrt(),
            bow_area_ratio: bow_area_ratio(hull),
        }
    }

    /// True when the heading counts as head seas.
    pub fn head_seas(&self) -> bool {
        self.heading_offset_deg <= HEAD_SEAS_TOLERANCE_DEG
    }

    /// True when the march can start at the bow.
    pub fn bow_ok(&self) -> bool {
        self.bow_area_ratio <= MAX_BOW_AREA_RATIO
    }

    /// The `"auto"` choice and its reason (the failed condition with its numbers, or the
    /// numbers that passed).
    pub fn auto(&self) -> (HydroMethod, String) {
        if !self.head_seas() {
            return (
                HydroMethod::Strip,
                format!(
                    "auto: heading {:.1} deg off head seas, 2.5-D needs at most {HEAD_SEAS_TOLERANCE_DEG} deg",
                    self.heading_offset_deg
                ),
            );
        }
        if self.froude < AUTO_MIN_FROUDE - FROUDE_ROUNDING {
            return (
                HydroMethod::Strip,
                format!(
                    "auto: Fn {:.3} < {AUTO_MIN_FROUDE}, below the 2.5-D range",
                    self.froude
                ),
            );
        }
        if !self.bow_ok() {
            return (
                HydroMethod::Strip,
                format!(
                    "auto: bow section {:.1} % of the largest, the 2.5-D march starts from at most {:.0} %",
                    100.0 * self.bow_area_ratio,
                    100.0 * MAX_BOW_AREA_RATIO
                ),
            );
        }
        (
            HydroMethod::HighSpeed,
            format!(
                "auto: head seas, Fn {:.3} >= {AUTO_MIN_FROUDE}, bow section {:.1} % of the largest <= {:.0} %",
                self.froude,
                100.0 * self.bow_area_ratio,
                100.0 * MAX_BOW_AREA_RATIO
            ),
        )
    }
}
