//! Mutation fuzzing of the bundled scenarios through the binary.
//!
//! Every scenario of `scenarios/` (and the hull file it names) is mutated by seeded random
//! edits (numbers scaled, negated, made huge or tiny, replaced by `"NaN"`-like strings or
//! `null`; fields deleted, duplicated, renamed; types swapped; strings and arrays changed)
//! and run through the command that fits it: `run --duration-s 2 --no-log` for scenarios
//! with `sea` and `simulation`, `rao` or `hydro` for the hydrodynamics-only ones. Every case
//! must end within [`TIMEOUT`] with exit code 0 (valid), 1 (a run that failed on valid
//! input) or 2 (bad input), never a panic (exit 101), a signal or a hang (the child is killed
//! and the case fails). Failing cases are kept under `CARGO_TARGET_TMPDIR/fuzz-failures/`
//! with the mutations that made them, to rerun by hand.
//!
//! The base scenarios get cheap strip settings first (15 stations, 10 panels per side, 12 wave
//! and 16 radiation frequencies, 20 wave components) so that a valid case costs ~0.1-0.2 s.
//! The default test runs [`DEFAULT_CASES`] mutations plus fixed cases (the 3·10⁹ m Wigley
//! demihull that once hung `run` in an unbounded eigenvalue iteration, a hull file that is
//! `/dev/zero`); `FUZZ_VERBOSE=1` prints every case's outcome; `fuzz_scenarios_deep` (ignored: `cargo test --release --test cli_fuzz --
//! --ignored`) runs [`DEEP_CASES`] more.

use ridecontrol::rng::Rng;
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Wall-clock limit of one case: a valid case takes well under a second with the cheap
/// settings, but an edit that restores the default strip settings (e.g. `"hydro": {}`) costs
/// up to ~15 s on an idle machine (database and fluid-memory fit), and CI shares its cores.
const TIMEOUT: Duration = Duration::from_secs(90);
/// Mutated cases of the default test.
const DEFAULT_CASES: usize = 320;
/// Mutated cases of the ignored deep test.
const DEEP_CASES: usize = 4000;
/// Seed of the mutation streams (one stream per case).
const SEED: u64 = 20_261_224;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Cmd {
    Run,
    Rao,
    Hydro,
}

/// A bundled scenario with cheap settings, and its hull file.
#[derive(Clone)]
struct Base {
    name: String,
    scenario: Value,
    /// `vessel.hull_file` as written, and the hull file's content.
    hull: Option<(String, Value)>,
    runs: bool,
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn bases() -> Vec<Base> {
    let dir = root().join("scenarios");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    names.sort();
    assert!(names.len() >= 10, "bundled scenarios: {names:?}");
    names
        .iter()
        .map(|p| {
            let mut v: Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
            let o = v.as_object_mut().unwrap();
            let h = o
                .entry("hydro")
                .or_insert_with(|| Value::Object(Map::new()))
                .as_object_mut()
                .unwrap();
            for (k, n) in [
                ("stations", 15),
                ("panels_per_side", 10),
                ("frequencies", 12),
                ("radiation_frequencies", 16),
            ] {
                h.insert(k.into(), n.into());
            }
            if let Some(sea) = o.get_mut("sea").and_then(Value::as_object_mut) {
                if sea.get("type").and_then(Value::as_str) != Some("regular") {
                    sea.insert("components".into(), 20.into());
                }
            }
            let runs = o.contains_key("sea") && o.contains_key("simulation");
            let hull = o
                .get("vessel")
                .and_then(|v| v.get("hull_file"))
                .and_then(Value::as_str)
                .map(|rel| {
                    let text = std::fs::read_to_string(dir.join(rel)).unwrap();
                    (rel.to_string(), serde_json::from_str(&text).unwrap())
                });
            Base {
                name: p.file_stem().unwrap().to_string_lossy().into_owned(),
                scenario: v,
                hull,
                runs,
            }
        })
        .collect()
}

/// One step of a path into a JSON document.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

fn paths(v: &Value, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                prefix.push(Step::Key(k.clone()));
                out.push(prefix.clone());
                paths(c, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                prefix.push(Step::Index(i));
                out.push(prefix.clone());
                paths(c, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn node<'a>(v: &'a Value, path: &[Step]) -> Option<&'a Value> {
    let mut cur = v;
    for s in path {
        cur = match s {
            Step::Key(k) => cur.as_object()?.get(k)?,
            Step::Index(i) => cur.as_array()?.get(*i)?,
        };
    }
    Some(cur)
}

fn node_mut<'a>(v: &'a mut Value, path: &[Step]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match s {
            Step::Key(k) => cur.as_object_mut()?.get_mut(k)?,
            Step::Index(i) => cur.as_array_mut()?.get_mut(*i)?,
        };
    }
    Some(cur)
}

fn pick<'a, T>(rng: &mut Rng, items: &'a [T]) -> &'a T {
    &items[rng.below(items.len() as u64) as usize]
}

fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x)
        .map(Value::Number)
        .unwrap_or_else(|| Value::from(if x > 0.0 { 1e308 } else { -1e308 }))
}

/// A document with its mutations: the value, keys to write twice, and what was done.
struct Mutated {
    value: Value,
    duplicates: Vec<Vec<Step>>,
    log: Vec<String>,
}

const SCALES: [f64; 14] = [
    -1.0, 0.0, 1e-12, 1e-3, 0.1, 0.5, 0.99, 1.01, 2.0, 10.0, 1e3, 1e6, 1e9, 1e300,
];
const STRINGS: [&str; 10] = [
    "",
    "x",
    "NaN",
    "inf",
    "../missing.json",
    "/dev/zero",
    "regular",
    "pid",
    "fluid_memory",
    "\u{1F6A2}\u{0}",
];

/// Apply one random edit to `m`.
fn mutate_once(m: &mut Mutated, rng: &mut Rng) {
    let mut all = Vec::new();
    paths(&m.value, &mut Vec::new(), &mut all);
    if all.is_empty() {
        return;
    }
    // half of the edits go to numbers (the physics), the rest to any node (the structure)
    let numbers: Vec<Vec<Step>> = all
        .iter()
        .filter(|p| node(&m.value, p).is_some_and(Value::is_number))
        .cloned()
        .collect();
    let numeric = !numbers.is_empty() && rng.below(2) == 0;
    let path = if numeric {
        pick(rng, &numbers).clone()
    } else {
        pick(rng, &all).clone()
    };
    let (parent_path, last) = path.split_at(path.len() - 1);
    let last = last[0].clone();
    let op = if numeric { rng.below(4) } else { rng.below(10) };
    let node = node_mut(&mut m.value, &path).expect("path exists").clone();
    let set = |m: &mut Mutated, v: Value| *node_mut(&mut m.value, &path).unwrap() = v;
    let desc = format!("{path:?}");
    match op {
        // numbers: scale
        0..=2 if node.is_number() => {
            let f = *pick(rng, &SCALES);
            let x = node.as_f64().unwrap_or(1.0);
            let y = if x == 0.0 { f } else { x * f };
            m.log.push(format!("{desc}: {x} -> {y:e}"));
            set(m, number(y));
        }
        // not-a-number stand-ins
        3 => {
            let v = pick(
                rng,
                &[
                    Value::from("NaN"),
                    Value::from("-inf"),
                    Value::Null,
                    Value::from(1e308),
                    Value::from(-1e308),
                    Value::from(u64::MAX),
                    Value::from(-1),
                ],
            )
            .clone();
            m.log.push(format!("{desc}: -> {v}"));
            set(m, v);
        }
        // delete
        4 => {
            let parent = node_mut(&mut m.value, parent_path).unwrap();
            match (parent, &last) {
                (Value::Object(o), Step::Key(k)) => {
                    o.remove(k);
                }
                (Value::Array(a), Step::Index(i)) => {
                    a.remove(*i);
                }
                _ => {}
            }
            m.log.push(format!("{desc}: deleted"));
        }
        // duplicate (the key written twice, or the element repeated)
        5 => match &last {
            Step::Key(_) => {
                m.duplicates.push(path.clone());
                m.log.push(format!("{desc}: key duplicated"));
            }
            Step::Index(i) => {
                let n = if rng.below(4) == 0 { 40 } else { 1 };
                if let Some(Value::Array(a)) = node_mut(&mut m.value, parent_path) {
                    for _ in 0..n {
                        a.insert(*i, node.clone());
                    }
                }
                m.log.push(format!("{desc}: element repeated {n} times"));
            }
        },
        // rename
        6 => {
            if let (Some(Value::Object(o)), Step::Key(k)) =
                (node_mut(&mut m.value, parent_path), &last)
            {
                let new = pick(
                    rng,
                    &[
                        format!("{k}_x"),
                        k.to_uppercase(),
                        k.replace("_m", "_ft").replace("_deg", "_rad"),
                        k.trim_end_matches(|c: char| c != '_').to_string(),
                    ],
                )
                .clone();
                if let Some(v) = o.remove(k) {
                    o.insert(new.clone(), v);
                }
                m.log.push(format!("{desc}: renamed to {new:?}"));
            }
        }
        // type swap
        7 => {
            let v = match &node {
                Value::Number(n) => Value::from(n.to_string()),
                Value::String(s) => match s.parse::<f64>() {
                    Ok(x) => number(x),
                    Err(_) => Value::from(1),
                },
                Value::Bool(b) => Value::from(if *b { "true" } else { "0" }),
                Value::Object(_) => Value::Array(vec![]),
                Value::Array(a) => a.first().cloned().unwrap_or(Value::Object(Map::new())),
                Value::Null => Value::from(true),
            };
            m.log.push(format!("{desc}: type swapped to {v}"));
            set(m, v);
        }
        // strings
        8 => {
            let v = if rng.below(5) == 0 {
                Value::from("a".repeat(20_000))
            } else {
                Value::from(*pick(rng, &STRINGS))
            };
            m.log
                .push(format!("{desc}: -> string {:.40}", v.to_string()));
            set(m, v);
        }
        // arrays and objects: emptied
        _ => {
            let v = match &node {
                Value::Array(_) => Value::Array(vec![]),
                Value::Object(_) => Value::Object(Map::new()),
                Value::Number(_) => number(-node.as_f64().unwrap_or(1.0)),
                _ => Value::Null,
            };
            m.log.push(format!("{desc}: -> {:.40}", v.to_string()));
            set(m, v);
        }
    }
}

/// Scale one number of `m` by a factor in [1/2, 2].
fn mutate_mildly(m: &mut Mutated, rng: &mut Rng) {
    let mut all = Vec::new();
    paths(&m.value, &mut Vec::new(), &mut all);
    let numbers: Vec<Vec<Step>> = all
        .into_iter()
        .filter(|p| node(&m.value, p).is_some_and(Value::is_number))
        .collect();
    if numbers.is_empty() {
        return;
    }
    let path = pick(rng, &numbers).clone();
    let v = node_mut(&mut m.value, &path).unwrap();
    let x = v.as_f64().unwrap_or(1.0);
    let f = rng
        .uniform_in(-std::f64::consts::LN_2, std::f64::consts::LN_2)
        .exp();
    // integers stay integers (counts, seeds)
    let y = if v.is_f64() {
        number(x * f)
    } else {
        Value::from((x * f).round().max(0.0) as u64)
    };
    m.log.push(format!("{path:?}: {x} -> {y} (mild)"));
    *v = y;
}

/// JSON text of `v`, writing the object keys at `dups` twice.
fn to_text(v: &Value, dups: &[Vec<Step>]) -> String {
    fn go(v: &Value, path: &mut Vec<Step>, dups: &[Vec<Step>], out: &mut String) {
        match v {
            Value::Object(m) => {
                out.push('{');
                let mut first = true;
                for (k, c) in m {
                    path.push(Step::Key(k.clone()));
                    let times = if dups.contains(path) { 2 } else { 1 };
                    for _ in 0..times {
                        if !first {
                            out.push(',');
                        }
                        first = false;
                        out.push_str(&Value::from(k.as_str()).to_string());
                        out.push(':');
                        go(c, path, dups, out);
                    }
                    path.pop();
                }
                out.push('}');
            }
            Value::Array(a) => {
                out.push('[');
                for (i, c) in a.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    path.push(Step::Index(i));
                    go(c, path, dups, out);
                    path.pop();
                }
                out.push(']');
            }
            _ => out.push_str(&v.to_string()),
        }
    }
    let mut out = String::new();
    go(v, &mut Vec::new(), dups, &mut out);
    out
}

/// One fuzz case: the files to write and the command to run.
struct Case {
    label: String,
    scenario_text: String,
    hull: Option<(String, String)>,
    cmd: Cmd,
}

fn mutated_case(bases: &[Base], index: usize) -> Case {
    let mut rng = Rng::with_stream(SEED, index as u64);
    let base = &bases[index % bases.len()];
    let cmd = if base.runs {
        Cmd::Run
    } else if index.is_multiple_of(2) {
        Cmd::Rao
    } else {
        Cmd::Hydro
    };
    let edits = 1 + rng.below(3) as usize;
    let mutate_hull = base.hull.is_some() && rng.below(5) == 0;
    let target = if mutate_hull {
        base.hull.as_ref().unwrap().1.clone()
    } else {
        base.scenario.clone()
    };
    let mut m = Mutated {
        value: target,
        duplicates: Vec::new(),
        log: Vec::new(),
    };
    if rng.below(4) == 0 {
        // a mild case: one number scaled by a factor in [1/2, 2] (mostly valid input, so the
        // whole pipeline runs on perturbed physics)
        mutate_mildly(&mut m, &mut rng);
    } else {
        for _ in 0..edits {
            mutate_once(&mut m, &mut rng);
        }
    }
    let text = to_text(&m.value, &m.duplicates);
    let (scenario_text, hull) = match &base.hull {
        Some((rel, h)) if mutate_hull => (base.scenario.to_string(), Some((rel.clone(), text))),
        Some((rel, h)) => (text, Some((rel.clone(), h.to_string()))),
        None => (text, None),
    };
    Case {
        label: format!(
            "case {index}: {} ({}{:?}): {}",
            base.name,
            if mutate_hull { "hull file, " } else { "" },
            cmd,
            m.log.join("; ")
        ),
        scenario_text,
        hull,
        cmd,
    }
}

/// Fixed cases: values that once hung or could hang.
fn fixed_cases(bases: &[Base]) -> Vec<Case> {
    let by_name = |n: &str| bases.iter().find(|b| b.name == n).unwrap().clone();
    let mut out = Vec::new();
    for (name, cmd) in [
        ("wigley3_demo", Cmd::Run),
        ("wigley3", Cmd::Rao),
        ("wigley3", Cmd::Hydro),
    ] {
        let mut b = by_name(name);
        b.scenario["vessel"]["hull"]["demihull"]["length_m"] = Value::from(3e9);
        out.push(Case {
            label: format!("fixed: {name} with a 3e9 m Wigley demihull ({cmd:?})"),
            scenario_text: b.scenario.to_string(),
            hull: None,
            cmd,
        });
    }
    let mut b = by_name("wpc_sea_state5_rcs");
    b.scenario["vessel"]["hull_file"] = Value::from("/dev/zero");
    out.push(Case {
        label: "fixed: hull_file = /dev/zero".into(),
        scenario_text: b.scenario.to_string(),
        hull: None,
        cmd: Cmd::Run,
    });
    out
}

/// Outcome of one case: the exit code (None: killed by a signal), whether it timed out, the
/// stderr text.
struct Outcome {
    code: Option<i32>,
    timed_out: bool,
    stderr: String,
    elapsed: Duration,
}

fn execute(case: &Case, dir: &Path) -> Outcome {
    std::fs::write(dir.join("s.json"), &case.scenario_text).unwrap();
    if let Some((rel, text)) = &case.hull {
        let p = dir.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    let args: Vec<&str> = match case.cmd {
        Cmd::Run => vec!["run", "s.json", "--duration-s", "2", "--no-log"],
        Cmd::Rao => vec!["rao", "s.json", "--wavelength-over-length", "0.5:3:6"],
        Cmd::Hydro => vec!["hydro", "s.json", "--out", "db.json", "--force"],
    };
    let err_path = dir.join("stderr.txt");
    let t0 = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_ridecontrol"))
        .current_dir(dir)
        .args(&args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let (code, timed_out) = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break (status.code(), false);
        }
        if t0.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break (None, true);
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    Outcome {
        code,
        timed_out,
        stderr: std::fs::read_to_string(&err_path).unwrap_or_default(),
        elapsed: t0.elapsed(),
    }
}

/// Run `cases` on two workers; panic with every failing case (kept for rerunning).
fn fuzz(cases: Vec<Case>) {
    let next = AtomicUsize::new(0);
    let failures = Mutex::new(Vec::<String>::new());
    let codes = Mutex::new([0usize; 3]);
    let slowest = Mutex::new((Duration::ZERO, String::new()));
    let keep = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = cases.get(i) else { break };
                let dir = tempfile::tempdir().unwrap();
                let o = execute(case, dir.path());
                {
                    let mut sl = slowest.lock().unwrap();
                    if o.elapsed > sl.0 {
                        *sl = (o.elapsed, case.label.clone());
                    }
                }
                if std::env::var_os("FUZZ_VERBOSE").is_some() {
                    let first = o
                        .stderr
                        .lines()
                        .find(|l| !l.starts_with("warning"))
                        .unwrap_or("");
                    eprintln!("{} => {:?}: {first:.300}", case.label, o.code);
                }
                let panicked = o.stderr.contains("panicked at");
                match o.code {
                    Some(c @ 0..=2) if !panicked && !o.timed_out => {
                        codes.lock().unwrap()[c as usize] += 1;
                    }
                    _ => {
                        let why = if o.timed_out {
                            format!("no exit within {TIMEOUT:?} (killed)")
                        } else {
                            match o.code {
                                Some(c) => format!("exit code {c}"),
                                None => "killed by a signal".into(),
                            }
                        };
                        let kept = keep.join(format!("case-{i}"));
                        let _ = std::fs::create_dir_all(&kept);
                        for f in ["s.json", "stderr.txt"] {
                            let _ = std::fs::copy(dir.path().join(f), kept.join(f));
                        }
                        if let Some((rel, text)) = &case.hull {
                            let p = kept.join(rel);
                            let _ = std::fs::create_dir_all(p.parent().unwrap());
                            let _ = std::fs::write(p, text);
                        }
                        let tail: String = o.stderr.lines().take(8).collect::<Vec<_>>().join("\n");
                        failures.lock().unwrap().push(format!(
                            "{}\n  -> {why}; kept in {}\n  stderr: {tail}",
                            case.label,
                            kept.display()
                        ));
                    }
                }
            });
        }
    });
    let failures = failures.into_inner().unwrap();
    let codes = codes.into_inner().unwrap();
    let (t, label) = slowest.into_inner().unwrap();
    eprintln!(
        "{} cases: exit 0: {}, exit 1: {}, exit 2: {}; slowest {:.2} s ({label})",
        cases.len(),
        codes[0],
        codes[1],
        codes[2],
        t.as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {} cases crashed or hung:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
    // not vacuous: the mutations reach valid runs as well as validation errors
    let n = cases.len();
    assert!(
        codes[0] * 10 >= n,
        "only {} of {n} cases ran (exit 0)",
        codes[0]
    );
    assert!(
        codes[2] * 10 >= n,
        "only {} of {n} cases were refused (exit 2)",
        codes[2]
    );
}

#[test]
fn fuzz_scenarios_never_crash_or_hang() {
    let b = bases();
    let mut cases = fixed_cases(&b);
    cases.extend((0..DEFAULT_CASES).map(|i| mutated_case(&b, i)));
    fuzz(cases);
}

#[test]
#[ignore = "thousands of mutations, a few minutes: cargo test --release --test cli_fuzz -- --ignored"]
fn fuzz_scenarios_deep() {
    let b = bases();
    fuzz(
        (DEFAULT_CASES..DEFAULT_CASES + DEEP_CASES)
            .map(|i| mutated_case(&b, i))
            .collect(),
    );
}

/// The mutations are reproducible and varied.
#[test]
fn mutations_are_seeded_and_varied() {
    let b = bases();
    let a: Vec<String> = (0..50).map(|i| mutated_case(&b, i).label).collect();
    let again: Vec<String> = (0..50).map(|i| mutated_case(&b, i).label).collect();
    assert_eq!(a, again);
    for op in ["->", "deleted", "duplicated", "renamed", "type swapped"] {
        assert!(
            (0..DEFAULT_CASES).any(|i| mutated_case(&b, i).label.contains(op)),
            "no `{op}` mutation in the default cases"
        );
    }
}
