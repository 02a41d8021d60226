//! Lift of the T-foil and of the trim tab, their linear terms and the foil's added mass.

use super::LiftMode;

/// Lift slope of Zhu & Ma (2020) Eq. 9, `C_Lα = 1.8π A_e/(1.8 + sqrt(A_e² + 4))` \[1/rad\], for
/// effective aspect ratio `A_e` (a Helmbold-type low-aspect-ratio correction).
#[inline]
pub fn lift_slope_eq9(aspect_ratio: f64) -> f64 {
    1.8 * std::f64::consts::PI * aspect_ratio / (1.8 + (aspect_ratio * aspect_ratio + 4.0).sqrt())
}

/// Speed below which lifting surfaces produce no force \[m/s\]: the motion-induced angle has
/// 1/U in it and the lift ½ρU² vanishes with U, so at (near) zero speed the surfaces are off.
pub const MIN_LIFT_SPEED_MPS: f64 = 1e-3;

/// Rigid-body motion of the hull at the foil, plus the wave's vertical orbital velocity there.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FoilInflow {
    /// Heave velocity η̇3 \[m/s\] (up positive).
    pub heave_vel_mps: f64,
    /// Pitch η5 \[rad\] (bow down positive).
    pub pitch_rad: f64,
    /// Pitch rate η̇5 \[rad/s\] (bow down positive).
    pub pitch_rate_rad_s: f64,
    /// Vertical orbital velocity w of the incident wave at the foil \[m/s\] (up positive); used
    /// only when the foil's `include_orbital_velocity` is set.
    pub orbital_w_mps: f64,
}

/// Force of one lifting surface at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SurfaceForce {
    /// Effective angle of attack before the stall clip \[rad\].
    pub alpha_eff_rad: f64,
    /// True when the stall clip was active.
    pub stalled: bool,
    /// Vertical force on the hull \[N\] (up positive), perturbation about the bias equilibrium.
    pub force_n: f64,
    /// Pitch moment about the origin \[N·m\] (bow down positive): `M5 = −x F`.
    pub moment_nm: f64,
}

/// Linear (small-angle, unstalled) hydrodynamic terms of a lifting surface at x, for a plant
/// written `M η̈ + B η̇ + C η = F` in (heave, pitch bow-down):
/// `F3 = K [δ − η5 + (w − η̇3 + x η̇5)/U]`, `F5 = −x F3`, `K = ½ρU² A C_Lα`.
/// For the trim tab only the δ terms are non-zero.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct LinearLiftTerms {
    /// Lift per radian, `K = ½ρU²A C_Lα` \[N/rad\].
    pub lift_per_rad: f64,
    /// Heave force per radian of surface angle, `∂F3/∂δ = K` \[N/rad\].
    pub f3_per_rad: f64,
    /// Pitch moment per radian of surface angle, `∂F5/∂δ = −x K` \[N·m/rad\].
    pub f5_per_rad: f64,
    /// Added damping `B33 = K/U` \[N s/m\].
    pub b33: f64,
    /// `B35 = −x K/U` \[N s\].
    pub b35: f64,
    /// `B53 = −x K/U` \[N s\].
    pub b53: f64,
    /// `B55 = x² K/U` \[N m s\].
    pub b55: f64,
    /// `C35 = K` \[N/rad\] (from the −η5 incidence).
    pub c35: f64,
    /// `C55 = −x K` \[N m/rad\] (a forward foil is destabilising in pitch).
    pub c55: f64,
    /// Heave force per m/s of orbital velocity, `K/U` \[N s/m\] (0 when switched off).
    pub f3_per_w: f64,
    /// Pitch moment per m/s of orbital velocity, `−x K/U` \[N s\] (0 when switched off).
    pub f5_per_w: f64,
    /// Added mass `A33` \[kg\] of the surface (foil only).
    pub a33: f64,
    /// `A35 = A53 = −x m_a` \[kg m\].
    pub a35: f64,
    /// `A55 = x² m_a` \[kg m²\].
    pub a55: f64,
}

/// A bow T-foil: a horizontal lifting surface (the flap/foil angle δ is the control) at
/// `x = l_T` forward of the origin.
///
/// ## Angle of attack (signs for this crate's conventions)
///
/// The foil moves forward at U, so the water meets it at −U in the ship frame. Its angle of
/// attack (nose up relative to the oncoming flow positive, giving upward lift) is
///
/// `α_eff = δ − η5 + (w − η̇3 + l_T η̇5)/U`
///
/// - `δ`: the foil (or flap) angle, trailing edge down / nose up positive;
/// - `−η5`: pitch is bow **down** positive here, and a bow-down rotation pitches the foil nose
///   down by the same angle;
/// - `−η̇3/U`: a rising foil sees the water coming from above, reducing the incidence;
/// - `+l_T η̇5/U`: the foil's own vertical velocity is `η̇3 − l_T η̇5` (point x moves by
///   `s(x) = η3 − x η5`), so a bow-down pitch rate moves the foil down, raising the incidence;
/// - `+w/U`: an upward orbital velocity raises the incidence (optional; the paper omits it).
///
/// This is Zhu & Ma (2020) Eq. 8, `ξ5 + (−ξ̇3 − l_T ξ̇5)/U`, with their pitch ξ5 bow-up
/// (`ξ5 = −η5`), and the timedomain.md §2.2 form with θ bow-up. Consequences (test
/// `foil_lift_signs`): the fixed foil adds heave damping `K/U` and pitch damping `l_T² K/U`,
/// and a destabilising pitch stiffness `−l_T K` (K = ½ρU²A C_Lα).
///
/// ## Stall
///
/// α_eff is clipped to `±α_stall` (default 12°, below the static stall of thick sections and
/// leaving margin for cavitation at 40 kn, timedomain.md §2.2), so the lift saturates.
///
/// ## Added mass
///
/// The 2-D flat-plate heave added mass `ρπc²/4` per unit span (Newman 1977, *Marine
/// Hydrodynamics*, §4.13: `ρπa²` for half-chord a), times the span: `m_a = ρπc²s/4`. No
/// finite-span reduction is applied (it over-estimates by ~`AR/sqrt(1+AR²)`, i.e. ~5 % at
/// AR = 3; small beside the hull's A33).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TFoil {
    /// Longitudinal position l_T forward of the origin \[m\].
    pub x_m: f64,
    /// Lateral position \[m\] (port positive).
    pub y_m: f64,
    /// Submergence of the foil below the calm waterline \[m\] (≥ 0).
    pub depth_m: f64,
    /// Planform area A_T \[m²\].
    pub area_m2: f64,
    /// Effective aspect ratio A_e.
    pub aspect_ratio: f64,
    /// Lift slope C_Lα \[1/rad\] (Eq. 9 of Zhu & Ma 2020).
    pub cl_alpha: f64,
    /// Stall clip on α_eff \[rad\].
    pub stall_rad: f64,
    /// Whether the wave orbital velocity enters α_eff.
    pub include_orbital_velocity: bool,
}

impl TFoil {
    /// Span `s = sqrt(A·A_e)` \[m\].
    pub fn span_m(&self) -> f64 {
        (self.area_m2 * self.aspect_ratio).sqrt()
    }

    /// Mean chord `c = A/s` \[m\].
    pub fn chord_m(&self) -> f64 {
        self.area_m2 / self.span_m()
    }

    /// Flat-plate added mass `m_a = ρπc²s/4` \[kg\].
    pub fn added_mass_kg(&self, rho: f64) -> f64 {
        let c = self.chord_m();
        rho * std::f64::consts::PI * c * c * self.span_m() / 4.0
    }

    /// Motion- and wave-induced part of α_eff, `−η5 + (w − η̇3 + l_T η̇5)/U` \[rad\].
    #[inline]
    pub fn induced_angle(&self, speed_mps: f64, inflow: &FoilInflow) -> f64 {
        if speed_mps < MIN_LIFT_SPEED_MPS {
            return 0.0;
        }
        let w = if self.include_orbital_velocity {
            inflow.orbital_w_mps
        } else {
            0.0
        };
        -inflow.pitch_rad
            + (w - inflow.heave_vel_mps + self.x_m * inflow.pitch_rate_rad_s) / speed_mps
    }

    /// Lift and moment at foil angle `delta_rad`, as a perturbation about the equilibrium
    /// with the foil at `bias_rad` and the hull at rest:
    /// `F = ½ρU²A C_Lα [clip(α_eff) − clip(δ_bias)]`, `M5 = −l_T F`.
    #[inline]
    pub fn force(
        &self,
        rho: f64,
        speed_mps: f64,
        delta_rad: f64,
        bias_rad: f64,
        inflow: &FoilInflow,
    ) -> SurfaceForce {
        self.force_induced(
            rho,
            speed_mps,
            delta_rad,
            bias_rad,
            self.induced_angle(speed_mps, inflow),
        )
    }

    /// [`TFoil::force`] with the induced part of α_eff given (`induced_rad`, e.g. evaluated
    /// as one derived plant channel: see [`crate::sim::Stepper::add_channel`]).
    #[inline]
    pub fn force_induced(
        &self,
        rho: f64,
        speed_mps: f64,
        delta_rad: f64,
        bias_rad: f64,
        induced_rad: f64,
    ) -> SurfaceForce {
        self.lift_constants(rho, speed_mps, bias_rad)
            .force(delta_rad, induced_rad, LiftMode::Full)
    }

    /// The constants of this foil's lift at ρ, U and bias angle (see [`LiftConstants`]).
    pub fn lift_constants(&self, rho: f64, speed_mps: f64, bias_rad: f64) -> LiftConstants {
        LiftConstants {
            foil: true,
            lifting: speed_mps >= MIN_LIFT_SPEED_MPS,
            include_orbital: self.include_orbital_velocity,
            k: 0.5 * rho * speed_mps * speed_mps * self.area_m2 * self.cl_alpha,
            x_m: self.x_m,
            speed_mps,
            stall_rad: self.stall_rad,
            alpha0_rad: bias_rad.clamp(-self.stall_rad, self.stall_rad),
            bias_rad,
        }
    }

    /// Linear terms at speed U (see [`LinearLiftTerms`]).
    pub fn linear_terms(&self, rho: f64, speed_mps: f64) -> LinearLiftTerms {
        let x = self.x_m;
        let ma = self.added_mass_kg(rho);
        let (a33, a35, a55) = (ma, -x * ma, x * x * ma);
        if speed_mps < MIN_LIFT_SPEED_MPS {
            return LinearLiftTerms {
                a33,
                a35,
                a55,
                ..Default::default()
            };
        }
        let k = 0.5 * rho * speed_mps * speed_mps * self.area_m2 * self.cl_alpha;
        let ku = k / speed_mps;
        let fw = if self.include_orbital_velocity {
            ku
        } else {
            0.0
        };
        LinearLiftTerms {
            lift_per_rad: k,
            f3_per_rad: k,
            f5_per_rad: -x * k,
            b33: ku,
            b35: -x * ku,
            b53: -x * ku,
            b55: x * x * ku,
            c35: k,
            c55: -x * k,
            f3_per_w: fw,
            f5_per_w: -x * fw,
            a33,
            a35,
            a55,
        }
    }
}

/// A transom trim tab (flap): lift `F = ½ρU²A C_Lδ (δ − δ_bias)` at `x` (the transom), up for
/// a trailing-edge-down deflection, so `M5 = −x F` is bow-down for x < 0.
///
/// Model: the paper's lift-slope form (Zhu & Ma 2020, Eq. 8 for the tab), with `C_Lδ` from
/// Eq. 9 at the tab's effective aspect ratio unless a measured `lift_slope_per_rad` is given
/// (e.g. Savitsky & Brown's (1976) planing-flap correlation, recalled as `ΔC_L = 0.046 λ_f σ δ°`
/// on beam², i.e. `C_Lδ ≈ 0.046/deg = 2.64/rad` on the flap area — \[K\], verify before use).
/// The tab sits in the hull's boundary flow, so it sees no motion-induced incidence of its own
/// here: those effects belong to the hull's strip-theory coefficients. It is linear in δ (the
/// 0…15° mechanical range stays below flap stall), and its added mass is neglected (a flap
/// flush with the hull bottom moves little water).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrimTab {
    /// Longitudinal position of the tab's centre of lift \[m\] (negative: aft of the origin).
    pub x_m: f64,
    /// Lateral position \[m\] (port positive).
    pub y_m: f64,
    /// Tab area A_F \[m²\].
    pub area_m2: f64,
    /// Lift slope C_Lδ \[1/rad\].
    pub cl_delta: f64,
}

impl TrimTab {
    /// Lift and moment at tab angle `delta_rad` as a perturbation about `bias_rad`.
    #[inline]
    pub fn force(&self, rho: f64, speed_mps: f64, delta_rad: f64, bias_rad: f64) -> SurfaceForce {
        self.lift_constants(rho, speed_mps, bias_rad)
            .force(delta_rad, 0.0, LiftMode::Full)
    }

    /// The constants of this tab's lift at ρ, U and bias angle (see [`LiftConstants`]).
    pub fn lift_constants(&self, rho: f64, speed_mps: f64, bias_rad: f64) -> LiftConstants {
        LiftConstants {
            foil: false,
            lifting: true,
            include_orbital: false,
            k: 0.5 * rho * speed_mps * speed_mps * self.area_m2 * self.cl_delta,
            x_m: self.x_m,
            speed_mps,
            stall_rad: f64::INFINITY,
            alpha0_rad: bias_rad,
            bias_rad,
        }
    }

    /// Linear terms at speed U: only the control derivatives are non-zero.
    pub fn linear_terms(&self, rho: f64, speed_mps: f64) -> LinearLiftTerms {
        let k = 0.5 * rho * speed_mps * speed_mps * self.area_m2 * self.cl_delta;
        LinearLiftTerms {
            lift_per_rad: k,
            f3_per_rad: k,
            f5_per_rad: -self.x_m * k,
            ..Default::default()
        }
    }
}

/// What one surface's lift needs per step at a fixed density, speed and bias, computed once
/// ([`TFoil::lift_constants`], [`TrimTab::lift_constants`],
/// [`crate::actuators::Actuator::lift_constants`]): the closed loop evaluates
/// [`LiftConstants::force`] every step without recomputing `K = ½ρU²A C_L` or matching on the
/// surface kind. Bitwise the same forces as [`TFoil::force`] and [`TrimTab::force`] (those
/// call it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LiftConstants {
    /// A T-foil (else a trim tab).
    foil: bool,
    /// U ≥ [`MIN_LIFT_SPEED_MPS`] (a foil below it gives no force).
    lifting: bool,
    /// The foil's `include_orbital_velocity`.
    include_orbital: bool,
    /// `K = ½ρU²A C_L` \[N/rad\].
    k: f64,
    /// Position x \[m\].
    x_m: f64,
    /// U \[m/s\].
    speed_mps: f64,
    /// Stall clip \[rad\] (∞ for a tab).
    stall_rad: f64,
    /// `clip(δ_bias)` \[rad\].
    alpha0_rad: f64,
    /// `δ_bias` \[rad\].
    bias_rad: f64,
}

impl LiftConstants {
    /// `K = ½ρU²A C_L` \[N/rad\].
    pub fn lift_per_rad(&self) -> f64 {
        self.k
    }

    /// True for a T-foil.
    pub fn is_foil(&self) -> bool {
        self.foil
    }

    /// True when the two agree bit for bit in every field (then they give the same force
    /// bits from the same angles).
    pub fn same_bits(&self, other: &LiftConstants) -> bool {
        let f = |x: f64, y: f64| x.to_bits() == y.to_bits();
        self.foil == other.foil
            && self.lifting == other.lifting
            && self.include_orbital == other.include_orbital
            && f(self.k, other.k)
            && f(self.x_m, other.x_m)
            && f(self.speed_mps, other.speed_mps)
            && f(self.stall_rad, other.stall_rad)
            && f(self.alpha0_rad, other.alpha0_rad)
            && f(self.bias_rad, other.bias_rad)
    }

    /// The motion- and wave-induced part of α_eff (0 for a tab; [`TFoil::induced_angle`]).
    #[inline]
    pub fn induced_angle(&self, inflow: &FoilInflow) -> f64 {
        if !self.foil || self.speed_mps < MIN_LIFT_SPEED_MPS {
            return 0.0;
        }
        let w = if self.include_orbital {
            inflow.orbital_w_mps
        } else {
            0.0
        };
        -inflow.pitch_rad
            + (w - inflow.heave_vel_mps + self.x_m * inflow.pitch_rate_rad_s) / self.speed_mps
    }

    /// Force at surface angle `delta_rad` with induced angle `induced_rad` (a foil's; ignored
    /// for a tab): a foil gives `K (clip(δ + α_ind) − clip(δ_bias))` ([`LiftMode::Full`]) or
    /// that minus the linear induced part `K α_ind` ([`LiftMode::ControlAndNonlinear`]), a tab
    /// `K (δ − δ_bias)`; moment `−x F`.
    #[inline]
    pub fn force(&self, delta_rad: f64, induced_rad: f64, mode: LiftMode) -> SurfaceForce {
        if !self.foil {
            let force = self.k * (delta_rad - self.bias_rad);
            return SurfaceForce {
                alpha_eff_rad: delta_rad,
                stalled: false,
                force_n: force,
                moment_nm: -self.x_m * force,
            };
        }
        let alpha = delta_rad + induced_rad;
        let clipped = alpha.clamp(-self.stall_rad, self.stall_rad);
        let mut force = if self.lifting {
            self.k * (clipped - self.alpha0_rad)
        } else {
            0.0
        };
        if mode == LiftMode::ControlAndNonlinear {
            force -= self.k * induced_rad;
        }
        SurfaceForce {
            alpha_eff_rad: alpha,
            stalled: alpha.abs() > self.stall_rad,
            force_n: force,
            moment_nm: -self.x_m * force,
        }
    }
}
