//! What several benchmarks share: reading a bundled scenario (`scenarios/`) and its hull file.

use ridecontrol::hull::HullFile;
use ridecontrol::scenario::{Scenario, ScenarioFile};

/// The bundled scenario `name` (a file in `scenarios/`), edited by `edit` before it is
/// validated, with its hull file read from the path the scenario names: (file, scenario).
/// Panics on any error (benchmark set-up).
pub fn bundled_scenario(
    name: &str,
    edit: impl FnOnce(&mut ScenarioFile),
) -> (ScenarioFile, Scenario) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut file: ScenarioFile =
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).expect("scenario"))
            .expect("scenario json");
    edit(&mut file);
    let hull: HullFile = serde_json::from_str(
        &std::fs::read_to_string(dir.join(file.hull_file().expect("hull file"))).expect("hull"),
    )
    .expect("hull json");
    let scenario = Scenario::new(&file, Some(&hull)).expect("scenario valid");
    (file, scenario)
}

/// The closed-loop hook of `run` with the controller `ctl`, built as
/// `ridecontrol::scenario::run::prepare_run` builds it (without wave samples), so a benchmark
/// can make a fresh one per iteration. Panics on any error (benchmark set-up).
#[allow(dead_code)] // not every bench that includes this module uses it
pub fn closed_loop(
    db: &ridecontrol::hydro::HydroDatabase,
    run: &ridecontrol::scenario::run::RunSettings,
    field: &ridecontrol::waves::WaveField,
    ctl: &ridecontrol::control::ControllerConfig,
) -> ridecontrol::sim::ClosedLoop {
    let mut h = ridecontrol::sim::ClosedLoop::new(
        run.actuators.clone(),
        ctl.build(&run.actuators.infos()).expect("controller"),
        db.rho_kg_m3,
        db.speed_mps,
        run.dt_s,
        run.ramp_s,
        Some(field),
        None,
    )
    .expect("hook");
    h.set_measure_accelerations(ridecontrol::scenario::run::controller_uses_accelerations(
        ctl,
    ));
    h
}

/// Wall time, or the thread's on-CPU time when `RIDECONTROL_BENCH_CPU_TIME` is set (and
/// `/proc/thread-self/sched` is readable). The on-CPU time advances in scheduler ticks
/// (4 ms on the project's VM), so it only separates runs that differ by more than that.
#[allow(dead_code)]
pub enum BenchClock {
    Wall(std::time::Instant),
    Cpu(u64),
}

/// The calling thread's on-CPU time \[ns\] from `/proc/thread-self/sched`
/// (`se.sum_exec_runtime`, in ms with six decimals).
#[allow(dead_code)]
fn thread_cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/sched").ok()?;
    let line = s.lines().find(|l| l.starts_with("se.sum_exec_runtime"))?;
    let ms: f64 = line.split(':').nth(1)?.trim().parse().ok()?;
    Some((ms * 1e6).round() as u64)
}

#[allow(dead_code)]
impl BenchClock {
    /// Start timing.
    pub fn now() -> Self {
        if std::env::var_os("RIDECONTROL_BENCH_CPU_TIME").is_some() {
            if let Some(ns) = thread_cpu_ns() {
                return Self::Cpu(ns);
            }
        }
        Self::Wall(std::time::Instant::now())
    }

    /// Time since `now`.
    pub fn elapsed(&self) -> std::time::Duration {
        match self {
            Self::Wall(t) => t.elapsed(),
            Self::Cpu(ns) => {
                std::time::Duration::from_nanos(thread_cpu_ns().unwrap_or(*ns).saturating_sub(*ns))
            }
        }
    }
}
