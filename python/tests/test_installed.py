"""The installed package (cmake --install to a temporary prefix) imports from
<prefix>/lib/python3/dist-packages away from the build tree and plans with the installed plugins
and data."""
import os
import subprocess
import sys

import pytest


def test_installed_package_plans(tmp_path):
    build, cmake = os.environ.get("THROWKIT_BUILD_DIR"), os.environ.get("THROWKIT_CMAKE")
    if not build or not cmake:
        pytest.skip("THROWKIT_BUILD_DIR / THROWKIT_CMAKE not set (run through ctest)")
    prefix = tmp_path / "prefix"
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], check=True, capture_output=True,
                   timeout=300)
    site = prefix / "lib" / "python3" / "dist-packages"
    code = ("import throwkit; s = throwkit.Setup.from_config('panda_ball.yaml'); "
            "p = throwkit.Planner(s).plan(target=tuple(s.default_target)); "
            "print(throwkit.__file__); print(p.status.name); print(throwkit.plugins()[0]['library'])")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "THROWKIT_PLUGIN_PATH")}
    env["PYTHONPATH"] = str(site)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=str(tmp_path),
                       timeout=300)
    assert r.returncode == 0, r.stderr
    file, status, plugin = r.stdout.split()
    assert file.startswith(str(site)) and status == "ok" and plugin.startswith(str(prefix))
