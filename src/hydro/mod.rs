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
//! - [`method`]: which provider [`database`] runs ([`HydroInput::method`]), and the
//!   scenario's `"auto"` choice between them.
//!
//! ## Choosing the provider (`hydro.method`)
//!
//! [`database`] builds with the resolved [`HydroMethod`] of its input and records it in the
//! database (`method`, and `method_reason` for `"auto"`). The **`"auto"` criterion**
//! ([`MethodCriterion::auto`]): 2.5-D when all of
//! - head seas, |β − π| ≤ 1° ([`HEAD_SEAS_TOLERANCE_DEG`]; the only heading the 2.5-D solver
//!   supports, run at β = π exactly);
//! - Fn = U/√(gL) ≥ 0.4 ([`AUTO_MIN_FROUDE`]): the method's established range; below it the
//!   waves run ahead of the bow over much of the encounter band;
//! - the hull can start the march: bow section area ≤ [`highspeed::MAX_BOW_AREA_RATIO`] of
//!   the largest (the solver's own check);
//!
//! strip theory otherwise; the reason names the failed condition with its numbers. The 2.5-D
//! database carries at-speed radiation data (`radiation_at_speed`, the encounter
//! frequencies plus `radiation_frequencies` tail points from 0.1 min ω_e to 4 max ω_e), so
//! the fluid-memory plant fits it directly at the run's speed.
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
pub mod method;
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
pub use method::{
    HydroMethod, MethodCriterion, AUTO_MIN_FROUDE, FORCED_MIN_FROUDE, HEAD_SEAS_TOLERANCE_DEG,
};
pub use rao::{
    default_rao_omegas, motion, omega_from_encounter, omega_from_wavelength_ratio, raos, RaoPoint,
    DEFAULT_RAO_LAMBDA_OVER_L, DEFAULT_RAO_POINTS,
};

/// The database of `input` at its own wave frequencies, with the provider of
/// `input.method`: strip theory with the production section solver (Frank close-fit
/// sections with the Ohmatsu lid, [`FrankSections`]) or 2.5-D theory
/// ([`highspeed::HighSpeedSolver`], with `input.highspeed`).
pub fn database(input: &HydroInput) -> Result<HydroDatabase, HydroError> {
    database_at(input, &input.settings.omegas_rad_s)
}

/// [`database`] at the wave frequencies `omegas_rad_s` (> 0, kept in the given order).
pub fn database_at(input: &HydroInput, omegas_rad_s: &[f64]) -> Result<HydroDatabase, HydroError> {
    match input.method {
        HydroMethod::Strip => build_database_at(input, &FrankSections::default(), omegas_rad_s),
        HydroMethod::HighSpeed => {
            if let Some(&w) = omegas_rad_s.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
                return Err(HydroError::BadFrequency(w));
            }
            let hs = highspeed::HighSpeedInput {
                hull: &input.hull,
                lcg_m: input.lcg_m,
                speed_mps: input.speed_mps,
                // within the criterion's tolerance of head seas: run at head seas exactly
                heading_rad: if MethodCriterion::new(
                    &input.hull,
                    input.speed_mps,
                    input.heading_rad,
                    input.g_m_s2,
                )
                .head_seas()
                {
                    std::f64::consts::PI
                } else {
                    input.heading_rad
                },
                rho_kg_m3: input.rho_kg_m3,
                g_m_s2: input.g_m_s2,
            };
            let solver = highspeed::HighSpeedSolver::new(&hs, &input.highspeed)?;
            let mut db = solver.database_for_fit(
                &input.hull.name,
                input.mass_kg,
                input.mass_kg * input.kyy_m * input.kyy_m,
                omegas_rad_s,
                input.settings.radiation_frequencies,
            )?;
            db.method_reason = input.method_reason.clone();
            Ok(db)
        }
    }
}
pub use section::{SectionModel, SectionResult, SectionWave, SyntheticSections};
