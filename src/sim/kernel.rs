//! The numerical kernels of the exact stepper: the wave parts of tracked output channels
//! over a time block of steps by the three-term recurrence of sampled sinusoids
//! ([`recur_block`], and [`recur_eval`] for one channel on demand), phasor rotation, the real
//! parts of complex dot products `Re Σ_i c_i p_i`, and the plant updates `x ← Φ x + Γ u`
//! (dense) and `z ← e^{Λh} z + Γ_z u` (modal).
//!
//! ## Bitwise reproducibility
//!
//! Every bank kernel accumulates in the same fixed order: 8 lanes (component `i` goes to lane
//! `i mod 8`), each lane adds the terms of its components in increasing `i`, lanes combined
//! as `((a0+a1)+(a2+a3)) + ((a4+a5)+(a6+a7))`. Component arrays are zero-padded to a
//! multiple of 8 (padding: phasor 0, rotation 0, coefficient 0), so there is no tail. The
//! terms: `acc ← fma(c_re, p_re, acc)` then `acc ← fma(−c_im, p_im, acc)` for [`re_dot`];
//! `acc ← acc + r_k` with the recurrence values `r_k` of [`recur_block`]. The phasor update
//! is `p ← (fma(x, c, −y d), fma(x, d, y c))`. The plant update sums each row in column
//! order without fusing, `o_i ← (γ_i0 u_0 + γ_i1 u_1)`, then `o_i ← o_i + φ_ij x_j` for
//! j = 0, 1, … (the order of the column-AXPY loop it replaced, so the bits did not change).
//! `f64::mul_add` is correctly rounded whether the CPU has an FMA unit or not, and
//! `fmadd(a, b, c)`, `fmsub(a, b, c)` and `fnmadd(a, b, c) = −(a·b) + c` are the
//! single-rounding `fma(a, b, c)`, `fma(a, b, −c)` and `fma(−a, b, c)`, so the result is the
//! same bit pattern on every machine, for the block and the on-demand kernel alike (a channel
//! evaluated on demand equals the tracked value).
//!
//! ## Time blocks
//!
//! The wave parts of the tracked channels depend on time only, so a bank computes those of
//! a block of [`BLOCK`] = 16 steps at once. Within a block it does not rotate phasors: the
//! real part `r_k = Re(c e^{i(φ + kθ)})` of each component and channel obeys
//! `r_k = 2 cos θ · r_{k−1} − r_{k−2}`, one fused multiply-add per step, plus one add into
//! the step's accumulator, from the two anchors r_0, r_1 (dot products with the block's
//! first two phasors). Against the rotation and complex dot product of every step it
//! replaced (two fused multiply-adds per channel and four operations of rotation per
//! component and step, the main `wpc_sea_state5_rcs` run: 40 % of the closed loop), that is about half the
//! arithmetic, and the adds go to the adder pipes, which the old kernel left idle. The
//! anchors are rotated by e^{i16θ} once per block, so the recurrence's rounding never runs
//! longer than 15 steps (bound in [`recur_block`]).
//!
//! ## Instruction sets
//!
//! Three implementations, chosen once at run time ([`Isa`]); the instruction set changes the
//! speed, never the bits:
//!
//! - baseline: portable Rust (`f64::mul_add`), whatever the compiler makes of it;
//! - AVX2 + FMA: explicit 256-bit intrinsics, the 8 lanes as two 4-lane halves (for the
//!   block kernel two passes per channel, the 16 accumulators of a half in registers);
//! - AVX-512F: explicit 512-bit intrinsics, one register = the 8 fixed lanes; the block
//!   kernel runs channel by channel with the 16 step accumulators in registers and four
//!   blocks of 8 components per iteration (four independent recurrence chains: each step
//!   waits for the previous one's 4-cycle fused multiply-add, and two chains left the FMA
//!   pipes idle half the time: 610 → 521 ns per 6-channel block on Zen 5), and reduces the
//!   accumulators by a transposition (8 accumulators into one register) instead of one by
//!   one. The modal update has its own AVX-512 body (half the instructions of the AVX2 one:
//!   19.4 → 10.4 ns per 30-state step on Zen 5). The rotation alone, the on-demand
//!   evaluation and the dense plant update keep the AVX2 bodies in the dispatching
//!   functions (the rotation and the plant update were faster so on Zen 4, where 512-bit
//!   operations are split into two 256-bit halves); the plant update's AVX-512 body remains
//!   for `plant_update_on`.
//!
//! Explicit intrinsics because LLVM's own vectorisation of these loops for AVX-512 used
//! gathers and scatters (3-5 × slower than AVX2). The `_mm512` intrinsics need rustc 1.89
//! (the crate's `rust-version`).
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
    if std::arch::is_x86_feature_detected!("avx512f") {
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
        (pr[i], pi[i]) = rot_scalar(pr[i], pi[i], rr[i], ri[i]);
    }
}

fn rotate_base(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    rotate_scalar(pr, pi, rr, ri);
}

/// One rotation `x·r` with the rotation kernel's roundings.
#[inline(always)]
fn rot_scalar(x: f64, y: f64, c: f64, d: f64) -> (f64, f64) {
    (x.mul_add(c, -(y * d)), x.mul_add(d, y * c))
}

fn block_anchors_base(p: [&mut [f64]; 2], q: [&mut [f64]; 2], b: [&[f64]; 2], r: [&[f64]; 2]) {
    let [pr, pi] = p;
    let [qr, qi] = q;
    let [br, bi] = b;
    let [rr, ri] = r;
    for i in 0..pr.len() {
        let (x, y) = rot_scalar(pr[i], pi[i], br[i], bi[i]);
        (pr[i], pi[i]) = (x, y);
        (qr[i], qi[i]) = rot_scalar(x, y, rr[i], ri[i]);
    }
}

/// The anchor value `Re(c p) = fma(c_re, p_re, −(c_im p_im))` of one component.
#[inline(always)]
fn anchor_scalar(cr: f64, ci: f64, pr: f64, pi: f64) -> f64 {
    cr.mul_add(pr, -(ci * pi))
}

/// Channel `c` of the packed channels `kr`, `ki` (`m` of them) over a whole time block:
/// `acc[k]` lane `l` gets `r_k` of every component `i ≡ l (mod 8)` in increasing `i`.
#[allow(clippy::too_many_arguments)]
fn recur_channel_base(
    ncp: usize,
    m: usize,
    c: usize,
    p: [&[f64]; 4],
    tc: &[f64],
    kr: &[f64],
    ki: &[f64],
) -> [[f64; LANES]; BLOCK] {
    let [pr, pi, qr, qi] = p;
    let mut acc = [[0.0f64; LANES]; BLOCK];
    for b in 0..ncp / LANES {
        let o = b * LANES;
        let kk = (b * m + c) * LANES;
        for l in 0..LANES {
            let (cr, ci) = (kr[kk + l], ki[kk + l]);
            let mut r0 = anchor_scalar(cr, ci, pr[o + l], pi[o + l]);
            let mut r1 = anchor_scalar(cr, ci, qr[o + l], qi[o + l]);
            acc[0][l] += r0;
            acc[1][l] += r1;
            let t = tc[o + l];
            for a in acc.iter_mut().skip(2) {
                let r2 = t.mul_add(r1, -r0);
                a[l] += r2;
                (r0, r1) = (r1, r2);
            }
        }
    }
    acc
}

#[allow(clippy::too_many_arguments)]
fn recur_block_base(
    ncp: usize,
    m: usize,
    p: [&[f64]; 4],
    tc: &[f64],
    kr: &[f64],
    ki: &[f64],
    out: &mut [f64],
) {
    for c in 0..m {
        let acc = recur_channel_base(ncp, m, c, p, tc, kr, ki);
        for (k, a) in acc.iter().enumerate() {
            out[k * m + c] = combine(a);
        }
    }
}

fn recur_eval_base(cr: &[f64], ci: &[f64], p: [&[f64]; 4], tc: &[f64], k: usize) -> f64 {
    let [pr, pi, qr, qi] = p;
    let mut acc = [0.0f64; LANES];
    for b in 0..cr.len() / LANES {
        let o = b * LANES;
        for (l, a) in acc.iter_mut().enumerate() {
            let i = o + l;
            *a += recur_scalar(cr[i], ci[i], pr[i], pi[i], qr[i], qi[i], tc[i], k);
        }
    }
    combine(&acc)
}

/// `r_k` of one component (the recurrence of [`recur_block`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn recur_scalar(cr: f64, ci: f64, pr: f64, pi: f64, qr: f64, qi: f64, t: f64, k: usize) -> f64 {
    let mut r0 = anchor_scalar(cr, ci, pr, pi);
    if k == 0 {
        return r0;
    }
    let mut r1 = anchor_scalar(cr, ci, qr, qi);
    for _ in 1..k {
        let r2 = t.mul_add(r1, -r0);
        (r0, r1) = (r1, r2);
    }
    r1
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
// AVX-512F bodies: one 512-bit register = the 8 lanes of a block.

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use super::*;

    /// Lanes → `((a0+a1)+(a2+a3)) + ((a4+a5)+(a6+a7))` in registers (a store and 8 scalar
    /// reloads would stall on store forwarding): swap neighbours and add, swap pairs within
    /// 256 bits and add, swap the 256-bit halves and add; lane 0 then holds the combination
    /// (each sum `x + y` is bitwise `y + x`).
    #[inline]
    #[target_feature(enable = "avx512f")]
    pub(super) fn reduce(a: __m512d) -> f64 {
        let t = _mm512_add_pd(a, _mm512_permute_pd::<0x55>(a));
        let u = _mm512_add_pd(t, _mm512_permutex_pd::<0x4E>(t));
        let v = _mm512_add_pd(u, _mm512_shuffle_f64x2::<0x4E>(u, u));
        _mm512_cvtsd_f64(v)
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

    /// Eight accumulators → one register whose lane `k` is `((a_k0+a_k1)+(a_k2+a_k3)) +
    /// ((a_k4+a_k5)+(a_k6+a_k7))` of accumulator `k`: a transposing reduction (neighbour
    /// lanes of two accumulators, then 128-bit lanes of two pairs, then of two quads), so
    /// each sum pairs exactly the terms of [`combine`].
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn reduce8(a: &[__m512d]) -> __m512d {
        let pair = |x: __m512d, y: __m512d| {
            _mm512_add_pd(_mm512_unpacklo_pd(x, y), _mm512_unpackhi_pd(x, y))
        };
        let quad = |x: __m512d, y: __m512d| {
            _mm512_add_pd(
                _mm512_shuffle_f64x2::<0x88>(x, y),
                _mm512_shuffle_f64x2::<0xDD>(x, y),
            )
        };
        let (s01, s23) = (pair(a[0], a[1]), pair(a[2], a[3]));
        let (s45, s67) = (pair(a[4], a[5]), pair(a[6], a[7]));
        quad(quad(s01, s23), quad(s45, s67))
    }

    /// The recurrence block of [`super::recur_block`]: channel by channel, per block of 8
    /// components the two anchors from `p` and `q`, then `r_k = fmsub(t, r_{k−1}, r_{k−2})`
    /// for k = 2..15, each step's value added to its own accumulator (16 in registers).
    ///
    /// Caller: `ncp` a multiple of 8, every phasor array and `tc` ≥ `ncp`, `kr`, `ki` ≥
    /// `m ncp`, `out` ≥ `16 m`.
    #[target_feature(enable = "avx512f")]
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    pub(super) unsafe fn recur_block(
        ncp: usize,
        m: usize,
        p: [&[f64]; 4],
        tc: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        let [pr, pi, qr, qi] = p;
        // The anchors r_0, r_1 and 2 cos ωh of the 8 components at `o`.
        let anchors = |o: usize, kk: usize| {
            // SAFETY: the caller's bounds.
            unsafe {
                let cr = _mm512_loadu_pd(kr.as_ptr().add(kk));
                let ci = _mm512_loadu_pd(ki.as_ptr().add(kk));
                let x = _mm512_loadu_pd(pr.as_ptr().add(o));
                let y = _mm512_loadu_pd(pi.as_ptr().add(o));
                let r0 = _mm512_fmsub_pd(cr, x, _mm512_mul_pd(ci, y));
                let x = _mm512_loadu_pd(qr.as_ptr().add(o));
                let y = _mm512_loadu_pd(qi.as_ptr().add(o));
                let r1 = _mm512_fmsub_pd(cr, x, _mm512_mul_pd(ci, y));
                (r0, r1, _mm512_loadu_pd(tc.as_ptr().add(o)))
            }
        };
        let nb = ncp / LANES;
        // G blocks of 8 components at a time: G independent recurrence chains (each step of
        // a chain waits on its previous fused multiply-add, 4 cycles), their values added
        // to each step's accumulator in component order (block b before block b + 1), so
        // the grouping changes no bit.
        #[inline]
        #[target_feature(enable = "avx512f")]
        fn groups<const G: usize>(
            acc: &mut [__m512d; BLOCK],
            b: usize,
            anchors: &impl Fn(usize) -> (__m512d, __m512d, __m512d),
        ) {
            let mut r0 = [_mm512_setzero_pd(); G];
            let mut r1 = [_mm512_setzero_pd(); G];
            let mut t = [_mm512_setzero_pd(); G];
            for g in 0..G {
                (r0[g], r1[g], t[g]) = anchors(b + g);
            }
            for g in 0..G {
                acc[0] = _mm512_add_pd(acc[0], r0[g]);
            }
            for g in 0..G {
                acc[1] = _mm512_add_pd(acc[1], r1[g]);
            }
            for k in 2..BLOCK {
                let mut r2 = [_mm512_setzero_pd(); G];
                for g in 0..G {
                    r2[g] = _mm512_fmsub_pd(t[g], r1[g], r0[g]);
                }
                for g in 0..G {
                    acc[k] = _mm512_add_pd(acc[k], r2[g]);
                }
                r0 = r1;
                r1 = r2;
            }
        }
        for c in 0..m {
            let mut acc = [_mm512_setzero_pd(); BLOCK];
            let at = |b: usize| anchors(b * LANES, (b * m + c) * LANES);
            let mut b = 0;
            while b + 4 <= nb {
                groups::<4>(&mut acc, b, &at);
                b += 4;
            }
            match nb - b {
                3 => groups::<3>(&mut acc, b, &at),
                2 => groups::<2>(&mut acc, b, &at),
                1 => groups::<1>(&mut acc, b, &at),
                _ => {}
            }
            let mut v = [0.0f64; BLOCK];
            // SAFETY: v holds 16 values.
            unsafe {
                _mm512_storeu_pd(v.as_mut_ptr(), reduce8(&acc[..8]));
                _mm512_storeu_pd(v.as_mut_ptr().add(LANES), reduce8(&acc[8..]));
            }
            for (k, x) in v.iter().enumerate() {
                out[k * m + c] = *x;
            }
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

    /// Rotate the 4 values at `o` in place (caller: o + 4 ≤ every length).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rot_at(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64], o: usize) {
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

    /// [`super::block_anchors`] (caller: every slice ≥ `p[0].len()`, a multiple of 4).
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn block_anchors(
        p: [&mut [f64]; 2],
        q: [&mut [f64]; 2],
        b: [&[f64]; 2],
        r: [&[f64]; 2],
    ) {
        let n = p[0].len();
        let ld = |s: &[f64], o: usize| {
            // SAFETY: o + 4 ≤ n ≤ the slice's length (the caller's bound).
            unsafe { _mm256_loadu_pd(s.as_ptr().add(o)) }
        };
        let [pr, pi] = p;
        let [qr, qi] = q;
        for o in (0..n).step_by(4) {
            let (x, y) = rot(ld(pr, o), ld(pi, o), ld(b[0], o), ld(b[1], o));
            let (u, v) = rot(x, y, ld(r[0], o), ld(r[1], o));
            // SAFETY: as for the loads.
            unsafe {
                _mm256_storeu_pd(pr.as_mut_ptr().add(o), x);
                _mm256_storeu_pd(pi.as_mut_ptr().add(o), y);
                _mm256_storeu_pd(qr.as_mut_ptr().add(o), u);
                _mm256_storeu_pd(qi.as_mut_ptr().add(o), v);
            }
        }
    }

    /// Half `h` (0: lanes 0-3, 4: lanes 4-7) of channel `c` over a time block, as
    /// `avx512::recur_block` does for whole blocks of 8; the 16 accumulators are stored to
    /// `acc[k]`. Caller: the bounds of `avx512::recur_block`.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    unsafe fn recur_half(
        ncp: usize,
        m: usize,
        c: usize,
        h: usize,
        p: [&[f64]; 4],
        tc: &[f64],
        kr: &[f64],
        ki: &[f64],
        acc: &mut [[f64; 4]; BLOCK],
    ) {
        let mut a = [_mm256_setzero_pd(); BLOCK];
        for b in 0..ncp / LANES {
            let o = b * LANES + h;
            let kk = (b * m + c) * LANES + h;
            // SAFETY: the caller's bounds.
            unsafe {
                let (mut r0, mut r1, t) = anchors(kr, ki, kk, p, tc, o);
                a[0] = _mm256_add_pd(a[0], r0);
                a[1] = _mm256_add_pd(a[1], r1);
                for k in 2..BLOCK {
                    let r2 = _mm256_fmsub_pd(t, r1, r0);
                    a[k] = _mm256_add_pd(a[k], r2);
                    (r0, r1) = (r1, r2);
                }
            }
        }
        for k in 0..BLOCK {
            // SAFETY: acc[k] holds 4 values.
            unsafe { _mm256_storeu_pd(acc[k].as_mut_ptr(), a[k]) };
        }
    }

    /// The anchors r_0 = Re(c p), r_1 = Re(c q) and 2 cos ωh of the 4 components at `o`,
    /// with their coefficients at `kk` of `cr`, `ci`. Caller: kk + 4 ≤ the coefficients'
    /// lengths, o + 4 ≤ every phasor array's and `tc`'s.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn anchors(
        cr: &[f64],
        ci: &[f64],
        kk: usize,
        p: [&[f64]; 4],
        tc: &[f64],
        o: usize,
    ) -> (__m256d, __m256d, __m256d) {
        let [pr, pi, qr, qi] = p;
        // SAFETY: the caller's bounds.
        unsafe {
            let a = _mm256_loadu_pd(cr.as_ptr().add(kk));
            let b = _mm256_loadu_pd(ci.as_ptr().add(kk));
            let x = _mm256_loadu_pd(pr.as_ptr().add(o));
            let y = _mm256_loadu_pd(pi.as_ptr().add(o));
            let r0 = _mm256_fmsub_pd(a, x, _mm256_mul_pd(b, y));
            let x = _mm256_loadu_pd(qr.as_ptr().add(o));
            let y = _mm256_loadu_pd(qi.as_ptr().add(o));
            let r1 = _mm256_fmsub_pd(a, x, _mm256_mul_pd(b, y));
            (r0, r1, _mm256_loadu_pd(tc.as_ptr().add(o)))
        }
    }

    /// [`super::recur_block`] with 256-bit registers: per channel, the low and the high
    /// half of every block of 8 as two passes. Caller: the bounds of `avx512::recur_block`.
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn recur_block(
        ncp: usize,
        m: usize,
        p: [&[f64]; 4],
        tc: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        let mut lo = [[0.0f64; 4]; BLOCK];
        let mut hi = [[0.0f64; 4]; BLOCK];
        for c in 0..m {
            // SAFETY: the caller's bounds.
            unsafe {
                recur_half(ncp, m, c, 0, p, tc, kr, ki, &mut lo);
                recur_half(ncp, m, c, 4, p, tc, kr, ki, &mut hi);
            }
            for k in 0..BLOCK {
                let (l, h) = (&lo[k], &hi[k]);
                out[k * m + c] = ((l[0] + l[1]) + (l[2] + l[3])) + ((h[0] + h[1]) + (h[2] + h[3]));
            }
        }
    }

    /// `r_k` of 4 components at `o` (the recurrence of [`super::recur_block`]).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn recur_at(
        cr: &[f64],
        ci: &[f64],
        p: [&[f64]; 4],
        tc: &[f64],
        k: usize,
        o: usize,
    ) -> __m256d {
        // SAFETY: the caller's bounds (o + 4 ≤ every length).
        unsafe {
            let (mut r0, mut r1, t) = anchors(cr, ci, o, p, tc, o);
            if k == 0 {
                return r0;
            }
            for _ in 1..k {
                let r2 = _mm256_fmsub_pd(t, r1, r0);
                (r0, r1) = (r1, r2);
            }
            r1
        }
    }

    /// [`super::recur_eval`] (one channel at offset `k`). Caller: every slice ≥ `cr.len()`,
    /// a multiple of 8.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn recur_eval(
        cr: &[f64],
        ci: &[f64],
        p: [&[f64]; 4],
        tc: &[f64],
        k: usize,
    ) -> f64 {
        let (mut lo, mut hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
        for b in 0..cr.len() / LANES {
            let o = b * LANES;
            // SAFETY: the caller's bounds.
            unsafe {
                lo = _mm256_add_pd(lo, recur_at(cr, ci, p, tc, k, o));
                hi = _mm256_add_pd(hi, recur_at(cr, ci, p, tc, k, o + 4));
            }
        }
        reduce(lo, hi)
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
        #[cfg(target_arch = "x86_64")]
        3 => unsafe { avx512::re_dot(cr, ci, pr, pi) },
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { avx2::re_dot(cr, ci, pr, pi) },
        _ => re_dot_base(cr, ci, pr, pi),
    }
}

/// `Re Σ_i (cr_i + i ci_i)(pr_i + i pi_i)` in the fixed order (lengths: multiples of 8; a
/// partial last block is ignored).
#[inline]
#[allow(dead_code)]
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
/// rotated). The stepper rotates its block anchors with it.
#[inline]
#[allow(dead_code)]
pub(crate) fn rotate(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    rotate_level(level(), pr, pi, rr, ri)
}

#[inline]
fn block_anchors_level(
    level: u8,
    p: [&mut [f64]; 2],
    q: [&mut [f64]; 2],
    b: [&[f64]; 2],
    r: [&[f64]; 2],
) {
    let n = p[0].len();
    assert!(
        n.is_multiple_of(LANES)
            && p[1].len() == n
            && q.iter().all(|s| s.len() == n)
            && b.iter().chain(&r).all(|s| s.len() >= n),
        "block_anchors: lengths do not match"
    );
    match level {
        // SAFETY: AVX2 and FMA are present (levels 2 and 3; no AVX-512 body, as for
        // `rotate`); lengths checked above.
        #[cfg(target_arch = "x86_64")]
        2 | 3 => unsafe { avx2::block_anchors(p, q, b, r) },
        _ => block_anchors_base(p, q, b, r),
    }
}

/// The next time block's anchors in one pass: `p ← p·b` (the block rotation e^{iω 16h}),
/// then `q ← p·r` (the step rotation, from the new p), each product with [`rotate`]'s
/// roundings: bitwise `rotate(p, b)` followed by a copy of p rotated by r, in one pass over
/// the components instead of three (lengths: p and q equal, a multiple of 8; b and r at
/// least as long).
#[inline]
pub(crate) fn block_anchors(
    p: [&mut [f64]; 2],
    q: [&mut [f64]; 2],
    b: [&[f64]; 2],
    r: [&[f64]; 2],
) {
    block_anchors_level(level(), p, q, b, r)
}

/// [`block_anchors`] with the implementation `isa`.
#[inline]
#[allow(dead_code)]
pub(crate) fn block_anchors_on(
    isa: Isa,
    p: [&mut [f64]; 2],
    q: [&mut [f64]; 2],
    b: [&[f64]; 2],
    r: [&[f64]; 2],
) {
    block_anchors_level(checked(isa), p, q, b, r)
}

/// Steps per time block of the wave-component banks ([`recur_block`]), on every instruction
/// set and for any number of tracked channels, so that the blocks (and the bits) are the
/// same everywhere.
pub(crate) const BLOCK: usize = 16;

/// [`recur_block`] with the implementation `isa` (the baseline if `isa` is not
/// [`supported`]).
#[inline]
#[allow(dead_code)]
pub(crate) fn recur_block_on(
    isa: Isa,
    ncp: usize,
    p: [&[f64]; 4],
    tc: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    recur_block_level(checked(isa), ncp, p, tc, packed_re, packed_im, out)
}

#[inline]
fn recur_block_level(
    level: u8,
    ncp: usize,
    p: [&[f64]; 4],
    tc: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    let m = out.len() / BLOCK;
    assert!(
        ncp.is_multiple_of(LANES)
            && out.len() == BLOCK * m
            && p.iter().all(|s| s.len() >= ncp)
            && tc.len() >= ncp
            && packed_re.len() >= m * ncp
            && packed_im.len() >= m * ncp,
        "recur_block: {ncp} components, {} outputs: lengths do not match",
        out.len()
    );
    if m == 0 || ncp == 0 {
        out.iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    let (kr, ki) = (packed_re, packed_im);
    match level {
        // SAFETY: see `re_dot_level`; the lengths were checked above.
        #[cfg(target_arch = "x86_64")]
        3 => unsafe { avx512::recur_block(ncp, m, p, tc, kr, ki, out) },
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { avx2::recur_block(ncp, m, p, tc, kr, ki, out) },
        _ => recur_block_base(ncp, m, p, tc, kr, ki, out),
    }
}

/// The wave parts of `m = out.len() / BLOCK` packed channels (see [`pack`]) at the
/// [`BLOCK`] steps k = 0..15 of a time block, by the three-term recurrence of a sampled
/// sinusoid: for component `i` with coefficient `c_i`, phasor `p_i = e^{iω_i t_b}` at the
/// block's first step, `q_i = p_i e^{iω_i h}` (`p` = [p_re, p_im, q_re, q_im]) and
/// `t_i = 2 cos ω_i h` (`tc`),
///
/// `r_0 = Re(c p) = fma(c_re, p_re, −(c_im p_im))`, `r_1 = Re(c q)` (the same form),
/// `r_k = fma(t, r_{k−1}, −r_{k−2})` (k ≥ 2),
///
/// the Chebyshev recurrence `cos((k+1)θ + φ) = 2 cos θ cos(kθ + φ) − cos((k−1)θ + φ)` of
/// `r_k = Re(c_i e^{iω_i t_{b+k}})`. Each step's values accumulate in the fixed 8-lane order
/// (`acc ← acc + r_k`, lanes combined as `((a0+a1)+(a2+a3))+((a4+a5)+(a6+a7))`), so
/// `out[k m + j]` is bitwise [`recur_eval`] of channel `j` at offset `k` on every
/// instruction set. One fused multiply-add and one add per component, channel and step
/// (the rotation and complex dot product it replaced cost two fused multiply-adds per
/// channel plus four operations of rotation per component and step).
///
/// Rounding: a rounding δ at step j reaches step k as δ·sin((k−j)θ)/sin θ, at most (k − j)δ,
/// so the per-step roundings add at most ~k²/2 u |c_i| by k = 15 (≈ 1.4·10⁻¹⁴ |c_i|);
/// `t_i` rounded to the nearest double changes the recurrence's frequency by at most
/// u/(2 sin θ_i) per step, i.e. an error below k·u|c_i|/(2 sin θ_i) (1.7·10⁻¹³ |c_i| at
/// θ = ω h = 0.01). Nothing accumulates beyond a block: the next block starts from
/// phasors rotated by `e^{iω_i 16 h}`.
///
/// Panics if a length does not match (phasor arrays and `tc` ≥ `ncp`, a multiple of 8;
/// packed channels ≥ `m ncp`).
#[inline]
pub(crate) fn recur_block(
    ncp: usize,
    p: [&[f64]; 4],
    tc: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    recur_block_level(level(), ncp, p, tc, packed_re, packed_im, out)
}

/// [`recur_eval`] with the implementation `isa` (the baseline if `isa` is not
/// [`supported`]).
#[inline]
#[allow(dead_code)]
pub(crate) fn recur_eval_on(
    isa: Isa,
    cr: &[f64],
    ci: &[f64],
    p: [&[f64]; 4],
    tc: &[f64],
    k: usize,
) -> f64 {
    recur_eval_level(checked(isa), cr, ci, p, tc, k)
}

#[inline]
fn recur_eval_level(
    level: u8,
    cr: &[f64],
    ci: &[f64],
    p: [&[f64]; 4],
    tc: &[f64],
    k: usize,
) -> f64 {
    let n = cr.len();
    assert!(
        n.is_multiple_of(LANES) && ci.len() >= n && p.iter().all(|s| s.len() >= n) && tc.len() >= n,
        "recur_eval: {n} coefficients: lengths do not match"
    );
    match level {
        // SAFETY: see `re_dot_level`; the lengths were checked above. The AVX2 body serves
        // AVX-512 machines too (an evaluation on demand, not the hot path).
        #[cfg(target_arch = "x86_64")]
        2 | 3 => unsafe { avx2::recur_eval(cr, ci, p, tc, k) },
        _ => recur_eval_base(cr, ci, p, tc, k),
    }
}

/// One channel (coefficients `cr`, `ci`, a multiple of 8 long) at step `k` of a time block,
/// bitwise what [`recur_block`] gives for it: `Re Σ_i c_i e^{iω_i t_{b+k}}` by the same
/// recurrence from the same phasors. Costs k + 2 operations per component.
#[inline]
pub(crate) fn recur_eval(cr: &[f64], ci: &[f64], p: [&[f64]; 4], tc: &[f64], k: usize) -> f64 {
    recur_eval_level(level(), cr, ci, p, tc, k)
}

/// Pack channels (each a slice of padded length) block-wise for [`recur_block`]: per block of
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
        #[cfg(target_arch = "x86_64")]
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
    // The AVX2 body also on AVX-512 machines: what the default build ran before AVX-512 was
    // enabled by default (the AVX-512 body measured 1.1 × slower on Zen 4 for 14 states).
    plant_update_level(level().min(2), phi, gamma, x, u, out)
}

// ---------------------------------------------------------------------------------------------
// Modal plant update (the exact stepper's homogeneous part in its real block-diagonal modal
// basis, `sim::stepper`): z ← e^{Λh} z + Γ_z u with Λ block diagonal, fused with the tracked
// output rows `C_j V z` and the squared norm z·z.
//
// Layout: `coef` holds 4 arrays of `np` (a multiple of 8, here `padded(n)`): `a`, `b`, `g0`,
// `g1`. Component `i` is updated as
//     z'_i = fma(a_i, z_i, fma(b_i, z_{i^1}, fma(g0_i, u_0, g1_i · u_1)))
// (`i^1` the other member of its pair: complex pairs occupy (2k, 2k+1); a real mode has
// b_i = 0), from the old z only (a pair never straddles a group of 8, so the update runs in
// place). Dot products (the tracked rows, the norm, `modal_dot`) use the wave kernels' 8
// lanes: lane `l` accumulates `fma(c_i, z_i, acc)` over i ≡ l (mod 8) in increasing i, and
// the lanes combine as ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7)): the same bits on
// every instruction set and in the fused and the stand-alone form. (Four lanes until
// 2026-12: eight halve the dependent fused multiply-adds of a row, and let AVX-512 take a
// group of 8 in one register.)

/// Lanes of the modal dot products.
const MODAL_LANES: usize = LANES;

fn modal_dot_base(c: &[f64], z: &[f64]) -> f64 {
    let mut acc = [0.0f64; MODAL_LANES];
    for (cc, zz) in c.chunks_exact(MODAL_LANES).zip(z.chunks_exact(MODAL_LANES)) {
        for l in 0..MODAL_LANES {
            acc[l] = cc[l].mul_add(zz[l], acc[l]);
        }
    }
    combine(&acc)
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
        let mut old = [0.0f64; MODAL_LANES];
        old.copy_from_slice(&z[v..v + MODAL_LANES]);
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
        *o = combine(aj);
    }
    combine(&nacc)
}

#[cfg(target_arch = "x86_64")]
mod modal_avx2 {
    use super::*;

    /// (l0 + l1) + (l2 + l3) of a register.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn reduce4(a: __m256d) -> f64 {
        let t = _mm256_add_pd(a, _mm256_permute_pd::<0b0101>(a));
        let u = _mm256_add_pd(t, _mm256_permute2f128_pd::<1>(t, t));
        _mm256_cvtsd_f64(u)
    }

    /// The 8-lane combination of lanes 0-3 (`lo`) and 4-7 (`hi`).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn reduce(lo: __m256d, hi: __m256d) -> f64 {
        reduce4(lo) + reduce4(hi)
    }

    #[target_feature(enable = "avx2,fma")]
    pub(super) fn dot(c: &[f64], z: &[f64]) -> f64 {
        let n = c.len().min(z.len()) / MODAL_LANES * MODAL_LANES;
        let (mut lo, mut hi) = (_mm256_setzero_pd(), _mm256_setzero_pd());
        for v in (0..n).step_by(MODAL_LANES) {
            // SAFETY: v + 8 ≤ n ≤ both lengths.
            unsafe {
                let (pc, pz) = (c.as_ptr().add(v), z.as_ptr().add(v));
                lo = _mm256_fmadd_pd(_mm256_loadu_pd(pc), _mm256_loadu_pd(pz), lo);
                hi = _mm256_fmadd_pd(_mm256_loadu_pd(pc.add(4)), _mm256_loadu_pd(pz.add(4)), hi);
            }
        }
        reduce(lo, hi)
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
        // Lanes 0-3 and 4-7 of each row's accumulator.
        let mut acc = [[_mm256_setzero_pd(); 2]; M];
        let mut nacc = [_mm256_setzero_pd(); 2];
        let (pa, pz, pc) = (coef.as_ptr(), z.as_mut_ptr(), c.as_ptr());
        for w in (0..np).step_by(MODAL_LANES) {
            for half in 0..2 {
                let v = w + 4 * half;
                // SAFETY: the caller checked coef ≥ 4 np, c ≥ M np and np % 8 == 0.
                unsafe {
                    let zv = _mm256_loadu_pd(pz.add(v));
                    let zs = _mm256_permute_pd::<0b0101>(zv);
                    let t = _mm256_mul_pd(_mm256_loadu_pd(pa.add(3 * np + v)), u1);
                    let t = _mm256_fmadd_pd(_mm256_loadu_pd(pa.add(2 * np + v)), u0, t);
                    let t = _mm256_fmadd_pd(_mm256_loadu_pd(pa.add(np + v)), zs, t);
                    let t = _mm256_fmadd_pd(_mm256_loadu_pd(pa.add(v)), zv, t);
                    _mm256_storeu_pd(pz.add(v), t);
                    for (j, aj) in acc.iter_mut().enumerate() {
                        aj[half] =
                            _mm256_fmadd_pd(_mm256_loadu_pd(pc.add(j * np + v)), t, aj[half]);
                    }
                    nacc[half] = _mm256_fmadd_pd(t, t, nacc[half]);
                }
            }
        }
        for (o, aj) in cx.iter_mut().zip(acc) {
            *o = reduce(aj[0], aj[1]);
        }
        reduce(nacc[0], nacc[1])
    }
}

#[cfg(target_arch = "x86_64")]
mod modal_avx512 {
    use super::*;

    #[target_feature(enable = "avx512f")]
    pub(super) fn dot(c: &[f64], z: &[f64]) -> f64 {
        let n = c.len().min(z.len()) / MODAL_LANES * MODAL_LANES;
        let mut acc = _mm512_setzero_pd();
        for v in (0..n).step_by(MODAL_LANES) {
            // SAFETY: v + 8 ≤ n ≤ both lengths.
            unsafe {
                acc = _mm512_fmadd_pd(
                    _mm512_loadu_pd(c.as_ptr().add(v)),
                    _mm512_loadu_pd(z.as_ptr().add(v)),
                    acc,
                );
            }
        }
        avx512::reduce(acc)
    }

    #[target_feature(enable = "avx512f")]
    pub(super) fn step<const M: usize>(
        coef: &[f64],
        z: &mut [f64],
        u: [f64; 2],
        c: &[f64],
        cx: &mut [f64],
    ) -> f64 {
        let np = z.len();
        let (u0, u1) = (_mm512_set1_pd(u[0]), _mm512_set1_pd(u[1]));
        let mut acc = [_mm512_setzero_pd(); M];
        let mut nacc = _mm512_setzero_pd();
        let (pa, pz, pc) = (coef.as_ptr(), z.as_mut_ptr(), c.as_ptr());
        for v in (0..np).step_by(MODAL_LANES) {
            // SAFETY: the caller checked coef ≥ 4 np, c ≥ M np and np % 8 == 0.
            unsafe {
                let zv = _mm512_loadu_pd(pz.add(v));
                let zs = _mm512_permute_pd::<0x55>(zv);
                let t = _mm512_mul_pd(_mm512_loadu_pd(pa.add(3 * np + v)), u1);
                let t = _mm512_fmadd_pd(_mm512_loadu_pd(pa.add(2 * np + v)), u0, t);
                let t = _mm512_fmadd_pd(_mm512_loadu_pd(pa.add(np + v)), zs, t);
                let t = _mm512_fmadd_pd(_mm512_loadu_pd(pa.add(v)), zv, t);
                _mm512_storeu_pd(pz.add(v), t);
                for (j, aj) in acc.iter_mut().enumerate() {
                    *aj = _mm512_fmadd_pd(_mm512_loadu_pd(pc.add(j * np + v)), t, *aj);
                }
                nacc = _mm512_fmadd_pd(t, t, nacc);
            }
        }
        for (o, aj) in cx.iter_mut().zip(acc) {
            *o = avx512::reduce(aj);
        }
        avx512::reduce(nacc)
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
        np.is_multiple_of(MODAL_LANES) && coef.len() >= 4 * np && c.len() >= m * np && m <= 8,
        "modal_step: z not padded to 8, coefficients or {m} tracked rows shorter than the layout"
    );
    // The row count as a const generic (the accumulators stay in registers).
    #[cfg(target_arch = "x86_64")]
    macro_rules! by_rows {
        ($body:ident) => {
            match m {
                0 => $body::step::<0>(coef, z, u, c, cx),
                1 => $body::step::<1>(coef, z, u, c, cx),
                2 => $body::step::<2>(coef, z, u, c, cx),
                3 => $body::step::<3>(coef, z, u, c, cx),
                4 => $body::step::<4>(coef, z, u, c, cx),
                5 => $body::step::<5>(coef, z, u, c, cx),
                6 => $body::step::<6>(coef, z, u, c, cx),
                7 => $body::step::<7>(coef, z, u, c, cx),
                _ => $body::step::<8>(coef, z, u, c, cx),
            }
        };
    }
    #[cfg(target_arch = "x86_64")]
    if level >= 3 {
        // SAFETY: AVX-512F is present (level 3); lengths checked above.
        return unsafe { by_rows!(modal_avx512) };
    }
    #[cfg(target_arch = "x86_64")]
    if level >= 2 {
        // SAFETY: AVX2 and FMA are present (level 2); lengths checked above.
        return unsafe { by_rows!(modal_avx2) };
    }
    let _ = level;
    modal_step_base(coef, z, u, c, cx)
}

/// The modal plant update in place (layout and summation order in the comment above this
/// section): `z ← e^{Λh} z + Γ_z u`, then `cx[j] ← Σ_i c[j np + i] z_i` for the `cx.len()`
/// (≤ 8) packed rows of `c` (each of length `np = z.len()`, a multiple of 8) and the return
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

/// [`modal_step`] with the implementation `isa` (the baseline if not [`supported`]).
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
        c.len() == z.len() && z.len().is_multiple_of(MODAL_LANES),
        "modal_dot: lengths {} and {} (equal multiples of 8 expected)",
        c.len(),
        z.len()
    );
    #[cfg(target_arch = "x86_64")]
    if level >= 3 {
        // SAFETY: AVX-512F is present; lengths checked.
        return unsafe { modal_avx512::dot(c, z) };
    }
    #[cfg(target_arch = "x86_64")]
    if level >= 2 {
        // SAFETY: AVX2 and FMA are present; lengths checked.
        return unsafe { modal_avx2::dot(c, z) };
    }
    let _ = level;
    modal_dot_base(c, z)
}

/// `Σ_i c_i z_i` in the modal lane order: bitwise the value [`modal_step`] returns for the
/// same row. Panics unless both lengths are the same multiple of 8.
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
