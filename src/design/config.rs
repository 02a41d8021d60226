//! The `design` section of a scenario file: the sea the designs are judged in, objectives,
//! bounds, limits, the controller and (after tuning or optimisation) the selected design.

use super::drag::DragModel;
use super::problem::{ControllerGains, Design, DesignBounds, Limits, Objective, SeaSpec};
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
