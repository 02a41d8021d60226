//! `ridecontrol tune SCENARIO.json [--budget N] [--seed N] [--out tuned.json]`: tune the four
//! rate gains of the scenario's design (`design.selected`, else the Fig. 10 reference layout
//! l_T = 1 m, A_T = A_F = 0.02 m²) by Nelder-Mead on the penalised scalar objective of
//! [`ridecontrol::design::tune`], in the scenario's `design` sea; print the before/after
//! table and write the tuned scenario. The evaluation is deterministic (frequency domain), so
//! `--seed` only labels the run.

use super::io::write_json;
use super::optimize::{load, log_run, problem, run_scenario, scenario_with};
use super::{CmdResult, Failure};
use anyhow::anyhow;
use ridecontrol::design::{tune, Design, TuneResult};
use std::path::PathBuf;

/// Arguments of `ridecontrol tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// Scenario file with a `design` section.
    pub scenario: PathBuf,
    /// Maximum evaluations.
    #[arg(long, default_value_t = 300)]
    pub budget: usize,
    /// Seed (recorded; the method is deterministic).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Tuned scenario file.
    #[arg(long, default_value = "tuned.json")]
    pub out: PathBuf,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// The Fig. 10 reference layout with `gains`.
pub(super) fn reference_design(gains: ridecontrol::design::ControllerGains) -> Design {
    Design {
        l_t_m: 1.0,
        at_m2: 0.02,
        af_m2: 0.02,
        gains,
    }
}

fn print_table(names: &[String], r: &TuneResult) {
    println!("{:<28} {:>14} {:>14}", "", "before", "after");
    for (k, n) in ridecontrol::design::GAIN_NAMES.iter().enumerate() {
        println!(
            "{:<28} {:>14.5} {:>14.5}",
            n,
            r.before.gains.tunable()[k],
            r.after.gains.tunable()[k]
        );
    }
    for (k, n) in names.iter().enumerate() {
        println!("{:<28} {:>14.5} {:>14.5}", n, r.before_f[k], r.after_f[k]);
    }
    let worst = |g: &[f64]| g.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    println!(
        "{:<28} {:>14.4} {:>14.4}",
        "max constraint g (<= 0 ok)",
        worst(&r.before_g),
        worst(&r.after_g)
    );
    println!(
        "{:<28} {:>14.5} {:>14.5}",
        "scalar objective J", r.before_j, r.after_j
    );
}

/// Run the command.
pub fn run(args: TuneArgs) -> CmdResult {
    if args.budget < 6 {
        return Err(anyhow!("`--budget` = {}: expected ≥ 6 evaluations", args.budget).into());
    }
    let setup = load(&args.scenario)?;
    let bounds = setup.bounds().map_err(super::optimize::setup_failure)?;
    let p = problem(&setup, bounds, false)?;
    let start = setup
        .section
        .selected
        .unwrap_or_else(|| reference_design(setup.section.controller));
    let r = tune(&p, &start, &bounds, args.budget).map_err(Failure::runtime)?;
    if let Some(sig) = super::signals::requested() {
        return Err(Failure::Interrupted(
            sig,
            format!(
                "tune of `{}` stopped before writing anything",
                args.scenario.display()
            ),
        ));
    }
    let names: Vec<String> = p
        .objectives()
        .iter()
        .map(|o| o.name().to_string())
        .collect();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r).map_err(Failure::runtime)?
        );
    } else {
        println!(
            "tune {} (Nelder-Mead, {} evaluations, seed {}):",
            setup.name(),
            r.evaluations,
            args.seed
        );
        print_table(&names, &r);
    }
    let note = "Gains tuned by `ridecontrol tune` (Nelder-Mead).";
    let v = scenario_with(&setup, &r.after, note)?;
    write_json(&args.out, &v).map_err(Failure::runtime)?;
    if !args.json {
        println!("wrote {}", args.out.display());
    }
    let stem = args.out.with_extension("");
    let stem = stem.to_string_lossy();
    for (tag, d) in [("before", &r.before), ("after", &r.after)] {
        if run_scenario(&setup, d)?.is_none() {
            continue;
        }
        let sc = PathBuf::from(format!("{stem}.{tag}_run.json"));
        let mcap = PathBuf::from(format!("{stem}.{tag}.mcap"));
        if log_run(&setup, d, note, &sc, &mcap)? && !args.json {
            println!(
                "time-domain run {tag}: {} -> {}",
                sc.display(),
                mcap.display()
            );
        }
    }
    Ok(())
}
