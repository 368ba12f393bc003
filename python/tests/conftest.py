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
