"""Shared fixtures: the repository, the CLI binary (built with cargo when missing) and a
two-worker LocalCluster."""

import json
import os
import subprocess
from pathlib import Path

import pytest

import ridecontrol as rc

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


def _cli_path() -> Path:
    env = os.environ.get("RIDECONTROL_CLI")
    if env:
        return Path(env)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "ridecontrol"


@pytest.fixture(scope="session")
def cli():
    """Run the `ridecontrol` CLI: `cli(*args)` -> CompletedProcess (text)."""
    exe = _cli_path()
    if not exe.exists():
        subprocess.run(
            ["cargo", "build", "--release", "--bin", "ridecontrol"], cwd=ROOT, check=True
        )

    def call(*args, check=True):
        p = subprocess.run(
            [str(exe), *map(str, args)], cwd=ROOT, capture_output=True, text=True
        )
        if check and p.returncode != 0:
            raise AssertionError(f"ridecontrol {' '.join(map(str, args))}: {p.stderr}")
        return p

    return call


@pytest.fixture(scope="session")
def cli_json(cli):
    def call(*args):
        return json.loads(cli(*args).stdout)

    return call


@pytest.fixture(scope="module")
def cluster():
    """LocalCluster(n_workers=2, processes=True, threads_per_worker=1), one rayon thread each."""
    distributed = pytest.importorskip("distributed")
    import ridecontrol.dask as rcd

    with rcd.local_cluster(n_workers=2, silence_logs=40) as c:
        with distributed.Client(c) as client:
            yield c, client


#: the study of the optimize tests: small, on the bundled irregular-sea design scenario
SCN = SCENARIOS / "paper_case_irregular.json"
POP, GENS, SEED = 8, 3, 5
#: the files `optimize` writes that the binding writes too (all but recommended.mcap)
FILES = [
    "checkpoint.json",
    "checkpoint.json.archive.jsonl",
    "pareto.json",
    "pareto.csv",
    "archive.csv",
    "pareto.svg",
    "design_space.svg",
    "recommended.json",
]


def same_files(a, b):
    for f in FILES:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f


@pytest.fixture(scope="session")
def cli_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "opt"
    cli("optimize", SCN, "--pop", POP, "--generations", GENS, "--seed", SEED, "--out-dir", out)
    return out


@pytest.fixture(scope="session")
def scn():
    return rc.load_scenario(SCN)


