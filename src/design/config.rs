//! The `design` section of a scenario file: the sea the designs are judged in, objectives,
//! bounds, limits, the controller and (after tuning or optimisation) the selected design.

use super::drag::DragModel;
use super::problem::{
    Aggregate, ControllerGains, Design, DesignBounds, Limits, Objective, SeaSpec,
};
use crate::error::InvalidInput;
use serde::{Deserialize, Serialize};

/// The `design` section (all fields optional except `sea`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSection {
    /// The sea every design is evaluated in.
    pub sea: SeaSpec,
    /// Objective names (default `["heave", "pitch"]`).
    #[serde(default = "default_objectives")]
    pub objectives: Vec<String>,
    /// Decision-variable bounds.
    #[serde(default)]
    pub bounds: DesignBounds,
    /// Angle limits.
    #[serde(default)]
    pub limits: Limits,
    /// Trim-tab centre of lift \[m\] (default: the transom).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tab_x_m: Option<f64>,
    /// Controller gains of every design (the start of tuning and co-design).
    #[serde(default)]
    pub controller: ControllerGains,
    /// A precomputed hydrodynamic database (relative to the scenario file) instead of
    /// building it from the hull.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub database_file: Option<String>,
    /// Exposure time of the ISO 2631 MSI objective `msi_iso` \[s\] (default 7200: the 2 h of
    /// O'Hanlon-McCauley, whose `msi` objective is defined for 2 h only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exposure_s: Option<f64>,
    /// Parameters of the appendage-drag estimate (the `appendage_drag` objective; default
    /// seawater at 15 °C and 12 %-thick sections, [`DragModel`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<DragModel>,
    /// The selected design (written by `optimize` and `tune`; used by `tune`, `compare`,
    /// `stability`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub selected: Option<Design>,
    /// Optimise the four rate gains together with the layout (co-design; `optimize
    /// --co-design` / `--fixed-gains` override it). Default false: every design flies
    /// `controller`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub co_design: bool,
    /// Where the co-design gain bounds come from: `"physical"` (default: from the design
    /// sea, [`GainBoundsRule::Physical`]) or `"explicit"` (`bounds.gains`).
    #[serde(default, skip_serializing_if = "GainBoundsRule::is_default")]
    pub gain_bounds: GainBoundsRule,
    /// The multiple of the naked hull's RMS feedback signal at which a gain on its physical
    /// bound commands the angle limit (default 1: far beyond the 3σ sizing rule, so the
    /// saturation constraints, not the box, limit the gains).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gain_bound_sigma: Option<f64>,
    /// The operational profile: the conditions every design is judged in (absent: the one
    /// condition of the scenario's own speed, heading, sea and seed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conditions: Option<Vec<Condition>>,
    /// How the conditions' objectives combine: `"mean"` (weighted, default) or `"worst"`.
    #[serde(default, skip_serializing_if = "is_mean")]
    pub aggregate: Aggregate,
    /// Report the objectives at full scale by Froude scaling (needs the hull file's
    /// `froude_scale`); default false: the scenario's own scale.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub full_scale: bool,
}

fn is_mean(a: &Aggregate) -> bool {
    *a == Aggregate::Mean
}

/// The rule for the co-design gain bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GainBoundsRule {
    /// Each gain from 0 to the value at which the surface's command reaches its angle limit
    /// (T-foil `tfoil_max_deg`, tab `min(tab_bias_deg, tab_max_deg − tab_bias_deg)`) when
    /// its feedback signal is `gain_bound_sigma` times its RMS on the naked hull in the
    /// design sea (frequency domain): `k_max = δ_max / (sigma · σ_signal)`, with the signs
    /// of the default bounds (T-foil gains ≥ 0, tab pitch gain ≤ 0, tab heave gain ≥ 0).
    #[default]
    Physical,
    /// `bounds.gains` as written.
    Explicit,
}

impl GainBoundsRule {
    fn is_default(&self) -> bool {
        *self == GainBoundsRule::default()
    }
}

/// One operating condition of an operational profile (`design.conditions[i]`); every field
/// but `weight` defaults to the scenario's own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// A label for tables (default `condition <i>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Forward speed (same layout as the top-level `speed`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<crate::scenario::SpeedSpec>,
    /// Wave heading β \[deg\] (180 = head seas); the sea's heading follows it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
    /// The sea (same layout as the top-level `sea`: P-M with Hs, ITTC/JONSWAP with Hs and
    /// Tp, ...); its `heading_deg` is set to the condition's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sea: Option<crate::waves::SeaConfig>,
    /// Wave seeds (default: `simulation.seed`); the condition's result is the mean over
    /// them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<Vec<u64>>,
    /// Weight (≥ 0; the weights must sum to a positive number): e.g. the fraction of the
    /// operating time spent in the condition.
    pub weight: f64,
}

fn default_objectives() -> Vec<String> {
    vec!["heave".into(), "pitch".into()]
}

impl DesignSection {
    /// Check everything that does not need the hydrodynamic database: objectives, bounds
    /// (within `(0, bow_x_m]` for l_T), limits, the sea's values, `tab_x_m` in
    /// `[x_transom_m, 0]`, the selected design. Errors name the full `design.…` path.
    pub fn validate(&self, x_transom_m: f64, bow_x_m: f64) -> Result<(), InvalidInput> {
        self.objectives()?;
        self.bounds.validate(bow_x_m)?;
        self.limits.validate()?;
        self.sea.validate()?;
        if let Some(x) = self.tab_x_m {
            if !(x.is_finite() && x >= x_transom_m && x <= 0.0) {
                return Err(InvalidInput::new(
                    "design.tab_x_m",
                    x,
                    format!("in [{x_transom_m:.4}, 0] (transom to LCG)"),
                ));
            }
        }
        if let Some(d) = &self.selected {
            d.validate("design.selected", bow_x_m)?;
        }
        if let Some(d) = &self.drag {
            d.validate()?;
        }
        if let Some(sigma) = self.gain_bound_sigma {
            if !(sigma.is_finite() && sigma > 0.0) {
                return Err(InvalidInput::new(
                    "design.gain_bound_sigma",
                    sigma,
                    "a finite number > 0",
                ));
            }
        }
        if let Some(c) = &self.conditions {
            validate_conditions(c)?;
        }
        if self
            .exposure_s
            .is_some_and(|t| !(t.is_finite() && (1.0..=1e6).contains(&t)))
        {
            return Err(InvalidInput::new(
                "design.exposure_s",
                self.exposure_s.unwrap_or_default(),
                "a duration in [1, 1e6] s (motion-sickness exposure; 2 h = 7200 s typical)",
            ));
        }
        Ok(())
    }

    /// The parsed objectives; an unknown name is an error naming it.
    pub fn objectives(&self) -> Result<Vec<Objective>, InvalidInput> {
        if self.objectives.is_empty() {
            return Err(InvalidInput::new(
                "design.objectives",
                "[]",
                "at least one objective",
            ));
        }
        let mut out: Vec<Objective> = Vec::new();
        for n in &self.objectives {
            let o = Objective::parse(n)?;
            if out.contains(&o) {
                return Err(InvalidInput::new(
                    "design.objectives",
                    format!("\"{n}\" twice"),
                    "distinct objectives",
                ));
            }
            out.push(o);
        }
        Ok(out)
    }
}

/// Check the list of conditions: at least one, weights finite and ≥ 0 with a positive sum,
/// seeds non-empty when given, headings in [−360, 360]. (Each condition's speed and sea are
/// checked when its scenario is built, naming `design.conditions[i]`.)
pub fn validate_conditions(c: &[Condition]) -> Result<(), InvalidInput> {
    if c.is_empty() {
        return Err(InvalidInput::new(
            "design.conditions",
            "[]",
            "at least one condition (or no `conditions` field: the scenario's own)",
        ));
    }
    let mut sum = 0.0;
    for (i, k) in c.iter().enumerate() {
        if !(k.weight.is_finite() && k.weight >= 0.0) {
            return Err(InvalidInput::new(
                format!("design.conditions[{i}].weight"),
                k.weight,
                "a finite weight >= 0",
            ));
        }
        sum += k.weight;
        if k.seeds.as_ref().is_some_and(|s| s.is_empty()) {
            return Err(InvalidInput::new(
                format!("design.conditions[{i}].seeds"),
                "[]",
                "at least one seed (or no `seeds`: simulation.seed)",
            ));
        }
        if let Some(h) = k.heading_deg {
            if !(h.is_finite() && (-360.0..=360.0).contains(&h)) {
                return Err(InvalidInput::new(
                    format!("design.conditions[{i}].heading_deg"),
                    h,
                    "in [-360, 360] deg",
                ));
            }
        }
    }
    if !(sum > 0.0 && sum.is_finite()) {
        return Err(InvalidInput::new(
            "design.conditions.weight",
            sum,
            "weights summing to a finite number > 0",
        ));
    }
    Ok(())
}
