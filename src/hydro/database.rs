//! The serialisable frequency-domain database.

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Version of the JSON layout of [`HydroDatabase`]; bumped on any incompatible change.
pub const DATABASE_FORMAT_VERSION: u32 = 1;

/// Zero-speed strip integrals at one (encounter) frequency, for the whole vessel (both
/// demihulls of a catamaran), x measured from the origin (LCG), x forward.
///
/// With `a(x)`, `b(x)` the 2-D sectional heave added mass and damping at `omega_rad_s`:
/// `a0 = ∫a dx`, `a1 = ∫x a dx`, `a2 = ∫x² a dx` (same for b), and the sectional values at the
/// transom `a_transom`, `b_transom` (zero for a pointed stern). STF 1970 Table 1 builds every
/// speed-dependent coefficient from these.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StripIntegrals {
    /// Frequency of oscillation \[rad/s\] (> 0).
    pub omega_rad_s: f64,
    /// ∫ a dx \[kg\].
    pub a0: f64,
    /// ∫ x a dx \[kg·m\].
    pub a1: f64,
    /// ∫ x² a dx \[kg·m²\].
    pub a2: f64,
    /// ∫ b dx \[kg/s\].
    pub b0: f64,
    /// ∫ x b dx \[kg·m/s\].
    pub b1: f64,
    /// ∫ x² b dx \[kg·m²/s\].
    pub b2: f64,
    /// Sectional added mass at the transom \[kg/m\].
    pub a_transom: f64,
    /// Sectional damping at the transom [kg/(m·s)].
    pub b_transom: f64,
}

/// Heave-pitch added mass and damping **at the run's speed** at one encounter frequency, for
/// the whole vessel: the radiation data a speed-dependent provider (2.5-D high-speed theory,
/// an imported 3-D code) writes instead of zero-speed strip integrals.
///
/// Same conventions as the per-frequency tables of [`HydroDatabase`] (pitch bow-down positive,
/// `e^{+iω_e t}`, x from the origin at the LCG, radiation force `F = ω_e²A η − iω_e B η`), at
/// `ω_e = |ω_e| > 0`. The time-domain fit ([`fluid_memory`](crate::model::fluid_memory) picks it
/// when the database has these and no zero-speed `radiation`) separates the `ω_e⁻²` terms of A
/// (the speed-dependent added restoring) and the constant high-frequency part of B
/// analytically, so the values are given as the provider computes them, divergent terms
/// included.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedRadiation {
    /// Encounter frequency |ω_e| \[rad/s\] (> 0).
    pub omega_e_rad_s: f64,
    /// A33 \[kg\].
    pub a33: f64,
    /// A35 \[kg·m\].
    pub a35: f64,
    /// A53 \[kg·m\].
    pub a53: f64,
    /// A55 \[kg·m²\].
    pub a55: f64,
    /// B33 \[kg/s\].
    pub b33: f64,
    /// B35 \[kg·m/s\].
    pub b35: f64,
    /// B53 \[kg·m/s\].
    pub b53: f64,
    /// B55 \[kg·m²/s\].
    pub b55: f64,
}

impl SpeedRadiation {
    /// The coefficients at `omega_e_rad_s` (taken as |ω_e|) from STF-type coefficients.
    pub fn new(omega_e_rad_s: f64, c: &crate::hydro::stf::Coefficients) -> Self {
        Self {
            omega_e_rad_s: omega_e_rad_s.abs(),
            a33: c.a33,
            a35: c.a35,
            a53: c.a53,
            a55: c.a55,
            b33: c.b33,
            b35: c.b35,
            b53: c.b53,
            b55: c.b55,
        }
    }

    /// Added mass `[A33, A35, A53, A55]`.
    pub fn a(&self) -> [f64; 4] {
        [self.a33, self.a35, self.a53, self.a55]
    }

    /// Damping `[B33, B35, B53, B55]`.
    pub fn b(&self) -> [f64; 4] {
        [self.b33, self.b35, self.b53, self.b55]
    }
}

/// Heave-pitch frequency-domain coefficients of one vessel at one speed and heading.
///
/// Conventions (also written into `conventions` in every file): SI units; x forward, z up,
/// origin in the calm waterplane at the LCG; heave up positive; pitch bow-down positive
/// (STF); harmonic factor `e^{+iω_e t}`; `ω_e = ω − kU cos β`, β = 180° head seas; F3, F5 are
/// complex amplitudes per unit wave amplitude with the incident wave crest at the origin at
/// t = 0.
///
/// Vectors indexed by wave frequency (`omega_rad_s`, `omega_e_rad_s`, `a33`…`b55`, `f3`,
/// `f5`) all have the same length. The coefficients are evaluated at `|ω_e|`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydroDatabase {
    /// Layout version, [`DATABASE_FORMAT_VERSION`].
    pub format_version: u32,
    /// Human-readable statement of the conventions used.
    pub conventions: String,
    /// Name of the vessel (from the scenario or hull file).
    pub vessel: String,
    /// Water density \[kg/m³\].
    pub rho_kg_m3: f64,
    /// Acceleration of gravity \[m/s²\].
    pub g_m_s2: f64,
    /// Forward speed U \[m/s\].
    pub speed_mps: f64,
    /// Wave heading β \[rad\] (π = head seas).
    pub heading_rad: f64,
    /// Waterline length used for Froude numbers and λ/L \[m\].
    pub length_m: f64,
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// Pitch moment of inertia about the origin (LCG) \[kg·m²\].
    pub i55_kg_m2: f64,
    /// Longitudinal position of the transom relative to the origin \[m\] (negative, aft).
    pub x_transom_m: f64,
    /// Restoring coefficients \[N/m\], \[N\], \[N\], [N·m/rad]: C33, C35, C53, C55.
    pub c33: f64,
    /// See `c33`.
    pub c35: f64,
    /// See `c33`.
    pub c53: f64,
    /// See `c33`.
    pub c55: f64,
    /// Wave (absolute) frequencies ω \[rad/s\].
    pub omega_rad_s: Vec<f64>,
    /// Signed encounter frequencies ω_e = ω − kU cos β \[rad/s\].
    pub omega_e_rad_s: Vec<f64>,
    /// Added mass A33(|ω_e|) at speed \[kg\].
    pub a33: Vec<f64>,
    /// Added mass coupling A35 \[kg·m\].
    pub a35: Vec<f64>,
    /// Added mass coupling A53 \[kg·m\].
    pub a53: Vec<f64>,
    /// Added inertia A55 \[kg·m²\].
    pub a55: Vec<f64>,
    /// Damping B33 \[kg/s\].
    pub b33: Vec<f64>,
    /// Damping coupling B35 \[kg·m/s\].
    pub b35: Vec<f64>,
    /// Damping coupling B53 \[kg·m/s\].
    pub b53: Vec<f64>,
    /// Damping B55 \[kg·m²/s\].
    pub b55: Vec<f64>,
    /// Complex heave excitation per unit wave amplitude \[N/m\].
    pub f3: Vec<Complex64>,
    /// Complex pitch excitation per unit wave amplitude \[N·m/m\] (bow-down positive).
    pub f5: Vec<Complex64>,
    /// Zero-speed strip integrals on an increasing frequency grid, for time-domain fits.
    pub radiation: Vec<StripIntegrals>,
    /// Infinite-frequency strip integrals `[∫a∞ dx, ∫x a∞ dx, ∫x² a∞ dx]` [kg, kg·m, kg·m²]
    /// of the 2-D heave added mass a∞(x) (rigid free surface), x from the origin; the
    /// zero-speed A33(∞) = `[0]`, A35(∞) = A53(∞) = −`[1]`, A55(∞) = `[2]`. Absent in files
    /// written before this field existed, or when the section solver has no such limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_infinite: Option<[f64; 3]>,
    /// The transom section's infinite-frequency added mass a_A∞ [kg/m] (rigid free surface,
    /// 0 for a pointed stern), which with `a_infinite` completes the STF high-frequency limits
    /// at speed (B33 → U a_A∞, ...). Absent when the section solver has no such limit, and in
    /// files written before this field existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_infinite_transom: Option<f64>,
    /// At-speed radiation coefficients on an increasing |ω_e| grid, written by providers whose
    /// coefficients exist only at the run's speed (2.5-D high-speed theory); empty for strip
    /// theory, which writes `radiation` instead. When `radiation` is empty and this is not,
    /// the fluid-memory plant fits these encounter-frequency kernels directly (see
    /// `model::fit_speed`). The grid should
    /// - start well below the lowest encounter frequency, low enough that −ω_e²A(ω_e) has
    ///   settled to its ω_e → 0 value (the speed-dependent added restoring, which sets the
    ///   plant's static stiffness C − lim ω_e²A);
    /// - end well above the highest one, where B(ω_e) has settled to its constant
    ///   high-frequency value and A(ω_e) to A∞ + O(ω_e⁻²);
    /// - include the encounter frequencies of the per-frequency tables (the fit is judged by
    ///   the RAOs there). At least 8 frequencies.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub radiation_at_speed: Vec<SpeedRadiation>,
    /// ω_e → ∞ limit of the at-speed added mass `[A33, A35, A53, A55]` at the run's speed (for
    /// strip-type theories the rigid-free-surface sectional added mass: `[∫a∞, −∫x a∞, −∫x a∞,
    /// ∫x² a∞]`, the U/ω² terms vanishing). Optional: identified jointly with the kernels when
    /// absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a_infinite_at_speed: Option<[f64; 4]>,
    /// ω_e → ∞ limit of the at-speed damping `[B33, B35, B53, B55]` (non-zero at speed: for STF
    /// `[U a_A∞, U A⁰∞ − U x_A a_A∞, −U A⁰∞ − U x_A a_A∞, U x_A² a_A∞]`, `a_A∞` the transom
    /// section's). Optional: identified jointly with the kernels when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub b_infinite_at_speed: Option<[f64; 4]>,
    /// The provider that built the database: `"strip"` (strip theory, Frank sections + STF)
    /// or `"2.5d"` (2.5-D high-speed theory). Absent in files written before this field
    /// existed (those are strip theory).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<String>,
    /// Why this provider was chosen, when the scenario's `hydro.method` was `"auto"` (the
    /// criterion's numbers); absent for a method given explicitly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method_reason: Option<String>,
    /// Warnings from the solver (flagged frequencies, etc.), one line each with the frequency
    /// and the stations; empty when all checks passed.
    pub warnings: Vec<String>,
    /// The warnings summarised by kind: one entry per [`WarningKind`] present, with the count,
    /// the frequencies concerned and what it means for the result (the line the CLI prints).
    /// Absent in files written before this field existed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warning_summary: Vec<WarningSummary>,
}

/// What a database warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// A wave frequency met an encounter frequency |ω_e| below 10⁻³ ω (strip theory has no
    /// meaning there); |ω_e| was lifted to that bound.
    EncounterFrequencyLifted,
    /// Section solves failed the energy check (pressure damping ≠ far-field damping: panels
    /// too coarse for the wave length, or an irregular frequency) and were replaced by
    /// interpolation in frequency between the same station's good frequencies.
    EnergyCheckRepaired,
    /// Section solves failed the energy check with no good frequency near enough to
    /// interpolate from; their values were used.
    EnergyCheckKept,
    /// Section solves passed the energy check, but the wave excitation strip theory uses (the
    /// near-field Haskind form) differs from the direct scattering solve by more than the
    /// tolerance (1 %): panels coarse for such short waves. Values used.
    ExcitationCheck,
    /// Zero-speed radiation frequencies at which most sections failed the energy check were
    /// left out of the radiation grid.
    RadiationFrequencyDropped,
    /// The upper tail of the zero-speed radiation grid stopped early (B(ω) decayed, or the
    /// panels no longer resolve the waves).
    RadiationGridStopped,
}

/// The warnings of one [`WarningKind`] in a database.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WarningSummary {
    /// The kind.
    pub kind: WarningKind,
    /// Entries of this kind in `warnings`.
    pub warnings: usize,
    /// (Station, frequency) section solves concerned (0 for kinds about whole frequencies).
    pub section_solves: usize,
    /// Frequencies concerned (encounter or radiation-grid frequencies): lowest \[rad/s\].
    pub omega_min_rad_s: f64,
    /// Highest frequency concerned \[rad/s\].
    pub omega_max_rad_s: f64,
    /// For warnings on the encounter grid: the lowest and highest absolute wave frequency ω
    /// whose encounter frequency is concerned \[rad/s\] (to weigh the warning by a sea's
    /// spectrum); absent for the zero-speed radiation grid only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_omega_rad_s: Option<[f64; 2]>,
    /// One line: the count, the frequencies and what it means for the result.
    pub message: String,
}

impl HydroDatabase {
    /// The lines to show a user about the warnings: one per kind (the summary), or with
    /// `verbose` every warning. A database without a summary (written before it existed, or
    /// by another provider) gives one line with its warning count, or every warning with
    /// `verbose`.
    pub fn warning_lines(&self, verbose: bool) -> Vec<String> {
        if verbose || (self.warning_summary.is_empty() && self.warnings.len() <= 1) {
            return self.warnings.clone();
        }
        if self.warning_summary.is_empty() {
            return vec![format!(
                "{} warnings from the hydrodynamic solver (--verbose lists them)",
                self.warnings.len()
            )];
        }
        self.warning_summary
            .iter()
            .map(|s| s.message.clone())
            .collect()
    }
}

/// The conventions sentence written into every database.
pub const CONVENTIONS: &str =
    "SI units; x forward, y to port, z up; origin in the calm waterplane at the LCG; \
heave up positive; pitch bow-down positive (STF); harmonic factor exp(+i omega_e t); \
omega_e = omega - k U cos(beta), beta = 180 deg head seas; F3, F5 per unit wave amplitude, \
wave crest at the origin at t = 0; coefficients at |omega_e|";

impl HydroDatabase {
    /// Number of wave frequencies.
    pub fn len(&self) -> usize {
        self.omega_rad_s.len()
    }

    /// True when the database holds no frequency.
    pub fn is_empty(&self) -> bool {
        self.omega_rad_s.is_empty()
    }

    /// Append one frequency's added mass and damping (`c` from STF Table 1,
    /// [`stf_table`](crate::hydro::stf::stf_table)) to the per-frequency tables; the caller
    /// pushes the frequencies and the excitation.
    pub fn push_coefficients(&mut self, c: &crate::hydro::stf::Coefficients) {
        self.a33.push(c.a33);
        self.a35.push(c.a35);
        self.a53.push(c.a53);
        self.a55.push(c.a55);
        self.b33.push(c.b33);
        self.b35.push(c.b35);
        self.b53.push(c.b53);
        self.b55.push(c.b55);
    }

    /// Check that every per-frequency vector has the same length and every number is finite.
    pub fn check_consistency(&self) -> Result<(), String> {
        let n = self.omega_rad_s.len();
        let named: [(&str, usize); 11] = [
            ("omega_e_rad_s", self.omega_e_rad_s.len()),
            ("a33", self.a33.len()),
            ("a35", self.a35.len()),
            ("a53", self.a53.len()),
            ("a55", self.a55.len()),
            ("b33", self.b33.len()),
            ("b35", self.b35.len()),
            ("b53", self.b53.len()),
            ("b55", self.b55.len()),
            ("f3", self.f3.len()),
            ("f5", self.f5.len()),
        ];
        for (name, len) in named {
            if len != n {
                return Err(format!(
                    "`{name}` has {len} values, expected {n} (one per omega_rad_s)"
                ));
            }
        }
        let scalars = [
            self.rho_kg_m3,
            self.g_m_s2,
            self.speed_mps,
            self.heading_rad,
            self.length_m,
            self.mass_kg,
            self.i55_kg_m2,
            self.c33,
            self.c35,
            self.c53,
            self.c55,
        ];
        if scalars.iter().any(|v| !v.is_finite()) {
            return Err("a scalar field is not finite".into());
        }
        let vectors = [
            &self.omega_rad_s,
            &self.omega_e_rad_s,
            &self.a33,
            &self.a35,
            &self.a53,
            &self.a55,
            &self.b33,
            &self.b35,
            &self.b53,
            &self.b55,
        ];
        if vectors.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
            return Err("a coefficient is not finite".into());
        }
        if self
            .f3
            .iter()
            .chain(self.f5.iter())
            .any(|c| !c.re.is_finite() || !c.im.is_finite())
        {
            return Err("an excitation value is not finite".into());
        }
        for (i, r) in self.radiation_at_speed.iter().enumerate() {
            if !(r.omega_e_rad_s.is_finite() && r.omega_e_rad_s > 0.0) {
                return Err(format!(
                    "`radiation_at_speed[{i}].omega_e_rad_s` = {}: expected a finite frequency > 0",
                    r.omega_e_rad_s
                ));
            }
            if r.a().iter().chain(r.b().iter()).any(|v| !v.is_finite()) {
                return Err(format!(
                    "`radiation_at_speed[{i}]` (omega_e {} rad/s) holds a coefficient that is not finite",
                    r.omega_e_rad_s
                ));
            }
        }
        if let Some(i) = self
            .radiation_at_speed
            .windows(2)
            .position(|w| w[1].omega_e_rad_s <= w[0].omega_e_rad_s)
        {
            return Err(format!(
                "`radiation_at_speed` frequencies must increase: [{}] = {} rad/s is followed by {} rad/s",
                i,
                self.radiation_at_speed[i].omega_e_rad_s,
                self.radiation_at_speed[i + 1].omega_e_rad_s
            ));
        }
        for (name, v) in [
            ("a_infinite_at_speed", &self.a_infinite_at_speed),
            ("b_infinite_at_speed", &self.b_infinite_at_speed),
        ] {
            if v.is_some_and(|v| v.iter().any(|x| !x.is_finite())) {
                return Err(format!("`{name}` holds a value that is not finite"));
            }
        }
        Ok(())
    }

    /// STF coefficients (Table 1 with the transom terms) at this database's speed on the
    /// zero-speed radiation grid, as at-speed radiation data: what a speed-dependent provider
    /// would write for the same hull. Used to test the at-speed fit against the strip data and
    /// to compare it with the exact speed maps of the strip-theory plant.
    pub fn stf_radiation_at_speed(&self) -> Vec<SpeedRadiation> {
        self.radiation
            .iter()
            .map(|si| {
                let c = crate::hydro::stf::stf_coefficients(si, self.speed_mps, self.x_transom_m);
                SpeedRadiation::new(si.omega_rad_s, &c)
            })
            .collect()
    }

    /// This database in the form a speed-dependent provider writes: `radiation` and
    /// `a_infinite` replaced by [`stf_radiation_at_speed`](Self::stf_radiation_at_speed) and
    /// the STF limits (Table 1 as ω → ∞: b → 0, a → a∞, the U/ω² terms vanish)
    /// `a_infinite_at_speed = [A⁰∞, −A¹∞, −A¹∞, A²∞]` (when `a_infinite` is known) and
    /// `b_infinite_at_speed = [U a_A∞, U A⁰∞ − U x_A a_A∞, −U A⁰∞ − U x_A a_A∞, U x_A² a_A∞]`
    /// (when `a_infinite_transom` is known too). A missing limit is identified by the fit.
    pub fn to_at_speed(&self) -> HydroDatabase {
        let mut db = self.clone();
        let (u, xa) = (self.speed_mps, self.x_transom_m);
        db.radiation_at_speed = self.stf_radiation_at_speed();
        db.a_infinite_at_speed = self.a_infinite.map(|a| [a[0], -a[1], -a[1], a[2]]);
        db.b_infinite_at_speed = match (self.a_infinite, self.a_infinite_transom) {
            (Some(a), Some(aa)) => Some([
                u * aa,
                u * a[0] - u * xa * aa,
                -u * a[0] - u * xa * aa,
                u * xa * xa * aa,
            ]),
            _ => None,
        };
        db.radiation.clear();
        db.a_infinite = None;
        db.a_infinite_transom = None;
        db
    }
}
