//! The fluid-memory fit of at-speed (encounter-frequency) radiation coefficients
//! (`radiation_at_speed`, src/model/fit_speed.rs): a known-answer test on a sampled rational
//! decomposition Y(s) = s A∞ + B∞ + G/s + K(s), the analytic hull's STF coefficients at speed
//! fitted directly (RAOs and the time-domain steady state against the database, timedomain.md
//! §7.3 and §7.5), the same with the limits identified, the database layout (old files load,
//! new fields round-trip), static divergence reporting and the stable speed range.

mod common;

use common::{phase_deg, regular_wave_response};
use num_complex::Complex64;
use ridecontrol::hydro::{HydroDatabase, SpeedRadiation, CONVENTIONS, DATABASE_FORMAT_VERSION};
use ridecontrol::model::fit::dense_grid;
use ridecontrol::model::synthetic::SyntheticHull;
use ridecontrol::model::{
    database_rao, diagnose_instability, fit_at_speed, fluid_memory, fluid_memory_at_speed,
    stable_speed_range, FitOptions, FitReport, MeasurePoint, ModelError, Plant, PlantKind,
    OUT_HEAVE, OUT_PITCH,
};
use std::f64::consts::PI;

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (lo.ln() + (hi / lo).ln() * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// A known decomposition: common poles, 2×2 residues, A∞, B∞, G.
struct Known {
    poles: Vec<Complex64>,
    residues: Vec<[[Complex64; 2]; 2]>,
    a_inf: [[f64; 2]; 2],
    b_inf: [[f64; 2]; 2],
    g: [[f64; 2]; 2],
}

impl Known {
    /// A passive K(s) = Σ_m k_m(s) l_m l_mᵀ + ε J k_a(s) on the poles −0.4 ± 1.5i and −2 (the
    /// scalar k_m positive real), an asymmetric G (circulatory part) and B∞ with a gyroscopic
    /// (antisymmetric) part.
    fn new() -> Self {
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let p1 = c(-0.4, 1.5);
        // scalar kernels: k1 = r/(s−p1) + conj, k2 = 3/(s+2)
        let r1 = c(2.0e3, 400.0);
        let r2 = c(3.0e3, 0.0);
        let l1 = [1.0, -2.5];
        let l2 = [0.4, 3.0];
        let eps = 150.0;
        let outer = |l: [f64; 2], r: Complex64| {
            [
                [r * l[0] * l[0], r * l[0] * l[1]],
                [r * l[1] * l[0], r * l[1] * l[1]],
            ]
        };
        // an antisymmetric (gyroscopic-like) part ε J (1/(s − p1) + 1/(s − p̄1) − 2/(s + 2)):
        // its residues sum to zero, so it decays like s⁻² and the kernel stays passive at
        // high frequency (a part decaying like 1/s would not: Re K33, Re K55 ~ ω⁻²)
        let mut rp = outer(l1, r1);
        rp[0][1] += eps;
        rp[1][0] -= eps;
        let mut rr = outer(l2, r2);
        rr[0][1] -= 2.0 * eps;
        rr[1][0] += 2.0 * eps;
        let conj = |m: [[Complex64; 2]; 2]| {
            [
                [m[0][0].conj(), m[0][1].conj()],
                [m[1][0].conj(), m[1][1].conj()],
            ]
        };
        Self {
            poles: vec![p1, p1.conj(), c(-2.0, 0.0)],
            residues: vec![rp, conj(rp), rr],
            a_inf: [[1.2e3, -150.0], [-150.0, 2.6e4]],
            b_inf: [[80.0, 600.0], [-500.0, 900.0]],
            g: [[40.0, 900.0], [-300.0, -2.0e4]],
        }
    }

    fn k(&self, w: f64) -> [[Complex64; 2]; 2] {
        let s = Complex64::new(0.0, w);
        let mut k = [[Complex64::new(0.0, 0.0); 2]; 2];
        for (p, r) in self.poles.iter().zip(&self.residues) {
            for j in 0..2 {
                for l in 0..2 {
                    k[j][l] += r[j][l] / (s - p);
                }
            }
        }
        k
    }

    /// The at-speed data A = A∞ − G/ω² + Im K/ω, B = B∞ + Re K on `grid`.
    fn data(&self, grid: &[f64]) -> Vec<SpeedRadiation> {
        grid.iter()
            .map(|&w| {
                let k = self.k(w);
                let a =
                    |j: usize, l: usize| self.a_inf[j][l] - self.g[j][l] / (w * w) + k[j][l].im / w;
                let b = |j: usize, l: usize| self.b_inf[j][l] + k[j][l].re;
                SpeedRadiation {
                    omega_e_rad_s: w,
                    a33: a(0, 0),
                    a35: a(0, 1),
                    a53: a(1, 0),
                    a55: a(1, 1),
                    b33: b(0, 0),
                    b35: b(0, 1),
                    b53: b(1, 0),
                    b55: b(1, 1),
                }
            })
            .collect()
    }
}

/// A database holding only at-speed radiation data (no wave tables).
fn bare_database(radiation: Vec<SpeedRadiation>) -> HydroDatabase {
    HydroDatabase {
        format_version: DATABASE_FORMAT_VERSION,
        conventions: CONVENTIONS.into(),
        vessel: "known decomposition".into(),
        rho_kg_m3: 1025.0,
        g_m_s2: 9.81,
        speed_mps: 8.0,
        heading_rad: PI,
        length_m: 40.0,
        mass_kg: 5.0e3,
        i55_kg_m2: 2.0e5,
        x_transom_m: -19.0,
        c33: 5.0e4,
        c35: 3.0e3,
        c53: 3.0e3,
        c55: 1.2e6,
        omega_rad_s: vec![],
        omega_e_rad_s: vec![],
        a33: vec![],
        a35: vec![],
        a53: vec![],
        a55: vec![],
        b33: vec![],
        b35: vec![],
        b53: vec![],
        b55: vec![],
        f3: vec![],
        f5: vec![],
        radiation: vec![],
        a_infinite: None,
        a_infinite_transom: None,
        radiation_at_speed: radiation,
        a_infinite_at_speed: None,
        b_infinite_at_speed: None,
        warnings: vec![],
        method: None,
        method_reason: None,
        warning_summary: vec![],
    }
}

fn flat(m: [[f64; 2]; 2]) -> [f64; 4] {
    [m[0][0], m[0][1], m[1][0], m[1][1]]
}

#[test]
fn known_rational_decomposition_is_recovered() {
    let known = Known::new();
    let grid = log_grid(0.05, 30.0, 120);
    // the known kernel is passive (the test's premise)
    for w in dense_grid(0.05, 30.0, 2000) {
        let k = known.k(w);
        let h12 = 0.5 * (k[0][1] + k[1][0].conj());
        let (a, b) = (k[0][0].re, k[1][1].re);
        assert!(
            a > 0.0 && b > 0.0 && a * b > h12.norm_sqr(),
            "premise at {w}"
        );
    }
    for given in [true, false] {
        let mut db = bare_database(known.data(&grid));
        if given {
            db.a_infinite_at_speed = Some(flat(known.a_inf));
            db.b_infinite_at_speed = Some(flat(known.b_inf));
        }
        let (sk, reps, at) = fit_at_speed(&db, &FitOptions::default()).unwrap();
        println!("given limits {given}: order {}, {at:?}", sk.order());
        assert_eq!(sk.order(), 3, "{reps:?}");
        // poles
        let mut got: Vec<[f64; 2]> = sk.kernels[0].poles.clone();
        got.sort_by(|x, y| x[1].total_cmp(&y[1]));
        let want = [[-0.4, -1.5], [-2.0, 0.0], [-0.4, 1.5]];
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g[0] - w[0]).abs() < 1e-7 && (g[1] - w[1]).abs() < 1e-7,
                "{got:?}"
            );
        }
        let tol = 1e-7;
        for j in 0..2 {
            for l in 0..2 {
                let close = |x: f64, y: f64, s: f64| (x - y).abs() <= tol * s;
                assert!(close(sk.g[j][l], known.g[j][l], 2.0e4), "G {:?}", sk.g);
                assert!(
                    close(sk.a_inf[j][l], known.a_inf[j][l], 2.6e4),
                    "A∞ {:?}",
                    sk.a_inf
                );
                assert!(
                    close(sk.b_inf[j][l], known.b_inf[j][l], 1e3),
                    "B∞ {:?}",
                    sk.b_inf
                );
            }
        }
        // the kernel itself on the dense grid
        let mut worst = 0.0f64;
        let mut peak = 0.0f64;
        for w in dense_grid(0.05, 30.0, 2000) {
            let (kk, kh) = (known.k(w), sk.k(w));
            for j in 0..2 {
                for l in 0..2 {
                    worst = worst.max((kk[j][l] - kh[j][l]).norm());
                    peak = peak.max(kk[j][l].norm());
                }
            }
        }
        assert!(
            worst <= 1e-7 * peak,
            "max |K̂ − K| = {worst:e} (peak {peak:e})"
        );
        assert!(!at.passivity_enforced && at.kernel_passivity_min_eig > 0.0);
        for r in &reps {
            assert!(r.r2_a > 1.0 - 1e-12 && r.r2_b > 1.0 - 1e-12, "{r:?}");
        }
        // static stiffness C + G
        let s = at.static_stiffness;
        assert!((s[1][1] - (1.2e6 - 2.0e4)).abs() < 1e-3);
        assert!(at.static_stiffness_positive_definite);
        // the data's whole operator is not passive (asymmetric G), the kernel is
        assert!(at.data_radiation_passivity_min_eig < 0.0);
        assert!(at.data_kernel_passivity_min_eig > 0.0);
    }
}

fn points() -> Vec<MeasurePoint> {
    vec![
        MeasurePoint::new("bow", 18.0),
        MeasurePoint::new("cg", 0.0),
        MeasurePoint::new("stern", -17.0),
    ]
}

/// Worst relative deviation of the plant's heave and pitch RAOs from the database's 2×2
/// impedance over every wave frequency of `db`.
fn worst_rao_error(plant: &Plant, db: &HydroDatabase) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..db.len() {
        let want = database_rao(db, i).unwrap();
        let got = plant
            .wave_response(db.omega_e_rad_s[i], db.f3[i], db.f5[i])
            .unwrap();
        for (g, w) in [got[OUT_HEAVE], got[OUT_PITCH]].iter().zip(want) {
            worst = worst.max((g - w).norm() / w.norm());
        }
    }
    worst
}

/// timedomain.md §7.5: regular-wave steady state at every wave frequency of `db` (ramp 5
/// periods, ≥ 45 periods, amplitude and phase from the last 10) against the plant's own
/// frequency response (0.5 %, 1°) and the database RAO (2 %, 3°). Returns the worst
/// amplitude deviation from the database RAO.
fn steady_state_check(plant: &Plant, db: &HydroDatabase, label: &str) -> f64 {
    let decay = plant
        .poles()
        .iter()
        .map(|l| -l.re)
        .fold(f64::INFINITY, f64::min);
    assert!(decay > 0.0, "{label}: unstable plant");
    let mut worst = 0.0f64;
    for i in 0..db.len() {
        let we = db.omega_e_rad_s[i];
        let period = 2.0 * PI / we.abs();
        let ramp = 5.0 * period;
        let got = regular_wave_response(
            plant,
            db,
            i,
            0.02,
            (45.0 * period).max(ramp + 30.0 / decay + 10.0 * period),
            ramp,
        );
        let fr = plant.wave_response(we, db.f3[i], db.f5[i]).unwrap();
        let own = [fr[OUT_HEAVE], fr[OUT_PITCH]];
        let raw = database_rao(db, i).unwrap();
        for k in 0..2 {
            let name = ["heave", "pitch"][k];
            let e_own = (got[k].norm() / own[k].norm() - 1.0).abs();
            assert!(
                e_own <= 0.005 && phase_deg(got[k], own[k]) <= 1.0,
                "{label} ω_e {we:.3}: {name} {} vs own FRF {}",
                got[k],
                own[k]
            );
            let e_raw = (got[k].norm() / raw[k].norm() - 1.0).abs();
            worst = worst.max(e_raw);
            assert!(
                e_raw <= 0.02 && phase_deg(got[k], raw[k]) <= 3.0,
                "{label} ω_e {we:.3}: {name} {} vs database RAO {} ({:.2} %)",
                got[k],
                raw[k],
                100.0 * e_raw
            );
        }
    }
    worst
}

fn print_speed_report(rep: &FitReport) {
    let at = rep.at_speed.as_ref().expect("at-speed report");
    for k in &rep.kernels {
        println!(
            "  {:<6} order {:2}  R²(A part) {:.6}  R²(B part) {:.6}  min Re K/max B {:+.2e}",
            &k.name[..3],
            k.order,
            k.r2_a,
            k.r2_b,
            k.min_re_k_over_max_b
        );
    }
    println!(
        "  states {}, max Re λ {:+.3e}; kernel passivity {:+.3e} at {:.3} rad/s (data {:+.3e}, \
         whole data operator {:+.3e}), enforced {}; B∞ sym min eig {:+.3e}",
        rep.n_states,
        rep.max_pole_real_rad_s,
        at.kernel_passivity_min_eig,
        at.kernel_passivity_at_rad_s,
        at.data_kernel_passivity_min_eig,
        at.data_radiation_passivity_min_eig,
        at.passivity_enforced,
        at.b_infinite_symmetric_min_eig
    );
    println!(
        "  G {:?} (data at ω_min {:?}); C + G {:?}, det {:.4e}, PD {}; max weighted impedance \
         error {:?}, transfer error {:.3e} at {:.3} rad/s",
        at.added_restoring,
        at.added_restoring_lowest_data,
        at.static_stiffness,
        at.static_stiffness_det,
        at.static_stiffness_positive_definite,
        at.max_weighted_impedance_error,
        at.max_relative_transfer_error,
        at.max_relative_transfer_error_at_rad_s
    );
    println!(
        "  A∞ {:?} ({}); B∞ {:?} ({})",
        at.a_infinite, at.a_infinite_source, at.b_infinite, at.b_infinite_source
    );
}

fn r999() -> FitOptions {
    FitOptions {
        r2_min: 0.999,
        ..FitOptions::default()
    }
}

/// The analytic hull's STF coefficients at 10 m/s as at-speed data with the exact STF limits
/// A∞, B∞: the directly fitted plant reproduces the database RAOs (frequency response and
/// time-domain steady state), in head and following seas, and is passive and stable.
#[test]
fn analytic_hull_at_speed_data_fit_directly_to_the_database_raos() {
    let hull = SyntheticHull::default();
    for (label, heading, waves) in [
        ("head seas", PI, log_grid(0.35, 1.45, 20)),
        ("following seas", 0.0, log_grid(1.3, 2.2, 20)),
    ] {
        let db = hull.database_at_speed(10.0, heading, &waves, &log_grid(0.1, 15.0, 120));
        assert!(db.radiation.is_empty() && db.radiation_at_speed.len() == 120);
        let (plant, rep) = fluid_memory(&db, &r999(), &points()).unwrap();
        println!("{label}:");
        print_speed_report(&rep);
        assert_eq!(plant.kind, PlantKind::FluidMemoryAtSpeed);
        assert_eq!(rep.n_states, plant.n_states());
        let at = rep.at_speed.as_ref().unwrap();
        assert!(rep.passive && at.kernel_passivity_min_eig >= -1e-6);
        assert!(rep
            .kernels
            .iter()
            .all(|k| k.r2_a >= 0.999 && k.r2_b >= 0.999));
        assert!(rep
            .kernels
            .iter()
            .all(|k| k.poles.iter().all(|p| p[0] < -1e-3)));
        assert!(rep.max_pole_real_rad_s < 0.0);
        assert!(at.static_stiffness_positive_definite && at.static_stiffness_det > 0.0);
        let fr = worst_rao_error(&plant, &db);
        let td = steady_state_check(&plant, &db, label);
        println!(
            "  worst RAO deviation: frequency response {:.3} %, steady state {:.3} %",
            100.0 * fr,
            100.0 * td
        );
        assert!(fr <= 0.02, "{label}: {fr}");
    }
}

/// The strip-theory database of the analytic hull converted to at-speed data
/// (`HydroDatabase::to_at_speed`: STF Table 1 at 10 m/s on the radiation grid, no limits:
/// A∞ and B∞ identified) and fitted directly gives the same RAOs as the database and as the
/// plant with the exact speed maps.
#[test]
fn strip_database_as_at_speed_data_fits_directly_to_the_same_raos() {
    let hull = SyntheticHull::default();
    let strip = hull.database(
        10.0,
        PI,
        &log_grid(0.35, 1.45, 20),
        &log_grid(0.1, 15.0, 120),
    );
    let at = strip.to_at_speed();
    assert!(at.a_infinite_at_speed.is_none() && at.b_infinite_at_speed.is_none());
    let (direct, rep) = fluid_memory(&at, &r999(), &points()).unwrap();
    print_speed_report(&rep);
    let (mapped, _) = fluid_memory(&strip, &r999(), &points()).unwrap();
    assert_eq!(mapped.kind, PlantKind::FluidMemory);
    let e_direct = worst_rao_error(&direct, &strip);
    let e_mapped = worst_rao_error(&mapped, &strip);
    println!(
        "worst RAO deviation: direct {:.3} %, STF maps {:.3} %",
        100.0 * e_direct,
        100.0 * e_mapped
    );
    assert!(e_direct <= 0.02 && e_mapped <= 0.02);
    // the identified limits against the exact STF limits
    let (a, aa) = hull.infinite_frequency_added_mass();
    let got = rep.at_speed.as_ref().unwrap();
    let u = 10.0;
    let xa = hull.x_transom_m;
    let b_exact = [
        u * aa,
        u * a[0] - u * xa * aa,
        -u * a[0] - u * xa * aa,
        u * xa * xa * aa,
    ];
    let a_exact = [a[0], -a[1], -a[1], a[2]];
    println!("A∞ exact {a_exact:?}\nB∞ exact {b_exact:?}");
    let last = at.radiation_at_speed.last().unwrap();
    println!("B at the grid end {:?}", last.b());
    // A∞ is well determined (the weights make −ω²A∞ count at every frequency); B∞ only
    // through the decay of B − B∞ inside the grid, which here stops at 15 rad/s with B33
    // still 35 % and B55 9 % above their limits: the joint estimate of the diagonal is
    // closer than the last data point, the couplings are reported (finding: 3-6 % off, no
    // better than the grid end; a provider should write b_infinite_at_speed).
    let (ga, gb) = (flat(got.a_infinite), flat(got.b_infinite));
    let b_end = last.b();
    for q in 0..4 {
        println!(
            "B∞[{q}]: joint {:+.3e}, exact {:+.3e} ({:+.2} %), grid end {:+.2} %",
            gb[q],
            b_exact[q],
            100.0 * (gb[q] / b_exact[q] - 1.0),
            100.0 * (b_end[q] / b_exact[q] - 1.0)
        );
    }
    for q in [0, 3] {
        assert!(
            (ga[q] / a_exact[q] - 1.0).abs() < 0.005,
            "A∞ {ga:?} vs {a_exact:?}"
        );
        assert!(
            (gb[q] - b_exact[q]).abs() < (b_end[q] - b_exact[q]).abs(),
            "B∞ {gb:?} vs {b_exact:?}"
        );
    }
}

/// An at-speed database whose added restoring overwhelms the pitch restoring: the report says
/// C + G is not positive definite (det < 0), the plant has a real positive eigenvalue, and the
/// diagnosis names the static divergence of the at-speed stiffness.
#[test]
fn static_divergence_of_the_at_speed_stiffness_is_reported() {
    let mut known = Known::new();
    known.g = [[0.0, 0.0], [0.0, -1.5e6]];
    let db = bare_database(known.data(&log_grid(0.05, 30.0, 120)));
    let (plant, rep) = fluid_memory_at_speed(&db, &FitOptions::default(), &[]).unwrap();
    let at = rep.at_speed.as_ref().unwrap();
    assert!(at.static_stiffness_det < 0.0 && !at.static_stiffness_positive_definite);
    assert!((at.static_stiffness[1][1] - (1.2e6 - 1.5e6)).abs() < 1.0);
    assert!(rep.max_pole_real_rad_s > 0.0);
    let modes = diagnose_instability(&plant);
    assert!(!modes.is_empty());
    let stat = modes
        .iter()
        .find(|m| m.im_rad_s == 0.0)
        .expect("a real mode");
    assert!(
        stat.cause.contains("static divergence") && stat.cause.contains("C + G"),
        "{}",
        stat.cause
    );
    let e = ModelError::Unstable {
        speed_mps: db.speed_mps,
        modes,
    }
    .to_string();
    println!("{e}");
    assert!(e.contains("unstable") && e.contains("static divergence"));
}

/// The stable speed range of a family whose pitch added restoring grows as G55 = −αU²
/// (Munk-type): statically stable while det(C + G) > 0, i.e. below
/// U* = √((C55 − C35²/C33)/α) = 6.3 m/s here; the bisected boundary brackets U* to 0.01 m/s and
/// is a static divergence.
#[test]
fn stable_speed_range_brackets_the_static_divergence_speed() {
    let (c33, c35, c55) = (5.0e4, 3.0e3, 1.2e6);
    let u_star: f64 = 6.3;
    let alpha = (c55 - c35 * c35 / c33) / (u_star * u_star);
    let grid = log_grid(0.05, 30.0, 120);
    let speeds: Vec<f64> = (1..=10).map(|i| i as f64).collect();
    let report = stable_speed_range(&speeds, 0.01, |u| {
        let mut known = Known::new();
        known.g = [[0.0, 0.0], [0.0, -alpha * u * u]];
        let mut db = bare_database(known.data(&grid));
        db.speed_mps = u;
        fluid_memory_at_speed(&db, &FitOptions::default(), &[]).map(|(p, _)| p)
    });
    for p in &report.points {
        println!(
            "U {:6.3}: stable {:?}, max Re λ {:+.3e}, det K_s {:+.3e}",
            p.speed_mps, p.stable, p.max_pole_real_rad_s, p.static_stiffness_det
        );
    }
    assert_eq!(
        report.stable_ranges_mps.len(),
        1,
        "{:?}",
        report.stable_ranges_mps
    );
    assert_eq!(report.stable_ranges_mps[0][0], 1.0);
    assert_eq!(report.boundaries.len(), 1);
    let b = &report.boundaries[0];
    assert!(b.static_divergence);
    assert!(b.stable_mps < u_star && b.unstable_mps > u_star, "{b:?}");
    assert!(b.unstable_mps - b.stable_mps <= 0.01);
    assert_eq!(report.stable_ranges_mps[0][1], b.stable_mps);
}

/// Database layout: a database without at-speed data serialises exactly as before (no new
/// keys), old files (without the keys) load, at-speed data round-trip, and inconsistent
/// at-speed data are refused with the field named.
#[test]
fn at_speed_fields_are_optional_and_checked() {
    let hull = SyntheticHull::default();
    let strip = hull.database(10.0, PI, &log_grid(0.35, 1.45, 5), &log_grid(0.1, 15.0, 20));
    let v = serde_json::to_value(&strip).unwrap();
    for key in [
        "radiation_at_speed",
        "a_infinite_at_speed",
        "b_infinite_at_speed",
    ] {
        assert!(v.get(key).is_none(), "{key} written for a strip database");
    }
    let back: HydroDatabase = serde_json::from_value(v).unwrap();
    assert_eq!(back, strip);
    let at = hull.database_at_speed(10.0, PI, &log_grid(0.35, 1.45, 5), &log_grid(0.1, 15.0, 20));
    let text = serde_json::to_string(&at).unwrap();
    assert!(text.contains("\"radiation_at_speed\"") && text.contains("\"b_infinite_at_speed\""));
    let back: HydroDatabase = serde_json::from_str(&text).unwrap();
    assert_eq!(back, at);
    assert!(back.check_consistency().is_ok());
    let mut bad = at.clone();
    bad.radiation_at_speed.swap(3, 4);
    let e = bad.check_consistency().unwrap_err();
    assert!(
        e.contains("radiation_at_speed") && e.contains("increase"),
        "{e}"
    );
    let mut bad = at.clone();
    bad.radiation_at_speed[2].b55 = f64::NAN;
    assert!(bad
        .check_consistency()
        .unwrap_err()
        .contains("radiation_at_speed[2]"));
    let mut bad = at.clone();
    bad.radiation_at_speed.truncate(5);
    let e = fluid_memory(&bad, &FitOptions::default(), &[]).unwrap_err();
    assert!(e.to_string().contains("at least 8"), "{e}");
}
