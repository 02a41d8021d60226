//! Errors of the 2.5-D solver.

/// Why a 2.5-D computation was refused or failed. Every variant names the input field (or
/// the hull part) and the accepted range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HighSpeedError {
    /// An input or setting is out of range.
    #[error("`{field}` = {value}: expected {expected}")]
    Invalid {
        /// Dotted name of the field (`settings.fs_growth`, `speed_mps`, `omega_e_rad_s[3]`).
        field: String,
        /// The value found.
        value: String,
        /// The accepted range.
        expected: String,
    },
    /// The heading is not head seas.
    #[error(
        "`heading_rad` = {heading_rad}: the 2.5-D solver supports head seas only \
         (heading 180 deg = pi rad; the centreplane image and the x-only incident phase \
         assume it); use strip theory for other headings"
    )]
    UnsupportedHeading {
        /// The heading given \[rad\].
        heading_rad: f64,
    },
    /// The hull cannot be marched from calm water at the bow.
    #[error("`hull.demihull`: the 2.5-D march cannot start: {reason}")]
    MarchCannotStart {
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// The step Δτ = Δx/U exceeds the share of the leapfrog stability limit the solver
    /// accepts.
    #[error(
        "`settings.steps` = {steps}: the step dtau = dx/U = {dt_s:.5} s is {ratio:.3} of the \
         leapfrog stability limit 2/sqrt(g kappa_max) = {limit_s:.5} s at the station \
         x = {x_m:.4} m (kappa_max = {kappa_max:.1} 1/m of its free-surface \
         Dirichlet-to-Neumann map); expected at most {max_ratio} of it: use at least \
         {min_steps} steps (or larger free-surface panels)"
    )]
    UnstableStep {
        /// Steps requested.
        steps: usize,
        /// Step Δτ \[s\].
        dt_s: f64,
        /// Stability limit 2/√(g κ_max) \[s\].
        limit_s: f64,
        /// Δτ over the limit.
        ratio: f64,
        /// Largest accepted ratio.
        max_ratio: f64,
        /// Station with the largest κ_max, hull frame \[m\].
        x_m: f64,
        /// κ_max there \[1/m\].
        kappa_max: f64,
        /// Fewest steps that pass.
        min_steps: usize,
    },
    /// The growth monitor stopped a march.
    #[error(
        "the 2.5-D march diverged at x = {x_m:.4} m ({what} at omega = {omega_rad_s:.4} \
         rad/s): max |zeta| = {max_zeta:.3e} exceeds the growth bound {bound:.3e}; \
         expected a bounded free surface: use more steps (`settings.steps`)"
    )]
    Diverged {
        /// Station, hull frame \[m\].
        x_m: f64,
        /// Column: radiation or diffraction.
        what: &'static str,
        /// Its frequency \[rad/s\].
        omega_rad_s: f64,
        /// Largest |ζ| found.
        max_zeta: f64,
        /// The bound.
        bound: f64,
    },
    /// A cross-plane system could not be factorised.
    #[error("the cross-plane system at x = {x_m:.4} m is singular (degenerate section?)")]
    Singular {
        /// Station, hull frame \[m\].
        x_m: f64,
    },
}

impl HighSpeedError {
    pub(crate) fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        HighSpeedError::Invalid {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }
}
