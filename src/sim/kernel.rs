//! The numerical kernels of the exact stepper: phasor rotation of the wave-component banks and
//! the real parts of complex dot products `Re Σ_i c_i p_i`, alone or fused with the rotation
//! for a packed set of tracked channels over a time block of steps, and the plant update
//! `x ← Φ x + Γ u`.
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
//! ## Time blocks
//!
//! The wave parts of the tracked channels depend on time only, so [`advance_block`] advances
//! a bank by a block of K steps at once ([`block_steps`]: K = 4 for up to 4 tracked channels,
//! 3 for 5-8): per block of 8 components it loads the rotation and the phasors once, rotates
//! K times in registers (storing every step's phasors into a slot of its own, so an
//! untracked evaluation at any step of the block sees that step's phasors), and accumulates
//! the K × M channel values from the registers, each coefficient loaded once per block of
//! steps instead of once per step. Each (step, channel) accumulator still sees the
//! components in the fixed order above, and the rotations are the successive single-step
//! ones, so the bits are those of K single steps. In the closed loop the coefficients of 6
//! channels (19.2 KB for 200 components) and the rest of the loop do not fit the 32 KB L1
//! together; a step then streamed the coefficients from L2, which blocking divides by K
//! (issue-3 run, perf, shared machine: the bank kernel went from 36 % to 21 % of the
//! iteration, about 2.2 × less time against the unchanged set-up code).
//!
//! ## Instruction sets
//!
//! Three implementations, chosen once at run time ([`Isa`]); the instruction set changes the
//! speed, never the bits:
//!
//! - baseline: portable Rust (`f64::mul_add`), whatever the compiler makes of it, one step at
//!   a time;
//! - AVX2 + FMA: explicit 256-bit intrinsics, the 8 lanes as two 4-lane halves, sub-blocks
//!   of S steps whose accumulators fit the 16 registers: both halves in one pass for
//!   S M ≤ 4 (M = 0, 1: S = 4; M = 2: S = 2; M = 3, 4: S = 1), else the low and the high half
//!   as two passes, one step at a time (M = 5-8; more steps spilled registers);
//! - AVX-512F: explicit 512-bit intrinsics, one register = the 8 fixed lanes, the whole
//!   block of K steps in one pass (K M ≤ 24 accumulators of the 32 registers; the
//!   accumulation runs channel by channel over the K rotated phasors held in registers, so
//!   each coefficient is loaded once). The rotation alone and the plant update keep the
//!   AVX2 bodies in the dispatching functions (faster on Zen 4, where 512-bit operations
//!   are split into two 256-bit halves); the plant update's AVX-512 body remains for
//!   `plant_update_on`.
//!
//! On Zen 4 the two give the same FMA throughput (two 256-bit FMA pipes); AVX-512 wins by the
//! 32 registers (a whole time block of 6 channels in registers, no second pass). Floor of
//! the time-blocked kernel: (2M + 4) × 25 double-pumped FMA/multiply cycles per step for 200
//! components, 400 cycles for M = 6.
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
        let (x, y) = (pr[i], pi[i]);
        pr[i] = x.mul_add(rr[i], -(y * ri[i]));
        pi[i] = x.mul_add(ri[i], y * rr[i]);
    }
}

fn rotate_base(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    rotate_scalar(pr, pi, rr, ri);
}

/// Rotate slot `src` of the phasors into slot `dst` (slot `s` at `s ncp`; `src == dst` in
/// place), as [`rotate_scalar`] does.
fn rotate_slot_base(
    ph_re: &mut [f64],
    ph_im: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    ncp: usize,
    src: usize,
    dst: usize,
) {
    for i in 0..ncp {
        let (x, y) = (ph_re[src * ncp + i], ph_im[src * ncp + i]);
        ph_re[dst * ncp + i] = x.mul_add(rr[i], -(y * ri[i]));
        ph_im[dst * ncp + i] = x.mul_add(ri[i], y * rr[i]);
    }
}

/// One step at a time: the rotation into the next slot with stores, then the loads-only
/// accumulation of all channels at it.
#[allow(clippy::too_many_arguments)]
fn advance_block_base(
    steps: usize,
    ncp: usize,
    m: usize,
    ph_re: &mut [f64],
    ph_im: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    kr: &[f64],
    ki: &[f64],
    out: &mut [f64],
) {
    for j in 0..steps {
        let src = if j == 0 { steps - 1 } else { j - 1 };
        rotate_slot_base(ph_re, ph_im, rr, ri, ncp, src, j);
        let (pr, pi) = (
            &ph_re[j * ncp..(j + 1) * ncp],
            &ph_im[j * ncp..(j + 1) * ncp],
        );
        let o = &mut out[j * m..(j + 1) * m];
        match m {
            0 => {}
            1 => accumulate_base::<1>(pr, pi, kr, ki, o),
            2 => accumulate_base::<2>(pr, pi, kr, ki, o),
            3 => accumulate_base::<3>(pr, pi, kr, ki, o),
            4 => accumulate_base::<4>(pr, pi, kr, ki, o),
            5 => accumulate_base::<5>(pr, pi, kr, ki, o),
            6 => accumulate_base::<6>(pr, pi, kr, ki, o),
            7 => accumulate_base::<7>(pr, pi, kr, ki, o),
            _ => accumulate_base::<8>(pr, pi, kr, ki, o),
        }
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

    /// `S` steps of the time-blocked kernel for `M` channels: per block of 8 components,
    /// rotate the phasors of slot `src` `S` times in registers, storing step `j` into slot
    /// `dst + j`, and accumulate every channel of every step from the registers (`S × M`
    /// accumulators), so the coefficients are read once per `S` steps. The values of step
    /// `j` go to `out[(dst + j) M ..]`.
    ///
    /// The caller guarantees: `ncp` a multiple of 8, the slots `src` and `dst .. dst + S`
    /// within `ph_re`, `ph_im` (slot `s` at `s ncp`), `rr`, `ri` ≥ `ncp`, `kr`, `ki` ≥
    /// `M ncp` and `out` ≥ `(dst + S) M` values.
    #[inline]
    #[target_feature(enable = "avx512f")]
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    unsafe fn block<const S: usize, const M: usize>(
        ncp: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        src: usize,
        dst: usize,
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        let mut acc = [[_mm512_setzero_pd(); M]; S];
        let (pr, pi) = (ph_re.as_mut_ptr(), ph_im.as_mut_ptr());
        for b in 0..ncp / LANES {
            let o = b * LANES;
            let k = b * M * LANES;
            // SAFETY: the caller's bounds.
            unsafe {
                let c = _mm512_loadu_pd(rr.as_ptr().add(o));
                let d = _mm512_loadu_pd(ri.as_ptr().add(o));
                let mut x = _mm512_loadu_pd(pr.add(src * ncp + o));
                let mut y = _mm512_loadu_pd(pi.add(src * ncp + o));
                let mut xs = [x; S];
                let mut ys = [y; S];
                for j in 0..S {
                    (x, y) = rot(x, y, c, d);
                    _mm512_storeu_pd(pr.add((dst + j) * ncp + o), x);
                    _mm512_storeu_pd(pi.add((dst + j) * ncp + o), y);
                    (xs[j], ys[j]) = (x, y);
                }
                // Channel by channel, so each coefficient is loaded once into a register.
                for ch in 0..M {
                    let e = k + ch * LANES;
                    let a = _mm512_loadu_pd(kr.as_ptr().add(e));
                    let b = _mm512_loadu_pd(ki.as_ptr().add(e));
                    for j in 0..S {
                        acc[j][ch] = _mm512_fmadd_pd(a, xs[j], acc[j][ch]);
                        acc[j][ch] = _mm512_fnmadd_pd(b, ys[j], acc[j][ch]);
                    }
                }
            }
        }
        for (j, aj) in acc.iter().enumerate() {
            for (ch, a) in aj.iter().enumerate() {
                out[(dst + j) * M + ch] = reduce(*a);
            }
        }
    }

    /// `steps` steps (slot `steps − 1` → slots 0, 1, …) for `M` channels, in sub-blocks of
    /// `S` steps, then single steps.
    #[inline]
    #[target_feature(enable = "avx512f")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn blocks<const S: usize, const M: usize>(
        steps: usize,
        ncp: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        let mut src = steps - 1;
        let mut dst = 0;
        // SAFETY (all calls): the caller's bounds (see `advance_block`) cover slots 0..steps.
        while dst + S <= steps {
            unsafe { block::<S, M>(ncp, ph_re, ph_im, src, dst, rr, ri, kr, ki, out) };
            src = dst + S - 1;
            dst += S;
        }
        while dst < steps {
            unsafe { block::<1, M>(ncp, ph_re, ph_im, src, dst, rr, ri, kr, ki, out) };
            src = dst;
            dst += 1;
        }
    }

    /// See [`super::advance_block`]; the caller checked the lengths.
    #[target_feature(enable = "avx512f")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn advance_block(
        steps: usize,
        ncp: usize,
        m: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        macro_rules! run {
            ($s:literal, $m:literal) => {
                blocks::<$s, $m>(steps, ncp, ph_re, ph_im, rr, ri, kr, ki, out)
            };
        }
        // SAFETY: the caller's bounds.
        unsafe {
            match m {
                0 => run!(4, 0),
                1 => run!(4, 1),
                2 => run!(4, 2),
                3 => run!(4, 3),
                4 => run!(4, 4),
                5 => run!(3, 5),
                6 => run!(3, 6),
                7 => run!(3, 7),
                _ => run!(3, 8),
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

    /// `S` steps of one half of every block (`h` = 0: lanes 0-3, 4: lanes 4-7) for `M`
    /// channels, as `avx512::block` does for whole blocks; returns the accumulators.
    /// Caller: the bounds of `avx512::block`.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn block_half<const S: usize, const M: usize>(
        ncp: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        src: usize,
        dst: usize,
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        h: usize,
    ) -> [[__m256d; M]; S] {
        let mut acc = [[_mm256_setzero_pd(); M]; S];
        let (pr, pi) = (ph_re.as_mut_ptr(), ph_im.as_mut_ptr());
        for b in 0..ncp / LANES {
            let o = b * LANES + h;
            let k = b * M * LANES + h;
            // SAFETY: the caller's bounds.
            unsafe {
                let c = _mm256_loadu_pd(rr.as_ptr().add(o));
                let d = _mm256_loadu_pd(ri.as_ptr().add(o));
                let mut x = _mm256_loadu_pd(pr.add(src * ncp + o));
                let mut y = _mm256_loadu_pd(pi.add(src * ncp + o));
                for (j, aj) in acc.iter_mut().enumerate() {
                    (x, y) = rot(x, y, c, d);
                    _mm256_storeu_pd(pr.add((dst + j) * ncp + o), x);
                    _mm256_storeu_pd(pi.add((dst + j) * ncp + o), y);
                    for (ch, a) in aj.iter_mut().enumerate() {
                        let e = k + ch * LANES;
                        *a = _mm256_fmadd_pd(_mm256_loadu_pd(kr.as_ptr().add(e)), x, *a);
                        *a = _mm256_fnmadd_pd(_mm256_loadu_pd(ki.as_ptr().add(e)), y, *a);
                    }
                }
            }
        }
        acc
    }

    /// Both halves of every block in one pass (for `S M ≤ 4`: the `4 S M` accumulators and
    /// the 8 phasor and rotation registers fit the 16), so that the chains of the two
    /// halves run side by side.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    unsafe fn block_both<const S: usize, const M: usize>(
        ncp: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        src: usize,
        dst: usize,
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
    ) -> ([[__m256d; M]; S], [[__m256d; M]; S]) {
        let mut lo = [[_mm256_setzero_pd(); M]; S];
        let mut hi = [[_mm256_setzero_pd(); M]; S];
        let (pr, pi) = (ph_re.as_mut_ptr(), ph_im.as_mut_ptr());
        for b in 0..ncp / LANES {
            let o = b * LANES;
            let k = b * M * LANES;
            // SAFETY: the caller's bounds.
            unsafe {
                let (s, r) = (src * ncp + o, o + 4);
                let (cl, dl) = (
                    _mm256_loadu_pd(rr.as_ptr().add(o)),
                    _mm256_loadu_pd(ri.as_ptr().add(o)),
                );
                let (ch_, dh) = (
                    _mm256_loadu_pd(rr.as_ptr().add(r)),
                    _mm256_loadu_pd(ri.as_ptr().add(r)),
                );
                let (mut xl, mut yl) = (_mm256_loadu_pd(pr.add(s)), _mm256_loadu_pd(pi.add(s)));
                let (mut xh, mut yh) = (
                    _mm256_loadu_pd(pr.add(s + 4)),
                    _mm256_loadu_pd(pi.add(s + 4)),
                );
                for j in 0..S {
                    (xl, yl) = rot(xl, yl, cl, dl);
                    (xh, yh) = rot(xh, yh, ch_, dh);
                    let t = (dst + j) * ncp + o;
                    _mm256_storeu_pd(pr.add(t), xl);
                    _mm256_storeu_pd(pr.add(t + 4), xh);
                    _mm256_storeu_pd(pi.add(t), yl);
                    _mm256_storeu_pd(pi.add(t + 4), yh);
                    for ch in 0..M {
                        let (a, e) = (
                            kr.as_ptr().add(k + ch * LANES),
                            ki.as_ptr().add(k + ch * LANES),
                        );
                        lo[j][ch] = _mm256_fmadd_pd(_mm256_loadu_pd(a), xl, lo[j][ch]);
                        hi[j][ch] = _mm256_fmadd_pd(_mm256_loadu_pd(a.add(4)), xh, hi[j][ch]);
                        lo[j][ch] = _mm256_fnmadd_pd(_mm256_loadu_pd(e), yl, lo[j][ch]);
                        hi[j][ch] = _mm256_fnmadd_pd(_mm256_loadu_pd(e.add(4)), yh, hi[j][ch]);
                    }
                }
            }
        }
        (lo, hi)
    }

    /// `S` steps for `M` channels (slot `src` → slots `dst..dst + S`): both halves in one
    /// pass when their accumulators fit the registers, else the low and the high half as
    /// two passes. Caller: the bounds of `avx512::block`.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn block<const S: usize, const M: usize>(
        ncp: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        src: usize,
        dst: usize,
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        // SAFETY: the caller's bounds.
        let (lo, hi) = unsafe {
            if S * M <= 4 {
                block_both::<S, M>(ncp, ph_re, ph_im, src, dst, rr, ri, kr, ki)
            } else {
                (
                    block_half::<S, M>(ncp, ph_re, ph_im, src, dst, rr, ri, kr, ki, 0),
                    block_half::<S, M>(ncp, ph_re, ph_im, src, dst, rr, ri, kr, ki, 4),
                )
            }
        };
        for j in 0..S {
            for ch in 0..M {
                out[(dst + j) * M + ch] = reduce(lo[j][ch], hi[j][ch]);
            }
        }
    }

    /// `steps` steps for `M` channels in sub-blocks of `S` steps, then single steps.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    unsafe fn blocks<const S: usize, const M: usize>(
        steps: usize,
        ncp: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        let mut src = steps - 1;
        let mut dst = 0;
        // SAFETY (all calls): the caller's bounds (see `advance_block`) cover slots 0..steps.
        while dst + S <= steps {
            unsafe { block::<S, M>(ncp, ph_re, ph_im, src, dst, rr, ri, kr, ki, out) };
            src = dst + S - 1;
            dst += S;
        }
        while dst < steps {
            unsafe { block::<1, M>(ncp, ph_re, ph_im, src, dst, rr, ri, kr, ki, out) };
            src = dst;
            dst += 1;
        }
    }

    /// See [`super::advance_block`]; the caller checked the lengths. Sub-blocks of `S`
    /// steps with `S M` accumulators: both halves in one pass for S M ≤ 4, else one half
    /// per pass, one step at a time (with 2 steps of 5 or 6 channels LLVM spilled 24-36
    /// registers per block).
    #[target_feature(enable = "avx2,fma")]
    #[allow(clippy::too_many_arguments)]
    pub(super) unsafe fn advance_block(
        steps: usize,
        ncp: usize,
        m: usize,
        ph_re: &mut [f64],
        ph_im: &mut [f64],
        rr: &[f64],
        ri: &[f64],
        kr: &[f64],
        ki: &[f64],
        out: &mut [f64],
    ) {
        macro_rules! run {
            ($s:literal, $m:literal) => {
                blocks::<$s, $m>(steps, ncp, ph_re, ph_im, rr, ri, kr, ki, out)
            };
        }
        // SAFETY: the caller's bounds.
        unsafe {
            match m {
                0 => run!(4, 0),
                1 => run!(4, 1),
                2 => run!(2, 2),
                3 => run!(1, 3),
                4 => run!(1, 4),
                5 => run!(1, 5),
                6 => run!(1, 6),
                7 => run!(1, 7),
                _ => run!(1, 8),
            }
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
/// rotated). The reference of the phasor bits in the tests; the stepper rotates with
/// [`advance_block`].
#[inline]
#[allow(dead_code)]
pub(crate) fn rotate(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    rotate_level(level(), pr, pi, rr, ri)
}

/// Steps per time block of a bank with `m` tracked channels: the phasor slots it keeps (see
/// [`advance_block`]). A function of `m` only, not of the instruction set, so the slots and
/// the bits are the same everywhere.
pub(crate) const fn block_steps(m: usize) -> usize {
    if m <= 4 {
        4
    } else {
        3
    }
}

/// [`advance_block`] with the implementation `isa` (the baseline if `isa` is not
/// [`supported`]).
#[inline]
#[allow(clippy::too_many_arguments)]
#[allow(dead_code)]
pub(crate) fn advance_block_on(
    isa: Isa,
    steps: usize,
    ncp: usize,
    ph_re: &mut [f64],
    ph_im: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    advance_block_level(
        checked(isa),
        steps,
        ncp,
        ph_re,
        ph_im,
        rr,
        ri,
        packed_re,
        packed_im,
        out,
    )
}

#[inline]
#[allow(clippy::too_many_arguments)]
fn advance_block_level(
    level: u8,
    steps: usize,
    ncp: usize,
    ph_re: &mut [f64],
    ph_im: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    if steps == 0 || ncp == 0 {
        return;
    }
    let m = out.len() / steps;
    assert!(
        ncp.is_multiple_of(LANES)
            && m <= 8
            && out.len() == steps * m
            && ph_re.len() >= steps * ncp
            && ph_im.len() >= steps * ncp
            && rr.len() >= ncp
            && ri.len() >= ncp
            && packed_re.len() >= m * ncp
            && packed_im.len() >= m * ncp,
        "advance_block: {steps} slots of {ncp} components, {} outputs: lengths do not match",
        out.len()
    );
    let (kr, ki) = (packed_re, packed_im);
    match level {
        // SAFETY: see `re_dot_level`; the lengths were checked above.
        #[cfg(target_arch = "x86_64")]
        3 => unsafe { avx512::advance_block(steps, ncp, m, ph_re, ph_im, rr, ri, kr, ki, out) },
        #[cfg(target_arch = "x86_64")]
        2 => unsafe { avx2::advance_block(steps, ncp, m, ph_re, ph_im, rr, ri, kr, ki, out) },
        _ => advance_block_base(steps, ncp, m, ph_re, ph_im, rr, ri, kr, ki, out),
    }
}

/// Advance the phasors by `steps` steps and evaluate `m = out.len() / steps` (at most 8)
/// packed channels (see [`pack`]) at each of them. The phasors are `steps` slots of `ncp`
/// (a multiple of 8) components, slot `s` at `s ncp` in `ph_re`, `ph_im`: slot `steps − 1`
/// holds those of the current step k on entry; on return slot `j` holds those of step
/// k + 1 + j (the successive rotations, bitwise what `steps` calls of [`rotate`] give) and
/// `out[j m + c]` channel `c` at them (bitwise [`re_dot`] of its coefficients at slot `j`).
/// The coefficients are read once per sub-block of steps whose accumulators fit the
/// registers (AVX-512: 4 steps for m ≤ 6, 3 for m = 7, 8). Panics if a length does not
/// match.
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) fn advance_block(
    steps: usize,
    ncp: usize,
    ph_re: &mut [f64],
    ph_im: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    advance_block_level(
        level(),
        steps,
        ncp,
        ph_re,
        ph_im,
        rr,
        ri,
        packed_re,
        packed_im,
        out,
    )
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
    let m = out.len().min(8);
    let ncp = pr.len();
    advance_block_on(
        isa,
        1,
        ncp,
        pr,
        pi,
        rr,
        ri,
        packed_re,
        packed_im,
        &mut out[..m],
    )
}

/// One step of [`advance_block`] in place: advance the phasors (length a multiple of 8) and
/// evaluate up to 8 packed channels at the new phasors into `out` (with more than 8 outputs
/// only the first 8 are written).
#[inline]
#[allow(dead_code)]
pub(crate) fn advance_eval(
    pr: &mut [f64],
    pi: &mut [f64],
    rr: &[f64],
    ri: &[f64],
    packed_re: &[f64],
    packed_im: &[f64],
    out: &mut [f64],
) {
    let m = out.len().min(8);
    let ncp = pr.len();
    advance_block(1, ncp, pr, pi, rr, ri, packed_re, packed_im, &mut out[..m])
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
        np.is_multiple_of(MODAL_LANES) && coef.len() >= 4 * np && c.len() >= m * np && m <= 8,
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
        c.len() == z.len() && z.len().is_multiple_of(MODAL_LANES),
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
