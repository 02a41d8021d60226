//! Criterion benchmarks of the 2.5-D (high-speed) provider, default resolution, construction
//! (every station's cross-plane system factorised) plus the database (radiation, excitation,
//! restoring):
//!
//! - `delft372_fn045_60f`: DELFT 372 catamaran (`scenarios/hulls/delft372.json`) at Fn 0.45,
//!   head seas, 60 wave frequencies (λ/L 0.3-6, i.e. 60 encounter frequencies; 159 march
//!   steps, the slower of the two validation speeds), with the at-speed radiation grid of
//!   the fluid-memory fit (48 tail frequencies, the default `radiation_frequencies`);
//! - `wpc_sea_state5_rcs`: the WPC model of `scenarios/wpc_sea_state5_rcs.json` at its speed
//!   (3.7 m/s) and its 48 wave frequencies (as the strip build uses them), tables only;
//! - `wpc_sea_state5_rcs_as_run`: the same scenario's database exactly as `ridecontrol run`
//!   builds it (`LoadedScenario::build_database`: `hydro.method` "auto" resolves to 2.5-D,
//!   with the at-speed grid).
//!
//! `cargo bench --bench highspeed`.

use criterion::{criterion_group, criterion_main, Criterion};
use ridecontrol::hull::{Hull, HullFile};
use ridecontrol::hydro::highspeed::{HighSpeedInput, HighSpeedSettings, HighSpeedSolver};
use ridecontrol::scenario::{Scenario, ScenarioFile};
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Duration;

fn dir() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios").to_string()
}

fn delft372() -> Hull {
    let hf: HullFile = serde_json::from_str(
        &std::fs::read_to_string(format!("{}/hulls/delft372.json", dir())).unwrap(),
    )
    .unwrap();
    Hull::new(hf.name, hf.demihull, hf.spacing_m).unwrap()
}

fn wpc() -> Scenario {
    let f: ScenarioFile = serde_json::from_str(
        &std::fs::read_to_string(format!("{}/wpc_sea_state5_rcs.json", dir())).unwrap(),
    )
    .unwrap();
    let hull: HullFile = serde_json::from_str(
        &std::fs::read_to_string(format!("{}/hulls/wpc_model.json", dir())).unwrap(),
    )
    .unwrap();
    Scenario::new(&f, Some(&hull)).unwrap()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("highspeed_database");
    g.sample_size(10).measurement_time(Duration::from_secs(30));

    let hull = delft372();
    let (g0, l) = (9.81, 3.0);
    let omegas: Vec<f64> = (0..60)
        .map(|i| {
            let lam = 0.3 * (20.0_f64).powf(i as f64 / 59.0) * l;
            (2.0 * PI * g0 / lam).sqrt()
        })
        .collect();
    let input = HighSpeedInput {
        hull: &hull,
        lcg_m: 1.41,
        speed_mps: 0.45 * (g0 * l).sqrt(),
        heading_rad: PI,
        rho_kg_m3: 1000.0,
        g_m_s2: g0,
    };
    g.bench_function("delft372_fn045_60f", |b| {
        b.iter(|| {
            let s = HighSpeedSolver::new(&input, &HighSpeedSettings::default()).unwrap();
            black_box(
                s.database_for_fit("DELFT 372", 87.07, 53.245, &omegas, 48)
                    .unwrap(),
            )
        })
    });

    let sc = wpc();
    let v = &sc.vessel;
    let input = HighSpeedInput {
        hull: &v.hull,
        lcg_m: v.lcg_m,
        speed_mps: sc.speed_mps,
        heading_rad: sc.heading_rad,
        rho_kg_m3: sc.water.rho_kg_m3,
        g_m_s2: sc.water.g_m_s2,
    };
    let i55 = v.mass_kg * v.kyy_m * v.kyy_m;
    g.bench_function("wpc_sea_state5_rcs", |b| {
        b.iter(|| {
            let s = HighSpeedSolver::new(&input, &HighSpeedSettings::default()).unwrap();
            black_box(
                s.database(&sc.name, v.mass_kg, i55, &sc.hydro.omegas_rad_s)
                    .unwrap(),
            )
        })
    });
    let loaded = ridecontrol::scenario::load::LoadedScenario::from_path(
        format!("{}/wpc_sea_state5_rcs.json", dir()).as_ref(),
    )
    .unwrap();
    assert_eq!(
        loaded.scenario.method,
        ridecontrol::hydro::HydroMethod::HighSpeed
    );
    g.bench_function("wpc_sea_state5_rcs_as_run", |b| {
        b.iter(|| black_box(loaded.build_database().unwrap()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
