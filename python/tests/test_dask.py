"""ridecontrol.dask on LocalCluster(n_workers=2, processes=True, threads_per_worker=1): the
CLI's result bit for bit, a worker killed mid-generation changes nothing, each worker builds
a study's problem once, a panic in a task arrives as an exception, builds are compared."""

import os
import signal
import time

import numpy as np
import pytest

import ridecontrol as rc
from conftest import GENS, POP, SCN, SEED, same_files

rcd = pytest.importorskip("ridecontrol.dask")


def test_dask_optimize_equals_the_cli_and_builds_once_per_worker(cluster, cli_run, tmp_path):
    _, client = cluster
    from ridecontrol import _ridecontrol

    r = rcd.optimize(client, SCN, POP, GENS, SEED, out_dir=tmp_path / "a")
    same_files(cli_run, tmp_path / "a")
    info = r.cluster
    assert info["workers"] == 2 and info["batch_size"] >= 1 and info["t_eval_s"] > 0
    key = rc.study(SCN).key
    before = client.run(_ridecontrol.cache_info)
    assert all(key in keys for _, keys in before.values())
    r2 = rcd.optimize(client, SCN, POP, GENS, SEED, batch_size=1)
    assert r2.pareto == r.pareto and r2.archive == r.archive
    after = client.run(_ridecontrol.cache_info)
    assert {a: b[0] for a, b in after.items()} == {a: b[0] for a, b in before.items()}, (
        "the second study of the same scenario built nothing on the workers"
    )
    assert all(v["rayon_threads"] == "1" for v in rcd.check_workers(client).values())


def test_dask_evaluate_equals_in_process(cluster):
    _, client = cluster
    rng = np.random.default_rng(3)
    lo, hi = np.array(rc.study(SCN).bounds).T
    x = lo + (hi - lo) * rng.uniform(size=(12, len(lo)))
    a = rcd.evaluate(client, SCN, x)
    b = rc.evaluate(SCN, x)
    assert a["records"] == b["records"]
    assert a["cluster"]["batch_size"] >= 1


class KillDuringGeneration(rcd.DaskMap):
    """Kills one worker while the second generation's tasks are running."""

    generation = 0
    killed = None
    in_flight = 0

    def __call__(self, fn, *iterables):
        self.generation += 1
        if self.generation != 2:
            return super().__call__(fn, *iterables)
        futs = self.client.map(rcd._evaluate_task, list(iterables[0]), st=self.study_future, pure=False)
        pids = self.client.run(os.getpid)
        addr, pid = sorted(pids.items())[0]
        deadline = time.monotonic() + 5.0
        while not self.client.processing().get(addr) and time.monotonic() < deadline:
            time.sleep(0.002)
        self.in_flight = len(self.client.processing().get(addr, ()))
        os.kill(pid, signal.SIGKILL)
        self.killed = (addr, pid)
        return self.client.gather(futs)


def test_a_worker_killed_mid_study_leaves_the_result_identical(cluster, cli_run, tmp_path):
    _, client = cluster
    scn = rc.load_scenario(SCN)
    st = rc.study(scn)
    fut = rcd.scatter(client, st)
    rcd.prepare(client, st, fut)
    m = KillDuringGeneration(client, st, fut)
    rc.optimize(scn, POP, GENS, SEED, map=m, batch_size=1, out_dir=tmp_path / "k", _study=st)
    assert m.killed and m.in_flight > 0, "tasks were running on the killed worker"
    same_files(cli_run, tmp_path / "k")
    client.wait_for_workers(2, timeout=60)


def test_a_panic_in_a_task_raises_instead_of_hanging(cluster):
    _, client = cluster
    from ridecontrol import _ridecontrol

    f = client.submit(_ridecontrol._panic_for_test, "worker boom", pure=False)
    with pytest.raises(rc.RunError, match="worker boom"):
        f.result(timeout=60)


def test_a_worker_on_another_build_is_refused():
    class FakeClient:
        def run(self, fn):
            info = rc.build_info()
            other = dict(info, commit="0" * 40)
            return {"tcp://a:1": info, "tcp://b:2": other}

    with pytest.raises(rc.RunError, match="tcp://b:2: commit"):
        rcd.check_workers(FakeClient())


def test_batch_size_rule():
    assert rc.batch_size_for(50, 2) == 7
    assert rc.batch_size_for(50, 2, t_eval_s=0.0175, overhead_s=0.003) == 7
    assert rc.batch_size_for(400, 2, t_eval_s=0.0175, overhead_s=0.003) == 9
    assert rc.batch_size_for(50, 16, t_eval_s=0.0175, overhead_s=0.003) == 1
    assert rc.batch_size_for(50, 2, t_eval_s=1.0, overhead_s=0.003) == 1
