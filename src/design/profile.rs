//! # Operational-profile (robust) design
//!
//! [`ProfileEvaluator`] judges a design in several operating conditions (the scenario's
//! `design.conditions`: speed, sea, heading, seeds, weight), each a [`TimeDomainEvaluator`]
//! of its own with its own hydrodynamic database (at the condition's speed and heading),
//! sea realisation and hull plant, all built once when the evaluator is set up
//! ([`crate::design::setup::DesignSetup`]). A design's response in a condition is the mean
//! over the condition's seeds of the time-domain responses (for one seed, that seed's
//! response bit for bit, which is what `ridecontrol run` gives on the condition's scenario,
//! [`crate::design::setup::DesignSetup::condition_scenario`]); the problem
//! ([`crate::design::RideControlProblem`]) then combines the conditions: objectives by the
//! weighted mean `Σ w_c f_c / Σ w_c` or the worst condition ([`crate::design::Aggregate`]),
//! constraints by their worst condition (they must hold in every one), stability on every
//! condition's database.
//!
//! Every sub-evaluator is a pure function of the design, so the combined result does not
//! depend on the thread count.

use super::problem::{ConditionResponse, Design, DesignError, Limits, MotionEvaluator, Response};
use super::time_domain::TimeDomainEvaluator;
use crate::hydro::HydroDatabase;

/// One condition: its label, weight and one evaluator per seed.
pub struct ProfileCondition {
    /// Label for tables.
    pub name: String,
    /// Weight (≥ 0).
    pub weight: f64,
    /// One evaluator per seed (same database, plant template and sea spectrum).
    pub seeds: Vec<TimeDomainEvaluator>,
}

/// Scores a design in every condition of an operational profile (see the module docs).
pub struct ProfileEvaluator {
    conditions: Vec<ProfileCondition>,
    id: String,
}

impl ProfileEvaluator {
    /// From the conditions (at least one, each with at least one seed).
    pub fn new(conditions: Vec<ProfileCondition>) -> Result<Self, DesignError> {
        if conditions.is_empty() || conditions.iter().any(|c| c.seeds.is_empty()) {
            return Err(crate::error::InvalidInput::new(
                "design.conditions",
                "[]",
                "at least one condition with at least one seed",
            )
            .into());
        }
        let id = conditions
            .iter()
            .map(|c| {
                let seeds: Vec<String> = c.seeds.iter().map(|e| e.id()).collect();
                format!("{}:w={}:[{}]", c.name, c.weight, seeds.join("|"))
            })
            .collect::<Vec<_>>()
            .join(";");
        Ok(Self {
            conditions,
            id: format!("profile;{id}"),
        })
    }

    /// The conditions.
    pub fn conditions(&self) -> &[ProfileCondition] {
        &self.conditions
    }

    /// The response of `design` in condition `c`: the mean over its seeds of each field
    /// (the saturation fractions too: the fraction over all the seeds' records), the angle
    /// peaks the largest; one seed: its response unchanged.
    pub fn condition_response(&self, c: usize, design: &Design) -> Result<Response, DesignError> {
        let cond = &self.conditions[c];
        let rs: Vec<Response> = cond
            .seeds
            .iter()
            .map(|e| e.response(design))
            .collect::<Result<_, _>>()?;
        if rs.len() == 1 {
            return Ok(rs[0]);
        }
        let n = rs.len() as f64;
        let mean = |get: &dyn Fn(&Response) -> f64| rs.iter().map(get).fold(0.0, |a, b| a + b) / n;
        let max = |get: &dyn Fn(&Response) -> f64| rs.iter().map(get).fold(0.0, f64::max);
        Ok(Response {
            heave: mean(&|r| r.heave),
            pitch: mean(&|r| r.pitch),
            bow_acceleration: mean(&|r| r.bow_acceleration),
            tfoil_peak_deg: max(&|r| r.tfoil_peak_deg),
            tab_peak_deg: max(&|r| r.tab_peak_deg),
            msi_percent: mean(&|r| r.msi_percent),
            msi_iso_percent: mean(&|r| r.msi_iso_percent),
            appendage_drag_n: mean(&|r| r.appendage_drag_n),
            induced_drag_n: mean(&|r| r.induced_drag_n),
            tfoil_saturation_fraction: mean(&|r| r.tfoil_saturation_fraction),
            tab_saturation_fraction: mean(&|r| r.tab_saturation_fraction),
        })
    }
}

impl MotionEvaluator for ProfileEvaluator {
    fn id(&self) -> String {
        self.id.clone()
    }

    /// The weighted mean over the conditions of each field (peaks and fractions: the worst);
    /// the problem combines the conditions itself through
    /// [`MotionEvaluator::condition_responses`].
    fn response(&self, design: &Design) -> Result<Response, DesignError> {
        let rs = self.condition_responses(design)?;
        let w: f64 = rs.iter().map(|r| r.weight).sum();
        let mean = |get: &dyn Fn(&Response) -> f64| {
            rs.iter()
                .map(|r| r.weight * get(&r.response))
                .fold(0.0, |a, b| a + b)
                / w
        };
        let max = |get: &dyn Fn(&Response) -> f64| {
            rs.iter().map(|r| get(&r.response)).fold(0.0, f64::max)
        };
        Ok(Response {
            heave: mean(&|r| r.heave),
            pitch: mean(&|r| r.pitch),
            bow_acceleration: mean(&|r| r.bow_acceleration),
            tfoil_peak_deg: max(&|r| r.tfoil_peak_deg),
            tab_peak_deg: max(&|r| r.tab_peak_deg),
            msi_percent: mean(&|r| r.msi_percent),
            msi_iso_percent: mean(&|r| r.msi_iso_percent),
            appendage_drag_n: mean(&|r| r.appendage_drag_n),
            induced_drag_n: mean(&|r| r.induced_drag_n),
            tfoil_saturation_fraction: max(&|r| r.tfoil_saturation_fraction),
            tab_saturation_fraction: max(&|r| r.tab_saturation_fraction),
        })
    }

    fn database(&self) -> &HydroDatabase {
        self.conditions[0].seeds[0].database()
    }

    fn tab_x_m(&self) -> f64 {
        self.conditions[0].seeds[0].tab_x_m()
    }

    fn is_irregular(&self) -> bool {
        true
    }
    fn limits(&self) -> Limits {
        self.conditions[0].seeds[0].limits()
    }

    fn databases(&self) -> Vec<&HydroDatabase> {
        self.conditions
            .iter()
            .map(|c| c.seeds[0].database())
            .collect()
    }

    fn condition_responses(
        &self,
        design: &Design,
    ) -> Result<Vec<ConditionResponse<'_>>, DesignError> {
        (0..self.conditions.len())
            .map(|c| {
                Ok(ConditionResponse {
                    weight: self.conditions[c].weight,
                    response: self.condition_response(c, design)?,
                    database: self.conditions[c].seeds[0].database(),
                })
            })
            .collect()
    }
}
