//! The cross-plane problem of one station: body contour, clipped free surface and the
//! frequency-independent linear maps of the boundary-integral solution.
//!
//! In the plane x = const the potential is harmonic in the fluid (z < 0, outside the hull
//! sections). With the kernel `G = ln r − ln r̄` (+ centreplane images, see
//! [`super::panels`]), `G = 0` on z = 0 and Green's second identity reads, for a field point
//! p and constant panels (φ on the body panels, ψ the known potential of the free-surface
//! panels, `V = ∂φ/∂N` the body normal velocity, N out of the fluid into the hull):
//!
//! ```text
//! α φ(p) = Σ_body [φ_j D_j(p) − V_j S_j(p)] + Σ_fs ψ_k D_k(p),     α = 2π in the fluid,
//!                                                                   π at a body midpoint
//! ```
//!
//! so the free surface carries no unknown. The body equations `(πI − D) φ = −S V + F ψ`
//! give `φ = P_V V + P_ψ ψ`, and the vertical velocity at the free-surface midpoints
//! (the z-derivative of the same representation, the free-surface part being the half-plane
//! Dirichlet-to-Neumann kernel) `ψ_z = M_V V + M_ψ ψ`. The force needs only the body
//! integral `∮φ N_z dl = r_V·V + r_ψ·ψ`. All of these are real and depend on the geometry
//! only, so they are formed once per station and every frequency and mode is marched through
//! them ([`super::march`]).

use super::panels::{chain_integrals, free_surface_dtn, Images, Panel};
use std::f64::consts::PI;

/// How the cross-plane domain is closed at y = 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Symmetry {
    /// Half domain y ≥ 0 with the centreplane image (φ_y = 0 on y = 0): one demihull of a
    /// catamaran, half a monohull section. Exact for heave and pitch in head seas.
    CentreplaneImage,
    /// The whole plane, both demihulls (or the whole monohull section) discretised: the
    /// reference for the image (same result to round-off) and twice the cost.
    FullDomain,
}

/// The free-surface node grid shared by every station (the clipped panels of a station are
/// the cells of this grid outside the hull sections).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FsGrid {
    /// Increasing nodes y \[m\], from 0 (image) or −Y (full domain) to +Y.
    pub nodes: Vec<f64>,
}

/// Cells from `start` towards `end` (either direction): `h₀` first, then each cell at most
/// `r` times the one before and at most `max(h₀, α d²)` (d the distance from `start`: the
/// cell that resolves, with the design number of panels, the longest waves that travel as
/// far as d during the passage); a last remnant shorter than half a cell is merged into the
/// cell before.
fn graded(start: f64, end: f64, h0: f64, r: f64, alpha: f64) -> Vec<f64> {
    let dir = if end >= start { 1.0 } else { -1.0 };
    let total = (end - start).abs();
    let mut pos = 0.0;
    let mut size = h0;
    let mut out = Vec::new();
    while pos < total {
        let next = pos + size;
        let following = (size * r).min(h0.max(alpha * next * next));
        if next >= total || total - next < 0.5 * following {
            break;
        }
        out.push(start + dir * next);
        pos = next;
        size = following;
    }
    out.push(end);
    out
}

impl FsGrid {
    /// Grid for the demihull centre `centre` (0 for a monohull, s/2 for a catamaran),
    /// largest waterline half breadth `half_beam`, cell size `h0` over the band the waterline
    /// can occupy, growth `r` and wave-resolution coefficient `alpha` away from it (see
    /// [`graded`]), outer end `y_max`; mirrored to y < 0 for the full domain.
    pub fn new(
        centre: f64,
        half_beam: f64,
        h0: f64,
        r: f64,
        alpha: f64,
        y_max: f64,
        full: bool,
    ) -> Self {
        let mut pos: Vec<f64> = Vec::new();
        let (band_lo, band_hi) = if centre > 0.0 {
            (centre - half_beam, centre + half_beam)
        } else {
            (0.0, half_beam)
        };
        // the band is usually a whole number of panels (2 half-beams over B/30): round-off
        // in band_hi − band_lo must not add a panel, or the result would jump with it
        let n_band = (((band_hi - band_lo) / h0 * (1.0 - 1e-9)).ceil() as usize).max(1);
        let h = (band_hi - band_lo) / n_band as f64;
        if centre > 0.0 {
            // gap: graded from the band towards the centreplane
            let mut gap = graded(band_lo, 0.0, h, r, alpha);
            gap.reverse();
            pos.extend(gap.iter().skip(1)); // skip 0 (added below)
        }
        for i in 0..=n_band {
            pos.push(band_lo + h * i as f64);
        }
        pos.extend(graded(band_hi, y_max, h, r, alpha));
        let mut nodes = vec![0.0];
        nodes.extend(pos.into_iter().filter(|&y| y > 0.0));
        nodes.sort_by(f64::total_cmp);
        nodes.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        if full {
            let mut m: Vec<f64> = nodes.iter().skip(1).rev().map(|y| -y).collect();
            m.extend(nodes);
            nodes = m;
        }
        FsGrid { nodes }
    }

    /// Index of the cell `[nodes[i], nodes[i+1]]` containing `y`.
    fn cell(&self, y: f64) -> usize {
        let n = self.nodes.len();
        match self.nodes.binary_search_by(|v| v.total_cmp(&y)) {
            Ok(i) => i.min(n - 2),
            Err(i) => i.saturating_sub(1).min(n - 2),
        }
    }

    fn cell_width(&self, y: f64) -> f64 {
        let i = self.cell(y);
        self.nodes[i + 1] - self.nodes[i]
    }
}

/// What bounds a group of free-surface panels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum End {
    /// The centreplane y = 0 (image).
    Symmetry,
    /// The outer end of the discretised free surface (ψ = 0 beyond).
    Truncation,
    /// A hull waterline at `y`; `anchor` is the body panel next to it.
    Waterline { y: f64, anchor: usize },
}

/// A run of adjacent free-surface panels between two ends.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Group {
    /// First panel index.
    pub start: usize,
    /// One past the last panel index.
    pub end: usize,
    /// Lower-y end.
    pub lo: End,
    /// Upper-y end.
    pub hi: End,
}

/// The free-surface panels of one station (increasing y), in groups.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    /// `[y0, y1]` of every panel.
    pub panels: Vec<[f64; 2]>,
    /// Groups of adjacent panels.
    pub groups: Vec<Group>,
}

impl Layout {
    /// Panel midpoints.
    pub fn centres(&self) -> Vec<f64> {
        self.panels.iter().map(|p| 0.5 * (p[0] + p[1])).collect()
    }
}

/// The part of z = 0 a hull section occupies, with the body panels at its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Occupied {
    pub lo: f64,
    pub hi: f64,
    /// Body panel at the lower waterline (`None`: the section ends on the centreplane).
    pub lo_anchor: Option<usize>,
    /// Body panel at the upper waterline.
    pub hi_anchor: usize,
}

/// Clip the grid to the free surface outside `bodies` (sorted, disjoint). Pieces next to a
/// waterline shorter than half their grid cell are merged into their neighbour, so no panel
/// is much smaller than the grid (the leapfrog limit scales with the smallest panel).
pub(crate) fn layout(grid: &FsGrid, bodies: &[Occupied], image: bool) -> Layout {
    let y0 = grid.nodes[0];
    let y1 = *grid.nodes.last().unwrap_or(&0.0);
    let mut free: Vec<(f64, End, f64, End)> = Vec::new();
    let mut u = y0;
    let mut u_end = if image {
        End::Symmetry
    } else {
        End::Truncation
    };
    for b in bodies {
        if b.lo > u + 1e-12 {
            let hi_end = match b.lo_anchor {
                Some(a) => End::Waterline { y: b.lo, anchor: a },
                None => End::Symmetry,
            };
            free.push((u, u_end, b.lo, hi_end));
        }
        u = b.hi.max(u);
        u_end = End::Waterline {
            y: b.hi,
            anchor: b.hi_anchor,
        };
    }
    if y1 > u + 1e-12 {
        free.push((u, u_end, y1, End::Truncation));
    }
    let mut panels = Vec::new();
    let mut groups = Vec::new();
    for (a, lo, b, hi) in free {
        let mut cuts = vec![a];
        cuts.extend(
            grid.nodes
                .iter()
                .copied()
                .filter(|&y| y > a + 1e-12 && y < b - 1e-12),
        );
        cuts.push(b);
        let n_pieces = cuts.len() - 1;
        if n_pieces > 1 && matches!(lo, End::Waterline { .. }) {
            let w = cuts[1] - cuts[0];
            if w < 0.5 * grid.cell_width(0.5 * (cuts[0] + cuts[1])) {
                cuts.remove(1);
            }
        }
        let n_pieces = cuts.len() - 1;
        if n_pieces > 1 && matches!(hi, End::Waterline { .. }) {
            let k = cuts.len();
            let w = cuts[k - 1] - cuts[k - 2];
            if w < 0.5 * grid.cell_width(0.5 * (cuts[k - 1] + cuts[k - 2])) {
                cuts.remove(k - 2);
            }
        }
        let start = panels.len();
        for w in cuts.windows(2) {
            panels.push([w[0], w[1]]);
        }
        groups.push(Group {
            start,
            end: panels.len(),
            lo,
            hi,
        });
    }
    Layout { panels, groups }
}

/// Body panels of one station in the cross-plane, from hull contours given as point lists
/// running clockwise (from the +y waterline down around the keel).
pub(crate) fn body_panels(contours: &[Vec<[f64; 2]>]) -> (Vec<Panel>, Vec<Occupied>) {
    let mut panels = Vec::new();
    let mut occ = Vec::new();
    for c in contours {
        let start = panels.len();
        let scale = c
            .iter()
            .map(|p| p[0].abs().max(p[1].abs()))
            .fold(0.0, f64::max);
        for w in c.windows(2) {
            let d = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            if d > 1e-9 * scale.max(1e-300) {
                panels.push(Panel::clockwise(w[0], w[1]));
            }
        }
        if panels.len() == start {
            continue;
        }
        let (first, last) = (c[0], c[c.len() - 1]);
        let ends_on_waterline = last[1].abs() <= 1e-12;
        occ.push(Occupied {
            lo: if ends_on_waterline { last[0] } else { 0.0 },
            hi: first[0],
            lo_anchor: ends_on_waterline.then_some(panels.len() - 1),
            hi_anchor: start,
        });
    }
    occ.sort_by(|a, b| a.lo.total_cmp(&b.lo));
    (panels, occ)
}

/// Rows of the body solution at one anchor panel: `φ_anchor = p_psi·ψ + p_v·V`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct AnchorRow {
    pub p_psi: Vec<f64>,
    pub p_v: Vec<f64>,
}

/// The frequency-independent system of one station (see the module docs). Matrices are
/// row-major.
#[derive(Debug, Clone)]
pub(crate) struct StationSystem {
    /// Free-surface panels.
    pub layout: Layout,
    /// Number of body panels.
    pub nb: usize,
    /// Number of free-surface panels.
    pub nf: usize,
    /// Body panel midpoint depths z \[m\] (≤ 0).
    pub body_z: Vec<f64>,
    /// Body panel normal z-components N_z (into the hull).
    pub body_nz: Vec<f64>,
    /// `M_ψ` (nf × nf).
    pub m_psi: Vec<f64>,
    /// `M_V` (nf × nb).
    pub m_v: Vec<f64>,
    /// Force row for ψ (nf), including the image multiplicity.
    pub r_psi: Vec<f64>,
    /// Force row for V (nb), including the image multiplicity.
    pub r_v: Vec<f64>,
    /// `M_V N_z` (nf): ψ_z per unit heave-type normal velocity.
    pub m_a: Vec<f64>,
    /// `r_V·N_z`: body integral per unit heave-type normal velocity.
    pub f_a: f64,
    /// Anchor rows, indexed like the body panels that are anchors (see `anchor_of`).
    pub anchors: Vec<AnchorRow>,
    /// For every body panel: its index in `anchors`, or `usize::MAX`.
    pub anchor_of: Vec<usize>,
    /// Largest eigenvalue magnitude of `M_ψ` (power iteration) \[1/m\].
    pub kappa_max: f64,
}

/// Dense real LU solve with partial pivoting of `a` (n × n, row-major) for the `m` columns
/// of `b` (n × m, row-major), in place. `None` when singular.
fn lu_solve(mut a: Vec<f64>, n: usize, b: &mut [f64], m: usize) -> Option<()> {
    let mut piv = vec![0usize; n];
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return None;
        }
        piv[k] = p;
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
        }
        let inv = 1.0 / a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] * inv;
            a[i * n + k] = f;
            if f != 0.0 {
                for j in k + 1..n {
                    a[i * n + j] -= f * a[k * n + j];
                }
            }
        }
    }
    for (k, &pk) in piv.iter().enumerate() {
        if pk != k {
            for j in 0..m {
                b.swap(k * m + j, pk * m + j);
            }
        }
    }
    for i in 0..n {
        for k in 0..i {
            let f = a[i * n + k];
            if f != 0.0 {
                for j in 0..m {
                    b[i * m + j] -= f * b[k * m + j];
                }
            }
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let f = a[i * n + k];
            if f != 0.0 {
                for j in 0..m {
                    b[i * m + j] -= f * b[k * m + j];
                }
            }
        }
        let inv = 1.0 / a[i * n + i];
        for j in 0..m {
            b[i * m + j] *= inv;
        }
    }
    Some(())
}

/// `C = A B` for row-major `A` (n × k), `B` (k × m); the AVX2 build of the same loop when
/// the CPU has it (same operations in the same order, so the same bits).
fn matmul(a: &[f64], b: &[f64], n: usize, k: usize, m: usize) -> Vec<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2 (checked above).
            return unsafe { matmul_avx2(a, b, n, k, m) };
        }
    }
    matmul_generic(a, b, n, k, m)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn matmul_avx2(a: &[f64], b: &[f64], n: usize, k: usize, m: usize) -> Vec<f64> {
    matmul_generic(a, b, n, k, m)
}

#[inline(always)]
fn matmul_generic(a: &[f64], b: &[f64], n: usize, k: usize, m: usize) -> Vec<f64> {
    let mut c = vec![0.0; n * m];
    if m == 0 {
        return c;
    }
    for (ci, ai) in c.chunks_exact_mut(m).zip(a.chunks_exact(k.max(1))).take(n) {
        for (&f, bl) in ai.iter().zip(b.chunks_exact(m)) {
            for (x, y) in ci.iter_mut().zip(bl) {
                *x += f * y;
            }
        }
    }
    c
}

/// Dot product with four interleaved partial sums (vectorisable; a fixed order, so the same
/// bits everywhere).
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// Largest eigenvalue of the row-major n × n Dirichlet-to-Neumann matrix `m` by power
/// iteration from a checkerboard start (the shortest free-surface mode), estimated by the
/// Rayleigh quotient in the panel-length inner product `w` (in which the continuous map is
/// self-adjoint, so the quotient converges at twice the rate of the iterate); stops when two
/// estimates agree to 1e-4, at most 300 iterations. Returns the larger of the quotient and
/// the norm ratio `‖Mx‖_w/‖x‖_w` of the last iterate.
pub(crate) fn power_iteration(m: &[f64], w: &[f64], n: usize) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let mut x: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let mut y = vec![0.0; n];
    let mut prev = 0.0;
    let mut best = 0.0_f64;
    for _ in 0..300 {
        let xn = x.iter().zip(w).map(|(v, w)| w * v * v).sum::<f64>().sqrt();
        for v in x.iter_mut() {
            *v /= xn;
        }
        for (yi, row) in y.iter_mut().zip(m.chunks_exact(n)) {
            *yi = dot4(row, &x);
        }
        let rq: f64 = x.iter().zip(&y).zip(w).map(|((a, b), w)| w * a * b).sum();
        let nr = y.iter().zip(w).map(|(v, w)| w * v * v).sum::<f64>().sqrt();
        best = rq.abs().max(nr);
        std::mem::swap(&mut x, &mut y);
        if (rq - prev).abs() <= 1e-4 * rq.abs() {
            break;
        }
        prev = rq;
    }
    best
}

impl StationSystem {
    /// Build the system of one station: body contours (clockwise point lists; empty for no
    /// section), the shared free-surface grid, the symmetry and the force multiplicity
    /// (2 for the image half domain, 1 for the full domain).
    pub fn new(contours: &[Vec<[f64; 2]>], grid: &FsGrid, symmetry: Symmetry) -> Option<Self> {
        let image = symmetry == Symmetry::CentreplaneImage;
        let images = Images {
            free_surface: true,
            centreplane: image,
        }
        .terms();
        // On z = 0 a point (or panel) coincides with its free-surface image, and the two
        // terms of every pair are equal: the free-surface rows and columns use the direct
        // and centreplane terms doubled (half the work, same values).
        let images_fs: Vec<(f64, bool, bool)> = images
            .iter()
            .filter(|t| !t.2)
            .map(|&(s, ry, rz)| (2.0 * s, ry, rz))
            .collect();
        let mult = if image { 2.0 } else { 1.0 };
        let (body, occ) = body_panels(contours);
        let layout = layout(grid, &occ, image);
        let nb = body.len();
        let fs: Vec<Panel> = layout
            .panels
            .iter()
            .map(|p| Panel::free_surface(p[0], p[1]))
            .collect();
        let nf = fs.len();
        // body equations: (πI − D) φ = −S V + F ψ
        let mut a = vec![0.0; nb * nb];
        let mut s = vec![0.0; nb * nb];
        let mut f = vec![0.0; nb * nf];
        let mut row = Vec::new();
        for (i, pi) in body.iter().enumerate() {
            chain_integrals(pi.mid, &body, &images, Some(i), false, &mut row);
            for (j, it) in row.iter().enumerate() {
                a[i * nb + j] = if i == j { PI } else { 0.0 } - it.d;
                s[i * nb + j] = it.s;
            }
            chain_integrals(pi.mid, &fs, &images_fs, None, true, &mut row);
            for (k, it) in row.iter().enumerate() {
                f[i * nf + k] = it.d;
            }
        }
        // right-hand sides [F | −S] solved together
        let m = nf + nb;
        let mut rhs = vec![0.0; nb * m];
        for i in 0..nb {
            rhs[i * m..i * m + nf].copy_from_slice(&f[i * nf..(i + 1) * nf]);
            for j in 0..nb {
                rhs[i * m + nf + j] = -s[i * nb + j];
            }
        }
        if nb > 0 {
            lu_solve(a, nb, &mut rhs, m)?;
        }
        let mut p_psi = vec![0.0; nb * nf];
        let mut p_v = vec![0.0; nb * nb];
        for i in 0..nb {
            p_psi[i * nf..(i + 1) * nf].copy_from_slice(&rhs[i * m..i * m + nf]);
            p_v[i * nb..(i + 1) * nb].copy_from_slice(&rhs[i * m + nf..(i + 1) * m]);
        }
        // free-surface vertical velocity: ψ_z = Q_B φ + Q_V V + K ψ
        let mut q_b = vec![0.0; nf * nb];
        let mut q_v = vec![0.0; nf * nb];
        let mut k = vec![0.0; nf * nf];
        let two_pi = 2.0 * PI;
        for (i, pi) in fs.iter().enumerate() {
            let y = pi.mid[0];
            chain_integrals([y, 0.0], &body, &images_fs, None, false, &mut row);
            for (j, it) in row.iter().enumerate() {
                q_b[i * nb + j] = it.grad_d[1] / two_pi;
                q_v[i * nb + j] = -it.grad_s[1] / two_pi;
            }
            for (j, pj) in fs.iter().enumerate() {
                k[i * nf + j] = free_surface_dtn(y, pj.a[0], pj.b[0], image);
            }
        }
        let mut m_psi = matmul(&q_b, &p_psi, nf, nb, nf);
        for (x, kk) in m_psi.iter_mut().zip(&k) {
            *x += kk;
        }
        let mut m_v = matmul(&q_b, &p_v, nf, nb, nb);
        for (x, q) in m_v.iter_mut().zip(&q_v) {
            *x += q;
        }
        let w: Vec<f64> = body.iter().map(|p| mult * p.n[1] * p.len).collect();
        // w^T P (row combinations, contiguous)
        let mut r_psi = vec![0.0; nf];
        let mut r_v = vec![0.0; nb];
        for i in 0..nb {
            for (r, p) in r_psi.iter_mut().zip(&p_psi[i * nf..(i + 1) * nf]) {
                *r += w[i] * p;
            }
            for (r, p) in r_v.iter_mut().zip(&p_v[i * nb..(i + 1) * nb]) {
                *r += w[i] * p;
            }
        }
        let nz: Vec<f64> = body.iter().map(|p| p.n[1]).collect();
        let m_a: Vec<f64> = if nb > 0 {
            m_v.chunks_exact(nb).map(|row| dot4(row, &nz)).collect()
        } else {
            vec![0.0; nf]
        };
        let f_a = (0..nb).map(|j| r_v[j] * nz[j]).sum();
        let mut anchor_of = vec![usize::MAX; nb];
        let mut anchors = Vec::new();
        for g in &layout.groups {
            for e in [g.lo, g.hi] {
                if let End::Waterline { anchor, .. } = e {
                    if anchor_of[anchor] == usize::MAX {
                        anchor_of[anchor] = anchors.len();
                        anchors.push(AnchorRow {
                            p_psi: p_psi[anchor * nf..(anchor + 1) * nf].to_vec(),
                            p_v: p_v[anchor * nb..(anchor + 1) * nb].to_vec(),
                        });
                    }
                }
            }
        }
        let widths: Vec<f64> = fs.iter().map(|p| p.len).collect();
        let kappa_max = power_iteration(&m_psi, &widths, nf);
        Some(StationSystem {
            layout,
            nb,
            nf,
            body_z: body.iter().map(|p| p.mid[1]).collect(),
            body_nz: nz,
            m_psi,
            m_v,
            r_psi,
            r_v,
            m_a,
            f_a,
            anchors,
            anchor_of,
            kappa_max,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The band the waterline occupies is two half-beams over panels of B/30: exactly 30
    /// panels whatever the round-off of the band's ends (31 for some beams and centres
    /// before, which moved the 2.5-D coefficients of a hull by up to 2 % in B33 and 7 % in
    /// F3 under a 1e-9 change of scale).
    #[test]
    fn waterline_band_has_a_whole_number_of_panels_despite_round_off() {
        for (centre, half_beam) in [
            (0.35, 0.12),
            (0.455, 0.08736135),
            (10.0333, 1.92643),
            (0.0, 0.15),
        ] {
            for s in [1.0, 1.0 + 1e-9, 3.0, 22.05128205128205] {
                let (c, hb) = (centre * s, half_beam * s);
                let grid = FsGrid::new(c, hb, 2.0 * hb / 30.0, 1.08, 0.0, c + 20.0 * hb, false);
                let lo = if c > 0.0 { c - hb } else { 0.0 };
                let inside = grid
                    .nodes
                    .iter()
                    .filter(|&&y| y >= lo - 1e-9 * hb && y <= c + hb + 1e-9 * hb)
                    .count();
                let want = if c > 0.0 { 31 } else { 16 };
                assert_eq!(inside, want, "centre {c}, half beam {hb}");
            }
        }
    }

    /// A closed circle in unbounded fluid (no images, no free surface): the heave potential
    /// of `(πI − D) φ = −S V`, `V = N_z`, gives the added mass `ρ∮φ N_z dl = +ρπr²` (the
    /// normal and sign conventions of the body equation), converging at (better than) second
    /// order in the panels.
    #[test]
    fn closed_circle_added_mass_is_rho_pi_r_squared() {
        use super::super::panels::chain_integrals;
        let r = 0.3;
        let mut errs = Vec::new();
        for n in [32, 64, 128] {
            let pts: Vec<[f64; 2]> = (0..=n)
                .map(|i| {
                    let th = -2.0 * PI * i as f64 / n as f64;
                    [r * th.cos(), -1.0 + r * th.sin()]
                })
                .collect();
            let body: Vec<Panel> = pts
                .windows(2)
                .map(|w| Panel::clockwise(w[0], w[1]))
                .collect();
            let mut a = vec![0.0; n * n];
            let mut rhs = vec![0.0; n];
            let mut row = Vec::new();
            for (i, p) in body.iter().enumerate() {
                chain_integrals(
                    p.mid,
                    &body,
                    &[(1.0, false, false)],
                    Some(i),
                    false,
                    &mut row,
                );
                for (j, it) in row.iter().enumerate() {
                    a[i * n + j] = if i == j { PI } else { 0.0 } - it.d;
                    rhs[i] -= it.s * body[j].n[1];
                }
            }
            lu_solve(a, n, &mut rhs, 1).unwrap();
            let am: f64 = body.iter().zip(&rhs).map(|(p, f)| f * p.n[1] * p.len).sum();
            errs.push((am - PI * r * r) / (PI * r * r));
        }
        println!("closed circle, 32/64/128 panels: relative errors {errs:?}");
        assert!(errs[2].abs() < 1e-3, "{errs:?}");
        assert!(errs[0].abs() / errs[1].abs() > 3.5, "{errs:?}");
    }

    #[test]
    fn grid_is_uniform_over_the_band_and_graded_outside() {
        let g = FsGrid::new(0.35, 0.12, 0.01, 1.1, 0.0, 20.0, false);
        assert!(g.nodes[0].abs() < 1e-15);
        assert!((g.nodes.last().unwrap() - 20.0).abs() < 1e-12);
        let i = g
            .nodes
            .iter()
            .position(|&y| (y - 0.23).abs() < 1e-9)
            .unwrap();
        for j in i..i + 24 {
            assert!((g.nodes[j + 1] - g.nodes[j] - 0.01).abs() < 1e-9);
        }
        let full = FsGrid::new(0.35, 0.12, 0.01, 1.1, 0.0, 20.0, true);
        assert_eq!(full.nodes.len(), 2 * g.nodes.len() - 1);
    }

    #[test]
    fn layout_clips_and_merges_small_pieces() {
        let g = FsGrid::new(0.0, 0.1, 0.01, 1.1, 0.0, 5.0, false);
        let bodies = [Occupied {
            lo: 0.0,
            hi: 0.0512,
            lo_anchor: None,
            hi_anchor: 0,
        }];
        let l = layout(&g, &bodies, true);
        assert_eq!(l.groups.len(), 1);
        // 0.0512..0.06 is 0.88 of a cell: kept; the next piece starts at 0.06
        assert!((l.panels[0][0] - 0.0512).abs() < 1e-12);
        assert!((l.panels[0][1] - 0.06).abs() < 1e-9);
        let bodies = [Occupied {
            lo: 0.0,
            hi: 0.0582,
            lo_anchor: None,
            hi_anchor: 0,
        }];
        let l = layout(&g, &bodies, true);
        assert!((l.panels[0][1] - 0.07).abs() < 1e-9, "{:?}", l.panels[0]);
        assert!(matches!(l.groups[0].lo, End::Waterline { .. }));
        assert!(matches!(l.groups[0].hi, End::Truncation));
    }

    /// Gauss-Legendre nodes and weights on [−1, 1] (Newton on the Legendre recurrence).
    fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
                let mut dp = 0.0;
                for _ in 0..100 {
                    let (mut p0, mut p1) = (1.0, x);
                    for k in 2..=n {
                        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                        p0 = p1;
                        p1 = p2;
                    }
                    dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                    let dx = p1 / dp;
                    x -= dx;
                    if dx.abs() < 1e-15 {
                        break;
                    }
                }
                (x, 2.0 / ((1.0 - x * x) * dp * dp))
            })
            .collect()
    }

    /// Manufactured harmonic potential in z < 0, even in y: a source and sink pair inside
    /// the hull section with their free-surface images (zero on z = 0), plus the Poisson
    /// extension of a smooth free-surface bump (1 − s²)², s = (y − m)/w, and its mirror.
    struct Manufactured {
        q0: [f64; 2],
        m: f64,
        w: f64,
        quad: Vec<(f64, f64)>,
    }

    impl Manufactured {
        fn bump(&self, y: f64) -> (f64, f64) {
            let s = (y - self.m) / self.w;
            if s.abs() >= 1.0 {
                (0.0, 0.0)
            } else {
                ((1.0 - s * s).powi(2), -4.0 * s * (1.0 - s * s) / self.w)
            }
        }

        /// φ, φ_y, φ_z at a fluid point.
        fn eval(&self, p: [f64; 2]) -> [f64; 3] {
            let mut out = [0.0; 3];
            for (sy, sz, sign) in [
                (1.0, 1.0, 1.0),
                (1.0, -1.0, -1.0),
                (-1.0, 1.0, 1.0),
                (-1.0, -1.0, -1.0),
            ] {
                let q = [sy * self.q0[0], sz * self.q0[1]];
                let (dy, dz) = (p[0] - q[0], p[1] - q[1]);
                let r2 = dy * dy + dz * dz;
                out[0] += sign * 0.5 * r2.ln();
                out[1] += sign * dy / r2;
                out[2] += sign * dz / r2;
            }
            // Poisson: (1/π)∫ψ(η) |z| / ((y − η)² + z²) dη over both bumps, composite Gauss
            let zz = -p[1];
            for mirror in [1.0, -1.0] {
                let n_sub = 400;
                let (a, b) = (self.m - self.w, self.m + self.w);
                for k in 0..n_sub {
                    let (u0, u1) = (
                        a + (b - a) * k as f64 / n_sub as f64,
                        a + (b - a) * (k + 1) as f64 / n_sub as f64,
                    );
                    for &(t, wt) in &self.quad {
                        let eta = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * t;
                        let wq = 0.5 * (u1 - u0) * wt;
                        let (psi, _) = self.bump(eta);
                        let dy = p[0] - mirror * eta;
                        let d2 = dy * dy + zz * zz;
                        out[0] += wq * psi * zz / d2 / PI;
                        out[1] += wq * psi * (-2.0 * zz * dy / (d2 * d2)) / PI;
                        // d/dz of |z|/d2 with |z| = −z
                        out[2] += wq * psi * (-(1.0 / d2) + 2.0 * zz * zz / (d2 * d2)) / PI;
                    }
                }
            }
            out
        }

        /// ψ on z = 0 and the exact φ_z there.
        fn surface(&self, y: f64) -> (f64, f64) {
            let psi = self.bump(y).0 + self.bump(-y).0;
            let mut dz = 0.0;
            // sources: d/dz on z = 0 of the image pairs = 2 × the direct z-derivative
            for sy in [1.0, -1.0] {
                let q = [sy * self.q0[0], self.q0[1]];
                let (dy, dzq) = (y - q[0], -q[1]);
                dz += 2.0 * dzq / (dy * dy + dzq * dzq);
            }
            // Poisson part: H(ψ')(y) = (1/π) PV∫ ψ'(η)/(y − η) dη, singularity subtracted
            for mirror in [1.0, -1.0] {
                let (a, b) = (self.m - self.w, self.m + self.w);
                let yy = mirror * y;
                let d_at = self.bump(yy).1;
                let inside = yy > a && yy < b;
                let n_sub = 400;
                let mut acc = 0.0;
                for k in 0..n_sub {
                    let (u0, u1) = (
                        a + (b - a) * k as f64 / n_sub as f64,
                        a + (b - a) * (k + 1) as f64 / n_sub as f64,
                    );
                    for &(t, wt) in &self.quad {
                        let eta = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * t;
                        let wq = 0.5 * (u1 - u0) * wt;
                        let f = self.bump(eta).1 - if inside { d_at } else { 0.0 };
                        acc += wq * f / (yy - eta);
                    }
                }
                if inside {
                    acc += d_at * ((yy - a) / (b - yy)).ln();
                }
                // the mirrored bump ψ(−η): its contribution at y is the direct one at −y
                dz += acc / PI;
            }
            (psi, dz)
        }
    }

    /// Errors of the station system on the manufactured potential: max over the waterline
    /// (anchor) panels of |φ − φ_ex|, max over free-surface midpoints of |ψ_z − φ_z,ex|
    /// outside the two panels next to each waterline (the 90° corner, where constant panels
    /// leave a local O(1) error in ψ_z that does not shrink with h but covers a width O(h)),
    /// and the relative error of the body integral ∮φ N_z dl.
    fn manufactured_errors(n: usize) -> (f64, f64, f64) {
        let (yc, r) = (0.35, 0.1);
        let pts: Vec<[f64; 2]> = (0..=2 * n)
            .map(|i| {
                let th = PI * i as f64 / (2 * n) as f64;
                [yc + r * th.cos(), -r * th.sin()]
            })
            .collect();
        let grid = FsGrid::new(yc, r, r / n as f64, 1.05, 0.0, 3.0, false);
        let sys = StationSystem::new(
            std::slice::from_ref(&pts),
            &grid,
            Symmetry::CentreplaneImage,
        )
        .unwrap();
        let mf = Manufactured {
            q0: [yc + 0.02, -0.04],
            m: 0.7,
            w: 0.2,
            quad: gauss_legendre(8),
        };
        let (body, _) = body_panels(&[pts]);
        let v: Vec<f64> = body
            .iter()
            .map(|p| {
                let e = mf.eval(p.mid);
                e[1] * p.n[0] + e[2] * p.n[1]
            })
            .collect();
        let centres = sys.layout.centres();
        let psi: Vec<f64> = centres.iter().map(|&y| mf.surface(y).0).collect();
        let (nb, nf) = (sys.nb, sys.nf);
        // φ at the body from the anchor-free route: solve again via the rows of the system
        let mut err_phi = 0.0_f64;
        let mut force = 0.0;
        for (a, row) in sys.anchors.iter().enumerate() {
            let _ = a;
            let phi: f64 = (0..nf).map(|k| row.p_psi[k] * psi[k]).sum::<f64>()
                + (0..nb).map(|j| row.p_v[j] * v[j]).sum::<f64>();
            let idx = sys.anchor_of.iter().position(|&x| x == a).unwrap();
            err_phi = err_phi.max((phi - mf.eval(body[idx].mid)[0]).abs());
        }
        force += (0..nf).map(|k| sys.r_psi[k] * psi[k]).sum::<f64>()
            + (0..nb).map(|j| sys.r_v[j] * v[j]).sum::<f64>();
        let exact: f64 = body
            .iter()
            .map(|p| {
                // Simpson on each panel
                let f = |t: f64| {
                    let q = [
                        p.a[0] + t * (p.b[0] - p.a[0]),
                        p.a[1] + t * (p.b[1] - p.a[1]),
                    ];
                    mf.eval(q)[0]
                };
                2.0 * p.n[1] * p.len * (f(0.0) + 4.0 * f(0.5) + f(1.0)) / 6.0
            })
            .sum();
        let mut err_dz = 0.0_f64;
        for (i, &y) in centres.iter().enumerate() {
            let first = sys.layout.groups.iter().any(|g| {
                (g.start..g.end).contains(&i)
                    && ((matches!(g.lo, End::Waterline { .. }) && i < g.start + 2)
                        || (matches!(g.hi, End::Waterline { .. }) && i + 2 >= g.end))
            });
            if first || y > 2.0 {
                continue;
            }
            let dz: f64 = (0..nf).map(|k| sys.m_psi[i * nf + k] * psi[k]).sum::<f64>()
                + (0..nb).map(|j| sys.m_v[i * nb + j] * v[j]).sum::<f64>();
            err_dz = err_dz.max((dz - mf.surface(y).1).abs());
        }
        (err_phi, err_dz, (force - exact).abs() / exact.abs())
    }

    /// The cross-plane solver converges at its order on a manufactured harmonic potential
    /// (body Neumann data, free-surface Dirichlet data, centreplane image, a semicircular
    /// demihull section with its 90° waterline corners), halving every panel: the body
    /// integral ∮φ N_z dl (what the forces use) at second order, the potential of the
    /// waterline panels at (better than) second order, the free-surface vertical velocity
    /// at first order.
    #[test]
    fn cross_plane_solver_converges_on_a_manufactured_potential() {
        let e: Vec<(f64, f64, f64)> = [8, 16, 32, 64]
            .iter()
            .map(|&n| manufactured_errors(n))
            .collect();
        for (w, n) in e.windows(2).zip([8, 16, 32]) {
            let order = |a: f64, b: f64| (a / b).log2();
            let o = [
                order(w[0].0, w[1].0),
                order(w[0].1, w[1].1),
                order(w[0].2, w[1].2),
            ];
            println!(
                "n {n} -> {}: errors {:?} -> {:?}, orders {o:.2?}",
                2 * n,
                w[0],
                w[1]
            );
            assert!(o[0] > 2.0 && o[1] > 0.9 && o[2] > 1.9, "orders {o:?}");
        }
        // at 64 panels per half section: body integral within 0.02 %
        assert!(e[3].2 < 2e-4, "{:?}", e[3]);
    }
}
