//! `ridecontrol hydro SCENARIO.json [--out db.json] [--force]`: build the frequency-domain
//! database of a scenario (strip theory on Frank sections) and write it as JSON.

use super::io::{check_overwrite, write_json};
use super::{CmdResult, Failure};
use anyhow::Result;
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::scenario::load::LoadedScenario;
use ridecontrol::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Arguments of `hydro`.
#[derive(Debug, clap::Args)]
pub struct HydroArgs {
    /// Scenario file (JSON).
    pub scenario: PathBuf,
    /// Output database [default: <scenario stem>.hydro.json in the current folder].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite the output if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Read and validate a scenario; errors name the scenario or hull file, the field and the
/// accepted range.
pub fn load_scenario(path: &Path) -> Result<Scenario> {
    Ok(load(path)?.scenario)
}

/// Read and validate a scenario, keeping what it was read from.
pub fn load(path: &Path) -> Result<LoadedScenario> {
    LoadedScenario::from_path(path).map_err(anyhow::Error::new)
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
    let scenario = load_scenario(&args.scenario)?;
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
    println!(
        "  {} stations x {} panels/side, interaction {}, {} wave frequencies {:.3}..{:.3} rad/s, {} zero-speed radiation frequencies",
        scenario.hydro.stations,
        scenario.hydro.panels_per_side,
        interaction_label(&scenario),
        db.len(),
        db.omega_rad_s.iter().copied().fold(f64::INFINITY, f64::min),
        db.omega_rad_s.iter().copied().fold(0.0, f64::max),
        db.radiation.len()
    );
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
