//! The numerical kernels of the exact stepper: phasor rotation of the wave-component banks and
//! the real parts of complex dot products `Re Σ_i c_i p_i`, alone or fused with the rotation
//! for a packed set of tracked channels, and the plant update `x ← Φ x + Γ u`.
//!
//! ## Bitwise reproducibility
//!
//! Every bank kernel accumulates in the same fixed order: 8 lanes (component `i` goes to lane
//! `i mod 8`), each lane `acc ← fma(c_re, p_re, acc)` then `acc ← fma(−c_im, p_im, acc)`, lanes
//! combined as `((a0+a1)+(a2+a3)) + ((a4+a5)+(a6+a7))`. Component arrays are zero-padded to a
//! multiple of 8 (padding: phasor 0, rotation 0, coefficient 0), so there is no tail. The
//! phasor update is `p ← (fma(x, c, −y d), fma(x, d, y c))`. The plant update sums each row
//! in column order without fusing, `o_i ← (γ_i0 u_0 + γ_i1 u_1)`, then `o_i ← o_i + φ_ij x_j`
//! for j = 0, 1, … (the order of the column-AXPY loop it replaced, so the bits did not
//! change). `f64::mul_add` is correctly rounded whether the CPU has an FMA unit or not, and
//! `fmadd(a, b, c)`, `fmsub(a, b, c)` and `fnmadd(a, b, c) = −(a·b) + c` are the single-rounding
//! `fma(a, b, c)`, `fma(a, b, −c)` and `fma(−a, b, c)`, so the result is the same bit pattern
//! on every machine, for the fused and the stand-alone kernel alike (a channel evaluated on
//! demand equals the tracked value).
//!
//! ## Instruction sets
//!
//! Three implementations, chosen once at run time ([`Isa`]); the instruction set changes the
//! speed, never the bits:
//!
//! - baseline: portable Rust (`f64::mul_add`), whatever the compiler makes of it;
//! - AVX2 + FMA: explicit 256-bit intrinsics, the 8 lanes as two 4-lane halves; for M > 4
//!   the fused kernel runs the low and the high half as two passes over the blocks, so the M
//!   accumulators of one half (at most 8 registers of the 16) stay in registers, for M ≤ 4
//!   both halves in one pass;
//! - AVX-512F: explicit 512-bit intrinsics, one register = the 8 fixed lanes (the rotation
//!   alone keeps the AVX2 body, faster on Zen 4). Compiled only
//!   with the cargo feature `avx512` (its intrinsics need rustc 1.89, above the crate's MSRV);
//!   on AMD Zen 4, which splits 512-bit operations into two 256-bit halves, it runs at the
//!   speed of the AVX2 path, so the default build loses nothing on that machine.
//!
//! Explicit intrinsics because LLVM's own vectorisation of these loops for AVX-512 used
//! gathers and scatters (3-5 × slower than AVX2). The fused kernel rotates a block of 8
//! components in registers, stores it, and accumulates all M channels from the registers, so
//! each phasor is loaded once per step. Per block of 8 components it costs 4 + 2M loads,
//! 2 stores, 2 multiplies and 2 + 2M FMAs; the accumulator chains (2 dependent FMAs per block
//! and channel) bound it from below by 2 FMA latencies per block, whatever M.
//!
//! The `*_on` functions run a chosen implementation; the crate itself calls only the
//! dispatching ones, the `*_on` are for `tests/sim_kernel.rs` (bitwise equality of the
//! implementations) and `benches/kernel.rs`, which compile this file as a module of their own
//! (hence `allow(dead_code)` on them).

use std::sync::atomic::{AtomicU8, Ordering};

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// Lanes of the fixed accumulation order.
pub(crate) const LANES: usize = 8;

/// Round `n` up to a multiple of [`LANES`].
pub(crate) fn padded(n: usize) -> usize {
    n.div_ceil(LANES) * LANES
}

/// One block of [`LANES`] values on a 64-byte boundary (a cache line, an AVX-512 register).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(64))]
struct Block([f64; LANES]);

/// A zero-padded array of `f64` whose start is 64-byte aligned, so that no block of 8 of a
/// padded array straddles two cache lines (unaligned, every 512-bit and half of the 256-bit
/// loads and stores of the kernels do: 1.2-1.5 × slower). Derefs to `[f64]` of the length it
/// was made with.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct AlignedVec {
    blocks: Vec<Block>,
    len: usize,
}

impl AlignedVec {
    /// `len` zeros.
    pub(crate) fn zeros(len: usize) -> Self {
        Self {
            blocks: vec![Block::default(); len.div_ceil(LANES)],
            len,
        }
    }

    /// Append `v` (set-up only: it may reallocate).
    pub(crate) fn extend_from_slice(&mut self, v: &[f64]) {
        let old = self.len;
        self.len += v.len();
        self.blocks
            .resize(self.len.div_ceil(LANES), Block::default());
        self[old..].copy_from_slice(v);
    }
}

impl From<&[f64]> for AlignedVec {
    fn from(v: &[f64]) -> Self {
        let mut a = Self::zeros(v.len());
        a.copy_from_slice(v);
        a
    }
}

impl From<Vec<f64>> for AlignedVec {
    fn from(v: Vec<f64>) -> Self {
        Self::from(v.as_slice())
    }
}

impl std::ops::Deref for AlignedVec {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        // SAFETY: `Block` is `repr(C)` around `[f64; 8]` with size 64 = 8 × 8 bytes (no
        // padding), so the blocks are `8 × blocks.len() ≥ len` contiguous initialised f64.
        unsafe { std::slice::from_raw_parts(self.blocks.as_ptr().cast::<f64>(), self.len) }
    }
}

impl std::ops::DerefMut for AlignedVec {
    fn deref_mut(&mut self) -> &mut [f64] {
        // SAFETY: as in `deref`, and `&mut self` makes the borrow unique.
        unsafe { std::slice::from_raw_parts_mut(self.blocks.as_mut_ptr().cast::<f64>(), self.len) }
    }
}

/// An implementation of the kernels (all give the same bits).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(dead_code)]
pub(crate) enum Isa {
    /// Portable Rust.
    Baseline,
    /// AVX2 + FMA intrinsics.
    Avx2,
    /// AVX-512F intrinsics.
    Avx512,
}

#[allow(dead_code)]
impl Isa {
    /// Every implementation, slowest first.
    pub(crate) const ALL: [Isa; 3] = [Isa::Baseline, Isa::Avx2, Isa::Avx512];

    fn code(self) -> u8 {
        match self {
            Isa::Baseline => 1,
            Isa::Avx2 => 2,
            Isa::Avx512 => 3,
        }
    }
}

/// 0 = not detected yet, else [`Isa::code`] of the best supported implementation.
static LEVEL: AtomicU8 = AtomicU8::new(0);

#[inline]
fn level() -> u8 {
    let l = LEVEL.load(Ordering::Relaxed);
    if l != 0 {
        return l;
    }
    let detected = detect();
    LEVEL.store(detected, Ordering::Relaxed);
    detected
}

#[cfg(target_arch = "x86_64")]
fn detect() -> u8 {
    if cfg!(feature = "avx512") && std::arch::is_x86_feature_detected!("avx512f") {
        3
    } else if std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma")
    {
        2
    } else {
        1
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn detect() -> u8 {
    1
}

/// The implementation the dispatching kernels use on this machine (the fastest supported).
#[allow(dead_code)]
pub(crate) fn active_isa() -> Isa {
    match level() {
        3 => Isa::Avx512,
        2 => Isa::Avx2,
        _ => Isa::Baseline,
    }
}

/// Whether `isa` can run on this machine (every level below the detected one can: AVX-512F
/// implies AVX2 and FMA).
#[allow(dead_code)]
pub(crate) fn supported(isa: Isa) -> bool {
    isa.code() <= level()
}

/// The level a request for `isa` runs at: itself if supported, else the baseline.
#[inline]
#[allow(dead_code)]
fn checked(isa: Isa) -> u8 {
    if supported(isa) {
        isa.code()
    } else {
        1
    }
}

#[inline(always)]
fn combine(acc: &[f64; LANES]) -> f64 {
    ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]))
}

// ---------------------------------------------------------------------------------------------
// Baseline (portable) bodies.

fn re_dot_base(cr: &[f64], ci: &[f64], pr: &[f64], pi: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    for (((a, b), p), q) in cr
        .chunks_exact(LANES)
        .zip(ci.chunks_exact(LANES))
        .zip(pr.chunks_exact(LANES))
        .zip(pi.chunks_exact(LANES))
    {
        for l in 0..LANES {
            acc[l] = a[l].mul_add(p[l], acc[l]);
            acc[l] = (-b[l]).mul_add(q[l], acc[l]);
        }
    }
    combine(&acc)
}

#[inline(always)]
fn rotate_scalar(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    // A plain element-wise loop over contiguous slices (a chunked form with stores was
    // vectorised with gathers and scatters).
    let n = pr.len().min(pi.len()).min(rr.len()).min(ri.len());
    let (pr, pi, rr, ri) = (&mut pr[..n], &mut pi[..n], &rr[..n], &ri[..n]);
    for i in 0..n {
        let (x, y) = (pr[i], pi[i]);
        pr[i] = x.mul_add(rr[i], -(y * ri[i]));
        pi[i] = x.mul_add(ri[i], y * rr[i]);
    }
}

fn rotate_base(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    rotate_scalar(pr, pi, rr, ri);
}

/// Two passes: the rotation with stores, then the loads-only accumulation of all channels.
fn advance_eval_base(
    pr: &mut [f64],
    pi: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    rotate_scalar(pr, pi, rr, ri);
    match out.len() {
        0 => {}
        1 => accumulate_base::<1>(pr, pi, packed_re, packed_im, out),
        2 => accumulate_base::<2>(pr, pi, packed_re, packed_im, out),
        3 => accumulate_base::<3>(pr, pi, packed_re, packed_im, out),
        4 => accumulate_base::<4>(pr, pi, packed_re, packed_im, out),
        5 => accumulate_base::<5>(pr, pi, packed_re, packed_im, out),
        6 => accumulate_base::<6>(pr, pi, packed_re, packed_im, out),
        7 => accumulate_base::<7>(pr, pi, packed_re, packed_im, out),
        _ => accumulate_base::<8>(pr, pi, packed_re, packed_im, &mut out[..8]),
    }
}

fn accumulate_base<const M: usize>(
    pr: &[f64],
    pi: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    let mut acc = [[0.0f64; LANES]; M];
    for (((nr, ni), kr), ki) in pr
        .chunks_exact(LANES)
        .zip(pi.chunks_exact(LANES))
        .zip(packed_re.chunks_exact(M * LANES))
        .zip(packed_im.chunks_exact(M * LANES))
    {
        for ch in 0..M {
            let (cr, ci) = (
                &kr[ch * LANES..(ch + 1) * LANES],
                &ki[ch * LANES..(ch + 1) * LANES],
            );
            let a = &mut acc[ch];
            for l in 0..LANES {
                a[l] = cr[l].mul_add(nr[l], a[l]);
                a[l] = (-ci[l]).mul_add(ni[l], a[l]);
            }
        }
    }
    for (o, a) in out.iter_mut().zip(&acc) {
        *o = combine(a);
    }
}

fn plant_update_base(phi: &[f64], gamma: &[f64], x: &[f64], u: [f64; 2], out: &mut [f64]) {
    let n = out.len();
    let np = padded(n);
    let (g0, g1) = (&gamma[..n], &gamma[np..np + n]);
    for ((o, a), b) in out.iter_mut().zip(g0).zip(g1) {
        *o = a * u[0] + b * u[1];
    }
    for (col, &xj) in phi.chunks_exact(np).zip(&x[..n]) {
        for (o, a) in out.iter_mut().zip(col) {
            *o += a * xj;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// AVX-512F bodies: one 512-bit register = the 8 lanes of a block (cargo feature `avx512`:
// the intrinsics and `target_feature(enable = "avx512f")` need rustc 1.89, above the crate's
// MSRV).

#[cfg(all(target_arch = "x86_64", feature = "avx512"))]
#[allow(clippy::incompatible_msrv)] // the opt-in feature `avx512` documents rustc >= 1.89
mod avx512 {
    use super::*;

    /// Lanes → `((a0+a1)+(a2+a3)) + ((a4+a5)+(a6+a7))` in registers (a store and 8 scalar
    /// reloads would stall on store forwarding): swap neighbours and add, swap pairs within
    /// 256 bits and add, swap the 256-bit halves and add; lane 0 then holds the combination
    /// (each sum `x + y` is bitwise `y + x`).
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn reduce(a: __m512d) -> f64 {
        let t = _mm512_add_pd(a, _mm512_permute_pd::<0x55>(a));
        let u = _mm512_add_pd(t, _mm512_permutex_pd::<0x4E>(t));
        let v = _mm512_add_pd(u, _mm512_shuffle_f64x2::<0x4E>(u, u));
        _mm512_cvtsd_f64(v)
    }

    /// One rotated block: (x c − y d, x d + y c) with the fixed roundings.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn rot(x: __m512d, y: __m512d, c: __m512d, d: __m512d) -> (__m512d, __m512d) {
        (
            _mm512_fmsub_pd(x, c, _mm512_mul_pd(y, d)),
            _mm512_fmadd_pd(x, d, _mm512_mul_pd(y, c)),
        )
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn re_dot(cr: &[f64], ci: &[f64], pr: &[f64], pi: &[f64]) -> f64 {
        let blocks = cr.len().min(ci.len()).min(pr.len()).min(pi.len()) / LANES;
        let mut acc = _mm512_setzero_pd();
        for b in 0..blocks {
            let o = b * LANES;
            // SAFETY: o + 8 ≤ every length.
            unsafe {
                let p = _mm512_loadu_pd(pr.as_ptr().add(o));
                let q = _mm512_loadu_pd(pi.as_ptr().add(o));
                acc = _mm512_fmadd_pd(_mm512_loadu_pd(cr.as_ptr().add(o)), p, acc);
                acc = _mm512_fnmadd_pd(_mm512_loadu_pd(ci.as_ptr().add(o)), q, acc);
            }
        }
        reduce(acc)
    }

    /// The fused kernel for `M` channels: rotate a block, store it, accumulate every channel
    /// from the registers.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn fused<const M: usize>(
        pr: &mut [f64],
        pi: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        let blocks = (pr.len().min(pi.len()).min(rr.len()).min(ri.len()) / LANES)
            .min(kr.len().min(ki.len()) / (M * LANES));
        let mut acc = [_mm512_setzero_pd(); M];
        for b in 0..blocks {
            let o = b * LANES;
            let k = b * M * LANES;
            // SAFETY: o + 8 ≤ the phasor lengths, k + 8M ≤ the packed lengths.
            unsafe {
                let (nr, ni) = rot(
                    _mm512_loadu_pd(pr.as_ptr().add(o)),
                    _mm512_loadu_pd(pi.as_ptr().add(o)),
                    _mm512_loadu_pd(rr.as_ptr().add(o)),
                    _mm512_loadu_pd(ri.as_ptr().add(o)),
                );
                _mm512_storeu_pd(pr.as_mut_ptr().add(o), nr);
                _mm512_storeu_pd(pi.as_mut_ptr().add(o), ni);
                for (ch, a) in acc.iter_mut().enumerate() {
                    let c = k + ch * LANES;
                    *a = _mm512_fmadd_pd(_mm512_loadu_pd(kr.as_ptr().add(c)), nr, *a);
                    *a = _mm512_fnmadd_pd(_mm512_loadu_pd(ki.as_ptr().add(c)), ni, *a);
                }
            }
        }
        let done = blocks * LANES;
        rotate_scalar(&mut pr[done..], &mut pi[done..], &rr[done..], &ri[done..]);
        for (o, a) in out.iter_mut().zip(acc) {
            *o = reduce(a);
        }
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn advance_eval(
        pr: &mut [f64],
        pi: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        match out.len() {
            // `avx512f` implies `avx2` and `fma`, so this call needs no `unsafe`.
            0 => avx2::rotate(pr, pi, rr, ri),
            1 => fused::<1>(pr, pi, rr, ri, kr, ki, out),
            2 => fused::<2>(pr, pi, rr, ri, kr, ki, out),
            3 => fused::<3>(pr, pi, rr, ri, kr, ki, out),
            4 => fused::<4>(pr, pi, rr, ri, kr, ki, out),
            5 => fused::<5>(pr, pi, rr, ri, kr, ki, out),
            6 => fused::<6>(pr, pi, rr, ri, kr, ki, out),
            7 => fused::<7>(pr, pi, rr, ri, kr, ki, out),
            _ => fused::<8>(pr, pi, rr, ri, kr, ki, &mut out[..8]),
        }
    }

    /// `NB` blocks of 8 rows starting at row `r0`, all columns, kept in registers.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn plant_rows<const NB: usize>(
        phi: &[f64],
        gamma: &[f64],
        x: &[f64],
        u: [f64; 2],
        np: usize,
        r0: usize,
        out: &mut [f64],
    ) {
        let n = out.len();
        let (u0, u1) = (_mm512_set1_pd(u[0]), _mm512_set1_pd(u[1]));
        let mut acc = [_mm512_setzero_pd(); NB];
        // SAFETY (all loads): r0 + 8 NB ≤ np, gamma holds 2 np and phi n np values (checked
        // by the caller).
        for (k, a) in acc.iter_mut().enumerate() {
            let r = r0 + k * LANES;
            unsafe {
                *a = _mm512_add_pd(
                    _mm512_mul_pd(_mm512_loadu_pd(gamma.as_ptr().add(r)), u0),
                    _mm512_mul_pd(_mm512_loadu_pd(gamma.as_ptr().add(np + r)), u1),
                );
            }
        }
        for (j, &xj) in x[..n].iter().enumerate() {
            let xv = _mm512_set1_pd(xj);
            for (k, a) in acc.iter_mut().enumerate() {
                let r = j * np + r0 + k * LANES;
                unsafe {
                    *a = _mm512_add_pd(*a, _mm512_mul_pd(_mm512_loadu_pd(phi.as_ptr().add(r)), xv));
                }
            }
        }
        let mut buf = [[0.0f64; LANES]; NB];
        for (b, a) in buf.iter_mut().zip(acc) {
            // SAFETY: `b` holds 8 doubles.
            unsafe { _mm512_storeu_pd(b.as_mut_ptr(), a) };
        }
        let end = (r0 + NB * LANES).min(n);
        for (o, v) in out[r0..end].iter_mut().zip(buf.as_flattened()) {
            *o = *v;
        }
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn plant_update(
        phi: &[f64],
        gamma: &[f64],
        x: &[f64],
        u: [f64; 2],
        out: &mut [f64],
    ) {
        let np = padded(out.len());
        let mut r0 = 0;
        while r0 < np {
            match (np - r0) / LANES {
                1 => plant_rows::<1>(phi, gamma, x, u, np, r0, out),
                2 => plant_rows::<2>(phi, gamma, x, u, np, r0, out),
                3 => plant_rows::<3>(phi, gamma, x, u, np, r0, out),
                _ => plant_rows::<4>(phi, gamma, x, u, np, r0, out),
            }
            r0 += 4 * LANES;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// AVX2 + FMA bodies: the 8 lanes of a block as two 256-bit halves.

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::*;

    /// `(a0+a1)+(a2+a3)` of a half in registers (as `avx512::reduce`).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn reduce_half(a: __m256d) -> f64 {
        let t = _mm256_add_pd(a, _mm256_permute_pd::<0b0101>(a));
        let u = _mm256_add_pd(t, _mm256_permute2f128_pd::<1>(t, t));
        _mm256_cvtsd_f64(u)
    }

    /// Lanes 0-3 in `lo`, 4-7 in `hi` → the fixed combination.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn reduce(lo: __m256d, hi: __m256d) -> f64 {
        reduce_half(lo) + reduce_half(hi)
    }

    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn rot(x: __m256d, y: __m256d, c: __m256d, d: __m256d) -> (__m256d, __m256d) {
        (
            _mm256_fmsub_pd(x, c, _mm256_mul_pd(y, d)),
            _mm256_fmadd_pd(x, d, _mm256_mul_pd(y, c)),
        )
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn re_dot(cr: &[f64], ci: &[f64], pr: &[f64], pi: &[f64]) -> f64 {
        let blocks = cr.len().min(ci.len()).min(pr.len()).min(pi.len()) / LANES;
        let (mut lo, mut hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
        for b in 0..blocks {
            let o = b * LANES;
            // SAFETY: o + 8 ≤ every length.
            unsafe {
                let (p, q) = (pr.as_ptr().add(o), pi.as_ptr().add(o));
                let (a, c) = (cr.as_ptr().add(o), ci.as_ptr().add(o));
                lo = _mm256_fmadd_pd(_mm256_loadu_pd(a), _mm256_loadu_pd(p), lo);
                hi = _mm256_fmadd_pd(_mm256_loadu_pd(a.add(4)), _mm256_loadu_pd(p.add(4)), hi);
                lo = _mm256_fnmadd_pd(_mm256_loadu_pd(c), _mm256_loadu_pd(q), lo);
                hi = _mm256_fnmadd_pd(_mm256_loadu_pd(c.add(4)), _mm256_loadu_pd(q.add(4)), hi);
            }
        }
        reduce(lo, hi)
    }

    /// Rotate the 4 values at `o` (caller: o + 4 ≤ every length).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rot_at(
        pr: &mut [f64],
        pi: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        o: usize,
    ) -> (__m256d, __m256d) {
        // SAFETY: the caller's bound.
        unsafe {
            let (nr, ni) = rot(
                _mm256_loadu_pd(pr.as_ptr().add(o)),
                _mm256_loadu_pd(pi.as_ptr().add(o)),
                _mm256_loadu_pd(rr.as_ptr().add(o)),
                _mm256_loadu_pd(ri.as_ptr().add(o)),
            );
            _mm256_storeu_pd(pr.as_mut_ptr().add(o), nr);
            _mm256_storeu_pd(pi.as_mut_ptr().add(o), ni);
            (nr, ni)
        }
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn rotate(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
        let blocks = pr.len().min(pi.len()).min(rr.len()).min(ri.len()) / LANES;
        for b in 0..blocks {
            let o = b * LANES;
            // SAFETY: o + 8 ≤ every length.
            unsafe {
                rot_at(pr, pi, rr, ri, o);
                rot_at(pr, pi, rr, ri, o + 4);
            }
        }
        let done = blocks * LANES;
        rotate_scalar(&mut pr[done..], &mut pi[done..], &rr[done..], &ri[done..]);
    }

    /// One half (`half` = 0: lanes 0-3, 4: lanes 4-7) of the fused kernel for `M` channels.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    fn fused_half<const M: usize>(
        pr: &mut [f64],
        pi: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        blocks: usize,
        half: usize,
    ) -> [__m256d; M] {
        let mut acc = [_mm256_setzero_pd(); M];
        for b in 0..blocks {
            let o = b * LANES + half;
            let k = b * M * LANES + half;
            // SAFETY: the caller's block count bounds o + 4 by the phasor lengths and
            // k + 8(M − 1) + 4 by the packed ones.
            unsafe {
                let (nr, ni) = rot_at(pr, pi, rr, ri, o);
                for (ch, a) in acc.iter_mut().enumerate() {
                    let c = k + ch * LANES;
                    *a = _mm256_fmadd_pd(_mm256_loadu_pd(kr.as_ptr().add(c)), nr, *a);
                    *a = _mm256_fnmadd_pd(_mm256_loadu_pd(ki.as_ptr().add(c)), ni, *a);
                }
            }
        }
        acc
    }

    /// Both halves in one pass, for M ≤ 4 (2M accumulators fit the 16 registers): the low
    /// and the high half's accumulator chains then run side by side, which matters when
    /// their latency (2 FMAs per block) and not the throughput bounds the loop (M ≤ 2).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn fused_both<const M: usize>(
        pr: &mut [f64],
        pi: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        blocks: usize,
    ) -> ([__m256d; M], [__m256d; M]) {
        let mut lo = [_mm256_setzero_pd(); M];
        let mut hi = [_mm256_setzero_pd(); M];
        for b in 0..blocks {
            let o = b * LANES;
            let k = b * M * LANES;
            // SAFETY: as in `fused_half`, for both halves.
            unsafe {
                let (lr, li) = rot_at(pr, pi, rr, ri, o);
                let (hr, hi_) = rot_at(pr, pi, rr, ri, o + 4);
                for ch in 0..M {
                    let c = k + ch * LANES;
                    let (a, b) = (kr.as_ptr().add(c), ki.as_ptr().add(c));
                    lo[ch] = _mm256_fmadd_pd(_mm256_loadu_pd(a), lr, lo[ch]);
                    hi[ch] = _mm256_fmadd_pd(_mm256_loadu_pd(a.add(4)), hr, hi[ch]);
                    lo[ch] = _mm256_fnmadd_pd(_mm256_loadu_pd(b), li, lo[ch]);
                    hi[ch] = _mm256_fnmadd_pd(_mm256_loadu_pd(b.add(4)), hi_, hi[ch]);
                }
            }
        }
        (lo, hi)
    }

    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn fused<const M: usize>(
        pr: &mut [f64],
        pi: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        let blocks = (pr.len().min(pi.len()).min(rr.len()).min(ri.len()) / LANES)
            .min(kr.len().min(ki.len()) / (M * LANES));
        let (lo, hi) = if M <= 4 {
            fused_both::<M>(pr, pi, rr, ri, kr, ki, blocks)
        } else {
            (
                fused_half::<M>(pr, pi, rr, ri, kr, ki, blocks, 0),
                fused_half::<M>(pr, pi, rr, ri, kr, ki, blocks, 4),
            )
        };
        let done = blocks * LANES;
        rotate_scalar(&mut pr[done..], &mut pi[done..], &rr[done..], &ri[done..]);
        for ((o, l), h) in out.iter_mut().zip(lo).zip(hi) {
            *o = reduce(l, h);
        }
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn advance_eval(
        pr: &mut [f64],
        pi: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        match out.len() {
            0 => rotate(pr, pi, rr, ri),
            1 => fused::<1>(pr, pi, rr, ri, kr, ki, out),
            2 => fused::<2>(pr, pi, rr, ri, kr, ki, out),
            3 => fused::<3>(pr, pi, rr, ri, kr, ki, out),
            4 => fused::<4>(pr, pi, rr, ri, kr, ki, out),
            5 => fused::<5>(pr, pi, rr, ri, kr, ki, out),
            6 => fused::<6>(pr, pi, rr, ri, kr, ki, out),
            7 => fused::<7>(pr, pi, rr, ri, kr, ki, out),
            _ => fused::<8>(pr, pi, rr, ri, kr, ki, &mut out[..8]),
        }
    }

    /// `NB` blocks of 4 rows starting at row `r0`, all columns, kept in registers.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn plant_rows<const NB: usize>(
        phi: &[f64],
        gamma: &[f64],
        x: &[f64],
        u: [f64; 2],
        np: usize,
        r0: usize,
        out: &mut [f64],
    ) {
        let n = out.len();
        let (u0, u1) = (_mm256_set1_pd(u[0]), _mm256_set1_pd(u[1]));
        let mut acc = [_mm256_setzero_pd(); NB];
        // SAFETY (all loads): r0 + 4 NB ≤ np, gamma holds 2 np and phi n np values (checked
        // by the caller).
        for (k, a) in acc.iter_mut().enumerate() {
            let r = r0 + k * 4;
            unsafe {
                *a = _mm256_add_pd(
                    _mm256_mul_pd(_mm256_loadu_pd(gamma.as_ptr().add(r)), u0),
                    _mm256_mul_pd(_mm256_loadu_pd(gamma.as_ptr().add(np + r)), u1),
                );
            }
        }
        for (j, &xj) in x[..n].iter().enumerate() {
            let xv = _mm256_set1_pd(xj);
            for (k, a) in acc.iter_mut().enumerate() {
                let r = j * np + r0 + k * 4;
                unsafe {
                    *a = _mm256_add_pd(*a, _mm256_mul_pd(_mm256_loadu_pd(phi.as_ptr().add(r)), xv));
                }
            }
        }
        let mut buf = [[0.0f64; 4]; NB];
        for (b, a) in buf.iter_mut().zip(acc) {
            // SAFETY: `b` holds 4 doubles.
            unsafe { _mm256_storeu_pd(b.as_mut_ptr(), a) };
        }
        let end = (r0 + NB * 4).min(n);
        for (o, v) in out[r0..end].iter_mut().zip(buf.as_flattened()) {
            *o = *v;
        }
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn plant_update(
        phi: &[f64],
        gamma: &[f64],
        x: &[f64],
        u: [f64; 2],
        out: &mut [f64],
    ) {
        let np = padded(out.len());
        let mut r0 = 0;
        while r0 < np {
            // np − r0 is a multiple of 8: 2, 4 or 6 (or more) blocks of 4.
            match (np - r0) / 4 {
                2 => plant_rows::<2>(phi, gamma, x, u, np, r0, out),
                4 => plant_rows::<4>(phi, gamma, x, u, np, r0, out),
                6 => plant_rows::<6>(phi, gamma, x, u, np, r0, out),
                _ => plant_rows::<8>(phi, gamma, x, u, np, r0, out),
            }
            r0 += 8 * 4;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Dispatch.

/// [`re_dot`] with the implementation `isa` (the baseline if `isa` is not [`supported`]).
#[inline]
#[allow(dead_code)]
pub(crate) fn re_dot_on(isa: Isa, cr: &[f64], ci: &[f64], pr: &[f64], pi: &[f64]) -> f64 {
    re_dot_level(checked(isa), cr, ci, pr, pi)
}

#[inline]
fn re_dot_level(level: u8, cr: &[f64], ci: &[f64], pr: &[f64], pi: &[f64]) -> f64 {
    match level {
        // SAFETY: a level is used only when its features were detected at run time.
        #[cfg(all(target_arch = "x86_64", feature = "avx512"))]
        3 => unsafe { avx512::re_dot(cr, ci, pr, pi) },
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { avx2::re_dot(cr, ci, pr, pi) },
        _ => re_dot_base(cr, ci, pr, pi),
    }
}

/// `Re Σ_i (cr_i + i ci_i)(pr_i + i pi_i)` in the fixed order (lengths: multiples of 8; a
/// partial last block is ignored).
#[inline]
pub(crate) fn re_dot(cr: &[f64], ci: &[f64], pr: &[f64], pi: &[f64]) -> f64 {
    re_dot_level(level(), cr, ci, pr, pi)
}

/// [`rotate`] with the implementation `isa` (the baseline if `isa` is not [`supported`]).
#[inline]
#[allow(dead_code)]
pub(crate) fn rotate_on(isa: Isa, pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    rotate_level(checked(isa), pr, pi, rr, ri)
}

#[inline]
fn rotate_level(level: u8, pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    match level {
        // SAFETY: see `re_dot_level`.
        // The rotation alone has no AVX-512 body: the AVX2 one was faster on Zen 4 (116 vs
        // 140 cycles for 200 components, 64-byte aligned), where 512-bit stores are split.
        #[cfg(target_arch = "x86_64")]
        2 | 3 => unsafe { avx2::rotate(pr, pi, rr, ri) },
        _ => rotate_base(pr, pi, rr, ri),
    }
}

/// Advance unit phasors `p ← p·r` (lengths: multiples of 8; the shortest slice's length is
/// rotated).
#[inline]
pub(crate) fn rotate(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    rotate_level(level(), pr, pi, rr, ri)
}

/// [`advance_eval`] with the implementation `isa` (the baseline if `isa` is not
/// [`supported`]).
#[inline]
#[allow(clippy::too_many_arguments)]
#[allow(dead_code)]
pub(crate) fn advance_eval_on(
    isa: Isa,
    pr: &mut [f64],
    pi: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    advance_eval_level(checked(isa), pr, pi, rr, ri, packed_re, packed_im, out)
}

#[inline]
#[allow(clippy::too_many_arguments)]
fn advance_eval_level(
    level: u8,
    pr: &mut [f64],
    pi: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    match level {
        // SAFETY: see `re_dot_level`.
        #[cfg(all(target_arch = "x86_64", feature = "avx512"))]
        3 => unsafe { avx512::advance_eval(pr, pi, rr, ri, packed_re, packed_im, out) },
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { avx2::advance_eval(pr, pi, rr, ri, packed_re, packed_im, out) },
        _ => advance_eval_base(pr, pi, rr, ri, packed_re, packed_im, out),
    }
}

/// Advance the phasors and evaluate up to 8 packed channels (see [`pack`]) at the new phasors
/// into `out` (bitwise equal to [`rotate`] followed by [`re_dot`] on each channel; with more
/// than 8 outputs only the first 8 are written).
#[inline]
pub(crate) fn advance_eval(
    pr: &mut [f64],
    pi: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    advance_eval_level(level(), pr, pi, rr, ri, packed_re, packed_im, out)
}

/// Pack channels (each a slice of padded length) block-wise for [`advance_eval`]: per block of
/// 8 components, the 8 coefficients of channel 0, then of channel 1, ...
pub(crate) fn pack(channels: &[&[f64]]) -> Vec<f64> {
    let m = channels.len();
    let n = channels.first().map_or(0, |c| c.len());
    let mut out = vec![0.0; n * m];
    for b in 0..n / LANES {
        for (c, ch) in channels.iter().enumerate() {
            let dst = (b * m + c) * LANES;
            out[dst..dst + LANES].copy_from_slice(&ch[b * LANES..(b + 1) * LANES]);
        }
    }
    out
}

/// A column-major matrix of `nrows` rows (`m.len() / nrows` columns) with every column
/// zero-padded to [`padded`]`(nrows)` rows: the layout of Φ and Γ for [`plant_update`].
pub(crate) fn pad_columns(m: &[f64], nrows: usize) -> Vec<f64> {
    let np = padded(nrows);
    let ncols = m.len().checked_div(nrows).unwrap_or(0);
    let mut out = vec![0.0; ncols * np];
    for (dst, src) in out.chunks_exact_mut(np).zip(m.chunks_exact(nrows)) {
        dst[..nrows].copy_from_slice(src);
    }
    out
}

#[inline]
fn plant_update_level(
    level: u8,
    phi: &[f64],
    gamma: &[f64],
    x: &[f64],
    u: [f64; 2],
    out: &mut [f64],
) {
    let n = out.len();
    let np = padded(n);
    assert!(
        phi.len() >= n * np && gamma.len() >= 2 * np && x.len() >= n,
        "plant_update: Φ, Γ or x shorter than the padded layout of {n} states"
    );
    match level {
        // SAFETY: see `re_dot_level`; the lengths were checked above.
        #[cfg(all(target_arch = "x86_64", feature = "avx512"))]
        3 => unsafe { avx512::plant_update(phi, gamma, x, u, out) },
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { avx2::plant_update(phi, gamma, x, u, out) },
        _ => plant_update_base(phi, gamma, x, u, out),
    }
}

/// [`plant_update`] with the implementation `isa` (the baseline if `isa` is not
/// [`supported`]).
#[inline]
#[allow(dead_code)]
pub(crate) fn plant_update_on(
    isa: Isa,
    phi: &[f64],
    gamma: &[f64],
    x: &[f64],
    u: [f64; 2],
    out: &mut [f64],
) {
    plant_update_level(checked(isa), phi, gamma, x, u, out)
}

/// The homogeneous plant update `out ← Φ x + Γ u` of `n = out.len()` states, with Φ (n
/// columns) and Γ (2 columns) in the [`pad_columns`] layout and `x` of length ≥ n. Row `i`
/// is summed as `(γ_i0 u_0 + γ_i1 u_1) + φ_i0 x_0 + φ_i1 x_1 + …`, left to right, every
/// product and sum rounded (no FMA), on every instruction set. Panics if Φ, Γ or x is
/// shorter than that layout.
#[inline]
pub(crate) fn plant_update(phi: &[f64], gamma: &[f64], x: &[f64], u: [f64; 2], out: &mut [f64]) {
    plant_update_level(level(), phi, gamma, x, u, out)
}

// ---------------------------------------------------------------------------------------------
// Modal plant update (the exact stepper's homogeneous part in its real block-diagonal modal
// basis, `sim::stepper`): z ← e^{Λh} z + Γ_z u with Λ block diagonal, fused with the tracked
// output rows `C_j V z` and the squared norm z·z.
//
// Layout: `coef` holds 4 arrays of `np` (a multiple of 4, here `padded(n)`): `a`, `b`, `g0`,
// `g1`. Component `i` is updated as
//     z'_i = fma(a_i, z_i, fma(b_i, z_{i^1}, fma(g0_i, u_0, g1_i · u_1)))
// (`i^1` the other member of its pair: complex pairs occupy (2k, 2k+1); a real mode has
// b_i = 0), from the old z only (a pair never straddles a group of 4, so the update runs in
// place). Dot products (the tracked rows, the norm, `modal_dot`) use 4 lanes, lane `l`
// accumulating `fma(c_i, z_i, acc)` over i ≡ l (mod 4) in increasing i, combined as
// (l0 + l1) + (l2 + l3): the same bits on every instruction set and in the fused and the
// stand-alone form.

/// Lanes of the modal dot products.
const MODAL_LANES: usize = 4;

#[inline(always)]
fn modal_combine(acc: &[f64; MODAL_LANES]) -> f64 {
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

fn modal_dot_base(c: &[f64], z: &[f64]) -> f64 {
    let mut acc = [0.0f64; MODAL_LANES];
    for (cc, zz) in c.chunks_exact(MODAL_LANES).zip(z.chunks_exact(MODAL_LANES)) {
        for l in 0..MODAL_LANES {
            acc[l] = cc[l].mul_add(zz[l], acc[l]);
        }
    }
    modal_combine(&acc)
}

fn modal_step_base(coef: &[f64], z: &mut [f64], u: [f64; 2], c: &[f64], cx: &mut [f64]) -> f64 {
    let np = z.len();
    let (a, rest) = coef.split_at(np);
    let (b, rest) = rest.split_at(np);
    let (g0, g1) = rest.split_at(np);
    let m = cx.len();
    let mut acc = [[0.0f64; MODAL_LANES]; 8];
    let mut nacc = [0.0f64; MODAL_LANES];
    for v in (0..np).step_by(MODAL_LANES) {
        let old = [z[v], z[v + 1], z[v + 2], z[v + 3]];
        for l in 0..MODAL_LANES {
            let i = v + l;
            let t = g0[i].mul_add(u[0], g1[i] * u[1]);
            let t = b[i].mul_add(old[l ^ 1], t);
            let t = a[i].mul_add(old[l], t);
            z[i] = t;
            for (j, aj) in acc.iter_mut().enumerate().take(m) {
                aj[l] = c[j * np + i].mul_add(t, aj[l]);
            }
            nacc[l] = t.mul_add(t, nacc[l]);
        }
    }
    for (o, aj) in cx.iter_mut().zip(&acc) {
        *o = modal_combine(aj);
    }
    modal_combine(&nacc)
}

#[cfg(target_arch = "x86_64")]
mod modal_avx2 {
    use super::*;

    /// (l0 + l1) + (l2 + l3) of a register.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn reduce(a: __m256d) -> f64 {
        let t = _mm256_add_pd(a, _mm256_permute_pd::<0b0101>(a));
        let u = _mm256_add_pd(t, _mm256_permute2f128_pd::<1>(t, t));
        _mm256_cvtsd_f64(u)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn dot(c: &[f64], z: &[f64]) -> f64 {
        let n = c.len().min(z.len()) / MODAL_LANES * MODAL_LANES;
        let mut acc = _mm256_setzero_pd();
        for v in (0..n).step_by(MODAL_LANES) {
            // SAFETY: v + 4 ≤ n ≤ both lengths.
            unsafe {
                acc = _mm256_fmadd_pd(
                    _mm256_loadu_pd(c.as_ptr().add(v)),
                    _mm256_loadu_pd(z.as_ptr().add(v)),
                    acc,
                );
            }
        }
        reduce(acc)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn step<const M: usize>(
        coef: &[f64],
        z: &mut [f64],
        u: [f64; 2],
        c: &[f64],
        cx: &mut [f64],
    ) -> f64 {
        let np = z.len();
        let (u0, u1) = (_mm256_set1_pd(u[0]), _mm256_set1_pd(u[1]));
        let mut acc = [_mm256_setzero_pd(); M];
        let mut nacc = _mm256_setzero_pd();
        let (pa, pz, pc) = (coef.as_ptr(), z.as_mut_ptr(), c.as_ptr());
        for v in (0..np).step_by(MODAL_LANES) {
            // SAFETY: the caller checked coef ≥ 4 np, c ≥ M np and np % 4 == 0.
            unsafe {
                let zv = _mm256_loadu_pd(pz.add(v));
                let zs = _mm256_permute_pd::<0b0101>(zv);
                let t = _mm256_mul_pd(_mm256_loadu_pd(pa.add(3 * np + v)), u1);
                let t = _mm256_fmadd_pd(_mm256_loadu_pd(pa.add(2 * np + v)), u0, t);
                let t = _mm256_fmadd_pd(_mm256_loadu_pd(pa.add(np + v)), zs, t);
                let t = _mm256_fmadd_pd(_mm256_loadu_pd(pa.add(v)), zv, t);
                _mm256_storeu_pd(pz.add(v), t);
                for (j, aj) in acc.iter_mut().enumerate() {
                    *aj = _mm256_fmadd_pd(_mm256_loadu_pd(pc.add(j * np + v)), t, *aj);
                }
                nacc = _mm256_fmadd_pd(t, t, nacc);
            }
        }
        for (o, aj) in cx.iter_mut().zip(acc) {
            *o = reduce(aj);
        }
        reduce(nacc)
    }
}

#[inline]
fn modal_step_level(
    level: u8,
    coef: &[f64],
    z: &mut [f64],
    u: [f64; 2],
    c: &[f64],
    cx: &mut [f64],
) -> f64 {
    let np = z.len();
    let m = cx.len();
    assert!(
        np % MODAL_LANES == 0 && coef.len() >= 4 * np && c.len() >= m * np && m <= 8,
        "modal_step: z not padded to 4, coefficients or {m} tracked rows shorter than the layout"
    );
    #[cfg(target_arch = "x86_64")]
    if level >= 2 {
        // SAFETY: AVX2 and FMA are present (levels 2 and 3); lengths checked above.
        return unsafe {
            match m {
                0 => modal_avx2::step::<0>(coef, z, u, c, cx),
                1 => modal_avx2::step::<1>(coef, z, u, c, cx),
                2 => modal_avx2::step::<2>(coef, z, u, c, cx),
                3 => modal_avx2::step::<3>(coef, z, u, c, cx),
                4 => modal_avx2::step::<4>(coef, z, u, c, cx),
                5 => modal_avx2::step::<5>(coef, z, u, c, cx),
                6 => modal_avx2::step::<6>(coef, z, u, c, cx),
                7 => modal_avx2::step::<7>(coef, z, u, c, cx),
                _ => modal_avx2::step::<8>(coef, z, u, c, cx),
            }
        };
    }
    let _ = level;
    modal_step_base(coef, z, u, c, cx)
}

/// The modal plant update in place (layout and summation order in the comment above this
/// section): `z ← e^{Λh} z + Γ_z u`, then `cx[j] ← Σ_i c[j np + i] z_i` for the `cx.len()`
/// (≤ 8) packed rows of `c` (each of length `np = z.len()`, a multiple of 4) and the return
/// value `Σ_i z_i²`, all at the new z. Panics on a layout mismatch.
#[inline]
pub(crate) fn modal_step(
    coef: &[f64],
    z: &mut [f64],
    u: [f64; 2],
    c: &[f64],
    cx: &mut [f64],
) -> f64 {
    modal_step_level(level(), coef, z, u, c, cx)
}

/// [`modal_step`] with the implementation `isa` (the baseline if not [`supported`]; AVX-512
/// runs the AVX2 body).
#[inline]
#[allow(dead_code)]
pub(crate) fn modal_step_on(
    isa: Isa,
    coef: &[f64],
    z: &mut [f64],
    u: [f64; 2],
    c: &[f64],
    cx: &mut [f64],
) -> f64 {
    modal_step_level(checked(isa), coef, z, u, c, cx)
}

#[inline]
fn modal_dot_level(level: u8, c: &[f64], z: &[f64]) -> f64 {
    assert!(
        c.len() == z.len() && z.len() % MODAL_LANES == 0,
        "modal_dot: lengths {} and {} (equal multiples of 4 expected)",
        c.len(),
        z.len()
    );
    #[cfg(target_arch = "x86_64")]
    if level >= 2 {
        // SAFETY: AVX2 and FMA are present; lengths checked.
        return unsafe { modal_avx2::dot(c, z) };
    }
    let _ = level;
    modal_dot_base(c, z)
}

/// `Σ_i c_i z_i` in the modal lane order: bitwise the value [`modal_step`] returns for the
/// same row. Panics unless both lengths are the same multiple of 4.
#[inline]
pub(crate) fn modal_dot(c: &[f64], z: &[f64]) -> f64 {
    modal_dot_level(level(), c, z)
}

/// [`modal_dot`] with the implementation `isa`.
#[inline]
#[allow(dead_code)]
pub(crate) fn modal_dot_on(isa: Isa, c: &[f64], z: &[f64]) -> f64 {
    modal_dot_level(checked(isa), c, z)
}
