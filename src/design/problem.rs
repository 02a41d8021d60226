//! # The ride-control design problem (Zhu & Ma 2020, Sec. 4)
//!
//! Maps a design — T-foil position `l_T` and area `A_T`, trim-tab area `A_F`, optionally the
//! feedback gains of both surfaces (co-design) — to motion objectives and normalised
//! constraint values, and implements [`Problem`] for the NSGA-II driver.
//!
//! ## Evaluation
//!
//! Behind the small [`MotionEvaluator`] trait, so the time-domain closed loop can be plugged
//! in. The implementation here, [`FrequencyDomainEvaluator`], is the exact steady-state
//! response of the **linear** heave-pitch plant with the surfaces' motion-induced lift, added
//! mass and linear feedback (the matrices of [`crate::design::stability`]) at every encounter
//! frequency of the database:
//!
//! $$ \big[-\omega_e^2 (M + A(\omega) + A_s + M_k) + i\omega_e (B(\omega) + B_s + B_k)
//!    + (C + C_s + C_k)\big]\,\eta = F(\omega) , $$
//!
//! and the commanded deflection of each surface `δ = −(g_C + iω_e g_B − ω_e² g_M)·η`. In an
//! irregular sea of spectrum `S(ω)` the RMS of any response `r` is
//! `σ_r = √(Σ_i S(ω_i) Δω_i |r(ω_i)|²)` over the database's wave frequencies (trapezoidal
//! weights), the expectation a long time-domain run converges to. The spectral weights are the
//! *shared wave forcing*: computed once per run and used for every design (common random
//! numbers in their limit: every design sees exactly the same sea, with no sampling noise).
//! In regular waves the objectives are the RAOs at the given λ/L (coefficients linearly
//! interpolated in ω). Not modelled: the lift of the surfaces caused by the wave orbital
//! velocity, saturation and servo lag (the time-domain loop has them).
//!
//! ## Motion-sickness objectives
//!
//! `msi` is O'Hanlon & McCauley's MSI for 2 h at the bow (forward end of the waterline, the
//! point of `bow_acceleration`), as [`crate::metrics`] computes it from a time series: in an
//! irregular sea the acceleration is Gaussian with spectrum `S_a(ω_e) = |a(ω_e)|² S(ω)`, so
//! the mean absolute acceleration is `ā = √(2/π) σ_a` and the characteristic frequency (the
//! zero up-crossing rate of the time-domain metric) `ω = √(m2/m0)` of `S_a` in encounter
//! frequency; in regular waves `ā = 2A/π` at ω_e for the amplitude `A = |a| ζ_a`. The O'H-McC
//! formula holds for a 2 h exposure only. `msi_iso` is the ISO 2631-1 MSI, `MSDV/3` with
//! `MSDV = a_w,rms √T` over the exposure `T` (`design.exposure_s`, default 7200 s) and
//! `a_w,rms² = Σ |Wf(ω_e)|² |a|² S Δω` (regular: `|Wf| A/√2`). Both are also in
//! [`Response`] (`msi_percent`, `msi_iso_percent`) for any objective set.
//!
//! ## Constraints (all `g ≤ 0`, each of order one)
//!
//! - every Routh-Hurwitz condition of [`crate::design::analyse`] (A and B frozen at the
//!   self-consistent pitch frequency): `g = −value / |value of the naked hull|`, in every
//!   operating condition (each on its own database);
//! - the angle limits of the paper, T-foil `|δ_T| ≤ δ_T,max` (15°) and trim tab
//!   `0 ≤ δ_F ≤ δ_F,max` (15°, feedback about the bias `δ_F,0`, default 7.5°), measured as
//!   the **fraction of the time the surface is commanded beyond them** (worst surface of each
//!   kind): `g = fraction / tolerance − 1` with the tolerance
//!   [`Limits::saturation_tolerance`] (default 0.3 %, the 3σ servo sizing rule of
//!   timedomain.md §2.2). The time-domain evaluator counts the simulated commands; this one
//!   takes the Gaussian exceedance of the command spectrum `2(1 − Φ(δ_max/σ_δ))` (tab: both
//!   stops about the bias), in regular waves the fraction of a period a sinusoid spends
//!   beyond the limit, `acos(δ_max/δ̂)/π` per stop. The peak command (`k σ`, `k` =
//!   [`Limits::peak_factor`], in irregular seas; the amplitude in regular waves) is reported
//!   in [`Response`] and `pareto.csv`.
//!
//! ## Where the optimum sits, and why
//!
//! With fixed gains and heave and pitch only (`optimize --fixed-gains --objectives
//! heave,pitch`) every Pareto set collapses towards the largest, furthest-forward foils the
//! box allows: at fixed gains a larger foil gives more force with a smaller deflection (the
//! commanded angle is the gain times the motion, and the motion falls as the foil grows), no
//! constraint is active (the irregular case: T-foil peak 1.7° against 15°) and nothing costs
//! area. Three changes make the designs a choice:
//!
//! - **co-design with physical gain bounds** ([`crate::design::setup::DesignSetup::gain_bounds`]):
//!   the gains may grow until the commanded angles reach the limits, so the saturation
//!   constraints bind and a small foil with a high gain competes with a large foil with a low
//!   one;
//! - **the appendage drag** ([`crate::design::drag`], with the induced drag of the fluctuating
//!   lift): size and how hard the surfaces are driven cost resistance;
//! - **the saturation constraints measured on the commands** rather than on a fixed peak factor.
//!
//! Stability: the passive static boundary is at l_T·A_T ≈ 0.89 m³ against 0.16 m³ at the
//! box corner (module docs of [`crate::design::stability`]); rate feedback of the sign that
//! damps does not move `e`, so the Routh-Hurwitz constraints stay inactive inside the box.
//!
//! ## References
//!
//! 1. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *Journal of Hydrodynamics* 32 (2020).

use crate::design::drag::{induced_drag_n, DragModel};
use crate::design::stability::{
    analyse, FeedbackGains, FreezeFrequency, LiftingSurface, SurfaceKind,
};
use crate::error::InvalidInput;
use crate::hydro::HydroDatabase;
use crate::metrics::froude::FroudeScale;
use crate::metrics::{gaussian_mean_abs, msi_iso, msi_ohanlon_mccauley, normal_cdf, wf_response};
use crate::optim::{Evaluation, Problem};
use crate::waves::Spectrum;
use nalgebra::Matrix2;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Errors of the design stage.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// Invalid configuration.
    #[error(transparent)]
    Input(#[from] InvalidInput),
    /// The stability analysis failed.
    #[error("stability analysis: {0}")]
    Stability(String),
    /// The response could not be computed (singular impedance).
    #[error("response: {0}")]
    Response(String),
}

/// The sea the designs are evaluated in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum SeaSpec {
    /// Regular head waves at one wavelength (the paper's Table 2 setting).
    Regular {
        /// Wavelength over waterline length λ/L.
        wavelength_over_length: f64,
        /// Wave amplitude ζa \[m\] (for the angle constraints).
        amplitude_m: f64,
    },
    /// Irregular sea, the paper's Pierson-Moskowitz spectrum (Eq. 19).
    Irregular {
        /// Significant wave height \[m\].
        hs_m: f64,
    },
}

impl SeaSpec {
    /// Check the values (finite, > 0); the wave frequency against the database band is
    /// checked by [`FrequencyDomainEvaluator::new`].
    pub fn validate(&self) -> Result<(), InvalidInput> {
        let named: Vec<(&str, f64)> = match self {
            SeaSpec::Regular {
                wavelength_over_length,
                amplitude_m,
            } => vec![
                (
                    "design.sea.regular.wavelength_over_length",
                    *wavelength_over_length,
                ),
                ("design.sea.regular.amplitude_m", *amplitude_m),
            ],
            SeaSpec::Irregular { hs_m } => vec![("design.sea.irregular.hs_m", *hs_m)],
        };
        for (name, v) in named {
            let limit = if name.ends_with("wavelength_over_length") {
                crate::limits::WAVELENGTH_OVER_LENGTH
            } else if name.ends_with("amplitude_m") {
                crate::limits::WAVE_AMPLITUDE_M
            } else {
                crate::limits::HS_M
            };
            limit.check(name, v)?;
        }
        Ok(())
    }
}

/// Angle limits of the surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// T-foil limit `|δ_T| ≤` \[deg\].
    pub tfoil_max_deg: f64,
    /// Trim-tab upper limit (the lower limit is 0) \[deg\].
    pub tab_max_deg: f64,
    /// Trim-tab bias the feedback acts about \[deg\].
    pub tab_bias_deg: f64,
    /// Peak factor `k` of the peak estimate `k σ` in irregular seas.
    pub peak_factor: f64,
    /// Tolerated fraction of the time a surface may be *commanded* beyond its angle limits
    /// (the angle constraints are `fraction / tolerance − 1 ≤ 0`); default 0.003, the
    /// 3σ sizing rule of ride-control servos (a Gaussian command with `3σ = limit` is beyond
    /// it 0.27 % of the time, timedomain.md §2.2).
    pub saturation_tolerance: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            tfoil_max_deg: 15.0,
            tab_max_deg: 15.0,
            tab_bias_deg: 7.5,
            // Expected maximum of a Gaussian narrow-band signal over ~750 cycles (a 600 s
            // run at ~0.8 s encounter period): √(2 ln 750) ≈ 3.6; with 3 the time-domain
            // run of a tuned design exceeded the 15° T-foil limit (16.4°).
            peak_factor: 3.7,
            saturation_tolerance: 0.003,
        }
    }
}

impl Limits {
    /// Check the limits: angles and peak factor finite and > 0, `0 < tab_bias_deg <
    /// tab_max_deg`.
    pub fn validate(&self) -> Result<(), InvalidInput> {
        for (name, v) in [
            ("design.limits.tfoil_max_deg", self.tfoil_max_deg),
            ("design.limits.tab_max_deg", self.tab_max_deg),
            ("design.limits.peak_factor", self.peak_factor),
        ] {
            let hi = if name.ends_with("peak_factor") {
                10.0
            } else {
                90.0
            };
            if !(v.is_finite() && v > 0.0 && v <= hi) {
                return Err(InvalidInput::new(name, v, format!("a number in (0, {hi}]")));
            }
        }
        let tol = self.saturation_tolerance;
        if !(tol > 0.0 && tol < 1.0) {
            return Err(InvalidInput::new(
                "design.limits.saturation_tolerance",
                tol,
                "a fraction of the time in (0, 1)",
            ));
        }
        if !(self.tab_bias_deg > 0.0 && self.tab_bias_deg < self.tab_max_deg) {
            return Err(InvalidInput::new(
                "design.limits.tab_bias_deg",
                self.tab_bias_deg,
                "in (0, tab_max_deg)",
            ));
        }
        Ok(())
    }
}

/// The feedback gains of the two surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerGains {
    /// T-foil gains.
    pub tfoil: FeedbackGains,
    /// Trim-tab gains.
    pub tab: FeedbackGains,
}

/// Largest total area A_T or A_F of a design \[m²\]: both demihulls' surfaces at the largest
/// area of one surface ([`crate::limits::FOIL_AREA_M2`]).
pub const MAX_TOTAL_AREA_M2: f64 = 2.0 * crate::limits::FOIL_AREA_M2.hi;

/// Names of the co-design gain variables, in the order they follow `(l_T, A_T, A_F)`.
pub const GAIN_NAMES: [&str; 4] = [
    "tfoil_pitch_up_rate_s",
    "tfoil_heave_rate_rad_s_per_m",
    "tab_pitch_up_rate_s",
    "tab_heave_rate_rad_s_per_m",
];

impl ControllerGains {
    /// The four co-design/tuning gains, in [`GAIN_NAMES`] order.
    pub fn tunable(&self) -> [f64; 4] {
        [
            self.tfoil.pitch_up_rate_s,
            self.tfoil.heave_rate_rad_s_per_m,
            self.tab.pitch_up_rate_s,
            self.tab.heave_rate_rad_s_per_m,
        ]
    }

    /// A copy with the four tunable gains replaced.
    pub fn with_tunable(&self, k: &[f64]) -> Self {
        let mut g = *self;
        g.tfoil.pitch_up_rate_s = k[0];
        g.tfoil.heave_rate_rad_s_per_m = k[1];
        g.tab.pitch_up_rate_s = k[2];
        g.tab.heave_rate_rad_s_per_m = k[3];
        g
    }
}

/// One design: foil and tab layout and the controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// T-foil position forward of the LCG \[m\].
    pub l_t_m: f64,
    /// T-foil planform area \[m²\] (0 = none).
    pub at_m2: f64,
    /// Trim-tab planform area, both demihulls \[m²\] (0 = none).
    pub af_m2: f64,
    /// Feedback gains.
    #[serde(default)]
    pub gains: ControllerGains,
}

impl Design {
    /// Check a design: `0 < l_T ≤ bow_x_m`, areas finite and ≥ 0, gains finite; `field`
    /// prefixes the error path.
    pub fn validate(&self, field: &str, bow_x_m: f64) -> Result<(), InvalidInput> {
        if !(self.l_t_m > 0.0 && self.l_t_m <= bow_x_m) {
            return Err(InvalidInput::new(
                format!("{field}.l_t_m"),
                self.l_t_m,
                format!("in (0, {bow_x_m:.4}] m: forward of the LCG and not beyond the bow"),
            ));
        }
        for (name, v) in [("at_m2", self.at_m2), ("af_m2", self.af_m2)] {
            let hi = MAX_TOTAL_AREA_M2;
            if !(v.is_finite() && v >= 0.0 && v <= hi) {
                return Err(InvalidInput::new(
                    format!("{field}.{name}"),
                    v,
                    format!("a total area in [0, {hi}] m² (0 = surface absent)"),
                ));
            }
        }
        for (k, v) in self.gains.tunable().iter().enumerate() {
            if !v.is_finite() {
                return Err(InvalidInput::new(
                    format!("{field}.gains.{}", GAIN_NAMES[k]),
                    v,
                    "a finite number",
                ));
            }
        }
        Ok(())
    }

    /// The naked hull (no surfaces).
    pub fn naked() -> Self {
        Self {
            l_t_m: 1.0,
            at_m2: 0.0,
            af_m2: 0.0,
            gains: ControllerGains::default(),
        }
    }
}

/// A selectable objective (all minimised).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Heave: RMS \[m\] (irregular) or RAO |η3|/ζa (regular).
    Heave,
    /// Pitch: RMS \[deg\] (irregular) or RAO |η5|/(kζa) (regular).
    Pitch,
    /// Vertical acceleration at the bow (forward end of the waterline): RMS \[m/s²\] or
    /// amplitude per unit wave amplitude \[1/s²\].
    BowAcceleration,
    /// Motion-sickness incidence at the bow by O'Hanlon & McCauley (1974), 2 h exposure
    /// \[%\] (see the module docs; the time-domain `msi_bow_percent`).
    Msi,
    /// Motion-sickness incidence at the bow by ISO 2631-1 (Wf-weighted dose over the
    /// `design.exposure_s`, default 2 h) \[%\] (the time-domain `msi_iso_bow_percent`).
    MsiIso,
    /// Appendage drag of the foils and tabs at the design speed \[N\] (friction, form and
    /// tab-deflection drag, [`crate::design::drag`]): the price of size.
    AppendageDrag,
}

impl Objective {
    /// Parse an objective name: `heave`, `pitch`, `bow_acceleration`, `msi`, `msi_iso`,
    /// `appendage_drag`.
    pub fn parse(name: &str) -> Result<Self, InvalidInput> {
        match name {
            "heave" | "heave_rms" | "heave_rao" => Ok(Self::Heave),
            "pitch" | "pitch_rms" | "pitch_rao" => Ok(Self::Pitch),
            "bow_acceleration" | "bow_acc" => Ok(Self::BowAcceleration),
            "msi" | "msi_bow" | "msi_ohanlon_mccauley" => Ok(Self::Msi),
            "msi_iso" | "msi_iso_bow" => Ok(Self::MsiIso),
            "appendage_drag" => Ok(Self::AppendageDrag),
            other => Err(InvalidInput::new(
                "design.objectives",
                format!("\"{other}\""),
                "one of \"heave\", \"pitch\", \"bow_acceleration\", \"msi\", \"msi_iso\", \"appendage_drag\"",
            )),
        }
    }

    /// Axis label with the quantity and its unit: RMS values in an irregular sea, RAOs in
    /// regular waves (`irregular` false).
    pub fn label(&self, irregular: bool) -> &'static str {
        match (self, irregular) {
            (Self::Heave, true) => "heave RMS [m]",
            (Self::Heave, false) => "heave RAO |η3|/ζa [-]",
            (Self::Pitch, true) => "pitch RMS [deg]",
            (Self::Pitch, false) => "pitch RAO |η5|/(kζa) [-]",
            (Self::BowAcceleration, true) => "bow vertical acceleration RMS [m/s²]",
            (Self::BowAcceleration, false) => "bow vertical acceleration per ζa [1/s²]",
            (Self::Msi, _) => "MSI at the bow, O'Hanlon-McCauley 2 h [%]",
            (Self::MsiIso, _) => "MSI at the bow, ISO 2631-1 [%]",
            (Self::AppendageDrag, _) => "appendage drag [N]",
        }
    }

    /// Short name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Heave => "heave",
            Self::Pitch => "pitch",
            Self::BowAcceleration => "bow_acceleration",
            Self::Msi => "msi",
            Self::MsiIso => "msi_iso",
            Self::AppendageDrag => "appendage_drag",
        }
    }
}

/// Motion and actuator response of one design. `Default` (all zero) lets evaluators fill
/// the fields they compute (`Response { heave, pitch, ..Response::default() }`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Response {
    /// Heave: RMS \[m\] or RAO.
    pub heave: f64,
    /// Pitch: RMS \[deg\] or RAO |η5|/(kζa).
    pub pitch: f64,
    /// Bow vertical acceleration: RMS \[m/s²\] or amplitude per unit wave amplitude.
    pub bow_acceleration: f64,
    /// T-foil commanded-deflection peak (kσ or amplitude) \[deg\].
    pub tfoil_peak_deg: f64,
    /// Trim-tab commanded-deflection peak about its bias \[deg\].
    pub tab_peak_deg: f64,
    /// O'Hanlon-McCauley MSI at the bow, 2 h \[%\].
    #[serde(default)]
    pub msi_percent: f64,
    /// ISO 2631-1 MSI at the bow over the exposure time \[%\].
    #[serde(default)]
    pub msi_iso_percent: f64,
    /// Appendage drag of the design's foils and tabs at the design speed \[N\]: the static
    /// part of [`crate::design::drag`] (filled by [`RideControlProblem::evaluate_design`])
    /// plus [`Response::induced_drag_n`].
    #[serde(default)]
    pub appendage_drag_n: f64,
    /// Mean induced drag of the fluctuating lift of the foils and tabs \[N\] (filled by the
    /// evaluators that know the lift history: the time-domain one and, from the spectral
    /// lift variance, the frequency-domain one; [`crate::design::drag`]).
    #[serde(default)]
    pub induced_drag_n: f64,
    /// Fraction of the time the T-foil is commanded beyond `|δ| ≤ tfoil_max_deg` (worst
    /// T-foil; the frequency-domain evaluator: the Gaussian exceedance probability).
    #[serde(default)]
    pub tfoil_saturation_fraction: f64,
    /// Fraction of the time the trim tab is commanded outside `0 ≤ δ ≤ tab_max_deg`.
    #[serde(default)]
    pub tab_saturation_fraction: f64,
}

impl Response {
    /// The value of one objective.
    pub fn objective(&self, o: Objective) -> f64 {
        match o {
            Objective::Heave => self.heave,
            Objective::Pitch => self.pitch,
            Objective::BowAcceleration => self.bow_acceleration,
            Objective::Msi => self.msi_percent,
            Objective::MsiIso => self.msi_iso_percent,
            Objective::AppendageDrag => self.appendage_drag_n,
        }
    }
}

/// Computes the response of a design; must be a pure function of the design.
pub trait MotionEvaluator: Sync {
    /// Identifies the evaluator and its sea (for checkpoints).
    fn id(&self) -> String;
    /// Response of `design`.
    fn response(&self, design: &Design) -> Result<Response, DesignError>;
    /// The hydrodynamic database (for the stability constraints).
    fn database(&self) -> &HydroDatabase;
    /// Trim-tab centre of lift \[m\] (negative, aft of the LCG).
    fn tab_x_m(&self) -> f64;
    /// The angle limits the constraints are measured against.
    fn limits(&self) -> Limits;
    /// Whether the objectives are RMS values of an irregular sea (else RAOs of a regular
    /// wave): it decides the labels of the reports.
    fn is_irregular(&self) -> bool;
    /// The databases of the operating conditions, in order (default: the one database).
    fn databases(&self) -> Vec<&HydroDatabase> {
        vec![self.database()]
    }
    /// The response of `design` in every operating condition, in the order of
    /// [`Self::databases`] (default: the one condition, weight 1).
    fn condition_responses(
        &self,
        design: &Design,
    ) -> Result<Vec<ConditionResponse<'_>>, DesignError> {
        Ok(vec![ConditionResponse {
            weight: 1.0,
            response: self.response(design)?,
            database: self.database(),
        }])
    }
}

/// The response of a design in one operating condition.
#[derive(Debug, Clone)]
pub struct ConditionResponse<'a> {
    /// The condition's weight (> 0).
    pub weight: f64,
    /// The response.
    pub response: Response,
    /// The condition's database (its speed and heading).
    pub database: &'a HydroDatabase,
}

/// The lifting surfaces of a design (areas of 0 are left out).
pub fn surfaces(design: &Design, tab_x_m: f64) -> Result<Vec<LiftingSurface>, InvalidInput> {
    let mut s = Vec::new();
    if design.at_m2 > 0.0 {
        s.push(LiftingSurface::t_foil(design.l_t_m, design.at_m2)?.with_gains(design.gains.tfoil)?);
    }
    if design.af_m2 > 0.0 {
        s.push(LiftingSurface::trim_tab(tab_x_m, design.af_m2)?.with_gains(design.gains.tab)?);
    }
    Ok(s)
}

/// Per-frequency hull data, precomputed once.
#[derive(Debug, Clone)]
struct Line {
    omega_e: f64,
    weight: f64,
    m: Matrix2<f64>,
    b: Matrix2<f64>,
    f: [Complex64; 2],
}

/// The exact linear steady-state response (see the module docs).
#[derive(Debug, Clone)]
pub struct FrequencyDomainEvaluator {
    db: HydroDatabase,
    sea: SeaSpec,
    limits: Limits,
    tab_x_m: f64,
    bow_x_m: f64,
    lines: Vec<Line>,
    /// Pitch scale: 1/k at the regular wave (RAO), 180/π (RMS in degrees).
    pitch_scale: f64,
    /// Wave amplitude multiplying regular-wave deflection amplitudes.
    amplitude_m: f64,
    /// Fraction of the spectrum's variance inside the database's frequency band.
    pub variance_covered: f64,
    /// Exposure time of the ISO MSI \[s\].
    exposure_s: f64,
    /// Report at full scale ([`FrequencyDomainEvaluator::with_full_scale`]).
    full_scale: Option<FroudeScale>,
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

impl FrequencyDomainEvaluator {
    /// Precompute the hull lines and the sea's spectral weights for `db`.
    pub fn new(
        db: HydroDatabase,
        sea: SeaSpec,
        limits: Limits,
        tab_x_m: Option<f64>,
    ) -> Result<Self, DesignError> {
        db.check_consistency()
            .map_err(|e| InvalidInput::new("database", e, "a consistent HydroDatabase"))?;
        if db.len() < 2 || db.omega_rad_s.windows(2).any(|w| w[1] <= w[0]) {
            return Err(InvalidInput::new(
                "database.omega_rad_s",
                format!("{} values", db.len()),
                "at least 2 strictly increasing wave frequencies",
            )
            .into());
        }
        let tab_x = tab_x_m.unwrap_or(db.x_transom_m);
        if !(tab_x.is_finite() && tab_x >= db.x_transom_m && tab_x <= 0.0) {
            return Err(InvalidInput::new(
                "design.tab_x_m",
                tab_x,
                format!("in [{}, 0] (transom to LCG)", db.x_transom_m),
            )
            .into());
        }
        limits.validate()?;
        sea.validate()?;
        let hull = |j: usize| -> (Matrix2<f64>, Matrix2<f64>, [Complex64; 2]) {
            (
                Matrix2::new(
                    db.mass_kg + db.a33[j],
                    db.a35[j],
                    db.a53[j],
                    db.i55_kg_m2 + db.a55[j],
                ),
                Matrix2::new(db.b33[j], db.b35[j], db.b53[j], db.b55[j]),
                [db.f3[j], db.f5[j]],
            )
        };
        let n = db.len();
        let g = db.g_m_s2;
        let (lines, pitch_scale, amplitude_m, covered) = match &sea {
            SeaSpec::Irregular { hs_m } => {
                let spectrum = Spectrum::pierson_moskowitz(*hs_m, g)
                    .map_err(|e| e.within("design.sea.irregular"))?;
                let w = &db.omega_rad_s;
                let mut lines = Vec::with_capacity(n);
                let mut var = 0.0;
                for j in 0..n {
                    let lo = if j == 0 {
                        w[0]
                    } else {
                        0.5 * (w[j - 1] + w[j])
                    };
                    let hi = if j + 1 == n {
                        w[n - 1]
                    } else {
                        0.5 * (w[j] + w[j + 1])
                    };
                    let weight = spectrum.density(w[j]) * (hi - lo);
                    var += weight;
                    let (m, b, f) = hull(j);
                    lines.push(Line {
                        omega_e: db.omega_e_rad_s[j].abs(),
                        weight,
                        m,
                        b,
                        f,
                    });
                }
                let m0 = spectrum.moment(0);
                (lines, 180.0 / std::f64::consts::PI, 1.0, var / m0)
            }
            SeaSpec::Regular {
                wavelength_over_length,
                amplitude_m,
            } => {
                let lambda = wavelength_over_length * db.length_m;
                let k = 2.0 * std::f64::consts::PI / lambda;
                let omega = (g * k).sqrt();
                let w = &db.omega_rad_s;
                if omega < w[0] || omega > w[n - 1] {
                    return Err(InvalidInput::new(
                        "design.sea.regular.wavelength_over_length",
                        wavelength_over_length,
                        format!(
                            "a wave frequency inside the database band [{:.3}, {:.3}] rad/s (this one is {omega:.3})",
                            w[0],
                            w[n - 1]
                        ),
                    )
                    .into());
                }
                let j = w.partition_point(|&x| x <= omega).clamp(1, n - 1);
                let t = (omega - w[j - 1]) / (w[j] - w[j - 1]);
                let (m0, b0, f0) = hull(j - 1);
                let (m1, b1, f1) = hull(j);
                let line = Line {
                    omega_e: lerp(db.omega_e_rad_s[j - 1], db.omega_e_rad_s[j], t).abs(),
                    weight: 1.0,
                    m: m0 + (m1 - m0) * t,
                    b: b0 + (b1 - b0) * t,
                    f: [f0[0] + (f1[0] - f0[0]) * t, f0[1] + (f1[1] - f0[1]) * t],
                };
                (vec![line], 1.0 / k, *amplitude_m, 1.0)
            }
        };
        let bow_x_m = db.x_transom_m + db.length_m;
        Ok(Self {
            db,
            sea,
            limits,
            tab_x_m: tab_x,
            bow_x_m,
            lines,
            pitch_scale,
            amplitude_m,
            variance_covered: covered,
            exposure_s: 7200.0,
            full_scale: None,
        })
    }

    /// Report the full-size vessel's response by Froude scaling (`None`: the database's
    /// scale): RMS heave × λ (RAOs and angles unchanged; regular-wave accelerations per unit
    /// amplitude / λ), both MSIs at the ship's encounter frequencies (ω_e / √λ), the ISO
    /// exposure a full-scale time.
    pub fn with_full_scale(mut self, scale: Option<FroudeScale>) -> Self {
        self.full_scale = scale;
        self
    }

    /// Set the exposure time of the ISO 2631 MSI (default 7200 s).
    pub fn with_exposure_s(mut self, exposure_s: f64) -> Result<Self, DesignError> {
        if !(exposure_s.is_finite() && exposure_s > 0.0) {
            return Err(InvalidInput::new(
                "design.exposure_s",
                exposure_s,
                "a finite duration > 0 s",
            )
            .into());
        }
        self.exposure_s = exposure_s;
        Ok(self)
    }

    /// The bow vertical acceleration of `design` line by line: `(ω_e [rad/s], weight,
    /// complex acceleration per unit wave amplitude [1/s²])`; the weight is the line's
    /// variance `S(ω)Δω` \[m²\] in an irregular sea, 1 in regular waves (then scale by the
    /// amplitude). The spectrum the MSI objectives are computed from.
    pub fn bow_acceleration_lines(
        &self,
        design: &Design,
    ) -> Result<Vec<(f64, f64, Complex64)>, DesignError> {
        let mut out = Vec::with_capacity(self.lines.len());
        self.solve(design, |l, e3, e5| {
            let acc = -(e3 - e5 * self.bow_x_m) * l.omega_e * l.omega_e;
            out.push((l.omega_e, l.weight, acc));
        })?;
        Ok(out)
    }

    /// Motion at every line: calls `f(line, η3, η5)` (complex amplitudes per unit wave
    /// amplitude, η5 bow down).
    fn solve(
        &self,
        design: &Design,
        mut f: impl FnMut(&Line, Complex64, Complex64),
    ) -> Result<(), DesignError> {
        let surf = surfaces(design, self.tab_x_m)?;
        let (rho, u) = (self.db.rho_kg_m3, self.db.speed_mps);
        let mut ms = Matrix2::zeros();
        let mut bs = Matrix2::zeros();
        let mut cs = Matrix2::new(self.db.c33, self.db.c35, self.db.c53, self.db.c55);
        for s in &surf {
            let t = s.matrices(rho, u);
            ms += t.mass;
            bs += t.damping;
            cs += t.stiffness;
        }
        for l in &self.lines {
            let we = l.omega_e;
            let w2 = we * we;
            let z = |r: usize, c: usize| {
                Complex64::new(
                    -w2 * (l.m[(r, c)] + ms[(r, c)]) + cs[(r, c)],
                    we * (l.b[(r, c)] + bs[(r, c)]),
                )
            };
            let (z33, z35, z53, z55) = (z(0, 0), z(0, 1), z(1, 0), z(1, 1));
            let det = z33 * z55 - z35 * z53;
            if det.norm().partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                return Err(DesignError::Response(format!(
                    "singular impedance at ω_e = {we}"
                )));
            }
            let e3 = (z55 * l.f[0] - z35 * l.f[1]) / det;
            let e5 = (z33 * l.f[1] - z53 * l.f[0]) / det;
            f(l, e3, e5);
        }
        Ok(())
    }

    /// RMS of the heave velocity \[m/s\] and of the pitch rate \[rad/s\] of `design` in
    /// the sea (a regular wave: the RMS of the sinusoid, amplitude/√2): the feedback
    /// signals of the rate gains, for the physical gain bounds.
    pub fn rate_rms(&self, design: &Design) -> Result<(f64, f64), DesignError> {
        let (mut v2, mut q2) = (0.0, 0.0);
        self.solve(design, |l, e3, e5| {
            v2 += l.weight * e3.norm_sqr() * l.omega_e * l.omega_e;
            q2 += l.weight * e5.norm_sqr() * l.omega_e * l.omega_e;
        })?;
        let s = if self.is_irregular() {
            1.0
        } else {
            self.amplitude_m / std::f64::consts::SQRT_2
        };
        Ok((s * v2.sqrt(), s * q2.sqrt()))
    }

    /// The sea.
    pub fn sea(&self) -> &SeaSpec {
        &self.sea
    }

    /// Whether objectives are RMS values (irregular sea) rather than RAOs.
    pub fn is_irregular(&self) -> bool {
        matches!(self.sea, SeaSpec::Irregular { .. })
    }
}

fn gains_row(g: &FeedbackGains, we: f64) -> [Complex64; 2] {
    // δ = −(g_C + iω g_B − ω² g_M)·η, crate (bow-down) convention: pitch column negated.
    let h = Complex64::new(
        g.heave_rad_per_m - we * we * g.heave_acc_rad_s2_per_m,
        we * g.heave_rate_rad_s_per_m,
    );
    let p = Complex64::new(
        -(g.pitch_up_rad_per_rad - we * we * g.pitch_up_acc_s2),
        -we * g.pitch_up_rate_s,
    );
    [-h, -p]
}

impl MotionEvaluator for FrequencyDomainEvaluator {
    fn id(&self) -> String {
        // The exposure only enters `msi_iso`; written only when not the default so that
        // checkpoints of earlier versions still resume.
        let exposure = if (self.exposure_s - 7200.0).abs() > 0.0 {
            format!(";exposure_s={}", self.exposure_s)
        } else {
            String::new()
        };
        let full = self
            .full_scale
            .map_or(String::new(), |f| format!(";full_scale={}", f.lambda));
        format!(
            "frequency-domain;{};{:?};{:?};tab_x={}{exposure}{full}",
            self.db.vessel, self.sea, self.limits, self.tab_x_m
        )
    }

    fn database(&self) -> &HydroDatabase {
        &self.db
    }

    fn tab_x_m(&self) -> f64 {
        self.tab_x_m
    }

    fn is_irregular(&self) -> bool {
        FrequencyDomainEvaluator::is_irregular(self)
    }
    fn limits(&self) -> Limits {
        self.limits
    }

    fn response(&self, design: &Design) -> Result<Response, DesignError> {
        let foil = (design.at_m2 > 0.0).then_some(&design.gains.tfoil);
        let tab = (design.af_m2 > 0.0).then_some(&design.gains.tab);
        let (mut h2, mut p2, mut a2, mut df2, mut dt2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut a2w2, mut aw2) = (0.0, 0.0);
        // The ship's frequency of a model-scale ω_e (1 without a scale).
        let w_scale = self.full_scale.map_or(1.0, |f| f.frequency(1.0));
        // Variance of the T-foil's whole angle of attack (deflection + motion-induced).
        let mut at2 = 0.0;
        let (rho, u) = (self.db.rho_kg_m3, self.db.speed_mps);
        let surf = surfaces(design, self.tab_x_m)?;
        let foil_surface = surf.iter().find(|s| s.kind == SurfaceKind::TFoil);
        let tab_surface = surf.iter().find(|s| s.kind == SurfaceKind::TrimTab);
        let mut regular_we = 0.0;
        self.solve(design, |l, e3, e5| {
            let we = l.omega_e;
            let w2 = we * we;
            let acc = (e3 - e5 * self.bow_x_m) * w2;
            h2 += l.weight * e3.norm_sqr();
            p2 += l.weight * e5.norm_sqr();
            a2 += l.weight * acc.norm_sqr();
            a2w2 += l.weight * acc.norm_sqr() * w2;
            aw2 += l.weight
                * acc.norm_sqr()
                * wf_response(we * w_scale / std::f64::consts::TAU).norm_sqr();
            regular_we = we;
            if let Some(g) = foil {
                let r = gains_row(g, we);
                let delta = r[0] * e3 + r[1] * e5;
                dt2 += l.weight * delta.norm_sqr();
                if let Some(s) = foil_surface.filter(|s| s.motion_induced && u > 0.0) {
                    // α_ind = −η5 + (−η̇3 + x η̇5)/U (η5 bow down), as the time-domain lift.
                    let iw = Complex64::new(0.0, we);
                    let induced = -e5 + (-iw * e3 + iw * e5 * s.x_m) / u;
                    at2 += l.weight * (delta + induced).norm_sqr();
                } else {
                    at2 += l.weight * delta.norm_sqr();
                }
            }
            if let Some(g) = tab {
                let r = gains_row(g, we);
                df2 += l.weight * (r[0] * e3 + r[1] * e5).norm_sqr();
            }
        })?;
        let g = self.db.g_m_s2;
        let (peak, amp, msi, aw_rms) = if self.is_irregular() {
            // Gaussian: ā = √(2/π) σ_a, characteristic ω = √(m2/m0) (zero-crossing rate).
            let msi = if a2 > 0.0 {
                msi_ohanlon_mccauley(
                    gaussian_mean_abs(a2.sqrt()),
                    (a2w2 / a2).sqrt() * w_scale,
                    g,
                )
            } else {
                0.0
            };
            (self.limits.peak_factor, 1.0, msi, aw2.sqrt())
        } else {
            // A sinusoid of amplitude A: ā = 2A/π at ω_e; weighted RMS |Wf| A/√2.
            let a_amp = self.amplitude_m * a2.sqrt();
            let msi =
                msi_ohanlon_mccauley(2.0 * a_amp / std::f64::consts::PI, regular_we * w_scale, g);
            (
                1.0,
                self.amplitude_m,
                msi,
                self.amplitude_m * aw2.sqrt() / std::f64::consts::SQRT_2,
            )
        };
        // Saturation: the Gaussian exceedance probability of the command's spread in an
        // irregular sea, the fraction of a period beyond the limit for a sinusoid.
        let lim = &self.limits;
        let (tf_max, tab_lo, tab_hi) = (
            lim.tfoil_max_deg.to_radians(),
            lim.tab_bias_deg.to_radians(),
            (lim.tab_max_deg - lim.tab_bias_deg).to_radians(),
        );
        let beyond = |spread: f64, limit: f64| -> f64 {
            if spread.is_nan() || spread <= 0.0 {
                return 0.0;
            }
            if self.is_irregular() {
                1.0 - normal_cdf(limit / spread)
            } else if spread > limit {
                (limit / spread).acos() / std::f64::consts::PI
            } else {
                0.0
            }
        };
        let (st, sf) = (amp * dt2.sqrt(), amp * df2.sqrt());
        // Mean square lift = K² × variance of the angle (mean zero about the bias).
        let q = 0.5 * rho * u * u;
        let mut induced = 0.0;
        if let Some(s) = foil_surface {
            let k = s.lift_per_rad_n(rho, u);
            let ms = k * k * at2 * amp * amp * if self.is_irregular() { 1.0 } else { 0.5 };
            induced += induced_drag_n(ms, q, s.area_m2, s.aspect_ratio);
        }
        if let Some(s) = tab_surface {
            let k = s.lift_per_rad_n(rho, u);
            let ms = k * k * df2 * amp * amp * if self.is_irregular() { 1.0 } else { 0.5 };
            induced += induced_drag_n(ms, q, s.area_m2, s.aspect_ratio);
        }
        let (heave_scale, acc_scale) = match (&self.full_scale, self.is_irregular()) {
            (Some(f), true) => (f.length(1.0), 1.0),
            (Some(f), false) => (1.0, 1.0 / f.length(1.0)),
            (None, _) => (1.0, 1.0),
        };
        Ok(Response {
            heave: h2.sqrt() * heave_scale,
            pitch: p2.sqrt() * self.pitch_scale,
            bow_acceleration: a2.sqrt() * acc_scale,
            tfoil_peak_deg: (peak * st).to_degrees(),
            tab_peak_deg: (peak * sf).to_degrees(),
            msi_percent: msi,
            msi_iso_percent: msi_iso(aw_rms * self.exposure_s.sqrt()),
            induced_drag_n: induced,
            tfoil_saturation_fraction: 2.0 * beyond(st, tf_max),
            tab_saturation_fraction: beyond(sf, tab_lo) + beyond(sf, tab_hi),
            ..Response::default()
        })
    }
}

/// Bounds of the decision variables.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DesignBounds {
    /// `l_T` \[m\].
    pub l_t_m: (f64, f64),
    /// `A_T` \[m²\].
    pub at_m2: (f64, f64),
    /// `A_F` \[m²\].
    pub af_m2: (f64, f64),
    /// Co-design gains, in [`GAIN_NAMES`] order.
    pub gains: [(f64, f64); 4],
}

impl Default for DesignBounds {
    fn default() -> Self {
        Self {
            l_t_m: (0.5, 2.0),
            at_m2: (0.01, 0.08),
            af_m2: (0.01, 0.08),
            gains: [(0.0, 1.0), (0.0, 1.0), (-1.0, 0.0), (0.0, 1.0)],
        }
    }
}

impl DesignBounds {
    /// Check the bounds against the vessel: areas > 0, `0 < l_T ≤ bow` (`bow_x_m` forward of
    /// the LCG), every pair finite with lo < hi.
    pub fn validate(&self, bow_x_m: f64) -> Result<(), InvalidInput> {
        let pairs = [
            ("design.bounds.l_t_m", self.l_t_m),
            ("design.bounds.at_m2", self.at_m2),
            ("design.bounds.af_m2", self.af_m2),
        ];
        for (name, (lo, hi)) in pairs.iter().copied().chain(
            self.gains
                .iter()
                .zip(GAIN_NAMES)
                .map(|(&b, _)| ("design.bounds.gains", b)),
        ) {
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return Err(InvalidInput::new(
                    name,
                    format!("[{lo}, {hi}]"),
                    "finite [lo, hi] with lo < hi",
                ));
            }
        }
        if !(self.l_t_m.0 > 0.0 && self.l_t_m.1 <= bow_x_m) {
            return Err(InvalidInput::new(
                "design.bounds.l_t_m",
                format!("[{}, {}]", self.l_t_m.0, self.l_t_m.1),
                format!("within (0, {bow_x_m:.4}] m: forward of the LCG and not beyond the bow"),
            ));
        }
        for (name, (lo, hi)) in [pairs[1], pairs[2]] {
            if lo <= 0.0 || hi > MAX_TOTAL_AREA_M2 {
                return Err(InvalidInput::new(
                    name,
                    format!("[{lo}, {hi}]"),
                    format!("total areas within (0, {MAX_TOTAL_AREA_M2}] m²"),
                ));
            }
        }
        Ok(())
    }
}

/// How the objectives of several operating conditions are combined.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// The weighted mean `Σ w_c f_c / Σ w_c` (the expected value over the operational
    /// profile).
    #[default]
    Mean,
    /// The worst condition `max_c f_c` (weights ignored).
    Worst,
}

impl Aggregate {
    /// Combine per-condition values `(weight, value)` (in the conditions' order).
    pub fn combine(self, values: &[(f64, f64)]) -> f64 {
        match self {
            Aggregate::Mean => {
                let (mut num, mut den) = (0.0, 0.0);
                for &(w, f) in values {
                    num += w * f;
                    den += w;
                }
                num / den
            }
            Aggregate::Worst => values.iter().map(|v| v.1).fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// The ride-control design problem for the optimiser.
pub struct RideControlProblem<E: MotionEvaluator> {
    evaluator: E,
    objectives: Vec<Objective>,
    bounds: DesignBounds,
    base_gains: ControllerGains,
    co_design: bool,
    /// Per condition: |value| of each Routh-Hurwitz condition for the naked hull
    /// (normalisation).
    rh_scale: Vec<Vec<f64>>,
    /// Names of the Routh-Hurwitz conditions.
    rh_names: Vec<String>,
    id_extra: String,
    drag: DragModel,
    aggregate: Aggregate,
}

/// The evaluation of one design in one operating condition.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionEvaluation {
    /// The condition's weight.
    pub weight: f64,
    /// Its response (with the appendage drag at its speed).
    pub response: Response,
    /// Its objectives and constraints.
    pub evaluation: Evaluation,
}

impl<E: MotionEvaluator> RideControlProblem<E> {
    /// Set up the problem; `base_gains` is the controller of every design (the starting
    /// point of the gains when `co_design`).
    pub fn new(
        evaluator: E,
        objectives: Vec<Objective>,
        bounds: DesignBounds,
        base_gains: ControllerGains,
        co_design: bool,
    ) -> Result<Self, DesignError> {
        let db = evaluator.database();
        bounds.validate(db.x_transom_m + db.length_m)?;
        if objectives.is_empty() {
            return Err(
                InvalidInput::new("design.objectives", "[]", "at least one objective").into(),
            );
        }
        let mut rh_scale = Vec::new();
        let mut rh_names = Vec::new();
        for db in evaluator.databases() {
            let naked = analyse(db, &[], FreezeFrequency::default())
                .map_err(|e| DesignError::Stability(e.to_string()))?;
            rh_scale.push(
                naked
                    .routh_hurwitz
                    .iter()
                    .map(|c| {
                        if c.value.abs() > 0.0 {
                            c.value.abs()
                        } else {
                            1.0
                        }
                    })
                    .collect(),
            );
            rh_names = naked.routh_hurwitz.iter().map(|c| c.name.clone()).collect();
        }
        let id_extra = format!("{objectives:?};{bounds:?};{base_gains:?};co_design={co_design}");
        Ok(Self {
            evaluator,
            objectives,
            bounds,
            base_gains,
            co_design,
            rh_scale,
            rh_names,
            id_extra,
            drag: DragModel::default(),
            aggregate: Aggregate::Mean,
        })
    }

    /// Use `drag` for the `appendage_drag` objective and [`Response::appendage_drag_n`]
    /// (default [`DragModel::default`]); a non-default model is part of the problem's id
    /// (checkpoints).
    pub fn with_drag_model(mut self, drag: DragModel) -> Self {
        if drag != DragModel::default() {
            self.id_extra.push_str(&format!(";drag={drag:?}"));
        }
        self.drag = drag;
        self
    }

    /// Combine the conditions of an operational profile by `aggregate` (default
    /// [`Aggregate::Mean`]; part of the id when not the default). Constraints always take
    /// the worst condition: they must hold in every one.
    pub fn with_aggregate(mut self, aggregate: Aggregate) -> Self {
        if aggregate != Aggregate::Mean {
            self.id_extra.push_str(&format!(";aggregate={aggregate:?}"));
        }
        self.aggregate = aggregate;
        self
    }

    /// The evaluator.
    pub fn evaluator(&self) -> &E {
        &self.evaluator
    }

    /// The objectives.
    pub fn objectives(&self) -> &[Objective] {
        &self.objectives
    }

    /// The decision-variable bounds.
    pub fn design_bounds(&self) -> &DesignBounds {
        &self.bounds
    }

    /// Whether the gains are decision variables.
    pub fn co_design(&self) -> bool {
        self.co_design
    }

    /// How the conditions are combined.
    pub fn aggregate(&self) -> Aggregate {
        self.aggregate
    }

    /// Names of the decision variables.
    pub fn variable_names(&self) -> Vec<String> {
        let mut v: Vec<String> = ["l_t_m", "at_m2", "af_m2"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        if self.co_design {
            v.extend(GAIN_NAMES.iter().map(|s| s.to_string()));
        }
        v
    }

    /// Names of the constraints: the Routh-Hurwitz conditions, then `tfoil_saturation` and
    /// `tab_saturation` (fraction of the time commanded beyond the angle limits over the
    /// tolerance, minus 1).
    pub fn constraint_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self
            .rh_names
            .iter()
            .map(|n| format!("routh_hurwitz_{n}"))
            .collect();
        v.push("tfoil_saturation".into());
        v.push("tab_saturation".into());
        v
    }

    /// The design of a decision vector.
    pub fn design(&self, x: &[f64]) -> Design {
        let gains = if self.co_design {
            self.base_gains.with_tunable(&x[3..7])
        } else {
            self.base_gains
        };
        Design {
            l_t_m: x[0],
            at_m2: x[1],
            af_m2: x[2],
            gains,
        }
    }

    /// The objectives and constraints of design `d` in every condition of the evaluator
    /// (one for a single-condition evaluator), each condition's appendage drag at its speed
    /// and its stability constraints on its database.
    pub fn evaluate_conditions(&self, d: &Design) -> Result<Vec<ConditionEvaluation>, DesignError> {
        let conditions = self.evaluator.condition_responses(d)?;
        let surf = surfaces(d, self.evaluator.tab_x_m())?;
        let lim = self.evaluator.limits();
        let tol = lim.saturation_tolerance;
        let mut out = Vec::with_capacity(conditions.len());
        for (c, cond) in conditions.into_iter().enumerate() {
            let mut r = cond.response;
            let db = cond.database;
            r.appendage_drag_n = self.drag.appendage_drag_n(
                &surf,
                db.rho_kg_m3,
                db.speed_mps,
                lim.tab_bias_deg.to_radians(),
            ) + r.induced_drag_n;
            let report = analyse(db, &surf, FreezeFrequency::default())
                .map_err(|e| DesignError::Stability(e.to_string()))?;
            let scale = &self.rh_scale[c.min(self.rh_scale.len() - 1)];
            let mut g: Vec<f64> = report
                .routh_hurwitz
                .iter()
                .zip(scale)
                .map(|(c, s)| -c.value / s)
                .collect();
            g.resize(scale.len(), 1.0);
            g.push(r.tfoil_saturation_fraction / tol - 1.0);
            g.push(r.tab_saturation_fraction / tol - 1.0);
            let f = self.objectives.iter().map(|&o| r.objective(o)).collect();
            out.push(ConditionEvaluation {
                weight: cond.weight,
                response: r,
                evaluation: Evaluation {
                    objectives: f,
                    constraints: g,
                },
            });
        }
        Ok(out)
    }

    /// Combine per-condition evaluations: objectives by the problem's [`Aggregate`], every
    /// constraint by its worst condition, and the response's fields by the weighted mean
    /// (the saturation fractions and angle peaks by their worst condition).
    pub fn combine(&self, conditions: &[ConditionEvaluation]) -> (Response, Evaluation) {
        if conditions.len() == 1 {
            let c = &conditions[0];
            return (c.response, c.evaluation.clone());
        }
        let agg = |get: &dyn Fn(&ConditionEvaluation) -> f64| -> f64 {
            let v: Vec<(f64, f64)> = conditions.iter().map(|c| (c.weight, get(c))).collect();
            self.aggregate.combine(&v)
        };
        let mean = |get: &dyn Fn(&Response) -> f64| -> f64 {
            let v: Vec<(f64, f64)> = conditions
                .iter()
                .map(|c| (c.weight, get(&c.response)))
                .collect();
            Aggregate::Mean.combine(&v)
        };
        let worst = |get: &dyn Fn(&Response) -> f64| -> f64 {
            conditions
                .iter()
                .map(|c| get(&c.response))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let n_f = self.objectives.len();
        let n_g = conditions[0].evaluation.constraints.len();
        let objectives = (0..n_f)
            .map(|k| agg(&|c| c.evaluation.objectives[k]))
            .collect();
        let constraints = (0..n_g)
            .map(|k| {
                conditions
                    .iter()
                    .map(|c| c.evaluation.constraints[k])
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .collect();
        let r = Response {
            heave: mean(&|r| r.heave),
            pitch: mean(&|r| r.pitch),
            bow_acceleration: mean(&|r| r.bow_acceleration),
            tfoil_peak_deg: worst(&|r| r.tfoil_peak_deg),
            tab_peak_deg: worst(&|r| r.tab_peak_deg),
            msi_percent: mean(&|r| r.msi_percent),
            msi_iso_percent: mean(&|r| r.msi_iso_percent),
            appendage_drag_n: mean(&|r| r.appendage_drag_n),
            induced_drag_n: mean(&|r| r.induced_drag_n),
            tfoil_saturation_fraction: worst(&|r| r.tfoil_saturation_fraction),
            tab_saturation_fraction: worst(&|r| r.tab_saturation_fraction),
        };
        (
            r,
            Evaluation {
                objectives,
                constraints,
            },
        )
    }

    /// Objectives and constraints of a design (also the naked hull or any fixed design):
    /// [`Self::evaluate_conditions`] combined by [`Self::combine`].
    pub fn evaluate_design(&self, d: &Design) -> Result<(Response, Evaluation), DesignError> {
        Ok(self.combine(&self.evaluate_conditions(d)?))
    }
}

impl<E: MotionEvaluator> Problem for RideControlProblem<E> {
    type Error = DesignError;

    fn id(&self) -> String {
        format!(
            "ridecontrol-design;{};{}",
            self.evaluator.id(),
            self.id_extra
        )
    }

    fn bounds(&self) -> Vec<(f64, f64)> {
        let b = &self.bounds;
        let mut v = vec![b.l_t_m, b.at_m2, b.af_m2];
        if self.co_design {
            v.extend(b.gains);
        }
        v
    }

    fn num_objectives(&self) -> usize {
        self.objectives.len()
    }

    fn num_constraints(&self) -> usize {
        self.rh_names.len() + 2
    }

    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, DesignError> {
        Ok(self.evaluate_design(&self.design(x))?.1)
    }
}
