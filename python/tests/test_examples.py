"""The examples in examples/python run headless and write their output."""
import os
import subprocess
import sys

from conftest import CONFIG, SOURCE_DIR


def test_plan_and_plot_writes_png(tmp_path):
    out = tmp_path / "plan.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "plan_and_plot.py"),
                        "--config", CONFIG, "--out", str(out)], capture_output=True, text=True, env=env,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000


def test_plan_and_plot_reports_infeasible(tmp_path):
    out = tmp_path / "none.png"
    r = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "plan_and_plot.py"),
                        "--config", CONFIG, "--target", "5,0,-0.2", "--out", str(out)], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 2 and "no_candidate" in r.stderr and not out.exists()
