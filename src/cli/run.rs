//! `ridecontrol run SCENARIO.json [--duration-s T] [--seed N] [--no-log] [--out PATH] [--force]
//! [--log-every N] [--json]`: the product's main job. Builds hull → database → plant → waves →
//! actuators → controller, runs the closed loop, prints a summary (or, with `--json`, one flat
//! JSON object), and logs the run to MCAP (default `logs/<scenario>-<seed>-<UTC time>.mcap`).
//!
//! Exit codes: 2 for bad input (nothing written), 1 when the run diverges (the log is closed
//! with the failure recorded).

use super::hydro::load;
use super::{CmdResult, Failure};
use anyhow::anyhow;
use ridecontrol::log::default_log_path;
use ridecontrol::metrics::Metrics;
use ridecontrol::scenario::load::RunOverrides;
use ridecontrol::scenario::run::RunSettings;
use ridecontrol::scenario::session::{
    failure_message, metrics_map, summary_json, ScenarioRun, SessionError,
};
use ridecontrol::scenario::Scenario;
use ridecontrol::sim::{Observer, ObserverError, Sample, SampleDetail, Tee};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario file (JSON) with `sea` and `simulation` sections.
    pub scenario: PathBuf,
    /// Override `simulation.duration_s` [s].
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Override `simulation.seed`.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Do not write a log.
    #[arg(long)]
    pub no_log: bool,
    /// Log path [default: logs/<scenario>-<seed>-<UTC time>.mcap].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite the log if it exists.
    #[arg(long)]
    pub force: bool,
    /// Log every N-th step (overrides `simulation.log_every`).
    #[arg(long)]
    pub log_every: Option<u64>,
    /// Print the summary as one flat JSON object.
    #[arg(long)]
    pub json: bool,
}

/// A set-up error as the command's failure: bad input (exit 2) or a failed computation (1).
fn session_failure(e: SessionError) -> Failure {
    if e.is_input() {
        Failure::Input(e.into())
    } else {
        Failure::Runtime(e.into())
    }
}

/// Git commit of the working directory, when it is a repository (for the log's metadata).
pub(super) fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

/// Shows an indicatif bar on stderr once the run has taken more than ~1 s (terminal only).
struct Progress {
    total: u64,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
    enabled: bool,
    count: u64,
}

impl Observer for Progress {
    fn detail(&self) -> SampleDetail {
        SampleDetail::Step
    }
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        self.count += 1;
        if !self.enabled || !self.count.is_multiple_of(2048) {
            return Ok(());
        }
        match &self.bar {
            Some(b) => b.set_position(s.step),
            None => {
                if self.start.elapsed().as_secs_f64() > 1.0 {
                    let b = indicatif::ProgressBar::new(self.total);
                    b.set_style(
                        indicatif::ProgressStyle::with_template(
                            "{bar:40} {pos}/{len} steps, {elapsed} (eta {eta})",
                        )
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                    );
                    b.set_position(s.step);
                    self.bar = Some(b);
                }
            }
        }
        Ok(())
    }
    fn finish(&mut self, _failure: Option<&str>) -> Result<(), ObserverError> {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        Ok(())
    }
}

/// Run `run`.
pub fn run(args: RunArgs) -> CmdResult {
    let path = &args.scenario;
    let loaded = load(path)?;
    let overrides = RunOverrides {
        duration_s: args.duration_s,
        seed: args.seed,
        log_every: args.log_every,
    };
    let log_on = !args.no_log;
    let prepared = ScenarioRun::new(loaded, &overrides, log_on).map_err(session_failure)?;
    if let Some(w) = prepared.coverage_warning() {
        eprintln!("warning: {w}");
    }
    let mut metrics = prepared.metrics();
    let mut logger = if log_on {
        let out = args.out.clone().unwrap_or_else(|| {
            default_log_path(&prepared.loaded.scenario.name, prepared.settings.seed)
        });
        Some(
            prepared
                .create_logger(&out, args.force, git_commit())
                .map_err(|e| anyhow!("cannot start the log: {e}"))?,
        )
    } else {
        None
    };
    let ScenarioRun {
        loaded,
        settings: run,
        mut sim,
        mut hook,
        ..
    } = prepared;
    let scenario = &loaded.scenario;
    let mut progress = Progress {
        total: sim.n_steps(),
        start: Instant::now(),
        bar: None,
        enabled: std::io::stderr().is_terminal(),
        count: 0,
    };
    let t0 = Instant::now();
    // The observers as concrete types (each `record` inlined into the loop): metrics,
    // the log if any, progress, in that order.
    let result = match logger.as_mut() {
        Some(log) => {
            let mut inner = Tee {
                first: log,
                second: &mut progress,
            };
            let mut tee = Tee {
                first: &mut metrics,
                second: &mut inner,
            };
            sim.run_with(&mut hook, &mut tee)
        }
        None => {
            let mut tee = Tee {
                first: &mut metrics,
                second: &mut progress,
            };
            sim.run_with(&mut hook, &mut tee)
        }
    };
    let wall = t0.elapsed().as_secs_f64();
    let summary = metrics.summary();
    let mut map = metrics_map(&summary);
    let steps = sim.n_steps();
    let mut log_path = None;
    if let Some(mut l) = logger {
        let closed = l
            .close(&map)
            .map_err(|e| Failure::runtime(anyhow!("closing the log failed: {e}")))?;
        log_path = Some(closed.sink.path().to_path_buf());
    }
    if let Err(e) = result {
        let mut msg = failure_message(&loaded.origin, &sim, &e);
        if let Some(p) = &log_path {
            msg.push_str(&format!(
                "; log with the failure recorded: `{}`",
                p.display()
            ));
        }
        return Err(Failure::runtime(anyhow!(msg)));
    }
    map.insert("steps".into(), steps as f64);
    if args.json {
        let obj = summary_json(
            &scenario.name,
            run.seed,
            &map,
            steps,
            log_path.as_deref(),
            sim.plant().n_states(),
        );
        println!("{obj}");
    } else {
        print_table(
            scenario,
            &run,
            &summary,
            steps,
            sim.plant().n_states(),
            wall,
        );
        match &log_path {
            Some(p) => println!("  log: {}", p.display()),
            None => println!("  log: none (--no-log)"),
        }
    }
    Ok(())
}

fn print_table(
    scenario: &Scenario,
    run: &RunSettings,
    m: &Metrics,
    steps: u64,
    n_states: usize,
    wall_s: f64,
) {
    println!(
        "{}: Fn {:.3} (U = {:.3} m/s), seed {}, {} s at dt {} s ({} steps, {} states, {:.2} s wall)",
        scenario.name,
        scenario.froude(),
        scenario.speed_mps,
        run.seed,
        run.duration_s,
        run.dt_s,
        steps,
        n_states,
        wall_s
    );
    println!("  {:<28} {:>12}", "metric", "value");
    let rows: [(&str, f64); 11] = [
        ("heave RMS [m]", m.heave_rms_m),
        ("pitch RMS [deg]", m.pitch_rms_deg),
        ("accel bow RMS [m/s2]", m.accel_bow_rms_mps2),
        ("accel CG RMS [m/s2]", m.accel_cg_rms_mps2),
        ("accel stern RMS [m/s2]", m.accel_stern_rms_mps2),
        ("MSI (O'Hanlon) [%]", m.msi_percent),
        ("MSI ISO 2631 [%]", m.msi_iso_percent),
        ("T-foil time at limit [-]", m.tfoil_limit_fraction),
        ("T-foil peak command [deg]", m.tfoil_peak_command_deg),
        ("trim tab time at limit [-]", m.trimtab_limit_fraction),
        ("trim tab peak command [deg]", m.trimtab_peak_command_deg),
    ];
    for (k, v) in rows {
        println!("  {k:<28} {v:>12.5}");
    }
    for a in &m.actuators {
        println!(
            "  {:<28} {:>12.5}",
            format!("{} angle RMS [deg]", a.name),
            a.angle_rms_deg
        );
    }
}
