"""The examples in examples/python run headless and write their output."""
import os
import subprocess
import sys

import numpy as np

from conftest import CONFIG, SOURCE_DIR


def test_plan_and_plot_reports_infeasible(tmp_path):
    out = tmp_path / "none.png"
    r = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", "plan_and_plot.py"),
                        "--config", CONFIG, "--target", "5,0,-0.2", "--out", str(out)], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 2 and "no_candidate" in r.stderr and not out.exists()


def run_example(name, *args):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", "python", name), *args],
                          capture_output=True, text=True, env=env, timeout=300)


def png_is_a_plot(path):
    """A PNG that is not one flat colour: decoded with matplotlib, its pixels vary."""
    import matplotlib.image
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10000
    img = matplotlib.image.imread(str(path))
    assert img.shape[0] > 200 and img.shape[1] > 200
    assert len(np.unique(img.reshape(-1, img.shape[-1]), axis=0)) > 20


def test_plan_and_plot_png_is_a_plot(tmp_path):
    out = tmp_path / "plan.png"
    r = run_example("plan_and_plot.py", "--config", CONFIG, "--out", str(out))
    assert r.returncode == 0, r.stderr
    png_is_a_plot(out)


def test_sweep_success_map(tmp_path):
    out = tmp_path / "map.png"
    r = run_example("sweep_success_map.py", "--config", CONFIG, "--x=0.6,1.4,3", "--y=-0.4,0.4,2",
                    "--trials", "1", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "of 6 targets planned" in r.stdout
    planned = int(r.stdout.split("wrote ")[1].split(": ")[1].split(" of")[0])
    assert 0 < planned <= 6
    png_is_a_plot(out)


def test_custom_flight_model(tmp_path, small_brt_config):
    out = tmp_path / "custom.png"
    r = run_example("custom_flight_model.py", "--config", small_brt_config, "--out", str(out))
    assert r.returncode == 0, r.stderr
    png_is_a_plot(out)
