//! The metrics accumulator buffers `BLOCK_STEPS` steps and runs its sums over each block in
//! one pass: on closed-loop runs (synthetic model-scale WPC database, constant-coefficient
//! plant, two T-foils and two trim tabs, PID) its statistics are bitwise those of the same
//! samples fed one step at a time (a flush after every step), for run lengths that are not
//! a multiple of the block and for a run that stops early (pitch beyond the model's range):
//! the driver's `finish` runs the partial block.

use ridecontrol::actuators::{ActuatorSet, ActuatorsConfig};
use ridecontrol::control::ControllerConfig;
use ridecontrol::design::synthetic::model_wpc_database;
use ridecontrol::metrics::{Metrics, MetricsAccumulator, MetricsConfig, BLOCK_STEPS};
use ridecontrol::scenario::run::{prepare_run, PlantChoice, RunSettings};
use ridecontrol::sim::{
    Method, Observer, ObserverError, Sample, SampleDetail, SimError, Simulation,
};
use ridecontrol::waves::{Sea, SeaConfig};

const ACT: &str = r#"{"demihulls": 2,
  "tfoil": {"lt_m": 1.0, "area_m2": 0.02, "aspect_ratio": 3.0, "rate_limit_deg_s": 141.0,
            "time_constant_s": 0.0213},
  "trimtab": {"x_m": -1.745, "area_m2": 0.02, "aspect_ratio": 4.0, "rate_limit_deg_s": 141.0,
              "time_constant_s": 0.0213}}"#;

const PID: &str = r#"{"type": "pid", "sample_rate_hz": 50, "loops": [
  {"name": "tfoil_pitch", "actuators": ["tfoil_port", "tfoil_stbd"], "signal": "pitch_rate", "kp": -0.5},
  {"name": "tfoil_heave", "actuators": ["tfoil_port", "tfoil_stbd"], "signal": "heave_velocity", "kp": 0.2, "ki": 0.05},
  {"name": "trimtab_pitch", "actuators": ["trimtab_port", "trimtab_stbd"], "signal": "pitch_rate", "kp": 0.5, "kd": 0.02}]}"#;

const SEA: &str = r#"{"type": "pierson_moskowitz", "hs_m": 0.1134, "components": 60,
                     "omega_max_rad_s": 10.0}"#;

fn settings(duration_s: f64) -> RunSettings {
    let sea: SeaConfig = serde_json::from_str(SEA).unwrap();
    let act: ActuatorsConfig = serde_json::from_str(ACT).unwrap();
    let controller: ControllerConfig = serde_json::from_str(PID).unwrap();
    RunSettings {
        sea: Sea::from_config(&sea, Some(3.9), 9.81).unwrap(),
        actuators: ActuatorSet::from_config(&act).unwrap(),
        controller,
        duration_s,
        dt_s: 0.01,
        seed: 5,
        plant: PlantChoice::ConstantCoefficient,
        method: Method::Exact,
        ramp_s: 2.0,
        bow_x_m: 2.155,
        stern_x_m: -1.745,
        log_every: 1,
    }
}

/// Keeps the samples a metrics observer is given (the same detail).
#[derive(Default)]
struct Recorder(Vec<Sample>);

impl Observer for Recorder {
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        self.0.push(s.clone());
        Ok(())
    }
    fn detail(&self) -> SampleDetail {
        SampleDetail::Metrics
    }
}

/// Run `run` once into `observer` (`max_pitch_rad` overrides the pitch bound).
fn simulate<O: Observer>(
    run: &RunSettings,
    max_pitch_rad: Option<f64>,
    observer: &mut O,
) -> Result<u64, SimError> {
    let db = model_wpc_database(0.5);
    let p = prepare_run(&db, run, None, false).unwrap();
    let mut hook = p.hook;
    let mut cfg = p.sim;
    if let Some(m) = max_pitch_rad {
        cfg.max_pitch_rad = m;
    }
    let mut sim = Simulation::new(p.plant, &p.waves, cfg).unwrap();
    sim.run_with(&mut hook, observer).map(|s| s.samples)
}

fn metrics_config(run: &RunSettings) -> MetricsConfig {
    let mut m = MetricsConfig::new(run.dt_s, run.actuators.infos());
    m.start_time_s = 1.0;
    m
}

/// Every number of a summary, exactly (`{:?}` of an f64 round-trips its bits).
fn bits(m: &Metrics) -> String {
    format!("{m:?}")
}

/// The block-buffered accumulator as the observer of a run, against the run's samples fed
/// one step at a time; returns the run's result and the number of samples.
fn compare(duration_s: f64, max_pitch_rad: Option<f64>) -> (Result<u64, String>, usize) {
    let run = settings(duration_s);
    let mut buffered = MetricsAccumulator::new(metrics_config(&run));
    let r1 = simulate(&run, max_pitch_rad, &mut buffered).map_err(|e| e.to_string());
    let mut rec = Recorder::default();
    let r2 = simulate(&run, max_pitch_rad, &mut rec).map_err(|e| e.to_string());
    assert_eq!(r1, r2, "the observer changed the run");
    let mut stepwise = MetricsAccumulator::new(metrics_config(&run));
    for s in &rec.0 {
        stepwise.record(s).unwrap();
        stepwise.flush();
    }
    assert_eq!(buffered.samples(), stepwise.samples());
    assert_eq!(bits(&buffered.summary()), bits(&stepwise.summary()));
    (r1, rec.0.len())
}

#[test]
fn block_buffered_metrics_are_bitwise_step_by_step_metrics() {
    // 1001 and 1254 samples: a partial last block either way
    for duration_s in [10.0, 12.53] {
        let (result, n) = compare(duration_s, None);
        assert!(result.is_ok(), "{result:?}");
        assert_ne!(n % BLOCK_STEPS, 0, "{n} samples");
        assert_eq!(result.unwrap(), n as u64);
    }
}

#[test]
fn a_run_stopped_early_keeps_its_partial_block() {
    // A pitch bound the sea exceeds: the run stops (a pitch check every 10 steps) part way.
    let (result, n) = compare(20.0, Some(0.8f64.to_radians()));
    let err = result.unwrap_err();
    assert!(err.contains("beyond the linear model's range"), "{err}");
    assert!(n > 200 && n < 2001, "{n} samples before the stop");
    assert_ne!(n % BLOCK_STEPS, 0, "{n} samples");
}
