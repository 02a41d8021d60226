//! Offsets hulls: a box barge has the exact hydrostatics, and a Wigley hull given as a table
//! of offsets reproduces the parametric one.

use ridecontrol::hull::{DemihullForm, Hull, HullFile, Offsets, OffsetsStation, Wigley};

#[test]
fn box_barge_from_offsets_has_exact_hydrostatics() {
    let st = |x: f64| OffsetsStation {
        x_m: x,
        points_m: vec![[0.0, 0.0], [0.1, 0.0], [0.1, 0.25]],
    };
    let hull = Hull::new(
        "box",
        DemihullForm::Offsets(Offsets {
            draught_m: 0.1,
            stations: vec![st(1.0), st(2.0), st(3.0)],
        }),
        0.5,
    )
    .unwrap();
    assert!((hull.length_m() - 2.0).abs() < 1e-12);
    assert!(hull.has_transom());
    let hs = hull.hydrostatics(1025.0, 9.81);
    // two boxes 2 m × 0.2 m × 0.1 m
    assert!((hs.volume_m3 - 0.08).abs() < 1e-12, "{}", hs.volume_m3);
    assert!((hs.waterplane_area_m2 - 0.8).abs() < 1e-12);
    assert!((hs.lcb_m - 1.0).abs() < 1e-12);
    assert!((hs.zb_m + 0.05).abs() < 1e-12);
    // I_L = 2 hulls · 0.2 · 2³/12, plus the trapezoidal rule's known error on ∫x² b dx over
    // 401 stations (h = 0.005 m): L h² f''/12 with f = b x², b = 0.4 m, L = 2 m
    let h: f64 = 2.0 / 400.0;
    let exact = 2.0 * 0.2 * 8.0 / 12.0 + 2.0 * h * h * (2.0 * 0.4) / 12.0;
    assert!((hs.i_l_m4 - exact).abs() < 1e-12, "{} {exact}", hs.i_l_m4);
}

#[test]
fn wigley_as_offsets_matches_the_parametric_form() {
    let w = Wigley {
        length_m: 3.0,
        beam_m: 0.3,
        draught_m: 0.1875,
        alpha: 0.0,
    };
    let param = Hull::new("w", DemihullForm::Wigley(w.clone()), 0.0).unwrap();
    // 61 stations, 33 points each from the keel (z above baseline) up to 0.05 m above the WL
    let stations: Vec<OffsetsStation> = (0..61)
        .map(|i| {
            let x = 3.0 * i as f64 / 60.0;
            let xi = 2.0 * x / 3.0 - 1.0;
            let e = (1.0 - xi * xi) * (1.0 + 0.2 * xi * xi);
            let points_m = (0..=32)
                .map(|j| {
                    let z = 0.2375 * j as f64 / 32.0;
                    let zeta = (z - 0.1875) / 0.1875;
                    [0.15 * e * (1.0 - zeta * zeta).max(0.0), z]
                })
                .collect();
            OffsetsStation { x_m: x, points_m }
        })
        .collect();
    let file = HullFile {
        name: "w".into(),
        notes: String::new(),
        demihull: DemihullForm::Offsets(Offsets {
            draught_m: 0.1875,
            stations,
        }),
        spacing_m: 0.0,
        mass_kg: None,
        lcg_m: None,
        kyy_m: None,
        froude_scale: None,
    };
    let text = serde_json::to_string(&file).unwrap();
    let back: HullFile = serde_json::from_str(&text).unwrap();
    let off = Hull::new("w", back.demihull, 0.0).unwrap();
    let (a, b) = (
        param.hydrostatics(1000.0, 9.81),
        off.hydrostatics(1000.0, 9.81),
    );
    let rel = |p: f64, q: f64| (p - q).abs() / q.abs();
    assert!(
        rel(b.volume_m3, a.volume_m3) < 2e-3,
        "{} {}",
        b.volume_m3,
        a.volume_m3
    );
    assert!(rel(b.waterplane_area_m2, a.waterplane_area_m2) < 2e-3);
    assert!(rel(b.i_l_m4, a.i_l_m4) < 5e-3);
    assert!((b.lcb_m - 1.5).abs() < 1e-6);
}
