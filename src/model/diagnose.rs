//! Why a plant is unstable: its eigenvalues with Re λ ≥ 0 and their likely causes (static
//! divergence, lightly damped radiation modes, rigid-body modes), which the scenario pipeline
//! reports when it refuses an unstable fluid-memory plant.

use super::plant::{Plant, PlantKind, OUT_HEAVE, OUT_PITCH};
use nalgebra::{DMatrix, Matrix2};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// One unstable eigenvalue of a plant and its likely cause (see [`diagnose_instability`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnstableMode {
    /// Re λ \[1/s\] (≥ 0).
    pub re_rad_s: f64,
    /// Im λ \[rad/s\] (≥ 0; the conjugate is implied).
    pub im_rad_s: f64,
    /// Share of the eigenvector's squared norm on the radiation (kernel) states, in the
    /// plant's own state units.
    pub radiation_share: f64,
    /// The state with the largest eigenvector entry.
    pub dominant_state: String,
    /// The likely cause, in words.
    pub cause: String,
}

pub(super) fn describe_modes(modes: &[UnstableMode]) -> String {
    modes
        .iter()
        .map(|m| {
            format!(
                "λ = {:+.4e} {:+.4}i 1/s (dominant state {}, {:.0} % on radiation states): {}",
                m.re_rad_s,
                m.im_rad_s,
                m.dominant_state,
                100.0 * m.radiation_share,
                m.cause
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// Eigenvector of `a` for the eigenvalue `lambda` by inverse iteration (a slightly shifted
/// LU, four sweeps), normalised.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex64) -> Option<Vec<Complex64>> {
    let n = a.nrows();
    let shift = lambda + Complex64::new(1e-9, 1e-9) * (1.0 + lambda.norm());
    let mut m = a.map(|v| Complex64::new(v, 0.0));
    for i in 0..n {
        m[(i, i)] -= shift;
    }
    let lu = m.lu();
    let mut x = nalgebra::DVector::from_fn(n, |i, _| Complex64::new(1.0, 0.1 * i as f64));
    for _ in 0..4 {
        x = lu.solve(&x)?;
        let nrm = x.norm();
        if !(nrm.is_finite() && nrm > 0.0) {
            return None;
        }
        x /= Complex64::new(nrm, 0.0);
    }
    Some(x.iter().copied().collect())
}

/// The eigenvalues of `plant` with Re λ ≥ 0 (one per conjugate pair), each with a likely
/// cause:
/// - a real eigenvalue while the net static stiffness K_s = H(0)⁻¹ (heave and pitch
///   response to a steady force and moment) has det K_s < 0: a **static divergence**, the
///   forward-speed restoring terms (the Munk-type U²·c(0) of STF's (U²/ω²)A⁰ in A55, with the
///   fitted zero-frequency added mass; 2-D strip values grow without bound as ω → 0, where
///   strip theory is not valid) exceed the hydrostatic restoring;
/// - an eigenvector mostly on radiation states: a **lightly damped radiation mode** of the
///   fitted kernels, destabilised by the non-passive forward-speed maps (sharp resonances in
///   the strip data, such as the 2-D twin-hull gap resonances, give such poles);
/// - otherwise a rigid-body heave/pitch mode destabilised by the speed terms.
pub fn diagnose_instability(plant: &Plant) -> Vec<UnstableMode> {
    let mut poles: Vec<Complex64> = plant
        .poles()
        .into_iter()
        .filter(|l| l.re >= 0.0 && l.im >= 0.0)
        .collect();
    poles.sort_by(|a, b| b.re.total_cmp(&a.re));
    let at_speed = plant.kind == PlantKind::FluidMemoryAtSpeed;
    let static_det = plant.frequency_response(0.0).and_then(|h| {
        let g = Matrix2::new(
            h[(OUT_HEAVE, 0)].re,
            h[(OUT_HEAVE, 1)].re,
            h[(OUT_PITCH, 0)].re,
            h[(OUT_PITCH, 1)].re,
        );
        g.try_inverse().map(|k| (k.determinant(), k[(1, 1)]))
    });
    poles
        .iter()
        .map(|&l| {
            let v = eigenvector(&plant.a, l).unwrap_or_default();
            let total: f64 = v.iter().map(|x| x.norm_sqr()).sum();
            let rad: f64 = v.iter().skip(4).map(|x| x.norm_sqr()).sum();
            let share = if total > 0.0 { rad / total } else { 0.0 };
            let dominant = v
                .iter()
                .enumerate()
                .max_by(|x, y| x.1.norm().total_cmp(&y.1.norm()))
                .and_then(|(i, _)| plant.state_names.get(i).cloned())
                .unwrap_or_default();
            let real = l.im.abs() <= 1e-9 * (1.0 + l.re.abs());
            let cause = match static_det {
                Some((det, k55)) if real && det < 0.0 && at_speed => format!(
                    "static divergence: the effective static stiffness C + G = C − lim ω²A(ω_e) \
                     has det {det:.3e} < 0 (pitch k55 = {k55:.4e} N m/rad against the \
                     hydrostatic C55 = {:.4e}); the speed-dependent added restoring G of the \
                     at-speed data (their ω_e⁻² added-mass terms, e.g. the Munk-type U²A term) \
                     exceeds the restoring",
                    plant.restoring[1][1]
                ),
                Some((det, k55)) if real && det < 0.0 => format!(
                    "static divergence: the net static stiffness has det {det:.3e} < 0 \
                     (pitch k55 = {k55:.4e} N m/rad against the hydrostatic C55 = {:.4e}); the \
                     forward-speed U²·A⁰(ω → 0) terms exceed the restoring",
                    plant.restoring[1][1]
                ),
                _ if share > 0.5 => format!(
                    "lightly damped radiation mode near {:.3} rad/s (kernel state {dominant}) \
                     destabilised by the non-passive forward-speed maps; sharp resonances of the \
                     strip data give such poles (2-D twin-hull gap resonances: see the scenario's \
                     hydro.interaction, \"auto\" or false)",
                    l.im
                ),
                _ => "rigid-body heave/pitch mode destabilised by the forward-speed terms".into(),
            };
            UnstableMode {
                re_rad_s: l.re,
                im_rad_s: l.im,
                radiation_share: share,
                dominant_state: dominant,
                cause,
            }
        })
        .collect()
}
