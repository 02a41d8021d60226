//! # Ride-control design problem
//!
//! Design-side analyses of the foil and tab layout, ahead of any time-domain simulation:
//!
//! - [`stability`]: the closed-loop heave-pitch stability of the vessel with a T-foil at the
//!   bow and trim tabs at the transom, passive or with linear feedback, by the Routh-Hurwitz
//!   conditions of the characteristic quartic, with the natural periods and damping ratios of
//!   the heave and pitch modes (Zhu & Ma 2020, Eq. 8-14), and sweeps over the T-foil position
//!   and area (their Fig. 9 and 10);
//! - [`stability_plot`]: the SVG figure of such a sweep;
//! - [`problem`]: the design problem for NSGA-II (objectives, normalised constraints, the
//!   frequency-domain evaluator); [`tune`](mod@tune): Nelder-Mead tuning of the gains of a fixed design;
//!   [`config`]: the scenario's `design` section; [`time_domain`]: the evaluator that
//!   simulates each design with the closed loop of `ridecontrol run`; [`setup`]: a design
//!   study from a scenario file (database, problem, the scenario of one design);
//! - [`profile`]: operational-profile (robust) design over several conditions;
//! - [`drag`]: the appendage drag of a design's foils and tabs (the `appendage_drag`
//!   objective, the price of size);
//! - [`synthetic`]: a plausible synthetic model-scale wave-piercing catamaran database for
//!   tests and examples (not a strip-theory result).
//!
//! ## References
//!
//! 1. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *Journal of Hydrodynamics* 32 (2020).

pub mod config;
pub mod drag;
pub mod problem;
pub mod profile;
pub mod report;
pub mod setup;
pub mod stability;
pub mod stability_plot;
pub mod synthetic;
pub mod time_domain;
pub mod tune;

pub use config::{Condition, DesignSection, GainBoundsRule};
pub use drag::DragModel;
pub use problem::{
    surfaces, Aggregate, ConditionEvaluation, ConditionResponse, ControllerGains, Design,
    DesignBounds, DesignError, FrequencyDomainEvaluator, Limits, MotionEvaluator, Objective,
    Response, RideControlProblem, SeaSpec, GAIN_NAMES,
};
pub use profile::{ProfileCondition, ProfileEvaluator};
pub use time_domain::{
    design_sections, AnyEvaluator, DesignRun, EvaluatorChoice, TimeDomainEvaluator,
};
pub use tune::{tune, TuneResult};

pub use stability::{
    analyse, motion_induced_angle_rad, sweep, system_matrices, FeedbackGains, FreezeFrequency,
    LiftingSurface, ModeKind, ModeSummary, Quartic, RouthHurwitzCondition, StabilityError,
    StabilityReport, SurfaceKind, SurfaceSpec, SweepGrid, SweepPoint, SweepRequest, SweepResult,
    SystemMatrices,
};
