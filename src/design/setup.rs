//! Setting up a design study from a scenario: the scenario with its `design` section and its
//! hydrodynamic database ([`DesignSetup`]), the design problem with the chosen evaluator
//! ([`DesignSetup::problem`]), and the scenario of one design ([`DesignSetup::scenario_with`]),
//! which `ridecontrol run` runs to the same numbers as the evaluator. Shared by the CLI's
//! `optimize`, `tune`, `compare` and the Python binding; no printing, no file writing.

use super::time_domain::design_sections;
use super::{
    AnyEvaluator, Design, DesignBounds, DesignError, DesignSection, EvaluatorChoice,
    FrequencyDomainEvaluator, RideControlProblem, SeaSpec, TimeDomainEvaluator,
};
use crate::actuators::ActuatorsConfig;
use crate::control::ControllerConfig;
use crate::error::InvalidInput;
use crate::hydro::HydroDatabase;
use crate::scenario::load::{absolutise, runnable, LoadError, LoadedScenario};
use crate::scenario::{Scenario, ScenarioFile};

/// Why a design study could not be set up.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SetupError {
    /// The scenario could not be loaded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The design problem rejected the scenario.
    #[error("invalid `{origin}`: {error}")]
    Design {
        /// The scenario.
        origin: String,
        /// The reason.
        error: DesignError,
    },
}

impl SetupError {
    /// True for bad input (exit code 2); false for a failure on valid input.
    pub fn is_input(&self) -> bool {
        match self {
            SetupError::Load(e) => e.is_input(),
            SetupError::Design { .. } => true,
        }
    }
}

/// A scenario with its `design` section and its database.
#[derive(Debug, Clone)]
pub struct DesignSetup {
    /// The scenario as read.
    pub loaded: LoadedScenario,
    /// Its `design` section.
    pub section: DesignSection,
    /// Its database (`design.database_file`, or built from the hull).
    pub db: HydroDatabase,
}

impl DesignSetup {
    /// Validate every section of `loaded` (as `ridecontrol run` would: one scenario format),
    /// require a `design` section and get the database.
    pub fn new(loaded: LoadedScenario) -> Result<Self, SetupError> {
        let section = Self::design_section(&loaded)?;
        let db = loaded.database()?;
        Ok(Self {
            loaded,
            section,
            db,
        })
    }

    /// As [`Self::new`] with the database given (it must be the scenario's: e.g. built once
    /// and sent with the portable scenario to the workers of a cluster).
    pub fn with_database(loaded: LoadedScenario, db: HydroDatabase) -> Result<Self, SetupError> {
        let section = Self::design_section(&loaded)?;
        Ok(Self {
            loaded,
            section,
            db,
        })
    }

    /// Validate every section of `loaded` and return its `design` section (an error when it
    /// has none): the checks of [`Self::new`] before the database is built.
    pub fn design_section(loaded: &LoadedScenario) -> Result<DesignSection, SetupError> {
        loaded.validate_sections()?;
        Ok(loaded
            .file
            .design
            .clone()
            .ok_or_else(|| LoadError::Missing {
                origin: loaded.origin.clone(),
                section: "design".into(),
                what: "sea, objectives, bounds".into(),
            })?)
    }

    /// The scenario's name.
    pub fn name(&self) -> &str {
        &self.loaded.file.name
    }

    fn design_err(&self, error: impl Into<DesignError>) -> SetupError {
        SetupError::Design {
            origin: self.loaded.origin.clone(),
            error: error.into(),
        }
    }

    /// The evaluator `choice` resolves to: the given one, else time-domain when the design
    /// sea is irregular and the scenario has its run sections, else frequency-domain.
    pub fn resolve_choice(
        &self,
        choice: Option<EvaluatorChoice>,
    ) -> Result<EvaluatorChoice, SetupError> {
        let runnable = self.loaded.is_runnable();
        match choice {
            Some(EvaluatorChoice::TimeDomain) if !runnable => {
                Err(self.design_err(InvalidInput::new(
                    "--evaluator",
                    "time-domain",
                    "a scenario with sea, actuators, controller and simulation sections",
                )))
            }
            Some(c) => Ok(c),
            None if runnable && matches!(self.section.sea, SeaSpec::Irregular { .. }) => {
                Ok(EvaluatorChoice::TimeDomain)
            }
            None => Ok(EvaluatorChoice::FrequencyDomain),
        }
    }

    /// The frequency-domain evaluator of the design sea (with `design.exposure_s`).
    pub fn frequency_domain_evaluator(&self) -> Result<FrequencyDomainEvaluator, SetupError> {
        let s = &self.section;
        FrequencyDomainEvaluator::new(self.db.clone(), s.sea.clone(), s.limits, s.tab_x_m)
            .and_then(|e| e.with_exposure_s(s.exposure_s.unwrap_or(7200.0)))
            .map_err(|e| self.design_err(e))
    }

    /// The time-domain evaluator: every design simulated on the scenario's seeded sea with
    /// its run sections as templates.
    pub fn time_domain_evaluator(&self) -> Result<TimeDomainEvaluator, SetupError> {
        let s = &self.section;
        let mut v = self.loaded.value.clone();
        if let Some(o) = v.as_object_mut() {
            o.remove("design");
        }
        let file: ScenarioFile = serde_json::from_value(v).map_err(|e| LoadError::Parse {
            origin: self.loaded.origin.clone(),
            message: e.to_string(),
        })?;
        let hull = self.loaded.hull_file.as_ref().map(|(_, h)| h);
        let scenario = Scenario::new(&file, hull).map_err(|e| LoadError::Invalid {
            origin: self.loaded.origin.clone(),
            error: match e {
                crate::scenario::ScenarioError::Scenario(i)
                | crate::scenario::ScenarioError::HullFile(i) => i,
            },
        })?;
        let objectives = s.objectives().map_err(|e| self.design_err(e))?;
        Ok(
            TimeDomainEvaluator::new(self.db.clone(), &file, &scenario, s.tab_x_m, s.limits)
                .map_err(|e| self.design_err(e))?
                .with_objectives(&objectives),
        )
    }

    /// The design problem with the frequency-domain evaluator (the `tune` objective).
    pub fn frequency_domain_problem(
        &self,
        bounds: DesignBounds,
        co_design: bool,
    ) -> Result<RideControlProblem<FrequencyDomainEvaluator>, SetupError> {
        let s = &self.section;
        let ev = self.frequency_domain_evaluator()?;
        let objectives = s.objectives().map_err(|e| self.design_err(e))?;
        Ok(
            RideControlProblem::new(ev, objectives, bounds, s.controller, co_design)
                .map_err(|e| self.design_err(e))?
                .with_drag_model(s.drag.unwrap_or_default()),
        )
    }

    /// The design problem with the evaluator `choice` ([`Self::resolve_choice`]).
    pub fn problem(
        &self,
        bounds: DesignBounds,
        co_design: bool,
        choice: Option<EvaluatorChoice>,
    ) -> Result<RideControlProblem<AnyEvaluator>, SetupError> {
        let s = &self.section;
        let ev = match self.resolve_choice(choice)? {
            EvaluatorChoice::TimeDomain => {
                AnyEvaluator::TimeDomain(Box::new(self.time_domain_evaluator()?))
            }
            EvaluatorChoice::FrequencyDomain => {
                let e = FrequencyDomainEvaluator::new(
                    self.db.clone(),
                    s.sea.clone(),
                    s.limits,
                    s.tab_x_m,
                )
                .map_err(|e| self.design_err(e))?;
                AnyEvaluator::FrequencyDomain(Box::new(e))
            }
        };
        let objectives = s.objectives().map_err(|e| self.design_err(e))?;
        Ok(
            RideControlProblem::new(ev, objectives, bounds, s.controller, co_design)
                .map_err(|e| self.design_err(e))?
                .with_drag_model(s.drag.unwrap_or_default()),
        )
    }

    /// The scenario JSON with design `d` everywhere: `design.selected` and
    /// `design.controller` set to it and, when the scenario has them, the `actuators`
    /// geometry (T-foil `lt_m`; the total areas A_T, A_F split evenly over the `demihulls`
    /// into `area_per_foil_m2`; a surface of area 0 removed; trim-tab `x_m` = the tab
    /// position used by the design problem) and the P gains of the PID loops on `pitch_rate`
    /// / `heave_velocity` set to the design's rate gains (both through [`design_sections`],
    /// the mapping the time-domain evaluator uses). The result is one scenario that
    /// `tune`/`compare` read and `ridecontrol run` runs (relative paths made absolute);
    /// `note` is appended to its `notes`.
    pub fn scenario_with(&self, d: &Design, note: &str) -> Result<serde_json::Value, SetupError> {
        let ser = |e: serde_json::Error| {
            self.design_err(InvalidInput::new("design", e, "a serialisable design"))
        };
        let mut v = self.loaded.value.clone();
        let design = v
            .get_mut("design")
            .and_then(|x| x.as_object_mut())
            .ok_or_else(|| LoadError::Missing {
                origin: self.loaded.origin.clone(),
                section: "design".into(),
                what: "sea, objectives, bounds".into(),
            })?;
        design.insert("selected".into(), serde_json::to_value(d).map_err(ser)?);
        design.insert(
            "controller".into(),
            serde_json::to_value(d.gains).map_err(ser)?,
        );
        absolutise(&mut v, &self.loaded.base_dir);
        let o = v.as_object_mut().expect("a loaded scenario is an object");
        if !note.is_empty() {
            let old = o
                .get("notes")
                .and_then(|n| n.as_str())
                .unwrap_or("")
                .to_string();
            o.insert(
                "notes".into(),
                serde_json::Value::String(format!("{old} {note}").trim().to_string()),
            );
        }
        // The actuators and controller gains: the one design-to-sections mapping the
        // time-domain evaluator uses (so `run` on this file reproduces its objectives).
        let tab_x = self.section.tab_x_m.unwrap_or(self.db.x_transom_m);
        if let Some(actuators) = &self.loaded.file.actuators {
            let controller: ControllerConfig = self
                .loaded
                .file
                .controller
                .clone()
                .unwrap_or(ControllerConfig::Passive {});
            let (a, c): (ActuatorsConfig, ControllerConfig) =
                design_sections(actuators, &controller, d, tab_x);
            o.insert("actuators".into(), serde_json::to_value(a).map_err(ser)?);
            if o.contains_key("controller") {
                o.insert("controller".into(), serde_json::to_value(c).map_err(ser)?);
            }
        }
        Ok(v)
    }

    /// The scenario of [`Self::scenario_with`] when it can be run (it has `sea`,
    /// `actuators`, `controller` and `simulation` sections), else `None`.
    pub fn run_scenario(&self, d: &Design) -> Result<Option<serde_json::Value>, SetupError> {
        let v = self.scenario_with(d, "")?;
        Ok(runnable(&v).then_some(v))
    }
}
