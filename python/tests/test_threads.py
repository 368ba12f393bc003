"""The GIL is released while the library works (setup, BRT build, planning), and Python flight
models are flown from the library's calls without deadlock, also from several Python threads."""
import sys
import threading
import time

import numpy as np
import pytest

import throwkit
import py_models


class Counter:
    """A Python thread counting while it can get the GIL; it sleeps 10 us between counts so that
    it hands the GIL back. With a long switch interval the main thread never hands the GIL over
    by itself: the counter advances during a call only if the call releases the GIL."""

    def __enter__(self):
        self.n, self.stop = 0, False
        self.old = sys.getswitchinterval()
        sys.setswitchinterval(30.0)
        self.t = threading.Thread(target=self.run)
        self.t.start()
        return self

    def run(self):
        while not self.stop:
            self.n += 1
            time.sleep(1e-5)

    def __exit__(self, *exc):
        self.stop = True
        self.t.join()
        sys.setswitchinterval(self.old)


def counts_during(f):
    with Counter() as c:
        time.sleep(0.01)  # the counter is running
        before = c.n
        f()
        during = c.n - before
    return during


def test_counter_does_not_advance_while_python_holds_the_gil():
    """The test's own control: a pure-Python busy loop of 0.2 s lets the counter advance little."""
    def busy():
        end = time.perf_counter() + 0.2
        while time.perf_counter() < end:
            pass
    assert counts_during(busy) <= 2


def test_gil_released_while_building_a_brt_and_planning(setup, planner):
    assert counts_during(lambda: throwkit.build_brt(setup, cache=False)) > 20
    assert counts_during(lambda: [planner.plan(target=(0.8 + 0.02 * k, 0.3, -0.2)) for k in range(20)]) > 5


def test_gil_released_while_making_a_setup(small_brt_config):
    assert counts_during(lambda: throwkit.Setup.from_config(small_brt_config)) > 5


def test_python_model_from_several_threads(small_brt_config):
    """Two Python threads plan with a Python flight model at once (each its own Planner over one
    Setup, as the C++ API requires); the results equal the single-threaded ones."""
    py_models.register_all()
    setup = throwkit.Setup.from_config(small_brt_config, flight="flight/py_drag")
    targets = [(0.9, 0.3, -0.2), (1.0, -0.2, -0.2)]
    ref = [throwkit.Planner(setup).plan(target=t).q for t in targets]
    results, errors = {}, []

    def work(k):
        try:
            pl = throwkit.Planner(setup)
            results[k] = [pl.plan(target=t).q for t in targets]
        except Exception as e:  # noqa: BLE001 (reported below)
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not any(t.is_alive() for t in threads), "deadlock: a planning thread did not finish"
    assert not errors, errors
    for k in range(2):
        for a, b in zip(results[k], ref):
            np.testing.assert_array_equal(a, b)


def test_simulation_arrays_survive_their_result(setup, planner):
    import gc
    p = planner.plan(target=tuple(setup.default_target))
    r = throwkit.simulate(setup, p, trials=3, seed=2)
    landing, ok = r.landing, r.ok
    ref_l, ref_ok = landing.copy(), ok.copy()
    del r, p
    gc.collect()
    junk = [throwkit.simulate(setup, planner.plan(target=tuple(setup.default_target)), trials=3, seed=5).landing
            for _ in range(2)]
    assert junk
    np.testing.assert_array_equal(landing, ref_l)
    np.testing.assert_array_equal(ok, ref_ok)
