//! The bow-to-stern march: leapfrog time stepping of the free surface in the earth-fixed
//! cross-plane, with the local time `τ = (x₀ − x)/U` (x₀ the bow).
//!
//! With `ψ = φ e^{iω_e τ}` and `ζ = η e^{iω_e τ}` the linear free-surface conditions
//! `(iω_e − U∂x)φ + gη = 0`, `(iω_e − U∂x)η − φ_z = 0` become the 2-D transient problem
//! `ψ_τ = −gζ`, `ζ_τ = ψ_z` on z = 0 (Ma, Duan & Song 2005, eq. 10), with the body condition
//! `∂ψ/∂N = V(τ)` on the section passing through the plane and ψ = ζ = 0 ahead of the bow.
//! Stepping (Ma et al. eqs. 19-22; highspeed.md §2.3), ζ at half steps:
//!
//! ```text
//! ζ^{k+½} = [(1 − νΔτ/2) ζ^{k−½} + Δτ ψ_z^k] / (1 + νΔτ/2)      (first step: half a step)
//! ψ^{k+1} = [(1 − νΔτ/2) ψ^k − gΔτ ζ^{k+½}] / (1 + νΔτ/2)
//! ```
//!
//! with ν(y) the damping zone (zero inside it, see [`DampingZone`]). Without damping this is
//! leapfrog for `ψ_ττ = −g M_ψ ψ`, stable for `Δτ √(g κ_max) < 2`, κ_max the largest
//! eigenvalue of the discrete Dirichlet-to-Neumann map `M_ψ` (checked by the caller).
//!
//! When the waterline moves from one station to the next, ψ and ζ are carried to the new
//! panel midpoints by linear interpolation within each run of panels; a new midpoint between
//! the old waterline and the first old midpoint takes ψ from the body potential of the
//! waterline panel, extrapolated linearly in τ to the new step (`2φ^k − φ^{k−1}`: without
//! it the lag of the newly exposed free surface is a first-order error in Δτ, 5 % in B55 of
//! DELFT 372 at ω√(L/g) = 8 between 112 and 224 steps, 2.8 % with it), and ζ from the first
//! old midpoint (constant extrapolation, [`Remap`]).
//!
//! Every column (one frequency and mode) is marched independently in a fixed order of
//! operations, so results do not depend on which columns are marched together or on the
//! number of threads.

use super::crossplane::{End, Layout, StationSystem};
use num_complex::Complex64;

/// Body normal velocity of one column, `∂ψ/∂N = V(τ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Forcing {
    /// Radiation, `∂φ/∂N = N_z` (heave per unit velocity; with `times_x`, `x N_z`, the second
    /// pitch march): `V = N_z e^{iωτ}` (× x).
    Radiation { omega_e: f64, times_x: bool },
    /// Head-sea diffraction per unit wave amplitude, `∂φ₇/∂N = −∂φ₀/∂N` with
    /// `φ₀ = (ig/ω₀) e^{kz} e^{ikx}`: `V = −(igk/ω₀) e^{kz} N_z e^{ikx} e^{iω_e τ}`.
    Diffraction { omega_e: f64, k: f64, omega0: f64 },
}

impl Forcing {
    fn omega_e(&self) -> f64 {
        match *self {
            Forcing::Radiation { omega_e, .. } | Forcing::Diffraction { omega_e, .. } => omega_e,
        }
    }

    /// Frequency of the waves the column makes in the cross-plane (ω_e for radiation, ω₀
    /// for diffraction: the incident wave passes a fixed plane at ω₀).
    pub fn wave_omega(&self) -> f64 {
        match *self {
            Forcing::Radiation { omega_e, .. } => omega_e,
            Forcing::Diffraction { omega0, .. } => omega0,
        }
    }

    /// Largest |V| per unit of the column's scale (for the growth monitor).
    fn v_scale(&self, x_max: f64, g: f64) -> f64 {
        match *self {
            Forcing::Radiation { times_x, .. } => {
                if times_x {
                    x_max.max(1e-3)
                } else {
                    1.0
                }
            }
            Forcing::Diffraction { k, omega0, .. } => g * k / omega0,
        }
    }
}

/// The damping zone of one column: ν = 0 up to `start`, `ν₀ ((d − start)/width)²` over the
/// zone and ν₀ beyond, d the distance from the band the hull waterline occupies
/// (`|centre − |y|| − half_beam`, on both sides of the demihull: a gap between demihulls
/// is damped only where it is wider than the free extent, i.e. where no wave of the column's
/// frequency crosses it during the passage).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DampingZone {
    /// Demihull centreplane \[m\] (0 for a monohull).
    pub centre: f64,
    /// Largest waterline half breadth \[m\].
    pub half_beam: f64,
    /// Passage time L/U of the march \[s\].
    pub t_march: f64,
    /// Demihull beam B \[m\].
    pub beam: f64,
    /// Free extent factor: the zone starts `extent (2B + c_g T)` outboard of `y_ref`.
    pub extent: f64,
    /// Zone width in 2-D wavelengths.
    pub width: f64,
    /// ν₀/ω.
    pub strength: f64,
    /// Gravity \[m/s²\].
    pub g: f64,
}

impl DampingZone {
    /// Zone start, width \[m\] and ν₀ \[1/s\] for waves of frequency `omega`.
    pub fn zone(&self, omega: f64) -> (f64, f64, f64) {
        let cg = self.g / (2.0 * omega);
        let lambda = 2.0 * std::f64::consts::PI * self.g / (omega * omega);
        (
            self.extent * (2.0 * self.beam + cg * self.t_march),
            self.width * lambda,
            self.strength * omega,
        )
    }

    fn nu(&self, y: f64, zone: (f64, f64, f64)) -> f64 {
        let d = (y.abs() - self.centre).abs() - self.half_beam;
        let (s, w, nu0) = zone;
        if d <= s {
            0.0
        } else if d >= s + w {
            nu0
        } else {
            let r = (d - s) / w;
            nu0 * r * r
        }
    }
}

/// Where a new free-surface value comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Src {
    Old(usize),
    /// The body potential at anchor `usize` of the previous station.
    Anchor(usize),
}

/// Linear map of the free-surface values from one station's layout to the next: every new
/// value is a short weighted sum of old values and old anchor potentials.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Remap {
    identity: bool,
    psi: Vec<Vec<(Src, f64)>>,
    zeta: Vec<Vec<(Src, f64)>>,
}

fn group_span(g: &super::crossplane::Group, l: &Layout) -> (f64, f64) {
    let lo = match g.lo {
        End::Waterline { y, .. } => y,
        _ => l.panels[g.start][0],
    };
    let hi = match g.hi {
        End::Waterline { y, .. } => y,
        _ => l.panels[g.end - 1][1],
    };
    (lo, hi)
}

/// `a·(1 − t) + b·t` of two source lists.
fn blend(a: &[(Src, f64)], b: &[(Src, f64)], t: f64) -> Vec<(Src, f64)> {
    let mut v: Vec<(Src, f64)> = a.iter().map(|&(s, w)| (s, w * (1.0 - t))).collect();
    v.extend(b.iter().map(|&(s, w)| (s, w * t)));
    v.retain(|x| x.1 != 0.0);
    v
}

impl Remap {
    /// The map from `old` (with the anchor indices of the old station's body panels,
    /// `old_anchor_of`) to `new`.
    pub fn new(old: &Layout, old_anchor_of: &[usize], new: &Layout) -> Self {
        if old.panels == new.panels {
            return Remap {
                identity: true,
                psi: Vec::new(),
                zeta: Vec::new(),
            };
        }
        let oc = old.centres();
        // support points per old group: y, ψ sources, ζ sources. At a waterline ψ is the
        // body potential of the anchor panel and ζ the value of the nearest midpoint
        // (constant extrapolation: a linear one amplifies grid-scale noise where the
        // waterline moves every step, and did not converge with the panels).
        type Support = (f64, Vec<(Src, f64)>, Vec<(Src, f64)>);
        let supports: Vec<Vec<Support>> = old
            .groups
            .iter()
            .map(|g| {
                let mut pts: Vec<Support> = Vec::with_capacity(g.end - g.start + 2);
                if let End::Waterline { y, anchor } = g.lo {
                    pts.push((
                        y,
                        vec![(Src::Anchor(old_anchor_of[anchor]), 1.0)],
                        vec![(Src::Old(g.start), 1.0)],
                    ));
                }
                for (j, &y) in oc.iter().enumerate().take(g.end).skip(g.start) {
                    pts.push((y, vec![(Src::Old(j), 1.0)], vec![(Src::Old(j), 1.0)]));
                }
                if let End::Waterline { y, anchor } = g.hi {
                    pts.push((
                        y,
                        vec![(Src::Anchor(old_anchor_of[anchor]), 1.0)],
                        vec![(Src::Old(g.end - 1), 1.0)],
                    ));
                }
                pts
            })
            .collect();
        let spans: Vec<(f64, f64)> = old.groups.iter().map(|g| group_span(g, old)).collect();
        let mut psi = Vec::with_capacity(new.panels.len());
        let mut zeta = Vec::with_capacity(new.panels.len());
        for c in new.centres() {
            if old.groups.is_empty() {
                psi.push(Vec::new());
                zeta.push(Vec::new());
                continue;
            }
            // the old group nearest to c
            let mut best = (f64::INFINITY, 0usize);
            for (gi, &(lo, hi)) in spans.iter().enumerate() {
                let d = if c < lo {
                    lo - c
                } else if c > hi {
                    c - hi
                } else {
                    0.0
                };
                if d < best.0 {
                    best = (d, gi);
                }
            }
            let pts = &supports[best.1];
            let n = pts.len();
            let (p, z) = if c <= pts[0].0 {
                (pts[0].1.clone(), pts[0].2.clone())
            } else if c >= pts[n - 1].0 {
                (pts[n - 1].1.clone(), pts[n - 1].2.clone())
            } else {
                // first support point beyond c (the points are increasing in y)
                let j = pts.partition_point(|q| q.0 <= c) - 1;
                let t = (c - pts[j].0) / (pts[j + 1].0 - pts[j].0);
                (
                    blend(&pts[j].1, &pts[j + 1].1, t),
                    blend(&pts[j].2, &pts[j + 1].2, t),
                )
            };
            psi.push(p);
            zeta.push(z);
        }
        Remap {
            identity: false,
            psi,
            zeta,
        }
    }

    /// Apply to lanes of values; `anchors[a]` are the old station's anchor potentials.
    fn apply(&self, map: &[Vec<(Src, f64)>], old: &[Lane], anchors: &[Lane]) -> Vec<Lane> {
        map.iter()
            .map(|m| {
                let mut o = [0.0; LANES];
                for &(src, w) in m {
                    let v = match src {
                        Src::Old(j) => &old[j],
                        Src::Anchor(a) => &anchors[a],
                    };
                    for c in 0..LANES {
                        o[c] += w * v[c];
                    }
                }
                o
            })
            .collect()
    }
}

/// Everything the march needs besides the columns.
pub(crate) struct MarchGeometry {
    /// Station systems in march order (bow first, transom last); consecutive identical
    /// sections share one system.
    pub stations: Vec<std::sync::Arc<StationSystem>>,
    /// x of each station relative to the origin (LCG) \[m\], march order.
    pub x_rel: Vec<f64>,
    /// Remap from station k−1 to k (`remaps[0]` unused).
    pub remaps: Vec<Remap>,
    /// Step Δτ = Δx/U \[s\].
    pub dt: f64,
    /// Gravity \[m/s²\].
    pub g: f64,
    /// Damping zone.
    pub damping: DampingZone,
}

/// A column whose free surface grew beyond the growth monitor's bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Diverged {
    /// Station index (march order).
    pub station: usize,
    /// The largest |ζ| found.
    pub max_zeta: f64,
    /// The bound.
    pub bound: f64,
}

/// Growth monitor: |ζ| may not exceed this multiple of (largest |V|)·max(T, 1 s); physical
/// values are of order |V|/ω, a leapfrog instability passes it within a few steps.
pub(crate) const GROWTH_BOUND: f64 = 1e3;

/// Complex columns marched together: one lane holds their real and imaginary parts.
pub(crate) const COLUMNS: usize = 8;
/// Real values per lane.
const LANES: usize = 2 * COLUMNS;
/// The values of one panel for every real column of a block.
type Lane = [f64; LANES];

/// `acc += m · v` lane-wise.
#[inline(always)]
fn axpy(acc: &mut Lane, m: f64, v: &Lane) {
    for c in 0..LANES {
        acc[c] += m * v[c];
    }
}

/// `out[i] = Σ_j m[i·n + j] v[j]` lane-wise for the n × n row-major `m` (the step's main
/// cost). The AVX2 build of the same loop is used when the CPU has it: plain multiplies and
/// adds in the same order (no fused multiply-add), so both give the same bits.
fn matvec(m: &[f64], v: &[Lane], out: &mut Vec<Lane>) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked above).
            unsafe { matvec_avx2(m, v, out) };
            return;
        }
    }
    matvec_generic(m, v, out);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn matvec_avx2(m: &[f64], v: &[Lane], out: &mut Vec<Lane>) {
    matvec_generic(m, v, out);
}

#[inline(always)]
fn matvec_generic(m: &[f64], v: &[Lane], out: &mut Vec<Lane>) {
    let n = v.len();
    out.clear();
    for row in m.chunks_exact(n) {
        let mut acc: Lane = [0.0; LANES];
        for (&mij, vj) in row.iter().zip(v) {
            for c in 0..LANES {
                acc[c] += mij * vj[c];
            }
        }
        out.push(acc);
    }
}

/// March up to [`COLUMNS`] `forcings` (one complex column each) from bow to transom.
/// Returns, per column and station (march order), the body integral `∮ φ N_z dl` (whole
/// vessel) in φ-units, `φ = ψ e^{−iω_e τ}`. Unused lanes are marched as zero columns.
pub(crate) fn march(
    geom: &MarchGeometry,
    forcings: &[Forcing],
) -> Result<Vec<Vec<Complex64>>, Diverged> {
    let nq = forcings.len();
    assert!(nq <= COLUMNS, "at most {COLUMNS} columns per march");
    let ns = geom.stations.len();
    let dt = geom.dt;
    let g = geom.g;
    let x_max = geom.x_rel.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let t_scale = (geom.damping.t_march).max(1.0);
    let bounds: Vec<f64> = forcings
        .iter()
        .map(|f| GROWTH_BOUND * f.v_scale(x_max, g) * t_scale)
        .collect();
    let zones: Vec<(f64, f64, f64)> = forcings
        .iter()
        .map(|f| geom.damping.zone(f.wave_omega()))
        .collect();
    let mut out = vec![Vec::with_capacity(ns); nq];
    let mut psi: Vec<Lane> = vec![[0.0; LANES]; geom.stations[0].nf];
    let mut zeta: Vec<Lane> = vec![[0.0; LANES]; geom.stations[0].nf];
    let mut anchor_vals: Vec<Lane> = Vec::new();
    let mut psi_z: Vec<Lane> = Vec::new();
    let mut s_q = [Complex64::new(0.0, 0.0); COLUMNS];
    let mut f_q = [0.0; COLUMNS];
    // per diffraction column: ψ_z per unit forcing scalar and the V shape (radiation
    // columns use the station's heave shape N_z and m_a)
    let diff: Vec<bool> = forcings
        .iter()
        .map(|f| matches!(f, Forcing::Diffraction { .. }))
        .collect();
    let mut m_cols: Vec<Vec<f64>> = vec![Vec::new(); nq];
    let mut shapes: Vec<Vec<f64>> = vec![Vec::new(); nq];
    for k in 0..ns {
        let st = &*geom.stations[k];
        if k > 0 {
            let rm = &geom.remaps[k];
            if !rm.identity {
                psi = rm.apply(&rm.psi, &psi, &anchor_vals);
                zeta = rm.apply(&rm.zeta, &zeta, &anchor_vals);
            }
        }
        let (nf, nb) = (st.nf, st.nb);
        let tau = k as f64 * dt;
        let x = geom.x_rel[k];
        for (q, fc) in forcings.iter().enumerate() {
            match *fc {
                Forcing::Radiation { omega_e, times_x } => {
                    let e = Complex64::from_polar(1.0, omega_e * tau);
                    s_q[q] = if times_x { e * x } else { e };
                    f_q[q] = st.f_a;
                }
                Forcing::Diffraction {
                    omega_e,
                    k: kw,
                    omega0,
                } => {
                    let e = Complex64::from_polar(1.0, kw * x + omega_e * tau);
                    s_q[q] = Complex64::new(0.0, -g * kw / omega0) * e;
                    let shape = &mut shapes[q];
                    shape.clear();
                    shape.extend(
                        st.body_z
                            .iter()
                            .zip(&st.body_nz)
                            .map(|(z, n)| (kw * z).exp() * n),
                    );
                    let m = &mut m_cols[q];
                    m.clear();
                    if nb > 0 {
                        m.extend(st.m_v.chunks_exact(nb).map(|row| {
                            row.iter()
                                .zip(shape.iter())
                                .map(|(a, b)| a * b)
                                .sum::<f64>()
                        }));
                    } else {
                        m.resize(nf, 0.0);
                    }
                    f_q[q] = st.r_v.iter().zip(shape.iter()).map(|(a, b)| a * b).sum();
                }
            }
        }
        // body integral ∮ψ N_z dl (r_ψ·ψ + s f) and anchor potentials
        let mut acc: Lane = [0.0; LANES];
        for (r, p) in st.r_psi.iter().zip(&psi) {
            axpy(&mut acc, *r, p);
        }
        for q in 0..nq {
            let v = Complex64::new(acc[2 * q], acc[2 * q + 1]) + s_q[q] * f_q[q];
            let phase = Complex64::from_polar(1.0, -forcings[q].omega_e() * tau);
            out[q].push(v * phase);
        }
        let prev_anchor = std::mem::take(&mut anchor_vals);
        for row in &st.anchors {
            let mut a: Lane = [0.0; LANES];
            for (r, p) in row.p_psi.iter().zip(&psi) {
                axpy(&mut a, *r, p);
            }
            let pv_heave: f64 = row.p_v.iter().zip(&st.body_nz).map(|(p, n)| p * n).sum();
            for q in 0..nq {
                let pv = if diff[q] {
                    row.p_v.iter().zip(&shapes[q]).map(|(p, s)| p * s).sum()
                } else {
                    pv_heave
                };
                a[2 * q] += s_q[q].re * pv;
                a[2 * q + 1] += s_q[q].im * pv;
            }
            anchor_vals.push(a);
        }
        // the values are used for ψ^{k+1}: extrapolate the body potential to τ_{k+1}
        if prev_anchor.len() == anchor_vals.len() {
            for (a, p) in anchor_vals.iter_mut().zip(&prev_anchor) {
                for c in 0..LANES {
                    a[c] = 2.0 * a[c] - p[c];
                }
            }
        }
        if k + 1 == ns {
            break;
        }
        // ψ_z = M_ψ ψ + s m
        matvec(&st.m_psi, &psi, &mut psi_z);
        for (i, yz) in psi_z.iter_mut().enumerate() {
            for q in 0..nq {
                let m = if diff[q] { m_cols[q][i] } else { st.m_a[i] };
                yz[2 * q] += s_q[q].re * m;
                yz[2 * q + 1] += s_q[q].im * m;
            }
        }
        // leapfrog with damping
        let step_z = if k == 0 { 0.5 * dt } else { dt };
        for (i, p) in st.layout.panels.iter().enumerate() {
            let y = 0.5 * (p[0] + p[1]);
            for (q, &zone) in zones.iter().enumerate() {
                let nu = geom.damping.nu(y, zone);
                let (az, bz) = (0.5 * nu * step_z, 0.5 * nu * dt);
                for c in [2 * q, 2 * q + 1] {
                    let z = ((1.0 - az) * zeta[i][c] + step_z * psi_z[i][c]) / (1.0 + az);
                    zeta[i][c] = z;
                    psi[i][c] = ((1.0 - bz) * psi[i][c] - g * dt * z) / (1.0 + bz);
                }
            }
        }
        // growth monitor (|ζ|² against the squared bound; NaN fails the comparison)
        for q in 0..nq {
            let mut mz2 = 0.0_f64;
            let mut finite = true;
            for zi in zeta.iter() {
                let v = zi[2 * q] * zi[2 * q] + zi[2 * q + 1] * zi[2 * q + 1];
                finite &= v.is_finite();
                mz2 = mz2.max(v);
            }
            if !finite || mz2 > bounds[q] * bounds[q] {
                return Err(Diverged {
                    station: k,
                    max_zeta: if finite { mz2.sqrt() } else { f64::INFINITY },
                    bound: bounds[q],
                });
            }
        }
    }
    Ok(out)
}
