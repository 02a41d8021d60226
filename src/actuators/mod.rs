//! # Actuators
//!
//! The ride-control surfaces of a fast catamaran, one bow T-foil and one transom trim tab per
//! demihull as in Zhu & Ma (2020): each a servo (first-order lag, rate limit, angle limit) and
//! a lifting surface whose vertical force and pitch moment act on the hull:
//!
//! $$ F_3 = \tfrac12\rho U^2 A\, C_{L\alpha}\, \alpha_{\mathrm{eff}}, \qquad
//!    F_5 = -x F_3, \qquad
//!    C_{L\alpha} = \frac{1.8\pi A_e}{1.8 + \sqrt{A_e^2 + 4}} $$
//!
//! with `α_eff = δ − η5 + (w − η̇3 + l_T η̇5)/U` for the T-foil (signs derived in [`TFoil`]) and
//! `α_eff = δ` for the trim tab ([`TrimTab`]).
//!
//! ## Design choices
//!
//! - **Angles.** Each actuator has a bias (neutral) angle: the trim tab, which only deflects
//!   down (0…15°), runs around a mid-range bias (default 7.5°, timedomain.md §2.2); the T-foil
//!   around 0 (±15°). Controllers demand a **deviation from the bias**
//!   ([`ActuatorSet::update`]); the servo's command is `bias + demand`.
//! - **Perturbation forces.** The plant is linearised about the running equilibrium with every
//!   surface at its bias, so forces are perturbations `K (clip(α) − clip(δ_bias))`: a passive
//!   run with no waves gives exactly zero force.
//! - **Linear part in the plant or not.** [`LinearLiftTerms`] gives the fixed-foil damping,
//!   stiffness and added mass so the plant can carry them in its exact LTI block;
//!   [`LiftMode::ControlAndNonlinear`] then returns only the control force and the stall
//!   correction, so nothing is counted twice. [`LiftMode::Full`] returns the whole force for a
//!   plant without foil terms.
//! - **Defaults** (override in the file): time constant 0.1 s (Fossen's fin model), rate
//!   30 °/s (typical RCS hydraulics 20-40 °/s), stall clip 12° on α_eff.
//!
//! ## References
//!
//! 1. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *J. Hydrodynamics* 32 (2020), Eq. 8-10.
//! 2. J. N. Newman, *Marine Hydrodynamics*, MIT Press (1977), §4.13 (flat-plate added mass).
//! 3. T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., Wiley
//!    (2021) (actuator lag and saturation; `PythonVehicleSimulator` fin model, T = 0.1 s).
//! 4. D. Savitsky, P. W. Brown, "Procedures for hydrodynamic evaluation of planing hulls in
//!    smooth and rough water", *Marine Technology* 13(4) (1976) 381-400 (flap lift).

mod lift;
mod servo;

pub use lift::{
    lift_slope_eq9, FoilInflow, LiftConstants, LinearLiftTerms, SurfaceForce, TFoil, TrimTab,
    MIN_LIFT_SPEED_MPS,
};
pub use servo::{Servo, ServoLimits};

use crate::error::{finite, InvalidInput};
use crate::limits::{
    ASPECT_RATIO, DRAUGHT_M, FOIL_AREA_M2, POSITION_M, RATE_LIMIT_DEG_S, SPAN_M, TIME_CONSTANT_S,
};

/// Most actuators a set can hold (fixed-size demands, no allocation per step).
pub const MAX_ACTUATORS: usize = 8;

/// Kind of ride-control surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorKind {
    /// Bow T-foil.
    Tfoil,
    /// Transom trim tab (flap).
    Trimtab,
}

impl ActuatorKind {
    /// `"tfoil"` or `"trimtab"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Tfoil => "tfoil",
            Self::Trimtab => "trimtab",
        }
    }
}

fn default_demihulls() -> usize {
    2
}
fn default_max_angle_deg() -> f64 {
    15.0
}
fn default_rate_deg_s() -> f64 {
    30.0
}
fn default_time_constant_s() -> f64 {
    0.1
}
fn default_stall_deg() -> f64 {
    12.0
}
fn default_tab_bias_deg() -> f64 {
    7.5
}

/// The ride-control surfaces as written in a scenario file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorsConfig {
    /// Demihulls (2: `tfoil_port`, `tfoil_stbd`, ...; 1: `tfoil`, `trimtab`). Default 2.
    #[serde(default = "default_demihulls")]
    pub demihulls: usize,
    /// One T-foil per demihull (absent: none).
    #[serde(default)]
    pub tfoil: Option<TFoilConfig>,
    /// One trim tab per demihull (absent: none).
    #[serde(default)]
    pub trimtab: Option<TrimTabConfig>,
}

impl ActuatorsConfig {
    /// Total planform areas `(A_T, A_F)` \[m²\] of the T-foils and of the trim tabs, all
    /// demihulls together (the design convention; 0 for an absent surface).
    pub fn total_areas_m2(&self) -> (f64, f64) {
        let n = self.demihulls as f64;
        (
            self.tfoil.as_ref().map_or(0.0, |f| n * f.area_m2),
            self.trimtab.as_ref().map_or(0.0, |t| n * t.area_m2),
        )
    }
}

/// A T-foil (per demihull) in a scenario file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TFoilConfig {
    /// Distance l_T of the foil forward of the origin (LCG) \[m\].
    pub lt_m: f64,
    /// Lateral offset of the port foil \[m\] (starboard mirrored). Default 0.
    #[serde(default)]
    pub y_m: f64,
    /// Submergence below the calm waterline \[m\] (needed with `include_orbital_velocity`).
    #[serde(default)]
    pub depth_m: Option<f64>,
    /// Planform area of **one** foil \[m²\] (file key `area_per_foil_m2`; the older key
    /// `area_m2` is read as the same). The design variable A_T is the total,
    /// `demihulls × area_per_foil_m2` ([`ActuatorsConfig::total_areas_m2`]).
    #[serde(rename = "area_per_foil_m2", alias = "area_m2")]
    pub area_m2: f64,
    /// Span \[m\] (give this or `aspect_ratio`).
    #[serde(default)]
    pub span_m: Option<f64>,
    /// Effective aspect ratio A_e of Eq. 9 (give this or `span_m`).
    #[serde(default)]
    pub aspect_ratio: Option<f64>,
    /// Angle limit \[deg\] (default 15).
    #[serde(default = "default_max_angle_deg")]
    pub max_angle_deg: f64,
    /// Lower angle limit \[deg\] (default −max_angle_deg).
    #[serde(default)]
    pub min_angle_deg: Option<f64>,
    /// Rate limit \[deg/s\] (default 30).
    #[serde(default = "default_rate_deg_s")]
    pub rate_limit_deg_s: f64,
    /// Servo time constant T_a \[s\] (default 0.1; 0 = no lag).
    #[serde(default = "default_time_constant_s")]
    pub time_constant_s: f64,
    /// Neutral angle \[deg\] (default 0).
    #[serde(default)]
    pub bias_deg: f64,
    /// Stall clip on α_eff \[deg\] (default 12).
    #[serde(default = "default_stall_deg")]
    pub stall_angle_deg: f64,
    /// Include the wave orbital velocity in α_eff (default false, as the paper).
    #[serde(default)]
    pub include_orbital_velocity: bool,
}

/// A trim tab (per demihull) in a scenario file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimTabConfig {
    /// Longitudinal position of the tab's centre of lift \[m\] (negative: aft of the LCG).
    pub x_m: f64,
    /// Lateral offset of the port tab \[m\] (starboard mirrored). Default 0.
    #[serde(default)]
    pub y_m: f64,
    /// Area of **one** tab \[m²\] (file key `area_per_foil_m2`; the older key `area_m2` is
    /// read as the same). The design variable A_F is the total, `demihulls ×
    /// area_per_foil_m2`.
    #[serde(rename = "area_per_foil_m2", alias = "area_m2")]
    pub area_m2: f64,
    /// Span \[m\] (give this, `aspect_ratio` or `lift_slope_per_rad`).
    #[serde(default)]
    pub span_m: Option<f64>,
    /// Effective aspect ratio for Eq. 9.
    #[serde(default)]
    pub aspect_ratio: Option<f64>,
    /// Measured lift slope C_Lδ \[1/rad\] (overrides Eq. 9).
    #[serde(default)]
    pub lift_slope_per_rad: Option<f64>,
    /// Upper angle limit \[deg\] (default 15).
    #[serde(default = "default_max_angle_deg")]
    pub max_angle_deg: f64,
    /// Lower angle limit \[deg\] (default 0: tabs deflect down only).
    #[serde(default)]
    pub min_angle_deg: f64,
    /// Rate limit \[deg/s\] (default 30).
    #[serde(default = "default_rate_deg_s")]
    pub rate_limit_deg_s: f64,
    /// Servo time constant \[s\] (default 0.1).
    #[serde(default = "default_time_constant_s")]
    pub time_constant_s: f64,
    /// Neutral angle \[deg\] (default 7.5, mid-range).
    #[serde(default = "default_tab_bias_deg")]
    pub bias_deg: f64,
}

/// The lifting surface of an actuator.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Surface {
    /// A T-foil.
    TFoil(TFoil),
    /// A trim tab.
    TrimTab(TrimTab),
}

/// Static description of an actuator (for controllers, metrics, logs).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ActuatorInfo {
    /// Name (`tfoil_port`, ...).
    pub name: String,
    /// Kind.
    pub kind: ActuatorKind,
    /// Servo limits.
    pub limits: ServoLimits,
    /// Longitudinal position \[m\].
    pub x_m: f64,
    /// Lateral position \[m\].
    pub y_m: f64,
}

/// Which part of the lift [`ActuatorSet::forces`] returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LiftMode {
    /// The whole (clipped) lift: for plants without foil terms.
    #[default]
    Full,
    /// Whole lift minus the linear motion- and wave-induced part `K·(α_eff − δ)`: for plants
    /// that carry [`LinearLiftTerms`] themselves.
    ControlAndNonlinear,
}

/// One actuator: a servo and a lifting surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    name: String,
    kind: ActuatorKind,
    surface: Surface,
    servo: Servo,
}

impl Actuator {
    /// An actuator from its parts.
    pub fn new(name: impl Into<String>, surface: Surface, limits: ServoLimits) -> Self {
        let kind = match surface {
            Surface::TFoil(_) => ActuatorKind::Tfoil,
            Surface::TrimTab(_) => ActuatorKind::Trimtab,
        };
        Self {
            name: name.into(),
            kind,
            surface,
            servo: Servo::new(limits),
        }
    }

    /// Name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Kind.
    pub fn kind(&self) -> ActuatorKind {
        self.kind
    }

    /// The lifting surface.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }

    /// The servo state.
    pub fn servo(&self) -> &Servo {
        &self.servo
    }

    /// Longitudinal position \[m\].
    pub fn x_m(&self) -> f64 {
        match &self.surface {
            Surface::TFoil(f) => f.x_m,
            Surface::TrimTab(t) => t.x_m,
        }
    }

    /// Lateral position \[m\].
    pub fn y_m(&self) -> f64 {
        match &self.surface {
            Surface::TFoil(f) => f.y_m,
            Surface::TrimTab(t) => t.y_m,
        }
    }

    /// z of the point where the orbital velocity is wanted (`−depth` for a T-foil whose
    /// `include_orbital_velocity` is set), or None.
    pub fn orbital_velocity_depth(&self) -> Option<f64> {
        match &self.surface {
            Surface::TFoil(f) if f.include_orbital_velocity => Some(-f.depth_m),
            _ => None,
        }
    }

    /// Static description.
    pub fn info(&self) -> ActuatorInfo {
        ActuatorInfo {
            name: self.name.clone(),
            kind: self.kind,
            limits: *self.servo.limits(),
            x_m: self.x_m(),
            y_m: self.y_m(),
        }
    }

    /// Force of the surface at its current angle.
    #[inline]
    pub fn force(
        &self,
        rho: f64,
        speed_mps: f64,
        inflow: &FoilInflow,
        mode: LiftMode,
    ) -> SurfaceForce {
        self.force_at(self.servo.angle_rad(), rho, speed_mps, inflow, mode)
    }

    /// Force of the surface at angle `delta` \[rad\] (e.g. the servo's mean angle over a step).
    #[inline]
    pub fn force_at(
        &self,
        delta: f64,
        rho: f64,
        speed_mps: f64,
        inflow: &FoilInflow,
        mode: LiftMode,
    ) -> SurfaceForce {
        let c = self.lift_constants(rho, speed_mps);
        c.force(delta, c.induced_angle(inflow), mode)
    }

    /// [`Actuator::force_at`] with the induced part of a T-foil's α_eff given
    /// (`induced_rad`, the [`TFoil::induced_angle`] of the hull motion and orbital velocity;
    /// ignored by a trim tab).
    #[inline]
    pub fn force_at_induced(
        &self,
        delta: f64,
        rho: f64,
        speed_mps: f64,
        induced_rad: f64,
        mode: LiftMode,
    ) -> SurfaceForce {
        self.lift_constants(rho, speed_mps)
            .force(delta, induced_rad, mode)
    }

    /// The constants of the surface's lift at ρ and U about the servo's bias (computed once
    /// per run by the closed loop; see [`LiftConstants`]).
    pub fn lift_constants(&self, rho: f64, speed_mps: f64) -> LiftConstants {
        let bias = self.servo.limits().bias_rad;
        match &self.surface {
            Surface::TFoil(f) => f.lift_constants(rho, speed_mps, bias),
            Surface::TrimTab(t) => t.lift_constants(rho, speed_mps, bias),
        }
    }

    /// Linear terms of the surface at speed U.
    pub fn linear_terms(&self, rho: f64, speed_mps: f64) -> LinearLiftTerms {
        match &self.surface {
            Surface::TFoil(f) => f.linear_terms(rho, speed_mps),
            Surface::TrimTab(t) => t.linear_terms(rho, speed_mps),
        }
    }
}

/// All ride-control actuators of the vessel, in a fixed order (T-foils, then trim tabs; port
/// before starboard). Indices in this order are the indices of demands and measurements.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ActuatorSet {
    actuators: Vec<Actuator>,
}

impl ActuatorSet {
    /// No actuators (naked hull).
    pub fn empty() -> Self {
        Self::default()
    }

    /// A set from explicit actuators (at most [`MAX_ACTUATORS`]).
    pub fn new(actuators: Vec<Actuator>) -> Result<Self, InvalidInput> {
        if actuators.len() > MAX_ACTUATORS {
            return Err(InvalidInput::new(
                "actuators",
                actuators.len(),
                format!("at most {MAX_ACTUATORS} actuators"),
            ));
        }
        Ok(Self { actuators })
    }

    /// Validate a file description. Error paths are relative to the actuators object.
    pub fn from_config(cfg: &ActuatorsConfig) -> Result<Self, InvalidInput> {
        let sides: &[(&str, f64)] = match cfg.demihulls {
            1 => &[("", 1.0)],
            2 => &[("_port", 1.0), ("_stbd", -1.0)],
            n => return Err(InvalidInput::new("demihulls", n, "1 or 2")),
        };
        let mut out = Vec::new();
        if let Some(f) = &cfg.tfoil {
            let (foil, limits) = tfoil_from_config(f).map_err(|e| e.within("tfoil"))?;
            for (suffix, sign) in sides {
                let mut foil = foil;
                foil.y_m *= sign;
                out.push(Actuator::new(
                    format!("tfoil{suffix}"),
                    Surface::TFoil(foil),
                    limits,
                ));
            }
        }
        if let Some(t) = &cfg.trimtab {
            let (tab, limits) = trimtab_from_config(t).map_err(|e| e.within("trimtab"))?;
            for (suffix, sign) in sides {
                let mut tab = tab;
                tab.y_m *= sign;
                out.push(Actuator::new(
                    format!("trimtab{suffix}"),
                    Surface::TrimTab(tab),
                    limits,
                ));
            }
        }
        Self::new(out)
    }

    /// Number of actuators.
    pub fn len(&self) -> usize {
        self.actuators.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.actuators.is_empty()
    }

    /// The actuators in order.
    pub fn actuators(&self) -> &[Actuator] {
        &self.actuators
    }

    /// Index of the actuator called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.actuators.iter().position(|a| a.name == name)
    }

    /// Static descriptions in order.
    pub fn infos(&self) -> Vec<ActuatorInfo> {
        self.actuators.iter().map(Actuator::info).collect()
    }

    /// Move the neutral angle of actuator `index` to `bias_rad` during a run (a servo
    /// command is `bias + demand` from its next update on; the state is kept). Refused
    /// unless the bias lies in the actuator's angle range, as `bias_deg` in a file.
    pub fn set_bias(&mut self, index: usize, bias_rad: f64) -> Result<(), InvalidInput> {
        let n = self.actuators.len();
        let a = self.actuators.get_mut(index).ok_or_else(|| {
            InvalidInput::new("actuators", index, format!("an actuator index < {n}"))
        })?;
        let l = a.servo.limits();
        let (min, max) = (l.min_rad.to_degrees(), l.max_rad.to_degrees());
        let deg = finite("bias_deg", bias_rad.to_degrees())?;
        if !(l.min_rad..=l.max_rad).contains(&bias_rad) {
            return Err(InvalidInput::new(
                "bias_deg",
                deg,
                format!("a number in [{min}, {max}]"),
            ));
        }
        a.servo.set_bias_rad(bias_rad);
        Ok(())
    }

    /// All servos back to rest at their bias.
    pub fn reset(&mut self) {
        for a in &mut self.actuators {
            a.servo.reset();
        }
    }

    /// Advance every servo by `dt` with command `bias + demand_rad[i]` held (a missing entry
    /// counts as 0).
    #[inline]
    pub fn update(&mut self, demand_rad: &[f64], dt: f64) {
        for (i, a) in self.actuators.iter_mut().enumerate() {
            let d = demand_rad.get(i).copied().unwrap_or(0.0);
            let bias = a.servo.limits().bias_rad;
            a.servo.update(bias + d, dt);
        }
    }

    /// Advance every servo like [`ActuatorSet::update`] and write each one's mean angle over
    /// the step ([`Servo::update_mean`]) into `mean_rad`.
    #[inline]
    pub fn update_mean(&mut self, demand_rad: &[f64], dt: f64, mean_rad: &mut [f64]) {
        for (i, (a, m)) in self
            .actuators
            .iter_mut()
            .zip(mean_rad.iter_mut())
            .enumerate()
        {
            let d = demand_rad.get(i).copied().unwrap_or(0.0);
            let bias = a.servo.limits().bias_rad;
            *m = a.servo.update_mean(bias + d, dt);
        }
    }

    /// Advance servo `i` by `dt` with command `bias + demand_rad` held and return its mean
    /// angle over the step ([`Servo::update_mean`]): one actuator of
    /// [`ActuatorSet::update_mean`]. Panics if `i` is out of range.
    #[inline]
    pub fn update_mean_one(&mut self, i: usize, demand_rad: f64, dt: f64) -> f64 {
        let a = &mut self.actuators[i];
        let bias = a.servo.limits().bias_rad;
        a.servo.update_mean(bias + demand_rad, dt)
    }

    /// Forces of every surface at the angles `angles_rad` (same order), into `out`, and the
    /// totals `(F3 [N], F5 [N·m])`; otherwise as [`ActuatorSet::forces`].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn forces_at(
        &self,
        angles_rad: &[f64],
        rho: f64,
        speed_mps: f64,
        hull: &FoilInflow,
        orbital_w_mps: &[f64],
        mode: LiftMode,
        out: &mut [SurfaceForce],
    ) -> (f64, f64) {
        let (mut f3, mut f5) = (0.0, 0.0);
        for (i, (a, &delta)) in self.actuators.iter().zip(angles_rad).enumerate() {
            let inflow = FoilInflow {
                orbital_w_mps: orbital_w_mps.get(i).copied().unwrap_or(0.0),
                ..*hull
            };
            let f = a.force_at(delta, rho, speed_mps, &inflow, mode);
            f3 += f.force_n;
            f5 += f.moment_nm;
            if let Some(o) = out.get_mut(i) {
                *o = f;
            }
        }
        (f3, f5)
    }

    /// True when servos `i` and `j` agree bit for bit ([`Servo::same_bits`]). Panics if an
    /// index is out of range.
    pub fn servos_same_bits(&self, i: usize, j: usize) -> bool {
        self.actuators[i].servo.same_bits(&self.actuators[j].servo)
    }

    /// [`ActuatorSet::update_mean_one`] for servo `i`, and servo `j > i` given the resulting
    /// state: what its own update would give when the two agreed bit for bit
    /// ([`ActuatorSet::servos_same_bits`]) before the step and `j` got the same demand (the
    /// closed loop moves a port/starboard twin this way). Returns the mean angle of both.
    /// Panics unless `i < j < len`.
    #[inline]
    pub fn update_mean_pair(&mut self, i: usize, j: usize, demand_rad: f64, dt: f64) -> f64 {
        let (lo, hi) = self.actuators.split_at_mut(j);
        let a = &mut lo[i].servo;
        let bias = a.limits().bias_rad;
        let mean = a.update_mean(bias + demand_rad, dt);
        hi[0].servo.copy_state_from(a);
        mean
    }

    /// Actual angles into `out` (absolute, rad).
    pub fn angles_into(&self, out: &mut [f64]) {
        for (o, a) in out.iter_mut().zip(&self.actuators) {
            *o = a.servo.angle_rad();
        }
    }

    /// Forces of every surface at their current angles, into `out` (same order), and the
    /// totals `(F3 [N], F5 [N·m])`. `orbital_w_mps[i]` is the orbital velocity at actuator i
    /// (ignored unless that foil includes it; may be shorter than the set).
    #[inline]
    pub fn forces(
        &self,
        rho: f64,
        speed_mps: f64,
        hull: &FoilInflow,
        orbital_w_mps: &[f64],
        mode: LiftMode,
        out: &mut [SurfaceForce],
    ) -> (f64, f64) {
        let mut angles = [0.0; MAX_ACTUATORS];
        self.angles_into(&mut angles);
        self.forces_at(&angles, rho, speed_mps, hull, orbital_w_mps, mode, out)
    }

    /// Sum of the linear terms of all surfaces (added mass, damping, stiffness, control
    /// derivatives per radian of each surface are summed: use [`Actuator::linear_terms`] for
    /// one surface's control column).
    pub fn linear_terms(&self, rho: f64, speed_mps: f64) -> LinearLiftTerms {
        let mut s = LinearLiftTerms::default();
        for a in &self.actuators {
            let t = a.linear_terms(rho, speed_mps);
            s.lift_per_rad += t.lift_per_rad;
            s.f3_per_rad += t.f3_per_rad;
            s.f5_per_rad += t.f5_per_rad;
            s.b33 += t.b33;
            s.b35 += t.b35;
            s.b53 += t.b53;
            s.b55 += t.b55;
            s.c35 += t.c35;
            s.c55 += t.c55;
            s.f3_per_w += t.f3_per_w;
            s.f5_per_w += t.f5_per_w;
            s.a33 += t.a33;
            s.a35 += t.a35;
            s.a55 += t.a55;
        }
        s
    }
}

fn aspect_ratio(area: f64, span: Option<f64>, ar: Option<f64>) -> Result<f64, InvalidInput> {
    match (span, ar) {
        (Some(s), None) => Ok(SPAN_M.check("span_m", s)?.powi(2) / area),
        (None, Some(a)) => ASPECT_RATIO.check("aspect_ratio", a),
        _ => Err(InvalidInput::new(
            "aspect_ratio",
            "none or both of span_m, aspect_ratio",
            "exactly one of span_m, aspect_ratio",
        )),
    }
}

fn servo_limits(
    min_deg: f64,
    max_deg: f64,
    rate_deg_s: f64,
    time_constant_s: f64,
    bias_deg: f64,
) -> Result<ServoLimits, InvalidInput> {
    let max = crate::error::in_range("max_angle_deg", max_deg, -90.0, 90.0)?;
    let min = crate::error::in_range("min_angle_deg", min_deg, -90.0, 90.0)?;
    if min >= max {
        return Err(InvalidInput::new(
            "min_angle_deg",
            min,
            format!("< max_angle_deg ({max})"),
        ));
    }
    let rate = RATE_LIMIT_DEG_S.check("rate_limit_deg_s", rate_deg_s)?;
    let tc = TIME_CONSTANT_S.check("time_constant_s", time_constant_s)?;
    let bias = finite("bias_deg", bias_deg)?;
    if bias < min || bias > max {
        return Err(InvalidInput::new(
            "bias_deg",
            bias,
            format!("a number in [{min}, {max}]"),
        ));
    }
    Ok(ServoLimits {
        min_rad: min.to_radians(),
        max_rad: max.to_radians(),
        rate_rad_s: rate.to_radians(),
        time_constant_s: tc,
        bias_rad: bias.to_radians(),
    })
}

fn tfoil_from_config(c: &TFoilConfig) -> Result<(TFoil, ServoLimits), InvalidInput> {
    let x = POSITION_M.check("lt_m", c.lt_m)?;
    let y = POSITION_M.check("y_m", c.y_m)?;
    let area = FOIL_AREA_M2.check("area_per_foil_m2", c.area_m2)?;
    let ar = aspect_ratio(area, c.span_m, c.aspect_ratio)?;
    let stall = crate::error::in_range("stall_angle_deg", c.stall_angle_deg, 0.0, 90.0)?;
    if stall <= 0.0 {
        return Err(InvalidInput::new(
            "stall_angle_deg",
            stall,
            "a number in (0, 90]",
        ));
    }
    let depth = match c.depth_m {
        Some(d) => {
            if !(d.is_finite() && (0.0..=DRAUGHT_M.hi).contains(&d)) {
                return Err(InvalidInput::new(
                    "depth_m",
                    d,
                    format!("a number in [0, {}] m (below the waterline)", DRAUGHT_M.hi),
                ));
            }
            d
        }
        None if c.include_orbital_velocity => {
            return Err(InvalidInput::new(
                "depth_m",
                "missing",
                "the foil's submergence [m] when include_orbital_velocity is true",
            ))
        }
        None => 0.0,
    };
    let max = c.max_angle_deg;
    let limits = servo_limits(
        c.min_angle_deg.unwrap_or(-max),
        max,
        c.rate_limit_deg_s,
        c.time_constant_s,
        c.bias_deg,
    )?;
    Ok((
        TFoil {
            x_m: x,
            y_m: y,
            depth_m: depth,
            area_m2: area,
            aspect_ratio: ar,
            cl_alpha: lift_slope_eq9(ar),
            stall_rad: stall.to_radians(),
            include_orbital_velocity: c.include_orbital_velocity,
        },
        limits,
    ))
}

fn trimtab_from_config(c: &TrimTabConfig) -> Result<(TrimTab, ServoLimits), InvalidInput> {
    let x = POSITION_M.check("x_m", c.x_m)?;
    let y = POSITION_M.check("y_m", c.y_m)?;
    let area = FOIL_AREA_M2.check("area_per_foil_m2", c.area_m2)?;
    let cl_delta = match (c.lift_slope_per_rad, c.span_m, c.aspect_ratio) {
        (Some(k), None, None) => crate::error::in_range("lift_slope_per_rad", k, 1e-3, 20.0)?,
        (None, s, a) => lift_slope_eq9(aspect_ratio(area, s, a)?),
        _ => {
            return Err(InvalidInput::new(
                "lift_slope_per_rad",
                "given with span_m or aspect_ratio",
                "exactly one of lift_slope_per_rad, span_m, aspect_ratio",
            ))
        }
    };
    let limits = servo_limits(
        c.min_angle_deg,
        c.max_angle_deg,
        c.rate_limit_deg_s,
        c.time_constant_s,
        c.bias_deg,
    )?;
    Ok((
        TrimTab {
            x_m: x,
            y_m: y,
            area_m2: area,
            cl_delta,
        },
        limits,
    ))
}
