"""Design studies on a Dask cluster (``dask.distributed``).

>>> from dask.distributed import Client
>>> import ridecontrol as rc, ridecontrol.dask as rcd
>>> if __name__ == "__main__":
...     with rcd.local_cluster(n_workers=2) as cluster, Client(cluster) as client:
...         result = rcd.optimize(client, "scenarios/paper_case_irregular.json",
...                               pop=50, generations=40, seed=1)

What :func:`optimize` and :func:`evaluate` do on a ``Client``:

1. compare :func:`ridecontrol.build_info` on every worker with this process
   (:data:`ridecontrol.BIT_IDENTITY_KEYS`: source commit, rustc, target, C library);
   identical bits across machines need identical builds, so a difference is an error;
2. send the study (the portable scenario, hull inlined, and its hydrodynamic database) to
   every worker once (``client.scatter(..., broadcast=True)``), and have each worker build
   the problem once (cached under the study's key) and time one design;
3. measure the per-task overhead of the cluster (a round of no-op tasks) and size the
   batches with :func:`ridecontrol.batch_size_for`;
4. run NSGA-II here, sending each generation's designs out in batches
   (``client.map`` + ``client.gather``, results in order).

The result (Pareto set, archive, checkpoint) is the same bits as the single-process
``ridecontrol optimize`` with the same seed: the driver keeps the random numbers. A worker
that dies is replaced (the nanny restarts it) and its tasks are run again by the scheduler,
so the result stays the same.

Workers: one process per core, one thread each, ``RAYON_NUM_THREADS=1``
(:func:`local_cluster` sets these; for ``dask-jobqueue`` see the README).
"""

from __future__ import annotations

import math
import os
import time
from typing import Optional

import ridecontrol as _rc

__all__ = [
    "DaskMap",
    "check_workers",
    "evaluate",
    "local_cluster",
    "measure_overhead",
    "optimize",
    "prepare",
]

#: Environment of a worker process: one rayon thread (Dask runs one task per thread).
WORKER_ENV = {"RAYON_NUM_THREADS": "1"}


def local_cluster(n_workers: Optional[int] = None, **kwargs):
    """A ``LocalCluster`` for studies on this machine: ``n_workers`` processes (default one
    per core), one thread each, ``RAYON_NUM_THREADS=1``. Keyword arguments go to
    ``LocalCluster``."""
    from distributed import LocalCluster

    env = dict(WORKER_ENV)
    env.update(kwargs.pop("env", {}) or {})
    kwargs.setdefault("processes", True)
    kwargs.setdefault("threads_per_worker", 1)
    kwargs.setdefault("dashboard_address", ":0")
    return LocalCluster(n_workers=n_workers or os.cpu_count() or 1, env=env, **kwargs)


def _worker_info():
    os.environ.setdefault("RAYON_NUM_THREADS", "1")
    import ridecontrol

    info = ridecontrol.build_info()
    info["pid"] = os.getpid()
    info["rayon_threads"] = os.environ.get("RAYON_NUM_THREADS")
    return info


def check_workers(client) -> dict:
    """:func:`ridecontrol.build_info` of every worker (by address), after checking that
    :data:`ridecontrol.BIT_IDENTITY_KEYS` agree with this process; raises
    :class:`ridecontrol.RunError` naming the workers and entries that differ."""
    infos = client.run(_worker_info)
    if not infos:
        raise _rc.RunError("the Dask cluster has no workers")
    mine = _rc.build_info()
    bad = []
    for addr, info in sorted(infos.items()):
        diff = [
            f"{k}: {info.get(k)!r} (here {mine.get(k)!r})"
            for k in _rc.BIT_IDENTITY_KEYS
            if info.get(k) != mine.get(k)
        ]
        if diff:
            bad.append(f"{addr}: " + "; ".join(diff))
    if bad:
        raise _rc.RunError(
            "the workers do not run the same build as this process, so results would not be "
            "the same bits (install the same wheel and image everywhere): " + " | ".join(bad)
        )
    return infos


def _prepare_task(st, repeats=2):
    """On a worker: build the study's problem (once per process) and time one design."""
    os.environ.setdefault("RAYON_NUM_THREADS", "1")
    setup_s, built = st.prepare()
    mid = [0.5 * (lo + hi) for lo, hi in st.bounds]
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        st([mid])
        best = min(best, time.perf_counter() - t0)
    return {"setup_s": setup_s, "built": built, "t_eval_s": best, "pid": os.getpid()}


def _noop(i):
    return i


def _evaluate_task(points, st):
    return st(points)


def prepare(client, st, study_future=None) -> dict:
    """Build the study's problem on every worker (from the scattered study) and time one
    design there: ``{address: {"setup_s", "built", "t_eval_s", "pid"}}``."""
    fut = study_future if study_future is not None else scatter(client, st)
    workers = sorted(client.scheduler_info()["workers"])
    futs = [
        client.submit(_prepare_task, fut, workers=[w], allow_other_workers=False, pure=False)
        for w in workers
    ]
    return dict(zip(workers, client.gather(futs)))


def scatter(client, st):
    """Send the study to every worker once; the future stands for it in tasks."""
    return client.scatter(st, broadcast=True, hash=False)


def measure_overhead(client, n_tasks: Optional[int] = None, repeats: int = 3) -> dict:
    """The cluster's cost of a task: ``round_trip_s`` (``map`` + ``gather`` of one no-op
    task, paid once a generation) and ``per_task_s`` (the extra time of each further task,
    times the number of workers: the share of a worker's time a task costs), best of
    ``repeats``."""
    n_workers = max(len(client.scheduler_info()["workers"]), 1)
    n = n_tasks or 8 * n_workers
    one, many = math.inf, math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        client.gather(client.map(_noop, [0], pure=False))
        one = min(one, time.perf_counter() - t0)
        t0 = time.perf_counter()
        client.gather(client.map(_noop, range(n), pure=False))
        many = min(many, time.perf_counter() - t0)
    per_task = max(many - one, 0.0) / max(n - 1, 1) * n_workers
    return {"round_trip_s": one, "per_task_s": per_task, "n_workers": n_workers}


class DaskMap:
    """``map(fn, batches)`` on a Dask client: ``client.map`` + ``client.gather``, results in
    the order of ``batches``. When ``fn`` is the study scattered as ``study_future`` the
    tasks take the future (the study travels once); any other ``fn`` is sent as it is."""

    def __init__(self, client, study=None, study_future=None):
        self.client = client
        self.study = study
        self.study_future = study_future
        self.calls = 0
        self.tasks = 0

    def __call__(self, fn, *iterables):
        items = [list(it) for it in iterables]
        self.calls += 1
        self.tasks += len(items[0]) if items else 0
        if (
            self.study_future is not None
            and isinstance(fn, _rc.Study)
            and self.study is not None
            and fn.key == self.study.key
            and len(items) == 1
        ):
            futs = self.client.map(_evaluate_task, items[0], st=self.study_future, pure=False)
        else:
            futs = self.client.map(fn, *items, pure=False)
        return self.client.gather(futs)


def _setup(client, scn, problem, batch_size, n_points, check_build):
    workers = check_workers(client) if check_build else client.scheduler_info()["workers"]
    st = _rc.study(scn, **problem)
    fut = scatter(client, st)
    prep = prepare(client, st, fut)
    t_eval = max(p["t_eval_s"] for p in prep.values())
    overhead = measure_overhead(client)
    if batch_size is None:
        batch_size = _rc.batch_size_for(
            n_points, len(workers), t_eval_s=t_eval, overhead_s=overhead["per_task_s"]
        )
    info = {
        "workers": len(workers),
        "t_eval_s": t_eval,
        "setup_s": max(p["setup_s"] for p in prep.values()),
        "batch_size": batch_size,
        **overhead,
    }
    return st, fut, batch_size, info


def optimize(
    client,
    scn,
    pop: int = 50,
    generations: Optional[int] = None,
    seed: int = 1,
    *,
    batch_size: Optional[int] = None,
    check_build: bool = True,
    **kwargs,
):
    """:func:`ridecontrol.optimize` with each generation's designs evaluated on the
    workers of ``client`` (see the module's docs for the steps). ``batch_size`` defaults to
    :func:`ridecontrol.batch_size_for` on the measured design time and task overhead. Other
    keyword arguments are those of :func:`ridecontrol.optimize` (``binary``, ``out_dir``,
    ``resume``, ``progress``, ``co_design``, ``evaluator``, ``lt_m``, ``at_m2``, ``af_m2``).
    The result's ``cluster`` entry holds the measurements and the batch size."""
    problem = {k: kwargs.pop(k) for k in ("co_design", "evaluator", "lt_m", "at_m2", "af_m2") if k in kwargs}
    scn = _rc.load_scenario(scn)
    st, fut, batch_size, info = _setup(client, scn, problem, batch_size, pop, check_build)
    dmap = DaskMap(client, st, fut)
    result = _rc.optimize(
        scn,
        pop,
        generations,
        seed,
        map=dmap,
        batch_size=batch_size,
        _study=st,
        **kwargs,
    )
    result.cluster = info
    return result


def evaluate(
    client,
    scn,
    designs,
    *,
    batch_size: Optional[int] = None,
    check_build: bool = True,
    **problem,
) -> dict:
    """:func:`ridecontrol.evaluate` on the workers of ``client``: the same numbers, designs
    sent in batches (default :func:`ridecontrol.batch_size_for` on the measurements),
    results in order. The result's ``cluster`` entry holds the measurements."""
    scn = _rc.load_scenario(scn)
    n = len(designs)
    st, fut, batch_size, info = _setup(client, scn, problem, batch_size, n, check_build)
    out = _rc.evaluate(st, designs, map=DaskMap(client, st, fut), batch_size=batch_size)
    out["cluster"] = info
    return out
