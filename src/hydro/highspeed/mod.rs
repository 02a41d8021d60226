//! # 2.5-D (high-speed strip, "2D+t") heave-pitch hydrodynamics
//!
//! The second provider of the frequency-domain database, a sibling of the strip-theory
//! provider (Frank sections + STF): in each earth-fixed cross-plane the linear 2-D
//! free-surface problem is marched from the bow to the transom with the local time
//! `τ = (x₀ − x)/U`, both demihulls of a catamaran in one problem (centreplane image), so one
//! hull's waves reach the other only downstream and the forward-speed effects, transom
//! included, come out of the march. It returns, for one hull at one speed in head seas:
//! radiation coefficients A, B at any encounter frequencies ([`HighSpeedSolver::radiation`]),
//! Froude-Krylov + diffraction excitation at any wave frequencies
//! ([`HighSpeedSolver::excitation`]), restoring ([`HighSpeedSolver::restoring`]) and a complete
//! [`HydroDatabase`](crate::hydro::HydroDatabase) ([`HighSpeedSolver::database`]) that
//! [`raos`](crate::hydro::raos) uses unchanged. Conventions are the database's: SI, x forward
//! from the origin at the LCG, z up, pitch bow-down positive, `e^{+iω_e t}`, F per unit wave
//! amplitude with the crest at the origin at t = 0.
//!
//! ```no_run
//! use ridecontrol::hull::{DemihullForm, Hull, Wigley};
//! use ridecontrol::hydro::highspeed::{HighSpeedInput, HighSpeedSettings, HighSpeedSolver};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let form = DemihullForm::Wigley(Wigley { length_m: 3.0, beam_m: 0.3, draught_m: 0.1875, alpha: 0.0 });
//! let hull = Hull::new("Wigley III catamaran", form, 1.2)?;
//! let input = HighSpeedInput {
//!     hull: &hull, lcg_m: 1.5, speed_mps: 2.17, heading_rad: std::f64::consts::PI,
//!     rho_kg_m3: 1000.0, g_m_s2: 9.81,
//! };
//! let solver = HighSpeedSolver::new(&input, &HighSpeedSettings::default())?; // factorises
//! let coefficients = solver.radiation(&[6.0, 8.0, 10.0])?;   // any extra ω_e grid: cheap
//! let db = solver.database("Wigley III catamaran", 156.0, 88.0, &[2.5, 3.0, 3.5])?;
//! let motions = ridecontrol::hydro::raos(&db);
//! # let _ = (coefficients, motions); Ok(()) }
//! ```
//!
//! ## Method (highspeed.md §1-§3; Ma, Duan & Song 2005)
//!
//! - **Cross-plane problem** ([`crossplane`](self)): Rankine (`ln r`) constant panels on the
//!   body contour and on the free surface, collocation at midpoints. The kernel carries the
//!   free-surface image `− ln r̄`, so `G = 0` on the whole plane z = 0: the free surface enters
//!   with its known Dirichlet data ψ only, the unknowns are the body potentials, and the far
//!   field closes exactly at infinity (the field decays like a dipole; no side wall or bottom
//!   is needed; beyond the discretised free surface ψ = 0, reached after the damping zone).
//!   The centreplane image `+ ln r'` halves the domain for a catamaran (one demihull and its
//!   half of the gap) or a monohull; the full domain is kept as a check (same result to
//!   round-off). The vertical velocity of the free surface is the z-derivative of the same
//!   representation (the free-surface part is the half-plane Dirichlet-to-Neumann kernel
//!   `(1/π)[1/(y − y₀) − 1/(y − y₁)]`). Everything is real and depends on the geometry
//!   only: each station's maps `φ_B = P_V V + P_ψ ψ`, `ψ_z = M_V V + M_ψ ψ` and the force row
//!   are formed once (in parallel over stations) and every frequency and mode is marched
//!   through them (in parallel over fixed blocks of 8 columns; each march sequential, so the
//!   results are the same bits for any thread count).
//! - **March** ([`march`](self)): `ψ_τ = −gζ`, `ζ_τ = ψ_z` by leapfrog with a half first step
//!   (Ma eqs. 19-22), a damping zone `ν₀((d − d_s)/ℓ)²` placed beyond the distance a wave
//!   group at the column's frequency travels during the passage (`2B + c_g L/U`), width one
//!   2-D wavelength, `ν₀ = ω`; the free surface is clipped to each station's waterline and
//!   ψ, ζ are carried over by linear interpolation (ψ anchored to the body potential at the
//!   waterline, extrapolated to the new step). Bow start: calm water ahead of a vanishing
//!   bow section (a bow section above [`MAX_BOW_AREA_RATIO`] of the largest is refused).
//!   Radiation by two marches per encounter frequency, `∂a/∂N = N_z`, `∂b/∂N = x N_z`,
//!   `φ₃ = iω a`, `φ₅ = U a − iω b`; diffraction by marching φ₇ with `∂φ₇/∂N = −∂φ₀/∂N`.
//! - **Step guard**: κ_max of every station's `M_ψ` by power iteration; a step above
//!   [`STABILITY_MARGIN`] of the leapfrog limit `2/√(g κ_max)` is refused
//!   ([`HighSpeedError::UnstableStep`]), and a growth monitor on max|ζ| stops a march that
//!   diverges anyway ([`HighSpeedError::Diverged`]).
//! - **Forces** ([`radiation_coefficients`], [`diffraction_force`]): one route, the form
//!   without φ_x, `F = −iωρ∬φN + ρU∬φ m − ρU∮_{C_A} φ N dl` with the aft-end contour term
//!   (dry transom: no pressure on it); Froude-Krylov from the incident pressure
//!   `−iρω₀φ₀ = ρg e^{kz} e^{ikx}` on the mean wetted surface; restoring from the waterline
//!   breadths of the same stations with the same quadrature. With 2-D strip potentials
//!   inserted the assembly is the STF table with its transom terms, term by term.
//!
//! ## Verification (tests)
//!
//! | check | result |
//! |---|---|
//! | manufactured harmonic potential, cross-plane (unit test) | body integral 2nd order, waterline potential 3rd, free-surface velocity 1st (constant panels, 90° corner) |
//! | closed circle, unbounded fluid (unit test) | `+ρπr²` (relative error 3.6e-5 / 5.0e-6 / 6.5e-7 at 32 / 64 / 128 panels) |
//! | prismatic semicircle after 14 periods vs Frank (128 panels) | a′ −0.8 %, b′ −0.5 % (ω²R/g = 0.5); −1.0 %, −0.9 % (1.0) |
//! | assembly with Frank strip potentials vs `stf_table`, U = 0 and Fn 0.6 | round-off (1e-10) |
//! | high ω√(L/g): 2.5-D − STF (2 × demihull) | A33 → strip (DELFT 372 demihull +14.9 % at 4, +0.5 % at 12, −0.3 % at 16; Wigley III −0.2 % at 12); B33, B55 do not converge to strip in this range (+16 %, +28 % at 12 on DELFT 372): the 2.5-D sectional damping oscillates about the 2-D value and exceeds it on the fast-changing bow sections |
//! | demihulls 40 m apart vs 2 × one demihull | < 0.1 % of every coefficient's scale (at 12 m, 2τs > 3 L, the fast long waves of the bow-start transient still reach the centreplane: 1-4 % in the small coefficients) |
//! | centreplane image vs full domain | round-off |
//! | Wigley III, Fn 0.4, vs Ma, Duan & Song (2005) matched BIEM (digitised) | A33 +0.2 %, B33 +0.3 %, A53 +2.5 %, B53 −2.4 %, A35 −2.0 %, B35 +4.2 %, A55 −3.1 %, B55 +4.0 % (ω√(L/g) = 2.23) |
//!
//! ## Convergence study and defaults
//!
//! DELFT 372 at Fn 0.45 and 0.60, ω√(L/g) = 3-8 and λ/L = 0.8-2.2; largest change of each
//! coefficient, relative to its largest magnitude over that range, when one parameter of
//! the default resolution is refined (`convergence_study_full`, `#[ignore]`d; `cargo test
//! --release --test hydro_highspeed -- --ignored convergence_study_full`). The free-surface
//! panels are refined with the step, at a fixed Courant number: the accuracy next to the
//! waterline depends on `Δτ√(gκ)`, and halving the panels alone, at a fixed step, changed
//! A55 by several per cent.
//!
//! | refinement (Fn 0.45 / 0.60) | A33 | B33 | A55 | B55 | A35 | B35 | A53 | B53 | F3 | F5 |
//! |---|---|---|---|---|---|---|---|---|---|---|
//! | steps × 2 | 0.4/0.3 | 0.6/0.8 | 0.4/0.7 | 1.6/2.6 | 0.6/0.9 | 1.2/1.6 | 1.3/0.6 | 2.5/4.8 | 0.2/0.3 | 0.4/0.7 |
//! | body panels × 2 | 0.9/0.9 | 0.9/1.2 | 1.1/1.0 | 2.0/3.3 | 1.7/1.0 | 1.6/2.2 | 2.4/1.5 | 2.6/5.2 | 0.2/0.3 | 0.4/0.7 |
//! | free-surface panels / 2, steps × 2 | 0.9/1.0 | 1.0/1.4 | 0.6/0.6 | 1.8/2.7 | 1.1/1.5 | 1.5/2.0 | 2.0/1.3 | 2.4/5.3 | 0.2/0.2 | 0.3/0.4 |
//! | all three | 0.6/0.6 | 0.8/0.9 | 1.3/1.3 | 1.4/1.3 | 2.3/1.8 | 1.0/0.9 | 1.5/0.9 | 2.7/4.0 | 0.2/0.1 | 0.3/0.2 |
//! | growth 1.08 → 1.04 | 0.6/0.5 | 0.3/0.2 | 0.3/0.2 | 0.1/0.1 | 1.1/0.6 | 0.2/0.2 | 1.2/0.5 | 0.6/0.7 | 0.1/0.1 | 0.1/0.1 |
//! | panels per wavelength 8 → 16 | 0.7/0.6 | 0.3/0.3 | 0.3/0.3 | 0.2/0.3 | 1.2/0.6 | 0.3/0.3 | 1.5/0.6 | 0.8/0.9 | 0.1/0.1 | 0.2/0.2 |
//! | extent × 2 | 0.9/0.9 | 0.5/0.5 | 0.5/0.5 | 0.5/0.5 | 1.9/1.1 | 0.4/0.4 | 1.9/1.0 | 1.2/1.6 | 0.2/0.1 | 0.3/0.3 |
//! | damping width × 2, strength / 2 | 0.3/0.1 | 0.2/0.1 | 0.4/0.2 | 0.4/0.3 | 0.9/0.3 | 0.4/0.2 | 0.8/0.2 | 0.6/0.5 | 0.0/0.0 | 0.1/0.0 |
//! | τ_min / 2 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 |
//!
//! (per cent). The excitation and the far-field parameters (growth, panels per wavelength,
//! extent, damping zone, τ_min) meet 1 % everywhere; A33, B33 and A55 are within 1.4 %;
//! B55 (3.3 %) and the cross terms (up to 5.3 %, B53) do not meet it: they converge at first
//! order in the body panels and close to first order in Δτ (the waterline corner of
//! constant panels, and the free surface uncovered where the hull narrows aft), so the 1 %
//! would cost about four times the panels and steps. Under any of these refinements the RAO
//! peak values change by at most 0.7 % (heave) and 1.5 % (pitch), their λ/L by at most 1 %
//! (one step of the 0.01 grid).
//!
//! Defaults ([`HighSpeedSettings::default`]): Δτ = 0.014√(L/g) (159 steps at Fn 0.45, 119 at
//! 0.60 on L = 3 m), 24 body panels per side, free-surface panels B/30 over the band the
//! waterline occupies, growing by at most 1.08 per panel and resolving with 8 panels the
//! longest waves that can reach each distance during the passage, damping zone one
//! wavelength wide with ν₀ = ω beyond `2B + c_g L/U`, extent down to τ = 0.25.
//!
//! ## Validation: DELFT 372 (van 't Veer 1998), and what the misses mean
//!
//! At Fn 0.45 / 0.60 (`tests/hydro_highspeed_delft372.rs`): heave RAO peak 1.70 / 1.86
//! against 2.08 / 2.38 measured (−18 % / −22 %), at λ/L 1.12 / 1.56 against 1.20 / 1.60;
//! pitch peak 1.34 / 1.76 against 1.35 / 1.66 (−1 % / +6 %), at λ/L 1.87 / 1.88 against
//! 1.60 / 1.80. Strip theory with coupled twin sections overpredicts the heave peak by
//! +51 % / +43 %, with 2 × demihull −13 % / +2 %, at λ/L 5 % / 16 % too short.
//! Only the pitch peak at Fn 0.6 meets the acceptance (10 % in value, 5 % in λ/L); the
//! forced-oscillation coefficients miss the 20 % band at most frequencies: the 2.5-D B33
//! falls with frequency (650 → 280 kg/s at Fn 0.45) where the measured one rises
//! (218 → 600 kg/s), A55 is 20-50 % low, B55 up to three times the measured. Not the reasons:
//! convergence (RAO peaks change by at most 1.5 % under refinement), the implementation (Ma 2005
//! within 4 %, the checks above). Evidence that the linear, even-keel model itself is the
//! limit: (1) the measured coefficients and the measured RAOs are not consistent with each
//! other in linear theory: with the measured A, B and the computed excitation the heave RAO
//! at the measured peak is 3.48 / 3.81 (+67 % / +60 % above the measurement), so the free
//! model experiences much more damping than the model forced at zero trim and sinkage, or
//! less excitation; (2) the free model trims 1.4-2.2° and sinks up to 16 mm at these
//! speeds, immersing the transom that is dry at rest, and its static C55 towed at speed is
//! about 26 % below the value at rest; with C55 × 0.74 the 2.5-D pitch peak moves to
//! 2.30 at λ/L 2.06 (Fn 0.45), a sensitivity of that size, not a correction; (3) at the
//! resonances the motions are large for linear theory (heave amplitude about 40 mm for
//! ζa ≈ 18 mm, a quarter of the draught).
//!
//! ## Validity (for an `"auto"` method choice)
//!
//! The scenario's `hydro.method` = `"auto"` applies a conservative subset of this
//! ([`crate::hydro::method`]): head seas, Fn ≥ 0.4 and a bow the march can start from; a
//! forced `"2.5d"` is refused below Fn 0.2.
//!
//! Use 2.5-D for slender hulls with a fine bow at Fn ≥ 0.4 and τ = Uω_e/g ≥ 1 over the
//! frequencies that matter (the heave-pitch resonances; on DELFT 372 τ ≈ 2-2.6), strip
//! theory with 2 × demihull sections at Fn ≤ 0.3, and blend A, B, F linearly in Fn between
//! (highspeed.md §4). Reasons: the march neglects upstream influence, which needs the
//! waves to be swept aft (τ > 1/4 at the least; the database warns below it) and the hull
//! to be slender (L/B ≳ 10, beam-draught ratio of a demihull ≲ 2, sections changing slowly
//! compared with U/ω); at low speed the 2.5-D result tends to strip theory anyway while its
//! cost grows like 1/Fn (steps); at high ω√(L/g) the added masses tend to strip theory. For
//! catamarans 2.5-D replaces the coupled twin sections, whose gap resonance is a 2-D
//! steady state the passage does not realise ([`crate::hydro::interaction`]).
//!
//! ## References
//!
//! 1. S. Ma, W.Y. Duan, J.Z. Song, "An efficient numerical method for solving '2.5D' ship
//!    seakeeping problem", *Ocean Engineering* 32 (2005) 937-960.
//! 2. O.M. Faltinsen, R. Zhao, "Numerical predictions of ship motions at high forward speed",
//!    *Phil. Trans. R. Soc. A* 334 (1991) 241-252.
//! 3. N. Salvesen, E.O. Tuck, O. Faltinsen, "Ship motions and sea loads", *Trans. SNAME* 78
//!    (1970) 250-287.
//! 4. A.P. van 't Veer, *Experimental results of motions, hydrodynamic coefficients and wave
//!    loads on the 372 catamaran model*, TU Delft Ship Hydromechanics Laboratory, reports
//!    1129 and 1130 (1998).
//! 5. The project's reference note highspeed.md (§1-§7).

mod crossplane;
mod error;
mod forces;
mod march;
mod panels;
mod solver;

pub use crossplane::Symmetry;
pub use error::HighSpeedError;
pub use forces::{diffraction_force, froude_krylov_force, radiation_coefficients, restoring};
pub use solver::{
    bow_area_ratio, HighSpeedInput, HighSpeedSettings, HighSpeedSolver, Restoring,
    SectionalRadiation, WaveExcitation, AT_SPEED_HIGH, AT_SPEED_LOW, MAX_BOW_AREA_RATIO,
    STABILITY_MARGIN,
};
