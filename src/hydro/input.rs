//! What a hydrodynamic provider needs from a scenario: the hull, the mass properties, the
//! speed, the heading, the water, the resolution and the provider itself (the resolved
//! method). [`HydroInput`] is the hydro stage's own
//! input type, so the providers depend on nothing above them; `scenario/` maps a validated
//! file to it ([`crate::scenario::Scenario::hydro_input`]).

use super::highspeed::HighSpeedSettings;
use super::{HydroMethod, InteractionCriterion};
use crate::hull::Hull;

/// Validated strip-theory resolution and frequency settings.
#[derive(Debug, Clone, PartialEq)]
pub struct HydroSettings {
    /// Stations from transom to bow.
    pub stations: usize,
    /// Panels per side of each demihull section.
    pub panels_per_side: usize,
    /// Wave frequencies ω [rad/s], increasing.
    pub omegas_rad_s: Vec<f64>,
    /// Number of extra zero-speed radiation frequencies (tails of the grid); 0: no zero-speed
    /// grid at all (a database for the frequency domain only).
    pub radiation_frequencies: usize,
    /// Hull interaction in the twin sections (resolved: `"auto"` already decided).
    pub interaction: bool,
    /// The criterion's numbers when `"auto"` decided it (twin hull only).
    pub interaction_criterion: Option<InteractionCriterion>,
}

/// One vessel at one speed and heading, as the hydrodynamic providers see it (SI, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct HydroInput {
    /// Hull geometry (hull frame: x forward from the aft end of the waterline, z up).
    pub hull: Hull,
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// LCG forward of the aft end of the waterline \[m\]: the origin of the coefficients.
    pub lcg_m: f64,
    /// Pitch radius of gyration about the LCG \[m\].
    pub kyy_m: f64,
    /// Forward speed U \[m/s\].
    pub speed_mps: f64,
    /// Wave heading β \[rad\] (π = head seas).
    pub heading_rad: f64,
    /// Water density \[kg/m³\].
    pub rho_kg_m3: f64,
    /// Acceleration of gravity \[m/s²\].
    pub g_m_s2: f64,
    /// Resolution and frequencies (strip theory; the wave frequencies and the count of extra
    /// radiation frequencies serve both providers).
    pub settings: HydroSettings,
    /// The provider that builds the database (resolved: `"auto"` already decided).
    pub method: HydroMethod,
    /// Why, when `"auto"` decided it (the criterion's numbers); `None` for a method given
    /// explicitly.
    pub method_reason: Option<String>,
    /// Resolution of the 2.5-D provider (used when `method` is [`HydroMethod::HighSpeed`]).
    pub highspeed: HighSpeedSettings,
}
