//! # ridecontrol
//!
//! Ride-control design for fast (wave-piercing) catamarans: active T-foils under the bows and
//! trim tabs at the transom damp heave and pitch. The crate turns hull geometry into
//! frequency-domain hydrodynamic coefficients (2-D Frank close-fit sections, twin-hull
//! interaction, Salvesen-Tuck-Faltinsen strip theory), builds a heave-pitch state-space plant,
//! simulates it with saturated, rate-limited actuators and a pluggable controller in irregular
//! seas, logs every run to MCAP, and searches foil and tab designs with NSGA-II.
//!
//! ## Pipeline
//!
//! ```text
//! hull geometry ─► strip solver ─► frequency-domain database ─► state-space plant ─┐
//!  (hull/)          (strip/)          (hydro/: A(ω),B(ω),C,F(ω))   (model/)          │
//! waves (waves/) ── components, encounter frequencies, forces at the hull and foil ─┤
//! controller (control/) ─► actuators (actuators/: lag, rate, angle limits, lift) ───┤
//!                                         fixed-step simulation (sim/) ◄────────────┘
//!                                               │ observers
//!                           metrics (metrics/)  ├─ MCAP log (log/)
//! optimiser (optim/: NSGA-II, ship-agnostic) ◄── design problem (design/) ◄─ scenario (scenario/)
//! ```
//!
//! Each stage is a function from one documented value type to the next
//! (`Hull` → `HydroDatabase` → plant → simulation samples → metrics). Input files (scenario,
//! hull and database files) are read by [`scenario::load`], the one path every front end
//! shares; every other file (outputs other than the MCAP logs) is written by the binary's CLI
//! layer.
//!
//! ## Conventions (used everywhere in this crate)
//!
//! - **Units**: SI and radians inside. Degrees, knots and Froude numbers appear only at the
//!   edges (scenario files, CLI output, logs), and every edge field carries its unit in its
//!   name (`speed_kn`, `heading_deg`, `hs_m`, `area_m2`).
//! - **Axes**: x forward, y to port, z up; origin in the calm waterplane, at the longitudinal
//!   centre of gravity (LCG) unless a type says otherwise.
//! - **Heave** η3: upward positive.
//! - **Pitch** η5: right-hand rotation about +y, i.e. **bow down positive** in the
//!   hydrodynamics (the Salvesen-Tuck-Faltinsen convention). The vertical displacement of a
//!   point at x is `s(x) = η3 − x η5`. Logs and CLI output report `pitch_deg` **bow-up
//!   positive** and say so.
//! - **Harmonic factor** `e^{+i ω_e t}`; encounter frequency `ω_e = ω − k U cos β`; heading
//!   β = 180° is head seas (the incident wave travels along (cos β, sin β) in the ship frame).
//! - **RAOs**: heave `|η3|/ζa`; pitch `|η5|/(k ζa)` (the normalisation of Zhu & Ma 2020).
//! - **Indices**: 3 heave, 5 pitch (`a33`, `b35`, `c55`).
//!
//! ## References
//!
//! 1. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *Journal of Hydrodynamics* 32 (2020).
//! 2. N. Salvesen, E. O. Tuck, O. Faltinsen, "Ship motions and sea loads", *Trans. SNAME* 78
//!    (1970) 250-287.
//! 3. W. Frank, "Oscillation of cylinders in or below the free surface of deep fluids",
//!    NSRDC Report 2375 (1967).
//! 4. W. E. Cummins, "The impulse response function and ship motions", *Schiffstechnik* 9
//!    (1962) 101-109.
//! 5. K. Deb, A. Pratap, S. Agarwal, T. Meyarivan, "A fast and elitist multiobjective genetic
//!    algorithm: NSGA-II", *IEEE Trans. Evol. Comput.* 6 (2002) 182-197,
//!    doi:10.1109/4235.996017.

#![warn(missing_docs)]
#![deny(clippy::float_cmp)]

pub mod actuators;
pub mod control;
pub mod design;
pub mod error;
pub mod hull;
pub mod hydro;
pub mod limits;
pub mod log;
pub mod metrics;
pub mod model;
pub mod optim;
pub mod rng;
pub mod scenario;
pub mod sim;
pub mod strip;
pub mod units;
pub mod waves;

pub use error::InvalidInput;
