//! Wigley III at Fn 0.4 against the matched 2.5-D BIEM of Ma, Duan & Song (2005), an
//! independent 2.5-D method (data and citation: `tests/data/ma2005/README.md`): the same
//! theory solved differently (transient Green function outside a Rankine inner domain), so
//! agreement checks the implementation, not the theory. Tolerances of highspeed.md §7.7.

use ridecontrol::hull::{DemihullForm, Hull, Wigley};
use ridecontrol::hydro::highspeed::{HighSpeedInput, HighSpeedSettings, HighSpeedSolver};
use std::f64::consts::PI;

const G: f64 = 9.81;
const L: f64 = 3.0;
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn validate_ma2005_wigley3_fn04() {
    let hull = Hull::new(
        "Wigley III",
        DemihullForm::Wigley(Wigley {
            length_m: 3.0,
            beam_m: 0.3,
            draught_m: 0.1875,
            alpha: 0.0,
        }),
        0.0,
    )
    .unwrap();
    let rv = 1000.0 * hull.hydrostatics(1000.0, G).volume_m3;
    let input = HighSpeedInput {
        hull: &hull,
        lcg_m: 1.5,
        speed_mps: 0.4 * (G * L).sqrt(),
        heading_rad: PI,
        rho_kg_m3: 1000.0,
        g_m_s2: G,
    };
    let s = HighSpeedSolver::new(&input, &HighSpeedSettings::default()).unwrap();
    let text =
        std::fs::read_to_string(format!("{ROOT}/tests/data/ma2005/wigley3_fn04.csv")).unwrap();
    let sc = (L / G).sqrt();
    let names = ["a33", "b33", "a53", "b53", "a35", "b35", "a55", "b55"];
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let v: Vec<Option<f64>> = line.split(',').map(|x| x.parse().ok()).collect();
        let wp = v[0].unwrap();
        let c = &s.radiation(&[wp / sc]).unwrap()[0];
        let calc = [
            c.a33 / rv,
            c.b33 / rv * sc,
            c.a53 / (rv * L),
            c.b53 / (rv * L) * sc,
            c.a35 / (rv * L),
            c.b35 / (rv * L) * sc,
            c.a55 / (rv * L * L),
            c.b55 / (rv * L * L) * sc,
        ];
        for (k, name) in names.iter().enumerate() {
            let Some(ma) = v[k + 1] else { continue };
            let err = (calc[k] - ma) / ma.abs();
            println!(
                "omega' {wp}: {name} 2.5-D {:.4}  Ma 2005 {ma:.4}  ({:+.1} %)",
                calc[k],
                100.0 * err
            );
            let tol = match *name {
                "a33" | "b33" | "a55" => Some(0.15),
                "b55" => None,
                _ => Some(0.30),
            };
            if let Some(t) = tol {
                assert!(err.abs() <= t, "{name} at {wp}: {:.4} vs {ma}", calc[k]);
            }
        }
    }
}
