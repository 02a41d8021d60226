//! # State-space heave-pitch plant
//!
//! Turns a [`HydroDatabase`](crate::hydro::HydroDatabase) into a continuous-time LTI plant
//! ẋ = A x + B u, y = C x + D u with named states, inputs (external heave force \[N\] and pitch
//! moment \[N·m\], bow-down positive; the loop adds wave excitation and actuator forces there) and
//! outputs (heave, pitch, their velocities and accelerations, radiation force and moment,
//! vertical velocity and acceleration at given points: see the `OUT_*` constants). The first
//! four states of every plant are [η3, η5, η̇3, η̇5].
//!
//! - [`constant_coefficient`]: A(ω_e), B(ω_e) frozen at one encounter frequency (Zhu & Ma 2020
//!   Eq. 10), STF speed terms as the database has them; 4 states.
//! - [`fluid_memory`]: the Cummins form (M + A∞) η̈ + ∫ K(t − τ) η̇(τ) dτ + C η = F, with only
//!   the **zero-speed** kernels fitted (module `fit`: frequency-domain
//!   least squares, iterated Sanathanan-Koerner weighting, order selection until R² ≥ 0.99 for
//!   both A and B, stable poles, D = 0, passivity checked) and the forward-speed STF terms
//!   applied as exact algebraic maps derived from the relative-motion operator (see
//!   [`fluid_memory`] for the derivation). Its [`FitReport`] is serialisable; a failing fit is
//!   refused with a typed [`ModelError`].
//!   A database that holds **at-speed** coefficients instead (`radiation_at_speed`, from a
//!   provider whose A(ω_e), B(ω_e) exist only at the run's speed, such as 2.5-D theory) and no
//!   zero-speed `radiation` goes to [`fluid_memory_at_speed`] (module [`fit_speed`]): the
//!   decomposition Y(s) = s A∞ + B∞ + G/s + K(s) with the ω⁻² added-mass terms (an added
//!   restoring G) and the constant high-frequency damping B∞ separated analytically and only
//!   the passive, strictly proper memory kernel K fitted.
//! - [`fluid_memory_targeted`]: the scenario plants' builder, which aims for R² ≥
//!   [`PLANT_R2_TARGET`] (0.999) and falls back to the 0.99 floor when no fit reaches it;
//!   [`diagnose_instability`]:
//!   the unstable eigenvalues of a plant and their likely causes (static divergence from the
//!   U²A⁰ terms, lightly damped radiation modes pushed over by the non-passive speed maps,
//!   rigid-body modes), which the scenario pipeline reports as [`ModelError::Unstable`]
//!   when it refuses an unstable fluid-memory plant.
//! - [`stable_speed_range`] (module [`speed_range`]): the speeds at which a hull's plant is
//!   stable, with the boundaries bisected and the causes of instability.
//! - [`Plant::frequency_response`], [`Plant::wave_response`] (RAOs), [`database_rao`] (the
//!   database's own 2×2 impedance), [`Plant::export`] (continuous and ZOH-discrete matrices for
//!   python-control / MATLAB).
//! - [`expm`](expm::expm) and [`zoh`](expm::zoh): the matrix exponential used by the
//!   simulator's exact discretisation.
//! - [`synthetic`]: an analytic hull whose database is known in closed form (tests, examples).
//!
//! Conventions: as in the crate root — pitch bow-down positive, e^{+iω_e t}, coefficients at
//! |ω_e|, signed ω_e for the phase.
//!
//! ## References
//!
//! 1. W. E. Cummins, "The impulse response function and ship motions", *Schiffstechnik* 9
//!    (1962) 101-109.
//! 2. N. Salvesen, E. O. Tuck, O. Faltinsen, "Ship motions and sea loads", *Trans. SNAME* 78
//!    (1970) 250-287.
//! 3. T. Perez, T. I. Fossen, "A Matlab toolbox for parametric identification of
//!    radiation-force models of ships and offshore structures", *MIC* 30 (2009) 1-15,
//!    doi:10.4173/mic.2009.1.1.
//! 4. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *J. Hydrodynamics* 32 (2020).

mod diagnose;
pub mod expm;
pub mod fit;
pub mod fit_speed;
mod plant;
pub mod speed_range;
pub mod stf;
pub mod synthetic;

pub use diagnose::{diagnose_instability, UnstableMode};
pub use fit::{FitError, FitOptions, KernelFitReport, RadiationKernel};
pub use fit_speed::{fit_at_speed, fluid_memory_at_speed, SpeedFitReport, SpeedKernels};
pub use plant::{
    constant_coefficient, database_rao, fit_kernels, fluid_memory, fluid_memory_targeted,
    FitReport, FittedKernels, FrozenFrequency, MeasurePoint, ModelError, Plant, PlantExport,
    PlantKind, StateSpaceMatrices, INPUT_HEAVE_FORCE, INPUT_PITCH_MOMENT, OUT_HEAVE, OUT_HEAVE_ACC,
    OUT_HEAVE_VEL, OUT_PITCH, OUT_PITCH_ACC, OUT_PITCH_RATE, OUT_POINTS, OUT_RAD_FORCE,
    OUT_RAD_MOMENT, PLANT_R2_TARGET, STATE_HEAVE, STATE_HEAVE_VEL, STATE_PITCH, STATE_PITCH_RATE,
};
pub use speed_range::{
    plant_stability, stable_speed_range, SpeedStability, SpeedStabilityReport, StabilityBoundary,
};
