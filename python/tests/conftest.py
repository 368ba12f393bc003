"""Shared fixtures: the build tree's throwkit package (PYTHONPATH set by ctest), the CLI binary
and the source tree (THROWKIT_CLI, THROWKIT_SOURCE_DIR, set by python/CMakeLists.txt)."""
import json
import os
import subprocess

import pytest

import throwkit

SOURCE_DIR = os.environ.get("THROWKIT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CONFIG = os.path.join(SOURCE_DIR, "configs", "panda_ball.yaml")


def run_cli(*args):
    """Runs the throwkit CLI and returns (exit code, stdout)."""
    cli = os.environ.get("THROWKIT_CLI")
    if not cli:
        pytest.skip("THROWKIT_CLI not set (run through ctest)")
    r = subprocess.run([cli, *args], capture_output=True, text=True, timeout=300)
    return r.returncode, r.stdout


def cli_json(*args):
    code, out = run_cli(*args)
    return code, json.loads(out)


@pytest.fixture(scope="module")
def setup():
    return throwkit.Setup.from_config(CONFIG)


@pytest.fixture(scope="module")
def planner(setup):
    return throwkit.Planner(setup)


# A coarse BRT (270 landing samples instead of 2160) so that a setup flying a Python model builds
# its BRT in seconds; every other key is configs/panda_ball.yaml's.
SMALL_BRT = "\nbrt:\n  landing: {positions: 3, speeds: 9, angles: 10}\n"


def config_copy(path, directory, extra=""):
    """The config at `path` copied into `directory` with its relative paths made absolute, plus `extra`."""
    text = open(path).read().replace("../", SOURCE_DIR + "/")
    out = os.path.join(str(directory), os.path.basename(path))
    with open(out, "w") as f:
        f.write(text + extra)
    return out


@pytest.fixture(scope="session")
def small_brt_config(tmp_path_factory):
    return config_copy(CONFIG, tmp_path_factory.mktemp("cfg"), SMALL_BRT)
