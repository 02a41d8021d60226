//! Reading a scenario: from a file or from JSON text, with its hull file resolved against a
//! base folder (or inlined), every section validated, and the hydrodynamic database built or
//! read. One path for every front end (the CLI, the Python binding), with no printing and no
//! exit codes: [`LoadError`] says what was wrong, naming the file, the field and the accepted
//! range, and [`LoadError::is_input`] tells bad input from a failure on valid input.
//!
//! A scenario that travels to another machine (a remote worker) cannot rely on its relative
//! paths: [`LoadedScenario::portable`] gives the same scenario with the hull inlined and the
//! remaining paths absolute, and [`LoadedScenario::from_text`] reads it back.
//!
//! ```no_run
//! use ridecontrol::scenario::load::{LoadedScenario, RunOverrides};
//! let loaded = LoadedScenario::from_path("scenarios/wpc_sea_state5_rcs.json".as_ref())?;
//! let run = loaded.run_settings(&RunOverrides { duration_s: Some(60.0), ..Default::default() })?;
//! let db = loaded.database()?;
//! assert_eq!(db.speed_mps, loaded.scenario.speed_mps);
//! # let _ = run;
//! # Ok::<(), ridecontrol::scenario::load::LoadError>(())
//! ```

use super::run::RunSettings;
use super::{Scenario, ScenarioError, ScenarioFile};
use crate::error::InvalidInput;
use crate::hull::HullFile;
use crate::hydro::{HydroDatabase, HydroError};
use std::path::{Path, PathBuf};

/// Why a scenario could not be loaded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// A file could not be read.
    #[error("cannot read `{path}`: {message}")]
    Read {
        /// The file.
        path: String,
        /// The operating system's reason.
        message: String,
    },
    /// The text is not a scenario (not JSON, not an object, an unknown field, a wrong type).
    #[error("invalid `{origin}`: {message}")]
    Parse {
        /// The scenario (file name or `<text>`).
        origin: String,
        /// The parser's message (names the field, line and column).
        message: String,
    },
    /// The hull file named by `vessel.hull_file` could not be read or parsed.
    #[error(
        "`vessel.hull_file` = \"{rel}\" in `{origin}`: expected a readable hull file (relative to the scenario file): {message}"
    )]
    HullFile {
        /// The scenario.
        origin: String,
        /// The path as written in the scenario.
        rel: String,
        /// Why it could not be read.
        message: String,
    },
    /// A value of the scenario is out of range.
    #[error("invalid `{origin}`: {error}")]
    Invalid {
        /// The scenario.
        origin: String,
        /// The field, its value and the accepted range.
        error: InvalidInput,
    },
    /// A value of the hull file is out of range.
    #[error("invalid hull file `{path}`: {error}")]
    InvalidHull {
        /// The hull file.
        path: String,
        /// The field, its value and the accepted range.
        error: InvalidInput,
    },
    /// The scenario lacks a section the caller needs.
    #[error("`{origin}`: missing the `{section}` section ({what})")]
    Missing {
        /// The scenario.
        origin: String,
        /// The section.
        section: String,
        /// What it must hold.
        what: String,
    },
    /// `design.database_file` could not be read.
    #[error("`design.database_file` = \"{rel}\" in `{origin}`: {message}")]
    DatabaseFile {
        /// The scenario.
        origin: String,
        /// The path as written in the scenario.
        rel: String,
        /// Why it could not be read.
        message: String,
    },
    /// The hydrodynamic provider failed on valid input.
    #[error("building the hydrodynamic database of `{origin}` failed: {error}")]
    Hydro {
        /// The scenario.
        origin: String,
        /// The provider's error.
        error: HydroError,
    },
}

impl LoadError {
    /// True for bad input (the CLI's exit code 2); false for a failure of the computation on
    /// valid input (the hydrodynamic provider).
    pub fn is_input(&self) -> bool {
        !matches!(self, LoadError::Hydro { .. })
    }

    /// The dotted field path of an out-of-range value, when the error is one.
    pub fn field(&self) -> Option<&str> {
        match self {
            LoadError::Invalid { error, .. } | LoadError::InvalidHull { error, .. } => {
                Some(&error.field)
            }
            LoadError::HullFile { .. } => Some("vessel.hull_file"),
            LoadError::DatabaseFile { .. } => Some("design.database_file"),
            LoadError::Missing { section, .. } => Some(section),
            _ => None,
        }
    }
}

/// Command-line style overrides of the `simulation` section.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunOverrides {
    /// Simulated duration \[s\] instead of `simulation.duration_s`.
    pub duration_s: Option<f64>,
    /// Seed instead of `simulation.seed`.
    pub seed: Option<u64>,
    /// Log decimation instead of `simulation.log_every`.
    pub log_every: Option<u64>,
}

/// A read and validated scenario, with what it was read from.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedScenario {
    /// Where it came from, for messages: the file's path, or `<text>`.
    pub origin: String,
    /// The folder its relative paths are relative to.
    pub base_dir: PathBuf,
    /// The text as read.
    pub text: String,
    /// The text as a JSON value (for writing derived scenarios).
    pub value: serde_json::Value,
    /// The parsed file.
    pub file: ScenarioFile,
    /// The hull file named by `vessel.hull_file` (`None` for an inline hull) and its path.
    pub hull_file: Option<(PathBuf, HullFile)>,
    /// The validated scenario.
    pub scenario: Scenario,
}

/// Largest input file read \[bytes\]: scenario, hull and database files are far smaller.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Read a text input file: a regular file (not a device, pipe or folder, which could be
/// endless, such as `/dev/zero`) of at most [`MAX_INPUT_BYTES`]; errors name the file.
pub fn read_text(path: &Path) -> Result<String, LoadError> {
    let err = |message: String| LoadError::Read {
        path: path.display().to_string(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| err(e.to_string()))?;
    if !meta.is_file() {
        return Err(err("not a regular file".into()));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(err(format!(
            "{} bytes, more than the {} MiB an input file may have",
            meta.len(),
            MAX_INPUT_BYTES >> 20
        )));
    }
    std::fs::read_to_string(path).map_err(|e| err(e.to_string()))
}

impl LoadedScenario {
    /// Read the scenario file at `path` (relative paths inside it are relative to its folder).
    pub fn from_path(path: &Path) -> Result<Self, LoadError> {
        let text = read_text(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        Self::from_text(&text, &path.display().to_string(), dir)
    }

    /// Read a scenario from JSON `text`; `origin` names it in messages, `base_dir` resolves
    /// its relative paths (`vessel.hull_file`, `design.database_file`).
    pub fn from_text(text: &str, origin: &str, base_dir: &Path) -> Result<Self, LoadError> {
        let parse = |message: String| LoadError::Parse {
            origin: origin.to_string(),
            message,
        };
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| parse(format!("not valid JSON: {e}")))?;
        if !value.is_object() {
            return Err(parse("expected a JSON object".into()));
        }
        let file: ScenarioFile =
            serde_json::from_value(value.clone()).map_err(|e| parse(e.to_string()))?;
        let hull_file = match file.hull_file() {
            Some(rel) => {
                let p = base_dir.join(rel);
                let hull_err = |message: String| LoadError::HullFile {
                    origin: origin.to_string(),
                    rel: rel.to_string(),
                    message,
                };
                let t = read_text(&p).map_err(|e| hull_err(e.to_string()))?;
                let h: HullFile = serde_json::from_str(&t)
                    .map_err(|e| hull_err(format!("invalid `{}`: {e}", p.display())))?;
                Some((p, h))
            }
            None => None,
        };
        let scenario =
            Scenario::new(&file, hull_file.as_ref().map(|(_, h)| h)).map_err(|e| match e {
                ScenarioError::Scenario(error) => LoadError::Invalid {
                    origin: origin.to_string(),
                    error,
                },
                ScenarioError::HullFile(error) => LoadError::InvalidHull {
                    path: hull_file
                        .as_ref()
                        .map(|(p, _)| p.display().to_string())
                        .unwrap_or_else(|| "?".into()),
                    error,
                },
            })?;
        Ok(Self {
            origin: origin.to_string(),
            base_dir: base_dir.to_path_buf(),
            text: text.to_string(),
            value,
            file,
            hull_file,
            scenario,
        })
    }

    fn invalid(&self, error: InvalidInput) -> LoadError {
        LoadError::Invalid {
            origin: self.origin.clone(),
            error,
        }
    }

    /// Validate the time-domain sections (`sea`, `actuators`, `controller`, `simulation`)
    /// with the `overrides`; `--duration-s` shortens the ramp to fit.
    pub fn run_settings(&self, overrides: &RunOverrides) -> Result<RunSettings, LoadError> {
        let mut run = RunSettings::new(&self.file, &self.scenario).map_err(|e| self.invalid(e))?;
        if let Some(d) = overrides.duration_s {
            run.duration_s = crate::scenario::run::check_duration("--duration-s", d, run.dt_s)
                .map_err(|e| self.invalid(e))?;
            run.ramp_s = run.ramp_s.min(d);
        }
        if let Some(s) = overrides.seed {
            run.seed = s;
        }
        if let Some(n) = overrides.log_every {
            if n == 0 {
                return Err(self.invalid(InvalidInput::new("--log-every", 0, "an integer >= 1")));
            }
            run.log_every = n;
        }
        Ok(run)
    }

    /// Validate every section present, as `ridecontrol run` would (one scenario format): the
    /// run sections when the file has `sea` and `simulation`, else the `actuators` alone.
    pub fn validate_sections(&self) -> Result<(), LoadError> {
        let f = &self.file;
        if f.sea.is_some() && f.simulation.is_some() {
            RunSettings::new(f, &self.scenario).map_err(|e| self.invalid(e))?;
        } else if let Some(a) = &f.actuators {
            crate::actuators::ActuatorSet::from_config(a)
                .map_err(|e| self.invalid(e.within("actuators")))?;
        }
        Ok(())
    }

    /// True when the file has the sections `ridecontrol run` needs (`sea`, `actuators`,
    /// `controller`, `simulation`).
    pub fn is_runnable(&self) -> bool {
        runnable(&self.value)
    }

    /// The hydrodynamic database: `design.database_file` (relative to the scenario) when
    /// given, else built from the hull by the scenario's provider.
    pub fn database(&self) -> Result<HydroDatabase, LoadError> {
        match self
            .file
            .design
            .as_ref()
            .and_then(|d| d.database_file.as_ref())
        {
            Some(rel) => {
                let err = |message: String| LoadError::DatabaseFile {
                    origin: self.origin.clone(),
                    rel: rel.clone(),
                    message,
                };
                let p = self.base_dir.join(rel);
                let t = read_text(&p).map_err(|e| err(e.to_string()))?;
                serde_json::from_str(&t).map_err(|e| err(format!("invalid `{}`: {e}", p.display())))
            }
            None => self.build_database(),
        }
    }

    /// This scenario with the provider `spec` instead of the file's `hydro.method` (the
    /// command line's `--method`), checked as [`Scenario::set_method`] does.
    pub fn with_method(&self, spec: super::MethodSpec) -> Result<LoadedScenario, LoadError> {
        let mut out = self.clone();
        out.scenario
            .set_method(&self.file, spec, super::MethodSource::CommandLine)
            .map_err(|e| self.invalid(e))?;
        Ok(out)
    }

    /// The database built from the hull (ignores `design.database_file`).
    pub fn build_database(&self) -> Result<HydroDatabase, LoadError> {
        crate::hydro::database(&self.scenario.hydro_input()).map_err(|error| LoadError::Hydro {
            origin: self.origin.clone(),
            error,
        })
    }

    /// The scenario as one self-contained JSON value: the hull file inlined as `vessel.hull`
    /// and `design.database_file` made absolute, so it reads the same on any machine that
    /// sees that database file (or, without one, on any machine at all).
    pub fn portable(&self) -> serde_json::Value {
        let mut v = self.value.clone();
        if let (Some((_, hull)), Some(vessel)) = (
            &self.hull_file,
            v.get_mut("vessel").and_then(|x| x.as_object_mut()),
        ) {
            vessel.remove("hull_file");
            vessel.insert(
                "hull".into(),
                serde_json::to_value(hull).expect("a hull file serialises"),
            );
        }
        absolutise(&mut v, &self.base_dir);
        v
    }
}

/// True when the scenario JSON `v` has the sections `ridecontrol run` needs.
pub fn runnable(v: &serde_json::Value) -> bool {
    ["sea", "actuators", "controller", "simulation"]
        .iter()
        .all(|k| v.get(k).is_some())
}

/// Make the relative paths of scenario JSON `v` (`vessel.hull_file`,
/// `design.database_file`) absolute against `base_dir`.
pub fn absolutise(v: &mut serde_json::Value, base_dir: &Path) {
    for ptr in ["/vessel/hull_file", "/design/database_file"] {
        if let Some(x) = v.pointer_mut(ptr) {
            if let Some(rel) = x.as_str() {
                if Path::new(rel).is_relative() {
                    let abs = std::fs::canonicalize(base_dir)
                        .unwrap_or_else(|_| base_dir.to_path_buf())
                        .join(rel);
                    *x = serde_json::Value::String(abs.to_string_lossy().into_owned());
                }
            }
        }
    }
}
