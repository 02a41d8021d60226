//! The time-domain sections of a scenario (`sea`, `actuators`, `controller`, `simulation`),
//! their validation into typed values ([`RunSettings`]), and the assembly of a run
//! ([`prepare_run`]): database → plant (with the fixed surfaces' linear terms) → wave
//! components (plus the foils' orbital lift) → actuators → controller → [`ClosedLoop`].
//!
//! ```json
//! "sea": { "type": "pierson_moskowitz", "hs_m": 0.113, "heading_deg": 180 },
//! "actuators": { "tfoil": { "lt_m": 1.0, "area_m2": 0.02, "aspect_ratio": 3 },
//!                "trimtab": { "x_m": -1.9, "area_m2": 0.02, "aspect_ratio": 4 } },
//! "controller": { "type": "pid", "sample_rate_hz": 50, "loops": [ ... ] },
//! "simulation": { "duration_s": 600, "dt_s": 0.01, "seed": 1, "plant": "fluid_memory",
//!                 "method": "exact", "ramp_s": 10 }
//! ```
//!
//! Every section is optional in the file (older scenarios stay valid); `run` needs `sea` and
//! `simulation`. Errors are [`InvalidInput`]s with the dotted path (`controller.loops[0].
//! actuators[0]`, `sea.hs_m`, `simulation.dt_s`).

use super::Scenario;
use crate::actuators::ActuatorSet;
use crate::control::{Controller, ControllerConfig};
use crate::error::{in_range, InvalidInput};
use crate::hydro::HydroDatabase;
use crate::limits::{DURATION_S, MAX_STEPS, TIME_STEP_S};
use crate::model::{
    constant_coefficient, diagnose_instability, fluid_memory_targeted, FitOptions, FitReport,
    FrozenFrequency, MeasurePoint, ModelError, Plant, PLANT_R2_TARGET,
};
use crate::sim::{
    add_orbital_forcing, plant_with_lift_terms, wave_components, ClosedLoop, ExcitationCoverage,
    Method, SimConfig, StepError, WaveComponent, WavePoints,
};
use crate::waves::{Sea, WaveField};
use serde::{Deserialize, Serialize};

/// Which plant model a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantChoice {
    /// Cummins form with fitted zero-speed kernels (default).
    #[default]
    FluidMemory,
    /// A, B frozen at the encounter-spectrum peak (Zhu & Ma Eq. 10).
    ConstantCoefficient,
}

fn default_seed() -> u64 {
    1
}

/// `simulation` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Simulated duration \[s\].
    pub duration_s: f64,
    /// Fixed step \[s\].
    pub dt_s: f64,
    /// Seed of the wave phases (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// `fluid_memory` (default) or `constant_coefficient`.
    #[serde(default)]
    pub plant: PlantChoice,
    /// `exact` (default) or `rk4`.
    #[serde(default = "default_method")]
    pub method: Method,
    /// Excitation ramp \[s\] (default 0); the metrics exclude it.
    #[serde(default)]
    pub ramp_s: f64,
    /// Bow reference point, forward of the LCG \[m\] (default: the forward end of the
    /// waterline).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bow_x_m: Option<f64>,
    /// Stern reference point \[m\] (default: the aft end of the waterline, negative).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stern_x_m: Option<f64>,
    /// Log every N-th step (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log_every: Option<u64>,
}

fn default_method() -> Method {
    Method::Exact
}

/// Check a simulated duration `duration_s` for the step `dt_s` (already checked): within
/// [`DURATION_S`], at least one step, and at most [`MAX_STEPS`] steps. `field` names it in
/// the error (`simulation.duration_s`, `--duration-s`).
pub fn check_duration(field: &str, duration_s: f64, dt_s: f64) -> Result<f64, InvalidInput> {
    let d = DURATION_S.check(field, duration_s)?;
    if d < dt_s {
        return Err(InvalidInput::new(
            field,
            d,
            format!(">= the time step dt_s = {dt_s} s"),
        ));
    }
    if d / dt_s > MAX_STEPS {
        return Err(InvalidInput::new(
            field,
            d,
            format!(
                "at most {MAX_STEPS:e} steps of dt_s = {dt_s} s, i.e. <= {:.6e} s (a longer record: \
                 a larger step, or several runs with different seeds)",
                MAX_STEPS * dt_s
            ),
        ));
    }
    Ok(d)
}

/// The validated time-domain settings of a scenario.
pub struct RunSettings {
    /// The sea (heading equal to the scenario's).
    pub sea: Sea,
    /// The actuators (empty: naked hull).
    pub actuators: ActuatorSet,
    /// The controller configuration (validated against the actuators).
    pub controller: ControllerConfig,
    /// Duration \[s\].
    pub duration_s: f64,
    /// Step \[s\].
    pub dt_s: f64,
    /// Seed.
    pub seed: u64,
    /// Plant model.
    pub plant: PlantChoice,
    /// Integration method.
    pub method: Method,
    /// Ramp \[s\].
    pub ramp_s: f64,
    /// Bow reference x from the LCG \[m\].
    pub bow_x_m: f64,
    /// Stern reference x from the LCG \[m\].
    pub stern_x_m: f64,
    /// Log every N-th step.
    pub log_every: u64,
}

impl RunSettings {
    /// Validate the time-domain sections of `file` for the validated `scenario`.
    pub fn new(file: &super::ScenarioFile, scenario: &Scenario) -> Result<Self, InvalidInput> {
        let sea_cfg = file
            .sea
            .as_ref()
            .ok_or_else(|| InvalidInput::new("sea", "missing", "a sea-state object"))?;
        let sim = file.simulation.as_ref().ok_or_else(|| {
            InvalidInput::new(
                "simulation",
                "missing",
                "an object with duration_s and dt_s",
            )
        })?;
        let l = scenario.vessel.hull.length_m();
        let sea = Sea::from_config(sea_cfg, Some(l), scenario.water.g_m_s2)
            .map_err(|e| e.within("sea"))?;
        if (sea.heading_rad - scenario.heading_rad).abs() > 1e-9 {
            return Err(InvalidInput::new(
                "sea.heading_deg",
                sea.heading_rad.to_degrees(),
                format!(
                    "the scenario's heading_deg ({}): the database is computed there",
                    scenario.heading_rad.to_degrees()
                ),
            ));
        }
        let actuators = match &file.actuators {
            Some(a) => ActuatorSet::from_config(a).map_err(|e| e.within("actuators"))?,
            None => ActuatorSet::empty(),
        };
        let controller = file
            .controller
            .clone()
            .unwrap_or(ControllerConfig::Passive {});
        controller
            .build(&actuators.infos())
            .map_err(|e| e.within("controller"))?;
        let dt_s = TIME_STEP_S.check("simulation.dt_s", sim.dt_s)?;
        let duration_s = check_duration("simulation.duration_s", sim.duration_s, dt_s)?;
        let ramp_s = in_range("simulation.ramp_s", sim.ramp_s, 0.0, duration_s)?;
        let lcg = scenario.vessel.lcg_m;
        let bow_x_m = match sim.bow_x_m {
            Some(x) => in_range("simulation.bow_x_m", x, -lcg, l - lcg)?,
            None => l - lcg,
        };
        let stern_x_m = match sim.stern_x_m {
            Some(x) => in_range("simulation.stern_x_m", x, -lcg, l - lcg)?,
            None => -lcg,
        };
        let log_every = sim.log_every.unwrap_or(1);
        if log_every == 0 {
            return Err(InvalidInput::new(
                "simulation.log_every",
                0,
                "an integer >= 1",
            ));
        }
        Ok(Self {
            sea,
            actuators,
            controller,
            duration_s,
            dt_s,
            seed: sim.seed,
            plant: sim.plant,
            method: sim.method,
            ramp_s,
            bow_x_m,
            stern_x_m,
            log_every,
        })
    }
}

/// Errors while assembling a run from valid input.
#[derive(Debug, thiserror::Error)]
pub enum PrepareError {
    /// Invalid input found only now (e.g. the step versus a servo or the plant).
    #[error(transparent)]
    Input(#[from] InvalidInput),
    /// The plant could not be built (a failed fit).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The step was refused.
    #[error(transparent)]
    Step(#[from] StepError),
}

/// Everything a run needs, assembled.
pub struct PreparedRun {
    /// The plant with the fixed surfaces' linear terms.
    pub plant: Plant,
    /// The bare hull plant (no surface terms).
    pub hull_plant: Plant,
    /// Fit report (fluid-memory plant only).
    pub fit_report: Option<FitReport>,
    /// The realised sea.
    pub field: WaveField,
    /// Simulator wave components (hull excitation plus orbital foil lift).
    pub waves: Vec<WaveComponent>,
    /// Which components fell outside the database range.
    pub coverage: ExcitationCoverage,
    /// The controller/actuator hook.
    pub hook: ClosedLoop,
    /// Simulation settings.
    pub sim: SimConfig,
}

/// The plant of a run: bare hull plant (fluid memory or constant coefficient at the encounter
/// spectrum peak) with measure points bow, CG, stern, and the same with the surfaces' linear
/// terms. The fluid-memory plant aims for R² ≥ [`PLANT_R2_TARGET`] (falling back to the 0.99
/// floor when no fit reaches it), and an unstable one is refused ([`ModelError::Unstable`], with its eigenvalues
/// and their likely causes).
pub fn build_plants(
    db: &HydroDatabase,
    run: &RunSettings,
    field: &WaveField,
) -> Result<(Plant, Plant, Option<FitReport>), PrepareError> {
    let points = [
        MeasurePoint::new("bow", run.bow_x_m),
        MeasurePoint::new("cg", 0.0),
        MeasurePoint::new("stern", run.stern_x_m),
    ];
    let (hull, report) = match run.plant {
        PlantChoice::FluidMemory => {
            let (p, r) =
                fluid_memory_targeted(db, &FitOptions::default(), PLANT_R2_TARGET, &points)?;
            // A run of an unstable plant only diverges: refuse it here, with the eigenvalues
            // and their likely causes (`ridecontrol run` and `model` both come here).
            if r.max_pole_real_rad_s >= 0.0 {
                return Err(ModelError::Unstable {
                    speed_mps: db.speed_mps,
                    modes: diagnose_instability(&p),
                }
                .into());
            }
            (p, Some(r))
        }
        PlantChoice::ConstantCoefficient => {
            let pairs: Vec<(f64, f64)> = field
                .components
                .iter()
                .map(|c| (c.omega_e, c.amplitude * c.amplitude))
                .collect();
            let freq = if pairs.len() == 1 {
                FrozenFrequency::Given(pairs[0].0)
            } else {
                FrozenFrequency::SpectrumPeak(pairs)
            };
            (constant_coefficient(db, &freq, &points)?, None)
        }
    };
    let terms = run.actuators.linear_terms(db.rho_kg_m3, db.speed_mps);
    let plant = plant_with_lift_terms(&hull, &terms)?;
    Ok((plant, hull, report))
}

/// True when a loop of the controller feeds back an acceleration signal.
pub fn controller_uses_accelerations(cfg: &ControllerConfig) -> bool {
    match cfg {
        ControllerConfig::Passive {} => false,
        ControllerConfig::Pid { loops, .. } => {
            loops.iter().any(|l| l.signal.contains("acceleration"))
        }
    }
}

/// Assemble a run. `controller` overrides the configured one (tests); `sample_waves` asks for
/// wave elevations in the samples (logging).
pub fn prepare_run(
    db: &HydroDatabase,
    run: &RunSettings,
    controller: Option<Box<dyn Controller>>,
    sample_waves: bool,
) -> Result<PreparedRun, PrepareError> {
    let field = run.sea.realise(run.seed, db.speed_mps);
    let (plant, hull_plant, fit_report) = build_plants(db, run, &field)?;
    let (mut waves, coverage) = wave_components(db, &field);
    add_orbital_forcing(
        &mut waves,
        &field,
        &run.actuators,
        db.rho_kg_m3,
        db.speed_mps,
    );
    let controller = match controller {
        Some(c) => c,
        None => run
            .controller
            .build(&run.actuators.infos())
            .map_err(|e| e.within("controller"))?,
    };
    let mut hook = ClosedLoop::new(
        run.actuators.clone(),
        controller,
        db.rho_kg_m3,
        db.speed_mps,
        run.dt_s,
        run.ramp_s,
        Some(&field),
        sample_waves.then_some(WavePoints {
            bow_x_m: run.bow_x_m,
            stern_x_m: run.stern_x_m,
        }),
    )?;
    hook.set_measure_accelerations(controller_uses_accelerations(&run.controller));
    let sim = SimConfig {
        dt_s: run.dt_s,
        duration_s: run.duration_s,
        method: run.method,
        ramp_s: run.ramp_s,
        record_every: 1,
        initial_state: vec![],
        divergence_factor: 1e6,
        max_pitch_rad: crate::sim::MAX_PITCH_RAD,
    };
    Ok(PreparedRun {
        plant,
        hull_plant,
        fit_report,
        field,
        waves,
        coverage,
        hook,
        sim,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duration_is_bounded_in_time_and_in_steps() {
        assert!(check_duration("d", 600.0, 0.01).is_ok_and(|d| d.to_bits() == 600f64.to_bits()));
        let e = check_duration("simulation.duration_s", 1e7, 0.01).unwrap_err();
        assert!(e.to_string().contains("[0.01, 86400] s"), "{e}");
        // one day at the smallest step is 8.64e8 steps: beyond the cap
        let e = check_duration("--duration-s", 86_400.0, 1e-4).unwrap_err();
        assert!(e.to_string().contains("at most 1e8 steps"), "{e}");
        let e = check_duration("d", 0.05, 0.1).unwrap_err();
        assert!(e.to_string().contains(">= the time step"), "{e}");
        assert!(check_duration("d", f64::NAN, 0.01).is_err());
    }
}
