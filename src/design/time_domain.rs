//! # Time-domain design evaluator
//!
//! [`TimeDomainEvaluator`] scores a [`Design`] by simulating it: the scenario's seeded
//! irregular (or regular) sea, the full nonlinear closed loop of `ridecontrol run` (PID at its
//! sample rate, servo lag, rate and angle limits, stall clip, the surfaces' linear terms in the
//! exact LTI block), for the scenario's `simulation.duration_s` at its `dt_s` (600 s at 0.01 s
//! in the paper's case), every design on the same seed (common random numbers).
//!
//! ## Same engine as `run`
//!
//! A design is turned into the scenario's `actuators` and `controller` sections by
//! [`design_sections`] (T-foil `lt_m = l_T`; areas split evenly over the demihulls, our
//! `A_T`, `A_F` being totals; tab `x_m` = the design's tab position; the P gains of the PID
//! loops on `pitch_rate` / `heave_velocity` set from the design's rate gains, as
//! `ridecontrol optimize` writes its run scenarios), and then run through the same functions
//! as [`crate::scenario::run::prepare_run`] and `ridecontrol run`: same plant, same wave
//! components, same [`ClosedLoop`], same [`Simulation`], same [`MetricsAccumulator`] settings
//! (warm-up = the ramp). So the metrics equal those of `ridecontrol run` on the design's
//! scenario file bit for bit (test `time_domain_equals_run_bitwise` in
//! `tests/design_time_domain.rs`), and they do not depend on the thread count (each
//! evaluation is a pure function of the design).
//!
//! ## Shared across designs
//!
//! Everything that does not depend on the design is built once in
//! [`TimeDomainEvaluator::new`]: the realised sea ([`WaveField`]), the hull plant (the
//! fluid-memory fit or the constant-coefficient plant at the encounter-spectrum peak: the
//! expensive part of a `run` after the database), the hull's wave-excitation components.
//! Per design: the surfaces' linear terms into the plant (a 2 × 2 re-solve), the orbital lift
//! on the components (only when a foil includes it), the stepper (matrix exponential, one
//! complex solve per wave component), and the run itself, which dominates.
//!
//! ## Objectives and constraints
//!
//! [`Response`]: heave RMS \[m\], pitch RMS \[deg\], bow vertical acceleration RMS \[m/s²\]
//! from the simulated record after the ramp; for the angle constraints, per kind of surface
//! (worst surface), the fraction of the recorded steps *commanded* beyond the design limits
//! (T-foil `|δ_c| > tfoil_max_deg`, tab `δ_c` outside `[0, tab_max_deg]`) and the peaks
//! (T-foil `max |δ_c|`, tab `max |δ_c − δ_bias|`); for the appendage drag, the mean induced
//! drag of every surface's lift, `mean(L²)/(q S π e AR)` ([`crate::design::drag`]), the lift
//! `L` formed each step from the applied effective angle of attack with the surface's lift
//! constants (the whole lift the log records). The Routh-Hurwitz constraints are computed by
//! the problem as for every evaluator. The full [`Metrics`] (MSI, limit fractions, ...) of a
//! design come from [`TimeDomainEvaluator::simulate`]; with
//! [`TimeDomainEvaluator::with_full_scale`] they are those of the full-size vessel.

use super::drag::SPAN_EFFICIENCY;
use super::problem::{Design, DesignError, Limits, MotionEvaluator, Objective, Response};
use crate::actuators::{
    ActuatorKind, ActuatorSet, ActuatorsConfig, LiftConstants, LiftMode, Surface,
};
use crate::control::ControllerConfig;
use crate::error::InvalidInput;
use crate::hydro::HydroDatabase;
use crate::metrics::froude::{FroudeScale, FullScale};
use crate::metrics::{Metrics, MetricsAccumulator, MetricsConfig};
use crate::model::{FitReport, Plant};
use crate::scenario::run::{
    build_plants, controller_uses_accelerations, PrepareError, RunSettings,
};
use crate::scenario::{Scenario, ScenarioFile};
use crate::sim::{
    add_orbital_forcing, plant_with_lift_terms, wave_components, ClosedLoop, ExcitationCoverage,
    Observer, ObserverError, Sample, SampleDetail, SimConfig, Simulation, WaveComponent,
};
use crate::waves::WaveField;

/// The `actuators` and `controller` sections of `design` from the scenario's templates (see
/// the module docs). A design area of 0 removes that surface and the PID loops that drive
/// it (the controller becomes passive when no loop is left).
pub fn design_sections(
    actuators: &ActuatorsConfig,
    controller: &ControllerConfig,
    design: &Design,
    tab_x_m: f64,
) -> (ActuatorsConfig, ControllerConfig) {
    let mut a = actuators.clone();
    let n = a.demihulls.max(1) as f64;
    if design.at_m2 > 0.0 {
        if let Some(t) = a.tfoil.as_mut() {
            t.lt_m = design.l_t_m;
            t.area_m2 = design.at_m2 / n;
        }
    } else {
        a.tfoil = None;
    }
    if design.af_m2 > 0.0 {
        if let Some(t) = a.trimtab.as_mut() {
            t.area_m2 = design.af_m2 / n;
            t.x_m = tab_x_m;
        }
    } else {
        a.trimtab = None;
    }
    let c = match controller {
        ControllerConfig::Passive {} => ControllerConfig::Passive {},
        ControllerConfig::Pid {
            sample_rate_hz,
            loops,
        } => {
            let mut out = Vec::with_capacity(loops.len());
            for l in loops {
                let first = l.actuators.first().map(String::as_str).unwrap_or("");
                let (present, g) = if first.starts_with("tfoil") {
                    (a.tfoil.is_some(), Some(design.gains.tfoil))
                } else if first.starts_with("trimtab") {
                    (a.trimtab.is_some(), Some(design.gains.tab))
                } else {
                    (true, None)
                };
                if !present {
                    continue;
                }
                let mut l = l.clone();
                // Our δ = −k ξ̇5 (bow-up) and δ = −k η̇3 are the loops' P terms on the
                // crate's bow-down `pitch_rate` (kp = −k) and `heave_velocity` (kp = k).
                if let Some(g) = g {
                    match l.signal.as_str() {
                        "pitch_rate" => l.kp = -g.pitch_up_rate_s,
                        "heave_velocity" => l.kp = g.heave_rate_rad_s_per_m,
                        _ => {}
                    }
                }
                out.push(l);
            }
            if out.is_empty() {
                ControllerConfig::Passive {}
            } else {
                ControllerConfig::Pid {
                    sample_rate_hz: *sample_rate_hz,
                    loops: out,
                }
            }
        }
    };
    (a, c)
}

/// The metrics of one simulated design plus the constraint measures.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignRun {
    /// The run's metrics (as `ridecontrol run` reports them).
    pub metrics: Metrics,
    /// Largest |command| of the T-foils after the ramp \[deg\] (0 without T-foils).
    pub tfoil_peak_command_deg: f64,
    /// Largest |command − bias| of the trim tabs after the ramp \[deg\] (0 without tabs).
    pub tab_peak_deviation_deg: f64,
    /// Worst T-foil: fraction of the recorded steps with `|command| > tfoil_max_deg`.
    pub tfoil_saturation_fraction: f64,
    /// Worst trim tab: fraction of the recorded steps with the command outside
    /// `[0, tab_max_deg]`.
    pub tab_saturation_fraction: f64,
    /// Mean induced drag of the fluctuating lift of every surface \[N\]
    /// ([`crate::design::drag::induced_drag_n`]).
    pub induced_drag_n: f64,
    /// Steps simulated.
    pub steps: u64,
}

/// Per actuator, what the design observer needs.
struct ActuatorWatch {
    kind: ActuatorKind,
    bias_rad: f64,
    /// Lift constants (the whole lift from the applied effective angle).
    lift: LiftConstants,
    /// `q S π e AR` of this surface (0: no induced drag).
    induced_den: f64,
    /// Steps beyond the limits.
    beyond: u64,
    /// Σ L² over the recorded steps.
    lift_sq: f64,
}

/// Metrics plus the per-kind command peaks (the tab's about its bias), the steps commanded
/// beyond the design limits and the lift's mean square per actuator.
struct DesignObserver {
    metrics: FullScale<MetricsAccumulator>,
    detail: SampleDetail,
    acts: Vec<ActuatorWatch>,
    start_s: f64,
    /// T-foil `|δ_c| ≤` \[rad\].
    tfoil_max_rad: f64,
    /// Tab `0 ≤ δ_c ≤` \[rad\].
    tab_max_rad: f64,
    tfoil_peak: f64,
    tab_peak: f64,
    recorded: u64,
}

impl Observer for DesignObserver {
    fn detail(&self) -> SampleDetail {
        self.detail
    }
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        self.metrics.record(s)?;
        if s.t_s >= self.start_s {
            self.recorded += 1;
            for (a, w) in s.actuators.iter().zip(self.acts.iter_mut()) {
                let c = a.command_rad;
                match w.kind {
                    ActuatorKind::Tfoil => {
                        self.tfoil_peak = self.tfoil_peak.max(c.abs());
                        w.beyond += u64::from(c.abs() > self.tfoil_max_rad);
                    }
                    ActuatorKind::Trimtab => {
                        self.tab_peak = self.tab_peak.max((c - w.bias_rad).abs());
                        w.beyond += u64::from(!(0.0..=self.tab_max_rad).contains(&c));
                    }
                }
                if w.induced_den > 0.0 {
                    let l = w.lift.force(a.alpha_eff_rad, 0.0, LiftMode::Full).force_n;
                    w.lift_sq += l * l;
                }
            }
        }
        Ok(())
    }
}

/// Scores designs by time-domain simulation (see the module docs).
pub struct TimeDomainEvaluator {
    db: HydroDatabase,
    run: RunSettings,
    actuators: ActuatorsConfig,
    controller: ControllerConfig,
    tab_x_m: f64,
    limits: Limits,
    g_m_s2: f64,
    field: WaveField,
    hull_plant: Plant,
    fit_report: Option<FitReport>,
    waves: Vec<WaveComponent>,
    coverage: ExcitationCoverage,
    id: String,
    /// Exposure of the ISO 2631-1 MSI objective (`design.exposure_s`, default 2 h) \[s\].
    exposure_s: f64,
    /// Only heave and pitch are needed ([`TimeDomainEvaluator::with_objectives`]).
    heave_pitch_only: bool,
    /// Aspect ratio of one trim tab for its induced drag (the template's `aspect_ratio` or
    /// span²/area; `None` when only its lift slope is given: no induced drag).
    tab_aspect_ratio: Option<f64>,
    /// Metrics of the full-size vessel ([`TimeDomainEvaluator::with_full_scale`]).
    full_scale: Option<FroudeScale>,
}

fn prep(e: PrepareError) -> DesignError {
    match e {
        PrepareError::Input(i) => DesignError::Input(i),
        other => DesignError::Response(other.to_string()),
    }
}

impl TimeDomainEvaluator {
    /// Set up from the scenario file (its `sea`, `actuators`, `controller` and `simulation`
    /// sections are the templates every design runs with), the validated scenario and its
    /// database; `tab_x_m` is the tab position of every design (default: the transom), `limits`
    /// the angle limits the constraints use. Builds the sea, the hull plant and the hull wave
    /// components once.
    pub fn new(
        db: HydroDatabase,
        file: &ScenarioFile,
        scenario: &Scenario,
        tab_x_m: Option<f64>,
        limits: Limits,
    ) -> Result<Self, DesignError> {
        let run = RunSettings::new(file, scenario)?;
        let actuators = file.actuators.clone().ok_or_else(|| {
            InvalidInput::new(
                "actuators",
                "missing",
                "a T-foil and trim-tab template for the designs",
            )
        })?;
        let controller = file
            .controller
            .clone()
            .unwrap_or(ControllerConfig::Passive {});
        let tab_x = tab_x_m.unwrap_or(db.x_transom_m);
        if !(tab_x.is_finite() && tab_x >= db.x_transom_m && tab_x <= 0.0) {
            return Err(InvalidInput::new(
                "design.tab_x_m",
                tab_x,
                format!("in [{}, 0] (transom to LCG)", db.x_transom_m),
            )
            .into());
        }
        let tab_aspect_ratio = actuators.trimtab.as_ref().and_then(|t| {
            t.aspect_ratio
                .or_else(|| t.span_m.map(|s| s * s / t.area_m2))
                .filter(|a| a.is_finite() && *a > 0.0)
        });
        let field = run.sea.realise(run.seed, db.speed_mps);
        let (_, hull_plant, fit_report) = build_plants(&db, &run, &field).map_err(prep)?;
        let (waves, coverage) = wave_components(&db, &field);
        let id = format!(
            "time-domain;{};{:?};{:?};{:?};{:?};dt={};T={};seed={};ramp={};plant={:?};method={:?};tab_x={};{:?}",
            db.vessel,
            file.sea,
            actuators,
            controller,
            scenario.name,
            run.dt_s,
            run.duration_s,
            run.seed,
            run.ramp_s,
            run.plant,
            run.method,
            tab_x,
            limits
        );
        Ok(Self {
            g_m_s2: scenario.water.g_m_s2,
            db,
            run,
            actuators,
            controller,
            tab_x_m: tab_x,
            limits,
            field,
            hull_plant,
            fit_report,
            waves,
            coverage,
            id,
            exposure_s: file
                .design
                .as_ref()
                .and_then(|d| d.exposure_s)
                .unwrap_or(7200.0),
            heave_pitch_only: false,
            tab_aspect_ratio,
            full_scale: None,
        })
    }

    /// Evaluate only what `objectives` need: when they are all heave, pitch and appendage drag
    /// (a function of the design alone, [`crate::design::drag`]), the runs
    /// evaluate two motion outputs per step instead of four (no accelerations; the
    /// constraints need only the commanded angles) and the responses carry NaN for the bow
    /// acceleration and the MSIs. Heave, pitch and the angle peaks keep the same bits (a
    /// plant output has the same value whichever others are evaluated). Default: everything.
    pub fn with_objectives(mut self, objectives: &[Objective]) -> Self {
        self.heave_pitch_only = objectives.iter().all(|o| {
            matches!(
                o,
                Objective::Heave | Objective::Pitch | Objective::AppendageDrag
            )
        });
        self
    }

    /// Report the motions and comfort of the full-size vessel: the run's samples Froude
    /// scaled by `scale` before the metrics ([`crate::metrics::froude`]; heave × λ, MSI at the
    /// ship's frequencies, ISO MSI with the Wf weighting at full scale; angles, saturation
    /// and the appendage drag unchanged). Part of the id.
    pub fn with_full_scale(mut self, scale: Option<FroudeScale>) -> Self {
        if let Some(f) = &scale {
            self.id.push_str(&format!(";full_scale={}", f.lambda));
        }
        self.full_scale = scale;
        self
    }

    /// The validated run settings every design uses.
    pub fn run_settings(&self) -> &RunSettings {
        &self.run
    }

    /// The shared hull plant (without surfaces).
    pub fn hull_plant(&self) -> &Plant {
        &self.hull_plant
    }

    /// The fit report of the shared fluid-memory plant (None for constant coefficients).
    pub fn fit_report(&self) -> Option<&FitReport> {
        self.fit_report.as_ref()
    }

    /// Which wave components fall outside the database's range.
    pub fn coverage(&self) -> ExcitationCoverage {
        self.coverage
    }

    /// The `actuators` and `controller` sections a design runs with.
    pub fn sections(&self, design: &Design) -> (ActuatorsConfig, ControllerConfig) {
        design_sections(&self.actuators, &self.controller, design, self.tab_x_m)
    }

    /// Simulate `design`: its metrics and constraint peaks. After
    /// [`with_objectives`](Self::with_objectives) with heave and pitch only, the acceleration
    /// metrics (and the MSIs) are not evaluated and read 0.
    pub fn simulate(&self, design: &Design) -> Result<DesignRun, DesignError> {
        let (acfg, ccfg) = self.sections(design);
        let actuators = ActuatorSet::from_config(&acfg).map_err(|e| e.within("actuators"))?;
        let infos = actuators.infos();
        let controller = ccfg.build(&infos).map_err(|e| e.within("controller"))?;
        let (rho, u) = (self.db.rho_kg_m3, self.db.speed_mps);
        let terms = actuators.linear_terms(rho, u);
        let plant = plant_with_lift_terms(&self.hull_plant, &terms)
            .map_err(|e| DesignError::Response(e.to_string()))?;
        let mut waves = self.waves.clone();
        add_orbital_forcing(&mut waves, &self.field, &actuators, rho, u);
        let q = 0.5 * rho * u * u;
        let acts = actuators
            .actuators()
            .iter()
            .map(|a| {
                let (area, ar) = match a.surface() {
                    Surface::TFoil(f) => (f.area_m2, f.aspect_ratio),
                    Surface::TrimTab(t) => (t.area_m2, self.tab_aspect_ratio.unwrap_or(0.0)),
                };
                let den = q * area * std::f64::consts::PI * SPAN_EFFICIENCY * ar;
                ActuatorWatch {
                    kind: a.info().kind,
                    bias_rad: a.servo().limits().bias_rad,
                    lift: a.lift_constants(rho, u),
                    induced_den: if den > 0.0 && den.is_finite() {
                        den
                    } else {
                        0.0
                    },
                    beyond: 0,
                    lift_sq: 0.0,
                }
            })
            .collect();
        let mut hook = ClosedLoop::new(
            actuators,
            controller,
            rho,
            u,
            self.run.dt_s,
            self.run.ramp_s,
            Some(&self.field),
            None,
        )
        .map_err(|e| DesignError::Response(e.to_string()))?;
        hook.set_measure_accelerations(controller_uses_accelerations(&ccfg));
        let cfg = SimConfig {
            dt_s: self.run.dt_s,
            duration_s: self.run.duration_s,
            method: self.run.method,
            ramp_s: self.run.ramp_s,
            record_every: 1,
            initial_state: vec![],
            divergence_factor: 1e6,
            max_pitch_rad: crate::sim::MAX_PITCH_RAD,
        };
        let mut sim = Simulation::new(plant, &waves, cfg)
            .map_err(|e| DesignError::Response(e.to_string()))?;
        let mut mcfg = MetricsConfig::new(self.run.dt_s, infos);
        mcfg.start_time_s = self.run.ramp_s;
        mcfg.g = self.g_m_s2;
        mcfg.exposure_s = self.exposure_s;
        let mcfg = match &self.full_scale {
            Some(f) => f.metrics_config(mcfg),
            None => mcfg,
        };
        let mut obs = DesignObserver {
            metrics: FullScale::new(MetricsAccumulator::new(mcfg), self.full_scale),
            detail: if self.heave_pitch_only {
                SampleDetail::HeavePitch
            } else {
                SampleDetail::Metrics
            },
            acts,
            start_s: self.run.ramp_s,
            tfoil_max_rad: self.limits.tfoil_max_deg.to_radians(),
            tab_max_rad: self.limits.tab_max_deg.to_radians(),
            tfoil_peak: 0.0,
            tab_peak: 0.0,
            recorded: 0,
        };
        let summary = sim
            .run_with(&mut hook, &mut obs)
            .map_err(|e| DesignError::Response(e.to_string()))?;
        let n = obs.recorded.max(1) as f64;
        let worst = |kind: ActuatorKind| {
            obs.acts
                .iter()
                .filter(|a| a.kind == kind)
                .map(|a| a.beyond as f64 / n)
                .fold(0.0, f64::max)
        };
        let induced = obs
            .acts
            .iter()
            .filter(|a| a.induced_den > 0.0)
            .map(|a| a.lift_sq / n / a.induced_den)
            .fold(0.0, |x, y| x + y);
        Ok(DesignRun {
            metrics: obs.metrics.inner.summary(),
            tfoil_peak_command_deg: obs.tfoil_peak.to_degrees(),
            tab_peak_deviation_deg: obs.tab_peak.to_degrees(),
            tfoil_saturation_fraction: worst(ActuatorKind::Tfoil),
            tab_saturation_fraction: worst(ActuatorKind::Trimtab),
            induced_drag_n: induced,
            steps: summary.steps,
        })
    }
}

impl MotionEvaluator for TimeDomainEvaluator {
    fn id(&self) -> String {
        self.id.clone()
    }

    fn response(&self, design: &Design) -> Result<Response, DesignError> {
        let r = self.simulate(design)?;
        let rich = |v: f64| if self.heave_pitch_only { f64::NAN } else { v };
        Ok(Response {
            heave: r.metrics.heave_rms_m,
            pitch: r.metrics.pitch_rms_deg,
            bow_acceleration: rich(r.metrics.accel_bow_rms_mps2),
            tfoil_peak_deg: r.tfoil_peak_command_deg,
            tab_peak_deg: r.tab_peak_deviation_deg,
            tfoil_saturation_fraction: r.tfoil_saturation_fraction,
            tab_saturation_fraction: r.tab_saturation_fraction,
            induced_drag_n: r.induced_drag_n,
            msi_percent: rich(r.metrics.msi_bow_percent),
            msi_iso_percent: rich(r.metrics.msi_iso_bow_percent),
            ..Response::default()
        })
    }

    fn database(&self) -> &HydroDatabase {
        &self.db
    }

    fn tab_x_m(&self) -> f64 {
        self.tab_x_m
    }

    fn is_irregular(&self) -> bool {
        true
    }
    fn limits(&self) -> Limits {
        self.limits
    }
}

/// Which evaluator scores the designs (the `--evaluator` choice of `ridecontrol optimize`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EvaluatorChoice {
    /// Simulate every design ([`TimeDomainEvaluator`]).
    TimeDomain,
    /// Exact linear steady state ([`crate::design::FrequencyDomainEvaluator`]).
    FrequencyDomain,
}

impl EvaluatorChoice {
    /// `time-domain` or `frequency-domain`.
    pub fn name(self) -> &'static str {
        match self {
            Self::TimeDomain => "time-domain",
            Self::FrequencyDomain => "frequency-domain",
        }
    }
}

/// Either evaluator behind one type, so one [`crate::design::RideControlProblem`] type serves
/// both choices.
pub enum AnyEvaluator {
    /// The frequency-domain evaluator.
    FrequencyDomain(Box<super::problem::FrequencyDomainEvaluator>),
    /// The time-domain evaluator.
    TimeDomain(Box<TimeDomainEvaluator>),
    /// Time-domain evaluators of the conditions of an operational profile.
    Profile(Box<super::profile::ProfileEvaluator>),
}

impl AnyEvaluator {
    /// Which one this is.
    pub fn choice(&self) -> EvaluatorChoice {
        match self {
            Self::FrequencyDomain(_) => EvaluatorChoice::FrequencyDomain,
            Self::TimeDomain(_) | Self::Profile(_) => EvaluatorChoice::TimeDomain,
        }
    }

    /// Whether the objectives are RMS values (the time-domain evaluator always gives RMS
    /// values of its run sea).
    pub fn is_irregular(&self) -> bool {
        match self {
            Self::FrequencyDomain(e) => e.is_irregular(),
            Self::TimeDomain(_) | Self::Profile(_) => true,
        }
    }
}

impl MotionEvaluator for AnyEvaluator {
    fn id(&self) -> String {
        match self {
            Self::FrequencyDomain(e) => e.id(),
            Self::TimeDomain(e) => e.id(),
            Self::Profile(e) => e.id(),
        }
    }
    fn response(&self, design: &Design) -> Result<Response, DesignError> {
        match self {
            Self::FrequencyDomain(e) => e.response(design),
            Self::TimeDomain(e) => e.response(design),
            Self::Profile(e) => e.response(design),
        }
    }
    fn database(&self) -> &HydroDatabase {
        match self {
            Self::FrequencyDomain(e) => e.database(),
            Self::TimeDomain(e) => e.database(),
            Self::Profile(e) => e.database(),
        }
    }
    fn tab_x_m(&self) -> f64 {
        match self {
            Self::FrequencyDomain(e) => e.tab_x_m(),
            Self::TimeDomain(e) => e.tab_x_m(),
            Self::Profile(e) => e.tab_x_m(),
        }
    }
    fn is_irregular(&self) -> bool {
        AnyEvaluator::is_irregular(self)
    }
    fn limits(&self) -> Limits {
        match self {
            Self::FrequencyDomain(e) => e.limits(),
            Self::TimeDomain(e) => e.limits(),
            Self::Profile(e) => e.limits(),
        }
    }
    fn databases(&self) -> Vec<&HydroDatabase> {
        match self {
            Self::Profile(e) => e.databases(),
            _ => vec![self.database()],
        }
    }
    fn condition_responses(
        &self,
        design: &Design,
    ) -> Result<Vec<super::problem::ConditionResponse<'_>>, DesignError> {
        match self {
            Self::Profile(e) => e.condition_responses(design),
            _ => Ok(vec![super::problem::ConditionResponse {
                weight: 1.0,
                response: self.response(design)?,
                database: self.database(),
            }]),
        }
    }
}
