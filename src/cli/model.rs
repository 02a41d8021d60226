//! `ridecontrol model SCENARIO.json --export FILE.json [--force]`: write the linear plant of a
//! scenario (hull plus the fixed surfaces' linear terms) for python-control / MATLAB:
//! continuous and ZOH-discrete A, B, C, D with named inputs, states and outputs, the control
//! derivatives of every actuator, and the fit report of a fluid-memory plant.

use super::hydro::load;
use super::io::{check_overwrite, write_json};
use super::{CmdResult, Failure};
use ridecontrol::scenario::session::{model_export_with, SessionError};
use std::path::PathBuf;

/// Arguments of `model`.
#[derive(Debug, clap::Args)]
pub struct ModelArgs {
    /// Scenario file (JSON) with `sea` and `simulation` sections.
    pub scenario: PathBuf,
    /// Output JSON file.
    #[arg(long)]
    pub export: PathBuf,
    /// Overwrite the output if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Run `model`.
pub fn run(args: ModelArgs) -> CmdResult {
    let loaded = load(&args.scenario)?;
    loaded.run_settings(&Default::default())?;
    check_overwrite(&args.export, args.force)?;
    let db = loaded.build_database().map_err(|e| {
        if e.is_input() {
            Failure::Input(e.into())
        } else {
            Failure::Runtime(e.into())
        }
    })?;
    super::print_database_warnings(&db);
    let out = model_export_with(&loaded, &db).map_err(|e: SessionError| {
        if e.is_input() {
            Failure::Input(e.into())
        } else {
            Failure::Runtime(e.into())
        }
    })?;
    write_json(&args.export, &out)?;
    println!(
        "{}: {} states, {} outputs; wrote `{}`",
        out.scenario,
        out.plant.state_names.len(),
        out.plant.output_names.len(),
        args.export.display()
    );
    Ok(())
}
