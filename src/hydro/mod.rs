//! # Frequency-domain hydrodynamic database and RAOs
//!
//! The [`HydroDatabase`] is the hand-over between the strip solver and everything downstream:
//! heave-pitch added mass A(ω_e), damping B(ω_e), restoring C and complex wave excitation
//! F3(ω), F5(ω) for one vessel at one speed and heading, with the conventions written into the
//! file. It also keeps the **zero-speed strip integrals** on a frequency grid, from which the
//! Salvesen-Tuck-Faltinsen (STF) coefficients at any speed follow algebraically (STF 1970,
//! Table 1); the time-domain plant fits only those zero-speed kernels and applies the speed
//! terms as exact maps (see `model/`). A provider whose coefficients exist only at the run's
//! speed (2.5-D high-speed theory) writes **at-speed** radiation data instead
//! ([`SpeedRadiation`] in `radiation_at_speed`, with optional ω_e → ∞ limits), which the plant
//! fits directly at that speed.
//!
//! - [`stf`]: STF coefficients (table and operator form) and excitation;
//! - [`section`]: the section-solver interface and the Froude-Krylov section force;
//! - [`database`] (Frank sections) / [`build_database`] (any [`SectionModel`]): [`HydroInput`] →
//!   database; [`raos`]: database → heave/pitch RAOs;
//! - [`interaction`]: whether the 2-D twin-hull interaction is realised at forward speed
//!   (the scenario's `"interaction": "auto"`);
//! - [`highspeed`]: the second provider, 2.5-D (high-speed strip) theory: cross-plane
//!   free-surface problems marched from bow to stern, both demihulls in one problem; the same
//!   [`HydroDatabase`] at one speed, head seas.
//!
//! $$ \sum_k \left[-\omega_e^2 (M_{jk} + A_{jk}) + i\omega_e B_{jk} + C_{jk}\right]\eta_k = F_j $$
//!
//! ## References
//!
//! 1. N. Salvesen, E. O. Tuck, O. Faltinsen, "Ship motions and sea loads", *Trans. SNAME* 78
//!    (1970) 250-287.

mod build;
mod database;
mod frank;
pub mod highspeed;
mod input;
pub mod interaction;
pub mod rao;
pub mod section;
pub mod stf;

pub use build::{build_database, build_database_at, radiation_grid, HydroError, TAIL_DECAY};
pub use database::{
    HydroDatabase, SpeedRadiation, StripIntegrals, WarningKind, WarningSummary, CONVENTIONS,
    DATABASE_FORMAT_VERSION,
};
pub use frank::FrankSections;
pub use input::{HydroInput, HydroSettings};
pub use interaction::{interaction_criterion, InteractionCriterion, MIN_GAP_ROUND_TRIPS};
pub use rao::{
    default_rao_omegas, motion, omega_from_encounter, omega_from_wavelength_ratio, raos, RaoPoint,
    DEFAULT_RAO_LAMBDA_OVER_L, DEFAULT_RAO_POINTS,
};

/// The database of `input` at its own wave frequencies, with the production section solver
/// (Frank close-fit sections with the Ohmatsu lid, [`FrankSections`]).
pub fn database(input: &HydroInput) -> Result<HydroDatabase, HydroError> {
    build_database(input, &FrankSections::default())
}
pub use section::{SectionModel, SectionResult, SectionWave, SyntheticSections};
