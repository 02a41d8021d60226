"""ridecontrol from Python: ride-control design for fast catamarans.

The Rust crate ``ridecontrol`` is the one implementation; this package calls it (through
the compiled module ``ridecontrol._ridecontrol``) and converts its results to numpy arrays
and dicts. The numbers are those of the ``ridecontrol`` CLI, bit for bit.

>>> import ridecontrol as rc
>>> scn = rc.load_scenario("scenarios/wpc_sea_state5_rcs.json")
>>> r = rc.run(scn, duration_s=60)
>>> r.summary["heave_rms_m"], r.series["heave_m"].shape

Functions: :func:`load_scenario`, :func:`hydro`, :func:`rao`, :func:`model`, :func:`run`,
:func:`study`, :func:`evaluate`, :func:`optimize`, :func:`build_info`,
:func:`process_pool`, :func:`batch_size_for`. Scaling out on a Dask cluster:
:mod:`ridecontrol.dask`.

Errors: bad input raises :class:`InputError` (a ``ValueError``) with the CLI's message
(file, field, accepted range) and the dotted field in ``.field``; a failed computation on
valid input (a diverged run) raises :class:`RunError` (a ``RuntimeError``). A panic in the
Rust core arrives as :class:`RunError` too, never as a ``BaseException``.

Parallel work: the Rust side releases the GIL while it simulates. ``optimize`` and
``evaluate`` use every core through rayon by default; with ``map=`` (any callable with the
signature of the builtin ``map``: ``executor.map`` of a process pool, :class:`ridecontrol.
dask.DaskMap`) each generation's designs go through it in batches instead, and the result is
the same bits. Worker processes must start with *spawn* (not fork: a forked child of a
process that has used rayon hangs) and one rayon thread each (``RAYON_NUM_THREADS=1``):
:func:`process_pool` and :func:`ridecontrol.dask.local_cluster` set both.
"""

from __future__ import annotations

import json
import math
import os
import platform
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Optional, Sequence

import numpy as np

from . import _ridecontrol as _rc
from .errors import InputError, RunError

__all__ = [
    "BIT_IDENTITY_KEYS",
    "InputError",
    "OptimizeResult",
    "RunError",
    "RunResult",
    "Scenario",
    "Study",
    "batch_size_for",
    "build_info",
    "evaluate",
    "grid",
    "hydro",
    "load_scenario",
    "model",
    "optimize",
    "process_pool",
    "rao",
    "run",
    "study",
]

__version__ = _rc.build_info()["binding_version"]

#: A validated scenario (see :func:`load_scenario`); pickles as its portable text.
Scenario = _rc.Scenario
#: The design problem of a scenario as a picklable batch-evaluation callable (:func:`study`).
Study = _rc.Study

#: The :func:`build_info` entries that must agree on every process of a study for its
#: results to be the same bits: the source, the compiler, the target and the C library
#: (exp, sin, cos, ln, hypot come from each node's libm).
BIT_IDENTITY_KEYS = ("crate_version", "commit", "rustc", "target", "profile", "libc")


def build_info() -> dict:
    """What this process runs: crate and binding version, source commit (``+dirty`` when the
    sources differed from it), rustc, target triple, build profile, C library and Python.

    Identical results on several machines need identical builds and C libraries:
    :mod:`ridecontrol.dask` compares :data:`BIT_IDENTITY_KEYS` on every worker before a study.
    """
    info = dict(_rc.build_info())
    libc, version = platform.libc_ver()
    info["libc"] = f"{libc} {version}".strip() or "unknown"
    info["python"] = platform.python_version()
    info["machine"] = platform.machine()
    return info


def load_scenario(path_or_dict, *, base_dir=None) -> Scenario:
    """Read and validate a scenario, as ``ridecontrol run`` / ``optimize`` read it.

    ``path_or_dict``: a path to a scenario JSON file (relative paths inside it, such as
    ``vessel.hull_file``, are relative to its folder), a dict with the scenario's content
    (relative paths relative to ``base_dir``, default the current folder), or a
    :class:`Scenario` (returned as it is).

    Raises :class:`InputError` (a ``ValueError``) naming the file, the field and the accepted
    range, with the CLI's message; ``err.field`` is the dotted field path.
    """
    if isinstance(path_or_dict, Scenario):
        return path_or_dict
    if isinstance(path_or_dict, dict):
        text = json.dumps(path_or_dict)
        name = path_or_dict.get("name", "scenario")
        base = Path(base_dir) if base_dir is not None else Path.cwd()
        return Scenario.from_text(text, f"<dict {name}>", str(base))
    if isinstance(path_or_dict, (str, os.PathLike)):
        return Scenario.from_path(os.fspath(path_or_dict))
    raise TypeError(
        f"load_scenario: expected a path, a dict or a Scenario, got {type(path_or_dict).__name__}"
    )


def _array(v):
    return np.asarray(v, dtype=float)


def hydro(scn) -> dict:
    """The frequency-domain hydrodynamic database of the scenario (``ridecontrol hydro``):
    the scalars (``mass_kg``, ``c33``, ...) as floats, every frequency-dependent coefficient
    (``omega_rad_s``, ``omega_e_rad_s``, ``a33`` ... ``b55``) as a float array, ``f3``,
    ``f5`` (excitation per unit wave amplitude, pitch bow-down positive) as complex arrays,
    ``radiation`` (zero-speed strip integrals) as a dict of arrays."""
    scn = load_scenario(scn)
    db = json.loads(_rc.hydro_json(scn))
    out = {}
    for k, v in db.items():
        if k in ("f3", "f5"):
            a = np.asarray(v, dtype=float).reshape(-1, 2)
            out[k] = a[:, 0] + 1j * a[:, 1]
        elif k == "radiation":
            keys = v[0].keys() if v else []
            out[k] = {kk: _array([row[kk] for row in v]) for kk in keys}
        elif isinstance(v, list) and all(isinstance(x, (int, float)) for x in v):
            out[k] = _array(v)
        else:
            out[k] = v
    return out


def grid(first: float, last: float, count: int) -> np.ndarray:
    """``count`` points from ``first`` to ``last`` as the CLI's ``first:last:count`` grids
    compute them (``first + (last - first) * i / (count - 1)``, the same bits)."""
    if count < 1:
        raise InputError(f"`count` = {count}: expected an integer >= 1", "count")
    if count == 1:
        return np.array([float(first)])
    return np.array([first + (last - first) * i / (count - 1) for i in range(count)])


def rao(scn, *, wavelength_over_length=None, omega_rad_s=None, omega_e_rad_s=None) -> dict:
    """Heave and pitch RAOs of the naked hull (``ridecontrol rao``) on one grid: wavelength
    over waterline length, wave frequencies [rad/s] or encounter frequencies [rad/s]; by
    default the CLI's grid (81 wave frequencies uniform in omega from lambda/L 0.5 to 3.0).

    Returns arrays ``wavelength_over_length``, ``omega_rad_s``, ``omega_e_rad_s``,
    ``heave_rao_m_per_m`` (|eta3|/zeta_a), ``heave_phase_deg``, ``pitch_rao_per_k``
    (|eta5|/(k zeta_a)), ``pitch_phase_bow_up_deg`` (phases against the wave crest at the LCG),
    the complex ``heave_m_per_m`` and ``pitch_bow_up_rad_per_m``, and the solver's
    ``warnings``.
    """
    scn = load_scenario(scn)
    given = [
        (k, v)
        for k, v in (
            ("wavelength_over_length", wavelength_over_length),
            ("omega_rad_s", omega_rad_s),
            ("omega_e_rad_s", omega_e_rad_s),
        )
        if v is not None
    ]
    if len(given) > 1:
        raise InputError(
            "rao: give one of wavelength_over_length, omega_rad_s, omega_e_rad_s",
            given[1][0],
        )
    axis, values = given[0] if given else ("default", [])
    values = np.atleast_1d(np.asarray(values, dtype=float))
    return dict(_rc.rao(scn, axis, values.tolist()))


def model(scn) -> dict:
    """The linear plant of the scenario (``ridecontrol model --export``): continuous ``A``,
    ``B``, ``C``, ``D`` and zero-order-hold discrete ``Ad``, ``Bd``, ``Cd``, ``Dd`` at
    ``dt_s`` (2-D arrays; ``x' = A x + B u``, ``y = C x + D u``, ``u`` = [heave force N up,
    pitch moment N m bow down]), the ``state_names``, ``input_names``, ``output_names``,
    the ``actuator_inputs`` (force and moment per radian of each actuator), the fluid-memory
    ``fit_report`` and the whole ``export`` document as the CLI writes it."""
    scn = load_scenario(scn)
    doc = json.loads(_rc.model_json(scn))
    p = doc["plant"]
    out = {
        "scenario": doc["scenario"],
        "plant_choice": doc["plant_choice"],
        "description": doc["description"],
        "dt_s": p["dt_s"],
        "state_names": p["state_names"],
        "input_names": p["input_names"],
        "output_names": p["output_names"],
        "actuator_inputs": doc["actuator_inputs"],
        "fit_report": doc["fit_report"],
        "export": doc,
    }
    for suffix, m in (("", p["continuous"]), ("d", p["discrete"])):
        for k in ("a", "b", "c", "d"):
            out[k.upper() + suffix] = np.asarray(m[k], dtype=float)
    return out


@dataclass
class RunResult:
    """A closed-loop run: ``summary`` is the object ``ridecontrol run --json`` prints (the
    same numbers, bit for bit), ``series`` the time series as numpy arrays (every
    ``log_every``-th step; names and signs of the MCAP log: ``t_s``, ``heave_m``,
    ``pitch_deg`` bow-up positive, ``accel_bow_mps2``, ``elevation_cg_m``, and per actuator
    ``<name>_command_deg``, ``<name>_actual_deg``, ...), ``log_path`` the MCAP log or None."""

    summary: dict
    series: dict
    log_path: Optional[str] = None

    def __getitem__(self, key):
        return self.series[key] if key in self.series else self.summary[key]


def run(scn, duration_s=None, seed=None, log=None, *, log_every=None, force=False) -> RunResult:
    """Run the scenario's closed loop as ``ridecontrol run`` does (same set-up, observers and
    summary). ``duration_s``, ``seed``, ``log_every`` override the ``simulation`` section
    (the CLI's ``--duration-s``, ``--seed``, ``--log-every``). With ``log`` a path, the run is
    logged to MCAP there by the library's logger, as the CLI logs it (``force`` overwrites an
    existing file). Raises :class:`InputError` for bad input (nothing written) and
    :class:`RunError` when the run diverges (the log, if any, is closed with the failure
    recorded)."""
    scn = load_scenario(scn)
    text, series = _rc.run(
        scn,
        duration_s=None if duration_s is None else float(duration_s),
        seed=None if seed is None else int(seed),
        log_every=None if log_every is None else int(log_every),
        log=None if log is None else os.fspath(log),
        force=bool(force),
    )
    summary = json.loads(text)
    return RunResult(summary=summary, series=dict(series), log_path=summary.get("log_path"))


def _pair(name, v):
    if v is None:
        return None
    try:
        lo, hi = (float(x) for x in v)
    except (TypeError, ValueError):
        raise InputError(f"`{name}` = {v!r}: expected (lo, hi), two numbers", name) from None
    return (lo, hi)


def study(scn, *, co_design=None, evaluator=None, lt_m=None, at_m2=None, af_m2=None) -> Study:
    """The design problem ``ridecontrol optimize`` solves for this scenario, as a picklable
    callable: ``study(points)`` evaluates a list of decision vectors (``study.variables``:
    ``l_t_m``, ``at_m2``, ``af_m2`` and, with ``co_design``, the four rate gains) and returns
    one outcome per point, ``("ok", f, g)``, ``("error", msg)`` or ``("panic", msg)``.

    Options as the CLI's: ``co_design`` (default: the scenario's ``design.co_design``, as
    ``ridecontrol optimize``; ``True``/``False`` as ``--co-design``/``--fixed-gains``), ``evaluator`` (``"time-domain"``,
    ``"frequency-domain"``; default time-domain for an irregular design sea with run
    sections), bounds overrides ``lt_m``, ``at_m2``, ``af_m2`` as ``(lo, hi)``.

    The study carries the portable scenario (hull inlined) and its hydrodynamic database;
    each process builds its problem once per study (cached under ``study.key``, the SHA-256
    of both) and reuses it for every later batch.
    """
    if isinstance(scn, Study):
        return scn
    scn = load_scenario(scn)
    return Study.create(
        scn,
        lt_m=_pair("lt_m", lt_m),
        at_m2=_pair("at_m2", at_m2),
        af_m2=_pair("af_m2", af_m2),
        co_design=None if co_design is None else bool(co_design),
        evaluator=evaluator,
    )


def batch_size_for(
    n_points: int,
    n_workers: int,
    t_eval_s: Optional[float] = None,
    overhead_s: Optional[float] = None,
    *,
    max_overhead: float = 0.02,
    tasks_per_worker: int = 4,
) -> int:
    """Designs per task for ``n_points`` designs a round on ``n_workers`` workers.

    ``b = max(1, min(ceil(overhead_s / (max_overhead * t_eval_s)),
    ceil(n_points / (tasks_per_worker * n_workers))))``: large enough that the measured
    per-task overhead is at most ``max_overhead`` (2 %) of a task's work, small enough that
    every worker gets ``tasks_per_worker`` tasks a round (the slowest task sets a
    generation's time). Without the measurements, the second term alone. The designs of a
    round are then split into ``ceil(n_points / b)`` tasks whose sizes differ by one at most.
    """
    n_points, n_workers = max(int(n_points), 1), max(int(n_workers), 1)
    cap = max(1, math.ceil(n_points / (tasks_per_worker * n_workers)))
    if t_eval_s and overhead_s and t_eval_s > 0:
        need = math.ceil(overhead_s / (max_overhead * t_eval_s))
        return max(1, min(need, cap))
    return cap


def _designs(st: Study, designs) -> list:
    if isinstance(designs, dict):
        designs = [designs]
    if isinstance(designs, (list, tuple)) and designs and isinstance(designs[0], dict):
        names = st.variables
        rows = []
        for i, d in enumerate(designs):
            unknown = sorted(set(d) - set(names))
            if unknown:
                raise InputError(
                    f"`designs[{i}]`: unknown variable(s) {unknown}: expected {names}",
                    f"designs[{i}]",
                )
            missing = [n for n in names if n not in d]
            if missing:
                raise InputError(
                    f"`designs[{i}]`: missing {missing}: expected {names}", f"designs[{i}]"
                )
            rows.append([float(d[n]) for n in names])
        return rows
    a = np.asarray(designs, dtype=float)
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2:
        raise InputError(
            f"`designs`: expected an array of shape (n, {len(st.variables)}), got shape {a.shape}",
            "designs",
        )
    return a.tolist()


def _records_arrays(records, n_obj, n_con) -> dict:
    n = len(records)
    f = np.full((n, n_obj), np.nan)
    g = np.full((n, n_con), np.nan)
    for i, r in enumerate(records):
        f[i, : len(r["f"])] = r["f"]
        g[i, : len(r["g"])] = r["g"]
    return {
        "x": np.asarray([r["x"] for r in records], dtype=float).reshape(n, -1),
        "f": f,
        "g": g,
        "cv": np.asarray([r["cv"] for r in records], dtype=float),
        "status": [r["status"] for r in records],
        "message": [r["message"] for r in records],
    }


def evaluate(
    scn,
    designs,
    *,
    map: Optional[Callable] = None,
    batch_size: Optional[int] = None,
    threads: Optional[int] = None,
    **problem,
) -> dict:
    """Objectives and constraints of ``designs`` for the design problem of ``optimize``: the
    same numbers as ``ridecontrol optimize`` archives for those points.

    ``designs``: an array of shape ``(n, n_var)`` of decision vectors (``l_t_m``, ``at_m2``,
    ``af_m2`` [, gains]) or a list of dicts by variable name; each inside the design bounds.
    ``problem``: the options of :func:`study` (or pass a :class:`Study` as ``scn``).
    Evaluated with every core (``threads`` to limit) or, with ``map``, in batches of
    ``batch_size`` through it (default :func:`batch_size_for` on the cores of this machine).

    Returns ``x``, ``f`` (objectives, ``float64 max`` for a failed evaluation as in the
    archive), ``g`` (constraints, NaN where a failed evaluation has none), ``cv``
    (constraint violation), ``status`` and ``message`` per design, the ``variables``,
    ``objectives`` and ``constraints`` names, and the archive ``records``.
    """
    st = study(scn, **problem)
    rows = _designs(st, designs)
    if map is not None and batch_size is None:
        batch_size = batch_size_for(len(rows), os.cpu_count() or 1)
    text = _rc.evaluate(
        st, rows, map=map, batch_size=int(batch_size or 1), threads=threads
    )
    records = json.loads(text)
    objectives, constraints = st.objectives, st.constraints
    out = _records_arrays(records, len(objectives), len(constraints))
    out.update(
        variables=st.variables,
        objectives=objectives,
        constraints=constraints,
        records=records,
        evaluator=st.evaluator,
    )
    return out


@dataclass
class OptimizeResult:
    """An NSGA-II study. ``pareto`` is the content of the CLI's ``pareto.json`` (settings,
    names, the feasible non-dominated set of the whole archive, ``recommended`` index);
    ``archive`` every evaluation (the records of ``checkpoint.json.archive.jsonl``) with
    ``archive_arrays`` (``x``, ``f``, ``g``, ``cv``, ``status``, ``message``); ``population``
    the final population; ``recommended`` the recommended design (dict by variable name) and
    ``recommended_scenario`` the scenario with it set everywhere (the CLI's
    ``recommended.json``, runnable with :func:`run`)."""

    pareto: dict
    archive: list
    population: list
    evaluations: int
    cache_hits: int
    generations: int
    completed: bool
    recommended: Optional[dict]
    recommended_scenario: Optional[dict]
    wall_s: float
    batch_size: Optional[int] = None
    map_tasks: int = 0
    archive_arrays: dict = field(default_factory=dict, repr=False)

    @property
    def front_x(self) -> np.ndarray:
        """Decision vectors of the Pareto set, shape ``(n, n_var)``."""
        return np.asarray([p["x"] for p in self.pareto["points"]], dtype=float)

    @property
    def front_f(self) -> np.ndarray:
        """Objectives of the Pareto set, shape ``(n, n_obj)``."""
        return np.asarray([p["f"] for p in self.pareto["points"]], dtype=float)


def optimize(
    scn,
    pop: int = 50,
    generations: Optional[int] = None,
    seed: int = 1,
    map: Optional[Callable] = None,
    *,
    batch_size: Optional[int] = None,
    binary: bool = False,
    out_dir=None,
    resume: bool = False,
    threads: Optional[int] = None,
    progress: Optional[Callable[[dict], Any]] = None,
    _study: Optional[Study] = None,
    **problem,
) -> OptimizeResult:
    """NSGA-II design search, ``ridecontrol optimize`` from Python: the same configuration
    (``pop`` even >= 4, ``generations`` including the initial one, default 500 or the
    checkpoint's with ``resume``; ``seed``; ``binary`` = the paper's coding and penalty
    fitness) and the same result bit for bit, however the designs are evaluated:

    - ``map=None``: in this process with every core (rayon; ``threads`` to limit);
    - ``map``: any callable with the signature of the builtin ``map``
      (``map(fn, batches)`` returning the results in order): the builtin ``map``,
      ``executor.map`` of a :func:`process_pool` or a ``concurrent.futures`` executor,
      :class:`ridecontrol.dask.DaskMap`. Each generation's new designs go through it in
      batches of ``batch_size`` (default :func:`batch_size_for` with the cores of this
      machine); ``fn`` is the picklable :class:`Study`.

    ``problem``: the options of :func:`study` (``co_design``, ``evaluator``, ``lt_m``,
    ``at_m2``, ``af_m2``). With ``out_dir`` the driver
    checkpoints after every generation (``checkpoint.json`` and its archive) and the CLI's
    outputs are written at the end (``pareto.json``, ``pareto.csv``, ``archive.csv``,
    ``pareto.svg``, ``design_space.svg``, ``recommended.json``; the CLI also logs a run of the
    recommended design: ``run(result.recommended_scenario, log=...)``); ``resume=True``
    continues the run checkpointed there. ``progress(info)`` is called after every
    generation with a dict (``generation``, ``generations``, ``evaluations``, ``feasible``,
    ``front``, ``elapsed_s``); returning ``False`` stops the run (the checkpoint stays).
    Ctrl-C stops it after the current generation.
    """
    scn_obj = load_scenario(scn)
    st = _study if _study is not None else study(scn_obj, **problem)
    if map is not None and batch_size is None:
        batch_size = batch_size_for(pop, os.cpu_count() or 1)
    text = _rc.optimize(
        scn_obj,
        st,
        int(pop),
        None if generations is None else int(generations),
        int(seed),
        map=map,
        batch_size=int(batch_size or 1),
        binary=bool(binary),
        out_dir=None if out_dir is None else os.fspath(out_dir),
        resume=bool(resume),
        threads=threads,
        progress=progress,
    )
    o = json.loads(text)
    pareto = o["pareto"]
    rec = pareto.get("recommended")
    recommended = None
    if rec is not None and pareto["points"]:
        recommended = dict(zip(pareto["variables"], pareto["points"][rec]["x"]))
    return OptimizeResult(
        pareto=pareto,
        archive=o["archive"],
        population=o["population"],
        evaluations=o["evaluations"],
        cache_hits=o["cache_hits"],
        generations=o["generations"],
        completed=o["completed"],
        recommended=recommended,
        recommended_scenario=o["recommended_scenario"],
        wall_s=o["wall_s"],
        batch_size=o["batch_size"],
        map_tasks=o["map_tasks"],
        archive_arrays=_records_arrays(
            o["archive"], len(pareto["objectives"]), len(pareto["constraints"])
        ),
    )


def _worker_init():
    os.environ["RAYON_NUM_THREADS"] = "1"


def process_pool(max_workers: Optional[int] = None):
    """A ``ProcessPoolExecutor`` fit for :func:`optimize`'s ``map=`` (``pool.map``): worker
    processes started with *spawn* (a forked child of a process that has used rayon
    hangs), one rayon thread each. Scripts that use it need the
    ``if __name__ == "__main__":`` guard."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    return ProcessPoolExecutor(
        max_workers=max_workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_worker_init,
    )
