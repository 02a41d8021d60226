//! `ridecontrol._ridecontrol`: the Python binding of the ridecontrol crate (PyO3).
//!
//! The crate stays the one implementation; this module only converts. Every entry point
//! runs its Rust work with the GIL released (`Python::detach`) and inside `catch_unwind`, so
//! a panic reaches Python as `ridecontrol.RunError` (an `Exception`) instead of a
//! `PanicException` (a `BaseException`, which `except Exception` and Dask's gather miss).
//! Bad input raises `ridecontrol.InputError` (a `ValueError`) with the message of the CLI
//! and the dotted field in its `field` attribute.
//!
//! The public API, with its documentation, is the Python package `ridecontrol`
//! (`python/ridecontrol/__init__.py`); the names here are its primitives.

mod scenario;
mod study;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// An error on the Rust side, before it becomes a Python exception.
#[derive(Debug)]
pub(crate) enum Error {
    /// Bad input: the message and, when known, the dotted field.
    Input(String, Option<String>),
    /// A failure of the computation on valid input (a diverged run, a failed fit).
    Run(String),
    /// A Python exception to pass on as it is.
    Py(PyErr),
}

impl From<PyErr> for Error {
    fn from(e: PyErr) -> Self {
        Error::Py(e)
    }
}

impl Error {
    pub(crate) fn input(message: impl Into<String>, field: Option<&str>) -> Self {
        Error::Input(message.into(), field.map(str::to_string))
    }

    /// The Python exception: `ridecontrol.errors.InputError(message, field)` or
    /// `ridecontrol.errors.RunError(message)`.
    pub(crate) fn into_py(self, py: Python<'_>) -> PyErr {
        let make = || -> PyResult<PyErr> {
            let errors = py.import("ridecontrol.errors")?;
            Ok(match self {
                Error::Input(m, f) => {
                    PyErr::from_value(errors.getattr("InputError")?.call1((m, f))?)
                }
                Error::Run(m) => PyErr::from_value(errors.getattr("RunError")?.call1((m,))?),
                Error::Py(e) => e,
            })
        };
        make().unwrap_or_else(|e| e)
    }
}

pub(crate) type Result<T> = std::result::Result<T, Error>;

/// The text of a caught panic.
pub(crate) fn panic_text(panic: Box<dyn std::any::Any + Send>) -> String {
    panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_string())
}

/// Run `f` with a caught panic turned into [`Error::Run`].
pub(crate) fn unwind<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    catch_unwind(AssertUnwindSafe(f))
        .unwrap_or_else(|p| Err(Error::Run(format!("internal error: {}", panic_text(p)))))
}

/// Run `f` with the GIL released and panics caught.
pub(crate) fn detached<T: Send>(py: Python<'_>, f: impl FnOnce() -> Result<T> + Send) -> Result<T> {
    py.detach(|| unwind(f))
}

/// Run `f` (holding the GIL) with panics caught, and raise its error as the Python exception.
pub(crate) fn guarded<'py, T>(py: Python<'py>, f: impl FnOnce() -> Result<T>) -> PyResult<T> {
    unwind(f).map_err(|e| e.into_py(py))
}

/// The commit the binding was built from (`+dirty` when its sources differed from it).
pub(crate) const BUILD_COMMIT: &str = env!("RIDECONTROL_BUILD_COMMIT");

/// Crate version, commit, compiler, target and profile of this build.
#[pyfunction]
fn build_info(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("crate_version", ridecontrol::log::CRATE_VERSION)?;
    d.set_item("binding_version", env!("CARGO_PKG_VERSION"))?;
    d.set_item("commit", BUILD_COMMIT)?;
    d.set_item("rustc", env!("RIDECONTROL_BUILD_RUSTC"))?;
    d.set_item("target", env!("RIDECONTROL_BUILD_TARGET"))?;
    d.set_item("profile", env!("RIDECONTROL_BUILD_PROFILE"))?;
    Ok(d)
}

/// Panic inside the binding (tests: a panic must arrive as `RunError`).
#[pyfunction]
fn _panic_for_test(py: Python<'_>, message: String) -> PyResult<()> {
    guarded(py, || {
        detached(py, move || -> Result<()> { panic!("{message}") })
    })
}

#[pymodule]
fn _ridecontrol(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(build_info, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    scenario::register(m)?;
    study::register(m)?;
    Ok(())
}
