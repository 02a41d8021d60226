//! SIGINT and SIGTERM for the long commands (`run`, `tune`, `optimize`): the first signal
//! asks the command to stop at its next safe point (the current step or generation
//! completes, the log is finished and renamed, the checkpoint written) and the command then
//! exits with 128 + the signal number (130 for SIGINT, 143 for SIGTERM); a second signal ends
//! the process at once with the same code (a log then stays under its temporary name
//! `<log>.part<pid>`, which the next run in that folder removes: [`remove_stale_parts`]).
//!
//! The handler only sets an atomic flag ([`signal_hook::flag`]); the simulation's
//! observers read it with one relaxed load per step, and a watcher thread tells the user on
//! stderr that the stop was seen.

use std::io::Read;
use std::os::unix::net::UnixStream;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::OnceLock;

use ridecontrol::log::{LogSink, McapLogger};
use ridecontrol::sim::{Observer, ObserverError, Sample, SampleDetail, SimError};
use signal_hook::consts::{SIGINT, SIGTERM};

/// Set by the first SIGINT or SIGTERM.
static STOP: AtomicBool = AtomicBool::new(false);
/// The signal that set [`STOP`] (0: none yet).
static WHICH: AtomicUsize = AtomicUsize::new(0);
static INSTALLED: OnceLock<()> = OnceLock::new();

/// What the user asked by a signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopSignal {
    /// SIGINT (Ctrl-C).
    Int,
    /// SIGTERM.
    Term,
}

impl StopSignal {
    /// The exit code of a command stopped by this signal: 128 + its number.
    pub fn exit_code(self) -> u8 {
        match self {
            StopSignal::Int => 130,
            StopSignal::Term => 143,
        }
    }

    /// `SIGINT` / `SIGTERM`.
    pub fn name(self) -> &'static str {
        match self {
            StopSignal::Int => "SIGINT",
            StopSignal::Term => "SIGTERM",
        }
    }
}

/// Install the handlers (once per process; later calls do nothing). `what` names what the
/// command completes before it stops ("the current step", "the current generation"), for the
/// message the first signal prints.
pub fn install(what: &'static str) {
    INSTALLED.get_or_init(|| {
        for (sig, code) in [(SIGINT, 130), (SIGTERM, 143)] {
            // The order matters: the exit checks the flag before this signal sets it, so only
            // a second signal exits.
            let ok = signal_hook::flag::register_conditional_shutdown(sig, code, &STOP).is_ok()
                && signal_hook::flag::register_usize(sig, &WHICH, sig as usize).is_ok()
                && signal_hook::flag::register(sig, &STOP).is_ok();
            if !ok {
                eprintln!("warning: cannot handle signal {sig}: it will end the command at once");
            }
        }
        if let Ok((mut rx, tx)) = UnixStream::pair() {
            let both = tx
                .try_clone()
                .ok()
                .map(|t2| {
                    signal_hook::low_level::pipe::register(SIGINT, tx).is_ok()
                        && signal_hook::low_level::pipe::register(SIGTERM, t2).is_ok()
                })
                .unwrap_or(false);
            if both {
                let _ = std::thread::Builder::new()
                    .name("signals".into())
                    .spawn(move || {
                        let mut b = [0u8; 1];
                        if rx.read(&mut b).is_ok() {
                            let name = requested().map_or("signal", StopSignal::name);
                            eprintln!(
                                "\n{name}: stopping after {what} (send it again to abort at once)"
                            );
                        }
                    });
            }
        }
    });
}

/// The stop flag (for observers that check it every step: one relaxed load).
pub fn flag() -> &'static AtomicBool {
    &STOP
}

/// The signal that asked to stop, if one did.
pub fn requested() -> Option<StopSignal> {
    if !STOP.load(Ordering::Relaxed) {
        return None;
    }
    Some(match WHICH.load(Ordering::SeqCst) as i32 {
        SIGTERM => StopSignal::Term,
        _ => StopSignal::Int,
    })
}

/// The observer name of the error that stops a run on a signal.
pub const STOP_OBSERVER: &str = "signal";

/// The observer error that ends a run after a signal (the run completed the step).
pub fn stop_error(sig: StopSignal) -> ObserverError {
    ObserverError {
        observer: STOP_OBSERVER.into(),
        message: format!("{} received", sig.name()),
    }
}

/// True when a run ended with [`stop_error`].
pub fn is_stop(e: &SimError) -> bool {
    matches!(e, SimError::Observer(o) if o.observer == STOP_OBSERVER)
}

/// The log stage of a run's observers: the log records the sample, then the stop flag is
/// read (one relaxed load); after a signal the log is marked interrupted and the run ends
/// with [`stop_error`] once this step is logged.
pub struct LogThenStop<'a, W: LogSink> {
    /// The log.
    pub log: &'a mut McapLogger<W>,
}

impl<W: LogSink> Observer for LogThenStop<'_, W> {
    #[inline]
    fn record(&mut self, sample: &Sample) -> Result<(), ObserverError> {
        self.log.record(sample)?;
        if STOP.load(Ordering::Relaxed) {
            let sig = requested().unwrap_or(StopSignal::Int);
            self.log
                .mark_interrupted(&format!("{} received", sig.name()));
            return Err(stop_error(sig));
        }
        Ok(())
    }
    fn detail(&self) -> SampleDetail {
        self.log.detail()
    }
    fn finish(&mut self, failure: Option<&str>) -> Result<(), ObserverError> {
        self.log.finish(failure)
    }
}

/// True when process `pid` is alive (Linux: `/proc/<pid>` exists; elsewhere always true, so
/// nothing is removed).
fn alive(pid: u32) -> bool {
    let proc_root = Path::new("/proc");
    if !proc_root.join("self").exists() {
        return true;
    }
    proc_root.join(pid.to_string()).exists()
}

/// Remove the temporary files a killed run left in `dir`: `<name>.part<pid>` and
/// `<name>.tmp<pid>` whose process `pid` is no longer running (a `kill -9`, a second Ctrl-C,
/// a power cut). Files of running processes, and every other file, stay. Returns the removed
/// paths. Only on systems with `/proc` (Linux); elsewhere nothing is removed.
pub fn remove_stale_parts(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = std::fs::read_dir(if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    }) else {
        return removed;
    };
    let me = std::process::id();
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else {
            continue;
        };
        let pid = ["part", "tmp"].iter().find_map(|tag| {
            let (stem, digits) = name.rsplit_once(&format!(".{tag}"))?;
            (!stem.is_empty() && !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()))
                .then(|| digits.parse::<u32>().ok())
                .flatten()
        });
        if let Some(pid) = pid {
            if pid != me && !alive(pid) && e.file_type().is_ok_and(|t| t.is_file()) {
                let p = e.path();
                if std::fs::remove_file(&p).is_ok() {
                    removed.push(p);
                }
            }
        }
    }
    removed
}

/// [`remove_stale_parts`] in `dir`, telling the user what went.
pub fn clean_stale(dir: &Path) {
    for p in remove_stale_parts(dir) {
        eprintln!(
            "note: removed `{}`, left by a run that was killed",
            p.display()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_parts_of_dead_processes_go_and_others_stay() {
        let dir = tempfile::tempdir().unwrap();
        // pid 4194303 is above Linux's default pid_max (4194304 is the largest limit), so it
        // is not running; our own pid is.
        let dead = dir.path().join("a.mcap.part4194303");
        let dead_tmp = dir.path().join("checkpoint.json.tmp4194303");
        let mine = dir
            .path()
            .join(format!("b.mcap.part{}", std::process::id()));
        let other = dir.path().join("c.mcap");
        let odd = dir.path().join("d.partx1");
        for p in [&dead, &dead_tmp, &mine, &other, &odd] {
            std::fs::write(p, b"x").unwrap();
        }
        let removed = remove_stale_parts(dir.path());
        if Path::new("/proc/self").exists() {
            assert_eq!(removed.len(), 2, "{removed:?}");
            assert!(!dead.exists() && !dead_tmp.exists());
        }
        assert!(mine.exists() && other.exists() && odd.exists());
    }
}
