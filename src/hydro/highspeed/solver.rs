//! The public 2.5-D solver: settings, station preparation, radiation and excitation at any
//! list of frequencies, restoring, and the [`HydroDatabase`] of one speed.

use super::crossplane::{FsGrid, StationSystem, Symmetry};
use super::error::HighSpeedError;
use super::forces::{diffraction_force, froude_krylov_force, radiation_coefficients, restoring};
use super::march::{march, DampingZone, Forcing, MarchGeometry, Remap};
use crate::hull::{Hull, Station};
use crate::hydro::section::froude_krylov_section;
use crate::hydro::stf::Coefficients;
use crate::hydro::{HydroDatabase, CONVENTIONS, DATABASE_FORMAT_VERSION};
use num_complex::Complex64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// What the 2.5-D solver needs to know about the vessel and the condition.
#[derive(Debug, Clone, Copy)]
pub struct HighSpeedInput<'a> {
    /// Hull geometry (hull frame: x forward from the aft end of the waterline, z up).
    pub hull: &'a Hull,
    /// Origin of the coefficients: LCG, forward of the aft end of the waterline \[m\].
    pub lcg_m: f64,
    /// Forward speed U \[m/s\] (> 0).
    pub speed_mps: f64,
    /// Wave heading β \[rad\]; only head seas (π) are supported.
    pub heading_rad: f64,
    /// Water density \[kg/m³\].
    pub rho_kg_m3: f64,
    /// Gravity \[m/s²\].
    pub g_m_s2: f64,
}

/// Resolution of the 2.5-D solver. The defaults are the converged resolution of the
/// module's convergence study (module docs): coefficients change by less than 1 % when any
/// one of them is refined.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HighSpeedSettings {
    /// March steps from the bow (x = L) to the transom (x = 0); the stations are the
    /// `steps + 1` step ends. `None` (default): `L/(U Δτ)` with
    /// `Δτ = min(step_sqrt_l_over_g · √(L/g), 0.6 × the leapfrog limit)`, at least 40.
    pub steps: Option<usize>,
    /// Automatic step Δτ in units of √(L/g) (default 0.014).
    pub step_sqrt_l_over_g: f64,
    /// Body panels per side of a demihull section, keel to waterline (default 24).
    pub body_panels_per_side: usize,
    /// Free-surface panel size over the band the waterline occupies, as a fraction of the
    /// largest demihull waterline beam B (default 1/30).
    pub fs_panel_over_beam: f64,
    /// Growth ratio of the free-surface panels away from the hull (default 1.08).
    pub fs_growth: f64,
    /// Free-surface panels per 2-D wavelength of the longest waves that reach a distance d
    /// from the hull during the passage L/U (default 8): away from the hull the panel size
    /// is capped at `max(h₀, λ(ω_d)/n)`, `ω_d = g·extent·L/(2Ud)`.
    pub fs_panels_per_wavelength: f64,
    /// Lowest τ = Uω/g the free-surface extent is designed for (default 0.25, the validity
    /// limit of the method): the free surface reaches the damping zone of ω = gτ_min/U
    /// plus two zone widths.
    pub tau_min: f64,
    /// Free extent before the damping zone, in units of `2B + c_g L/U` (the distance a wave
    /// group at the column's frequency travels during the passage, plus two beams) (default
    /// 1.0).
    pub extent: f64,
    /// Damping zone width in 2-D wavelengths 2πg/ω² (default 1.0).
    pub damping_width: f64,
    /// Damping strength ν₀/ω at the end of the zone (default 1.0).
    pub damping_strength: f64,
    /// Half domain with the centreplane image (default) or the full cross-plane.
    pub symmetry: Symmetry,
}

impl Default for HighSpeedSettings {
    fn default() -> Self {
        HighSpeedSettings {
            steps: None,
            step_sqrt_l_over_g: 0.014,
            body_panels_per_side: 24,
            fs_panel_over_beam: 1.0 / 30.0,
            fs_growth: 1.08,
            fs_panels_per_wavelength: 8.0,
            tau_min: 0.25,
            extent: 1.0,
            damping_width: 1.0,
            damping_strength: 1.0,
            symmetry: Symmetry::CentreplaneImage,
        }
    }
}

/// Lowest frequency of the at-speed radiation grid, as a fraction of the lowest encounter
/// frequency ([`HighSpeedSolver::database_for_fit`]).
pub const AT_SPEED_LOW: f64 = 0.1;

/// Highest frequency of the at-speed radiation grid, as a multiple of the highest encounter
/// frequency.
pub const AT_SPEED_HIGH: f64 = 4.0;

/// Largest accepted step as a fraction of the leapfrog stability limit.
pub const STABILITY_MARGIN: f64 = 0.9;

/// Largest accepted bow section (at x = L) as a fraction of the largest section area: the
/// march starts from calm water, so the section must (nearly) vanish at the bow.
pub const MAX_BOW_AREA_RATIO: f64 = 0.05;

/// Bow section area (at x = L) over the largest section area of `hull`, on the fine cut the
/// solver checks ([`MAX_BOW_AREA_RATIO`]); 1 for a hull with no immersed section.
pub fn bow_area_ratio(hull: &Hull) -> f64 {
    let probe = hull.stations(201, 8);
    let max_area = probe.iter().map(station_area).fold(0.0, f64::max);
    if max_area <= 0.0 {
        return 1.0;
    }
    probe.last().map(station_area).unwrap_or(0.0) / max_area
}

fn check_range(field: &str, v: f64, lo: f64, hi: f64, open_lo: bool) -> Result<(), HighSpeedError> {
    let ok = v.is_finite() && if open_lo { v > lo } else { v >= lo } && v <= hi;
    if ok {
        Ok(())
    } else {
        let l = if open_lo { "(" } else { "[" };
        Err(HighSpeedError::invalid(
            field,
            v,
            format!("a number in {l}{lo}, {hi}]"),
        ))
    }
}

impl HighSpeedSettings {
    /// Check every field; errors name it (`settings.<field>`) and its range.
    pub fn validate(&self) -> Result<(), HighSpeedError> {
        if let Some(n) = self.steps {
            if !(4..=20_000).contains(&n) {
                return Err(HighSpeedError::invalid(
                    "settings.steps",
                    n,
                    "an integer in [4, 20000] (or absent: automatic)",
                ));
            }
        }
        check_range(
            "settings.step_sqrt_l_over_g",
            self.step_sqrt_l_over_g,
            0.0,
            0.5,
            true,
        )?;
        if !(2..=256).contains(&self.body_panels_per_side) {
            return Err(HighSpeedError::invalid(
                "settings.body_panels_per_side",
                self.body_panels_per_side,
                "an integer in [2, 256]",
            ));
        }
        check_range(
            "settings.fs_panel_over_beam",
            self.fs_panel_over_beam,
            0.0,
            1.0,
            true,
        )?;
        check_range("settings.fs_growth", self.fs_growth, 1.0, 1.5, false)?;
        check_range(
            "settings.fs_panels_per_wavelength",
            self.fs_panels_per_wavelength,
            1.0,
            1000.0,
            false,
        )?;
        check_range("settings.tau_min", self.tau_min, 0.0, 10.0, true)?;
        check_range("settings.extent", self.extent, 0.0, 100.0, true)?;
        check_range(
            "settings.damping_width",
            self.damping_width,
            0.0,
            100.0,
            true,
        )?;
        check_range(
            "settings.damping_strength",
            self.damping_strength,
            0.0,
            100.0,
            true,
        )?;
        Ok(())
    }
}

/// Restoring coefficients about the origin (LCG), from the waterline breadths of the march
/// stations with the same quadrature as the forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Restoring {
    /// C33 \[N/m\].
    pub c33: f64,
    /// C35 \[N\].
    pub c35: f64,
    /// C53 = C35 \[N\].
    pub c53: f64,
    /// C55 \[N·m/rad\].
    pub c55: f64,
}

/// Wave excitation at one wave frequency, per unit wave amplitude, `e^{+iω_e t}`, crest at the
/// origin at t = 0, pitch bow-down positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveExcitation {
    /// Wave frequency ω \[rad/s\].
    pub omega_rad_s: f64,
    /// Encounter frequency ω_e \[rad/s\].
    pub omega_e_rad_s: f64,
    /// Total heave force F3 \[N/m\].
    pub f3: Complex64,
    /// Total pitch moment F5 \[N·m/m\].
    pub f5: Complex64,
    /// Froude-Krylov part of F3.
    pub f3_froude_krylov: Complex64,
    /// Froude-Krylov part of F5.
    pub f5_froude_krylov: Complex64,
}

/// Sectional radiation result of one station: the body integrals of the two unit marches,
/// `i_a = ∮ a N_z dl` (∂a/∂N = N_z) and `i_b = ∮ b N_z dl` (∂b/∂N = x N_z), whole vessel.
/// The 2.5-D sectional heave added mass and damping are `a33 = ρ Re i_a`,
/// `b33 = −ρω Im i_a` (the 2-D strip values in the high-frequency limit).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionalRadiation {
    /// Station, hull frame \[m\].
    pub x_m: f64,
    /// `∮ a N_z dl`, a per unit normal velocity \[m²\].
    pub i_a: Complex64,
    /// `∮ b N_z dl`, b per unit normal velocity and unit x \[m²\].
    pub i_b: Complex64,
    /// 2.5-D sectional heave added mass ρ Re i_a \[kg/m\].
    pub a33: f64,
    /// 2.5-D sectional heave damping −ρω Im i_a \[kg/(m·s)\].
    pub b33: f64,
}

/// The prepared 2.5-D solver of one hull at one speed: every station's cross-plane system
/// factorised once; radiation and excitation at any frequencies march through them.
pub struct HighSpeedSolver {
    geom: MarchGeometry,
    /// Station x, hull frame, march order.
    x_hull: Vec<f64>,
    /// Whole-vessel contours per station, march order (Froude-Krylov).
    contours: Vec<Vec<Vec<[f64; 2]>>>,
    /// Whole-vessel waterline breadth per station, march order.
    breadth: Vec<f64>,
    u: f64,
    rho: f64,
    g: f64,
    lcg: f64,
    length: f64,
    steps: usize,
    stability_ratio: f64,
    settings: HighSpeedSettings,
}

/// Complex columns marched together (fixed, so results never depend on the batching).
const BLOCK: usize = super::march::COLUMNS;

fn station_area(s: &Station) -> f64 {
    if s.is_empty() {
        0.0
    } else {
        s.half_area_m2()
    }
}

impl HighSpeedSolver {
    /// Prepare the solver: cut the hull into the march stations, build the free-surface
    /// grid and factorise every station's cross-plane system (in parallel over stations).
    pub fn new(
        input: &HighSpeedInput<'_>,
        settings: &HighSpeedSettings,
    ) -> Result<Self, HighSpeedError> {
        Self::prepare(input, settings, true)
    }

    /// [`HighSpeedSolver::new`], with the step-size guard switchable (off only in the test
    /// of the growth monitor).
    fn prepare(
        input: &HighSpeedInput<'_>,
        settings: &HighSpeedSettings,
        guard: bool,
    ) -> Result<Self, HighSpeedError> {
        settings.validate()?;
        let hull = input.hull;
        let (u, rho, g) = (input.speed_mps, input.rho_kg_m3, input.g_m_s2);
        check_range("speed_mps", u, 0.0, 200.0, true)?;
        check_range("rho_kg_m3", rho, 0.0, 1e5, true)?;
        check_range("g_m_s2", g, 0.0, 100.0, true)?;
        let beta = input.heading_rad;
        let d = (beta - PI).rem_euclid(2.0 * PI);
        if !beta.is_finite() || d.min(2.0 * PI - d) > 1e-9 {
            return Err(HighSpeedError::UnsupportedHeading { heading_rad: beta });
        }
        let length = hull.length_m();
        check_range("lcg_m", input.lcg_m, 0.0, length, false)?;
        // bow check on a fine cut
        let probe = hull.stations(201, 8);
        let max_area = probe.iter().map(station_area).fold(0.0, f64::max);
        if max_area <= 0.0 {
            return Err(HighSpeedError::MarchCannotStart {
                reason: "no station has an immersed section".into(),
            });
        }
        let bow = probe.last().map(station_area).unwrap_or(0.0);
        if bow > MAX_BOW_AREA_RATIO * max_area {
            return Err(HighSpeedError::MarchCannotStart {
                reason: format!(
                    "the section at the bow (x = {length:.4} m) has {:.1} % of the largest \
                     section area; the march starts from calm water ahead of the bow and \
                     accepts at most {:.0} % (a fine or raked bow: give the stem profile so \
                     the sections vanish at the forward end)",
                    100.0 * bow / max_area,
                    100.0 * MAX_BOW_AREA_RATIO
                ),
            });
        }
        let half_beam = probe.iter().map(|s| s.half_beam_m()).fold(0.0, f64::max);
        let beam = 2.0 * half_beam;
        let image = settings.symmetry == Symmetry::CentreplaneImage;
        let centre = if hull.spacing_m > 0.0 {
            0.5 * hull.spacing_m
        } else {
            0.0
        };
        let h0 = settings.fs_panel_over_beam * beam;
        let t_march = length / u;
        let y_ref = centre + half_beam;
        let zone = DampingZone {
            centre,
            half_beam,
            t_march,
            beam,
            extent: settings.extent,
            width: settings.damping_width,
            strength: settings.damping_strength,
            g,
        };
        let omega_min = g * settings.tau_min / u;
        let (s0, w0, _) = zone.zone(omega_min);
        let y_max = y_ref + (s0 + 2.0 * w0).max(4.0 * beam);
        // λ(ω_d)/n with ω_d = g T_e/(2d), T_e = extent·L/U: α d², α = 8π/(n g T_e²)
        let t_e = settings.extent * t_march;
        let alpha = 8.0 * PI / (settings.fs_panels_per_wavelength * g * t_e * t_e);
        let grid = FsGrid::new(
            centre,
            half_beam,
            h0,
            settings.fs_growth,
            alpha,
            y_max,
            !image,
        );
        let contours_of = |s: &Station| -> Vec<Vec<[f64; 2]>> {
            if s.is_empty() {
                return Vec::new();
            }
            match (image, hull.spacing_m > 0.0) {
                (true, true) => vec![s.contour(centre)],
                (true, false) => vec![s.half.iter().rev().copied().collect()],
                (false, _) => hull.centres_m().iter().map(|&c| s.contour(c)).collect(),
            }
        };
        type Systems = Vec<Arc<StationSystem>>;
        let build = |steps: usize| -> Result<(Vec<Station>, Systems), HighSpeedError> {
            let mut st = hull.stations(steps + 1, settings.body_panels_per_side);
            st.reverse(); // march order: bow first
            let contours: Vec<Vec<Vec<[f64; 2]>>> = st.iter().map(contours_of).collect();
            // consecutive identical sections (a prismatic part) share one system
            let heads: Vec<usize> = (0..st.len())
                .filter(|&i| i == 0 || contours[i] != contours[i - 1])
                .collect();
            let built = heads
                .par_iter()
                .map(|&i| {
                    StationSystem::new(&contours[i], &grid, settings.symmetry)
                        .map(Arc::new)
                        .ok_or(HighSpeedError::Singular { x_m: st[i].x_m })
                })
                .collect::<Result<Vec<_>, _>>()?;
            let mut sys: Systems = Vec::with_capacity(st.len());
            let mut h = 0;
            for i in 0..st.len() {
                if h + 1 < heads.len() && heads[h + 1] == i {
                    h += 1;
                }
                sys.push(Arc::clone(&built[h]));
            }
            Ok((st, sys))
        };
        let worst = |sys: &[Arc<StationSystem>], st: &[Station]| -> (f64, f64) {
            sys.iter()
                .zip(st)
                .map(|(s, x)| (s.kappa_max, x.x_m))
                .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
        };
        let limit = |kappa: f64| 2.0 / (g * kappa).sqrt();
        let steps_for = |dt: f64| (length / (u * dt)).ceil() as usize;
        let (steps, stations, systems) = match settings.steps {
            Some(n) => {
                let (st, sys) = build(n)?;
                (n, st, sys)
            }
            None => {
                // estimate κ_max on a few stations, then choose the step
                let sample = hull.stations(9, settings.body_panels_per_side);
                let kappa = sample
                    .iter()
                    .filter_map(|s| StationSystem::new(&contours_of(s), &grid, settings.symmetry))
                    .map(|s| s.kappa_max)
                    .fold(0.0, f64::max);
                let dt =
                    (settings.step_sqrt_l_over_g * (length / g).sqrt()).min(0.6 * limit(kappa));
                let mut n = steps_for(dt).max(40);
                loop {
                    let (st, sys) = build(n)?;
                    let (k, _) = worst(&sys, &st);
                    let dt = length / (u * n as f64);
                    if dt <= STABILITY_MARGIN * limit(k) || n > 20_000 {
                        break (n, st, sys);
                    }
                    n = (n as f64 * 1.25).ceil() as usize;
                }
            }
        };
        let dt = length / (u * steps as f64);
        let (kappa, x_worst) = worst(&systems, &stations);
        let ratio = dt / limit(kappa);
        if guard && ratio > STABILITY_MARGIN {
            let min_steps = steps_for(STABILITY_MARGIN * limit(kappa)) + 1;
            return Err(HighSpeedError::UnstableStep {
                steps,
                dt_s: dt,
                limit_s: limit(kappa),
                ratio,
                max_ratio: STABILITY_MARGIN,
                x_m: x_worst,
                kappa_max: kappa,
                min_steps,
            });
        }
        let mut remaps = Vec::with_capacity(systems.len());
        for k in 0..systems.len() {
            remaps.push(if k == 0 {
                Remap::new(
                    &systems[0].layout,
                    &systems[0].anchor_of,
                    &systems[0].layout,
                )
            } else {
                Remap::new(
                    &systems[k - 1].layout,
                    &systems[k - 1].anchor_of,
                    &systems[k].layout,
                )
            });
        }
        let centres = hull.centres_m();
        let contours: Vec<Vec<Vec<[f64; 2]>>> = stations
            .iter()
            .map(|s| {
                if s.is_empty() {
                    Vec::new()
                } else {
                    centres.iter().map(|&c| s.contour(c)).collect()
                }
            })
            .collect();
        let breadth: Vec<f64> = stations
            .iter()
            .map(|s| {
                if s.is_empty() {
                    0.0
                } else {
                    2.0 * s.half_beam_m() * centres.len() as f64
                }
            })
            .collect();
        let x_hull: Vec<f64> = stations.iter().map(|s| s.x_m).collect();
        let x_rel: Vec<f64> = x_hull.iter().map(|x| x - input.lcg_m).collect();
        Ok(HighSpeedSolver {
            geom: MarchGeometry {
                stations: systems,
                x_rel,
                remaps,
                dt,
                g,
                damping: zone,
            },
            x_hull,
            contours,
            breadth,
            u,
            rho,
            g,
            lcg: input.lcg_m,
            length,
            steps,
            stability_ratio: ratio,
            settings: *settings,
        })
    }

    /// Number of march steps (stations − 1).
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Step Δτ = Δx/U \[s\].
    pub fn step_s(&self) -> f64 {
        self.geom.dt
    }

    /// Δτ over the leapfrog stability limit at the worst station (≤ [`STABILITY_MARGIN`]).
    pub fn stability_ratio(&self) -> f64 {
        self.stability_ratio
    }

    /// Largest number of free-surface panels of a station.
    pub fn free_surface_panels(&self) -> usize {
        self.geom.stations.iter().map(|s| s.nf).max().unwrap_or(0)
    }

    /// The settings used.
    pub fn settings(&self) -> &HighSpeedSettings {
        &self.settings
    }

    /// Station positions from the origin, transom first (quadrature order).
    fn x_quad(&self) -> Vec<f64> {
        self.geom.x_rel.iter().rev().copied().collect()
    }

    fn check_freqs(field: &str, w: &[f64]) -> Result<(), HighSpeedError> {
        for (i, &v) in w.iter().enumerate() {
            if !(v.is_finite() && v > 0.0) {
                return Err(HighSpeedError::invalid(
                    format!("{field}[{i}]"),
                    v,
                    "a finite frequency > 0 rad/s",
                ));
            }
        }
        Ok(())
    }

    /// March all `forcings` (parallel over fixed blocks); body integrals per column and
    /// station, transom first.
    fn run(&self, forcings: &[Forcing]) -> Result<Vec<Vec<Complex64>>, HighSpeedError> {
        let blocks: Vec<&[Forcing]> = forcings.chunks(BLOCK).collect();
        let res: Vec<Result<Vec<Vec<Complex64>>, HighSpeedError>> = blocks
            .par_iter()
            .map(|b| {
                march(&self.geom, b).map_err(|d| {
                    // name the worst column of the block: the first one whose march diverges
                    let (what, om) = match b[0] {
                        Forcing::Radiation { omega_e, .. } => ("radiation", omega_e),
                        Forcing::Diffraction { omega0, .. } => ("diffraction", omega0),
                    };
                    HighSpeedError::Diverged {
                        x_m: self.x_hull[d.station],
                        what,
                        omega_rad_s: om,
                        max_zeta: d.max_zeta,
                        bound: d.bound,
                    }
                })
            })
            .collect();
        let mut out = Vec::with_capacity(forcings.len());
        for r in res {
            for mut col in r? {
                col.reverse();
                out.push(col);
            }
        }
        Ok(out)
    }

    /// Sectional body integrals of the two radiation marches at encounter frequency
    /// `omega_e_rad_s`, transom first.
    pub fn sectional_radiation(
        &self,
        omega_e_rad_s: f64,
    ) -> Result<Vec<SectionalRadiation>, HighSpeedError> {
        Self::check_freqs("omega_e_rad_s", &[omega_e_rad_s])?;
        let cols = self.run(&[
            Forcing::Radiation {
                omega_e: omega_e_rad_s,
                times_x: false,
            },
            Forcing::Radiation {
                omega_e: omega_e_rad_s,
                times_x: true,
            },
        ])?;
        let xs: Vec<f64> = self.x_hull.iter().rev().copied().collect();
        Ok((0..xs.len())
            .map(|i| SectionalRadiation {
                x_m: xs[i],
                i_a: cols[0][i],
                i_b: cols[1][i],
                a33: self.rho * cols[0][i].re,
                b33: -self.rho * omega_e_rad_s * cols[0][i].im,
            })
            .collect())
    }

    /// Heave-pitch added mass and damping at speed at every encounter frequency (> 0),
    /// about the origin, pitch bow-down positive (the conventions of [`HydroDatabase`]).
    pub fn radiation(&self, omega_e_rad_s: &[f64]) -> Result<Vec<Coefficients>, HighSpeedError> {
        Self::check_freqs("omega_e_rad_s", omega_e_rad_s)?;
        let forcings: Vec<Forcing> = omega_e_rad_s
            .iter()
            .flat_map(|&w| {
                [false, true].map(|times_x| Forcing::Radiation {
                    omega_e: w,
                    times_x,
                })
            })
            .collect();
        let cols = self.run(&forcings)?;
        let x = self.x_quad();
        Ok(omega_e_rad_s
            .iter()
            .enumerate()
            .map(|(j, &w)| {
                radiation_coefficients(&x, &cols[2 * j], &cols[2 * j + 1], self.u, w, self.rho)
            })
            .collect())
    }

    /// Encounter frequency of wave frequency ω in head seas, ω + ω²U/g.
    pub fn encounter(&self, omega_rad_s: f64) -> f64 {
        omega_rad_s + omega_rad_s * omega_rad_s * self.u / self.g
    }

    /// Froude-Krylov + diffraction excitation at every wave frequency (> 0), head seas.
    pub fn excitation(&self, omega_rad_s: &[f64]) -> Result<Vec<WaveExcitation>, HighSpeedError> {
        Self::check_freqs("omega_rad_s", omega_rad_s)?;
        let forcings: Vec<Forcing> = omega_rad_s
            .iter()
            .map(|&w| Forcing::Diffraction {
                omega_e: self.encounter(w),
                k: w * w / self.g,
                omega0: w,
            })
            .collect();
        let cols = self.run(&forcings)?;
        Ok(self.assemble_excitation(omega_rad_s, &cols))
    }

    fn assemble_excitation(
        &self,
        omega_rad_s: &[f64],
        cols: &[Vec<Complex64>],
    ) -> Vec<WaveExcitation> {
        let x = self.x_quad();
        let contours: Vec<&Vec<Vec<[f64; 2]>>> = self.contours.iter().rev().collect();
        omega_rad_s
            .iter()
            .enumerate()
            .map(|(j, &w)| {
                let k = w * w / self.g;
                let we = self.encounter(w);
                let fk: Vec<Complex64> = contours
                    .iter()
                    .map(|c| {
                        if c.is_empty() {
                            Complex64::default()
                        } else {
                            froude_krylov_section(c, k, PI, self.rho, self.g)
                        }
                    })
                    .collect();
                let (k3, k5) = froude_krylov_force(&x, &fk, k);
                let (d3, d5) = diffraction_force(&x, &cols[j], self.u, we, self.rho);
                WaveExcitation {
                    omega_rad_s: w,
                    omega_e_rad_s: we,
                    f3: k3 + d3,
                    f5: k5 + d5,
                    f3_froude_krylov: k3,
                    f5_froude_krylov: k5,
                }
            })
            .collect()
    }

    /// Restoring coefficients about the origin.
    pub fn restoring(&self) -> Restoring {
        let x = self.x_quad();
        let b: Vec<f64> = self.breadth.iter().rev().copied().collect();
        let (c33, c35, c55) = restoring(&x, &b, self.rho, self.g);
        Restoring {
            c33,
            c35,
            c53: c35,
            c55,
        }
    }

    /// The database of this hull and speed at the wave frequencies `omega_rad_s` (> 0, kept
    /// in the given order): radiation at the encounter frequencies, excitation, restoring;
    /// `radiation` (zero-speed strip integrals) is empty and `a_infinite` is `None` (2.5-D
    /// data exist only at this speed); warnings name the frequencies outside the method's
    /// validity (τ = Uω_e/g < 1/4) or below the free-surface design frequency.
    pub fn database(
        &self,
        vessel: &str,
        mass_kg: f64,
        i55_kg_m2: f64,
        omega_rad_s: &[f64],
    ) -> Result<HydroDatabase, HighSpeedError> {
        self.database_for_fit(vessel, mass_kg, i55_kg_m2, omega_rad_s, 0)
    }

    /// [`HighSpeedSolver::database`] with the at-speed radiation grid the fluid-memory plant
    /// fits (`radiation_at_speed`): every encounter frequency of the tables (their radiation
    /// marches are reused, so only the tails cost extra marches) plus `tail_frequencies`
    /// geometrically spaced points, half from [`AT_SPEED_LOW`] × min ω_e up to it, half from
    /// max ω_e up to [`AT_SPEED_HIGH`] × max ω_e. `tail_frequencies` = 0: no grid (the
    /// frequency domain only). The ω_e → ∞ limits are left to the fit
    /// (`a_infinite_at_speed`, `b_infinite_at_speed` = `None`): the march has no
    /// rigid-free-surface limit of its own.
    pub fn database_for_fit(
        &self,
        vessel: &str,
        mass_kg: f64,
        i55_kg_m2: f64,
        omega_rad_s: &[f64],
        tail_frequencies: usize,
    ) -> Result<HydroDatabase, HighSpeedError> {
        Self::check_freqs("omega_rad_s", omega_rad_s)?;
        check_range("mass_kg", mass_kg, 0.0, f64::MAX, true)?;
        check_range("i55_kg_m2", i55_kg_m2, 0.0, f64::MAX, true)?;
        let we: Vec<f64> = omega_rad_s.iter().map(|&w| self.encounter(w)).collect();
        let tails: Vec<f64> = if tail_frequencies == 0 || we.is_empty() {
            Vec::new()
        } else {
            let lo = we.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = we.iter().copied().fold(0.0, f64::max);
            let n_low = tail_frequencies / 2;
            let n_high = tail_frequencies - n_low;
            let mut t = crate::hydro::radiation_grid(AT_SPEED_LOW * lo, lo, n_low + 1);
            t.pop();
            t.extend(
                crate::hydro::radiation_grid(hi, AT_SPEED_HIGH * hi, n_high + 1)
                    .into_iter()
                    .skip(1),
            );
            t
        };
        let mut forcings: Vec<Forcing> = we
            .iter()
            .chain(tails.iter())
            .flat_map(|&w| {
                [false, true].map(|times_x| Forcing::Radiation {
                    omega_e: w,
                    times_x,
                })
            })
            .collect();
        forcings.extend(omega_rad_s.iter().map(|&w| Forcing::Diffraction {
            omega_e: self.encounter(w),
            k: w * w / self.g,
            omega0: w,
        }));
        let cols = self.run(&forcings)?;
        let n = omega_rad_s.len();
        let nr = n + tails.len();
        let x = self.x_quad();
        let exc = self.assemble_excitation(omega_rad_s, &cols[2 * nr..]);
        let r = self.restoring();
        let mut warnings = Vec::new();
        let tau_min_design = self.settings.tau_min;
        for (j, &w) in omega_rad_s.iter().enumerate() {
            let tau = self.u * we[j] / self.g;
            if tau < 0.25 {
                warnings.push(format!(
                    "omega = {w:.4} rad/s: tau = U omega_e/g = {tau:.3} < 1/4, outside the \
                     validity of the 2.5-D method (waves run ahead of the ship)"
                ));
            }
            let tau0 = self.u * w / self.g;
            if tau0 < tau_min_design {
                warnings.push(format!(
                    "omega = {w:.4} rad/s: the diffraction waves (tau0 = U omega/g = {tau0:.3}) \
                     are below the free-surface design value tau_min = {tau_min_design}; \
                     their damping zone is clipped to the discretised free surface"
                ));
            }
        }
        let mut db = HydroDatabase {
            format_version: DATABASE_FORMAT_VERSION,
            conventions: CONVENTIONS.to_string(),
            vessel: vessel.to_string(),
            rho_kg_m3: self.rho,
            g_m_s2: self.g,
            speed_mps: self.u,
            heading_rad: PI,
            length_m: self.length,
            mass_kg,
            i55_kg_m2,
            x_transom_m: -self.lcg,
            c33: r.c33,
            c35: r.c35,
            c53: r.c53,
            c55: r.c55,
            omega_rad_s: omega_rad_s.to_vec(),
            omega_e_rad_s: we.clone(),
            a33: Vec::with_capacity(n),
            a35: Vec::with_capacity(n),
            a53: Vec::with_capacity(n),
            a55: Vec::with_capacity(n),
            b33: Vec::with_capacity(n),
            b35: Vec::with_capacity(n),
            b53: Vec::with_capacity(n),
            b55: Vec::with_capacity(n),
            f3: exc.iter().map(|e| e.f3).collect(),
            f5: exc.iter().map(|e| e.f5).collect(),
            radiation: Vec::new(),
            a_infinite: None,
            a_infinite_transom: None,
            radiation_at_speed: Vec::new(),
            a_infinite_at_speed: None,
            b_infinite_at_speed: None,
            method: Some("2.5d".to_string()),
            method_reason: None,
            warnings,
            warning_summary: vec![],
        };
        let mut grid: Vec<crate::hydro::SpeedRadiation> =
            Vec::with_capacity(if tails.is_empty() { 0 } else { nr });
        for (j, &w) in we.iter().chain(tails.iter()).enumerate() {
            let c = radiation_coefficients(&x, &cols[2 * j], &cols[2 * j + 1], self.u, w, self.rho);
            if j < n {
                db.push_coefficients(&c);
            }
            if !tails.is_empty() {
                grid.push(crate::hydro::SpeedRadiation::new(w, &c));
            }
        }
        grid.sort_by(|a, b| a.omega_e_rad_s.total_cmp(&b.omega_e_rad_s));
        // equal encounter frequencies (repeated wave frequencies) once
        grid.dedup_by(|a, b| a.omega_e_rad_s <= b.omega_e_rad_s);
        if let Some(r) = grid.first() {
            let tau = self.u * r.omega_e_rad_s / self.g;
            if tau < 0.25 {
                let n_out = grid
                    .iter()
                    .filter(|r| self.u * r.omega_e_rad_s / self.g < 0.25)
                    .count();
                db.warnings.push(format!(
                    "at-speed radiation grid: {n_out} frequencies from omega_e = {:.4} rad/s \
                     (tau = {tau:.3}) lie below tau = 1/4, outside the validity of the 2.5-D \
                     method; they serve the low-frequency limit of the fluid-memory fit only",
                    r.omega_e_rad_s
                ));
            }
        }
        db.radiation_at_speed = grid;
        Ok(db)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hull::{DemihullForm, Wigley};

    fn wigley() -> Hull {
        Hull::new(
            "w",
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

    fn input(hull: &Hull) -> HighSpeedInput<'_> {
        HighSpeedInput {
            hull,
            lcg_m: 1.5,
            speed_mps: 2.17,
            heading_rad: PI,
            rho_kg_m3: 1000.0,
            g_m_s2: 9.81,
        }
    }

    /// The guard refuses a step above 0.9 of the leapfrog limit, naming the field, the
    /// ratio and the fewest steps that pass; with the guard off the same march blows up and
    /// the growth monitor stops it.
    #[test]
    fn unstable_step_is_refused_and_the_growth_monitor_catches_it() {
        let hull = wigley();
        let set = HighSpeedSettings {
            steps: Some(6),
            ..HighSpeedSettings::default()
        };
        let e = HighSpeedSolver::new(&input(&hull), &set).err().unwrap();
        match &e {
            HighSpeedError::UnstableStep {
                steps,
                ratio,
                min_steps,
                ..
            } => {
                assert_eq!(*steps, 6);
                assert!(*ratio > STABILITY_MARGIN);
                assert!(*min_steps > 6);
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("settings.steps"), "{e}");
        let s = HighSpeedSolver::prepare(&input(&hull), &set, false).unwrap();
        assert!(s.stability_ratio() > 1.0, "{}", s.stability_ratio());
        let err = s.radiation(&[6.0]).err().unwrap();
        assert!(matches!(err, HighSpeedError::Diverged { .. }), "{err:?}");
        assert!(err.to_string().contains("diverged"), "{err}");
    }
}
