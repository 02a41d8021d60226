//! Appendage drag of the T-foils and trim tabs at the design speed: the price of size that the
//! motion objectives alone do not put on a design (module docs of [`crate::design::problem`]:
//! without it every Pareto design sits at the largest foils and tabs the bounds allow).
//!
//! For each surface, with `q = ½ρU²`, `A` the total planform area of its `n` identical surfaces,
//! `c` the chord of one of them and `Re = U c / ν`:
//!
//! - **friction and form drag** `D_f = q · k_w A · C_F(Re) · (1 + k)`, with the ITTC-1957
//!   model-ship correlation line `C_F = 0.075 / (log10 Re − 2)²` (ITTC 1957; ITTC Recommended
//!   Procedure 7.5-02-02-01), the wetted area `k_w A` (T-foil: both faces, `k_w = 2`; trim
//!   tab: the lower face only, `k_w = 1`, its upper face lies in the transom's dead water) and
//!   the form factor of a streamlined section of thickness ratio `t/c`,
//!   `1 + k = 1 + 2 (t/c) + 60 (t/c)⁴` (S. F. Hoerner, *Fluid-Dynamic Drag*, 1965, ch. 6,
//!   Eq. 6);
//! - **the tab's deflection drag** `D_δ = L₀ tan δ₀`: the force on a flat flap deflected by its
//!   bias `δ₀` is normal to the flap, so its lift `L₀ = q A C_Lα δ₀` (Zhu & Ma 2020, Eq. 9)
//!   comes with a drag component `L₀ tan δ₀`. A T-foil has no mean deflection (its mean lift
//!   and so its mean induced drag are zero).
//!
//! - **the induced drag of the fluctuating lift** ([`induced_drag_n`]): a surface of
//!   planform area `S` and aspect ratio `AR` carrying the lift `L(t)` has the induced drag
//!   `D_i = q S C_L²/(π e AR) = L²/(q S π e AR)` (the `C_D = C_D0 + C_L²/(π e AR)` of the
//!   lift-drag model in MSS `coeffLiftDrag.m`, with its Oswald factor `e = 0.7`,
//!   [`SPAN_EFFICIENCY`]; timedomain.md §2.2); its time mean is `mean(L²)/(q S π e AR)`.
//!   The time-domain evaluator takes `mean(L²)` from the simulated lift of every surface
//!   (the whole lift of a T-foil: deflection plus motion-induced angle of attack, stall
//!   clipped; a tab's lift about its bias, the bias lift being priced by its deflection drag
//!   above); the frequency-domain evaluator from the spectral variance of the same linear
//!   lift. For `n` identical surfaces sharing the total lift and area the sum over them is
//!   the same expression in the totals. This is the part of the price of size that grows with
//!   how hard the controller drives the surfaces.
//!
//! What it leaves out, on purpose: the struts and their junctions, spray and ventilation. It is a static, deterministic function of the
//! design, cheap enough to be an objective next to simulated motions: the Pareto set then
//! shows how much motion each newton of appendage drag buys.
//!
//! The defaults are for seawater at 15 °C: `ν = 1.19e-6 m²/s` (μ = 1.220e-3 Pa·s from
//! Sharqawy, Lienhard & Zubair 2010, *Desalination and Water Treatment* 16, Eq. 22, at
//! S = 35 g/kg, over ρ = 1026 kg/m³), and a 12 %-thick section (NACA 0012-like).
//!
//! ## References
//!
//! 1. ITTC, *Recommended Procedures and Guidelines* 7.5-02-02-01 (resistance tests): the
//!    1957 correlation line.
//! 2. S. F. Hoerner, *Fluid-Dynamic Drag* (1965), ch. 6.
//! 3. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *Journal of Hydrodynamics* 32 (2020), Eq. 9.

use super::stability::{LiftingSurface, SurfaceKind};
use crate::error::InvalidInput;
use serde::{Deserialize, Serialize};

/// Parameters of the drag estimate (the scenario's `design.drag`; every field optional).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DragModel {
    /// Kinematic viscosity of the water \[m²/s\] (default 1.19e-6, seawater at 15 °C).
    pub kinematic_viscosity_m2_s: f64,
    /// Section thickness ratio t/c of the foils and tabs (default 0.12).
    pub thickness_ratio: f64,
}

impl Default for DragModel {
    fn default() -> Self {
        Self {
            kinematic_viscosity_m2_s: 1.19e-6,
            thickness_ratio: 0.12,
        }
    }
}

impl DragModel {
    /// Check the parameters: viscosity in (0, 1e-4] m²/s, thickness ratio in [0, 0.3].
    pub fn validate(&self) -> Result<(), InvalidInput> {
        let nu = self.kinematic_viscosity_m2_s;
        if !(nu > 0.0 && nu <= 1e-4) {
            return Err(InvalidInput::new(
                "design.drag.kinematic_viscosity_m2_s",
                nu,
                "in (0, 1e-4] m²/s (water: about 1e-6)",
            ));
        }
        let tc = self.thickness_ratio;
        if !(0.0..=0.3).contains(&tc) {
            return Err(InvalidInput::new(
                "design.drag.thickness_ratio",
                tc,
                "in [0, 0.3]",
            ));
        }
        Ok(())
    }

    /// Hoerner's form factor `1 + 2 (t/c) + 60 (t/c)⁴`.
    pub fn form_factor(&self) -> f64 {
        let tc = self.thickness_ratio;
        1.0 + 2.0 * tc + 60.0 * tc.powi(4)
    }

    /// Drag of one lifting surface (all its `count` copies) \[N\] at `speed_mps`, the trim
    /// tab deflected by its bias `tab_bias_rad` (see the module docs).
    pub fn surface_drag_n(
        &self,
        s: &LiftingSurface,
        rho_kg_m3: f64,
        speed_mps: f64,
        tab_bias_rad: f64,
    ) -> f64 {
        if s.area_m2 <= 0.0 || speed_mps <= 0.0 {
            return 0.0;
        }
        let q = 0.5 * rho_kg_m3 * speed_mps * speed_mps;
        let re = speed_mps * s.chord_m() / self.kinematic_viscosity_m2_s;
        let cf = ittc57_friction(re);
        match s.kind {
            SurfaceKind::TFoil => q * 2.0 * s.area_m2 * cf * self.form_factor(),
            SurfaceKind::TrimTab => {
                let lift0 = q * s.area_m2 * s.lift_slope_per_rad() * tab_bias_rad;
                q * s.area_m2 * cf * self.form_factor() + lift0 * tab_bias_rad.tan()
            }
        }
    }

    /// Total appendage drag of `surfaces` \[N\].
    pub fn appendage_drag_n(
        &self,
        surfaces: &[LiftingSurface],
        rho_kg_m3: f64,
        speed_mps: f64,
        tab_bias_rad: f64,
    ) -> f64 {
        surfaces
            .iter()
            .map(|s| self.surface_drag_n(s, rho_kg_m3, speed_mps, tab_bias_rad))
            .fold(0.0, |a, d| a + d) // (`sum` of nothing is −0.0)
    }
}

/// Oswald (span) efficiency factor `e` of the induced drag, 0.7 as in the lift-drag model of
/// MSS `coeffLiftDrag.m` (timedomain.md §2.2).
pub const SPAN_EFFICIENCY: f64 = 0.7;

/// Mean induced drag \[N\] of a lifting surface (or `n` identical ones with the totals) of
/// planform area `area_m2` and aspect ratio `aspect_ratio` whose lift has the mean square
/// `mean_lift_sq_n2` \[N²\] at the dynamic pressure `q_pa` = ½ρU²:
/// `mean(L²)/(q S π e AR)` with `e` = [`SPAN_EFFICIENCY`] (see the module docs). 0 when any
/// input is not positive.
pub fn induced_drag_n(mean_lift_sq_n2: f64, q_pa: f64, area_m2: f64, aspect_ratio: f64) -> f64 {
    if !(mean_lift_sq_n2 > 0.0 && q_pa > 0.0 && area_m2 > 0.0 && aspect_ratio > 0.0) {
        return 0.0;
    }
    mean_lift_sq_n2 / (q_pa * area_m2 * std::f64::consts::PI * SPAN_EFFICIENCY * aspect_ratio)
}

/// ITTC-1957 model-ship correlation line `C_F = 0.075 / (log10 Re − 2)²`. Below Re = 1e4
/// (outside any foil's range; the line's pole is at Re = 100) the value at 1e4 is returned.
pub fn ittc57_friction(re: f64) -> f64 {
    let l = re.max(1e4).log10() - 2.0;
    0.075 / (l * l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn ittc57_known_values() {
        // log10(1e6) − 2 = 4: 0.075/16; log10(1e9) − 2 = 7: 0.075/49.
        assert_relative_eq!(ittc57_friction(1e6), 0.075 / 16.0, max_relative = 1e-15);
        assert_relative_eq!(ittc57_friction(1e9), 0.075 / 49.0, max_relative = 1e-15);
        assert_relative_eq!(
            ittc57_friction(10.0),
            ittc57_friction(1e4),
            max_relative = 0.0
        );
    }

    #[test]
    fn induced_drag_is_cl_squared_over_pi_e_ar() {
        // C_L = 0.3 on 0.02 m² of AR 3 at q = 7000 Pa: D = q S C_L²/(π e AR).
        let (q, s, ar, cl) = (7000.0, 0.02, 3.0, 0.3);
        let lift = q * s * cl;
        let expect = q * s * cl * cl / (std::f64::consts::PI * SPAN_EFFICIENCY * ar);
        assert_relative_eq!(
            induced_drag_n(lift * lift, q, s, ar),
            expect,
            max_relative = 1e-14
        );
        // n identical surfaces with the totals: the same drag as n times one.
        let one = induced_drag_n((lift / 2.0).powi(2), q, s / 2.0, ar);
        assert_relative_eq!(
            2.0 * one,
            induced_drag_n(lift * lift, q, s, ar),
            max_relative = 1e-14
        );
        assert_eq!(induced_drag_n(0.0, q, s, ar).to_bits(), 0.0f64.to_bits());
    }

    #[test]
    fn hoerner_form_factor_of_a_12_percent_section() {
        // 1 + 0.24 + 60·0.12⁴ = 1.25244…
        let m = DragModel::default();
        assert_relative_eq!(
            m.form_factor(),
            1.0 + 0.24 + 60.0 * 0.12f64.powi(4),
            max_relative = 1e-15
        );
    }

    #[test]
    fn tfoil_drag_by_hand() {
        // Total 0.02 m² in two foils of AR 3 (defaults of `t_foil`? take them from the
        // surface itself), 3.7 m/s, seawater.
        let s = LiftingSurface::t_foil(1.0, 0.02).unwrap();
        let m = DragModel::default();
        let (rho, u) = (1025.0, 3.7);
        let c = s.chord_m();
        let re = u * c / 1.19e-6;
        let expect =
            0.5 * rho * u * u * 2.0 * 0.02 * 0.075 / (re.log10() - 2.0).powi(2) * m.form_factor();
        assert_relative_eq!(
            m.surface_drag_n(&s, rho, u, 0.1),
            expect,
            max_relative = 1e-14
        );
        // The T-foil has no deflection drag: the bias does not matter.
        assert_relative_eq!(
            m.surface_drag_n(&s, rho, u, 0.0),
            m.surface_drag_n(&s, rho, u, 0.2),
            max_relative = 0.0
        );
    }

    #[test]
    fn tab_drag_includes_its_bias_lift_times_tan() {
        let s = LiftingSurface::trim_tab(-1.2, 0.02).unwrap();
        let m = DragModel::default();
        let (rho, u, d0) = (1025.0, 3.7, 7.5f64.to_radians());
        let q = 0.5 * rho * u * u;
        let friction = m.surface_drag_n(&s, rho, u, 0.0);
        let lift0 = q * 0.02 * s.lift_slope_per_rad() * d0;
        assert_relative_eq!(
            m.surface_drag_n(&s, rho, u, d0),
            friction + lift0 * d0.tan(),
            max_relative = 1e-14
        );
    }

    #[test]
    fn drag_grows_with_area_and_vanishes_without_surfaces() {
        let m = DragModel::default();
        let (rho, u, d0) = (1025.0, 3.7, 7.5f64.to_radians());
        assert_relative_eq!(m.appendage_drag_n(&[], rho, u, d0), 0.0, max_relative = 0.0);
        let mut last = 0.0;
        for a in [0.01, 0.02, 0.04, 0.08] {
            let s = [
                LiftingSurface::t_foil(1.0, a).unwrap(),
                LiftingSurface::trim_tab(-1.2, a).unwrap(),
            ];
            let d = m.appendage_drag_n(&s, rho, u, d0);
            assert!(d > last, "drag {d} N at {a} m² not above {last} N");
            last = d;
        }
    }

    #[test]
    fn bad_parameters_are_refused_with_their_field() {
        let bad = DragModel {
            kinematic_viscosity_m2_s: 0.0,
            ..DragModel::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("kinematic_viscosity_m2_s"));
        let bad = DragModel {
            thickness_ratio: 0.5,
            ..DragModel::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("thickness_ratio"));
    }
}
