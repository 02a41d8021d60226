"""`evaluate` and `optimize` against `ridecontrol optimize`: the same archive, Pareto set,
checkpoint and output files, bit for bit, in this process (rayon), through the builtin `map`
and through a spawned process pool; resume; bad input."""

import builtins
import json

import numpy as np
import pytest

import ridecontrol as rc
from conftest import FILES, GENS, POP, SCENARIOS, SCN, SEED, same_files

def test_optimize_in_process_equals_the_cli(cli_run, scn, tmp_path):
    r = rc.optimize(scn, POP, GENS, SEED, out_dir=tmp_path / "o")
    same_files(cli_run, tmp_path / "o")
    assert r.completed and r.pareto == json.loads((cli_run / "pareto.json").read_text())
    lines = (cli_run / "checkpoint.json.archive.jsonl").read_text().splitlines()
    assert r.archive == [json.loads(x) for x in lines]
    assert r.recommended_scenario == json.loads((cli_run / "recommended.json").read_text())
    assert r.evaluations == POP * GENS - r.cache_hits
    # the bundled defaults: heave, pitch and appendage drag
    assert r.front_f.shape == (len(r.pareto["points"]), 3)
    # without out_dir: nothing written, same result; one thread: the same again
    r2 = rc.optimize(scn, POP, GENS, SEED, threads=1)
    assert r2.pareto == r.pareto and r2.archive == r.archive


def test_optimize_through_the_builtin_map_equals_the_cli(cli_run, scn, tmp_path):
    calls = []

    def counting_map(fn, batches):
        sizes = [len(b) for b in batches]
        assert max(sizes) <= 3 and max(sizes) - min(sizes) <= 1, f"balanced tasks: {sizes}"
        calls.append(len(batches))
        return builtins.map(fn, batches)

    r = rc.optimize(scn, POP, GENS, SEED, map=counting_map, batch_size=3, out_dir=tmp_path / "o")
    same_files(cli_run, tmp_path / "o")
    assert len(calls) == GENS and calls[0] == 3, "8 points in 3 balanced tasks a generation"
    assert r.map_tasks == sum(calls) and r.batch_size == 3


def test_optimize_on_a_spawned_process_pool_equals_the_cli(cli_run, scn, tmp_path):
    with rc.process_pool(2) as pool:
        rc.optimize(scn, POP, GENS, SEED, map=pool.map, batch_size=2, out_dir=tmp_path / "o")
    same_files(cli_run, tmp_path / "o")


def test_stop_and_resume_equal_the_uninterrupted_run(cli_run, scn, tmp_path):
    out = tmp_path / "o"
    r = rc.optimize(scn, POP, GENS, SEED, out_dir=out, progress=lambda i: i["generation"] < 2)
    assert not r.completed and r.generations == 2
    assert not (out / "pareto.json").exists()
    with pytest.raises(rc.InputError, match="already holds a run"):
        rc.optimize(scn, POP, GENS, SEED, out_dir=out)
    r = rc.optimize(scn, POP, out_dir=out, resume=True, map=builtins.map)
    assert r.completed
    same_files(cli_run, out)


def test_evaluate_gives_the_archived_numbers(cli_run, scn):
    lines = (cli_run / "checkpoint.json.archive.jsonl").read_text().splitlines()
    recs = [json.loads(x) for x in lines][:6]
    xs = np.array([r["x"] for r in recs])
    for kw in ({}, {"map": builtins.map, "batch_size": 4}):
        e = rc.evaluate(scn, xs, **kw)
        for r, q in zip(recs, e["records"]):
            for k in ("x", "f", "g", "cv", "status", "message"):
                assert q[k] == r[k], k
        assert np.array_equal(e["f"], np.array([r["f"] for r in recs]))
        # co-design (the scenario's default): the geometry and the four rate gains
        assert e["variables"][:3] == ["l_t_m", "at_m2", "af_m2"] and len(e["variables"]) == 7
        assert e["evaluator"] == "time-domain"
    by_name = rc.evaluate(scn, [dict(zip(e["variables"], x)) for x in xs[:2]])
    assert np.array_equal(by_name["g"], e["g"][:2])


def test_bad_study_input_raises_input_error(scn):
    with pytest.raises(rc.InputError) as e:
        rc.evaluate(scn, [[1.0, 0.5, 0.02, 0.0, 0.0, 0.0, 0.0]])
    assert e.value.field == "designs[0][1]"
    with pytest.raises(rc.InputError, match="expected 7"):
        rc.evaluate(scn, [[1.0, 0.02]])
    with pytest.raises(rc.InputError) as e:
        rc.optimize(scn, 7, 2, 1)
    assert e.value.field == "pop_size"
    with pytest.raises(rc.InputError, match="evaluator"):
        rc.study(scn, evaluator="monte-carlo")
    with pytest.raises(rc.InputError) as e:
        rc.study(scn, lt_m=(0.5, 9.0))
    assert e.value.field == "design.bounds.l_t_m" and "expected" in str(e.value)
    with pytest.raises(rc.InputError, match="design"):
        rc.study(SCENARIOS / "wpc_sea_state5_rcs.json")


def test_a_study_is_one_picklable_function_built_once_per_process(scn):
    import pickle

    from ridecontrol import _ridecontrol

    st = rc.study(scn)
    builds, keys = _ridecontrol.cache_info()
    assert st.key in keys
    st2 = pickle.loads(pickle.dumps(st))
    assert st2.key == st.key and st2.nbytes == st.nbytes
    x = [1.0, 0.02, 0.02, 0.5, 0.5, -0.2, 0.3]
    assert st2([x]) == st([x])
    assert _ridecontrol.cache_info()[0] == builds, "no rebuild for a copy"
    (tag, f, g), = st([x])
    assert tag == "ok" and len(f) == 3 and len(g) == len(st.constraints)
    with pytest.raises(rc.InputError) as e:
        st([[1.0, 0.02, 0.02]])
    assert e.value.field == "points[0]" and "expected 7" in str(e.value)
