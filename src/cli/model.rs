//! `ridecontrol model SCENARIO.json --export FILE.json [--force]`: write the linear plant of a
//! scenario (hull plus the fixed surfaces' linear terms) for python-control / MATLAB:
//! continuous and ZOH-discrete A, B, C, D with named inputs, states and outputs, the control
//! derivatives of every actuator, and the fit report of a fluid-memory plant.

use super::io::{check_overwrite, write_json};
use super::run::load_run;
use super::{CmdResult, Failure};
use anyhow::anyhow;
use ridecontrol::model::{FitReport, PlantExport};
use ridecontrol::scenario::run::build_plants;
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

/// Control input of one actuator: force and moment per radian of its angle.
#[derive(Debug, serde::Serialize)]
struct ControlColumn {
    name: String,
    heave_force_n_per_rad: f64,
    pitch_moment_nm_per_rad: f64,
}

#[derive(Debug, serde::Serialize)]
struct ModelFile {
    scenario: String,
    plant_choice: String,
    description: String,
    plant: PlantExport,
    actuator_inputs: Vec<ControlColumn>,
    fit_report: Option<FitReport>,
}

/// Run `model`.
pub fn run(args: ModelArgs) -> CmdResult {
    let (_text, _file, scenario, run) = load_run(&args.scenario, None, None, None)?;
    check_overwrite(&args.export, args.force)?;
    let db = super::hydro::compute(&scenario)?;
    super::print_database_warnings(&db);
    let field = run.sea.realise(run.seed, db.speed_mps);
    let (plant, _hull, report) = build_plants(&db, &run, &field).map_err(|e| {
        Failure::runtime(anyhow!(
            "building the plant of `{}` failed: {e}",
            args.scenario.display()
        ))
    })?;
    let export = plant.export(run.dt_s).map_err(Failure::runtime)?;
    let actuator_inputs = run
        .actuators
        .actuators()
        .iter()
        .map(|a| {
            let t = a.linear_terms(db.rho_kg_m3, db.speed_mps);
            ControlColumn {
                name: a.name().to_string(),
                heave_force_n_per_rad: t.f3_per_rad,
                pitch_moment_nm_per_rad: t.f5_per_rad,
            }
        })
        .collect();
    let out = ModelFile {
        scenario: scenario.name.clone(),
        plant_choice: format!("{:?}", run.plant),
        description: "x' = A x + B u, y = C x + D u; u = [heave force N (up), pitch moment N m \
                      (bow down)]; states and outputs named; pitch bow-down positive; the fixed \
                      T-foils' added mass, damping and stiffness are included; an actuator's \
                      input column is B times its actuator_inputs entry; discrete = ZOH at dt_s"
            .into(),
        plant: export,
        actuator_inputs,
        fit_report: report,
    };
    write_json(&args.export, &out)?;
    println!(
        "{}: {} states, {} outputs; wrote `{}`",
        scenario.name,
        plant.n_states(),
        plant.n_outputs(),
        args.export.display()
    );
    Ok(())
}
