//! File IO shared by the commands: JSON input with errors that name the file, and
//! atomic output (write to a temporary name, rename when complete) so that a failed command
//! never leaves a half-written file.

#![allow(dead_code)]

use anyhow::{bail, Context, Result};
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

/// Read and parse a JSON file into `T`; errors name the file, and serde's message names the
/// field (unknown fields, wrong types) with its line and column.
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let text = read_text(path)?;
    parse_json(&text, path)
}

/// Read a text input file: a regular file of at most
/// [`ridecontrol::scenario::load::MAX_INPUT_BYTES`]; errors name the file.
pub fn read_text(path: &Path) -> Result<String> {
    ridecontrol::scenario::load::read_text(path).map_err(anyhow::Error::new)
}

/// Parse JSON text that came from `path` (used in error messages).
pub fn parse_json<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    serde_json::from_str(text).with_context(|| format!("invalid `{}`", path.display()))
}

/// Refuse to overwrite `path` unless `force`.
pub fn check_overwrite(path: &Path, force: bool) -> Result<()> {
    if path.exists() && !force {
        bail!(
            "`{}` exists already; pass --force to overwrite it",
            path.display()
        );
    }
    Ok(())
}

/// The temporary name an output is written under before it is renamed into place.
pub fn temp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(format!(".part{}", std::process::id()));
    path.with_file_name(name)
}

/// Write `bytes` to `path` atomically: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(dir) = path.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create folder `{}`", dir.display()))?;
        }
    }
    let tmp = temp_path(path);
    let result = std::fs::write(&tmp, bytes)
        .with_context(|| format!("cannot write `{}`", tmp.display()))
        .and_then(|_| {
            std::fs::rename(&tmp, path)
                .with_context(|| format!("cannot rename to `{}`", path.display()))
        });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Serialise `value` as pretty JSON and write it atomically.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value).context("cannot serialise JSON")?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}
