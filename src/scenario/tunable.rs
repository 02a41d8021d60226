//! The scenario fields a run may change while it runs (live tuning): every PID loop's `kp`,
//! `ki` and `kd`, and the `bias_deg` of the T-foils and of the trim tabs. A new value is
//! validated exactly as the same field in a scenario file would be (the file's sections with
//! the value put in, through [`ActuatorSet::from_config`] and
//! [`ControllerConfig::pid_specs`]), and [`TunableSet::apply`] hands the result to a running
//! [`ClosedLoop`] ([`ClosedLoop::retune_loop`], [`ClosedLoop::set_actuator_bias`]), which acts
//! from the controller's next sample (the bias from the next step).
//!
//! Parameter names (the dotted scenario path, one loop by its name):
//!
//! - `controller.loops.<loop>.kp`, `.ki`, `.kd`: the gains in the file's SI units (rad of
//!   actuator angle per SI unit of the signal; `ki` per s, `kd` times s). `<loop>` is the
//!   loop's name (its `name`, else its first actuator's name) when the loop names are unique
//!   and free of dots, else its index in `controller.loops` (`controller.loops.0.kp`).
//! - `actuators.tfoil.bias_deg`, `actuators.trimtab.bias_deg` \[deg\]: one value for the
//!   surfaces of every demihull, as in the file; accepted in `[min_angle_deg,
//!   max_angle_deg]`. A loop whose output limits default to the actuators' range about the
//!   bias gets the limits about the new bias.
//!
//! ```
//! use ridecontrol::control::ControllerConfig;
//! use ridecontrol::scenario::tunable::TunableSet;
//! let c: ControllerConfig = serde_json::from_str(
//!     r#"{"type": "pid", "loops": [{"name": "heave", "actuators": ["tfoil"], "signal": "heave", "kp": 0.5}]}"#,
//! ).unwrap();
//! let a = serde_json::from_str(
//!     r#"{"demihulls": 1, "tfoil": {"lt_m": 1.0, "area_per_foil_m2": 0.02, "aspect_ratio": 3.0}}"#,
//! ).unwrap();
//! let set = TunableSet::new(Some(&a), &c).unwrap();
//! assert_eq!(set.value("controller.loops.heave.kp"), Some(0.5));
//! let set = set.with("controller.loops.heave.kd", 0.02).unwrap();
//! assert_eq!(set.value("controller.loops.heave.kd"), Some(0.02));
//! // Outside the foil's angle range (default ±15°): refused with the scenario's reason.
//! let e = set.with("actuators.tfoil.bias_deg", 20.0).unwrap_err();
//! assert_eq!(e.field, "actuators.tfoil.bias_deg");
//! ```

use crate::actuators::{ActuatorKind, ActuatorSet, ActuatorsConfig};
use crate::control::ControllerConfig;
use crate::error::InvalidInput;
use crate::sim::ClosedLoop;

/// A PID gain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gain {
    /// Proportional gain `kp`.
    Kp,
    /// Integral gain `ki`.
    Ki,
    /// Derivative gain `kd`.
    Kd,
}

impl Gain {
    /// The file key (`kp`).
    pub fn key(self) -> &'static str {
        match self {
            Gain::Kp => "kp",
            Gain::Ki => "ki",
            Gain::Kd => "kd",
        }
    }
}

/// Which scenario field a tunable parameter is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// `controller.loops[loop_index].<gain>`.
    Gain {
        /// Index in `controller.loops`.
        loop_index: usize,
        /// Which gain.
        gain: Gain,
    },
    /// `actuators.<tfoil|trimtab>.bias_deg`.
    Bias {
        /// The surfaces (every demihull's).
        kind: ActuatorKind,
    },
}

/// One tunable parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Tunable {
    /// Its name (see the module docs).
    pub name: String,
    /// The scenario field.
    pub field: Field,
    /// Unit of the value (`deg`, or the gain's SI unit in words).
    pub unit: &'static str,
}

/// The tunable fields of a run with their current values: the `actuators` and `controller`
/// sections as they stand after the changes accepted so far.
#[derive(Debug, Clone, PartialEq)]
pub struct TunableSet {
    actuators: Option<ActuatorsConfig>,
    controller: ControllerConfig,
    params: Vec<Tunable>,
}

/// The loop keys of the parameter names: the loop names when unique and free of dots, else
/// the indices.
fn loop_keys(names: &[String]) -> Vec<String> {
    let unique = names.iter().enumerate().all(|(i, n)| {
        !n.is_empty() && !n.contains('.') && !names[..i].contains(n) && n.parse::<usize>().is_err()
    });
    if unique {
        names.to_vec()
    } else {
        (0..names.len()).map(|i| i.to_string()).collect()
    }
}

impl TunableSet {
    /// The tunable fields of a run with these (valid) sections.
    pub fn new(
        actuators: Option<&ActuatorsConfig>,
        controller: &ControllerConfig,
    ) -> Result<Self, InvalidInput> {
        let set = match actuators {
            Some(a) => ActuatorSet::from_config(a).map_err(|e| e.within("actuators"))?,
            None => ActuatorSet::empty(),
        };
        let specs = controller
            .pid_specs(&set.infos())
            .map_err(|e| e.within("controller"))?;
        let names: Vec<String> = specs.iter().map(|s| s.name.clone()).collect();
        let mut params = Vec::new();
        for (i, key) in loop_keys(&names).iter().enumerate() {
            for gain in [Gain::Kp, Gain::Ki, Gain::Kd] {
                params.push(Tunable {
                    name: format!("controller.loops.{key}.{}", gain.key()),
                    field: Field::Gain {
                        loop_index: i,
                        gain,
                    },
                    unit: match gain {
                        Gain::Kp => "rad per SI unit of the signal",
                        Gain::Ki => "rad per SI unit of the signal and second",
                        Gain::Kd => "rad s per SI unit of the signal",
                    },
                });
            }
        }
        if let Some(a) = actuators {
            for (kind, key, present) in [
                (ActuatorKind::Tfoil, "tfoil", a.tfoil.is_some()),
                (ActuatorKind::Trimtab, "trimtab", a.trimtab.is_some()),
            ] {
                if present {
                    params.push(Tunable {
                        name: format!("actuators.{key}.bias_deg"),
                        field: Field::Bias { kind },
                        unit: "deg",
                    });
                }
            }
        }
        Ok(Self {
            actuators: actuators.cloned(),
            controller: controller.clone(),
            params,
        })
    }

    /// The parameters, loops first (in file order, kp, ki, kd each), then the biases.
    pub fn params(&self) -> &[Tunable] {
        &self.params
    }

    /// The parameter called `name`.
    pub fn param(&self, name: &str) -> Option<&Tunable> {
        self.params.iter().find(|p| p.name == name)
    }

    /// The `actuators` section as it stands.
    pub fn actuators(&self) -> Option<&ActuatorsConfig> {
        self.actuators.as_ref()
    }

    /// The `controller` section as it stands.
    pub fn controller(&self) -> &ControllerConfig {
        &self.controller
    }

    /// The current value of a field.
    pub fn field_value(&self, field: Field) -> f64 {
        match field {
            Field::Gain { loop_index, gain } => match &self.controller {
                ControllerConfig::Pid { loops, .. } => {
                    let l = &loops[loop_index];
                    match gain {
                        Gain::Kp => l.kp,
                        Gain::Ki => l.ki,
                        Gain::Kd => l.kd,
                    }
                }
                ControllerConfig::Passive {} => 0.0,
            },
            Field::Bias { kind } => {
                let a = self.actuators.as_ref();
                match kind {
                    ActuatorKind::Tfoil => a.and_then(|a| a.tfoil.as_ref()).map(|f| f.bias_deg),
                    ActuatorKind::Trimtab => a.and_then(|a| a.trimtab.as_ref()).map(|t| t.bias_deg),
                }
                .unwrap_or(0.0)
            }
        }
    }

    /// The current value of the parameter called `name`.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.param(name).map(|p| self.field_value(p.field))
    }

    /// Every parameter with its current value, in [`TunableSet::params`] order.
    pub fn values(&self) -> Vec<(String, f64)> {
        self.params
            .iter()
            .map(|p| (p.name.clone(), self.field_value(p.field)))
            .collect()
    }

    /// The set with parameter `name` at `value`, validated as the scenario field: the
    /// `actuators` and `controller` sections with the value put in must pass the checks a
    /// scenario file passes (error paths `controller.loops[0].kp`,
    /// `actuators.tfoil.bias_deg`). An unknown name is refused with the known ones.
    pub fn with(&self, name: &str, value: f64) -> Result<Self, InvalidInput> {
        let Some(p) = self.param(name) else {
            let known: Vec<&str> = self.params.iter().map(|p| p.name.as_str()).collect();
            return Err(InvalidInput::new(
                "parameter",
                format!("\"{name}\""),
                format!("one of: {}", known.join(", ")),
            ));
        };
        let mut next = self.clone();
        match p.field {
            Field::Gain { loop_index, gain } => {
                if let ControllerConfig::Pid { loops, .. } = &mut next.controller {
                    let l = &mut loops[loop_index];
                    match gain {
                        Gain::Kp => l.kp = value,
                        Gain::Ki => l.ki = value,
                        Gain::Kd => l.kd = value,
                    }
                }
            }
            Field::Bias { kind } => {
                if let Some(a) = &mut next.actuators {
                    match kind {
                        ActuatorKind::Tfoil => {
                            if let Some(f) = &mut a.tfoil {
                                f.bias_deg = value;
                            }
                        }
                        ActuatorKind::Trimtab => {
                            if let Some(t) = &mut a.trimtab {
                                t.bias_deg = value;
                            }
                        }
                    }
                }
            }
        }
        let set = match &next.actuators {
            Some(a) => ActuatorSet::from_config(a).map_err(|e| e.within("actuators"))?,
            None => ActuatorSet::empty(),
        };
        next.controller
            .pid_specs(&set.infos())
            .map_err(|e| e.within("controller"))?;
        Ok(next)
    }

    /// Bring a running closed loop (built from the sections this set started from) to this
    /// set's values: each actuator's bias and each loop's constants that differ. Returns how
    /// many actuators and loops changed.
    pub fn apply(&self, hook: &mut ClosedLoop) -> Result<(usize, usize), InvalidInput> {
        let set = match &self.actuators {
            Some(a) => ActuatorSet::from_config(a).map_err(|e| e.within("actuators"))?,
            None => ActuatorSet::empty(),
        };
        if set.len() != hook.actuators().len() {
            return Err(InvalidInput::new(
                "actuators",
                set.len(),
                format!("the running loop's {} actuators", hook.actuators().len()),
            ));
        }
        let mut moved = 0;
        for (i, a) in set.actuators().iter().enumerate() {
            let bias = a.servo().limits().bias_rad;
            let now = hook.actuators().actuators()[i].servo().limits().bias_rad;
            if bias.to_bits() != now.to_bits() {
                hook.set_actuator_bias(i, bias)
                    .map_err(|e| e.within("actuators"))?;
                moved += 1;
            }
        }
        let specs = self
            .controller
            .pid_specs(&set.infos())
            .map_err(|e| e.within("controller"))?;
        let mut retuned = 0;
        for (i, s) in specs.iter().enumerate() {
            let differs = hook.controller().loop_specs().get(i) != Some(s);
            if differs {
                hook.retune_loop(i, s).map_err(|e| e.within("controller"))?;
                retuned += 1;
            }
        }
        Ok((moved, retuned))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sections() -> (ActuatorsConfig, ControllerConfig) {
        let a = serde_json::from_str(
            r#"{"demihulls": 2,
                "tfoil": {"lt_m": 1.0, "area_per_foil_m2": 0.02, "aspect_ratio": 3.0},
                "trimtab": {"x_m": -1.7, "area_per_foil_m2": 0.02, "aspect_ratio": 4.0}}"#,
        )
        .unwrap();
        let c = serde_json::from_str(
            r#"{"type": "pid", "loops": [
                {"name": "pitch", "actuators": ["tfoil_port", "tfoil_stbd"], "signal": "pitch_rate", "kp": -0.3},
                {"name": "tab", "actuators": ["trimtab_port", "trimtab_stbd"], "signal": "pitch_rate", "kp": 0.3}]}"#,
        )
        .unwrap();
        (a, c)
    }

    #[test]
    fn names_follow_the_loops_and_groups() {
        let (a, c) = sections();
        let s = TunableSet::new(Some(&a), &c).unwrap();
        let names: Vec<&str> = s.params().iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "controller.loops.pitch.kp",
                "controller.loops.pitch.ki",
                "controller.loops.pitch.kd",
                "controller.loops.tab.kp",
                "controller.loops.tab.ki",
                "controller.loops.tab.kd",
                "actuators.tfoil.bias_deg",
                "actuators.trimtab.bias_deg",
            ]
        );
        assert_eq!(s.value("controller.loops.tab.kp"), Some(0.3));
        assert_eq!(s.value("actuators.trimtab.bias_deg"), Some(7.5));
    }

    #[test]
    fn duplicate_loop_names_fall_back_to_indices() {
        assert_eq!(loop_keys(&["a".into(), "a".into()]), ["0", "1"]);
        assert_eq!(loop_keys(&["a.b".into()]), ["0"]);
        assert_eq!(loop_keys(&["7".into(), "x".into()]), ["0", "1"]);
        assert_eq!(loop_keys(&["a".into(), "b".into()]), ["a", "b"]);
    }

    #[test]
    fn values_are_validated_as_scenario_fields() {
        let (a, c) = sections();
        let s = TunableSet::new(Some(&a), &c).unwrap();
        let e = s.with("controller.loops.pitch.kp", f64::NAN).unwrap_err();
        assert_eq!(e.field, "controller.loops[0].kp");
        // Trim tabs deflect 0..15 deg by default.
        let e = s.with("actuators.trimtab.bias_deg", -1.0).unwrap_err();
        assert_eq!(e.field, "actuators.trimtab.bias_deg");
        assert!(e.expected.contains("[0, 15]"), "{e}");
        let e = s.with("controller.loops.nope.kp", 1.0).unwrap_err();
        assert_eq!(e.field, "parameter");
        let ok = s.with("actuators.trimtab.bias_deg", 10.0).unwrap();
        assert_eq!(ok.value("actuators.trimtab.bias_deg"), Some(10.0));
        // The original is unchanged.
        assert_eq!(s.value("actuators.trimtab.bias_deg"), Some(7.5));
    }
}
