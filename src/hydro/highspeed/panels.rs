//! Straight panels in the cross-plane and their Rankine (`ln r`) influence integrals, with
//! the images that close the cross-plane problem.
//!
//! For a straight panel from `A` to `B` (length `l`, unit tangent `t`, unit normal `n`) and a
//! field point `p`, with local coordinates `ξ = (p − A)·t`, `η = (p − A)·n`, `s₁ = −ξ`,
//! `s₂ = l − ξ`, `r₁ = |p − A|`, `r₂ = |p − B|` and the signed angle the panel subtends at p,
//! `Δθ = atan2(η l, η² + s₁ s₂)`, the integrals are closed forms (constant strength):
//!
//! - single layer `S(p) = ∫ ln|p − q| dl_q = s₂ ln r₂ − s₁ ln r₁ − l + η Δθ`;
//! - double layer `D(p) = ∫ ∂ ln|p − q| / ∂n_q dl_q = −Δθ` (principal value 0 on the panel
//!   itself);
//! - gradients in p: `∇S = (ln r₁ − ln r₂) t + Δθ n`,
//!   `∇D = −[(η/r₁² − η/r₂²) t + (s₁/r₁² − s₂/r₂²) n]`.
//!
//! The kernel of the cross-plane problem is `G = ln r` plus images ([`Images`]): the
//! free-surface image `− ln r̄` (reflection in z = 0, opposite sign) makes `G = 0` on the
//! whole plane z = 0, so the free surface enters with its known Dirichlet data only and the
//! far field decays like a dipole (no truncation boundary is needed, see the module docs of
//! `highspeed`); the centreplane image `+ ln r'` (reflection in y = 0, same sign) gives
//! `∂G/∂y = 0` on y = 0 for the symmetric heave-pitch problem in head seas.

/// A straight panel of the cross-plane (y, z): body contour or free surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Panel {
    /// Start point `[y, z]`.
    pub a: [f64; 2],
    /// End point.
    pub b: [f64; 2],
    /// Midpoint (collocation point).
    pub mid: [f64; 2],
    /// Unit tangent from `a` to `b`.
    pub t: [f64; 2],
    /// Unit normal: out of the fluid (into the body on the hull, +z on the free surface).
    pub n: [f64; 2],
    /// Length \[m\].
    pub len: f64,
}

impl Panel {
    /// Panel from `a` to `b` with the normal `t` turned clockwise, `(t_z, −t_y)`: the normal
    /// into the body for a contour run clockwise (from its +y waterline down around the keel).
    pub fn clockwise(a: [f64; 2], b: [f64; 2]) -> Self {
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        let t = [d[0] / len, d[1] / len];
        Panel {
            a,
            b,
            mid: [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])],
            t,
            n: [t[1], -t[0]],
            len,
        }
    }

    /// Free-surface panel on z = 0 from `y0` to `y1 > y0`, normal +z.
    pub fn free_surface(y0: f64, y1: f64) -> Self {
        Panel {
            a: [y0, 0.0],
            b: [y1, 0.0],
            mid: [0.5 * (y0 + y1), 0.0],
            t: [1.0, 0.0],
            n: [0.0, 1.0],
            len: y1 - y0,
        }
    }

    /// The panel reflected in y = 0 (`ry`) and/or z = 0 (`rz`), normal reflected with it.
    pub fn reflected(&self, ry: bool, rz: bool) -> Self {
        let f = |v: [f64; 2]| [if ry { -v[0] } else { v[0] }, if rz { -v[1] } else { v[1] }];
        Panel {
            a: f(self.a),
            b: f(self.b),
            mid: f(self.mid),
            t: f(self.t),
            n: f(self.n),
            len: self.len,
        }
    }
}

/// The four integrals of one panel at one field point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Integrals {
    /// `∫ ln r dl`.
    pub s: f64,
    /// `∫ ∂ ln r/∂n_q dl`.
    pub d: f64,
    /// `∇_p S`.
    pub grad_s: [f64; 2],
    /// `∇_p D`.
    pub grad_d: [f64; 2],
}

impl Integrals {
    fn add_scaled(&mut self, o: &Integrals, c: f64) {
        self.s += c * o.s;
        self.d += c * o.d;
        self.grad_s[0] += c * o.grad_s[0];
        self.grad_s[1] += c * o.grad_s[1];
        self.grad_d[0] += c * o.grad_d[0];
        self.grad_d[1] += c * o.grad_d[1];
    }
}

/// Closed-form integrals of `panel` at `p` (see the module docs). With `on_panel` the point
/// is the panel's own midpoint: `D` is its principal value 0 and `S = l(ln(l/2) − 1)`
/// exactly (the gradients are not needed there and are returned as zero).
pub(crate) fn integrals(p: [f64; 2], panel: &Panel, on_panel: bool) -> Integrals {
    let l = panel.len;
    if on_panel {
        return Integrals {
            s: l * ((0.5 * l).ln() - 1.0),
            ..Integrals::default()
        };
    }
    let u = [p[0] - panel.a[0], p[1] - panel.a[1]];
    let xi = u[0] * panel.t[0] + u[1] * panel.t[1];
    let eta = u[0] * panel.n[0] + u[1] * panel.n[1];
    let s1 = -xi;
    let s2 = l - xi;
    let r1s = s1 * s1 + eta * eta;
    let r2s = s2 * s2 + eta * eta;
    let dth = (eta * l).atan2(eta * eta + s1 * s2);
    let (ln1, ln2) = (0.5 * r1s.ln(), 0.5 * r2s.ln());
    let s = s2 * ln2 - s1 * ln1 - l + eta * dth;
    let gs_t = ln1 - ln2;
    let gd_t = -(eta / r1s - eta / r2s);
    let gd_n = -(s1 / r1s - s2 / r2s);
    let (t, n) = (panel.t, panel.n);
    Integrals {
        s,
        d: -dth,
        grad_s: [gs_t * t[0] + dth * n[0], gs_t * t[1] + dth * n[1]],
        grad_d: [gd_t * t[0] + gd_n * n[0], gd_t * t[1] + gd_n * n[1]],
    }
}

/// Images of the kernel `G = Σ sign · ln|p − R q|`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Images {
    /// Free-surface image `− ln r̄` (G = 0 on z = 0).
    pub free_surface: bool,
    /// Centreplane image `+ ln r'` (∂G/∂y = 0 on y = 0).
    pub centreplane: bool,
}

impl Images {
    /// `(sign, reflect y, reflect z)` of every term, the direct one first.
    pub fn terms(&self) -> Vec<(f64, bool, bool)> {
        let mut v = vec![(1.0, false, false)];
        if self.free_surface {
            v.push((-1.0, false, true));
        }
        if self.centreplane {
            v.push((1.0, true, false));
            if self.free_surface {
                v.push((-1.0, true, true));
            }
        }
        v
    }
}

/// Integrals of `panel` and its images at `p`; `self_panel` marks the direct term as the
/// point's own panel (the per-panel reference of [`chain_integrals`], used by the tests).
#[cfg(test)]
pub(crate) fn kernel_integrals(
    p: [f64; 2],
    panel: &Panel,
    images: &[(f64, bool, bool)],
    self_panel: bool,
) -> Integrals {
    let mut out = Integrals::default();
    for (k, &(sign, ry, rz)) in images.iter().enumerate() {
        let q = if ry || rz {
            panel.reflected(ry, rz)
        } else {
            *panel
        };
        let it = integrals(p, &q, self_panel && k == 0);
        out.add_scaled(&it, sign);
    }
    out
}

/// Node quantities of one field point: `ln r` and the direction angle of `X − p`.
#[derive(Clone, Copy)]
struct Node {
    at: [f64; 2],
    ln_r: f64,
    theta: f64,
}

fn node(p: [f64; 2], x: [f64; 2]) -> Node {
    let v = [x[0] - p[0], x[1] - p[1]];
    Node {
        at: x,
        ln_r: 0.5 * (v[0] * v[0] + v[1] * v[1]).ln(),
        theta: v[1].atan2(v[0]),
    }
}

/// Wrap an angle difference to (−π, π].
fn wrap(a: f64) -> f64 {
    use std::f64::consts::PI;
    if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
}

/// [`kernel_integrals`] of every panel of `panels` at `p`, sharing the logarithms and
/// angles of nodes common to consecutive panels (a contour or a run of free-surface panels):
/// one `ln` and one `atan2` per node instead of two and one per panel. `self_index` marks
/// the point's own panel (direct term). With `only_d` the single layer and the gradients are
/// skipped (only the angle per node is needed).
pub(crate) fn chain_integrals(
    p: [f64; 2],
    panels: &[Panel],
    images: &[(f64, bool, bool)],
    self_index: Option<usize>,
    only_d: bool,
    out: &mut Vec<Integrals>,
) {
    out.clear();
    out.resize(panels.len(), Integrals::default());
    for (k, &(sign, ry, rz)) in images.iter().enumerate() {
        let mut last: Option<Node> = None;
        for (j, pan) in panels.iter().enumerate() {
            let q = if ry || rz {
                pan.reflected(ry, rz)
            } else {
                *pan
            };
            if k == 0 && self_index == Some(j) {
                let it = integrals(p, &q, true);
                out[j].add_scaled(&it, sign);
                last = None;
                continue;
            }
            let na = match last {
                // the same point copied from the previous panel's end (exact identity)
                Some(n)
                    if n.at[0].to_bits() == q.a[0].to_bits()
                        && n.at[1].to_bits() == q.a[1].to_bits() =>
                {
                    n
                }
                _ => {
                    if only_d {
                        Node {
                            at: q.a,
                            ln_r: 0.0,
                            theta: (q.a[1] - p[1]).atan2(q.a[0] - p[0]),
                        }
                    } else {
                        node(p, q.a)
                    }
                }
            };
            let nb = if only_d {
                Node {
                    at: q.b,
                    ln_r: 0.0,
                    theta: (q.b[1] - p[1]).atan2(q.b[0] - p[0]),
                }
            } else {
                node(p, q.b)
            };
            last = Some(nb);
            // orientation of (t, n): +1 when n is t turned counter-clockwise
            let sigma = q.t[0] * q.n[1] - q.t[1] * q.n[0];
            let dth = sigma * wrap(nb.theta - na.theta);
            let o = &mut out[j];
            o.d -= sign * dth;
            if only_d {
                continue;
            }
            let l = q.len;
            let u = [p[0] - q.a[0], p[1] - q.a[1]];
            let xi = u[0] * q.t[0] + u[1] * q.t[1];
            let eta = u[0] * q.n[0] + u[1] * q.n[1];
            let (s1, s2) = (-xi, l - xi);
            let r1s = s1 * s1 + eta * eta;
            let r2s = s2 * s2 + eta * eta;
            o.s += sign * (s2 * nb.ln_r - s1 * na.ln_r - l + eta * dth);
            let gs_t = na.ln_r - nb.ln_r;
            let gd_t = -(eta / r1s - eta / r2s);
            let gd_n = -(s1 / r1s - s2 / r2s);
            o.grad_s[0] += sign * (gs_t * q.t[0] + dth * q.n[0]);
            o.grad_s[1] += sign * (gs_t * q.t[1] + dth * q.n[1]);
            o.grad_d[0] += sign * (gd_t * q.t[0] + gd_n * q.n[0]);
            o.grad_d[1] += sign * (gd_t * q.t[1] + gd_n * q.n[1]);
        }
    }
}

/// z-derivative at a free-surface point `(y, 0)` of the potential of a constant Dirichlet
/// value on the free-surface panel `[y0, y1]` (with the free-surface image and, if `mirror`,
/// the centreplane image), divided by 2π: the half-plane Dirichlet-to-Neumann kernel
/// `(1/π)[1/(y − y0) − 1/(y − y1)]` (+ the image panel `[−y1, −y0]`).
pub(crate) fn free_surface_dtn(y: f64, y0: f64, y1: f64, mirror: bool) -> f64 {
    let mut k = 1.0 / (y - y0) - 1.0 / (y - y1);
    if mirror {
        k += 1.0 / (y + y1) - 1.0 / (y + y0);
    }
    k / std::f64::consts::PI
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd_check(p: [f64; 2], pan: &Panel) {
        let h = 1e-6;
        let it = integrals(p, pan, false);
        for c in 0..2 {
            let mut pp = p;
            pp[c] += h;
            let mut pm = p;
            pm[c] -= h;
            let (a, b) = (integrals(pp, pan, false), integrals(pm, pan, false));
            let gs = (a.s - b.s) / (2.0 * h);
            let gd = (a.d - b.d) / (2.0 * h);
            assert!(
                (gs - it.grad_s[c]).abs() < 1e-6 * (1.0 + gs.abs()),
                "{gs} {:?}",
                it
            );
            assert!(
                (gd - it.grad_d[c]).abs() < 1e-5 * (1.0 + gd.abs()),
                "{gd} {:?}",
                it
            );
        }
    }

    /// Closed forms against brute-force quadrature and finite differences.
    #[test]
    fn panel_integrals_match_quadrature_and_finite_differences() {
        let pan = Panel::clockwise([0.3, -0.1], [0.1, -0.25]);
        for p in [[0.5, -0.4], [0.0, -0.05], [0.2, 0.1], [0.25, -0.16]] {
            let n = 200_000;
            let (mut s, mut d) = (0.0, 0.0);
            for i in 0..n {
                let f = (i as f64 + 0.5) / n as f64;
                let q = [
                    pan.a[0] + f * (pan.b[0] - pan.a[0]),
                    pan.a[1] + f * (pan.b[1] - pan.a[1]),
                ];
                let r = [q[0] - p[0], q[1] - p[1]];
                let r2 = r[0] * r[0] + r[1] * r[1];
                s += 0.5 * r2.ln() * pan.len / n as f64;
                d += (r[0] * pan.n[0] + r[1] * pan.n[1]) / r2 * pan.len / n as f64;
            }
            let it = integrals(p, &pan, false);
            assert!((it.s - s).abs() < 1e-8, "{} {s}", it.s);
            assert!((it.d - d).abs() < 1e-6, "{} {d}", it.d);
            fd_check(p, &pan);
        }
    }

    /// A closed contour subtends −2π at an interior point, 0 outside, and −π (principal
    /// value) at the midpoint of one of its own panels (normal into the enclosed region).
    #[test]
    fn double_layer_of_a_closed_contour() {
        let n = 24;
        let pts: Vec<[f64; 2]> = (0..=n)
            .map(|i| {
                // clockwise circle of radius 0.2 about (0, −0.5)
                let th = -2.0 * std::f64::consts::PI * i as f64 / n as f64;
                [0.2 * th.cos(), -0.5 + 0.2 * th.sin()]
            })
            .collect();
        let panels: Vec<Panel> = pts
            .windows(2)
            .map(|w| Panel::clockwise(w[0], w[1]))
            .collect();
        let sum = |p: [f64; 2], own: Option<usize>| -> f64 {
            panels
                .iter()
                .enumerate()
                .map(|(j, q)| integrals(p, q, own == Some(j)).d)
                .sum()
        };
        assert!((sum([0.0, -0.5], None) + 2.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!(sum([0.5, -0.5], None).abs() < 1e-12);
        let own = sum(panels[3].mid, Some(3));
        assert!((own + std::f64::consts::PI).abs() < 1e-12, "{own}");
    }

    /// The node-sharing chain evaluation equals the per-panel closed forms.
    #[test]
    fn chain_integrals_equal_the_per_panel_integrals() {
        let pts: Vec<[f64; 2]> = (0..=12)
            .map(|i| {
                let th = std::f64::consts::PI * i as f64 / 12.0;
                [0.35 + 0.1 * th.cos(), -0.12 * th.sin()]
            })
            .collect();
        let chain: Vec<Panel> = pts
            .windows(2)
            .map(|w| Panel::clockwise(w[0], w[1]))
            .collect();
        let images = Images {
            free_surface: true,
            centreplane: true,
        }
        .terms();
        let mut out = Vec::new();
        for (p, own) in [
            ([0.6, -0.05], None),
            ([0.3, 0.0], None),
            (chain[4].mid, Some(4)),
        ] {
            chain_integrals(p, &chain, &images, own, false, &mut out);
            let mut d_only = Vec::new();
            chain_integrals(p, &chain, &images, own, true, &mut d_only);
            for (j, q) in chain.iter().enumerate() {
                let r = kernel_integrals(p, q, &images, own == Some(j));
                let o = out[j];
                for (a, b) in [
                    (o.s, r.s),
                    (o.d, r.d),
                    (d_only[j].d, r.d),
                    (o.grad_s[0], r.grad_s[0]),
                    (o.grad_s[1], r.grad_s[1]),
                ] {
                    assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "{a} {b}");
                }
                if own != Some(j) {
                    for (a, b) in [(o.grad_d[0], r.grad_d[0]), (o.grad_d[1], r.grad_d[1])] {
                        assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{a} {b}");
                    }
                }
            }
        }
    }

    #[test]
    fn free_surface_dtn_matches_the_general_gradient() {
        let images = Images {
            free_surface: true,
            centreplane: true,
        }
        .terms();
        let pan = Panel::free_surface(0.3, 0.34);
        for y in [0.05, 0.31, 0.32, 0.5, 2.0] {
            let it = kernel_integrals([y, 0.0], &pan, &images, false);
            let k = free_surface_dtn(y, 0.3, 0.34, true);
            let g = it.grad_d[1] / (2.0 * std::f64::consts::PI);
            assert!((g - k).abs() < 1e-9 * (1.0 + k.abs()), "{g} {k}");
        }
    }
}
