//! Bitwise equality of every implementation of the wave-bank and plant-update kernels
//! (`src/sim/kernel.rs`, compiled into this test from its source file since the module is
//! private to the crate): baseline, AVX2 and AVX-512 give the same bits on random inputs, for
//! every channel count M = 0..=9 and component counts that are and are not multiples of 8;
//! the fused kernel equals rotate-then-dot, and the time-blocked kernel equals that step by
//! step; the plant update equals the column-AXPY loop it
//! replaced; known answers against plain sums.

#[allow(dead_code)]
#[path = "../src/sim/kernel.rs"]
mod kernel;

use kernel::Isa;
use ridecontrol::rng::Rng;

/// Values spread over six decades with both signs, so a different rounding order shows.
fn values(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n)
        .map(|_| rng.normal() * 10f64.powf(rng.uniform_in(-3.0, 3.0)))
        .collect()
}

/// Unit phasors and rotations of `n` components, zero-padded to a multiple of 8.
fn phasors(rng: &mut Rng, n: usize) -> [Vec<f64>; 4] {
    let np = kernel::padded(n);
    let [mut pr, mut pi, mut rr, mut ri] =
        [vec![0.0; np], vec![0.0; np], vec![0.0; np], vec![0.0; np]];
    for i in 0..n {
        let (a, w) = (rng.uniform_in(0.0, 6.3), rng.uniform_in(-0.3, 0.3));
        (pr[i], pi[i], rr[i], ri[i]) = (a.cos(), a.sin(), w.cos(), w.sin());
    }
    [pr, pi, rr, ri]
}

fn padded_values(rng: &mut Rng, n: usize) -> Vec<f64> {
    let mut v = values(rng, n);
    v.resize(kernel::padded(n), 0.0);
    v
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// The implementations this machine runs; on x86-64 the detection must agree with the CPU's
/// flags, so that the AVX paths are really exercised where they exist.
fn isas() -> Vec<Isa> {
    #[cfg(target_arch = "x86_64")]
    {
        assert_eq!(
            kernel::supported(Isa::Avx512),
            std::arch::is_x86_feature_detected!("avx512f")
        );
        assert_eq!(
            kernel::supported(Isa::Avx2),
            std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
                || kernel::supported(Isa::Avx512)
        );
    }
    let v: Vec<Isa> = Isa::ALL
        .into_iter()
        .filter(|&i| kernel::supported(i))
        .collect();
    eprintln!(
        "kernel implementations tested: {v:?}, active {:?}",
        kernel::active_isa()
    );
    assert_eq!(kernel::active_isa(), *v.last().expect("baseline"));
    v
}

const COUNTS: [usize; 9] = [1, 5, 8, 13, 16, 31, 200, 203, 600];

#[test]
fn advance_eval_is_bitwise_equal_on_every_isa_and_equals_rotate_then_dot() {
    let isas = isas();
    let mut rng = Rng::new(31);
    for &n in &COUNTS {
        for m in 0..=9usize {
            let [pr, pi, rr, ri] = phasors(&mut rng, n);
            let chans: Vec<(Vec<f64>, Vec<f64>)> = (0..m)
                .map(|_| (padded_values(&mut rng, n), padded_values(&mut rng, n)))
                .collect();
            // At most 8 channels are packed; m = 9 checks that a longer `out` gets 8 values.
            let re: Vec<&[f64]> = chans.iter().take(8).map(|c| c.0.as_slice()).collect();
            let im: Vec<&[f64]> = chans.iter().take(8).map(|c| c.1.as_slice()).collect();
            let (kre, kim) = (kernel::pack(&re), kernel::pack(&im));
            // Reference: baseline rotate, then baseline re_dot per channel (at most 8).
            let (mut br, mut bi) = (pr.clone(), pi.clone());
            kernel::rotate_on(Isa::Baseline, &mut br, &mut bi, &rr, &ri);
            let want: Vec<f64> = chans
                .iter()
                .take(8)
                .map(|c| kernel::re_dot_on(Isa::Baseline, &c.0, &c.1, &br, &bi))
                .collect();
            for &isa in &isas {
                let (mut ar, mut ai) = (pr.clone(), pi.clone());
                let mut out = vec![f64::NAN; m];
                kernel::advance_eval_on(isa, &mut ar, &mut ai, &rr, &ri, &kre, &kim, &mut out);
                assert_eq!(bits(&ar), bits(&br), "{isa:?} n {n} m {m}: re phasors");
                assert_eq!(bits(&ai), bits(&bi), "{isa:?} n {n} m {m}: im phasors");
                assert_eq!(bits(&out[..m.min(8)]), bits(&want), "{isa:?} n {n} m {m}");
                if m > 8 {
                    assert!(out[8].is_nan(), "only 8 channels are written");
                }
                for (c, w) in chans.iter().zip(&want) {
                    let d = kernel::re_dot_on(isa, &c.0, &c.1, &br, &bi);
                    assert_eq!(d.to_bits(), w.to_bits(), "{isa:?} re_dot n {n}");
                }
            }
            // The dispatching entry points are one of the above.
            let (mut dr, mut di) = (pr.clone(), pi.clone());
            let mut out = vec![0.0; m];
            kernel::advance_eval(&mut dr, &mut di, &rr, &ri, &kre, &kim, &mut out);
            assert_eq!(bits(&out[..m.min(8)]), bits(&want));
            assert_eq!(bits(&dr), bits(&br));
        }
    }
}

/// The time-blocked kernel equals the step-by-step reference (rotate, then `re_dot` per
/// channel) for every slot count (the bank's `block_steps(m)` and the sub-block remainders
/// around it), every channel count 0..=8 and component counts 8..600, on every ISA; two
/// blocks in a row, the second starting from the last slot of the first.
#[test]
fn advance_block_equals_step_by_step_rotation_and_re_dot_on_every_isa() {
    let isas = isas();
    let mut rng = Rng::new(35);
    for &n in &COUNTS {
        let ncp = kernel::padded(n);
        for m in 0..=8usize {
            let [pr, pi, rr, ri] = phasors(&mut rng, n);
            let chans: Vec<(Vec<f64>, Vec<f64>)> = (0..m)
                .map(|_| (padded_values(&mut rng, n), padded_values(&mut rng, n)))
                .collect();
            let re: Vec<&[f64]> = chans.iter().map(|c| c.0.as_slice()).collect();
            let im: Vec<&[f64]> = chans.iter().map(|c| c.1.as_slice()).collect();
            let (kre, kim) = (kernel::pack(&re), kernel::pack(&im));
            let mut slot_counts = vec![1usize, 2, 3, 5, 9];
            slot_counts.push(kernel::block_steps(m));
            for &steps in &slot_counts {
                // Reference: 2 × steps single steps from (pr, pi).
                let (mut br, mut bi) = (pr.clone(), pi.clone());
                let mut want_p = Vec::new();
                let mut want_v = Vec::new();
                for _ in 0..2 * steps {
                    kernel::rotate_on(Isa::Baseline, &mut br, &mut bi, &rr, &ri);
                    want_p.push((bits(&br), bits(&bi)));
                    want_v.push(
                        chans
                            .iter()
                            .map(|c| kernel::re_dot_on(Isa::Baseline, &c.0, &c.1, &br, &bi))
                            .collect::<Vec<f64>>(),
                    );
                }
                for &isa in &isas {
                    let mut sr = vec![f64::NAN; steps * ncp];
                    let mut si = vec![f64::NAN; steps * ncp];
                    sr[(steps - 1) * ncp..].copy_from_slice(&pr);
                    si[(steps - 1) * ncp..].copy_from_slice(&pi);
                    for blk in 0..2 {
                        let mut out = vec![f64::NAN; steps * m];
                        kernel::advance_block_on(
                            isa, steps, ncp, &mut sr, &mut si, &rr, &ri, &kre, &kim, &mut out,
                        );
                        for j in 0..steps {
                            let w = blk * steps + j;
                            let what = format!("{isa:?} n {n} m {m} steps {steps} step {w}");
                            let slot = j * ncp..(j + 1) * ncp;
                            assert_eq!(bits(&sr[slot.clone()]), want_p[w].0, "{what}: re");
                            assert_eq!(bits(&si[slot]), want_p[w].1, "{what}: im");
                            assert_eq!(bits(&out[j * m..(j + 1) * m]), bits(&want_v[w]), "{what}");
                        }
                    }
                }
            }
        }
    }
    // The dispatching entry point is one of the above.
    let [pr, pi, rr, ri] = phasors(&mut rng, 203);
    let ch = padded_values(&mut rng, 203);
    let (mut ar, mut ai) = (pr.clone(), pi.clone());
    let (mut br, mut bi) = (pr.clone(), pi.clone());
    let (mut x, mut y) = ([0.0; 1], [0.0; 1]);
    kernel::advance_block(1, 208, &mut ar, &mut ai, &rr, &ri, &ch, &ch, &mut x);
    kernel::advance_block_on(
        Isa::Baseline,
        1,
        208,
        &mut br,
        &mut bi,
        &rr,
        &ri,
        &ch,
        &ch,
        &mut y,
    );
    assert_eq!((bits(&ar), x[0].to_bits()), (bits(&br), y[0].to_bits()));
}

#[test]
fn rotate_is_bitwise_equal_on_every_isa_including_unpadded_tails() {
    let isas = isas();
    let mut rng = Rng::new(32);
    for n in [0usize, 1, 3, 7, 8, 9, 12, 15, 16, 17, 199, 200, 203] {
        // Unpadded slices: the tail is rotated too, by every implementation.
        let pr = values(&mut rng, n);
        let pi = values(&mut rng, n);
        let rr = values(&mut rng, n);
        let ri = values(&mut rng, n);
        let (mut wr, mut wi) = (pr.clone(), pi.clone());
        kernel::rotate_on(Isa::Baseline, &mut wr, &mut wi, &rr, &ri);
        for i in 0..n {
            let (x, y, c, d) = (pr[i], pi[i], rr[i], ri[i]);
            assert_eq!(wr[i].to_bits(), x.mul_add(c, -(y * d)).to_bits());
            assert_eq!(wi[i].to_bits(), x.mul_add(d, y * c).to_bits());
        }
        for &isa in &isas {
            let (mut ar, mut ai) = (pr.clone(), pi.clone());
            kernel::rotate_on(isa, &mut ar, &mut ai, &rr, &ri);
            assert_eq!(bits(&ar), bits(&wr), "{isa:?} n {n}");
            assert_eq!(bits(&ai), bits(&wi), "{isa:?} n {n}");
        }
    }
}

#[test]
fn re_dot_follows_the_documented_order_and_the_bit_test_discriminates() {
    let isas = isas();
    let mut rng = Rng::new(33);
    let mut unfused_differs = 0;
    for _ in 0..50 {
        let n = 200;
        let (cr, ci, pr, pi) = (
            values(&mut rng, n),
            values(&mut rng, n),
            values(&mut rng, n),
            values(&mut rng, n),
        );
        // The documented order, written out.
        let mut acc = [0.0f64; 8];
        let mut plain = [0.0f64; 8];
        for i in 0..n {
            let l = i % 8;
            acc[l] = cr[i].mul_add(pr[i], acc[l]);
            acc[l] = (-ci[i]).mul_add(pi[i], acc[l]);
            plain[l] = plain[l] + cr[i] * pr[i] - ci[i] * pi[i];
        }
        let comb = |a: &[f64; 8]| ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
        let want = comb(&acc);
        for &isa in &isas {
            assert_eq!(
                kernel::re_dot_on(isa, &cr, &ci, &pr, &pi).to_bits(),
                want.to_bits()
            );
        }
        if comb(&plain).to_bits() != want.to_bits() {
            unfused_differs += 1;
        }
        let direct: f64 = (0..n).map(|i| cr[i] * pr[i] - ci[i] * pi[i]).sum();
        let scale: f64 = (0..n)
            .map(|i| (cr[i] * pr[i]).abs() + (ci[i] * pi[i]).abs())
            .sum();
        approx::assert_relative_eq!(want, direct, epsilon = 1e-13 * scale);
    }
    // Inputs over six decades: unfused products give other bits in about half of the draws
    // (23 of 50 with this seed), so the bitwise assertions would catch a changed order.
    assert!(unfused_differs > 10, "only {unfused_differs} of 50 differ");
}

/// The plant update as the stepper wrote it before the kernel (column AXPYs on unpadded
/// column-major Φ, Γ): the bits the kernel must keep.
fn column_axpy(phi: &[f64], gamma: &[f64], x: &[f64], u: [f64; 2], n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n];
    let (g0, g1) = gamma.split_at(n);
    for ((o, a), b) in out.iter_mut().zip(g0).zip(g1) {
        *o = a * u[0] + b * u[1];
    }
    for (col, &xj) in phi.chunks_exact(n).zip(x) {
        for (o, a) in out.iter_mut().zip(col) {
            *o += a * xj;
        }
    }
    out
}

#[test]
fn plant_update_keeps_the_column_axpy_bits_on_every_isa() {
    let isas = isas();
    let mut rng = Rng::new(34);
    for n in (1..=41).chain([64, 70]) {
        for _ in 0..3 {
            let phi = values(&mut rng, n * n);
            let gamma = values(&mut rng, 2 * n);
            let x = values(&mut rng, n);
            let u = [rng.normal() * 1e4, rng.normal() * 1e5];
            let want = column_axpy(&phi, &gamma, &x, u, n);
            let (pp, pg) = (kernel::pad_columns(&phi, n), kernel::pad_columns(&gamma, n));
            assert_eq!(pp.len(), n * kernel::padded(n));
            for &isa in &isas {
                let mut out = vec![f64::NAN; n];
                kernel::plant_update_on(isa, &pp, &pg, &x, u, &mut out);
                assert_eq!(bits(&out), bits(&want), "{isa:?} n {n}");
            }
            let mut out = vec![0.0; n];
            kernel::plant_update(&pp, &pg, &x, u, &mut out);
            assert_eq!(bits(&out), bits(&want));
            // Known answer: Φ x + Γ u by nalgebra.
            let m = nalgebra::DMatrix::from_column_slice(n, n, &phi);
            let g = nalgebra::DMatrix::from_column_slice(n, 2, &gamma);
            let r = &m * nalgebra::DVector::from_column_slice(&x)
                + &g * nalgebra::DVector::from_column_slice(&u);
            for i in 0..n {
                let scale: f64 = (0..n).map(|j| (phi[j * n + i] * x[j]).abs()).sum::<f64>()
                    + (gamma[i] * u[0]).abs()
                    + (gamma[n + i] * u[1]).abs();
                approx::assert_abs_diff_eq!(out[i], r[i], epsilon = 1e-13 * scale);
            }
        }
    }
}

#[test]
fn plant_update_and_pack_layouts() {
    // pad_columns: columns of 3 rows padded to 8 with zeros.
    let m = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let p = kernel::pad_columns(&m, 3);
    assert_eq!(p.len(), 16);
    assert_eq!(&p[..3], &[1.0, 2.0, 3.0]);
    assert_eq!(&p[8..11], &[4.0, 5.0, 6.0]);
    assert!(p[3..8].iter().chain(&p[11..]).all(|&v| v == 0.0));
    // pack: block b, channel c at (b M + c) 8.
    let a: Vec<f64> = (0..16).map(|i| i as f64).collect();
    let b: Vec<f64> = (0..16).map(|i| 100.0 + i as f64).collect();
    let k = kernel::pack(&[&a, &b]);
    assert_eq!(&k[..8], &a[..8]);
    assert_eq!(&k[8..16], &b[..8]);
    assert_eq!(&k[16..24], &a[8..]);
    assert_eq!(&k[24..], &b[8..]);
}

#[test]
fn aligned_vec_starts_on_a_cache_line_and_derefs_to_its_length() {
    for len in [0usize, 1, 7, 8, 9, 200, 4803] {
        let v: Vec<f64> = (0..len).map(|i| i as f64 * 0.5).collect();
        let mut a = kernel::AlignedVec::from(v.as_slice());
        assert_eq!(a.len(), len);
        assert_eq!(&a[..], &v[..]);
        if len > 0 {
            assert_eq!(a.as_ptr() as usize % 64, 0, "len {len}");
        }
        a.iter_mut().for_each(|x| *x += 1.0);
        let b = a.clone();
        if len > 0 {
            assert_eq!(b.as_ptr() as usize % 64, 0, "clone, len {len}");
        }
        assert!(b.iter().zip(&v).all(|(x, y)| (x - y - 1.0).abs() < 1e-15));
        let z = kernel::AlignedVec::zeros(len);
        assert!(z.len() == len && z.iter().all(|x| x.to_bits() == 0));
    }
}

#[test]
fn aligned_vec_extends_in_place_and_stays_aligned() {
    for (a_len, b_len) in [(0usize, 5usize), (8, 8), (200, 200), (3, 13)] {
        let a: Vec<f64> = (0..a_len).map(|i| i as f64).collect();
        let b: Vec<f64> = (0..b_len).map(|i| -(i as f64) - 1.0).collect();
        let mut v = kernel::AlignedVec::from(a.as_slice());
        v.extend_from_slice(&b);
        let want: Vec<f64> = a.iter().chain(&b).copied().collect();
        assert_eq!(&v[..], &want[..]);
        assert_eq!(v.as_ptr() as usize % 64, 0);
    }
}

/// A 4-state plant (two coupled damped oscillators) with 9 outputs, random C and D.
fn four_state_plant(rng: &mut Rng) -> ridecontrol::model::Plant {
    use nalgebra::DMatrix;
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0, 1.0, 0.0, 0.0, //
            -1.7, -0.3, 0.4, 0.1, //
            0.0, 0.0, 0.0, 1.0, //
            0.3, 0.05, -2.9, -0.4,
        ],
    );
    let b = DMatrix::from_row_slice(4, 2, &[0.0, 0.0, 1.0, 0.2, 0.0, 0.0, -0.1, 0.8]);
    let p = 9;
    ridecontrol::model::Plant {
        kind: ridecontrol::model::PlantKind::FluidMemory,
        a,
        b,
        c: DMatrix::from_fn(p, 4, |_, _| rng.normal()),
        d: DMatrix::from_fn(p, 2, |_, _| 0.1 * rng.normal()),
        state_names: (0..4).map(|i| format!("x{i}")).collect(),
        input_names: vec!["f3".into(), "f5".into()],
        output_names: (0..p).map(|i| format!("y{i}")).collect(),
        points: vec![],
        speed_mps: 0.0,
        mass_matrix: [[1.0, 0.0], [0.0, 1.0]],
        restoring: [[1.7, 0.0], [0.0, 2.9]],
    }
}

/// The stepper's time blocks (`kernel::block_steps(m)` steps of phasors and tracked values
/// per kernel call) against a stepper that tracks nothing (one slot, a rotation per step):
/// every output, the state and the wave force bitwise equal at every step, while the tracked
/// set changes mid-block (6, 2, 8 with a derived channel, none, 9 requested → 8 kept: block
/// lengths 3, 4, 3, 4, 3), through a ramp switch that falls inside a block (37 steps), with
/// a derived channel added mid-run, and 37 components (not a multiple of 8).
#[test]
fn time_blocked_stepper_equals_the_per_step_one_bitwise() {
    use num_complex::Complex64;
    use ridecontrol::sim::{ExactStepper, Stepper, WaveComponent};
    let mut rng = Rng::new(36);
    let plant = four_state_plant(&mut rng);
    let waves: Vec<WaveComponent> = (0..37)
        .map(|i| WaveComponent {
            omega_e_rad_s: 0.4 + 0.09 * i as f64 + 0.01 * rng.uniform(),
            f3_n: Complex64::new(rng.normal(), rng.normal()),
            f5_nm: Complex64::new(rng.normal(), rng.normal()),
            phase_rad: rng.uniform_in(0.0, std::f64::consts::TAU),
        })
        .collect();
    let wave: Vec<Complex64> = (0..37)
        .map(|_| Complex64::new(rng.normal(), rng.normal()))
        .collect();
    let h = 0.01;
    let mut a = ExactStepper::new(&plant, h, &waves, 0.37, &[0.1, 0.0, -0.2, 0.05]).unwrap();
    let mut b = a.clone();
    let mut n_out = 9;
    let (mut xa, mut xb) = (vec![0.0; 4], vec![0.0; 4]);
    for k in 0..200u64 {
        match k {
            0 => b.track_outputs(&[0, 1, 2, 3, 4, 5]),
            23 => b.track_outputs(&[5, 2]),
            61 => {
                assert_eq!(a.add_channel(&[(1, 0.5), (7, -2.0)], &wave).unwrap(), 9);
                assert_eq!(b.add_channel(&[(1, 0.5), (7, -2.0)], &wave).unwrap(), 9);
                n_out = 10;
                b.track_outputs(&[9, 8, 7, 6, 4, 3, 1, 0]);
            }
            102 => b.track_outputs(&[]),
            131 => b.track_outputs(&[9, 8, 7, 6, 5, 4, 3, 2, 1]),
            _ => {}
        }
        let u = [0.3 * (k as f64 * 0.07).sin(), -0.1];
        for j in 0..n_out {
            assert_eq!(
                a.output(j, &u).to_bits(),
                b.output(j, &u).to_bits(),
                "step {k} output {j}"
            );
        }
        a.state(&mut xa);
        b.state(&mut xb);
        assert_eq!(bits(&xa), bits(&xb), "step {k} state");
        assert_eq!(bits(&a.wave_force()), bits(&b.wave_force()), "step {k}");
        a.step(&u);
        b.step(&u);
    }
}
