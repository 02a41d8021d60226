//! # Hull geometry and hydrostatics
//!
//! A [`Hull`] is one demihull plus a centre spacing: a catamaran has two identical demihulls
//! with their centreplanes at `y = ±spacing/2`, a monohull has spacing 0 and one hull. A
//! demihull comes from one of three forms ([`DemihullForm`]):
//!
//! - **offsets** ([`Offsets`]): stations at `x_m` with half-breadth points `(y, z)` from the
//!   keel to the deck, as in a table of offsets;
//! - **Wigley** ([`Wigley`]): `y = (B/2)[(1 − ζ²)(1 − ξ²)(1 + 0.2ξ²) + α ζ²(1 − ζ⁸)(1 − ξ²)⁴]`,
//!   `ξ = 2x/L`, `ζ = z/T` (Journée 1992, hulls I-IV: α = 1 for I, II and 0 for III, IV);
//! - **round-bilge transom** ([`RoundBilge`]): a slender parametric demihull with a pointed bow,
//!   an immersed transom and super-elliptic sections, for the wave-piercing catamaran of
//!   Zhu & Ma (2020).
//!
//! ## Hull frame
//!
//! In a hull file and in this module, `x` is measured **forward from the aft end of the
//! waterline** (the transom, or the aft perpendicular of a pointed stern), `y` from the
//! demihull centreplane to port, and `z` **up from the calm waterline** (so the keel has
//! `z < 0`). Offsets files give `z` above the baseline and the draught; they are converted on
//! loading. The waterline length `L` runs from `x = 0` to the foremost station. The
//! hydrodynamics later shift `x` to the origin at the LCG (see `hydro/`).
//!
//! [`Hull::stations`] cuts the hull into sections below the waterline (the input of the strip
//! solver); [`Hull::hydrostatics`] integrates the same sections.
//!
//! ## References
//!
//! 1. J.M.J. Journée, *Experiments and calculations on four Wigley hull forms in head waves*,
//!    TU Delft Ship Hydromechanics Laboratory, report 0909 (1992).
//! 2. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *Journal of Hydrodynamics* 32 (2020).

mod forms;
mod hydrostatics;

pub use forms::{HullFile, Offsets, OffsetsStation, RoundBilge, Wigley};
pub use hydrostatics::Hydrostatics;

use crate::error::InvalidInput;
use serde::{Deserialize, Serialize};

/// The shape of one demihull (hull files: `"demihull": {"type": "wigley", ...}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum DemihullForm {
    /// Table of offsets.
    Offsets(Offsets),
    /// Wigley parabolic hull (Journée 1992).
    Wigley(Wigley),
    /// Parametric slender round-bilge demihull with a transom.
    RoundBilge(RoundBilge),
}

impl DemihullForm {
    /// Check every dimension; errors name the field inside the form.
    pub fn validate(&self) -> Result<(), InvalidInput> {
        match self {
            DemihullForm::Offsets(o) => o.validate(),
            DemihullForm::Wigley(w) => w.validate(),
            DemihullForm::RoundBilge(r) => r.validate(),
        }
    }

    /// Waterline length L \[m\] (stations run from x = 0 to x = L).
    pub fn length_m(&self) -> f64 {
        match self {
            DemihullForm::Offsets(o) => o.length_m(),
            DemihullForm::Wigley(w) => w.length_m,
            DemihullForm::RoundBilge(r) => r.length_m,
        }
    }

    /// Design draught T \[m\] (largest keel depth below the waterline).
    pub fn draught_m(&self) -> f64 {
        match self {
            DemihullForm::Offsets(o) => o.draught_m,
            DemihullForm::Wigley(w) => w.draught_m,
            DemihullForm::RoundBilge(r) => r.draught_m,
        }
    }

    /// Half section below the waterline at `x_m` (hull frame) with `segments` straight pieces:
    /// points `[y, z]`, `y ≥ 0` from the demihull centreplane, `z ≤ 0`, from the keel
    /// (`y = 0`) to the waterline (`z = 0`). Empty where the hull has no immersed section.
    pub fn half_section(&self, x_m: f64, segments: usize) -> Vec<[f64; 2]> {
        let segments = segments.max(2);
        match self {
            DemihullForm::Offsets(o) => o.half_section(x_m, segments),
            DemihullForm::Wigley(w) => w.half_section(x_m, segments),
            DemihullForm::RoundBilge(r) => r.half_section(x_m, segments),
        }
    }
}

/// A demihull (or monohull) and the distance between the demihull centreplanes.
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    /// Name of the hull (from the hull file).
    pub name: String,
    /// Shape of one demihull.
    pub demihull: DemihullForm,
    /// Distance between the two demihull centreplanes \[m\]; 0 for a monohull.
    pub spacing_m: f64,
}

/// One section of the hull below the waterline at `x_m` (hull frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Longitudinal position, forward of the aft end of the waterline \[m\].
    pub x_m: f64,
    /// Half section of one demihull: `[y, z]` from the keel (`y = 0`) to the waterline
    /// (`z = 0`), `y` from the demihull centreplane. Empty for no immersed section.
    pub half: Vec<[f64; 2]>,
}

impl Station {
    /// True when the section has (practically) no immersed area.
    pub fn is_empty(&self) -> bool {
        self.half.len() < 2 || self.half_area_m2() <= 1e-12 || self.half_beam_m() <= 1e-9
    }

    /// Immersed area of the half section \[m²\] (∫ y dz).
    pub fn half_area_m2(&self) -> f64 {
        self.half
            .windows(2)
            .map(|p| 0.5 * (p[0][0] + p[1][0]) * (p[1][1] - p[0][1]))
            .sum::<f64>()
    }

    /// ∫ y z dz over the half section \[m³\] (first moment about the waterline, negative).
    pub fn half_moment_z_m3(&self) -> f64 {
        self.half
            .windows(2)
            .map(|p| {
                // exact for linear y(z) on each piece: ∫ y z dz
                let (y0, z0, y1, z1) = (p[0][0], p[0][1], p[1][0], p[1][1]);
                let dz = z1 - z0;
                dz * (y0 * (2.0 * z0 + z1) + y1 * (z0 + 2.0 * z1)) / 6.0
            })
            .sum::<f64>()
    }

    /// Half breadth at the waterline \[m\].
    pub fn half_beam_m(&self) -> f64 {
        self.half.last().map(|p| p[0]).unwrap_or(0.0)
    }

    /// Contour of the demihull whose centreplane is at `y_centre_m`, in section coordinates
    /// `[y, z]`: from the port waterline (`y_centre + b/2, 0`) down around the keel to the
    /// starboard waterline (`y_centre − b/2, 0`). `2·(half.len() − 1)` straight panels.
    pub fn contour(&self, y_centre_m: f64) -> Vec<[f64; 2]> {
        let mut pts = Vec::with_capacity(2 * self.half.len());
        for p in self.half.iter().rev() {
            pts.push([y_centre_m + p[0], p[1]]);
        }
        for p in self.half.iter().skip(1) {
            pts.push([y_centre_m - p[0], p[1]]);
        }
        pts
    }
}

impl Hull {
    /// A hull from a validated demihull form and a centre spacing (0 = monohull), within the
    /// plausible proportions of [`crate::limits`] (every hull a user gives goes through here).
    pub fn new(
        name: impl Into<String>,
        demihull: DemihullForm,
        spacing_m: f64,
    ) -> Result<Self, InvalidInput> {
        let hull = Self::with_any_proportions(name, demihull, spacing_m)?;
        hull.check_proportions().map_err(|e| e.within("demihull"))?;
        let max_spacing = crate::limits::MAX_SPACING_OVER_LENGTH * hull.length_m();
        if spacing_m > max_spacing {
            return Err(InvalidInput::new(
                "spacing_m",
                spacing_m,
                format!(
                    "at most {} L = {max_spacing:.4} m (catamaran demihull spacing; 0 = monohull)",
                    crate::limits::MAX_SPACING_OVER_LENGTH
                ),
            ));
        }
        Ok(hull)
    }

    /// As [`Self::new`] without the plausibility ranges (length, beam and draught over
    /// length, spacing over length): for verification on limit geometries that no vessel has
    /// (a long prismatic body, demihulls tens of lengths apart). The form must still be valid
    /// and the demihulls must not overlap.
    pub fn with_any_proportions(
        name: impl Into<String>,
        demihull: DemihullForm,
        spacing_m: f64,
    ) -> Result<Self, InvalidInput> {
        demihull.validate().map_err(|e| e.within("demihull"))?;
        if !(spacing_m.is_finite() && spacing_m >= 0.0) {
            return Err(InvalidInput::new(
                "spacing_m",
                spacing_m,
                "a finite number >= 0 (0 = monohull)",
            ));
        }
        let hull = Hull {
            name: name.into(),
            demihull,
            spacing_m,
        };
        if spacing_m > 0.0 {
            let max_half = hull.max_half_beam_m();
            if spacing_m < 2.0 * max_half {
                return Err(InvalidInput::new(
                    "spacing_m",
                    spacing_m,
                    format!(
                        "at least the demihull waterline beam {:.4} m (demihulls must not overlap)",
                        2.0 * max_half
                    ),
                ));
            }
        }
        Ok(hull)
    }

    /// The slender-hull proportions of [`crate::limits`]: waterline length, beam over length,
    /// draught over length (field paths relative to the demihull form).
    fn check_proportions(&self) -> Result<(), InvalidInput> {
        use crate::limits::{BEAM_OVER_LENGTH, DRAUGHT_OVER_LENGTH, HULL_LENGTH_M};
        let l = self.length_m();
        let (length_field, beam_field, draught_field) = match &self.demihull {
            DemihullForm::Offsets(_) => ("stations", "stations", "draught_m"),
            _ => ("length_m", "beam_m", "draught_m"),
        };
        HULL_LENGTH_M.check(length_field, l)?;
        let b = self.max_waterline_beam_m();
        if b.is_nan() || b <= 0.0 {
            return Err(InvalidInput::new(
                beam_field,
                "no immersed section",
                "a hull with a waterline beam > 0 (check the offsets against draught_m)",
            ));
        }
        BEAM_OVER_LENGTH
            .check_relative(beam_field, b, l, "L")
            .map_err(|mut e| {
                if beam_field == "stations" {
                    e.value = format!("waterline beam {b:.4} m");
                }
                e
            })?;
        DRAUGHT_OVER_LENGTH.check_relative(draught_field, self.draught_m(), l, "L")?;
        Ok(())
    }

    /// Number of demihulls: 2 for a catamaran, 1 for a monohull.
    pub fn hull_count(&self) -> usize {
        if self.spacing_m > 0.0 {
            2
        } else {
            1
        }
    }

    /// Centreplane offsets of the demihulls \[m\]: `[+s/2, −s/2]` or `[0]`.
    pub fn centres_m(&self) -> Vec<f64> {
        if self.spacing_m > 0.0 {
            vec![0.5 * self.spacing_m, -0.5 * self.spacing_m]
        } else {
            vec![0.0]
        }
    }

    /// Waterline length L \[m\].
    pub fn length_m(&self) -> f64 {
        self.demihull.length_m()
    }

    /// Design draught T \[m\].
    pub fn draught_m(&self) -> f64 {
        self.demihull.draught_m()
    }

    /// Largest demihull waterline beam B_wl \[m\] (sampled at 201 stations).
    pub fn max_waterline_beam_m(&self) -> f64 {
        2.0 * self.max_half_beam_m()
    }

    fn max_half_beam_m(&self) -> f64 {
        let l = self.length_m();
        (0..=200)
            .map(|i| {
                Station {
                    x_m: l * i as f64 / 200.0,
                    half: self.demihull.half_section(l * i as f64 / 200.0, 16),
                }
                .half_beam_m()
            })
            .fold(0.0, f64::max)
    }

    /// `n ≥ 2` equally spaced sections from the aft end (x = 0) to the bow (x = L), each with
    /// `segments_per_side` straight pieces from keel to waterline.
    pub fn stations(&self, n: usize, segments_per_side: usize) -> Vec<Station> {
        let n = n.max(2);
        let l = self.length_m();
        (0..n)
            .map(|i| {
                let x = l * i as f64 / (n - 1) as f64;
                Station {
                    x_m: x,
                    half: self.demihull.half_section(x, segments_per_side),
                }
            })
            .collect()
    }

    /// Section contours for the strip solver at `n` stations: for each station its `x_m`
    /// (hull frame) and one contour per demihull (centreplanes at `y = ±spacing/2`, or one at
    /// `y = 0`), each from its port waterline around the keel to its starboard waterline, with
    /// `2·segments_per_side` panels. Stations without an immersed section have no contours.
    pub fn station_contours(
        &self,
        n: usize,
        segments_per_side: usize,
    ) -> Vec<(f64, Vec<Vec<[f64; 2]>>)> {
        let centres = self.centres_m();
        self.stations(n, segments_per_side)
            .into_iter()
            .map(|s| {
                let c = if s.is_empty() {
                    Vec::new()
                } else {
                    centres.iter().map(|&y| s.contour(y)).collect()
                };
                (s.x_m, c)
            })
            .collect()
    }

    /// True when the aft-most section has an immersed area (a transom stern).
    pub fn has_transom(&self) -> bool {
        let s = Station {
            x_m: 0.0,
            half: self.demihull.half_section(0.0, 32),
        };
        let mid = Station {
            x_m: 0.5 * self.length_m(),
            half: self.demihull.half_section(0.5 * self.length_m(), 32),
        };
        s.half_area_m2() > 1e-6 * mid.half_area_m2().abs().max(1e-300)
    }

    /// Hydrostatics in water of density `rho_kg_m3` (see [`Hydrostatics`]), integrated over
    /// 401 stations with 64 pieces per half section.
    pub fn hydrostatics(&self, rho_kg_m3: f64, g_m_s2: f64) -> Hydrostatics {
        Hydrostatics::from_stations(
            &self.stations(401, 64),
            self.hull_count(),
            rho_kg_m3,
            g_m_s2,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn wigley3() -> Hull {
        Hull::new(
            "Wigley III",
            DemihullForm::Wigley(Wigley {
                length_m: 3.0,
                beam_m: 0.3,
                draught_m: 0.1875,
                alpha: 0.0,
            }),
            0.0,
        )
        .unwrap()
    }

    #[test]
    fn contour_runs_port_waterline_keel_starboard_waterline() {
        let h = wigley3();
        let st = &h.stations(5, 4)[2];
        let c = st.contour(1.0);
        assert_eq!(c.len(), 9);
        assert_relative_eq!(c[0][0], 1.15, epsilon = 1e-12);
        assert_relative_eq!(c[0][1], 0.0, epsilon = 1e-12);
        assert_relative_eq!(c[4][0], 1.0, epsilon = 1e-12);
        assert_relative_eq!(c[4][1], -0.1875, epsilon = 1e-12);
        assert_relative_eq!(c[8][0], 0.85, epsilon = 1e-12);
    }

    #[test]
    fn overlapping_demihulls_are_rejected() {
        let e = Hull::new("x", wigley3().demihull, 0.2).unwrap_err();
        assert_eq!(e.field, "spacing_m");
    }

    #[test]
    fn catamaran_stations_have_one_contour_per_demihull() {
        let h = Hull::new("cat", wigley3().demihull, 1.0).unwrap();
        let st = h.station_contours(11, 6);
        assert_eq!(st.len(), 11);
        assert!(st[0].1.is_empty() && st[10].1.is_empty());
        let c = &st[5].1;
        assert_eq!(c.len(), 2);
        assert_eq!(c[0].len(), 13);
        assert_relative_eq!(c[0][6][0], 0.5, epsilon = 1e-12);
        assert_relative_eq!(c[1][6][0], -0.5, epsilon = 1e-12);
    }

    #[test]
    fn wigley_has_no_transom() {
        assert!(!wigley3().has_transom());
    }
}
