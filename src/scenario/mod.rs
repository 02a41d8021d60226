//! # Scenario files
//!
//! The JSON scenario layout ([`ScenarioFile`], read with `deny_unknown_fields`) and its
//! validation, once, into typed SI values ([`Scenario`]). Errors are
//! [`InvalidInput`]s naming the dotted field path, the value and the
//! accepted range.
//!
//! ```json
//! { "name": "wpc_fn04_head",
//!   "vessel": { "hull_file": "hulls/wpc_model.json" },
//!   "speed": { "froude": 0.4 },
//!   "heading_deg": 180.0,
//!   "water": { "rho_kg_m3": 1000.0 },
//!   "hydro": { "stations": 41, "panels_per_side": 16, "frequencies": 40, "interaction": "auto" } }
//! ```
//!
//! - `vessel`: exactly one of `hull_file` (path **relative to the scenario file**) or `hull`
//!   (an inline hull, same layout as a hull file, e.g. a parametric Wigley form);
//!   `spacing_m` overrides the hull's centre spacing; `mass_kg`, `lcg_m` (forward of the aft
//!   end of the waterline) and `kyy_m` (about the LCG) override the hull file's values, which
//!   default to the displaced mass, the LCB and 0.25 L (a usual value for fast ships,
//!   DELFT 372: 0.253 L).
//! - `speed`: exactly one of `froude` (on the waterline length), `speed_mps`, `speed_kn`.
//! - `heading_deg`: wave heading β, 180 = head seas.
//! - `water`: `rho_kg_m3`, optional `g_m_s2` (default 9.81).
//! - `hydro` (optional): strip settings, see [`HydroSpec`].
//!
//! Later stages add optional top-level sections to [`ScenarioFile`] as `Option` fields, so
//! existing files stay valid: `sea`, `actuators`, `controller`, `simulation` (the time-domain
//! run, [`run`]) and `design` (the design search, [`crate::design::DesignSection`]). One file
//! format carries everything: a design scenario, the paper's cases and the scenario written by
//! `optimize`/`tune` all run with `ridecontrol run`.
//!
//! ## Area convention
//!
//! The design variables A_T and A_F (`design.bounds.at_m2`, `design.selected.at_m2`, ...) are
//! the **total** planform areas of the T-foils and of the trim tabs, both demihulls together:
//! the area in the one lift term of Zhu & Ma's whole-ship equations (Eq. 8-10). The
//! `actuators` section describes the physical surfaces, one per demihull, and names the area of
//! **one** of them `area_per_foil_m2`; total = `demihulls` × per foil
//! ([`crate::actuators::ActuatorsConfig::total_areas_m2`]).

pub mod load;
pub mod run;
pub mod session;
pub mod tunable;

use crate::error::{in_range, InvalidInput};
use crate::hull::{Hull, HullFile, Hydrostatics};
use crate::limits::{
    FROUDE, GRAVITY_M_S2, KYY_OVER_LENGTH, MASS_OVER_DISPLACEMENT, SPEED_KN, SPEED_MPS,
    WATER_DENSITY_KG_M3, WAVE_FREQUENCY_RAD_S,
};
use crate::units;
use serde::{Deserialize, Serialize};

/// The top level of a scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Scenario name.
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub notes: String,
    /// The vessel.
    pub vessel: VesselSpec,
    /// Forward speed.
    pub speed: SpeedSpec,
    /// Wave heading β \[deg\], 180 = head seas.
    pub heading_deg: f64,
    /// Water properties.
    pub water: WaterSpec,
    /// Strip-theory settings (defaults when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hydro: Option<HydroSpec>,
    /// Sea state for time-domain runs (see [`run`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sea: Option<crate::waves::SeaConfig>,
    /// Ride-control actuators (absent: naked hull).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuators: Option<crate::actuators::ActuatorsConfig>,
    /// Controller (absent: passive).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<crate::control::ControllerConfig>,
    /// Simulation settings for time-domain runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulation: Option<run::SimulationSpec>,
    /// Design search settings of `tune`, `optimize`, `compare` and `stability` (sea the
    /// designs are judged in, objectives, bounds, limits, controller, selected design); `run`
    /// validates it and otherwise ignores it (it runs the `actuators` and `controller`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design: Option<crate::design::DesignSection>,
}

/// `vessel` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VesselSpec {
    /// Hull file, relative to the scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hull_file: Option<String>,
    /// Inline hull (same layout as a hull file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hull: Option<HullFile>,
    /// Demihull centre spacing override \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing_m: Option<f64>,
    /// Mass override \[kg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// LCG override, forward of the aft end of the waterline \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lcg_m: Option<f64>,
    /// Pitch radius of gyration about the LCG override \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kyy_m: Option<f64>,
}

/// `speed` section: exactly one field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedSpec {
    /// Froude number on the waterline length.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub froude: Option<f64>,
    /// Speed [m/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mps: Option<f64>,
    /// Speed \[kn\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_kn: Option<f64>,
}

/// `water` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaterSpec {
    /// Density [kg/m³] (1000 fresh, 1025 sea water).
    pub rho_kg_m3: f64,
    /// Gravity [m/s²] (default 9.81).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub g_m_s2: Option<f64>,
}

/// `hydro` section: the provider and its settings; every field optional.
///
/// `method` picks the provider: `"strip"` (strip theory, Frank sections + STF), `"2.5d"`
/// (2.5-D high-speed theory, head seas, resolution in `highspeed`) or `"auto"` (default when
/// absent: 2.5-D in head seas (within 1°) at Fn ≥ 0.4 on a hull whose bow section area is at
/// most 5 % of the largest, strip theory otherwise; see [`crate::hydro::method`]).
/// `interaction` is a strip-theory setting: the 2.5-D march contains the interaction (the
/// waves of one demihull reach the other only downstream), so an explicit `interaction`
/// with `"method": "2.5d"` is an error naming both fields, and with `"auto"` resolving to
/// 2.5-D it is unused (the printed method line says so). `stations`, `panels_per_side` and
/// `radiation_frequencies` are strip-theory resolution too (2.5-D takes the count of extra
/// radiation frequencies for its at-speed grid); the wave frequencies serve both.
///
/// ```json
/// "hydro": { "method": "2.5d", "frequencies": 60, "highspeed": { "body_panels_per_side": 24 } }
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydroSpec {
    /// Provider: `"strip"`, `"2.5d"` or `"auto"` (default when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<MethodSpec>,
    /// Resolution of the 2.5-D provider (defaults: the converged resolution of its
    /// convergence study), validated with [`HighSpeedSettings::validate`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub highspeed: Option<HighSpeedSettings>,
    /// Number of stations from transom to bow, 5..=401 (default 41).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stations: Option<usize>,
    /// Panels per side of each demihull section, 4..=128 (default 16).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub panels_per_side: Option<usize>,
    /// Number of wave frequencies, 2..=2000 (default 40).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequencies: Option<usize>,
    /// Lowest wave frequency [rad/s] (default: λ = 6 L).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_min_rad_s: Option<f64>,
    /// Highest wave frequency [rad/s] (default: λ = 0.3 L).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_max_rad_s: Option<f64>,
    /// Number of extra zero-speed radiation frequencies for time-domain fits, outside the
    /// encounter range (half below it, down to 0.05·min|ω_e|, half above, up to 4·max|ω_e|;
    /// the upper tail stops early where B(ω) has decayed to 1% of its peak or the panels no
    /// longer resolve the waves); the grid also holds every encounter frequency. 2..=2000
    /// (default 48). (The library also takes 0 in [`HydroSettings`]: no zero-speed grid, a
    /// database for the frequency domain only, as `ridecontrol rao` builds.)
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radiation_frequencies: Option<usize>,
    /// Twin-hull interaction in the 2-D sections: `true` (default when absent: both
    /// demihulls in one section problem), `false` (2 × demihull) or `"auto"` (coupled only
    /// when the gap standing wave is realised within the passage time L/U, see
    /// [`crate::hydro::interaction`]; 2 × demihull at the WPC's speeds). Ignored for a
    /// monohull.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interaction: Option<InteractionSpec>,
}

/// The `hydro.interaction` setting: a fixed choice or the speed criterion. Reads `true`,
/// `false` or `"auto"`; anything else is an error naming the three.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum InteractionSpec {
    /// `true`: coupled twin sections; `false`: 2 × demihull.
    Fixed(bool),
    /// `"auto"`: decided by [`crate::hydro::interaction_criterion`].
    Mode(InteractionMode),
}

/// Named modes of [`InteractionSpec`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InteractionMode {
    /// Coupled twin sections when at least [`crate::hydro::MIN_GAP_ROUND_TRIPS`] round trips
    /// of the gap fit in the passage time, else 2 × demihull.
    Auto,
}

impl<'de> Deserialize<'de> for InteractionSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = InteractionSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("true, false or \"auto\"")
            }
            fn visit_bool<E: serde::de::Error>(self, b: bool) -> Result<Self::Value, E> {
                Ok(InteractionSpec::Fixed(b))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                match v {
                    "auto" => Ok(InteractionSpec::Mode(InteractionMode::Auto)),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(v), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

impl From<bool> for InteractionSpec {
    fn from(b: bool) -> Self {
        InteractionSpec::Fixed(b)
    }
}

use crate::hydro::highspeed::HighSpeedSettings;
pub use crate::hydro::HydroSettings;
use crate::hydro::{HydroMethod, MethodCriterion, FORCED_MIN_FROUDE, HEAD_SEAS_TOLERANCE_DEG};

/// The `hydro.method` setting (and `--method` of the CLI): a provider, or the criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum MethodSpec {
    /// Strip theory.
    #[serde(rename = "strip")]
    Strip,
    /// 2.5-D high-speed theory.
    #[serde(rename = "2.5d")]
    HighSpeed,
    /// [`MethodCriterion::auto`].
    #[default]
    #[serde(rename = "auto")]
    Auto,
}

impl MethodSpec {
    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            MethodSpec::Strip => "strip",
            MethodSpec::HighSpeed => "2.5d",
            MethodSpec::Auto => "auto",
        }
    }
}

impl std::str::FromStr for MethodSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "strip" => Ok(MethodSpec::Strip),
            "2.5d" | "2.5D" => Ok(MethodSpec::HighSpeed),
            "auto" => Ok(MethodSpec::Auto),
            other => Err(format!(
                "\"{other}\": expected one of \"strip\", \"2.5d\", \"auto\""
            )),
        }
    }
}

/// Where a method choice came from (for messages).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MethodSource {
    /// `hydro.method` of the scenario file (or its default).
    File,
    /// The command line (`--method`), overriding the file.
    CommandLine,
}

/// Validated vessel: hull, mass properties and hydrostatics.
#[derive(Debug, Clone, PartialEq)]
pub struct Vessel {
    /// Hull geometry.
    pub hull: Hull,
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// LCG forward of the aft end of the waterline \[m\].
    pub lcg_m: f64,
    /// Pitch radius of gyration about the LCG \[m\].
    pub kyy_m: f64,
    /// Hydrostatics in the scenario's water.
    pub hydrostatics: Hydrostatics,
    /// Froude scale λ of the hull (full-size length / this hull's; the hull file's
    /// `froude_scale`), `None` when unknown.
    pub froude_scale: Option<f64>,
}

/// Validated water properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Water {
    /// Density [kg/m³].
    pub rho_kg_m3: f64,
    /// Gravity [m/s²].
    pub g_m_s2: f64,
}

/// A validated scenario (SI, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Vessel.
    pub vessel: Vessel,
    /// Forward speed U [m/s].
    pub speed_mps: f64,
    /// Heading β \[rad\].
    pub heading_rad: f64,
    /// Water.
    pub water: Water,
    /// Strip-theory settings.
    pub hydro: HydroSettings,
    /// The resolved provider.
    pub method: HydroMethod,
    /// Why (the `"auto"` criterion's numbers, and a note when a setting goes unused);
    /// `None` for a method given explicitly.
    pub method_reason: Option<String>,
    /// 2.5-D resolution (`hydro.highspeed`, validated).
    pub highspeed: HighSpeedSettings,
}

/// Where a validation error was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// In the scenario file itself.
    #[error("{0}")]
    Scenario(InvalidInput),
    /// In the hull file named by `vessel.hull_file`.
    #[error("{0}")]
    HullFile(InvalidInput),
}

impl ScenarioFile {
    /// The hull file path (relative to the scenario file) when the vessel names one.
    pub fn hull_file(&self) -> Option<&str> {
        self.vessel.hull_file.as_deref()
    }
}

fn hull_from_file(h: &HullFile, spacing: Option<f64>) -> Result<Hull, InvalidInput> {
    Hull::new(
        h.name.clone(),
        h.demihull.clone(),
        spacing.unwrap_or(h.spacing_m),
    )
}

impl Scenario {
    /// Validate a scenario file; `hull_file` is the parsed file named by `vessel.hull_file`
    /// (read by the caller), `None` for an inline hull.
    pub fn new(file: &ScenarioFile, hull_file: Option<&HullFile>) -> Result<Self, ScenarioError> {
        use ScenarioError::{HullFile as HF, Scenario as SC};
        let v = &file.vessel;
        if let Some(s) = v.spacing_m {
            if !(s.is_finite() && s >= 0.0) {
                return Err(SC(InvalidInput::new(
                    "vessel.spacing_m",
                    s,
                    "a finite number >= 0 (0 = monohull)",
                )));
            }
        }
        let hf: &HullFile = match (&v.hull_file, &v.hull, hull_file) {
            (Some(_), None, Some(h)) => h,
            (None, Some(h), _) => h,
            (Some(p), None, None) => {
                return Err(SC(InvalidInput::new(
                    "vessel.hull_file",
                    p,
                    "a readable hull file (not loaded)",
                )))
            }
            (Some(_), Some(_), _) => {
                return Err(SC(InvalidInput::new(
                    "vessel",
                    "both `hull_file` and `hull`",
                    "exactly one of `hull_file` or `hull`",
                )))
            }
            (None, None, _) => {
                return Err(SC(InvalidInput::new(
                    "vessel",
                    "neither `hull_file` nor `hull`",
                    "exactly one of `hull_file` or `hull`",
                )))
            }
        };
        let inline = v.hull.is_some();
        let wrap = |e: InvalidInput| {
            if inline {
                SC(e.within("vessel.hull"))
            } else {
                HF(e)
            }
        };
        let hull = match v.spacing_m {
            Some(s) => hull_from_file(hf, Some(s)).map_err(|e| {
                if e.field == "spacing_m" {
                    SC(e.within("vessel"))
                } else {
                    wrap(e)
                }
            })?,
            None => hull_from_file(hf, None).map_err(wrap)?,
        };
        if let Some(x) = hf.froude_scale {
            crate::error::positive("froude_scale", x).map_err(wrap)?;
        }
        let l = hull.length_m();
        if let Some(x) = hf.lcg_m {
            in_range("lcg_m", x, 0.0, l).map_err(wrap)?;
        }
        if let Some(k) = hf.kyy_m {
            KYY_OVER_LENGTH
                .check_relative("kyy_m", k, l, "L")
                .map_err(wrap)?;
        }

        let rho = WATER_DENSITY_KG_M3
            .check("water.rho_kg_m3", file.water.rho_kg_m3)
            .map_err(SC)?;
        let g = match file.water.g_m_s2 {
            Some(g) => GRAVITY_M_S2.check("water.g_m_s2", g).map_err(SC)?,
            None => units::G_M_S2,
        };
        let hs = hull.hydrostatics(rho, g);
        let displaced = hs.displacement_kg;
        let mass_check = |field: &str, m: f64| {
            MASS_OVER_DISPLACEMENT.check_relative(
                field,
                m,
                displaced,
                &format!("the displaced mass {displaced:.6e} kg"),
            )
        };
        if let Some(m) = hf.mass_kg {
            mass_check("mass_kg", m).map_err(wrap)?;
        }
        let mass = match v.mass_kg {
            Some(m) => mass_check("vessel.mass_kg", m).map_err(SC)?,
            None => hf.mass_kg.unwrap_or(displaced),
        };
        let lcg = match v.lcg_m {
            Some(x) => in_range("vessel.lcg_m", x, 0.0, l).map_err(SC)?,
            None => hf.lcg_m.unwrap_or(hs.lcb_m),
        };
        let kyy = match v.kyy_m {
            Some(k) => KYY_OVER_LENGTH
                .check_relative("vessel.kyy_m", k, l, "L")
                .map_err(SC)?,
            None => hf.kyy_m.unwrap_or(0.25 * l),
        };

        let sp = &file.speed;
        let given = [sp.froude, sp.speed_mps, sp.speed_kn]
            .iter()
            .filter(|x| x.is_some())
            .count();
        if given != 1 {
            return Err(SC(InvalidInput::new(
                "speed",
                format!("{given} of `froude`, `speed_mps`, `speed_kn`"),
                "exactly one of `froude`, `speed_mps`, `speed_kn`",
            )));
        }
        let speed = if let Some(f) = sp.froude {
            let u = units::speed_from_froude(FROUDE.check("speed.froude", f).map_err(SC)?, l, g);
            if u > SPEED_MPS.hi {
                return Err(SC(InvalidInput::new(
                    "speed.froude",
                    f,
                    format!(
                        "a Froude number giving at most {} m/s on this hull (here {u:.2} m/s): {}",
                        SPEED_MPS.hi, SPEED_MPS.meaning
                    ),
                )));
            }
            u
        } else if let Some(u) = sp.speed_mps {
            SPEED_MPS.check("speed.speed_mps", u).map_err(SC)?
        } else {
            let kn = sp.speed_kn.unwrap_or(0.0);
            units::knots_to_mps(SPEED_KN.check("speed.speed_kn", kn).map_err(SC)?)
        };
        let heading = units::deg_to_rad(
            in_range("heading_deg", file.heading_deg, -360.0, 360.0).map_err(SC)?,
        );

        let mut hydro = validate_hydro(file.hydro.as_ref(), l, g).map_err(SC)?;
        let spec = file.hydro.as_ref().and_then(|h| h.interaction);
        if spec == Some(InteractionSpec::Mode(InteractionMode::Auto)) {
            let crit = crate::hydro::interaction_criterion(
                l,
                hull.spacing_m,
                hull.max_waterline_beam_m(),
                speed,
                g,
            );
            hydro.interaction = crit.is_none_or(|c| c.realised);
            hydro.interaction_criterion = crit;
        }
        if let Some(d) = &file.design {
            d.validate(-lcg, l - lcg).map_err(SC)?;
        }
        let highspeed = file
            .hydro
            .as_ref()
            .and_then(|h| h.highspeed)
            .unwrap_or_default();
        highspeed.validate().map_err(|e| SC(highspeed_invalid(e)))?;
        let mut sc = Scenario {
            name: file.name.clone(),
            vessel: Vessel {
                hull,
                mass_kg: mass,
                lcg_m: lcg,
                kyy_m: kyy,
                hydrostatics: hs,
                froude_scale: hf.froude_scale,
            },
            speed_mps: speed,
            heading_rad: heading,
            water: Water {
                rho_kg_m3: rho,
                g_m_s2: g,
            },
            hydro,
            method: HydroMethod::Strip,
            method_reason: None,
            highspeed,
        };
        let spec = file
            .hydro
            .as_ref()
            .and_then(|h| h.method)
            .unwrap_or_default();
        sc.set_method(file, spec, MethodSource::File).map_err(SC)?;
        Ok(sc)
    }

    /// Resolve the provider `spec` for this scenario (read from `file`): `"auto"` by the
    /// criterion, a forced `"2.5d"` checked against the method's limits (head seas, a hull
    /// whose march can start, Fn ≥ [`FORCED_MIN_FROUDE`]) and, from the file, against an
    /// explicit `hydro.interaction`. From the command line an explicit `interaction` is
    /// noted as unused instead.
    pub fn set_method(
        &mut self,
        file: &ScenarioFile,
        spec: MethodSpec,
        source: MethodSource,
    ) -> Result<(), InvalidInput> {
        let crit = MethodCriterion::new(
            &self.vessel.hull,
            self.speed_mps,
            self.heading_rad,
            self.water.g_m_s2,
        );
        let method_field = match source {
            MethodSource::File => "`hydro.method` = \"2.5d\"",
            MethodSource::CommandLine => "`--method 2.5d`",
        };
        let interaction_given = file.hydro.as_ref().is_some_and(|h| h.interaction.is_some());
        let unused = "; hydro.interaction unused: the 2.5-D march contains the interaction";
        let (method, reason) =
            match spec {
                MethodSpec::Strip => (HydroMethod::Strip, None),
                MethodSpec::Auto => {
                    let (m, mut r) = crit.auto();
                    if m == HydroMethod::HighSpeed && interaction_given {
                        r.push_str(unused);
                    }
                    (m, Some(r))
                }
                MethodSpec::HighSpeed => {
                    if !crit.head_seas() {
                        return Err(InvalidInput::new(
                            "heading_deg",
                            file.heading_deg,
                            format!(
                                "180 (head seas, within {HEAD_SEAS_TOLERANCE_DEG} deg) with \
                             {method_field}: the 2.5-D solver supports head seas only (here \
                             {:.1} deg off); use \"strip\" or \"auto\"",
                                crit.heading_offset_deg
                            ),
                        ));
                    }
                    if !crit.bow_ok() {
                        let (field, value) = match file.hull_file() {
                            Some(p) => (
                                "vessel.hull_file",
                                format!("\"{p}\" (hull \"{}\")", self.vessel.hull.name),
                            ),
                            None => ("vessel.hull", format!("hull \"{}\"", self.vessel.hull.name)),
                        };
                        return Err(InvalidInput::new(
                            field,
                            value,
                            format!(
                                "a hull whose bow section area is at most {:.0} % of the largest \
                             with {method_field} (here {:.1} %): the 2.5-D march starts from \
                             calm water ahead of the bow; give the stem profile so the sections \
                             vanish at the forward end, or use \"strip\" or \"auto\"",
                                100.0 * crate::hydro::highspeed::MAX_BOW_AREA_RATIO,
                                100.0 * crit.bow_area_ratio
                            ),
                        ));
                    }
                    if crit.froude < FORCED_MIN_FROUDE - crate::hydro::method::FROUDE_ROUNDING {
                        let sp = &file.speed;
                        let (field, value) = if let Some(f) = sp.froude {
                            ("speed.froude", f)
                        } else if let Some(u) = sp.speed_mps {
                            ("speed.speed_mps", u)
                        } else {
                            ("speed.speed_kn", sp.speed_kn.unwrap_or(0.0))
                        };
                        return Err(InvalidInput::new(
                            field,
                            value,
                            format!(
                                "a speed giving Fn >= {FORCED_MIN_FROUDE} with {method_field} \
                             (here Fn {:.3}): below it the waves run ahead of the ship over \
                             the whole encounter band, which the 2.5-D march (no upstream \
                             influence) cannot represent; use \"strip\" or \"auto\"",
                                crit.froude
                            ),
                        ));
                    }
                    if interaction_given {
                        match source {
                            MethodSource::File => return Err(InvalidInput::new(
                                "hydro.interaction",
                                "given",
                                "absent with `hydro.method` = \"2.5d\": `hydro.interaction` is \
                                 a strip-theory setting (the 2.5-D march contains the \
                                 interaction: one demihull's waves reach the other only \
                                 downstream)",
                            )),
                            MethodSource::CommandLine => (
                                HydroMethod::HighSpeed,
                                Some(
                                    "--method 2.5d; hydro.interaction unused: the 2.5-D march \
                                 contains the interaction"
                                        .to_string(),
                                ),
                            ),
                        }
                    } else {
                        (HydroMethod::HighSpeed, None)
                    }
                }
            };
        self.method = method;
        self.method_reason = reason;
        Ok(())
    }

    /// Froude number on the waterline length.
    pub fn froude(&self) -> f64 {
        units::froude(
            self.speed_mps,
            self.vessel.hull.length_m(),
            self.water.g_m_s2,
        )
    }

    /// What the hydrodynamic providers need of this scenario ([`crate::hydro::HydroInput`]).
    pub fn hydro_input(&self) -> crate::hydro::HydroInput {
        crate::hydro::HydroInput {
            hull: self.vessel.hull.clone(),
            mass_kg: self.vessel.mass_kg,
            lcg_m: self.vessel.lcg_m,
            kyy_m: self.vessel.kyy_m,
            speed_mps: self.speed_mps,
            heading_rad: self.heading_rad,
            rho_kg_m3: self.water.rho_kg_m3,
            g_m_s2: self.water.g_m_s2,
            settings: self.hydro.clone(),
            method: self.method,
            method_reason: self.method_reason.clone(),
            highspeed: self.highspeed,
        }
    }
}

/// A 2.5-D settings error as an error of the scenario's `hydro.highspeed` section.
fn highspeed_invalid(e: crate::hydro::highspeed::HighSpeedError) -> InvalidInput {
    match e {
        crate::hydro::highspeed::HighSpeedError::Invalid {
            field,
            value,
            expected,
        } => InvalidInput::new(
            format!(
                "hydro.highspeed.{}",
                field.strip_prefix("settings.").unwrap_or(&field)
            ),
            value,
            expected,
        ),
        other => InvalidInput::new("hydro.highspeed", "given", other.to_string()),
    }
}

fn count(
    field: &str,
    v: Option<usize>,
    default: usize,
    lo: usize,
    hi: usize,
) -> Result<usize, InvalidInput> {
    let n = v.unwrap_or(default);
    if n < lo || n > hi {
        return Err(InvalidInput::new(
            field,
            n,
            format!("an integer in [{lo}, {hi}]"),
        ));
    }
    Ok(n)
}

/// Most 2-D section solves of one database build, `stations × (frequencies +
/// radiation_frequencies)` (the default grid needs 41 × 88 = 3,608; 100,000 take about half a
/// minute on two cores at 16 panels per side).
pub const MAX_SECTION_SOLVES: usize = 100_000;

/// Wave frequency of wavelength `lambda` in deep water, `ω = sqrt(2πg/λ)`.
pub fn omega_of_wavelength(lambda_m: f64, g: f64) -> f64 {
    (2.0 * std::f64::consts::PI * g / lambda_m).sqrt()
}

fn validate_hydro(h: Option<&HydroSpec>, l: f64, g: f64) -> Result<HydroSettings, InvalidInput> {
    let d = HydroSpec::default();
    let h = h.unwrap_or(&d);
    let stations = count("hydro.stations", h.stations, 41, 5, 401)?;
    let panels = count("hydro.panels_per_side", h.panels_per_side, 16, 4, 128)?;
    let nf = count("hydro.frequencies", h.frequencies, 40, 2, 2000)?;
    let nr = count(
        "hydro.radiation_frequencies",
        h.radiation_frequencies,
        48,
        2,
        2000,
    )?;
    if stations * (nf + nr) > MAX_SECTION_SOLVES {
        return Err(InvalidInput::new(
            "hydro.frequencies",
            nf,
            format!(
                "at most {MAX_SECTION_SOLVES} section solves: hydro.stations × (hydro.frequencies + \
                 hydro.radiation_frequencies) = {stations} × ({nf} + {nr}) = {} here",
                stations * (nf + nr)
            ),
        ));
    }
    let wmin = match h.omega_min_rad_s {
        Some(w) => WAVE_FREQUENCY_RAD_S.check("hydro.omega_min_rad_s", w)?,
        None => omega_of_wavelength(6.0 * l, g),
    };
    let wmax = match h.omega_max_rad_s {
        Some(w) => WAVE_FREQUENCY_RAD_S.check("hydro.omega_max_rad_s", w)?,
        None => omega_of_wavelength(0.3 * l, g),
    };
    if wmax <= wmin {
        return Err(InvalidInput::new(
            "hydro.omega_max_rad_s",
            wmax,
            format!("> hydro.omega_min_rad_s = {wmin}"),
        ));
    }
    let omegas = (0..nf)
        .map(|i| wmin + (wmax - wmin) * i as f64 / (nf - 1) as f64)
        .collect();
    Ok(HydroSettings {
        stations,
        panels_per_side: panels,
        omegas_rad_s: omegas,
        radiation_frequencies: nr,
        interaction: match h.interaction {
            None => true,
            Some(InteractionSpec::Fixed(b)) => b,
            // decided in `Scenario::new`, which knows the hull and the speed
            Some(InteractionSpec::Mode(InteractionMode::Auto)) => true,
        },
        interaction_criterion: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interaction_reads_true_false_and_auto_and_names_them_on_bad_input() {
        let read =
            |v: &str| serde_json::from_str::<HydroSpec>(&format!(r#"{{"interaction":{v}}}"#));
        assert_eq!(
            read("true").unwrap().interaction,
            Some(InteractionSpec::Fixed(true))
        );
        assert_eq!(
            read("false").unwrap().interaction,
            Some(InteractionSpec::Fixed(false))
        );
        assert_eq!(
            read(r#""auto""#).unwrap().interaction,
            Some(InteractionSpec::Mode(InteractionMode::Auto))
        );
        for bad in [r#""sometimes""#, "1"] {
            let e = read(bad).unwrap_err().to_string();
            assert!(e.contains(r#"true, false or "auto""#), "{bad}: {e}");
        }
        // written back as it was read
        let h = read(r#""auto""#).unwrap();
        assert_eq!(
            serde_json::to_string(&h).unwrap(),
            r#"{"interaction":"auto"}"#
        );
        assert_eq!(
            serde_json::to_string(&read("false").unwrap()).unwrap(),
            r#"{"interaction":false}"#
        );
    }

    fn file(json: &str) -> ScenarioFile {
        serde_json::from_str(json).unwrap()
    }

    const W3: &str = r#"{"name":"w3","vessel":{"hull":{"name":"Wigley III","demihull":
        {"type":"wigley","length_m":3.0,"beam_m":0.3,"draught_m":0.1875,"alpha":0.0}}},
        "speed":{"froude":0.3},"heading_deg":180,"water":{"rho_kg_m3":1000}}"#;

    #[test]
    fn inline_wigley_defaults_to_displaced_values() {
        let s = Scenario::new(&file(W3), None).unwrap();
        assert!((s.vessel.mass_kg - 1000.0 * s.vessel.hydrostatics.volume_m3).abs() < 1e-9);
        assert!((s.vessel.lcg_m - 1.5).abs() < 1e-9);
        assert!((s.vessel.kyy_m - 0.75).abs() < 1e-12);
        assert!((s.froude() - 0.3).abs() < 1e-12);
        assert_eq!(s.hydro.stations, 41);
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let bad = W3.replace("\"heading_deg\"", "\"heading\":1,\"heading_deg\"");
        assert!(serde_json::from_str::<ScenarioFile>(&bad).is_err());
        let bad = W3.replace("\"alpha\"", "\"beta\":1,\"alpha\"");
        assert!(serde_json::from_str::<ScenarioFile>(&bad).is_err());
    }

    #[test]
    fn errors_name_field_and_range() {
        let bad = W3.replace("\"beam_m\":0.3", "\"beam_m\":-0.3");
        let e = Scenario::new(&file(&bad), None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "`vessel.hull.demihull.beam_m` = -0.3: expected a number in [0.01, 60] m (demihull waterline beam)"
        );
        let bad = W3.replace("{\"froude\":0.3}", "{\"froude\":0.3,\"speed_kn\":3}");
        let e = Scenario::new(&file(&bad), None).unwrap_err();
        assert!(e.to_string().contains("`speed`"));
        let bad = W3.replace(
            "\"rho_kg_m3\":1000",
            "\"rho_kg_m3\":1000},\"hydro\":{\"omega_min_rad_s\":-1",
        );
        let e = Scenario::new(&file(&bad), None).unwrap_err();
        assert!(e.to_string().contains("hydro.omega_min_rad_s"), "{e}");
    }

    /// Implausible numbers are refused at validation with the range of `crate::limits`.
    #[test]
    fn implausible_dimensions_are_refused_with_the_range() {
        let err = |from: &str, to: &str| {
            let bad = W3.replace(from, to);
            assert_ne!(bad, W3, "{from} not in the test scenario");
            Scenario::new(&file(&bad), None).unwrap_err().to_string()
        };
        let e = err("\"length_m\":3.0", "\"length_m\":3e9");
        assert!(
            e.contains("demihull.length_m") && e.contains("[0.5, 300] m"),
            "{e}"
        );
        let e = err("\"draught_m\":0.1875", "\"draught_m\":0.9");
        assert!(
            e.contains("demihull.draught_m") && e.contains("= [0.005, 0.2] L"),
            "{e}"
        );
        let e = err("{\"froude\":0.3}", "{\"speed_kn\":300}");
        assert!(
            e.contains("speed.speed_kn") && e.contains("[0, 77.75] kn"),
            "{e}"
        );
        let e = err("\"rho_kg_m3\":1000", "\"rho_kg_m3\":1000,\"g_m_s2\":98.1");
        assert!(
            e.contains("water.g_m_s2") && e.contains("[9.7, 9.9]"),
            "{e}"
        );
        // mass 10× the displaced mass, k_yy of 2 L
        let e = err("\"alpha\":0.0}}}", "\"alpha\":0.0}},\"mass_kg\":780}");
        assert!(
            e.contains("vessel.mass_kg") && e.contains("displaced mass"),
            "{e}"
        );
        let e = err("\"alpha\":0.0}}}", "\"alpha\":0.0}},\"kyy_m\":6}");
        assert!(
            e.contains("vessel.kyy_m") && e.contains("= [0.1, 0.5] L"),
            "{e}"
        );
        let e = err("\"alpha\":0.0}}}", "\"alpha\":0.0}},\"spacing_m\":4}");
        assert!(
            e.contains("vessel.spacing_m") && e.contains("at most 1 L"),
            "{e}"
        );
        // a section-solve count beyond the cap
        let e = err(
            "\"rho_kg_m3\":1000}",
            "\"rho_kg_m3\":1000},\"hydro\":{\"stations\":401,\"frequencies\":2000}",
        );
        assert!(e.contains("section solves"), "{e}");
        // within the ranges: the Wigley at its displaced mass
        let ok = W3.replace("\"alpha\":0.0}}}", "\"alpha\":0.0}},\"mass_kg\":78}");
        assert!(Scenario::new(&file(&ok), None).is_ok());
    }
}
