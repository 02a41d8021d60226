//! # 2-D sections (Frank close-fit) for strip theory
//!
//! Heave added mass, damping and wave excitation of 2-D sections, one or several contours
//! at once (twin-hull sections with hydrodynamic interaction), by the Frank close-fit source
//! method with the deep-water pulsating-source Green function in closed form
//! ([`green`], [`e1`]), an interior Ohmatsu lid against irregular frequencies, and two
//! self-checks on every solve (energy, far-field Haskind, excitation). Lewis forms ([`lewis`]) serve as a test
//! oracle and a built-in shape.
//!
//! ## How strip theory uses it
//!
//! ```no_run
//! use ridecontrol::strip::{Contour, SectionOptions, SectionSolver};
//! # fn main() -> Result<(), ridecontrol::strip::StripError> {
//! // One station of a catamaran: two demihull contours in absolute y, points (y, z) [m],
//! // each from one waterline end around the keel to the other (z = 0 the calm waterline).
//! let port = Contour::new(vec![[0.47, 0.0], [0.40, -0.10], [0.35, -0.15], [0.30, -0.10], [0.23, 0.0]])?;
//! let stbd = port.mirrored();
//! let solver = SectionSolver::new(&[port.refined(16), stbd.refined(16)], &SectionOptions::default())?;
//! let a33_inf = solver.a33_infinite(1025.0)?; // [kg/m]
//! for omega_e in [2.0, 4.0, 8.0] {
//!     let s = solver.solve(omega_e, 1025.0, 9.81)?; // rho [kg/m³], g [m/s²]
//!     if !s.is_ok() { eprintln!("flagged: {:?}", s.flags); }
//!     // a33 [kg/m], b33 [kg/(m s)] of the whole section (both demihulls).
//!     let (_a33, _b33) = (s.a33, s.b33);
//!     // Excitation per unit length and wave amplitude, e^{+iωt}, absolute wave frequency
//!     // omega0 and heading beta (π = head seas); multiply by e^{-i k x cos β} yourself.
//!     let f = s.excitation(3.0, std::f64::consts::PI);
//!     let _f3 = f.froude_krylov + f.diffraction; // [N/m²]
//! }
//! # let _ = a33_inf; Ok(()) }
//! ```
//!
//! ## Conventions
//!
//! - Section plane (y, z): y to port, z up, z = 0 the calm waterline, fluid below. Contours
//!   in absolute y (ship frame); direction of travel along a contour is free.
//! - Outputs: `a33` [kg/m] and `b33` [kg/(m·s)] are per unit length of the whole section
//!   (sum over contours). Complex outputs (excitation, ψ3, beam-sea forces) are in the
//!   crate's **e^{+iωt}** convention: they are the complex conjugates of the solver's internal
//!   e^{−iωt} values (hydro.md §1.1: replace i by −i). The incident wave is
//!   `ζ = ζa cos(ω0 t − k(x cos β + y sin β))`, so a panel at y carries `e^{−iky sin β}`.
//! - Radiation potential ψ3 is per unit heave velocity, with `∂ψ3/∂n = n_z`, n out of the
//!   body into the fluid.
//! - Every solve reports `energy_residual` and `haskind_residual` and lists failed checks in
//!   `flags` (irregular frequencies, too coarse panels); callers must not use flagged
//!   results silently.
//!
//! ## Accuracy and cost (measured, see the tests and `benches/strip.rs`)
//!
//! - Constant-strength panels converge to first order (waterline corners): the semicircle's
//!   a', b' are within ~1 % of the converged values at 64 equal panels and ~0.5 % at 128;
//!   Richardson extrapolation `2 f(2N) − f(N)` removes most of it.
//! - The energy residual is itself a discretisation error (~0.5 % at 64 panels per contour,
//!   ~1 % at 32, ~2 % at 16), so with coarse strip-theory sections either use ≥ 64 panels per
//!   contour ([`Contour::refined`]) or raise [`SectionOptions::check_tolerance`]; an irregular
//!   frequency (lid off) shows residuals of 10-100 %.
//! - With the lid, the far-field amplitude (hence the Haskind residual) converges with a larger
//!   first-order constant at high frequency (semicircle ξ = ω²R/g = 3: 2.7 % at 64 panels,
//!   1.5 % at 128, 0.8 % at 256). A Haskind flag alone means "panels too coarse for this
//!   frequency"; the ψ3-based excitation agrees with the direct scattering solve much better,
//!   and that comparison is the excitation check ([`SolveFlag::ExcitationMismatch`]), the one
//!   that concerns the values strip theory uses.
//! - Symmetric sections (a monohull, or a catamaran pair about y = 0; any single contour about
//!   its own centre line) are solved on half the panels. A catamaran station of 2 × 16 panels
//!   plus lids costs ~0.2 ms per frequency on one core; 40 stations × 60 frequencies ~0.5 s of
//!   CPU time.
//!
//! ## References
//!
//! 1. W. Frank, "Oscillation of cylinders in or below the free surface of deep fluids", NSRDC
//!    Report 2375 (1967).
//! 2. M. Abramowitz, I. A. Stegun, *Handbook of Mathematical Functions* (1964), §5.1 (E1).
//! 3. S. Ohmatsu, "On the irregular frequencies in the theory of oscillating bodies in a free
//!    surface", Papers of the Ship Research Institute 48 (1975) (interior lid).
//! 4. F. M. Lewis, "The inertia of water surrounding a vibrating ship", Trans. SNAME 37 (1929);
//!    J. M. J. Journée, W. W. Massie, *Offshore Hydromechanics* (2001) ch. 7 (Lewis forms).
//! 5. N. Salvesen, E. O. Tuck, O. Faltinsen, "Ship motions and sea loads", Trans. SNAME 78
//!    (1970) (Haskind form of the sectional diffraction force).
//! 6. The project's reference note hydro.md §2, §3.1-3.2, §6.

pub mod contour;
pub mod e1;
pub mod green;
pub mod lewis;
mod linalg;
pub mod section;
pub mod shapes;

pub use contour::{validate_contours, Contour};
pub use lewis::LewisForm;
pub use section::{
    solve_heave, HeaveSolution, SectionExcitation, SectionOptions, SectionSolver, SolveFlag,
};

/// Errors of the section solver: invalid contours, options or frequencies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StripError {
    /// No contour was given.
    #[error("no section contour given: expected at least one")]
    NoContours,
    /// A contour has fewer than 3 points.
    #[error("contour {contour}: {points} points, expected at least 3 (2 panels)")]
    TooFewPoints {
        /// Index of the contour.
        contour: usize,
        /// Number of points found.
        points: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("contour {contour}, point {point}: coordinate is not finite")]
    NonFinite {
        /// Index of the contour.
        contour: usize,
        /// Index of the point.
        point: usize,
    },
    /// The first or last point is not on the waterline.
    #[error("contour {contour}, point {point}: z = {z_m} m, expected the end points on the waterline z = 0")]
    EndNotOnWaterline {
        /// Index of the contour.
        contour: usize,
        /// Index of the point.
        point: usize,
        /// Its z \[m\].
        z_m: f64,
    },
    /// An interior point lies on or above the waterline.
    #[error("contour {contour}, point {point}: z = {z_m} m, expected z < 0 (only the two end points may lie on the waterline)")]
    AboveWaterline {
        /// Index of the contour.
        contour: usize,
        /// Index of the point.
        point: usize,
        /// Its z \[m\].
        z_m: f64,
    },
    /// Two consecutive points coincide.
    #[error("contour {contour}, panel {panel}: zero length, expected distinct consecutive points")]
    ZeroLengthPanel {
        /// Index of the contour.
        contour: usize,
        /// Index of the panel.
        panel: usize,
    },
    /// The waterline ends coincide.
    #[error("contour {contour}: waterline breadth is zero, expected the two ends at different y")]
    ZeroBreadth {
        /// Index of the contour.
        contour: usize,
    },
    /// Two panels of one contour cross or touch.
    #[error("contour {contour}: panels {panel_a} and {panel_b} cross, expected a simple contour")]
    SelfCrossing {
        /// Index of the contour.
        contour: usize,
        /// First panel.
        panel_a: usize,
        /// Second panel.
        panel_b: usize,
    },
    /// Two contours cross or their waterline intervals overlap.
    #[error("contours {contour_a} and {contour_b} overlap, expected separate hulls")]
    ContoursOverlap {
        /// First contour.
        contour_a: usize,
        /// Second contour.
        contour_b: usize,
    },
    /// The frequency is not finite and positive.
    #[error("omega = {omega_rad_s} rad/s, expected a finite number > 0")]
    InvalidFrequency {
        /// The frequency given [rad/s].
        omega_rad_s: f64,
    },
    /// A parameter is out of range.
    #[error("{name} = {value}, expected {expected}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range.
        expected: &'static str,
    },
    /// The discrete system is singular.
    #[error("the section system is singular at omega = {omega_rad_s} rad/s")]
    Singular {
        /// The frequency [rad/s].
        omega_rad_s: f64,
    },
}
