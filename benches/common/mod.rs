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
