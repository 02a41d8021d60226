//! STF assembly, long-wave limits, flag handling and determinism of the database builder,
//! on closed-form synthetic sections (no dependence on the 2-D solver).

use approx::assert_relative_eq;
use ridecontrol::hydro::{build_database_at, raos, SyntheticSections, TAIL_DECAY};
use ridecontrol::scenario::{Scenario, ScenarioFile};

fn scenario(froude: f64, heading_deg: f64, spacing: f64) -> Scenario {
    let json = format!(
        r#"{{"name":"t","vessel":{{"hull":{{"name":"rb","demihull":{{"type":"round_bilge",
        "length_m":3.9,"beam_m":0.18,"draught_m":0.12,"max_section_at":0.4,
        "transom_beam_ratio":0.75,"transom_draught_ratio":0.6,"section_exponent":2.5}},
        "spacing_m":{spacing}}}}},"speed":{{"froude":{froude}}},"heading_deg":{heading_deg},
        "water":{{"rho_kg_m3":1000}},"hydro":{{"stations":31,"panels_per_side":8,"radiation_frequencies":12}}}}"#
    );
    let f: ScenarioFile = serde_json::from_str(&json).unwrap();
    Scenario::new(&f, None).unwrap()
}

fn omegas_of_lambda(s: &Scenario, lambdas: &[f64]) -> Vec<f64> {
    let l = s.vessel.hull.length_m();
    lambdas
        .iter()
        .map(|r| (2.0 * std::f64::consts::PI * s.water.g_m_s2 / (r * l)).sqrt())
        .collect()
}

#[test]
fn long_wave_limits_heave_and_pitch_tend_to_one_in_head_seas() {
    for fr in [0.0, 0.4] {
        let s = scenario(fr, 180.0, 0.9);
        let om = omegas_of_lambda(&s, &[50.0, 200.0, 800.0]);
        let db = build_database_at(&s.hydro_input(), &SyntheticSections::default(), &om).unwrap();
        let r = raos(&db);
        let err: Vec<(f64, f64)> = r
            .iter()
            .map(|p| {
                (
                    (p.heave_amplitude - 1.0).abs(),
                    (p.pitch_amplitude - 1.0).abs(),
                )
            })
            .collect();
        assert!(err[2].0 < 2e-3 && err[2].1 < 2e-3, "Fn {fr}: {err:?}");
        assert!(
            err[2].0 < err[0].0 && err[2].1 < err[0].1,
            "Fn {fr}: {err:?}"
        );
    }
}

#[test]
fn zero_speed_database_is_symmetric() {
    let s = scenario(0.0, 180.0, 0.9);
    let db = build_database_at(
        &s.hydro_input(),
        &SyntheticSections::default(),
        &[1.0, 3.0, 6.0],
    )
    .unwrap();
    for j in 0..db.len() {
        assert_relative_eq!(db.a35[j], db.a53[j], max_relative = 1e-12);
        assert_relative_eq!(db.b35[j], db.b53[j], max_relative = 1e-12);
    }
    db.check_consistency().unwrap();
    assert!(db.warnings.is_empty());
    assert!(db
        .radiation
        .windows(2)
        .all(|w| w[1].omega_rad_s > w[0].omega_rad_s));
}

#[test]
fn database_is_identical_for_any_thread_count() {
    let s = scenario(0.5, 150.0, 0.9);
    let om = omegas_of_lambda(&s, &[0.5, 1.0, 1.5, 2.0, 3.0]);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                build_database_at(&s.hydro_input(), &SyntheticSections::default(), &om).unwrap()
            })
    };
    let a = serde_json::to_string(&run(1)).unwrap();
    let b = serde_json::to_string(&run(2)).unwrap();
    let c = serde_json::to_string(&run(3)).unwrap();
    assert_eq!(a, b);
    assert_eq!(a, c);
}

#[test]
fn flagged_frequencies_are_interpolated_and_warned() {
    let s = scenario(0.0, 180.0, 0.9);
    let om = [1.0, 2.0, 3.0, 3.5, 4.0, 5.0];
    let clean = build_database_at(&s.hydro_input(), &SyntheticSections::default(), &om).unwrap();
    // a flagged frequency between two good ones: linear interpolation (A33 = ∫a at U = 0 is
    // linear in the sectional values)
    let band = SyntheticSections {
        flag_between_rad_s: Some((2.5, 3.25)),
    };
    let db = build_database_at(&s.hydro_input(), &band, &om).unwrap();
    let w = &db.warnings;
    assert!(
        w.iter()
            .any(|w| w.contains("omega = 3.0000") && w.contains("interpolation")),
        "{w:?}"
    );
    let t = (3.0 - 2.0) / (3.5 - 2.0);
    assert_relative_eq!(
        db.a33[2],
        clean.a33[1] + t * (clean.a33[3] - clean.a33[1]),
        max_relative = 1e-12
    );
    assert_relative_eq!(db.a33[1], clean.a33[1], max_relative = 1e-12);
    // flagged at the top of the grid: held from 3 rad/s only within 20% (3.5), else the
    // flagged value is kept and the warning says so
    let top = SyntheticSections {
        flag_between_rad_s: Some((3.25, 100.0)),
    };
    let db = build_database_at(&s.hydro_input(), &top, &om).unwrap();
    assert_relative_eq!(db.a33[3], clean.a33[2], max_relative = 1e-12);
    assert_relative_eq!(db.a33[4], clean.a33[4], max_relative = 1e-12);
    assert!(
        db.warnings
            .iter()
            .any(|w| w.contains("omega = 4.0000") && w.contains("flagged values used")),
        "{:?}",
        db.warnings
    );
}

#[test]
fn catamaran_in_oblique_seas_sees_per_hull_phase() {
    // monohull vs catamaran: in head seas the pair excitation is 2 × monohull (no
    // interaction in the synthetic solver); in beam-ish seas it is not.
    let mono = scenario(0.3, 120.0, 0.0);
    let cat = scenario(0.3, 120.0, 0.9);
    let om = [3.0];
    let dm = build_database_at(&mono.hydro_input(), &SyntheticSections::default(), &om).unwrap();
    let dc = build_database_at(&cat.hydro_input(), &SyntheticSections::default(), &om).unwrap();
    assert!((dc.f3[0].norm() - 2.0 * dm.f3[0].norm()).abs() > 1e-3 * dm.f3[0].norm());
    let mono = scenario(0.3, 180.0, 0.0);
    let cat = scenario(0.3, 180.0, 0.9);
    let dm = build_database_at(&mono.hydro_input(), &SyntheticSections::default(), &om).unwrap();
    let dc = build_database_at(&cat.hydro_input(), &SyntheticSections::default(), &om).unwrap();
    assert_relative_eq!(dc.f3[0].re, 2.0 * dm.f3[0].re, max_relative = 1e-9);
    assert_relative_eq!(dc.a33[0], 2.0 * dm.a33[0], max_relative = 1e-9);
}

mod frank {
    use super::*;
    use ridecontrol::hydro::FrankSections;

    fn small(froude: f64, wigley: bool) -> Scenario {
        small_with(froude, wigley, 8)
    }

    fn small_with(froude: f64, wigley: bool, panels: usize) -> Scenario {
        let hull = if wigley {
            r#"{"name":"w3","demihull":{"type":"wigley","length_m":3.0,"beam_m":0.3,"draught_m":0.1875,"alpha":0.0}}"#
        } else {
            r#"{"name":"rb","demihull":{"type":"round_bilge","length_m":3.9,"beam_m":0.18,"draught_m":0.12,
            "max_section_at":0.4,"transom_beam_ratio":0.6,"transom_draught_ratio":0.5,"section_exponent":1.2},"spacing_m":0.91}"#
        };
        let json = format!(
            r#"{{"name":"t","vessel":{{"hull":{hull}}},"speed":{{"froude":{froude}}},"heading_deg":180,
            "water":{{"rho_kg_m3":1000}},"hydro":{{"stations":21,"panels_per_side":{panels},"radiation_frequencies":4}}}}"#
        );
        let f: ScenarioFile = serde_json::from_str(&json).unwrap();
        Scenario::new(&f, None).unwrap()
    }

    /// Long-wave limits with the real sections. At zero speed the error falls like k; at speed
    /// the pitch error falls only like ~ω0·|ln ω0|: the STF speed term −(U/iω)∫f_D dx cancels
    /// iωB35 = iωU·A⁰ (A⁰ grows like ln(1/ω) in 2-D) only up to the e^{kz} weighting of the
    /// Haskind integral, a residual ~U ω0 ρ∫∫ψ3 n_z z dl dx / C55 (≈ 1% at λ/L = 100 on
    /// Wigley III at Fn 0.4). Hence the very long waves (up to λ/L = 10⁵).
    #[test]
    fn frank_long_wave_limits_with_and_without_transom() {
        for wigley in [true, false] {
            for fr in [0.0, 0.4] {
                let s = small(fr, wigley);
                let om = omegas_of_lambda(&s, &[100.0, 1000.0, 10000.0, 100000.0]);
                let db =
                    build_database_at(&s.hydro_input(), &FrankSections::default(), &om).unwrap();
                let r = raos(&db);
                let err: Vec<(f64, f64)> = r
                    .iter()
                    .map(|p| {
                        (
                            (p.heave_amplitude - 1.0).abs(),
                            (p.pitch_amplitude - 1.0).abs(),
                        )
                    })
                    .collect();
                println!("wigley {wigley} Fn {fr}: {err:?}");
                assert!(
                    err[2].0 < 5e-3 && err[2].1 < 5e-3,
                    "wigley {wigley} Fn {fr}: {err:?}"
                );
                assert!(err[3].0 <= err[0].0 && err[3].1 <= err[0].1, "{err:?}");
            }
        }
    }

    /// Pointed stern: A33, B33 at a given encounter frequency do not depend on speed.
    #[test]
    fn frank_wigley_heave_coefficients_are_speed_independent() {
        let we = [3.0, 5.0, 7.0];
        let mut prev: Option<(Vec<f64>, Vec<f64>)> = None;
        for fr in [0.0, 0.2, 0.4] {
            let s = small(fr, true);
            let om: Vec<f64> = we
                .iter()
                .map(|&w| {
                    ridecontrol::hydro::omega_from_encounter(
                        w,
                        s.speed_mps,
                        std::f64::consts::PI,
                        9.81,
                    )
                    .unwrap()
                })
                .collect();
            let db = build_database_at(&s.hydro_input(), &FrankSections::default(), &om).unwrap();
            if let Some((a, b)) = &prev {
                for j in 0..we.len() {
                    assert_relative_eq!(db.a33[j], a[j], max_relative = 1e-9);
                    assert_relative_eq!(db.b33[j], b[j], max_relative = 1e-9);
                }
            }
            prev = Some((db.a33.clone(), db.b33.clone()));
        }
    }

    /// A∞ strip integrals: present with the Frank sections, absent with the synthetic ones;
    /// Wigley III is fore-aft symmetric about the LCG (∫x a∞ = 0) and its radius of added
    /// inertia lies inside the hull; A33(∞) is below the low-frequency A33.
    #[test]
    fn frank_infinite_frequency_added_mass_is_filled() {
        let s = small_with(0.0, true, 16);
        let db =
            build_database_at(&s.hydro_input(), &FrankSections::default(), &[2.0, 6.0]).unwrap();
        let a = db.a_infinite.expect("a_infinite");
        assert!(a[0] > 0.0 && a[2] > 0.0);
        assert!(a[1].abs() < 1e-9 * a[0] * 3.0);
        assert!(a[2] / a[0] < 1.5 * 1.5);
        assert!(a[0] < db.radiation[0].a0);
        let db =
            build_database_at(&s.hydro_input(), &SyntheticSections::default(), &[2.0]).unwrap();
        assert!(db.a_infinite.is_none());
    }

    #[test]
    fn frank_database_is_identical_for_any_thread_count() {
        let s = small(0.4, false);
        let om = omegas_of_lambda(&s, &[0.7, 1.0, 2.0]);
        let run = |threads: usize| {
            let db = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    build_database_at(&s.hydro_input(), &FrankSections::default(), &om).unwrap()
                });
            serde_json::to_string(&db).unwrap()
        };
        assert_eq!(run(1), run(2));
    }
}

/// `hydro::stf::stf_table` is the crate's STF Table 1; `stf_coefficients` (used by the plant
/// builders via `model::stf`) and the copy still in `design::stability` (its area is owned
/// elsewhere; to be replaced by the canonical one) must give bit-identical coefficients (same
/// formulas, same order of operations), with every term active (transom, speed, both signs
/// of ω_e). The former `model::stf` copy passed this test before it was removed.
#[test]
fn stf_table_copies_agree_bit_for_bit_with_hydro_stf() {
    use ridecontrol::hydro::stf::{stf_coefficients, stf_table};
    use ridecontrol::hydro::StripIntegrals;
    let mut rng = ridecontrol::rng::Rng::new(20_201_970);
    for _ in 0..200 {
        let mut r = |lo: f64, hi: f64| lo + (hi - lo) * rng.uniform();
        let si = StripIntegrals {
            omega_rad_s: r(0.05, 20.0),
            a0: r(1.0, 500.0),
            a1: r(-80.0, 80.0),
            a2: r(10.0, 900.0),
            b0: r(0.0, 700.0),
            b1: r(-90.0, 90.0),
            b2: r(0.0, 1200.0),
            a_transom: r(0.0, 40.0),
            b_transom: r(0.0, 60.0),
        };
        let (u, xa) = (r(0.0, 12.0), r(-2.5, -0.5));
        let t = stf_table(&si, u, si.omega_rad_s, xa);
        let t_neg = stf_table(&si, u, -si.omega_rad_s, xa);
        let c = stf_coefficients(&si, u, xa);
        let d = ridecontrol::design::stability::stf_coefficients(&si, u, xa);
        let t8 = [t.a33, t.a35, t.a53, t.a55, t.b33, t.b35, t.b53, t.b55];
        let n8 = [
            t_neg.a33, t_neg.a35, t_neg.a53, t_neg.a55, t_neg.b33, t_neg.b35, t_neg.b53, t_neg.b55,
        ];
        let c8 = [c.a33, c.a35, c.a53, c.a55, c.b33, c.b35, c.b53, c.b55];
        for k in 0..8 {
            assert_eq!(
                t8[k].to_bits(),
                c8[k].to_bits(),
                "stf_coefficients, entry {k}"
            );
            assert_eq!(t8[k].to_bits(), n8[k].to_bits(), "sign of ω_e, entry {k}");
            assert_eq!(
                t8[k].to_bits(),
                d[k].to_bits(),
                "design::stability, entry {k}"
            );
        }
    }
}

/// The upper tail of the zero-speed radiation grid stops at the first frequency where the
/// strip-integrated damping has decayed to `TAIL_DECAY` of its peak (synthetic sections:
/// `b33 ∝ ω e^{−νT}`: that happens near 25 rad/s, below 4·max ω = 32 rad/s).
#[test]
fn radiation_tail_stops_where_damping_has_decayed() {
    let s = scenario(0.0, 180.0, 0.9);
    let om = omegas_of_lambda(&s, &[1.0, 0.5, 0.25]);
    let hi = om.iter().copied().fold(0.0, f64::max);
    let db = build_database_at(&s.hydro_input(), &SyntheticSections::default(), &om).unwrap();
    let peak = db.radiation.iter().map(|r| r.b0).fold(0.0, f64::max);
    let tail: Vec<_> = db
        .radiation
        .iter()
        .filter(|r| r.omega_rad_s > hi * (1.0 + 1e-9))
        .collect();
    let (last, rest) = tail.split_last().unwrap();
    assert!(last.b0 <= TAIL_DECAY * peak, "{} vs {}", last.b0, peak);
    assert!(rest.iter().all(|r| r.b0 > TAIL_DECAY * peak));
    assert!(last.omega_rad_s < 4.0 * hi * (1.0 - 1e-9));
    // 6 upper-tail points were planned (radiation_frequencies 12), one left unsolved
    assert_eq!(tail.len(), 5);
    let w: Vec<_> = db
        .warnings
        .iter()
        .filter(|w| w.contains("grid stops"))
        .collect();
    assert_eq!(w.len(), 1, "{:?}", db.warnings);
    assert!(
        w[0].contains("decayed") && w[0].contains("; 1 higher tail"),
        "{}",
        w[0]
    );
}

/// Where most sections fail the energy check in the upper tail, the grid stops there (that
/// frequency is dropped, nothing above it is solved).
#[test]
fn radiation_tail_stops_where_panels_no_longer_resolve() {
    let s = scenario(0.0, 180.0, 0.9);
    let om = omegas_of_lambda(&s, &[1.0, 0.5, 0.3]);
    let flagging = SyntheticSections {
        flag_between_rad_s: Some((10.0, 1e9)),
    };
    let db = build_database_at(&s.hydro_input(), &flagging, &om).unwrap();
    let top = db.radiation.last().unwrap().omega_rad_s;
    assert!(top < 10.0, "{top}");
    assert_eq!(
        db.warnings.iter().filter(|w| w.contains("dropped")).count(),
        1,
        "{:?}",
        db.warnings
    );
    let w: Vec<_> = db
        .warnings
        .iter()
        .filter(|w| w.contains("grid stops"))
        .collect();
    assert_eq!(w.len(), 1, "{:?}", db.warnings);
    assert!(w[0].contains("most sections fail"), "{}", w[0]);
}

/// The warnings are summarised by kind: one entry per kind, counting the lines and the
/// distinct (station, frequency) solves, with the wave frequencies of encounter-grid kinds.
#[test]
fn warning_summary_counts_each_kind_once() {
    use ridecontrol::hydro::WarningKind;
    let s = scenario(0.0, 180.0, 0.9);
    let om = [1.0, 2.0, 3.0, 3.5, 4.0, 5.0];
    let band = SyntheticSections {
        flag_between_rad_s: Some((2.5, 3.25)),
    };
    let db = build_database_at(&s.hydro_input(), &band, &om).unwrap();
    let stations = s
        .vessel
        .hull
        .stations(s.hydro.stations, s.hydro.panels_per_side)
        .iter()
        .filter(|st| !st.is_empty())
        .count();
    let kinds: Vec<WarningKind> = db.warning_summary.iter().map(|w| w.kind).collect();
    let mut sorted = kinds.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(kinds, sorted, "one entry per kind, in kind order");
    let total: usize = db.warning_summary.iter().map(|w| w.warnings).sum();
    assert_eq!(total, db.warnings.len(), "{:?}", db.warnings);
    let repaired = db
        .warning_summary
        .iter()
        .find(|w| w.kind == WarningKind::EnergyCheckRepaired)
        .expect("the flagged encounter frequency is repaired");
    // ω = 3 at zero speed: every station flagged once (the same solve is reused by the
    // zero-speed grid, where the frequency is dropped instead: most sections failed)
    assert_eq!(repaired.warnings, 1);
    assert_eq!(repaired.section_solves, stations);
    assert_eq!(repaired.wave_omega_rad_s, Some([3.0, 3.0]));
    assert!(
        repaired
            .message
            .starts_with(&format!("{stations} section solves at 3.00 rad/s")),
        "{}",
        repaired.message
    );
    assert!(db
        .warning_summary
        .iter()
        .any(|w| w.kind == WarningKind::RadiationFrequencyDropped && w.wave_omega_rad_s.is_none()));
    // printed: one line per kind, or every warning with --verbose
    assert_eq!(db.warning_lines(false).len(), db.warning_summary.len());
    assert_eq!(db.warning_lines(true), db.warnings);
    // no zero-speed grid: no radiation warnings, no radiation data
    let mut s0 = s.clone();
    s0.hydro.radiation_frequencies = 0;
    let db0 = build_database_at(&s0.hydro_input(), &band, &om).unwrap();
    assert!(db0.radiation.is_empty());
    assert!(db0
        .warning_summary
        .iter()
        .all(|w| w.kind == WarningKind::EnergyCheckRepaired));
    assert_eq!(db0.a33, db.a33);
}
