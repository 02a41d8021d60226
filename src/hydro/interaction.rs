//! # When is the 2-D twin-hull interaction realised at forward speed?
//!
//! A coupled twin-hull section (both demihulls in one 2-D boundary-integral problem, hydro.md
//! §2.3) is a **steady state** of the 2-D cross-flow: the waves radiated by one demihull have
//! crossed the gap, been reflected by the other and come back infinitely often. This is what
//! gives the near-trapped-wave (gap) resonances of 2-D twin sections (the damping falls to
//! almost zero and the added mass changes sign near ν p ≈ 1-1.3, p half the centre spacing,
//! and again at higher ν). At forward speed the cross-flow at a fixed plane of the water is
//! not stationary: it starts when the bow passes and ends when the transom has passed, a
//! passage time `L/U`. Waves radiated by one hull reach the other only downstream (hydro.md
//! §2.3, after Faltinsen 2005, *Hydrodynamics of High-Speed Marine Vehicles*, ch. on
//! catamaran seakeeping \[not verified here\]).
//!
//! This module quantifies that with the 2-D group velocity. At the first gap resonance,
//! `ω₁ = √(g/p)` (ν₁ p = 1, the low end of hydro.md §2.3's range, which gives the slowest
//! waves and so the most round trips: the criterion errs towards keeping interaction), the
//! energy of the radiated waves crosses the inner gap `d = 2p − B_wl` at `c_g = g/(2ω₁)`.
//! The number of round trips of the gap that fit in the passage time is
//!
//! ```text
//! N = (L/U) / (2 d / c_g) = g L / (4 U d ω₁)
//! ```
//!
//! A standing wave between the hulls needs at least the reflected wave to come back and be
//! reflected again, N ≥ 2 ([`MIN_GAP_ROUND_TRIPS`]); the 2-D resonances are sharp (quality
//! factors of tens to thousands on the WPC) and would need many more. With N below that, the
//! `"interaction": "auto"` scenario mode solves every section as 2 × demihull, which
//! neglects the single-crossing interaction that is partly realised at low encounter
//! frequencies (a known bias of this choice, stated in the scenario notes that use it; a
//! 2.5-D method, hydro.md §5, would resolve it). At U = 0 the coupled section is kept.
//!
//! On the WPC model (L 3.9 m, centre spacing 0.91 m, waterline beam 0.175 m: d = 0.735 m,
//! ω₁ = 4.64 rad/s) N = 2.80/U\[m/s\]: 1.13 at Fn 0.4, 0.91 at Fn 0.5, 0.76 at 3.7 m/s, so
//! `auto` selects 2 × demihull at all the paper's speeds and the coupled sections below
//! U = 1.40 m/s (Fn 0.23).

use serde::{Deserialize, Serialize};

/// Fewest round trips of the gap, within the passage time L/U, for which the coupled 2-D
/// twin section (a standing wave between the hulls) is used by the `auto` mode.
pub const MIN_GAP_ROUND_TRIPS: f64 = 2.0;

/// The numbers of the interaction criterion for one hull and speed (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InteractionCriterion {
    /// Inner gap between the demihulls at the waterline, d = s − B_wl \[m\].
    pub gap_m: f64,
    /// First gap resonance ω₁ = √(2g/s) (ν₁ p = 1, p = s/2) \[rad/s\].
    pub omega_gap_rad_s: f64,
    /// Time of one round trip of the gap at the group velocity g/(2ω₁) \[s\].
    pub round_trip_s: f64,
    /// Passage time L/U \[s\] (infinite at U = 0).
    pub passage_s: f64,
    /// Round trips within the passage, N = passage / round trip (infinite at U = 0).
    pub round_trips: f64,
    /// True when N ≥ [`MIN_GAP_ROUND_TRIPS`]: the coupled twin section is used.
    pub realised: bool,
}

/// The criterion for a catamaran of waterline length `length_m`, centre spacing `spacing_m`,
/// largest demihull waterline beam `beam_m`, at speed `speed_mps` (≥ 0) and gravity `g`.
/// `None` for a monohull (`spacing_m` = 0) or non-finite input.
pub fn interaction_criterion(
    length_m: f64,
    spacing_m: f64,
    beam_m: f64,
    speed_mps: f64,
    g: f64,
) -> Option<InteractionCriterion> {
    let finite = [length_m, spacing_m, beam_m, speed_mps, g]
        .iter()
        .all(|v| v.is_finite());
    if !finite || spacing_m <= 0.0 || length_m <= 0.0 || g <= 0.0 || speed_mps < 0.0 {
        return None;
    }
    let gap_m = (spacing_m - beam_m).max(0.0);
    let omega_gap_rad_s = (2.0 * g / spacing_m).sqrt();
    let c_g = g / (2.0 * omega_gap_rad_s);
    let round_trip_s = 2.0 * gap_m / c_g;
    let passage_s = if speed_mps > 0.0 {
        length_m / speed_mps
    } else {
        f64::INFINITY
    };
    let round_trips = if round_trip_s > 0.0 {
        passage_s / round_trip_s
    } else {
        f64::INFINITY
    };
    Some(InteractionCriterion {
        gap_m,
        omega_gap_rad_s,
        round_trip_s,
        passage_s,
        round_trips,
        realised: round_trips >= MIN_GAP_ROUND_TRIPS,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn wpc_model_numbers_and_the_speed_where_auto_switches() {
        let g = 9.81;
        let c = |u: f64| interaction_criterion(3.9, 0.91, 0.1747227, u, g).unwrap();
        // N = g L / (4 U d ω1)
        let w1 = (2.0f64 * g / 0.91).sqrt();
        let d = 0.91 - 0.1747227;
        assert_relative_eq!(c(1.0).omega_gap_rad_s, w1, max_relative = 1e-14);
        assert_relative_eq!(
            c(3.7).round_trips,
            g * 3.9 / (4.0 * 3.7 * d * w1),
            max_relative = 1e-12
        );
        assert!((c(3.7).round_trips - 0.758).abs() < 0.01);
        let fn04 = 0.4 * (g * 3.9f64).sqrt();
        assert!((c(fn04).round_trips - 1.13).abs() < 0.01);
        assert!(!c(fn04).realised && !c(3.7).realised);
        // switch speed: N = 2
        let u_switch = g * 3.9 / (4.0 * MIN_GAP_ROUND_TRIPS * d * w1);
        assert!(c(0.999 * u_switch).realised && !c(1.001 * u_switch).realised);
        assert!((u_switch - 1.40).abs() < 0.01);
        // zero speed: the coupled section; monohull: no criterion
        assert!(c(0.0).realised && c(0.0).round_trips.is_infinite());
        assert!(interaction_criterion(3.9, 0.0, 0.17, 3.0, g).is_none());
        assert!(interaction_criterion(3.9, 0.91, 0.17, f64::NAN, g).is_none());
    }
}
