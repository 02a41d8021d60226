//! # Deterministic pseudo-random numbers
//!
//! Every seeded result of the crate (wave phases, frequency jitter, NSGA-II draws, test data)
//! comes from [`Rng`]: the `rand_xoshiro` crate's xoshiro256** (Blackman & Vigna 2018), seeded
//! through SplitMix64 (Steele, Lea & Flood 2014) as its authors recommend, with the `rand`
//! crate's distributions on top. The streams are fixed by the algorithms, so a seed gives the
//! same numbers on every platform. Not for cryptography.
//!
//! What each draw is, exactly (the tests below pin the first values):
//!
//! - [`Rng::next_u64`]: the raw xoshiro256** output; [`Rng::new`] fills the four state words
//!   with the first four SplitMix64 outputs of the seed (`SeedableRng::seed_from_u64`).
//! - [`Rng::uniform`]: `rand`'s `StandardUniform` for `f64`, the top 53 bits of one raw value
//!   times 2⁻⁵³, in `[0, 1)`.
//! - [`Rng::uniform_in`]: `rand`'s `Uniform` float sampler, `[lo, hi)`.
//! - [`Rng::below`]: `rand`'s `random_range(0..n)` (one widening multiply; a second draw
//!   only in the rare zone near 2⁶⁴ that would bias the result).
//! - [`Rng::normal`]: `rand_distr`'s `StandardNormal` (ziggurat).
//! - [`Rng::shuffle`]: `rand`'s `SliceRandom::shuffle`.
//!
//! [`Rng`] also implements `rand`'s `RngCore`, so any `rand`/`rand_distr` distribution can
//! sample from it.
//!
//! ## References
//!
//! 1. D. Blackman, S. Vigna, "Scrambled linear pseudorandom number generators",
//!    *ACM Trans. Math. Softw.* 47 (2021), doi:10.1145/3460772.
//! 2. G. L. Steele, D. Lea, C. H. Flood, "Fast splittable pseudorandom number generators",
//!    OOPSLA 2014, doi:10.1145/2660193.2660195.
//! 3. D. Lemire, "Fast random integer generation in an interval", *ACM Trans. Model. Comput.
//!    Simul.* 29 (2019), doi:10.1145/3230636 (the widening-multiply range reduction).

use rand::seq::SliceRandom;
use rand::{Rng as _, RngCore, SeedableRng};
use rand_distr::StandardNormal;
use rand_xoshiro::{SplitMix64, Xoshiro256StarStar};

/// Multiplier that spreads stream numbers over the seed space in [`Rng::with_stream`].
const STREAM_MULTIPLIER: u64 = 0xD1B5_4A32_D192_ED03;

/// One SplitMix64 output for `state` (the generator's first value when seeded with it); a
/// well-mixed 64-bit hash of `state`.
#[inline]
pub fn splitmix64_of(state: u64) -> u64 {
    SplitMix64::seed_from_u64(state).next_u64()
}

/// The crate's seeded generator: xoshiro256** from `rand_xoshiro`, SplitMix64-seeded.
///
/// Serialises as its four state words (`{"s": [u64; 4]}`), so a checkpoint resumes the stream
/// exactly where it stopped.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(transparent)]
pub struct Rng(Xoshiro256StarStar);

impl Rng {
    /// A generator seeded from `seed` (any value, including 0).
    pub fn new(seed: u64) -> Self {
        Self(Xoshiro256StarStar::seed_from_u64(seed))
    }

    /// An independent stream for `(seed, stream)`: use one stream per purpose (phases, jitter,
    /// ...) so that changing how many numbers one purpose draws does not shift the others.
    /// The generator is seeded with the second SplitMix64 output of
    /// `seed ^ stream · 0xD1B54A32D192ED03`.
    pub fn with_stream(seed: u64, stream: u64) -> Self {
        let mut sm = SplitMix64::seed_from_u64(seed ^ stream.wrapping_mul(STREAM_MULTIPLIER));
        let _ = sm.next_u64();
        Self::new(sm.next_u64())
    }

    /// Next raw 64-bit value.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        self.0.random::<f64>()
    }

    /// Uniform in `[lo, hi)` (`lo < hi`, both finite).
    #[inline]
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.random_range(lo..hi)
    }

    /// Uniform integer in `0..n` (`n > 0`).
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0, "Rng::below needs n > 0");
        self.0.random_range(0..n)
    }

    /// Standard normal deviate.
    pub fn normal(&mut self) -> f64 {
        self.0.sample(StandardNormal)
    }

    /// Shuffle a slice in place (uniformly over its permutations).
    pub fn shuffle<T>(&mut self, v: &mut [T]) {
        v.shuffle(&mut self.0);
    }
}

impl RngCore for Rng {
    #[inline]
    fn next_u32(&mut self) -> u32 {
        self.0.next_u32()
    }

    #[inline]
    fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    #[inline]
    fn fill_bytes(&mut self, dst: &mut [u8]) {
        self.0.fill_bytes(dst);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The algorithms behind the streams, written out: a change of crate version that changed
    /// any of them would fail here before it changed a seeded result.
    fn splitmix_step(state: &mut u64) -> u64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn xoshiro_reference(seed: u64, n: usize) -> Vec<u64> {
        let mut sm = seed;
        let mut s = [0u64; 4];
        for w in &mut s {
            *w = splitmix_step(&mut sm);
        }
        (0..n)
            .map(|_| {
                let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
                let t = s[1] << 17;
                s[2] ^= s[0];
                s[3] ^= s[1];
                s[1] ^= s[2];
                s[0] ^= s[3];
                s[2] ^= t;
                s[3] = s[3].rotate_left(45);
                result
            })
            .collect()
    }

    #[test]
    fn splitmix_known_answer() {
        // First outputs of SplitMix64 from state 0 (reference implementation by Vigna).
        assert_eq!(splitmix64_of(0), 0xE220_A839_7B1D_CDAF);
        let mut s = 0u64;
        assert_eq!(splitmix_step(&mut s), 0xE220_A839_7B1D_CDAF);
        assert_eq!(splitmix_step(&mut s), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(splitmix64_of(0x9E37_79B9_7F4A_7C15), 0x6E78_9E6A_A1B9_65F4);
    }

    #[test]
    fn raw_stream_is_xoshiro256starstar_seeded_by_splitmix() {
        for seed in [0, 1, 42, 2026, u64::MAX] {
            let mut r = Rng::new(seed);
            let got: Vec<u64> = (0..1000).map(|_| r.next_u64()).collect();
            assert_eq!(got, xoshiro_reference(seed, 1000), "seed {seed}");
        }
        // seeded streams: seed of the generator = 2nd SplitMix64 output of the mixed seed
        let mut sm = 42 ^ 7u64.wrapping_mul(STREAM_MULTIPLIER);
        let _ = splitmix_step(&mut sm);
        let inner = splitmix_step(&mut sm);
        let mut r = Rng::with_stream(42, 7);
        let got: Vec<u64> = (0..100).map(|_| r.next_u64()).collect();
        assert_eq!(got, xoshiro_reference(inner, 100));
    }

    #[test]
    fn uniform_is_top_53_bits() {
        let raw = xoshiro_reference(99, 1000);
        let mut r = Rng::new(99);
        for x in raw {
            let expect = (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            assert_eq!(r.uniform().to_bits(), expect.to_bits());
        }
    }

    #[test]
    fn checkpoint_form_is_the_state_words() {
        let mut sm = 3u64;
        let words: Vec<u64> = (0..4).map(|_| splitmix_step(&mut sm)).collect();
        let fresh = serde_json::to_string(&Rng::new(3)).unwrap();
        assert_eq!(
            fresh,
            format!(
                "{{\"s\":[{},{},{},{}]}}",
                words[0], words[1], words[2], words[3]
            )
        );
        // a generator restored mid-stream continues the stream exactly
        let mut a = Rng::new(3);
        a.next_u64();
        let mut b: Rng = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
    }

    #[test]
    fn same_seed_same_stream() {
        let mut a = Rng::new(42);
        let mut b = Rng::new(42);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let mut c = Rng::with_stream(42, 1);
        let mut d = Rng::with_stream(42, 2);
        assert_ne!(c.next_u64(), d.next_u64());
    }

    #[test]
    fn uniform_moments() {
        let mut r = Rng::new(7);
        let n = 200_000;
        let (mut m1, mut m2) = (0.0, 0.0);
        for _ in 0..n {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            m1 += u;
            m2 += u * u;
        }
        m1 /= n as f64;
        m2 /= n as f64;
        assert!((m1 - 0.5).abs() < 3e-3);
        assert!((m2 - 1.0 / 3.0).abs() < 3e-3);
        for _ in 0..10_000 {
            let x = r.uniform_in(-2.0, 0.5);
            assert!((-2.0..0.5).contains(&x));
        }
    }

    #[test]
    fn normal_moments() {
        let mut r = Rng::new(11);
        let n = 200_000;
        let (mut m1, mut m2) = (0.0, 0.0);
        for _ in 0..n {
            let x = r.normal();
            m1 += x;
            m2 += x * x;
        }
        m1 /= n as f64;
        m2 /= n as f64;
        assert!(m1.abs() < 1e-2);
        assert!((m2 - 1.0).abs() < 1e-2);
    }

    #[test]
    fn below_is_in_range_and_covers() {
        let mut r = Rng::new(3);
        let mut seen = [false; 7];
        for _ in 0..1000 {
            let k = r.below(7) as usize;
            seen[k] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn shuffle_is_a_permutation() {
        let mut r = Rng::new(5);
        let mut v: Vec<u32> = (0..50).collect();
        r.shuffle(&mut v);
        assert_ne!(v, (0..50).collect::<Vec<_>>());
        v.sort_unstable();
        assert_eq!(v, (0..50).collect::<Vec<_>>());
    }
}
