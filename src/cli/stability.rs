//! `ridecontrol stability SCENARIO.json`: closed-loop heave-pitch stability of a foil/tab
//! layout (Zhu & Ma 2020, Eq. 10-14), optionally swept over the T-foil position and area
//! (their Fig. 9-10), as a table, JSON or CSV, with an SVG figure.
//!
//! The scenario gives the vessel, speed and water, and the hydrodynamic database: the file
//! named by `design.database_file`, else built from the hull by the provider of
//! `hydro.method` (as `optimize`, `tune` and `compare` do). The design is `design.selected` if present, else the `actuators`
//! section (l_T, total areas = `demihulls` × `area_per_foil_m2`, aspect ratios, tab position,
//! one surface per demihull) with the rate gains of the `controller`'s PID loops on
//! `pitch_rate` and `heave_velocity` (P part), else the Fig. 10 reference layout (l_T 1 m,
//! A_T = A_F = 0.02 m², total) with `design.controller`'s gains. Flags override each value
//! (`--passive` zeroes the gains). A and B are frozen at the self-consistent pitch natural
//! frequency by default (`--freeze pitch`; see `ridecontrol::design::stability`). An area of
//! 0 leaves that surface out. All inputs are validated before anything is computed or
//! written; bad input exits with code 2. Areas are totals over both demihulls.
//!
//! Output: without a sweep, the `StabilityReport` (JSON) or one `base` CSV row; with
//! `--sweep-lt-m` and/or `--sweep-at-m2`, the `SweepResult` (JSON: `base` report, `map` over
//! both grids when both are given, `lt_curve`, `at_curve`) or CSV rows tagged `base`, `map`,
//! `lt`, `at`. `--plot` (sweeps only) writes the SVG map and curves.

use super::io::write_atomic;
use super::{CmdResult, Failure};
use anyhow::anyhow;
use ridecontrol::actuators::{ActuatorSet, Surface};
use ridecontrol::control::ControllerConfig;
use ridecontrol::design::stability::{self, report_csv, sweep_csv};
use ridecontrol::design::stability_plot::sweep_svg;
use ridecontrol::design::{
    ControllerGains, Design, FreezeFrequency, LiftingSurface, StabilityReport, SweepGrid,
    SweepRequest, SweepResult,
};
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::scenario::ScenarioFile;
use ridecontrol::InvalidInput;
use std::path::PathBuf;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable text.
    Table,
    /// The report (or the sweep result) as JSON.
    Json,
    /// One row per analysed design.
    Csv,
}

/// Which natural frequency A and B are frozen at when `--omega-e-rad-s` is not given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Freeze {
    /// Self-consistent pitch natural frequency (default).
    Pitch,
    /// Self-consistent heave natural frequency.
    Heave,
}

/// Arguments of `ridecontrol stability`.
#[derive(Debug, clap::Args)]
pub struct StabilityArgs {
    /// Scenario file (the vessel, speed and water; `design.database_file` or the hull for the
    /// hydrodynamic database; the design from `design.selected`, else the `actuators` and
    /// `controller` sections, else the Fig. 10 reference layout).
    pub scenario: PathBuf,
    /// T-foil position forward of the LCG [m], in (0, bow] with bow = x_transom_m + length_m
    /// (overrides the scenario).
    #[arg(long, allow_negative_numbers = true)]
    lt_m: Option<f64>,
    /// Total T-foil planform area A_T, both demihulls [m²] (>= 0; 0 = no T-foil; overrides
    /// the scenario).
    #[arg(long, allow_negative_numbers = true)]
    at_m2: Option<f64>,
    /// Total trim-tab planform area A_F, both demihulls [m²] (>= 0; 0 = no tabs; overrides
    /// the scenario).
    #[arg(long, allow_negative_numbers = true)]
    af_m2: Option<f64>,
    /// Trim-tab centre of lift relative to the LCG [m], in [x_transom_m, 0] (default: the
    /// scenario's, else the transom).
    #[arg(long, allow_negative_numbers = true)]
    tab_x_m: Option<f64>,
    /// T-foil feedback gain on bow-up pitch rate [s] (δ = −k ξ̇5; > 0 adds pitch damping).
    #[arg(long, allow_negative_numbers = true)]
    tfoil_pitch_rate_gain_s: Option<f64>,
    /// T-foil feedback gain on heave velocity [rad·s/m] (δ = −k η̇3).
    #[arg(long, allow_negative_numbers = true)]
    tfoil_heave_rate_gain_rad_s_per_m: Option<f64>,
    /// Trim-tab feedback gain on bow-up pitch rate [s] (δ = −k ξ̇5; < 0 adds pitch damping).
    #[arg(long, allow_negative_numbers = true)]
    tab_pitch_rate_gain_s: Option<f64>,
    /// Trim-tab feedback gain on heave velocity [rad·s/m] (δ = −k η̇3).
    #[arg(long, allow_negative_numbers = true)]
    tab_heave_rate_gain_rad_s_per_m: Option<f64>,
    /// Passive surfaces: all gains zero (the paper's Fig. 9-10 analysis).
    #[arg(long)]
    passive: bool,
    /// Freeze A and B at this encounter frequency [rad/s] (> 0) instead of a natural one.
    #[arg(long, allow_negative_numbers = true)]
    omega_e_rad_s: Option<f64>,
    /// Natural frequency to freeze at when --omega-e-rad-s is absent.
    #[arg(long, value_enum, default_value_t = Freeze::Pitch)]
    freeze: Freeze,
    /// Sweep l_T: START:STOP:COUNT [m], e.g. 0.5:2.0:31.
    #[arg(long, value_name = "START:STOP:COUNT", allow_hyphen_values = true)]
    sweep_lt_m: Option<String>,
    /// Sweep the total A_T: START:STOP:COUNT [m²], e.g. 0.01:0.08:29.
    #[arg(long, value_name = "START:STOP:COUNT", allow_hyphen_values = true)]
    sweep_at_m2: Option<String>,
    /// Output format (to stdout, or to --output).
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the output to this file (atomically) instead of stdout.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Write an SVG figure of the sweep (map and curves) to this file.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
}

fn flag_err(
    flag: &str,
    value: impl std::fmt::Display,
    expected: impl Into<String>,
) -> anyhow::Error {
    anyhow!(InvalidInput::new(flag, value, expected))
}

struct Validated {
    db: HydroDatabase,
    surfaces: Vec<LiftingSurface>,
    freeze: FreezeFrequency,
    request: Option<SweepRequest>,
    /// The base design (l_T, total A_T) for the CSV row.
    lt_m: f64,
    at_m2: f64,
    /// Where the design came from.
    source: String,
    notes: Vec<String>,
}

/// The effective aspect ratio whose Eq. 9 lift slope is `cl` [1/rad] (bisection; Eq. 9 rises
/// monotonically from 0 to 1.8π).
fn effective_aspect_ratio_of_slope(cl: f64) -> Option<f64> {
    let max = 1.8 * std::f64::consts::PI;
    if !(cl > 0.0 && cl < max) {
        return None;
    }
    let (mut lo, mut hi) = (1e-9_f64, 1e6_f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if ridecontrol::design::stability::lift_slope_per_rad(mid) < cl {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some((lo * hi).sqrt())
}

/// Surface templates (aspect ratios, count, tab position) and rate gains from the scenario's
/// `actuators` and `controller` sections.
struct FromRunSections {
    lt_m: Option<f64>,
    at_m2: f64,
    af_m2: f64,
    tab_x_m: Option<f64>,
    foil_ar: Option<f64>,
    tab_ae: Option<f64>,
    count: usize,
    gains: ControllerGains,
    notes: Vec<String>,
}

fn from_run_sections(file: &ScenarioFile) -> anyhow::Result<Option<FromRunSections>> {
    let Some(cfg) = &file.actuators else {
        return Ok(None);
    };
    let set = ActuatorSet::from_config(cfg).map_err(|e| anyhow!(e.within("actuators")))?;
    let (at, af) = cfg.total_areas_m2();
    let mut out = FromRunSections {
        lt_m: cfg.tfoil.as_ref().map(|f| f.lt_m),
        at_m2: at,
        af_m2: af,
        tab_x_m: cfg.trimtab.as_ref().map(|t| t.x_m),
        foil_ar: None,
        tab_ae: None,
        count: cfg.demihulls,
        gains: ControllerGains::default(),
        notes: Vec::new(),
    };
    for a in set.actuators() {
        match a.surface() {
            Surface::TFoil(f) => out.foil_ar = Some(f.aspect_ratio),
            Surface::TrimTab(t) => {
                out.tab_ae = effective_aspect_ratio_of_slope(t.cl_delta);
                if out.tab_ae.is_none() {
                    out.notes.push(format!(
                        "trim-tab lift slope {:.3}/rad is beyond Eq. 9's range: default aspect ratio used",
                        t.cl_delta
                    ));
                }
            }
        }
    }
    if let Some(ControllerConfig::Pid { loops, .. }) = &file.controller {
        for l in loops {
            let first = l.actuators.first().map(String::as_str).unwrap_or("");
            let g = if first.starts_with("tfoil") {
                &mut out.gains.tfoil
            } else if first.starts_with("trimtab") {
                &mut out.gains.tab
            } else {
                continue;
            };
            // δ = −k ξ̇5 (bow-up) is kp = −k on the bow-down `pitch_rate`; δ = −k η̇3 is
            // kp = k on `heave_velocity` (the PID error is r − y).
            match l.signal.as_str() {
                "pitch_rate" => g.pitch_up_rate_s = -l.kp,
                "heave_velocity" => g.heave_rate_rad_s_per_m = l.kp,
                other => {
                    if l.kp != 0.0 || l.ki != 0.0 || l.kd != 0.0 {
                        out.notes.push(format!(
                            "controller loop on `{other}` left out (the stability model takes rate feedback on pitch_rate and heave_velocity only)"
                        ))
                    }
                    continue;
                }
            }
            if l.ki != 0.0 || l.kd != 0.0 {
                out.notes.push(format!(
                    "controller loop on `{}`: ki, kd left out (proportional part only)",
                    l.signal
                ));
            }
        }
    }
    Ok(Some(out))
}

fn validate(args: &StabilityArgs) -> anyhow::Result<Validated> {
    let (_, file, db) = super::optimize::load_scenario_and_database(&args.scenario)?;
    db.check_consistency()
        .map_err(|e| anyhow!("invalid database of `{}`: {e}", args.scenario.display()))?;
    if db.length_m.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        || !db.x_transom_m.is_finite()
    {
        return Err(anyhow!(
            "invalid database of `{}`: `length_m` = {} must be > 0",
            args.scenario.display(),
            db.length_m
        ));
    }
    let run = from_run_sections(&file)
        .map_err(|e| anyhow!("invalid `{}`: {e}", args.scenario.display()))?;
    let section = file.design.as_ref();
    // The base design: design.selected, else the run sections, else the Fig. 10 reference.
    let (mut design, source) = if let Some(d) = section.and_then(|s| s.selected) {
        (d, "design.selected".to_string())
    } else if let Some(r) = &run {
        (
            Design {
                l_t_m: r.lt_m.unwrap_or(1.0),
                at_m2: r.at_m2,
                af_m2: r.af_m2,
                gains: r.gains,
            },
            "the actuators and controller sections".to_string(),
        )
    } else {
        (
            Design {
                l_t_m: 1.0,
                at_m2: 0.02,
                af_m2: 0.02,
                gains: section.map(|s| s.controller).unwrap_or_default(),
            },
            "the Fig. 10 reference layout (l_T 1 m, A_T = A_F = 0.02 m²)".to_string(),
        )
    };
    let mut tab_x = args
        .tab_x_m
        .or_else(|| section.and_then(|s| s.tab_x_m))
        .or_else(|| run.as_ref().and_then(|r| r.tab_x_m))
        .unwrap_or(db.x_transom_m);
    if let Some(v) = args.lt_m {
        design.l_t_m = v;
    }
    if let Some(v) = args.at_m2 {
        design.at_m2 = v;
    }
    if let Some(v) = args.af_m2 {
        design.af_m2 = v;
    }
    if args.passive {
        design.gains = ControllerGains::default();
    }
    for (v, g) in [
        (
            args.tfoil_pitch_rate_gain_s,
            &mut design.gains.tfoil.pitch_up_rate_s,
        ),
        (
            args.tfoil_heave_rate_gain_rad_s_per_m,
            &mut design.gains.tfoil.heave_rate_rad_s_per_m,
        ),
        (
            args.tab_pitch_rate_gain_s,
            &mut design.gains.tab.pitch_up_rate_s,
        ),
        (
            args.tab_heave_rate_gain_rad_s_per_m,
            &mut design.gains.tab.heave_rate_rad_s_per_m,
        ),
    ] {
        if let Some(v) = v {
            *g = v;
        }
    }
    let bow = db.x_transom_m + db.length_m;
    let lt_range = format!(
        "a number in (0, {bow:.4}] (forward of the LCG, at most the bow x_transom_m + length_m)"
    );
    if !(design.l_t_m > 0.0 && design.l_t_m <= bow) {
        return Err(flag_err("--lt-m", design.l_t_m, lt_range));
    }
    for (flag, v) in [("--at-m2", design.at_m2), ("--af-m2", design.af_m2)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(flag_err(
                flag,
                v,
                "a finite total area >= 0 (0 = surface absent)",
            ));
        }
    }
    // A tab position a hair aft of the database's transom (rounding in the scenario) is the
    // transom.
    if tab_x < db.x_transom_m && tab_x >= db.x_transom_m - 1e-3 * db.length_m {
        tab_x = db.x_transom_m;
    }
    if !(tab_x.is_finite() && tab_x >= db.x_transom_m && tab_x <= 0.0) {
        return Err(flag_err(
            "--tab-x-m",
            tab_x,
            format!(
                "a number in [{:.4}, 0] (between the transom and the LCG)",
                db.x_transom_m
            ),
        ));
    }
    for (flag, v) in [
        (
            "--tfoil-pitch-rate-gain-s",
            design.gains.tfoil.pitch_up_rate_s,
        ),
        (
            "--tfoil-heave-rate-gain-rad-s-per-m",
            design.gains.tfoil.heave_rate_rad_s_per_m,
        ),
        ("--tab-pitch-rate-gain-s", design.gains.tab.pitch_up_rate_s),
        (
            "--tab-heave-rate-gain-rad-s-per-m",
            design.gains.tab.heave_rate_rad_s_per_m,
        ),
    ] {
        if !v.is_finite() {
            return Err(flag_err(flag, v, "a finite number"));
        }
    }
    let freeze = match args.omega_e_rad_s {
        Some(w) if w.is_finite() && w > 0.0 => FreezeFrequency::Given { omega_e_rad_s: w },
        Some(w) => return Err(flag_err("--omega-e-rad-s", w, "a finite frequency > 0")),
        None => match args.freeze {
            Freeze::Pitch => FreezeFrequency::NaturalPitch,
            Freeze::Heave => FreezeFrequency::NaturalHeave,
        },
    };
    let lt_grid = args
        .sweep_lt_m
        .as_deref()
        .map(|t| SweepGrid::parse("--sweep-lt-m", t))
        .transpose()?;
    let at_grid = args
        .sweep_at_m2
        .as_deref()
        .map(|t| SweepGrid::parse("--sweep-at-m2", t))
        .transpose()?;
    if let Some(g) = &lt_grid {
        if !(g.start > 0.0 && g.stop <= bow) {
            return Err(flag_err(
                "--sweep-lt-m",
                format!("{}:{}:{}", g.start, g.stop, g.count),
                format!("START:STOP:COUNT with values in (0, {bow:.4}]"),
            ));
        }
    }
    if let Some(g) = &at_grid {
        if g.start <= 0.0 {
            return Err(flag_err(
                "--sweep-at-m2",
                format!("{}:{}:{}", g.start, g.stop, g.count),
                "START:STOP:COUNT with areas > 0",
            ));
        }
    }
    let request = (lt_grid.is_some() || at_grid.is_some()).then_some(SweepRequest {
        lt_m: lt_grid,
        at_m2: at_grid,
    });
    if request.is_some() && design.at_m2 <= 0.0 {
        return Err(flag_err(
            "--at-m2",
            design.at_m2,
            "an area > 0 when sweeping the T-foil",
        ));
    }
    if request.is_none() && args.plot.is_some() {
        return Err(flag_err(
            "--plot",
            args.plot
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            "only with --sweep-lt-m and/or --sweep-at-m2",
        ));
    }
    let count = run.as_ref().map_or(2, |r| r.count);
    let mut surfaces = Vec::new();
    if design.at_m2 > 0.0 {
        let mut f = LiftingSurface::t_foil(design.l_t_m, design.at_m2)?
            .with_count(count)?
            .with_gains(design.gains.tfoil)?;
        if let Some(ar) = run.as_ref().and_then(|r| r.foil_ar) {
            f = f.with_aspect_ratio(ar, ar)?;
        }
        surfaces.push(f);
    }
    if design.af_m2 > 0.0 {
        let mut t = LiftingSurface::trim_tab(tab_x, design.af_m2)?
            .with_count(count)?
            .with_gains(design.gains.tab)?;
        if let Some(ae) = run.as_ref().and_then(|r| r.tab_ae) {
            let ar = t.aspect_ratio;
            t = t.with_aspect_ratio(ar, ae)?;
        }
        surfaces.push(t);
    }
    Ok(Validated {
        db,
        surfaces,
        freeze,
        request,
        lt_m: design.l_t_m,
        at_m2: design.at_m2,
        source,
        notes: run.map(|r| r.notes).unwrap_or_default(),
    })
}

fn opt(v: Option<f64>, prec: usize) -> String {
    v.map(|x| format!("{x:.prec$}"))
        .unwrap_or_else(|| "-".into())
}

fn report_table(db: &HydroDatabase, r: &StabilityReport) -> String {
    let mut s = String::new();
    let fr = ridecontrol::units::froude(r.speed_mps, db.length_m, db.g_m_s2);
    s += &format!(
        "Stability of {} at U = {:.3} m/s (Fn {:.3}); A, B frozen at {:.4} rad/s ({}, {} iterations)\n",
        db.vessel, r.speed_mps, fr, r.omega_freeze_rad_s, r.freeze, r.freeze_iterations
    );
    if r.surfaces.is_empty() {
        s += "surfaces: none (bare hull)\n";
    }
    for t in &r.surfaces {
        let sf = &t.surface;
        s += &format!(
            "surface {:?}: x {:.3} m, total area {:.4} m² ({} x {:.4} m²), A_e {:.2}, C_La {:.3} /rad, K_L {:.1} N/rad, added mass {:.3} kg, gains: pitch-up rate {} s, heave rate {} rad s/m\n",
            sf.kind, sf.x_m, sf.area_m2, sf.count, sf.area_m2 / sf.count as f64, sf.effective_aspect_ratio, t.lift_slope_per_rad,
            t.lift_per_rad_n, t.added_mass_used_kg, sf.gains.pitch_up_rate_s, sf.gains.heave_rate_rad_s_per_m
        );
    }
    let q = &r.quartic;
    s += &format!(
        "quartic: a = {:.6e}, b = {:.6e}, c = {:.6e}, d = {:.6e}, e = {:.6e}\n",
        q.a, q.b, q.c, q.d, q.e
    );
    s += "Routh-Hurwitz conditions:\n";
    for c in &r.routh_hurwitz {
        s += &format!(
            "  {:<38} {:>14.6e}  {}\n",
            c.name,
            c.value,
            if c.satisfied { "holds" } else { "FAILS" }
        );
    }
    s += "roots [1/s]:";
    for root in &r.roots {
        s += &format!("  {:.4}{:+.4}i", root.re_per_s, root.im_rad_s);
    }
    s += "\n";
    s += &format!(
        "{:<6} {:<12} {:>9} {:>14} {:>24} {:>12}\n",
        "mode", "kind", "period_s", "damping_ratio", "natural_frequency_rad_s", "pitch_share"
    );
    for (name, m) in [("heave", &r.heave), ("pitch", &r.pitch)] {
        s += &format!(
            "{:<6} {:<12} {:>9} {:>14} {:>24.4} {:>12.3}\n",
            name,
            format!("{:?}", m.kind).to_lowercase(),
            opt(m.period_s, 4),
            opt(m.damping_ratio, 4),
            m.natural_frequency_rad_s,
            m.pitch_share
        );
    }
    s += &format!(
        "verdict: {} (max Re λ = {:.4e} 1/s)\n",
        if r.stable { "STABLE" } else { "UNSTABLE" },
        r.max_real_part_per_s
    );
    for w in &r.warnings {
        s += &format!("warning: {w}\n");
    }
    s
}

fn sweep_table(db: &HydroDatabase, r: &SweepResult) -> String {
    let mut s = report_table(db, &r.base);
    if !r.map.is_empty() {
        s += "\nstability map ('+' stable, 'x' unstable); rows A_T [m²] (top = largest), columns l_T [m]\n";
        let n = r.lt_m.len();
        for (j, at) in r.at_m2.iter().enumerate().rev() {
            s += &format!("{at:>8.4} ");
            for i in 0..n {
                s.push(if r.map[j * n + i].stable { '+' } else { 'x' });
            }
            s.push('\n');
        }
        s += &format!(
            "         l_T from {:.3} to {:.3} m in {} steps\n",
            r.lt_m[0],
            r.lt_m[n - 1],
            n
        );
    }
    for (title, pts) in [
        (
            format!("versus l_T at A_T = {:.4} m²", r.base_at_m2),
            &r.lt_curve,
        ),
        (
            format!("versus A_T at l_T = {:.3} m", r.base_lt_m),
            &r.at_curve,
        ),
    ] {
        if pts.is_empty() {
            continue;
        }
        s += &format!("\n{title}\n");
        s += &format!(
            "{:>8} {:>9} {:>7} {:>14} {:>19} {:>14} {:>19}\n",
            "lt_m",
            "at_m2",
            "stable",
            "heave_period_s",
            "heave_damping_ratio",
            "pitch_period_s",
            "pitch_damping_ratio"
        );
        for p in pts.iter() {
            s += &format!(
                "{:>8.4} {:>9.5} {:>7} {:>14} {:>19} {:>14} {:>19}\n",
                p.lt_m,
                p.at_m2,
                p.stable,
                opt(p.heave_period_s, 4),
                opt(p.heave_damping_ratio, 4),
                opt(p.pitch_period_s, 4),
                opt(p.pitch_damping_ratio, 4)
            );
        }
    }
    s
}

/// Run `ridecontrol stability`.
pub fn run(args: StabilityArgs) -> CmdResult {
    let v = validate(&args)?;
    eprintln!("design from {}", v.source);
    for n in &v.notes {
        eprintln!("note: {n}");
    }
    let (text, svg) = match &v.request {
        None => {
            let r = stability::analyse(&v.db, &v.surfaces, v.freeze).map_err(Failure::runtime)?;
            let text = match args.format {
                Format::Table => report_table(&v.db, &r),
                Format::Json => serde_json::to_string_pretty(&r).map_err(Failure::runtime)? + "\n",
                Format::Csv => report_csv(v.lt_m, v.at_m2, &r),
            };
            (text, None)
        }
        Some(req) => {
            let r =
                stability::sweep(&v.db, &v.surfaces, v.freeze, req).map_err(Failure::runtime)?;
            let text = match args.format {
                Format::Table => sweep_table(&v.db, &r),
                Format::Json => serde_json::to_string_pretty(&r).map_err(Failure::runtime)? + "\n",
                Format::Csv => sweep_csv(&r),
            };
            let svg = match &args.plot {
                Some(_) => Some(sweep_svg(&r).map_err(Failure::runtime)?),
                None => None,
            };
            (text, svg)
        }
    };
    if let (Some(path), Some(svg)) = (&args.plot, &svg) {
        write_atomic(path, svg.as_bytes()).map_err(Failure::runtime)?;
    }
    match &args.output {
        Some(path) => write_atomic(path, text.as_bytes()).map_err(Failure::runtime)?,
        None => print!("{text}"),
    }
    Ok(())
}
