//! Building a [`HydroDatabase`] from a [`HydroInput`] and a section solver.
//!
//! 1. Cut the hull into `stations` sections (transom to bow), origin shifted to the LCG.
//! 2. Solve every non-empty section at every encounter frequency `|ω_e|` (radiation and
//!    diffraction) and at every frequency of the zero-speed radiation grid, in parallel over
//!    (station, frequency) pairs with rayon. Results are collected in input order and summed
//!    sequentially, so the database is bit-identical for any thread count.
//! 3. **Flagged solves** (the section solver's energy check failed, e.g. an irregular
//!    frequency) are never used: the station's `a33`, `b33` and diffraction force are replaced
//!    by linear interpolation in frequency between the nearest unflagged frequencies of the
//!    same station and grid on both sides (at the ends of the grid: the nearest unflagged
//!    value if it lies within 20% in frequency), and the database gets a warning naming the
//!    frequency and the stations. Where neither is possible the flagged value is kept and a
//!    separate warning says so.
//! 4. Assemble STF coefficients with [`stf_table`] and the excitation with
//!    [`stf_excitation`]; restoring `C33 = ρg∫b dx`, `C35 = C53 = −ρg∫x b dx`,
//!    `C55 = ρg∫x² b dx` from the waterline breadths of the same stations with the same
//!    quadrature (consistent with the Froude-Krylov force in the long-wave limit; within
//!    ~0.1% of the finer [`Hydrostatics`](crate::hull::Hydrostatics) at 41 stations).
//!
//! **Following seas.** For ω_e < 0 the sections are solved at |ω_e|; the STF formulas hold
//! with the signed ω_e, and the diffraction force follows from
//! `f_D(−|ω|, β) = −conj f_D(|ω|, −β)` (the radiation potential at −|ω| is the conjugate
//! one, and STF's normalisation ρω0ω∫ψ3 changes sign with ω).
//! Encounter frequencies with |ω_e| < 10⁻³ ω are lifted to that bound, with a warning.
//!
//! The warnings carry a kind ([`WarningKind`]) and are summarised by kind in
//! `warning_summary` (count, distinct section solves, frequencies, what it means), which is
//! what the CLI prints; `warnings` keeps every line.
//!
//! The zero-speed radiation grid (none when `radiation_frequencies` is 0) runs from 0.05·min|ω_e| up to at most 4·max|ω_e|:
//! `radiation_frequencies` geometrically spaced points in the two tails (half below
//! min|ω_e|, half above max|ω_e|) plus every encounter frequency |ω_e| (whose radiation
//! solves are reused, so only the tails cost extra solves). A grid frequency at which more
//! than half of the sections fail the energy check (panels too coarse for the short waves)
//! is dropped from `radiation`, with a warning, rather than filled in from distant
//! frequencies.
//!
//! The upper tail is solved in increasing batches and **stops early** (with a warning naming
//! the unsolved frequencies) at the first frequency where either the strip-integrated
//! damping `b0` has decayed to [`TAIL_DECAY`] (1%) of its peak — the time-domain kernel
//! fits need `B(ω)` through its peak and its decay, beyond that the fit's asymptotic form
//! and `a_infinite` take over — or where most sections fail the energy check: the panels no
//! longer resolve the waves, every higher frequency would be dropped as well (on the WPC
//! model with 16 panels per side everything above ~25 rad/s was, and those solves — large
//! `|w|`, long E1 series — were ~80% of the build time). Frequencies that are solved are
//! computed exactly as on the full grid, so the database differs from the full-grid one only
//! by the unsolved frequencies and by flagged sections next to the cut, which are no longer
//! interpolated across the gap to a distant, mostly unresolved frequency (held from the
//! neighbour within 20% instead).

use super::section::{froude_krylov_section, SectionModel, SectionResult, SectionWave};
use super::stf::{stf_excitation, stf_table, strip_integrals, trapezoid_weights};
use super::HydroInput;
use super::{
    HydroDatabase, StripIntegrals, WarningKind, WarningSummary, CONVENTIONS,
    DATABASE_FORMAT_VERSION,
};
use num_complex::Complex64;
use rayon::prelude::*;

/// Errors of the hydrodynamic stage.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HydroError {
    /// The section solver returned an error.
    #[error("section solver failed at x = {x_m:.4} m, omega = {omega_rad_s:.4} rad/s: {message}")]
    Section {
        /// Station position, hull frame \[m\].
        x_m: f64,
        /// Frequency \[rad/s\].
        omega_rad_s: f64,
        /// Solver message.
        message: String,
    },
    /// No station has an immersed section.
    #[error("the hull has no immersed section")]
    EmptyHull,
    /// Bad frequency list.
    #[error("wave frequencies must be finite and > 0; got {0}")]
    BadFrequency(f64),
    /// The 2.5-D (high-speed) provider refused the input or failed.
    #[error(transparent)]
    HighSpeed(#[from] super::highspeed::HighSpeedError),
}

/// One station prepared for the solver.
struct Prepared<P> {
    x_rel: f64,
    x_hull: f64,
    contours: Vec<Vec<[f64; 2]>>,
    solver: Option<P>,
}

impl<P> Prepared<P> {
    fn empty(&self) -> bool {
        self.solver.is_none()
    }
}

fn solve_station<S: SectionModel>(
    model: &S,
    st: &Prepared<S::Prepared>,
    omega: f64,
    wave: Option<&SectionWave>,
    rho: f64,
    g: f64,
) -> Result<SectionResult, HydroError> {
    match &st.solver {
        None => Ok(SectionResult {
            a33: 0.0,
            b33: 0.0,
            f_diffraction: Complex64::new(0.0, 0.0),
            flagged: false,
            suspect: false,
        }),
        Some(p) => model
            .solve(p, omega, wave, rho, g)
            .map_err(|message| HydroError::Section {
                x_m: st.x_hull,
                omega_rad_s: omega,
                message,
            }),
    }
}

/// Replace flagged entries of one station's results (indexed by frequency, `order` sorts the
/// frequencies increasingly) by linear interpolation in frequency; returns the indices that
/// were replaced.
fn repair_flagged(results: &mut [SectionResult], freqs: &[f64], order: &[usize]) -> Vec<usize> {
    let good: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&j| !results[j].flagged)
        .collect();
    let mut fixed = Vec::new();
    if good.is_empty() {
        return fixed;
    }
    for &j in order {
        if !results[j].flagged {
            continue;
        }
        let w = freqs[j];
        let lo = good.iter().rev().find(|&&i| freqs[i] <= w).copied();
        let hi = good.iter().find(|&&i| freqs[i] >= w).copied();
        let r = match (lo, hi) {
            (Some(l), Some(h)) if freqs[h] > freqs[l] => {
                let t = (w - freqs[l]) / (freqs[h] - freqs[l]);
                let (a, b) = (results[l], results[h]);
                SectionResult {
                    a33: a.a33 + t * (b.a33 - a.a33),
                    b33: a.b33 + t * (b.b33 - a.b33),
                    f_diffraction: a.f_diffraction + (b.f_diffraction - a.f_diffraction) * t,
                    flagged: false,
                    suspect: a.suspect || b.suspect,
                }
            }
            // one-sided (end of the grid): hold the nearest unflagged value only when it is
            // within 20% in frequency; otherwise the flagged value is kept (and warned)
            (Some(l), None) if w <= 1.2 * freqs[l] => SectionResult {
                flagged: false,
                ..results[l]
            },
            (None, Some(h)) if 1.2 * w >= freqs[h] => SectionResult {
                flagged: false,
                ..results[h]
            },
            (Some(l), Some(_)) => SectionResult {
                flagged: false,
                ..results[l]
            },
            _ => continue,
        };
        results[j] = r;
        fixed.push(j);
    }
    fixed
}

/// The upper tail of the zero-speed radiation grid stops once the strip-integrated damping
/// `b0 = Σ w_i b33_i` has decayed to this fraction of its peak.
pub const TAIL_DECAY: f64 = 0.01;

/// Upper-tail frequencies solved per parallel batch (× stations jobs).
const TAIL_BATCH: usize = 4;

/// Increasing geometric grid of `n` frequencies from `lo` to `hi`.
pub fn radiation_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![lo];
    }
    let r = (hi / lo).ln();
    (0..n)
        .map(|i| lo * (r * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// Build the database of `input` at its own wave frequencies (`input.settings`).
pub fn build_database<S: SectionModel>(
    input: &HydroInput,
    solver: &S,
) -> Result<HydroDatabase, HydroError> {
    build_database_at(input, solver, &input.settings.omegas_rad_s)
}

/// Build the database of `input` at the wave frequencies `omegas_rad_s` (> 0; any order,
/// kept as given).
pub fn build_database_at<S: SectionModel>(
    input: &HydroInput,
    solver: &S,
    omegas_rad_s: &[f64],
) -> Result<HydroDatabase, HydroError> {
    if let Some(&w) = omegas_rad_s.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
        return Err(HydroError::BadFrequency(w));
    }
    let hull = &input.hull;
    let rho = input.rho_kg_m3;
    let g = input.g_m_s2;
    let u = input.speed_mps;
    let beta = input.heading_rad;
    let lcg = input.lcg_m;
    let settings = &input.settings;
    let centres = hull.centres_m();
    let raw = hull.stations(settings.stations, settings.panels_per_side);
    let stations: Vec<Prepared<S::Prepared>> =
        raw.par_iter()
            .map(|s| {
                let contours: Vec<Vec<[f64; 2]>> = centres.iter().map(|&c| s.contour(c)).collect();
                let solver =
                    if s.is_empty() {
                        None
                    } else {
                        Some(solver.prepare(&contours, settings.interaction).map_err(
                            |message| HydroError::Section {
                                x_m: s.x_m,
                                omega_rad_s: 0.0,
                                message,
                            },
                        )?)
                    };
                Ok(Prepared {
                    x_rel: s.x_m - lcg,
                    x_hull: s.x_m,
                    contours,
                    solver,
                })
            })
            .collect::<Result<_, HydroError>>()?;
    if stations.iter().all(|s| s.empty()) {
        return Err(HydroError::EmptyHull);
    }
    let x: Vec<f64> = stations.iter().map(|s| s.x_rel).collect();
    let w = trapezoid_weights(&x);
    let ns = stations.len();
    let mut warnings = Notes::default();

    // encounter frequencies
    let nf = omegas_rad_s.len();
    let mut omega_e = Vec::with_capacity(nf);
    let mut solve_omega = Vec::with_capacity(nf);
    for &om in omegas_rad_s {
        let k = om * om / g;
        let we = om - k * u * beta.cos();
        let floor = 1e-3 * om;
        let mag = if we.abs() < floor {
            warnings.push(
                WarningKind::EncounterFrequencyLifted,
                om,
                Vec::new(),
                format!(
                    "omega = {om:.4} rad/s: encounter frequency {we:.3e} rad/s lifted to {floor:.3e} rad/s (|omega_e| too small for strip theory)"
                ),
            );
            floor
        } else {
            we.abs()
        };
        omega_e.push(if we < 0.0 { -mag } else { mag });
        solve_omega.push(mag);
    }

    // radiation + diffraction at every (station, frequency)
    let jobs: Vec<(usize, usize)> = (0..ns).flat_map(|i| (0..nf).map(move |j| (i, j))).collect();
    let solved: Vec<Result<(SectionResult, Complex64), HydroError>> = jobs
        .par_iter()
        .map(|&(i, j)| {
            let om = omegas_rad_s[j];
            let k = om * om / g;
            let negative = omega_e[j] < 0.0;
            let wave = SectionWave {
                k_rad_m: k,
                heading_rad: if negative { -beta } else { beta },
                omega0_rad_s: om,
            };
            let st = &stations[i];
            let mut r = solve_station(solver, st, solve_omega[j], Some(&wave), rho, g)?;
            if negative {
                // f_D(−|ω|, β) = −conj f_D(|ω|, −β) in STF's normalisation ρω0ω∫ψ3
                r.f_diffraction = -r.f_diffraction.conj();
            }
            let fk = if st.empty() {
                Complex64::new(0.0, 0.0)
            } else {
                froude_krylov_section(&st.contours, k, beta, rho, g)
            };
            Ok((r, fk))
        })
        .collect();
    let mut sec = vec![Vec::with_capacity(nf); ns];
    let mut fk = vec![Vec::with_capacity(nf); ns];
    for (&(i, _), r) in jobs.iter().zip(solved) {
        let (r, f) = r?;
        sec[i].push(r);
        fk[i].push(f);
    }
    let mut order: Vec<usize> = (0..nf).collect();
    order.sort_by(|&a, &b| solve_omega[a].total_cmp(&solve_omega[b]));
    // raw results, reused for the zero-speed grid before the encounter grid is repaired
    let sec_raw = sec.clone();
    flag_repair_and_warn(
        &mut sec,
        &stations,
        &solve_omega,
        &order,
        "encounter",
        Some(omegas_rad_s),
        &mut warnings,
    );

    // zero-speed radiation grid (none when `radiation_frequencies` is 0: a database for the
    // frequency domain only, such as the RAOs)
    let radiation: Vec<StripIntegrals> = if settings.radiation_frequencies == 0 {
        Vec::new()
    } else {
        // zero-speed radiation grid: tails below and above the encounter range, plus the
        // encounter frequencies themselves (whose radiation solves are reused)
        let lo = solve_omega.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = solve_omega.iter().copied().fold(0.0, f64::max);
        let n_low = settings.radiation_frequencies / 2;
        let n_high = settings.radiation_frequencies - n_low;
        let low = radiation_grid(0.05 * lo, lo, n_low + 1);
        let high = radiation_grid(hi, 4.0 * hi, n_high + 1);
        let nonempty = stations.iter().filter(|s| !s.empty()).count();
        let solve_tail = |freqs: &[f64]| -> Result<Vec<Vec<SectionResult>>, HydroError> {
            let jobs: Vec<(usize, usize)> = (0..ns)
                .flat_map(|i| (0..freqs.len()).map(move |j| (i, j)))
                .collect();
            let solved: Vec<Result<SectionResult, HydroError>> = jobs
                .par_iter()
                .map(|&(i, j)| solve_station(solver, &stations[i], freqs[j], None, rho, g))
                .collect();
            let mut out = vec![Vec::with_capacity(freqs.len()); ns];
            for (&(i, _), r) in jobs.iter().zip(solved) {
                out[i].push(r?);
            }
            Ok(out)
        };
        // strip-integrated b0 = Σ w_i b33_i over the unflagged sections (the stopping test only)
        let b0_of = |col: &dyn Fn(usize) -> SectionResult| -> f64 {
            (0..ns)
                .map(col)
                .zip(w.iter())
                .filter(|(r, _)| !r.flagged)
                .map(|(r, wi)| wi * r.b33)
                .sum()
        };
        let mut b0_peak = (0..nf)
            .map(|j| b0_of(&|i| sec_raw[i][j]))
            .fold(0.0, f64::max);
        let mut tail_sec = solve_tail(&low[..n_low])?;
        b0_peak = (0..n_low)
            .map(|j| b0_of(&|i| tail_sec[i][j]))
            .fold(b0_peak, f64::max);
        // Upper tail, solved in increasing batches; it stops at the first frequency where B(ω)
        // has decayed to TAIL_DECAY of its peak (the time-domain fits need no more), or where
        // most sections fail the energy check (the panels no longer resolve the waves: every
        // higher frequency would be dropped too, and these are the most expensive solves).
        let high_all = &high[1..];
        let mut tails: Vec<f64> = low[..n_low].to_vec();
        let mut stop: Option<(f64, bool)> = None;
        // B(ω)/peak at the highest frequency the panels resolve (so far: the highest encounter
        // frequency)
        let mut resolved_ratio = order
            .last()
            .map(|&j| b0_of(&|i| sec_raw[i][j]) / b0_peak)
            .unwrap_or(f64::NAN);
        let mut next = 0;
        while stop.is_none() && next < high_all.len() {
            let batch = &high_all[next..(next + TAIL_BATCH).min(high_all.len())];
            let res = solve_tail(batch)?;
            for (j, &om) in batch.iter().enumerate() {
                tails.push(om);
                for i in 0..ns {
                    tail_sec[i].push(res[i][j]);
                }
                next += 1;
                let bad = (0..ns).filter(|&i| res[i][j].flagged).count();
                let unresolved = 2 * bad > nonempty;
                let b0 = b0_of(&|i| res[i][j]);
                if unresolved {
                    stop = Some((resolved_ratio, true));
                    break;
                }
                resolved_ratio = b0 / b0_peak;
                if b0 <= TAIL_DECAY * b0_peak {
                    stop = Some((resolved_ratio, false));
                    break;
                }
            }
        }
        if let (Some((ratio, unresolved)), true) = (stop, next < high_all.len()) {
            warnings.push(WarningKind::RadiationGridStopped, tails[tails.len() - 1], Vec::new(), format!(
                "zero-speed radiation grid stops at omega = {:.4} rad/s ({}); {} higher tail frequencies up to {:.4} rad/s not solved",
                tails[tails.len() - 1],
                if unresolved {
                    format!("most sections fail the energy check there; B(omega) of the sections passing it at the frequency below is {:.1}% of its peak", 100.0 * ratio)
                } else {
                    format!("B(omega) has decayed to {:.2}% of its peak", 100.0 * ratio)
                },
                high_all.len() - next,
                high_all[high_all.len() - 1]
            ));
        }
        // merged increasing grid: (frequency, source) with source Err(tail index) or Ok(encounter)
        let mut merged: Vec<(f64, Result<usize, usize>)> = Vec::new();
        merged.extend((0..n_low).map(|t| (tails[t], Err(t))));
        for &j in &order {
            let w = solve_omega[j];
            if merged.last().is_none_or(|&(p, _)| w > p * (1.0 + 1e-12)) {
                merged.push((w, Ok(j)));
            }
        }
        merged.extend((n_low..tails.len()).map(|t| (tails[t], Err(t))));
        let grid: Vec<f64> = merged.iter().map(|m| m.0).collect();
        let nr = grid.len();
        let rsec: Vec<Vec<SectionResult>> = (0..ns)
            .map(|i| {
                merged
                    .iter()
                    .map(|m| match m.1 {
                        Ok(j) => SectionResult {
                            f_diffraction: Complex64::new(0.0, 0.0),
                            ..sec_raw[i][j]
                        },
                        Err(t) => tail_sec[i][t],
                    })
                    .collect()
            })
            .collect();
        // Drop radiation frequencies where most sections failed the energy check (the panels are
        // too coarse for such short waves): interpolating them from far-away frequencies would
        // feed the time-domain fits invented values. The rest are repaired as usual.
        let keep: Vec<usize> = (0..nr)
            .filter(|&j| {
                let bad = (0..ns).filter(|&i| rsec[i][j].flagged).count();
                let drop = 2 * bad > nonempty;
                if drop {
                    warnings.push(
                        WarningKind::RadiationFrequencyDropped,
                        grid[j],
                        Vec::new(),
                        format!(
                            "zero-speed radiation omega = {:.4} rad/s: {bad} of {nonempty} sections failed the energy check; frequency dropped from `radiation`",
                            grid[j]
                        ),
                    );
                }
                !drop
            })
            .collect();
        let grid: Vec<f64> = keep.iter().map(|&j| grid[j]).collect();
        let mut rsec: Vec<Vec<SectionResult>> = rsec
            .into_iter()
            .map(|v| keep.iter().map(|&j| v[j]).collect())
            .collect();
        let nr = grid.len();
        let rorder: Vec<usize> = (0..nr).collect();
        flag_repair_and_warn(
            &mut rsec,
            &stations,
            &grid,
            &rorder,
            "zero-speed radiation",
            None,
            &mut warnings,
        );
        (0..nr)
            .map(|j| {
                let a: Vec<f64> = (0..ns).map(|i| rsec[i][j].a33).collect();
                let b: Vec<f64> = (0..ns).map(|i| rsec[i][j].b33).collect();
                strip_integrals(grid[j], &x, &w, &a, &b)
            })
            .collect()
    };

    // assembly
    let mut db = HydroDatabase {
        format_version: DATABASE_FORMAT_VERSION,
        conventions: CONVENTIONS.to_string(),
        vessel: hull.name.clone(),
        rho_kg_m3: rho,
        g_m_s2: g,
        speed_mps: u,
        heading_rad: beta,
        length_m: hull.length_m(),
        mass_kg: input.mass_kg,
        i55_kg_m2: input.mass_kg * input.kyy_m.powi(2),
        x_transom_m: x[0],
        c33: 0.0,
        c35: 0.0,
        c53: 0.0,
        c55: 0.0,
        omega_rad_s: omegas_rad_s.to_vec(),
        omega_e_rad_s: omega_e.clone(),
        a33: Vec::with_capacity(nf),
        a35: Vec::with_capacity(nf),
        a53: Vec::with_capacity(nf),
        a55: Vec::with_capacity(nf),
        b33: Vec::with_capacity(nf),
        b35: Vec::with_capacity(nf),
        b53: Vec::with_capacity(nf),
        b55: Vec::with_capacity(nf),
        f3: Vec::with_capacity(nf),
        f5: Vec::with_capacity(nf),
        radiation,
        a_infinite: None,
        a_infinite_transom: None,
        radiation_at_speed: vec![],
        a_infinite_at_speed: None,
        b_infinite_at_speed: None,
        method: Some(super::HydroMethod::Strip.name().to_string()),
        method_reason: match input.method {
            super::HydroMethod::Strip => input.method_reason.clone(),
            super::HydroMethod::HighSpeed => None,
        },
        warnings: Vec::new(),
        warning_summary: Vec::new(),
    };
    (db.warnings, db.warning_summary) = warnings.finish();
    let a_inf: Option<Vec<f64>> = stations
        .iter()
        .map(|st| match &st.solver {
            None => Some(0.0),
            Some(p) => solver.a33_infinite(p, rho),
        })
        .collect();
    if let Some(a) = a_inf {
        let s = strip_integrals(f64::INFINITY, &x, &w, &a, &vec![0.0; ns]);
        db.a_infinite = Some([s.a0, s.a1, s.a2]);
        db.a_infinite_transom = Some(s.a_transom);
    }
    // Restoring from the same stations and quadrature as the excitation, so that the
    // Froude-Krylov force tends to C·(1, −ik cos β) exactly as k → 0 (long-wave limit).
    let (mut m0, mut m1, mut m2) = (0.0, 0.0, 0.0);
    for (i, st) in stations.iter().enumerate() {
        let b: f64 = st
            .contours
            .iter()
            .map(|c| match (c.first(), c.last()) {
                (Some(p), Some(q)) if !st.empty() => p[0] - q[0],
                _ => 0.0,
            })
            .sum();
        m0 += w[i] * b;
        m1 += w[i] * x[i] * b;
        m2 += w[i] * x[i] * x[i] * b;
    }
    db.c33 = rho * g * m0;
    db.c35 = -rho * g * m1;
    db.c53 = db.c35;
    db.c55 = rho * g * m2;
    for j in 0..nf {
        let om = omegas_rad_s[j];
        let k = om * om / g;
        let a: Vec<f64> = (0..ns).map(|i| sec[i][j].a33).collect();
        let b: Vec<f64> = (0..ns).map(|i| sec[i][j].b33).collect();
        let s = strip_integrals(solve_omega[j], &x, &w, &a, &b);
        let c = stf_table(&s, u, omega_e[j], x[0]);
        db.push_coefficients(&c);
        let phase: Vec<Complex64> = x
            .iter()
            .map(|&xi| Complex64::new(0.0, -k * xi * beta.cos()).exp())
            .collect();
        let ffk: Vec<Complex64> = (0..ns).map(|i| fk[i][j] * phase[i]).collect();
        let fd: Vec<Complex64> = (0..ns)
            .map(|i| sec[i][j].f_diffraction * phase[i])
            .collect();
        let (f3, f5) = stf_excitation(&x, &w, &ffk, &fd, u, omega_e[j]);
        db.f3.push(f3);
        db.f5.push(f5);
    }
    Ok(db)
}

fn flag_repair_and_warn<P>(
    sec: &mut [Vec<SectionResult>],
    stations: &[Prepared<P>],
    freqs: &[f64],
    order: &[usize],
    grid_name: &str,
    wave_omegas: Option<&[f64]>,
    warnings: &mut Notes,
) {
    // the zero-speed grid (no waves) uses a33 and b33 only: no excitation-check warnings
    let warn_excitation = wave_omegas.is_some();
    let mut suspect: Vec<Vec<usize>> = vec![Vec::new(); freqs.len()];
    for (i, s) in sec.iter().enumerate() {
        for (j, r) in s.iter().enumerate() {
            if warn_excitation && r.suspect && !r.flagged {
                suspect[j].push(i);
            }
        }
    }
    let mut per_freq: Vec<Vec<usize>> = vec![Vec::new(); freqs.len()];
    let mut unrepaired: Vec<Vec<usize>> = vec![Vec::new(); freqs.len()];
    for (i, s) in sec.iter_mut().enumerate() {
        let flagged: Vec<usize> = (0..s.len()).filter(|&j| s[j].flagged).collect();
        if flagged.is_empty() {
            continue;
        }
        let fixed = repair_flagged(s, freqs, order);
        for j in flagged {
            if fixed.contains(&j) {
                per_freq[j].push(i);
            } else {
                unrepaired[j].push(i);
                s[j].flagged = false;
            }
        }
    }
    let x_of = |ids: &[usize]| -> Vec<f64> { ids.iter().map(|&i| stations[i].x_hull).collect() };
    let keys = |ids: &[usize], w: f64| -> Vec<(usize, u64)> {
        ids.iter().map(|&i| (i, w.to_bits())).collect()
    };
    for &j in order {
        let w = freqs[j];
        let wave = wave_omegas.map(|o| o[j]);
        if !per_freq[j].is_empty() {
            warnings.push_at(
                WarningKind::EnergyCheckRepaired,
                w,
                wave,
                keys(&per_freq[j], w),
                format!(
                    "{grid_name} omega = {w:.4} rad/s: {} section(s) failed the energy check (x = {}); replaced by interpolation in frequency from the nearest unflagged frequencies",
                    per_freq[j].len(),
                    list_x(&x_of(&per_freq[j]))
                ),
            );
        }
        if !suspect[j].is_empty() {
            warnings.push_at(
                WarningKind::ExcitationCheck,
                w,
                wave,
                keys(&suspect[j], w),
                format!(
                    "{grid_name} omega = {w:.4} rad/s: {} section(s) passed the energy check but their wave excitation differs from the direct beam-sea scattering solve by more than the tolerance (x = {}); values used",
                    suspect[j].len(),
                    list_x(&x_of(&suspect[j]))
                ),
            );
        }
        if !unrepaired[j].is_empty() {
            warnings.push_at(
                WarningKind::EnergyCheckKept,
                w,
                wave,
                keys(&unrepaired[j], w),
                format!(
                    "{grid_name} omega = {w:.4} rad/s: {} section(s) failed the energy check with no unflagged frequency on both sides or within 20% (x = {}); flagged values used",
                    unrepaired[j].len(),
                    list_x(&x_of(&unrepaired[j]))
                ),
            );
        }
    }
}

/// The warnings of one build, in the order they arose, with their kind, frequency and the
/// (station, frequency) section solves concerned.
#[derive(Default)]
struct Notes(Vec<Note>);

/// One warning: kind, oscillation frequency, wave frequency (encounter grid), section solves
/// concerned, text.
struct Note {
    kind: WarningKind,
    omega: f64,
    wave_omega: Option<f64>,
    solves: Vec<(usize, u64)>,
    text: String,
}

impl Notes {
    fn push(
        &mut self,
        kind: WarningKind,
        omega_rad_s: f64,
        solves: Vec<(usize, u64)>,
        text: String,
    ) {
        self.push_at(kind, omega_rad_s, None, solves, text);
    }

    fn push_at(
        &mut self,
        kind: WarningKind,
        omega_rad_s: f64,
        wave_omega_rad_s: Option<f64>,
        solves: Vec<(usize, u64)>,
        text: String,
    ) {
        self.0.push(Note {
            kind,
            omega: omega_rad_s,
            wave_omega: wave_omega_rad_s,
            solves,
            text,
        });
    }

    /// The warning lines and their summary by kind (kinds in [`WarningKind`] order; a section
    /// solve reused on both grids counts once).
    fn finish(self) -> (Vec<String>, Vec<WarningSummary>) {
        use std::collections::{BTreeMap, BTreeSet};
        #[derive(Default)]
        struct Group {
            count: usize,
            solves: BTreeSet<(usize, u64)>,
            band: Option<(f64, f64)>,
            wave_band: Option<(f64, f64)>,
            texts: Vec<String>,
        }
        let widen = |b: Option<(f64, f64)>, w: f64| match b {
            None => Some((w, w)),
            Some((lo, hi)) => Some((lo.min(w), hi.max(w))),
        };
        let mut by_kind: BTreeMap<WarningKind, Group> = BTreeMap::new();
        for n in &self.0 {
            let e = by_kind.entry(n.kind).or_default();
            e.count += 1;
            e.solves.extend(n.solves.iter().copied());
            e.band = widen(e.band, n.omega);
            if let Some(w) = n.wave_omega {
                e.wave_band = widen(e.wave_band, w);
            }
            e.texts.push(n.text.clone());
        }
        let range = |(lo, hi): (f64, f64)| {
            if hi > lo * (1.0 + 1e-9) {
                format!("{lo:.2}-{hi:.2} rad/s")
            } else {
                format!("{lo:.2} rad/s")
            }
        };
        let summary = by_kind
            .into_iter()
            .map(|(kind, g)| {
                let n = g.solves.len();
                let count = g.count;
                let (lo, hi) = g.band.unwrap_or((f64::NAN, f64::NAN));
                let band = match g.wave_band {
                    Some(wb) => format!("{} (waves of {})", range((lo, hi)), range(wb)),
                    None => range((lo, hi)),
                };
                let texts = g.texts;
                let message = match kind {
                    WarningKind::EncounterFrequencyLifted => format!(
                        "{count} wave frequenc{} at {band} meet the ship at |omega_e| < 0.001 omega; \
                         |omega_e| lifted to that bound (strip theory has no meaning so close to omega_e = 0)",
                        if count == 1 { "y" } else { "ies" }
                    ),
                    WarningKind::EnergyCheckRepaired => format!(
                        "{n} section solve{} at {band} failed the energy check (panels too coarse for \
                         these short waves, or an irregular frequency); replaced by interpolation in \
                         frequency from the same stations' good frequencies",
                        plural(n)
                    ),
                    WarningKind::EnergyCheckKept => format!(
                        "{n} section solve{} at {band} failed the energy check with no good frequency \
                         within 20% to interpolate from; their values are used and are uncertain \
                         beyond the 1% check",
                        plural(n)
                    ),
                    WarningKind::ExcitationCheck => format!(
                        "{n} section solve{} at {band} passed the energy check but their wave \
                         excitation differs from the direct scattering solve by more than 1% (panels \
                         coarse for these short waves); values kept",
                        plural(n)
                    ),
                    WarningKind::RadiationFrequencyDropped => format!(
                        "{count} zero-speed radiation frequenc{} at {band} left out of the radiation \
                         grid (most sections failed the energy check there); the kernel fits use the \
                         other frequencies and the infinite-frequency limit",
                        if count == 1 { "y" } else { "ies" }
                    ),
                    WarningKind::RadiationGridStopped => texts.join("; "),
                };
                WarningSummary {
                    kind,
                    warnings: count,
                    section_solves: n,
                    omega_min_rad_s: lo,
                    omega_max_rad_s: hi,
                    wave_omega_rad_s: g.wave_band.map(|(a, b)| [a, b]),
                    message,
                }
            })
            .collect();
        (self.0.into_iter().map(|n| n.text).collect(), summary)
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

fn list_x(xs: &[f64]) -> String {
    let v: Vec<String> = xs.iter().take(6).map(|x| format!("{x:.3} m")).collect();
    if xs.len() > 6 {
        format!("{}, ...", v.join(", "))
    } else {
        v.join(", ")
    }
}
