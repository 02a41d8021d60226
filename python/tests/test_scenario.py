"""Loading scenarios: paths, dicts, pickling, and bad input raising InputError (a ValueError)
with the CLI's message and the dotted field."""

import json
import pickle

import pytest

import ridecontrol as rc
from conftest import SCENARIOS


def test_load_path_and_dict_give_the_same_scenario():
    a = rc.load_scenario(SCENARIOS / "wpc_sea_state5_rcs.json")
    assert a.name == "wpc_sea_state5_rcs" and a.runnable
    v = json.loads(a.portable)
    assert "hull" in v["vessel"] and "hull_file" not in v["vessel"], "hull inlined"
    b = rc.load_scenario(v)
    assert b.name == a.name and json.loads(b.portable) == v
    assert rc.load_scenario(a) is a


def test_a_scenario_pickles_as_its_portable_text():
    a = rc.load_scenario(SCENARIOS / "paper_case_irregular.json")
    b = pickle.loads(pickle.dumps(a))
    assert b.portable == a.portable and b.has_design


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda v: v["sea"].update(hs_m=-1.0), "sea.hs_m"),
        (lambda v: v["simulation"].update(dt_s=0.0), "simulation.dt_s"),
        (lambda v: v["actuators"]["tfoil"].update(aspect_ratio=-3.0), "actuators.tfoil.aspect_ratio"),
    ],
)
def test_bad_values_raise_input_error_with_the_cli_message(tmp_path, cli, mutate, field):
    v = json.loads((SCENARIOS / "wpc_sea_state5_rcs.json").read_text())
    v["vessel"]["hull_file"] = str(SCENARIOS / "hulls" / "wpc_model.json")
    mutate(v)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(v))
    with pytest.raises(ValueError) as e:
        rc.load_scenario(path)
    assert isinstance(e.value, rc.InputError)
    assert e.value.field == field, str(e.value)
    assert f"`{field}`" in str(e.value) and "expected" in str(e.value)
    p = cli("run", path, "--no-log", check=False)
    assert p.returncode == 2
    assert p.stderr.strip() == f"error: {e.value}", "the CLI's message"
    # the same from a dict, with its origin instead of the file name
    with pytest.raises(rc.InputError) as e2:
        rc.load_scenario(v)
    assert e2.value.field == field


def test_unknown_fields_and_missing_files_are_input_errors(tmp_path):
    v = json.loads((SCENARIOS / "wpc_fn04_head.json").read_text())
    v["speed"]["speed_kts"] = 3.0
    with pytest.raises(rc.InputError, match="unknown field `speed_kts`"):
        rc.load_scenario(v, base_dir=SCENARIOS)
    with pytest.raises(rc.InputError, match="cannot read"):
        rc.load_scenario(tmp_path / "missing.json")
    v = json.loads((SCENARIOS / "wpc_fn04_head.json").read_text())
    with pytest.raises(rc.InputError) as e:
        rc.load_scenario(v, base_dir=tmp_path)
    assert e.value.field == "vessel.hull_file"
    with pytest.raises(TypeError):
        rc.load_scenario(3)


def test_input_error_pickles_with_its_field():
    e = rc.InputError("`sea.hs_m` = -1: expected > 0", "sea.hs_m")
    f = pickle.loads(pickle.dumps(e))
    assert type(f) is rc.InputError and f.field == "sea.hs_m" and str(f) == str(e)


def test_a_panic_in_the_core_arrives_as_run_error():
    from ridecontrol import _ridecontrol

    with pytest.raises(rc.RunError, match="internal error: boom"):
        _ridecontrol._panic_for_test("boom")


def test_build_info_names_the_build():
    info = rc.build_info()
    for k in rc.BIT_IDENTITY_KEYS:
        assert info[k], k
    assert info["crate_version"] == rc.__version__
    assert len(info["commit"].split("+")[0]) in (40, 7) or info["commit"] == "unknown"
