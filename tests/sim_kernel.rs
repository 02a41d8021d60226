//! Bitwise equality of every implementation of the wave-bank and plant-update kernels
//! (`src/sim/kernel.rs`, compiled into this test from its source file since the module is
//! private to the crate): baseline, AVX2 and AVX-512 give the same bits on random inputs, for
//! every channel count M = 0..=8 and component counts that are and are not multiples of 8;
//! the time-block recurrence equals its on-demand evaluation and the documented formula
//! written out, and follows the exact sinusoids within its rounding bound; the plant update
//! equals the column-AXPY loop it replaced; known answers against plain sums.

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

/// Anchors `[p_re, p_im, q_re, q_im]` (q = p rotated one step by the baseline kernel) and
/// `2 cos θ` of `n` components with step angles θ in [−0.3, 0.3], zero-padded.
fn anchors(rng: &mut Rng, n: usize) -> ([Vec<f64>; 4], Vec<f64>) {
    let [pr, pi, rr, ri] = phasors(rng, n);
    let (mut qr, mut qi) = (pr.clone(), pi.clone());
    kernel::rotate_on(Isa::Baseline, &mut qr, &mut qi, &rr, &ri);
    let tc = rr.iter().map(|c| 2.0 * c).collect();
    ([pr, pi, qr, qi], tc)
}

fn refs(a: &[Vec<f64>; 4]) -> [&[f64]; 4] {
    [&a[0], &a[1], &a[2], &a[3]]
}

/// The documented recurrence, written out independently of the kernel: r_0 = fma(c_re,
/// p_re, −(c_im p_im)), r_1 the same at q, r_k = fma(t, r_{k−1}, −r_{k−2}); lane i mod 8
/// accumulates `acc + r` in component order; lanes combined ((0+1)+(2+3))+((4+5)+(6+7)).
fn recurrence_reference(cr: &[f64], ci: &[f64], a: &[Vec<f64>; 4], tc: &[f64], k: usize) -> f64 {
    let mut acc = [0.0f64; 8];
    for i in 0..cr.len() {
        let mut r0 = cr[i].mul_add(a[0][i], -(ci[i] * a[1][i]));
        let mut r1 = cr[i].mul_add(a[2][i], -(ci[i] * a[3][i]));
        for _ in 1..k {
            (r0, r1) = (r1, tc[i].mul_add(r1, -r0));
        }
        acc[i % 8] += if k == 0 { r0 } else { r1 };
    }
    ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]))
}

/// The time-block kernel on every ISA equals the written-out recurrence and the on-demand
/// evaluation `recur_eval` (also on every ISA) at every step of the block, bit for bit, for
/// every channel count 0..=8 and component counts 1..600 (padded or not).
#[test]
fn recur_block_equals_recur_eval_and_the_documented_recurrence_on_every_isa() {
    let isas = isas();
    let mut rng = Rng::new(31);
    for &n in &COUNTS {
        let ncp = kernel::padded(n);
        for m in 0..=8usize {
            let (a, tc) = anchors(&mut rng, n);
            let chans: Vec<(Vec<f64>, Vec<f64>)> = (0..m)
                .map(|_| (padded_values(&mut rng, n), padded_values(&mut rng, n)))
                .collect();
            let re: Vec<&[f64]> = chans.iter().map(|c| c.0.as_slice()).collect();
            let im: Vec<&[f64]> = chans.iter().map(|c| c.1.as_slice()).collect();
            let (kre, kim) = (kernel::pack(&re), kernel::pack(&im));
            let want: Vec<f64> = (0..kernel::BLOCK)
                .flat_map(|k| {
                    chans
                        .iter()
                        .map(move |c| (k, c))
                        .map(|(k, c)| recurrence_reference(&c.0, &c.1, &a, &tc, k))
                        .collect::<Vec<f64>>()
                })
                .collect();
            for &isa in &isas {
                let mut out = vec![f64::NAN; kernel::BLOCK * m];
                kernel::recur_block_on(isa, ncp, refs(&a), &tc, &kre, &kim, &mut out);
                assert_eq!(bits(&out), bits(&want), "{isa:?} n {n} m {m}");
                for (j, c) in chans.iter().enumerate() {
                    for k in 0..kernel::BLOCK {
                        let v = kernel::recur_eval_on(isa, &c.0, &c.1, refs(&a), &tc, k);
                        assert_eq!(v.to_bits(), want[k * m + j].to_bits(), "{isa:?} eval k {k}");
                    }
                }
            }
            // The dispatching entry points are one of the above.
            let mut out = vec![0.0; kernel::BLOCK * m];
            kernel::recur_block(ncp, refs(&a), &tc, &kre, &kim, &mut out);
            assert_eq!(bits(&out), bits(&want));
            if let Some(c) = chans.first() {
                let v = kernel::recur_eval(&c.0, &c.1, refs(&a), &tc, 7);
                assert_eq!(v.to_bits(), want[7 * m].to_bits());
            }
        }
    }
}

/// Known answer: the recurrence follows `Re Σ c_i e^{i(φ_i + kθ_i)}` (evaluated with `cos`,
/// `sin` of the exact angle) within its rounding bound, for step angles θ from 10⁻⁵ to 3
/// (the stepper refuses |θ| ≥ π) over two blocks, the second from anchors rotated by
/// e^{i16θ} as the bank does. Bound per component (kernel::recur_block's docs): k²u|c| from
/// the per-step roundings and k·u|c|/(2 sin θ) from 2 cos θ rounded, plus a few u for the
/// anchors and the sum; the test also checks the bound is tight enough to mean something.
#[test]
fn recur_block_follows_the_sinusoids_within_its_rounding_bound() {
    let u = f64::EPSILON / 2.0;
    let mut rng = Rng::new(37);
    let n = 200;
    let ncp = kernel::padded(n);
    let theta: Vec<f64> = (0..n)
        .map(|i| 10f64.powf(-5.0 + 5.477 * i as f64 / (n - 1) as f64))
        .collect();
    let phi: Vec<f64> = (0..n).map(|_| rng.uniform_in(0.0, 6.3)).collect();
    let mut cr = padded_values(&mut rng, n);
    let mut ci = padded_values(&mut rng, n);
    cr.iter_mut()
        .chain(ci.iter_mut())
        .for_each(|v| *v /= 1000.0);
    let (kre, kim) = (kernel::pack(&[&cr]), kernel::pack(&[&ci]));
    let mut a = [
        vec![0.0; ncp],
        vec![0.0; ncp],
        vec![0.0; ncp],
        vec![0.0; ncp],
    ];
    let (mut rr, mut ri, mut br, mut bi, mut tc) = (
        vec![0.0; ncp],
        vec![0.0; ncp],
        vec![0.0; ncp],
        vec![0.0; ncp],
        vec![0.0; ncp],
    );
    for i in 0..n {
        (a[0][i], a[1][i]) = (phi[i].cos(), phi[i].sin());
        (rr[i], ri[i]) = (theta[i].cos(), theta[i].sin());
        (br[i], bi[i]) = ((16.0 * theta[i]).cos(), (16.0 * theta[i]).sin());
        tc[i] = 2.0 * rr[i];
    }
    let (mut worst, mut widest) = (0.0f64, 0.0f64);
    for blk in 0..2 {
        let (mut qr, mut qi) = (a[0].clone(), a[1].clone());
        kernel::rotate(&mut qr, &mut qi, &rr, &ri);
        (a[2], a[3]) = (qr, qi);
        let mut out = vec![0.0; kernel::BLOCK];
        kernel::recur_block(ncp, refs(&a), &tc, &kre, &kim, &mut out);
        for (k, v) in out.iter().enumerate() {
            let step = (16 * blk + k) as f64;
            let (mut exact, mut bound) = (0.0, 0.0);
            for i in 0..n {
                let c = cr[i].hypot(ci[i]);
                let (s, co) = (phi[i] + step * theta[i]).sin_cos();
                exact += cr[i] * co - ci[i] * s;
                let kf = k as f64;
                // anchors (a few u, and the anchor phasors' drift over `blk` block rotations)
                bound += c * u * (8.0 + 4.0 * blk as f64 + kf * kf + kf / (2.0 * theta[i].sin()));
            }
            let err = (v - exact).abs();
            assert!(
                err <= bound,
                "block {blk} step {k}: error {err:e} > bound {bound:e}"
            );
            worst = worst.max(err / bound);
            widest = widest.max(bound);
        }
        let [p_re, p_im, ..] = &mut a;
        kernel::rotate(p_re, p_im, &br, &bi);
    }
    let total: f64 = (0..n).map(|i| cr[i].hypot(ci[i])).sum();
    eprintln!(
        "recurrence error / bound: at most {worst:.3}; bound ≤ {widest:.2e}, Σ|c| = {total:.3e}"
    );
    // The bound is itself small: dominated by the θ = 10⁻⁵ components, ~10⁻¹¹ of Σ|c|.
    assert!(
        widest <= 1e-10 * total,
        "bound {widest:e} vs Σ|c| {total:e}"
    );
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

/// The fused block-anchor update equals `rotate(p, b)` followed by a copy of the new p
/// rotated by r (the stepper's former two-pass update), bit for bit on every ISA; known
/// answer against e^{i(a + 16θ)} and e^{i(a + 17θ)}.
#[test]
fn block_anchors_equal_a_rotation_and_a_rotated_copy_on_every_isa() {
    let isas = isas();
    let mut rng = Rng::new(77);
    for &n in &COUNTS {
        let np = kernel::padded(n);
        let [pr, pi, rr, ri] = phasors(&mut rng, n);
        // The block rotation e^{i16θ} from the step's angle.
        let (mut br, mut bi) = (vec![0.0; np], vec![0.0; np]);
        for i in 0..n {
            let th = ri[i].atan2(rr[i]);
            (br[i], bi[i]) = ((16.0 * th).cos(), (16.0 * th).sin());
        }
        let (mut wr, mut wi) = (pr.clone(), pi.clone());
        kernel::rotate_on(Isa::Baseline, &mut wr, &mut wi, &br, &bi);
        let (mut vr, mut vi) = (wr.clone(), wi.clone());
        kernel::rotate_on(Isa::Baseline, &mut vr, &mut vi, &rr, &ri);
        for &isa in &isas {
            let (mut p0, mut p1) = (pr.clone(), pi.clone());
            let (mut q0, mut q1) = (vec![f64::NAN; np], vec![f64::NAN; np]);
            kernel::block_anchors_on(
                isa,
                [&mut p0, &mut p1],
                [&mut q0, &mut q1],
                [&br, &bi],
                [&rr, &ri],
            );
            assert_eq!(bits(&p0), bits(&wr), "{isa:?} n {n}");
            assert_eq!(bits(&p1), bits(&wi), "{isa:?} n {n}");
            assert_eq!(bits(&q0), bits(&vr), "{isa:?} n {n}");
            assert_eq!(bits(&q1), bits(&vi), "{isa:?} n {n}");
        }
        for i in 0..n {
            let (a, th) = (pi[i].atan2(pr[i]), ri[i].atan2(rr[i]));
            assert!((wr[i] - (a + 16.0 * th).cos()).abs() < 1e-14);
            assert!((wi[i] - (a + 16.0 * th).sin()).abs() < 1e-14);
            assert!((vr[i] - (a + 17.0 * th).cos()).abs() < 1e-14);
            assert!((vi[i] - (a + 17.0 * th).sin()).abs() < 1e-14);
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

/// The stepper's time blocks (16 steps of tracked values per kernel call) against a stepper
/// that tracks nothing (every value evaluated on demand): every output, the state and the
/// wave force bitwise equal at every step, while the tracked set changes mid-block (6, 2, 8
/// with a derived channel, none, 9 requested → 8 kept, at steps 23, 61, 102, 131), through
/// a ramp switch that falls inside a block (37 steps), with a derived channel added mid-run,
/// and 37 components (not a multiple of 8).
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
