//! `ridecontrol run SCENARIO.json [--duration-s T] [--seed N] [--no-log] [--out PATH] [--force]
//! [--log-every N] [--json]`: the product's main job. Builds hull → database → plant → waves →
//! actuators → controller, runs the closed loop, prints a summary (or, with `--json`, one flat
//! JSON object), and logs the run to MCAP (default `logs/<scenario>-<seed>-<UTC time>.mcap`).
//!
//! Exit codes: 2 for bad input (nothing written), 1 when the run diverges (the log is closed
//! with the failure recorded).

use super::hydro::load;
use super::live::{LiveHook, LiveObserver, LiveServer};
use super::signals;
use super::{CmdResult, Failure};
use anyhow::anyhow;
use ridecontrol::log::{default_log_path, McapLogger};
use ridecontrol::metrics::froude::{FroudeScale, FullScale};
use ridecontrol::metrics::{Metrics, MetricsAccumulator};
use ridecontrol::scenario::load::RunOverrides;
use ridecontrol::scenario::run::RunSettings;
use ridecontrol::scenario::session::{
    failure_message, metrics_map, summary_json, ScenarioRun, SessionError,
};
use ridecontrol::scenario::tunable::TunableSet;
use ridecontrol::scenario::Scenario;
use ridecontrol::sim::{Observer, ObserverError, Sample, SampleDetail, Stepper, Tee};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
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
    /// Report the metrics of the full-size vessel by Froude scaling (needs the hull file's
    /// `froude_scale`; the log stays at the scenario's scale).
    #[arg(long)]
    pub full_scale: bool,
    /// Live view and tuning (`--live`, see `ridecontrol run --help`).
    #[command(flatten)]
    pub live: super::live::LiveArgs,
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
/// Without a log it also ends the run after SIGINT/SIGTERM (one relaxed load per step; with
/// a log, [`signals::LogThenStop`] does, so the log is marked).
struct Progress {
    total: u64,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
    enabled: bool,
    count: u64,
    check_stop: bool,
}

impl Observer for Progress {
    fn detail(&self) -> SampleDetail {
        SampleDetail::Step
    }
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        if self.check_stop && signals::flag().load(std::sync::atomic::Ordering::Relaxed) {
            if let Some(sig) = signals::requested() {
                return Err(signals::stop_error(sig));
            }
        }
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
    let live_on = args.live.live;
    let prepared =
        ScenarioRun::new(loaded, &overrides, log_on || live_on).map_err(session_failure)?;
    let sea = prepared
        .settings
        .sea
        .realise(prepared.settings.seed, prepared.db.speed_mps);
    super::print_database_warnings_in_sea(&prepared.db, Some(&sea));
    if let Some(w) = prepared.coverage_warning() {
        eprintln!("warning: {w}");
    }
    let scale = if args.full_scale {
        Some(full_scale_of(&prepared.loaded.scenario, path)?)
    } else {
        None
    };
    let mcfg = match &scale {
        Some(f) => f.metrics_config(prepared.metrics_config()),
        None => prepared.metrics_config(),
    };
    let mut metrics = FullScale::new(MetricsAccumulator::new(mcfg), scale);
    let opts = prepared.log_options();
    let info = prepared.run_info(if log_on { git_commit() } else { None });
    let scene = prepared.scene();
    let tunables = if live_on {
        Some(
            TunableSet::new(
                prepared.loaded.file.actuators.as_ref(),
                &prepared.settings.controller,
            )
            .map_err(|e| anyhow!("invalid `{}`: {e}", path.display()))?,
        )
    } else {
        None
    };
    let mut server = match &tunables {
        Some(t) => Some(
            LiveServer::start(&args.live, &info, &scene, &opts, t.clone())
                .map_err(Failure::runtime)?,
        ),
        None => None,
    };
    let mut logger = if log_on {
        let out = args.out.clone().unwrap_or_else(|| {
            default_log_path(&prepared.loaded.scenario.name, prepared.settings.seed)
        });
        signals::clean_stale(out.parent().unwrap_or(Path::new("")));
        Some(
            McapLogger::create(&out, args.force, &info, &scene, opts.clone())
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
        check_stop: !log_on && !live_on,
    };
    let t0 = Instant::now();
    let mut live_report = None;
    let mut tuned = None;
    let start_values = tunables.clone();
    // The observers as concrete types (each `record` inlined into the loop): metrics,
    // the log if any, progress, in that order.
    let result = match (server.as_ref(), tunables) {
        (Some(srv), Some(start)) => {
            let changes = std::cell::RefCell::new(Vec::new());
            let mut lh = LiveHook::new(&mut hook, srv, start.clone(), &changes);
            let mut lo =
                LiveObserver::new(logger.as_mut(), &info, &scene, &opts, srv, &changes, start)
                    .map_err(Failure::runtime)?;
            let mut inner = Tee {
                first: &mut lo,
                second: &mut progress,
            };
            let mut tee = Tee {
                first: &mut metrics,
                second: &mut inner,
            };
            let r = sim.run_with(&mut lh, &mut tee);
            tuned = Some(lh.applied().clone());
            live_report = Some(lo.report());
            r
        }
        _ => match logger.as_mut() {
            Some(log) => {
                let mut stage = signals::LogThenStop { log };
                let mut inner = Tee {
                    first: &mut stage,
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
        },
    };
    let wall = t0.elapsed().as_secs_f64();
    if let Some(s) = server.as_mut() {
        s.stop();
    }
    if let Some(r) = &live_report {
        let line = live_report_line(r, args.live.realtime_factor);
        if args.json {
            // stdout carries the one JSON object.
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    }
    if let (Some(p), Some(t), Some(s0)) = (&args.live.save_tuned, &tuned, &start_values) {
        let dir = path.parent().unwrap_or(Path::new("."));
        super::live::save_tuned(p, &loaded.text, dir, s0, t).map_err(Failure::runtime)?;
        println!("  tuned scenario: {}", p.display());
    }
    let summary = metrics.inner.summary();
    let mut map = metrics_map(&summary);
    let steps = sim.n_steps();
    let mut log_path = None;
    if let Some(mut l) = logger {
        let closed = l
            .close(&map)
            .map_err(|e| Failure::runtime(anyhow!("closing the log failed: {e}")))?;
        log_path = Some(closed.sink.path().to_path_buf());
    }
    if let Err(e) = &result {
        if signals::is_stop(e) {
            let sig = signals::requested().unwrap_or(signals::StopSignal::Int);
            let t = sim.stepper().time_s();
            let log = match &log_path {
                Some(p) => format!("; log (marked interrupted): `{}`", p.display()),
                None => String::new(),
            };
            return Err(Failure::Interrupted(
                sig,
                format!(
                    "run of `{}` stopped at t = {t:.3} s of {} s{log}",
                    path.display(),
                    run.duration_s
                ),
            ));
        }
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
        match &scale {
            Some(f) => println!(
                "  (metrics at full scale: Froude scale {:.4}, lengths x {:.4}, times x {:.4})",
                f.lambda,
                f.lambda,
                f.time(1.0)
            ),
            None => println!("  (metrics at the scenario's own scale)"),
        }
        match &log_path {
            Some(p) => println!("  log: {}", p.display()),
            None => println!("  log: none (--no-log)"),
        }
    }
    Ok(())
}

fn live_report_line(r: &super::live::LiveReport, factor: f64) -> String {
    let p = &r.pacer;
    if p.frames > 0 {
        format!(
            "  live: {} change(s) applied, {} refused; pacing at {factor}x real time (at the \
             start): {} frames, late by {:.3} ms on average, {:.3} ms at most",
            r.changes,
            r.refusals,
            p.frames,
            1e3 * p.late_sum_s / p.frames as f64,
            1e3 * p.late_max_s
        )
    } else {
        format!(
            "  live: {} change(s) applied, {} refused; unpaced",
            r.changes, r.refusals
        )
    }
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

/// The Froude scale of the scenario's hull (`froude_scale` of its hull file) for
/// `--full-scale`; bad input without one.
pub(super) fn full_scale_of(scenario: &Scenario, path: &Path) -> Result<FroudeScale, Failure> {
    scenario
        .vessel
        .froude_scale
        .and_then(FroudeScale::new)
        .ok_or_else(|| {
            Failure::Input(anyhow!(
                "`--full-scale` with `{}`: its hull has no `froude_scale` (the full-size length over the hull's, e.g. 22.05 for scenarios/hulls/wpc_model.json)",
                path.display()
            ))
        })
}
