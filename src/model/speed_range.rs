//! # Speed range over which a hull's plant is stable
//!
//! [`stable_speed_range`] builds a plant at each speed of a grid (through a caller-supplied
//! builder, so any hydrodynamic provider and either plant can be swept: the strip database
//! with the exact speed maps, or 2.5-D coefficients with the at-speed fit), classifies it by
//! its eigenvalues, refines every stable/unstable boundary by bisection, and reports the
//! stable intervals with, at each unstable speed, the modes and causes of
//! [`diagnose_instability`] (static divergence: det of the net static stiffness H(0)⁻¹ < 0;
//! lightly damped radiation modes; rigid-body modes).
//!
//! ```no_run
//! # use ridecontrol::model::{fluid_memory_targeted, stable_speed_range, FitOptions, PLANT_R2_TARGET};
//! # fn database_at(u: f64) -> Result<ridecontrol::hydro::HydroDatabase, String> { unimplemented!() }
//! let report = stable_speed_range(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], 0.05, |u| {
//!     let db = database_at(u)?;
//!     fluid_memory_targeted(&db, &FitOptions::default(), PLANT_R2_TARGET, &[])
//!         .map(|(plant, _)| plant)
//!         .map_err(|e| e.to_string())
//! });
//! for r in &report.stable_ranges_mps {
//!     println!("stable from {:.2} to {:.2} m/s", r[0], r[1]);
//! }
//! ```

use super::diagnose::{diagnose_instability, UnstableMode};
use super::plant::{Plant, OUT_HEAVE, OUT_PITCH};
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};

/// Stability of the plant at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedStability {
    /// Forward speed \[m/s\].
    pub speed_mps: f64,
    /// `Some(true)` when every eigenvalue has Re λ < 0, `Some(false)` when not, `None` when the
    /// plant could not be built (`error`).
    pub stable: Option<bool>,
    /// Largest Re λ \[1/s\] (NaN when no plant).
    pub max_pole_real_rad_s: f64,
    /// Net static stiffness H(0)⁻¹ of heave and pitch (row-major), when H(0) is regular.
    pub static_stiffness: Option<[[f64; 2]; 2]>,
    /// Its determinant (< 0: static divergence); NaN when unknown.
    pub static_stiffness_det: f64,
    /// Number of plant states (0 when no plant).
    pub n_states: usize,
    /// The unstable modes and their likely causes (empty when stable).
    pub unstable_modes: Vec<UnstableMode>,
    /// Why no plant was built.
    pub error: Option<String>,
}

/// A speed interval in which the plant changes from stable to unstable (or back).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StabilityBoundary {
    /// The stable end \[m/s\].
    pub stable_mps: f64,
    /// The unstable end \[m/s\].
    pub unstable_mps: f64,
    /// True when the unstable end diverges statically (a real eigenvalue with det K_s < 0).
    pub static_divergence: bool,
}

/// Result of [`stable_speed_range`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedStabilityReport {
    /// Every speed evaluated (grid and bisection points), increasing.
    pub points: Vec<SpeedStability>,
    /// Maximal runs of consecutive stable points as [first, last] speed \[m/s\].
    pub stable_ranges_mps: Vec<[f64; 2]>,
    /// Every stable/unstable transition between neighbouring points, bracketed to the
    /// requested tolerance.
    pub boundaries: Vec<StabilityBoundary>,
}

/// Stability of `plant` at `speed_mps` (eigenvalues, static stiffness, diagnosis).
pub fn plant_stability(speed_mps: f64, plant: &Plant) -> SpeedStability {
    let max_re = plant.max_pole_real();
    let stable = max_re < 0.0;
    let ks = plant.frequency_response(0.0).and_then(|h| {
        Matrix2::new(
            h[(OUT_HEAVE, 0)].re,
            h[(OUT_HEAVE, 1)].re,
            h[(OUT_PITCH, 0)].re,
            h[(OUT_PITCH, 1)].re,
        )
        .try_inverse()
    });
    SpeedStability {
        speed_mps,
        stable: Some(stable),
        max_pole_real_rad_s: max_re,
        static_stiffness: ks.map(|k| [[k[(0, 0)], k[(0, 1)]], [k[(1, 0)], k[(1, 1)]]]),
        static_stiffness_det: ks.map_or(f64::NAN, |k| k.determinant()),
        n_states: plant.n_states(),
        unstable_modes: if stable {
            vec![]
        } else {
            diagnose_instability(plant)
        },
        error: None,
    }
}

fn evaluate<E: std::fmt::Display>(
    u: f64,
    plant_at: &mut impl FnMut(f64) -> Result<Plant, E>,
) -> SpeedStability {
    match plant_at(u) {
        Ok(p) => plant_stability(u, &p),
        Err(e) => SpeedStability {
            speed_mps: u,
            stable: None,
            max_pole_real_rad_s: f64::NAN,
            static_stiffness: None,
            static_stiffness_det: f64::NAN,
            n_states: 0,
            unstable_modes: vec![],
            error: Some(e.to_string()),
        },
    }
}

/// Largest number of bisection steps per boundary.
const MAX_BISECTIONS: usize = 40;

/// Build the plant at every speed of `speeds_mps` with `plant_at` (any order; duplicates and
/// non-finite speeds are dropped), classify each, and bisect every interval between a stable
/// and an unstable neighbour until it is at most `refine_tol_mps` wide (≤ 0: no refinement).
/// Speeds whose plant cannot be built are reported with their error and are neither stable nor
/// unstable (no boundary is drawn across them). Deterministic: the evaluation order depends on
/// the grid only.
pub fn stable_speed_range<E, F>(
    speeds_mps: &[f64],
    refine_tol_mps: f64,
    mut plant_at: F,
) -> SpeedStabilityReport
where
    E: std::fmt::Display,
    F: FnMut(f64) -> Result<Plant, E>,
{
    let mut grid: Vec<f64> = speeds_mps
        .iter()
        .copied()
        .filter(|u| u.is_finite())
        .collect();
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let mut points: Vec<SpeedStability> =
        grid.iter().map(|&u| evaluate(u, &mut plant_at)).collect();
    let mut refined = Vec::new();
    for i in 0..points.len().saturating_sub(1) {
        let (Some(sa), Some(sb)) = (points[i].stable, points[i + 1].stable) else {
            continue;
        };
        if sa == sb {
            continue;
        }
        let (mut lo, mut hi) = (points[i].speed_mps, points[i + 1].speed_mps);
        let mut steps = 0;
        while refine_tol_mps > 0.0 && hi - lo > refine_tol_mps && steps < MAX_BISECTIONS {
            steps += 1;
            let mid = 0.5 * (lo + hi);
            let pm = evaluate(mid, &mut plant_at);
            let sm = pm.stable;
            refined.push(pm);
            match sm {
                Some(s) if s == sa => lo = mid,
                Some(_) => hi = mid,
                None => break,
            }
        }
    }
    points.extend(refined);
    points.sort_by(|x, y| x.speed_mps.total_cmp(&y.speed_mps));
    let mut boundaries = Vec::new();
    // boundaries from the final point list (bisection points included)
    for w in points.windows(2) {
        if let (Some(sa), Some(sb)) = (w[0].stable, w[1].stable) {
            if sa != sb {
                let (st, un) = if sa { (&w[0], &w[1]) } else { (&w[1], &w[0]) };
                boundaries.push(StabilityBoundary {
                    stable_mps: st.speed_mps,
                    unstable_mps: un.speed_mps,
                    static_divergence: un.static_stiffness_det < 0.0
                        && un
                            .unstable_modes
                            .iter()
                            .any(|m| m.im_rad_s == 0.0 && m.cause.contains("static divergence")),
                });
            }
        }
    }
    let mut stable_ranges_mps = Vec::new();
    let mut run: Option<[f64; 2]> = None;
    for p in &points {
        match (p.stable, run.as_mut()) {
            (Some(true), Some(r)) => r[1] = p.speed_mps,
            (Some(true), None) => run = Some([p.speed_mps, p.speed_mps]),
            (_, Some(_)) => stable_ranges_mps.extend(run.take()),
            (_, None) => {}
        }
    }
    stable_ranges_mps.extend(run);
    SpeedStabilityReport {
        points,
        stable_ranges_mps,
        boundaries,
    }
}
