//! The production [`SectionModel`]: the Frank close-fit solver of [`crate::strip`].
//!
//! Each station's contours are prepared once ([`strip::SectionSolver::new`]: panels, lid,
//! Rankine integrals) and solved at every frequency. A solve is **flagged** (not used; the
//! database builder interpolates it from neighbouring frequencies and warns) when the energy
//! check failed ([`strip::SolveFlag::EnergyMismatch`], an irregular frequency or a broken
//! radiation solution). When the energy check passed but the excitation check failed
//! ([`strip::SolveFlag::ExcitationMismatch`]: the near-field Haskind force strip theory uses
//! differs from the direct beam-sea scattering solve by more than the tolerance) the values
//! are used and the solve is marked `suspect` (the database warns): the panels are coarse for
//! such short waves. On Wigley III with 16 panels per side this happens from ω ≈ 10 rad/s
//! (up to 2.5 % at 14 rad/s). The far-field Haskind check
//! ([`strip::SolveFlag::HaskindMismatch`]) tests the far-field amplitude, which the database
//! does not use (it fails from 6 rad/s there, first-order convergence); it is reported by the
//! `section` command, not by the database.
//!
//! The sectional diffraction force of `strip` is `ρgk∫ψ3(...)dl = ρω0²∫ψ3(...)dl` (ψ3 per
//! unit velocity at the solve frequency ω). STF 1970 write `h3 = ω0∫(iN3 − N2 sin β)ψ3 dl`
//! with ψ3 per unit *displacement* (`∂ψ3/∂n = iωN3`), i.e. `ρω0ω∫ψ3(...)dl` per unit
//! velocity; the two agree at zero speed (ω = ω0) and differ by ω/ω0 at speed. This adapter
//! returns STF's form (multiplies by ω/ω0): with it the strip-theory motions reach the
//! long-wave limits (heave RAO → 1, pitch RAO → 1) at speed, with `ρω0²` they do not
//! (see `tests/hydro_stf.rs`).

use super::section::{SectionModel, SectionResult, SectionWave};
use crate::strip::{self, Contour, SectionOptions};

/// Frank close-fit sections with an Ohmatsu lid (options of [`SectionOptions`];
/// `interaction` is set per call from the scenario).
#[derive(Debug, Clone, Copy, Default)]
pub struct FrankSections {
    /// Solver options (lid, check tolerance, lid panels).
    pub options: SectionOptions,
}

impl SectionModel for FrankSections {
    type Prepared = strip::SectionSolver;

    fn prepare(
        &self,
        contours: &[Vec<[f64; 2]>],
        interaction: bool,
    ) -> Result<Self::Prepared, String> {
        let cs = contours
            .iter()
            .map(|c| Contour::new(c.clone()))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?;
        let opts = SectionOptions {
            interaction,
            ..self.options
        };
        strip::SectionSolver::new(&cs, &opts).map_err(|e| e.to_string())
    }

    fn solve(
        &self,
        prepared: &Self::Prepared,
        omega_rad_s: f64,
        wave: Option<&SectionWave>,
        rho_kg_m3: f64,
        g_m_s2: f64,
    ) -> Result<SectionResult, String> {
        let s = prepared
            .solve(omega_rad_s, rho_kg_m3, g_m_s2)
            .map_err(|e| e.to_string())?;
        let f_diffraction = match wave {
            Some(w) => {
                s.excitation(w.omega0_rad_s, w.heading_rad).diffraction
                    * (omega_rad_s / w.omega0_rad_s)
            }
            None => num_complex::Complex64::new(0.0, 0.0),
        };
        Ok(SectionResult {
            a33: s.a33,
            b33: s.b33,
            f_diffraction,
            flagged: s
                .flags
                .iter()
                .any(|f| matches!(f, strip::SolveFlag::EnergyMismatch { .. })),
            suspect: s
                .flags
                .iter()
                .any(|f| matches!(f, strip::SolveFlag::ExcitationMismatch { .. })),
        })
    }

    fn a33_infinite(&self, prepared: &Self::Prepared, rho_kg_m3: f64) -> Option<f64> {
        prepared.a33_infinite(rho_kg_m3).ok()
    }
}
