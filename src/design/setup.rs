//! Setting up a design study from a scenario: the scenario with its `design` section and its
//! hydrodynamic database ([`DesignSetup`]), the design problem with the chosen evaluator
//! ([`DesignSetup::problem`]), and the scenario of one design ([`DesignSetup::scenario_with`]),
//! which `ridecontrol run` runs to the same numbers as the evaluator. Shared by the CLI's
//! `optimize`, `tune`, `compare` and the Python binding; no printing, no file writing.

use super::config::{Condition, GainBoundsRule};
use super::profile::{ProfileCondition, ProfileEvaluator};
use super::time_domain::design_sections;
use super::{
    AnyEvaluator, Design, DesignBounds, DesignError, DesignSection, EvaluatorChoice,
    FrequencyDomainEvaluator, Objective, RideControlProblem, SeaSpec, TimeDomainEvaluator,
};
use crate::actuators::ActuatorsConfig;
use crate::control::ControllerConfig;
use crate::error::InvalidInput;
use crate::hydro::HydroDatabase;
use crate::metrics::froude::FroudeScale;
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

/// Options of the design problem ([`DesignSetup::design_problem`]); `None` = the scenario's
/// `design` section.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DesignOptions {
    /// Decision-variable bounds (gain bounds included) instead of [`DesignSetup::bounds`].
    pub bounds: Option<DesignBounds>,
    /// Co-design (the gains as variables) instead of `design.co_design`.
    pub co_design: Option<bool>,
    /// The evaluator instead of the default ([`DesignSetup::resolve_choice`]).
    pub evaluator: Option<EvaluatorChoice>,
    /// Objective names instead of `design.objectives`.
    pub objectives: Option<Vec<String>>,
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
    /// Report the objectives of the full-size vessel (Froude scaling by the hull's
    /// `froude_scale`; default `design.full_scale`): every evaluator built here honours it.
    pub full_scale: bool,
}

impl DesignSetup {
    /// Validate every section of `loaded` (as `ridecontrol run` would: one scenario format),
    /// require a `design` section and get the database.
    pub fn new(loaded: LoadedScenario) -> Result<Self, SetupError> {
        let section = Self::design_section(&loaded)?;
        let db = loaded.database()?;
        Self::assemble(loaded, section, db)
    }

    /// As [`Self::new`] with the database given (it must be the scenario's: e.g. built once
    /// and sent with the portable scenario to the workers of a cluster).
    pub fn with_database(loaded: LoadedScenario, db: HydroDatabase) -> Result<Self, SetupError> {
        let section = Self::design_section(&loaded)?;
        Self::assemble(loaded, section, db)
    }

    fn assemble(
        loaded: LoadedScenario,
        section: DesignSection,
        db: HydroDatabase,
    ) -> Result<Self, SetupError> {
        let full_scale = section.full_scale;
        let setup = Self {
            loaded,
            section,
            db,
            full_scale,
        };
        if full_scale {
            setup.froude_scale()?;
        }
        Ok(setup)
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

    /// The Froude scale the evaluators report at: `Some` when [`Self::full_scale`] (an
    /// error when the hull has no `froude_scale`), else `None`.
    pub fn froude_scale(&self) -> Result<Option<FroudeScale>, SetupError> {
        if !self.full_scale {
            return Ok(None);
        }
        match self
            .loaded
            .scenario
            .vessel
            .froude_scale
            .and_then(FroudeScale::new)
        {
            Some(f) => Ok(Some(f)),
            None => Err(self.design_err(InvalidInput::new(
                "design.full_scale",
                "true",
                "a hull with a `froude_scale` (full-size length / hull length)",
            ))),
        }
    }

    /// "full scale" or "model scale": which scale the evaluators report at.
    pub fn scale_name(&self) -> &'static str {
        let full_hull = self
            .loaded
            .scenario
            .vessel
            .froude_scale
            .is_some_and(|l| (l - 1.0).abs() < 1e-12);
        if full_hull {
            "full scale"
        } else if self.full_scale {
            "full scale (Froude scaled)"
        } else if self.loaded.scenario.vessel.froude_scale.is_some() {
            "model scale"
        } else {
            "the scenario's own scale"
        }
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
        let scale = self.froude_scale()?;
        FrequencyDomainEvaluator::new(self.db.clone(), s.sea.clone(), s.limits, s.tab_x_m)
            .and_then(|e| e.with_exposure_s(s.exposure_s.unwrap_or(7200.0)))
            .map(|e| e.with_full_scale(scale))
            .map_err(|e| self.design_err(e))
    }

    /// The scenario of condition `c` (index into [`Self::conditions`]) with seed index
    /// `seed` as JSON, `design` removed: the base scenario with the condition's speed,
    /// heading (the sea's too), sea and seed. Without `design.conditions` condition 0 is
    /// the scenario itself.
    fn condition_value(&self, c: usize, seed: usize) -> Result<serde_json::Value, SetupError> {
        let mut v = self.loaded.value.clone();
        let conds = self.conditions();
        let cond = &conds[c];
        let o = v.as_object_mut().expect("a loaded scenario is an object");
        o.remove("design");
        let ser = |e: serde_json::Error| {
            self.design_err(InvalidInput::new(
                format!("design.conditions[{c}]"),
                e,
                "a serialisable condition",
            ))
        };
        if let Some(sp) = &cond.speed {
            o.insert("speed".into(), serde_json::to_value(sp).map_err(ser)?);
        }
        if let Some(h) = cond.heading_deg {
            o.insert("heading_deg".into(), serde_json::json!(h));
        }
        if let Some(sea) = &cond.sea {
            o.insert("sea".into(), serde_json::to_value(sea).map_err(ser)?);
        }
        if cond.heading_deg.is_some() || cond.sea.is_some() {
            let h = o
                .get("heading_deg")
                .cloned()
                .unwrap_or(serde_json::json!(180.0));
            if let Some(sea) = o.get_mut("sea").and_then(|x| x.as_object_mut()) {
                sea.insert("heading_deg".into(), h);
            }
        }
        if let Some(seeds) = &cond.seeds {
            if let Some(sim) = o.get_mut("simulation").and_then(|x| x.as_object_mut()) {
                sim.insert("seed".into(), serde_json::json!(seeds[seed]));
            }
        }
        Ok(v)
    }

    /// The operating conditions: `design.conditions`, or the scenario's own as one
    /// condition of weight 1.
    pub fn conditions(&self) -> Vec<Condition> {
        match &self.section.conditions {
            Some(c) => c.clone(),
            None => vec![Condition {
                name: Some(self.name().to_string()),
                speed: None,
                heading_deg: None,
                sea: None,
                seeds: None,
                weight: 1.0,
            }],
        }
    }

    /// Labels of the conditions (`name`, else `condition <i>`).
    pub fn condition_names(&self) -> Vec<String> {
        self.conditions()
            .iter()
            .enumerate()
            .map(|(i, c)| c.name.clone().unwrap_or_else(|| format!("condition {i}")))
            .collect()
    }

    /// Number of seeds of condition `c`.
    pub fn condition_seeds(&self, c: usize) -> usize {
        self.conditions()[c].seeds.as_ref().map_or(1, |s| s.len())
    }

    /// The parsed file and validated scenario of condition `c`, seed index `seed`; errors
    /// name `design.conditions[c]`.
    fn condition_file(
        &self,
        c: usize,
        seed: usize,
    ) -> Result<(ScenarioFile, Scenario), SetupError> {
        let v = self.condition_value(c, seed)?;
        let within = |e: InvalidInput| {
            if self.section.conditions.is_some() {
                e.within(&format!("design.conditions[{c}]"))
            } else {
                e
            }
        };
        let file: ScenarioFile = serde_json::from_value(v).map_err(|e| LoadError::Parse {
            origin: self.loaded.origin.clone(),
            message: if self.section.conditions.is_some() {
                format!("design.conditions[{c}]: {e}")
            } else {
                e.to_string()
            },
        })?;
        let hull = self.loaded.hull_file.as_ref().map(|(_, h)| h);
        let scenario = Scenario::new(&file, hull).map_err(|e| LoadError::Invalid {
            origin: self.loaded.origin.clone(),
            error: within(match e {
                crate::scenario::ScenarioError::Scenario(i)
                | crate::scenario::ScenarioError::HullFile(i) => i,
            }),
        })?;
        if file.sea.is_some() && file.simulation.is_some() {
            crate::scenario::run::RunSettings::new(&file, &scenario).map_err(|e| {
                LoadError::Invalid {
                    origin: self.loaded.origin.clone(),
                    error: within(e),
                }
            })?;
        }
        Ok((file, scenario))
    }

    /// Check every condition's scenario (speed, heading, sea, seed) without building
    /// anything: the bad-input check of a profile, naming `design.conditions[i]`.
    pub fn validate_conditions(&self) -> Result<(), SetupError> {
        for c in 0..self.conditions().len() {
            for k in 0..self.condition_seeds(c) {
                self.condition_file(c, k)?;
            }
        }
        Ok(())
    }

    /// The scenario JSON of design `d` in condition `c` with seed index `seed` (see
    /// [`Self::scenario_with`]): what `ridecontrol run` runs to the condition's response bit
    /// for bit.
    pub fn condition_scenario(
        &self,
        c: usize,
        seed: usize,
        d: &Design,
    ) -> Result<serde_json::Value, SetupError> {
        let with = self.scenario_with(d, "")?;
        let cond = self.condition_value(c, seed)?;
        let mut out = with;
        let o = out.as_object_mut().expect("an object");
        for key in ["speed", "heading_deg", "sea", "simulation"] {
            if let Some(x) = cond.get(key) {
                o.insert(key.into(), x.clone());
            }
        }
        if let Some(design) = o.get_mut("design").and_then(|x| x.as_object_mut()) {
            design.remove("conditions");
        }
        Ok(out)
    }

    /// The database of condition `c`: the scenario's own when the condition has its speed and
    /// heading, else built from the hull at the condition's.
    fn condition_database(&self, c: usize) -> Result<HydroDatabase, SetupError> {
        let (_, scenario) = self.condition_file(c, 0)?;
        let same = scenario.speed_mps.to_bits() == self.loaded.scenario.speed_mps.to_bits()
            && scenario.heading_rad.to_bits() == self.loaded.scenario.heading_rad.to_bits();
        if same {
            return Ok(self.db.clone());
        }
        crate::hydro::database(&scenario.hydro_input()).map_err(|error| {
            SetupError::Load(LoadError::Hydro {
                origin: format!("{} (design.conditions[{c}])", self.loaded.origin),
                error,
            })
        })
    }

    /// The time-domain evaluator: every design simulated on the scenario's seeded sea with
    /// its run sections as templates.
    pub fn time_domain_evaluator(&self) -> Result<TimeDomainEvaluator, SetupError> {
        let objectives = self.section.objectives().map_err(|e| self.design_err(e))?;
        self.condition_evaluator(0, 0, self.db.clone(), &objectives)
    }

    fn condition_evaluator(
        &self,
        c: usize,
        seed: usize,
        db: HydroDatabase,
        objectives: &[Objective],
    ) -> Result<TimeDomainEvaluator, SetupError> {
        let s = &self.section;
        let (file, scenario) = self.condition_file(c, seed)?;
        Ok(
            TimeDomainEvaluator::new(db, &file, &scenario, s.tab_x_m, s.limits)
                .map_err(|e| self.design_err(e))?
                .with_objectives(objectives)
                .with_full_scale(self.froude_scale()?),
        )
    }

    /// The evaluator of the operational profile `design.conditions`: one time-domain
    /// evaluator per (condition, seed), the databases of the conditions built once, in
    /// parallel (each a pure function of its condition, so the result does not depend on
    /// the thread count).
    pub fn profile_evaluator(
        &self,
        objectives: &[Objective],
    ) -> Result<ProfileEvaluator, SetupError> {
        use rayon::prelude::*;
        self.validate_conditions()?;
        let conds = self.conditions();
        let names = self.condition_names();
        let dbs: Vec<HydroDatabase> = (0..conds.len())
            .into_par_iter()
            .map(|c| self.condition_database(c))
            .collect::<Result<_, _>>()?;
        let mut out = Vec::with_capacity(conds.len());
        for (c, db) in dbs.into_iter().enumerate() {
            let seeds = (0..self.condition_seeds(c))
                .into_par_iter()
                .map(|k| self.condition_evaluator(c, k, db.clone(), objectives))
                .collect::<Result<Vec<_>, _>>()?;
            out.push(ProfileCondition {
                name: names[c].clone(),
                weight: conds[c].weight,
                seeds,
            });
        }
        ProfileEvaluator::new(out).map_err(|e| self.design_err(e))
    }

    /// The co-design gain bounds by `design.gain_bounds`: `bounds.gains` (`explicit`) or
    /// the physical bounds ([`GainBoundsRule::Physical`]): each gain up to the value that
    /// commands its surface's angle limit at `design.gain_bound_sigma` (default 1) times the
    /// naked hull's RMS feedback signal in the design sea.
    pub fn gain_bounds(&self) -> Result<[(f64, f64); 4], SetupError> {
        let s = &self.section;
        match s.gain_bounds {
            GainBoundsRule::Explicit => Ok(s.bounds.gains),
            GainBoundsRule::Physical => {
                let ev = self.frequency_domain_evaluator()?;
                let (v, q) = ev
                    .rate_rms(&Design::naked())
                    .map_err(|e| self.design_err(e))?;
                let sigma = s.gain_bound_sigma.unwrap_or(1.0);
                let l = &s.limits;
                let tf = l.tfoil_max_deg.to_radians();
                let tab = l
                    .tab_bias_deg
                    .min(l.tab_max_deg - l.tab_bias_deg)
                    .to_radians();
                let k = |limit: f64, rms: f64| -> Result<f64, SetupError> {
                    let k = limit / (sigma * rms);
                    if k.is_finite() && k > 0.0 {
                        Ok(k)
                    } else {
                        Err(self.design_err(InvalidInput::new(
                            "design.gain_bounds",
                            "physical",
                            "a design sea that moves the naked hull (use \"explicit\" bounds.gains otherwise)",
                        )))
                    }
                };
                Ok([
                    (0.0, k(tf, q)?),
                    (0.0, k(tf, v)?),
                    (-k(tab, q)?, 0.0),
                    (0.0, k(tab, v)?),
                ])
            }
        }
    }

    /// `design.bounds` with the gain bounds of [`Self::gain_bounds`].
    pub fn bounds(&self) -> Result<DesignBounds, SetupError> {
        Ok(DesignBounds {
            gains: self.gain_bounds()?,
            ..self.section.bounds
        })
    }

    /// The objectives of `opts` (else `design.objectives`).
    pub fn objectives(&self, opts: &DesignOptions) -> Result<Vec<Objective>, SetupError> {
        match &opts.objectives {
            None => self.section.objectives().map_err(|e| self.design_err(e)),
            Some(names) => {
                let sec = DesignSection {
                    objectives: names.clone(),
                    ..self.section.clone()
                };
                sec.objectives().map_err(|e| self.design_err(e))
            }
        }
    }

    /// The design problem `ridecontrol optimize` solves, from the scenario and `opts`
    /// (every field `None` = the scenario's `design` section): bounds ([`Self::bounds`]
    /// unless given), co-design (`design.co_design`), objectives, evaluator
    /// ([`Self::resolve_choice`]; an operational profile `design.conditions` uses
    /// [`Self::profile_evaluator`]), aggregate and drag model. The Python binding and the CLI
    /// both build their problem here.
    pub fn design_problem(
        &self,
        opts: &DesignOptions,
    ) -> Result<RideControlProblem<AnyEvaluator>, SetupError> {
        let s = &self.section;
        let bounds = match opts.bounds {
            Some(b) => b,
            None => self.bounds()?,
        };
        let co_design = opts.co_design.unwrap_or(s.co_design);
        let objectives = self.objectives(opts)?;
        let choice = self.resolve_choice(opts.evaluator)?;
        let ev = match choice {
            EvaluatorChoice::TimeDomain if s.conditions.is_some() => {
                AnyEvaluator::Profile(Box::new(self.profile_evaluator(&objectives)?))
            }
            EvaluatorChoice::TimeDomain => AnyEvaluator::TimeDomain(Box::new(
                self.condition_evaluator(0, 0, self.db.clone(), &objectives)?,
            )),
            EvaluatorChoice::FrequencyDomain => {
                if s.conditions.is_some() {
                    return Err(self.design_err(InvalidInput::new(
                        "--evaluator",
                        "frequency-domain",
                        "the time-domain evaluator for an operational profile (design.conditions)",
                    )));
                }
                AnyEvaluator::FrequencyDomain(Box::new(self.frequency_domain_evaluator()?))
            }
        };
        Ok(
            RideControlProblem::new(ev, objectives, bounds, s.controller, co_design)
                .map_err(|e| self.design_err(e))?
                .with_drag_model(s.drag.unwrap_or_default())
                .with_aggregate(s.aggregate),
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

    /// The design problem with the evaluator `choice` ([`Self::resolve_choice`]), the given
    /// `bounds` (gain bounds as written) and `co_design`: [`Self::design_problem`] with
    /// those options.
    pub fn problem(
        &self,
        bounds: DesignBounds,
        co_design: bool,
        choice: Option<EvaluatorChoice>,
    ) -> Result<RideControlProblem<AnyEvaluator>, SetupError> {
        self.design_problem(&DesignOptions {
            bounds: Some(bounds),
            co_design: Some(co_design),
            evaluator: choice,
            ..DesignOptions::default()
        })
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
