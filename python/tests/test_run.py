"""`run`, `hydro`, `rao`, `model` against the CLI: the same numbers to the last bit."""

import json

import numpy as np
import pytest

import ridecontrol as rc
from conftest import SCENARIOS

RCS = SCENARIOS / "wpc_sea_state5_rcs.json"


@pytest.fixture(scope="module")
def rcs():
    return rc.load_scenario(RCS)


def test_run_equals_the_cli_json_summary_bit_for_bit(rcs, cli_json):
    cli = cli_json("run", RCS, "--json", "--no-log", "--duration-s", 40, "--seed", 3)
    r = rc.run(rcs, duration_s=40, seed=3)
    assert r.summary == cli
    assert r.log_path is None and r.summary["log_path"] is None


def test_run_with_a_log_writes_the_cli_log(rcs, cli, cli_json, tmp_path):
    a, b = tmp_path / "py.mcap", tmp_path / "cli.mcap"
    r = rc.run(rcs, duration_s=20, log=a, log_every=2)
    c = cli_json("run", RCS, "--json", "--duration-s", 20, "--log-every", 2, "--out", b)
    assert r.log_path == str(a) and c["log_path"] == str(b)
    r.summary.pop("log_path"), c.pop("log_path")
    assert r.summary == c
    ia = json.loads(cli("inspect", a, "--json").stdout)
    ib = json.loads(cli("inspect", b, "--json").stdout)
    for k in ("channels",):
        assert ia[k] == ib[k], k
    with pytest.raises(rc.InputError, match="exists"):
        rc.run(rcs, duration_s=5, log=a)
    rc.run(rcs, duration_s=5, log=a, force=True)


def test_run_series_are_the_sampled_motions(rcs):
    r = rc.run(rcs, duration_s=30, log_every=5)
    s, m = r.series, r.summary
    n = m["steps"] // 5 + 1
    assert all(len(v) == n for v in s.values())
    dt = json.loads(rcs.text)["simulation"]["dt_s"]
    assert np.allclose(np.diff(s["t_s"]), 5 * dt)
    for name in ("tfoil_port", "trimtab_stbd"):
        assert f"{name}_actual_deg" in s and f"{name}_command_deg" in s
    # every step: the metrics' RMS heave over the samples after the ramp
    full = rc.run(rcs, duration_s=30)
    t, h = full.series["t_s"], full.series["heave_m"]
    ramp = json.loads(rcs.text)["simulation"]["ramp_s"]
    rms = np.sqrt(np.mean(h[t >= ramp - 1e-9] ** 2))
    assert rms == pytest.approx(m["heave_rms_m"], rel=1e-9)
    assert full.summary == {**m}


DIVERGE = {
    "name": "diverge",
    "vessel": {"hull_file": str(SCENARIOS / "hulls" / "wpc_model.json")},
    "speed": {"speed_mps": 3.7},
    "heading_deg": 180.0,
    "water": {"rho_kg_m3": 1025.0},
    "hydro": {"stations": 21, "panels_per_side": 8, "frequencies": 16,
              "omega_max_rad_s": 6.0, "radiation_frequencies": 12},
    "sea": {"type": "regular", "amplitude_m": 0.01, "wavelength_over_length": 6.0,
            "heading_deg": 180.0},
    "simulation": {"duration_s": 60.0, "dt_s": 0.01, "seed": 1,
                   "plant": "constant_coefficient", "method": "exact", "ramp_s": 2.0},
}


def test_run_bad_overrides_and_divergence(rcs, cli, tmp_path):
    with pytest.raises(rc.InputError) as e:
        rc.run(rcs, duration_s=-1)
    assert e.value.field == "--duration-s"
    log = tmp_path / "div.mcap"
    with pytest.raises(rc.RunError) as e:
        rc.run(DIVERGE, log=log)
    path = tmp_path / "diverge.json"
    path.write_text(json.dumps(DIVERGE))
    p = cli("run", path, "--out", tmp_path / "cli.mcap", check=False)
    assert p.returncode == 1
    msg = str(e.value)
    assert "diverged at t = " in msg and f"log with the failure recorded: `{log}`" in msg
    # the CLI's message, but for the origin and the log's name
    # the CLI prints the database's warning lines first; the error is the last message
    expect = p.stderr[p.stderr.rindex("error: ") + len("error: "):].strip()
    expect = expect.replace(str(path), "<dict diverge>").replace(str(tmp_path / "cli.mcap"), str(log))
    assert msg == expect
    assert log.exists()


def test_hydro_equals_the_cli_database(rcs, cli, tmp_path):
    out = tmp_path / "db.json"
    cli("hydro", SCENARIOS / "wpc_fn04_head.json", "--out", out)
    cdb = json.loads(out.read_text())
    db = rc.hydro(SCENARIOS / "wpc_fn04_head.json")
    for k in ("omega_rad_s", "omega_e_rad_s", "a33", "a55", "b35", "b53"):
        assert np.array_equal(db[k], np.asarray(cdb[k])), k
    f3 = np.asarray(cdb["f3"])
    assert np.array_equal(db["f3"], f3[:, 0] + 1j * f3[:, 1])
    assert db["c33"] == cdb["c33"] and db["mass_kg"] == cdb["mass_kg"]


def test_rao_equals_the_cli(cli):
    path = SCENARIOS / "wpc_fn05_head.json"
    c = json.loads(cli("rao", path, "--format", "json").stdout)
    r = rc.rao(path)
    for k in c[0]:
        assert np.array_equal(r[k], np.asarray([p[k] for p in c])), k
    c = json.loads(cli("rao", path, "--format", "json", "--omega-e-rad-s", "3:12:7").stdout)
    r = rc.rao(path, omega_e_rad_s=rc.grid(3, 12, 7))
    assert np.array_equal(r["omega_rad_s"], [p["omega_rad_s"] for p in c])
    with pytest.raises(rc.InputError) as e:
        rc.rao(path, omega_rad_s=[-1.0])
    assert e.value.field == "omega_rad_s"


def test_model_equals_the_cli_export(rcs, cli, tmp_path):
    out = tmp_path / "plant.json"
    cli("model", RCS, "--export", out)
    doc = json.loads(out.read_text())
    m = rc.model(rcs)
    assert m["export"] == doc
    p = doc["plant"]
    assert np.array_equal(m["A"], np.asarray(p["continuous"]["a"]))
    assert np.array_equal(m["Bd"], np.asarray(p["discrete"]["b"]))
    n = len(m["state_names"])
    assert m["A"].shape == (n, n) and m["C"].shape == (len(m["output_names"]), n)


def test_a_run_releases_the_gil(rcs):
    """While a run simulates in another thread, this thread keeps running Python."""
    import threading
    import time

    rc.run(rcs, duration_s=1)  # the database is built once per Scenario
    done = threading.Event()
    t = threading.Thread(target=lambda: (rc.run(rcs, duration_s=120), done.set()))
    ticks = 0
    t0 = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
    t.join()
    wall = time.perf_counter() - t0
    # a thread holding the GIL would leave this loop a few ticks per switch interval (5 ms)
    assert ticks > 2000 * wall, (ticks, wall)
