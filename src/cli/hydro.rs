//! `ridecontrol hydro SCENARIO.json [--out db.json] [--method strip|2.5d|auto] [--force]`:
//! build the frequency-domain database of a scenario (strip theory on Frank sections, or 2.5-D
//! high-speed theory, as `hydro.method` or `--method` says) and write it as JSON.

use super::io::{check_overwrite, write_json};
use super::{CmdResult, Failure};
use anyhow::Result;
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::scenario::load::LoadedScenario;
use ridecontrol::scenario::{MethodSpec, Scenario};
use std::path::{Path, PathBuf};

/// Arguments of `hydro`.
#[derive(Debug, clap::Args)]
pub struct HydroArgs {
    /// Scenario file (JSON).
    pub scenario: PathBuf,
    /// Output database [default: <scenario stem>.hydro.json in the current folder].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Hydrodynamic provider, overriding the scenario's `hydro.method`: `strip`, `2.5d`
    /// (head seas, Fn >= 0.2, a hull with a fine bow) or `auto` (2.5-D in head seas at
    /// Fn >= 0.4 when the bow allows it, strip theory otherwise).
    #[arg(long)]
    pub method: Option<MethodSpec>,
    /// Overwrite the output if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Read and validate a scenario, keeping what it was read from.
pub fn load(path: &Path) -> Result<LoadedScenario> {
    LoadedScenario::from_path(path).map_err(anyhow::Error::new)
}

/// Read and validate a scenario with the provider `method` instead of its `hydro.method`
/// (when given).
pub fn load_with_method(path: &Path, method: Option<MethodSpec>) -> Result<Scenario> {
    let loaded = load(path)?;
    Ok(match method {
        Some(m) => loaded.with_method(m).map_err(anyhow::Error::new)?.scenario,
        None => loaded.scenario,
    })
}

/// "on", "off", or the `auto` decision with its round-trip number.
fn interaction_label(scenario: &Scenario) -> String {
    let on = if scenario.hydro.interaction {
        "on"
    } else {
        "off"
    };
    match &scenario.hydro.interaction_criterion {
        Some(c) => format!(
            "{on} (auto: {:.2} gap round trips in L/U, coupled from {})",
            c.round_trips,
            ridecontrol::hydro::MIN_GAP_ROUND_TRIPS
        ),
        None => on.to_string(),
    }
}

/// Build the database of a validated scenario with the Frank section solver.
pub fn compute(scenario: &Scenario) -> Result<HydroDatabase, Failure> {
    ridecontrol::hydro::database(&scenario.hydro_input()).map_err(Failure::runtime)
}

/// Run `hydro`.
pub fn run(args: HydroArgs) -> CmdResult {
    let scenario = load_with_method(&args.scenario, args.method)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .scenario
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into());
        PathBuf::from(format!("{stem}.hydro.json"))
    });
    check_overwrite(&out, args.force)?;
    let t0 = std::time::Instant::now();
    let db = compute(&scenario)?;
    let dt = t0.elapsed().as_secs_f64();
    write_json(&out, &db)?;
    let hs = &scenario.vessel.hydrostatics;
    println!(
        "{}: {} ({} hull{}), Fn {:.3} (U = {:.3} m/s), heading {:.1} deg",
        scenario.name,
        db.vessel,
        scenario.vessel.hull.hull_count(),
        if scenario.vessel.hull.hull_count() > 1 {
            "s"
        } else {
            ""
        },
        scenario.froude(),
        scenario.speed_mps,
        db.heading_rad.to_degrees()
    );
    println!(
        "  L {:.3} m, volume {:.5} m3, displacement {:.2} kg (rho {} kg/m3), mass {:.2} kg, LCG {:.3} m, k_yy {:.3} m",
        db.length_m, hs.volume_m3, hs.displacement_kg, db.rho_kg_m3, db.mass_kg,
        scenario.vessel.lcg_m, scenario.vessel.kyy_m
    );
    let (wlo, whi) = (
        db.omega_rad_s.iter().copied().fold(f64::INFINITY, f64::min),
        db.omega_rad_s.iter().copied().fold(0.0, f64::max),
    );
    match scenario.method {
        ridecontrol::hydro::HydroMethod::Strip => println!(
            "  strip theory: {} stations x {} panels/side, interaction {}, {} wave frequencies {:.3}..{:.3} rad/s, {} zero-speed radiation frequencies",
            scenario.hydro.stations,
            scenario.hydro.panels_per_side,
            interaction_label(&scenario),
            db.len(),
            wlo,
            whi,
            db.radiation.len()
        ),
        ridecontrol::hydro::HydroMethod::HighSpeed => println!(
            "  2.5-D theory: {} body panels/side, {} wave frequencies {:.3}..{:.3} rad/s, {} at-speed radiation frequencies",
            scenario.highspeed.body_panels_per_side,
            db.len(),
            wlo,
            whi,
            db.radiation_at_speed.len()
        ),
    }
    println!(
        "  C33 {:.4e} N/m, C55 {:.4e} N m/rad; {} warning(s); {:.2} s; wrote `{}`",
        db.c33,
        db.c55,
        db.warnings.len(),
        dt,
        out.display()
    );
    super::print_database_warnings(&db);
    Ok(())
}
