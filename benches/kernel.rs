//! Criterion micro-benchmarks of the wave-bank kernels (`src/sim/kernel.rs`, compiled into
//! this bench from its source file, since the module is private to the crate): one time
//! block of `recur_block` (16 steps: divide by 16 for the time per step) on 200 components
//! with M = 1, 2, 3, 4, 6, 8 tracked channels, the anchor update of a block
//! (`block_anchor_200`), `recur_eval` of one channel at offsets 0, 8 and 15, `rotate` alone,
//! `re_dot`, and the plant update `x ← Φ x + Γ u` of a 14-state plant, at the level chosen
//! at run time (`dispatch/…`). Run: `cargo bench --bench kernel`.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use ridecontrol::rng::Rng;
use std::hint::black_box;

#[allow(dead_code)]
#[path = "../src/sim/kernel.rs"]
mod kernel;

const COMPONENTS: usize = 200;

/// Unit phasors and rotations of `n` components (padded), and `m` channels of coefficients.
/// All arrays 64-byte aligned, as the stepper's banks hold them.
struct Data {
    pr: kernel::AlignedVec,
    pi: kernel::AlignedVec,
    rr: kernel::AlignedVec,
    ri: kernel::AlignedVec,
    qr: kernel::AlignedVec,
    qi: kernel::AlignedVec,
    tc: kernel::AlignedVec,
    ch_re: Vec<kernel::AlignedVec>,
    ch_im: Vec<kernel::AlignedVec>,
}

impl Data {
    fn anchors(&self) -> [&[f64]; 4] {
        [&self.pr, &self.pi, &self.qr, &self.qi]
    }
}

fn data(n: usize, m: usize, seed: u64) -> Data {
    let np = kernel::padded(n);
    let mut rng = Rng::new(seed);
    let mut d = Data {
        pr: kernel::AlignedVec::zeros(np),
        pi: kernel::AlignedVec::zeros(np),
        rr: kernel::AlignedVec::zeros(np),
        ri: kernel::AlignedVec::zeros(np),
        qr: kernel::AlignedVec::zeros(np),
        qi: kernel::AlignedVec::zeros(np),
        tc: kernel::AlignedVec::zeros(np),
        ch_re: vec![kernel::AlignedVec::zeros(np); m],
        ch_im: vec![kernel::AlignedVec::zeros(np); m],
    };
    for i in 0..n {
        let (a, w) = (
            rng.uniform_in(0.0, std::f64::consts::TAU),
            rng.uniform_in(0.001, 0.03),
        );
        (d.pr[i], d.pi[i]) = (a.cos(), a.sin());
        (d.rr[i], d.ri[i]) = (w.cos(), w.sin());
        (d.qr[i], d.qi[i]) = ((a + w).cos(), (a + w).sin());
        d.tc[i] = 2.0 * w.cos();
        for c in 0..m {
            d.ch_re[c][i] = rng.normal();
            d.ch_im[c][i] = rng.normal();
        }
    }
    d
}

fn packed(d: &Data) -> (kernel::AlignedVec, kernel::AlignedVec) {
    let re: Vec<&[f64]> = d.ch_re.iter().map(|v| &v[..]).collect();
    let im: Vec<&[f64]> = d.ch_im.iter().map(|v| &v[..]).collect();
    (kernel::pack(&re).into(), kernel::pack(&im).into())
}

/// The kernels through their run-time dispatch (the API the stepper calls).
fn bench_dispatch(c: &mut Criterion) {
    let mut g = c.benchmark_group("dispatch");
    // One time block of 16 steps: time per step = time / 16.
    for m in [1usize, 2, 3, 4, 6, 8] {
        let d = data(COMPONENTS, m, 7);
        let (kre, kim) = packed(&d);
        let mut out = vec![0.0; kernel::BLOCK * m];
        g.bench_function(format!("recur_block_200_m{m}"), |b| {
            b.iter(|| {
                kernel::recur_block(d.pr.len(), d.anchors(), &d.tc, &kre, &kim, &mut out);
                black_box(&out);
            })
        });
    }
    // What the bank does at every block start besides `recur_block`: p ← p e^{iω16h},
    // q ← p e^{iωh}.
    let mut d = data(COMPONENTS, 1, 8);
    g.bench_function("block_anchor_200", |b| {
        b.iter(|| {
            kernel::rotate(&mut d.pr, &mut d.pi, &d.rr, &d.ri);
            d.qr.copy_from_slice(&d.pr);
            d.qi.copy_from_slice(&d.pi);
            kernel::rotate(&mut d.qr, &mut d.qi, &d.rr, &d.ri);
            black_box(&d.qr);
        })
    });
    let d = data(COMPONENTS, 1, 8);
    for k in [0usize, 8, 15] {
        g.bench_function(format!("recur_eval_200_k{k}"), |b| {
            b.iter(|| {
                black_box(kernel::recur_eval(
                    black_box(&d.ch_re[0]),
                    &d.ch_im[0],
                    d.anchors(),
                    &d.tc,
                    k,
                ))
            })
        });
    }
    let mut d = data(COMPONENTS, 1, 8);
    g.bench_function("rotate_200", |b| {
        b.iter(|| {
            kernel::rotate(&mut d.pr, &mut d.pi, &d.rr, &d.ri);
            black_box(&d.pr);
        })
    });
    g.bench_function("re_dot_200", |b| {
        b.iter(|| {
            black_box(kernel::re_dot(
                black_box(&d.ch_re[0]),
                &d.ch_im[0],
                &d.pr,
                &d.pi,
            ))
        })
    });
    g.finish();
}

/// Every implementation this machine supports, side by side (`isa/<Isa>/…`), and the plant
/// update of a 14-state plant (the fluid-memory plant's size) against the column-AXPY loop the
/// stepper used before (`plant_update_14/column_axpy_old`).
fn bench_isa(c: &mut Criterion) {
    let mut g = c.benchmark_group("isa");
    for isa in kernel::Isa::ALL {
        if !kernel::supported(isa) {
            continue;
        }
        for m in [1usize, 2, 4, 6, 8] {
            let d = data(COMPONENTS, m, 7);
            let (kre, kim) = packed(&d);
            let mut out = vec![0.0; kernel::BLOCK * m];
            g.bench_function(format!("{isa:?}/recur_block_200_m{m}"), |b| {
                b.iter(|| {
                    kernel::recur_block_on(
                        isa,
                        d.pr.len(),
                        d.anchors(),
                        &d.tc,
                        &kre,
                        &kim,
                        &mut out,
                    );
                    black_box(&out);
                })
            });
        }
        let d = data(COMPONENTS, 1, 8);
        g.bench_function(format!("{isa:?}/recur_eval_200_k8"), |b| {
            b.iter(|| {
                black_box(kernel::recur_eval_on(
                    isa,
                    black_box(&d.ch_re[0]),
                    &d.ch_im[0],
                    d.anchors(),
                    &d.tc,
                    8,
                ))
            })
        });
        let mut d = data(COMPONENTS, 1, 8);
        g.bench_function(format!("{isa:?}/rotate_200"), |b| {
            b.iter(|| {
                kernel::rotate_on(isa, &mut d.pr, &mut d.pi, &d.rr, &d.ri);
                black_box(&d.pr);
            })
        });
        g.bench_function(format!("{isa:?}/re_dot_200"), |b| {
            b.iter(|| {
                black_box(kernel::re_dot_on(
                    isa,
                    black_box(&d.ch_re[0]),
                    &d.ch_im[0],
                    &d.pr,
                    &d.pi,
                ))
            })
        });
    }
    g.finish();

    let n = 14;
    let mut rng = Rng::new(9);
    // A contraction, so that repeated updates stay finite.
    let phi: Vec<f64> = (0..n * n)
        .map(|_| rng.uniform_in(-1.0, 1.0) / n as f64)
        .collect();
    let gamma: Vec<f64> = (0..2 * n).map(|_| rng.normal()).collect();
    let (pp, pg) = (kernel::pad_columns(&phi, n), kernel::pad_columns(&gamma, n));
    let u = [0.3, -0.2];
    let mut g = c.benchmark_group("plant_update_14");
    let (mut x, mut s) = (vec![0.1; n], vec![0.0; n]);
    g.bench_function("column_axpy_old", |b| {
        b.iter(|| {
            let (g0, g1) = gamma.split_at(n);
            for ((o, a), b) in s.iter_mut().zip(g0).zip(g1) {
                *o = a * u[0] + b * u[1];
            }
            for (col, &xj) in phi.chunks_exact(n).zip(&x) {
                for (o, a) in s.iter_mut().zip(col) {
                    *o += a * xj;
                }
            }
            std::mem::swap(&mut x, &mut s);
            black_box(&x);
        })
    });
    for isa in kernel::Isa::ALL {
        if !kernel::supported(isa) {
            continue;
        }
        g.bench_function(format!("{isa:?}"), |b| {
            b.iter(|| {
                kernel::plant_update_on(isa, &pp, &pg, &x, u, &mut s);
                std::mem::swap(&mut x, &mut s);
                black_box(&x);
            })
        });
    }
    g.finish();
}

/// The exact stepper's per-step linear algebra on a 30-state plant (the WPC fluid-memory
/// plant's size) with 6 tracked output rows (`plant_step_30/…`): the dense update
/// `x ← Φ x + Γ u` plus 6 dot products of length 30 and the squared norm (what the dense form
/// costs per step) against the modal update with the rows and the norm fused in
/// (`modal/<Isa>`).
fn bench_plant_step(c: &mut Criterion) {
    let n = 30;
    let m = 6;
    let np = kernel::padded(n);
    let mut rng = Rng::new(11);
    let phi: Vec<f64> = (0..n * n)
        .map(|_| rng.uniform_in(-1.0, 1.0) / n as f64)
        .collect();
    let gamma: Vec<f64> = (0..2 * n).map(|_| rng.normal()).collect();
    let (pp, pg) = (kernel::pad_columns(&phi, n), kernel::pad_columns(&gamma, n));
    let rows: Vec<f64> = (0..m * n).map(|_| rng.normal()).collect();
    let u = [0.3, -0.2];
    let mut g = c.benchmark_group("plant_step_30");
    let (mut x, mut s) = (vec![0.1; n], vec![0.0; n]);
    let mut cx = vec![0.0; m];
    g.bench_function("dense", |b| {
        b.iter(|| {
            kernel::plant_update(&pp, &pg, &x, u, &mut s);
            std::mem::swap(&mut x, &mut s);
            for (o, r) in cx.iter_mut().zip(rows.chunks_exact(n)) {
                *o = r.iter().zip(&x).map(|(a, b)| a * b).sum();
            }
            black_box(&cx);
            black_box(x.iter().map(|v| v * v).sum::<f64>())
        })
    });
    // |a| < 1 so that repeated updates stay finite.
    let mut coef = kernel::AlignedVec::zeros(4 * np);
    for k in 0..4 {
        for i in 0..n {
            coef[k * np + i] = if k < 2 {
                0.5 * rng.uniform_in(-1.0, 1.0)
            } else {
                rng.normal()
            };
        }
    }
    let mut crow = kernel::AlignedVec::zeros(m * np);
    for j in 0..m {
        for i in 0..n {
            crow[j * np + i] = rng.normal();
        }
    }
    for isa in kernel::Isa::ALL {
        if !kernel::supported(isa) {
            continue;
        }
        let mut z = vec![0.1; np];
        for v in &mut z[n..] {
            *v = 0.0;
        }
        g.bench_function(format!("modal/{isa:?}"), |b| {
            b.iter(|| black_box(kernel::modal_step_on(isa, &coef, &mut z, u, &crow, &mut cx)))
        });
    }
    g.finish();
}

/// Set-up of the main closed-loop run (`scenarios/wpc_sea_state5_rcs.json`, 30-state fluid-memory
/// plant with the surfaces' terms, 200 components, 20 s ramp: 200 plain + 600 ramp
/// sinusoids): `Simulation::new` as each `wpc_rcs_1200s` iteration of `benches/sim.rs` calls it, and the exact stepper
/// alone in its modal and its dense form (`setup_wpc_rcs/…`). The strip-theory database and
/// the fit are built once, untimed.
fn bench_setup(c: &mut Criterion) {
    use ridecontrol::scenario::run::{prepare_run, PlantChoice, RunSettings};
    use ridecontrol::sim::{ExactStepper, Simulation};
    let (file, scenario) = common::bundled_scenario("wpc_sea_state5_rcs.json", |_| {});
    let db = ridecontrol::hydro::database(&scenario.hydro_input()).expect("database");
    let mut run = RunSettings::new(&file, &scenario).expect("run settings");
    run.plant = PlantChoice::FluidMemory;
    let prepared = prepare_run(&db, &run, None, false).expect("prepared run");
    let (plant, waves, cfg) = (&prepared.plant, &prepared.waves, &prepared.sim);
    let mut g = c.benchmark_group("setup_wpc_rcs");
    g.bench_function("simulation_new", |b| {
        b.iter(|| {
            black_box(Simulation::new(plant.clone(), waves, cfg.clone()).expect("sim"));
        })
    });
    g.bench_function("exact_stepper_modal", |b| {
        b.iter(|| {
            black_box(ExactStepper::new(plant, cfg.dt_s, waves, cfg.ramp_s, &[]).expect("stepper"))
        })
    });
    g.bench_function("exact_stepper_dense", |b| {
        b.iter(|| {
            black_box(
                ExactStepper::new_dense(plant, cfg.dt_s, waves, cfg.ramp_s, &[]).expect("stepper"),
            )
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    bench_dispatch,
    bench_isa,
    bench_plant_step,
    bench_setup
);
criterion_main!(benches);
