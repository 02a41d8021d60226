//! `ridecontrol compare SCENARIO.json [--design l_T,A_T,A_F ...]`: the paper's Table 2/3
//! layout — naked hull, the baseline RCS (the Fig. 10 reference layout l_T = 1 m,
//! A_T = A_F = 0.02 m² with its gains tuned), and each given design (gains tuned too unless
//! `--no-tune`; without `--design`, the scenario's `design.selected` as it is) — with each
//! objective and its reduction relative to the naked hull in percent, and the appendage drag
//! of each design ([`ridecontrol::design::drag`]). The rows are evaluated by the evaluator
//! `optimize` uses on the scenario (time-domain for an irregular design sea when the scenario
//! has its run sections; `--evaluator` overrides), so that a design `optimize` recommends is
//! judged here as it was judged in the search; the gains are tuned on the frequency-domain
//! objective (the exact linear steady state), as `ridecontrol tune` tunes them.

use super::optimize::{load, problem, problem_for};
use super::tune::reference_design;
use super::{CmdResult, Failure};
use anyhow::anyhow;
use ridecontrol::design::setup::DesignOptions;
use ridecontrol::design::{tune, Design};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `ridecontrol compare`.
#[derive(Debug, clap::Args)]
pub struct CompareArgs {
    /// Scenario file with a `design` section.
    pub scenario: PathBuf,
    /// A design l_T,A_T,A_F (repeatable).
    #[arg(long, value_name = "L_T,A_T,A_F")]
    pub design: Vec<String>,
    /// Use the scenario's gains for the given designs instead of tuning them.
    #[arg(long)]
    pub no_tune: bool,
    /// Tuning budget per design.
    #[arg(long, default_value_t = 300)]
    pub budget: usize,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Report the full-size vessel's values (Froude scaling by the hull's `froude_scale`).
    #[arg(long)]
    pub full_scale: bool,
    /// Evaluator of the rows [default: the one `optimize` uses on this scenario:
    /// time-domain for an irregular design sea when the scenario has its run sections, else
    /// frequency-domain].
    #[arg(long, value_name = "time-domain|frequency-domain")]
    pub evaluator: Option<String>,
}

#[derive(Serialize)]
struct Row {
    case: String,
    design: Design,
    objectives: Vec<f64>,
    /// Per objective, `100 (1 − f / f_naked)`; `null` where the naked hull's value is 0
    /// (the appendage drag).
    reduction_percent: Vec<Option<f64>>,
    /// Appendage drag of the design's foils and tabs \[N\] (whether or not it is an
    /// objective).
    appendage_drag_n: f64,
    max_constraint: f64,
    feasible: bool,
}

#[derive(Serialize)]
struct Table {
    scenario: String,
    scale: &'static str,
    evaluator: &'static str,
    objectives: Vec<String>,
    rows: Vec<Row>,
}

/// Run the command.
pub fn run(args: CompareArgs) -> CmdResult {
    let mut designs = Vec::new();
    for s in &args.design {
        let v: Vec<f64> = s
            .split(',')
            .map(|t| t.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| anyhow!("`--design` = \"{s}\": expected l_T,A_T,A_F"))?;
        match v[..] {
            [l, a, f] if l > 0.0 && a >= 0.0 && f >= 0.0 => designs.push((l, a, f)),
            _ => {
                return Err(anyhow!(
                    "`--design` = \"{s}\": expected l_T,A_T,A_F with l_T > 0 and areas ≥ 0"
                )
                .into())
            }
        }
    }
    let mut setup = load(&args.scenario)?;
    if args.full_scale {
        setup.full_scale = true;
        setup
            .froude_scale()
            .map_err(super::optimize::setup_failure)?;
    }
    let bounds = setup.bounds().map_err(super::optimize::setup_failure)?;
    let p = problem(&setup, bounds, false)?;
    let judge = problem_for(
        &setup,
        &DesignOptions {
            bounds: Some(bounds),
            co_design: Some(false),
            evaluator: None,
            objectives: None,
        },
        args.evaluator.as_deref(),
    )?;
    let bow = setup.db.x_transom_m + setup.db.length_m;
    for (l, _, _) in &designs {
        if *l > bow {
            return Err(anyhow!(
                "`--design`: l_T = {l} m is beyond the bow ({bow:.4} m forward of the LCG)"
            )
            .into());
        }
    }
    let gains = setup.section.controller;
    let tuned = |d: Design| -> Result<Design, Failure> {
        Ok(tune(&p, &d, &bounds, args.budget)
            .map_err(Failure::runtime)?
            .after)
    };
    let mut cases: Vec<(String, Design)> = vec![("naked hull".into(), Design::naked())];
    cases.push((
        "baseline RCS (Fig. 10, tuned)".into(),
        tuned(reference_design(gains))?,
    ));
    if designs.is_empty() {
        if let Some(s) = setup.section.selected {
            cases.push(("selected design".into(), s));
        }
    }
    for (l, a, f) in designs {
        let d = Design {
            l_t_m: l,
            at_m2: a,
            af_m2: f,
            gains,
        };
        let d = if args.no_tune { d } else { tuned(d)? };
        cases.push((format!("design {l},{a},{f}"), d));
    }
    let mut rows = Vec::new();
    let mut naked_f: Vec<f64> = Vec::new();
    for (name, d) in cases {
        let (resp, e) = judge.evaluate_design(&d).map_err(Failure::runtime)?;
        if naked_f.is_empty() {
            naked_f = e.objectives.clone();
        }
        let red = e
            .objectives
            .iter()
            .zip(&naked_f)
            .map(|(f, n)| (n.abs() > 0.0).then(|| 100.0 * (1.0 - f / n)))
            .collect();
        let g = if d.at_m2 == 0.0 && d.af_m2 == 0.0 {
            // The angle constraints are void without surfaces.
            e.constraints[..e.constraints.len() - 2]
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
        } else {
            e.constraints
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
        };
        rows.push(Row {
            case: name,
            design: d,
            objectives: e.objectives,
            reduction_percent: red,
            appendage_drag_n: resp.appendage_drag_n,
            max_constraint: g,
            feasible: g <= 0.0,
        });
    }
    let objs: Vec<String> = judge
        .objectives()
        .iter()
        .map(|o| o.name().to_string())
        .collect();
    let t = Table {
        scenario: setup.name().to_string(),
        scale: setup.scale_name(),
        evaluator: judge.evaluator().choice().name(),
        objectives: objs.clone(),
        rows,
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&t).map_err(Failure::runtime)?
        );
        return Ok(());
    }
    println!(
        "{} ({}; {}; {} evaluator, gains tuned in the frequency domain)",
        t.scenario,
        if judge.evaluator().is_irregular() {
            "irregular sea: RMS, pitch in deg"
        } else {
            "regular waves: RAOs"
        },
        t.scale,
        t.evaluator
    );
    let mut head = format!(
        "{:<34} {:>7} {:>7} {:>7}",
        "case", "l_T m", "A_T m2", "A_F m2"
    );
    for o in &objs {
        head.push_str(&format!(" {:>12} {:>7}", o, "red. %"));
    }
    println!("{head} {:>8}  feasible", "drag N");
    for r in &t.rows {
        let mut line = format!(
            "{:<34} {:>7.3} {:>7.4} {:>7.4}",
            r.case, r.design.l_t_m, r.design.at_m2, r.design.af_m2
        );
        for (f, red) in r.objectives.iter().zip(&r.reduction_percent) {
            match red {
                Some(red) => line.push_str(&format!(" {:>12.5} {:>7.1}", f, red)),
                None => line.push_str(&format!(" {:>12.5} {:>7}", f, "—")),
            }
        }
        println!(
            "{line} {:>8.3}  {}",
            r.appendage_drag_n,
            if r.feasible { "yes" } else { "NO" }
        );
    }
    Ok(())
}
