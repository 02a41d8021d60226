//! Demihull forms (offsets, Wigley, round-bilge transom) and the hull file layout.

use super::DemihullForm;
use crate::error::{in_range, InvalidInput};
use crate::limits::{BEAM_M, DRAUGHT_M, HULL_LENGTH_M, OFFSET_COORDINATE_M};
use serde::{Deserialize, Serialize};

/// A hull file (`scenarios/hulls/*.json`).
///
/// ```json
/// { "name": "Wigley III", "notes": "Journée 1992",
///   "demihull": { "type": "wigley", "length_m": 3.0, "beam_m": 0.3,
///                 "draught_m": 0.1875, "alpha": 0.0 },
///   "spacing_m": 0.0 }
/// ```
///
/// `spacing_m` is the distance between the demihull centreplanes (0 or absent: monohull).
/// `mass_kg`, `lcg_m` (forward of the aft end of the waterline) and `kyy_m` (pitch radius of
/// gyration about the LCG) are optional; a scenario may override them, and when neither gives
/// them they default to the displaced mass, the LCB and 0.25 L.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullFile {
    /// Name of the vessel.
    pub name: String,
    /// Free text: sources, assumptions, scale, water.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub notes: String,
    /// Shape of one demihull.
    pub demihull: DemihullForm,
    /// Demihull centre spacing \[m\] (0 = monohull).
    #[serde(default)]
    pub spacing_m: f64,
    /// Mass \[kg\] (default: displaced mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// LCG forward of the aft end of the waterline \[m\] (default: LCB).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lcg_m: Option<f64>,
    /// Pitch radius of gyration about the LCG \[m\] (default 0.25 L).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kyy_m: Option<f64>,
    /// Froude scale λ of this hull: the full-size vessel's length over this hull's (1 for a
    /// full-scale hull; absent: unknown). Lets `--full-scale` report the metrics of the
    /// full-size vessel ([`crate::metrics::froude`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub froude_scale: Option<f64>,
}

/// Wigley hull (Journée 1992): half breadth
/// `y = (B/2)[(1 − ζ²)(1 − ξ²)(1 + 0.2ξ²) + α ζ²(1 − ζ⁸)(1 − ξ²)⁴]`,
/// `ξ = 2x'/L` (x' from midship), `ζ = z/T`. Journée's hulls: I (B 0.3 m, α 1),
/// II (0.6 m, 1), III (0.3 m, 0), IV (0.6 m, 0), all L 3 m, T 0.1875 m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wigley {
    /// Waterline length L \[m\].
    pub length_m: f64,
    /// Waterline beam B \[m\].
    pub beam_m: f64,
    /// Draught T \[m\].
    pub draught_m: f64,
    /// Fullness parameter α (0 for Wigley III/IV, 1 for I/II).
    pub alpha: f64,
}

impl Wigley {
    pub(crate) fn validate(&self) -> Result<(), InvalidInput> {
        HULL_LENGTH_M.check("length_m", self.length_m)?;
        BEAM_M.check("beam_m", self.beam_m)?;
        DRAUGHT_M.check("draught_m", self.draught_m)?;
        in_range("alpha", self.alpha, 0.0, 1.0)?;
        Ok(())
    }

    pub(crate) fn half_section(&self, x_m: f64, segments: usize) -> Vec<[f64; 2]> {
        let xi = 2.0 * (x_m - 0.5 * self.length_m) / self.length_m;
        if !(xi > -1.0 && xi < 1.0) {
            return Vec::new();
        }
        let t = self.draught_m;
        (0..=segments)
            .map(|j| {
                let theta = 0.5 * std::f64::consts::PI * j as f64 / segments as f64;
                let zeta = -theta.cos();
                let z2 = zeta * zeta;
                let e = 1.0 - xi * xi;
                let eta = (1.0 - z2) * e * (1.0 + 0.2 * xi * xi)
                    + self.alpha * z2 * (1.0 - z2.powi(4)) * e.powi(4);
                let z = if j == segments { 0.0 } else { zeta * t };
                [0.5 * self.beam_m * eta, z]
            })
            .collect()
    }
}

/// Slender round-bilge demihull with a pointed bow and an immersed transom (parametric form
/// for a wave-piercing catamaran demihull; u = x/L from the transom):
///
/// - waterline half breadth `w(u)`: aft of the maximum section `u_m`,
///   `(B/2)[1 − (1 − τ_b)((u_m − u)/u_m)²]` (transom breadth `τ_b B`); forward of it the
///   parabola `(B/2)[1 − ((u − u_m)/(1 − u_m))²]`, zero at the bow;
/// - keel depth `d(u)`: aft, `T[1 − (1 − τ_d)((u_m − u)/u_m)²]` (transom immersion `τ_d T`);
///   forward, `T[1 − ((u − u_m)/(1 − u_m))⁴]^{1/2}` (deep forefoot, zero at the stem);
/// - sections: super-ellipses `|y/w|ⁿ + |z/d|ⁿ = 1` (n = 2 elliptic; larger n fuller, with a
///   tighter bilge), sampled as `y = w sin^{2/n}θ`, `z = −d cos^{2/n}θ`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoundBilge {
    /// Waterline length L \[m\].
    pub length_m: f64,
    /// Maximum waterline beam B of the demihull \[m\].
    pub beam_m: f64,
    /// Maximum draught T \[m\].
    pub draught_m: f64,
    /// Position of the maximum section u_m, as a fraction of L forward of the transom (0..1).
    pub max_section_at: f64,
    /// Transom waterline breadth over B, τ_b (0..=1).
    pub transom_beam_ratio: f64,
    /// Transom immersion over T, τ_d (0..=1).
    pub transom_draught_ratio: f64,
    /// Section exponent n (1..=6; 2 = elliptic).
    pub section_exponent: f64,
}

impl RoundBilge {
    pub(crate) fn validate(&self) -> Result<(), InvalidInput> {
        HULL_LENGTH_M.check("length_m", self.length_m)?;
        BEAM_M.check("beam_m", self.beam_m)?;
        DRAUGHT_M.check("draught_m", self.draught_m)?;
        in_range("max_section_at", self.max_section_at, 0.05, 0.95)?;
        in_range("transom_beam_ratio", self.transom_beam_ratio, 0.0, 1.0)?;
        in_range(
            "transom_draught_ratio",
            self.transom_draught_ratio,
            0.0,
            1.0,
        )?;
        in_range("section_exponent", self.section_exponent, 1.0, 6.0)?;
        Ok(())
    }

    /// Waterline half breadth w and keel depth d at `x_m`.
    fn half_beam_and_depth(&self, x_m: f64) -> (f64, f64) {
        let u = x_m / self.length_m;
        let um = self.max_section_at;
        if !(0.0..1.0).contains(&u) {
            return (0.0, 0.0);
        }
        if u <= um {
            let s = (um - u) / um;
            (
                0.5 * self.beam_m * (1.0 - (1.0 - self.transom_beam_ratio) * s * s),
                self.draught_m * (1.0 - (1.0 - self.transom_draught_ratio) * s * s),
            )
        } else {
            let s = (u - um) / (1.0 - um);
            (
                0.5 * self.beam_m * (1.0 - s * s),
                self.draught_m * (1.0 - s.powi(4)).max(0.0).sqrt(),
            )
        }
    }

    pub(crate) fn half_section(&self, x_m: f64, segments: usize) -> Vec<[f64; 2]> {
        let (w, d) = self.half_beam_and_depth(x_m);
        if w <= 0.0 || d <= 0.0 {
            return Vec::new();
        }
        let p = 2.0 / self.section_exponent;
        (0..=segments)
            .map(|j| {
                let theta = 0.5 * std::f64::consts::PI * j as f64 / segments as f64;
                let y = if j == 0 { 0.0 } else { w * theta.sin().powf(p) };
                let z = if j == segments {
                    0.0
                } else {
                    -d * theta.cos().powf(p)
                };
                [y, z]
            })
            .collect()
    }
}

/// One station of a table of offsets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OffsetsStation {
    /// Longitudinal position \[m\], increasing forward; the first station is the aft end of the
    /// waterline.
    pub x_m: f64,
    /// Half-breadth points `[y_m, z_m]` from the keel to the deck: `y_m ≥ 0` from the demihull
    /// centreplane, `z_m` above the baseline, non-decreasing.
    pub points_m: Vec<[f64; 2]>,
}

/// Table of offsets of one demihull.
///
/// ```json
/// { "type": "offsets", "draught_m": 0.15,
///   "stations": [ { "x_m": 0.0, "points_m": [[0.0, 0.02], [0.08, 0.05], [0.12, 0.2]] }, ... ] }
/// ```
///
/// Stations must be in increasing `x_m`; the first defines the aft end of the waterline and
/// the last the bow. Between stations each section is resampled by girth and interpolated
/// linearly in x. A section whose first point is off the centreplane gets a keel point
/// `(0, z_first)` added.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Offsets {
    /// Design waterline height above the baseline \[m\].
    pub draught_m: f64,
    /// Stations, aft to forward.
    pub stations: Vec<OffsetsStation>,
}

impl Offsets {
    pub(crate) fn validate(&self) -> Result<(), InvalidInput> {
        DRAUGHT_M.check("draught_m", self.draught_m)?;
        if self.stations.len() < 2 {
            return Err(InvalidInput::new(
                "stations",
                format!("{} station(s)", self.stations.len()),
                "at least 2 stations",
            ));
        }
        for (i, st) in self.stations.iter().enumerate() {
            let f = format!("stations[{i}]");
            OFFSET_COORDINATE_M.check(&format!("{f}.x_m"), st.x_m)?;
            if i > 0 && st.x_m <= self.stations[i - 1].x_m {
                return Err(InvalidInput::new(
                    format!("{f}.x_m"),
                    st.x_m,
                    format!(
                        "stations in increasing x: > {} (stations[{}].x_m)",
                        self.stations[i - 1].x_m,
                        i - 1
                    ),
                ));
            }
            if st.points_m.is_empty() {
                return Err(InvalidInput::new(
                    format!("{f}.points_m"),
                    "[]",
                    "at least one [y_m, z_m] point",
                ));
            }
            for (j, p) in st.points_m.iter().enumerate() {
                let pf = format!("{f}.points_m[{j}]");
                if !(p[0].is_finite() && p[0] >= 0.0 && p[0] <= OFFSET_COORDINATE_M.hi) {
                    return Err(InvalidInput::new(
                        format!("{pf}[0]"),
                        p[0],
                        format!("a half breadth y_m in [0, {}] m", OFFSET_COORDINATE_M.hi),
                    ));
                }
                OFFSET_COORDINATE_M.check(&format!("{pf}[1]"), p[1])?;
                if j > 0 && p[1] < st.points_m[j - 1][1] {
                    return Err(InvalidInput::new(
                        format!("{pf}[1]"),
                        p[1],
                        format!(
                            "points from keel to deck: z_m >= {} (the previous point)",
                            st.points_m[j - 1][1]
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    pub(crate) fn length_m(&self) -> f64 {
        match (self.stations.first(), self.stations.last()) {
            (Some(a), Some(b)) => b.x_m - a.x_m,
            _ => 0.0,
        }
    }

    /// Immersed half section of station `i`, z relative to the waterline, resampled by girth
    /// into `segments` pieces (all points at the origin when nothing is immersed).
    fn resampled(&self, i: usize, segments: usize) -> Vec<[f64; 2]> {
        let st = &self.stations[i];
        let t = self.draught_m;
        let mut pts: Vec<[f64; 2]> = Vec::new();
        if let Some(first) = st.points_m.first() {
            if first[0] > 0.0 && first[1] < t {
                pts.push([0.0, first[1] - t]);
            }
        }
        for (j, p) in st.points_m.iter().enumerate() {
            if p[1] <= t {
                pts.push([p[0], p[1] - t]);
            } else {
                if j > 0 {
                    let q = st.points_m[j - 1];
                    if q[1] < t {
                        let s = (t - q[1]) / (p[1] - q[1]);
                        pts.push([q[0] + s * (p[0] - q[0]), 0.0]);
                    }
                }
                break;
            }
        }
        let zero = vec![[0.0, 0.0]; segments + 1];
        if pts.len() < 2 {
            return zero;
        }
        if let Some(last) = pts.last_mut() {
            last[1] = 0.0;
        }
        let mut girth = vec![0.0];
        for w in pts.windows(2) {
            let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            girth.push(girth.last().copied().unwrap_or(0.0) + d);
        }
        let total = girth.last().copied().unwrap_or(0.0);
        if total <= 0.0 {
            return zero;
        }
        let mut out = Vec::with_capacity(segments + 1);
        let mut k = 0;
        for j in 0..=segments {
            let s = total * j as f64 / segments as f64;
            while k + 2 < girth.len() && girth[k + 1] < s {
                k += 1;
            }
            let span = girth[k + 1] - girth[k];
            let f = if span > 0.0 {
                ((s - girth[k]) / span).clamp(0.0, 1.0)
            } else {
                0.0
            };
            out.push([
                pts[k][0] + f * (pts[k + 1][0] - pts[k][0]),
                pts[k][1] + f * (pts[k + 1][1] - pts[k][1]),
            ]);
        }
        out
    }

    pub(crate) fn half_section(&self, x_m: f64, segments: usize) -> Vec<[f64; 2]> {
        let x0 = match self.stations.first() {
            Some(s) => s.x_m,
            None => return Vec::new(),
        };
        let x = x_m + x0;
        let n = self.stations.len();
        if x < x0 - 1e-12 || x > self.stations[n - 1].x_m + 1e-12 {
            return Vec::new();
        }
        let i = self
            .stations
            .windows(2)
            .position(|w| x <= w[1].x_m)
            .unwrap_or(n - 2);
        let (a, b) = (&self.stations[i], &self.stations[i + 1]);
        let f = ((x - a.x_m) / (b.x_m - a.x_m)).clamp(0.0, 1.0);
        let pa = self.resampled(i, segments);
        let pb = self.resampled(i + 1, segments);
        let out: Vec<[f64; 2]> = pa
            .iter()
            .zip(pb.iter())
            .map(|(p, q)| [p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1])])
            .collect();
        if out.iter().all(|p| p[0] <= 0.0) {
            Vec::new()
        } else {
            out
        }
    }
}
