"""The emulator from Python: ``simulate`` returns the per-tick log as arrays and is
deterministic; two threads running experiments at once (the GIL is released) give exactly
the sequential results; ``paper`` reproduces ``results/tables.md`` byte for byte."""
import os
import sys
import threading
import time

import numpy as np
import pytest

import taskspace as ts
from conftest import FIXTURES, PANDA, REPO, report

RUN = dict(task=1, seed=2, max_time=5.0)


def same(a, b):
    assert a.keys() == b.keys()
    for k in a:
        if isinstance(a[k], np.ndarray):
            assert np.array_equal(a[k], b[k]), k
        else:
            assert a[k] == b[k], k


def test_simulate_log(ident_out):
    r = ts.simulate(5, out=ident_out, **RUN)
    n = len(r["t"])
    assert n == int(round((1.0 + 5.0) * 500))
    for k in ("p_d", "p"):
        assert r[k].shape == (n, 3)
    for k in ("q", "q_meas", "qd_est", "tau_cmd", "tau_act", "tau_meas"):
        assert r[k].shape == (n, 7) and r[k].dtype == np.float64
    assert r["status"].dtype == np.uint16 and r["state"].dtype == np.uint8
    assert np.allclose(r["e_p"], np.linalg.norm(r["p_d"] - r["p"], axis=1))
    assert r["diverged"] is None and 0 < r["rms_position"] < 0.05
    same(r, ts.simulate(5, out=ident_out, **RUN))
    other = ts.simulate(5, out=ident_out, task=1, seed=3, max_time=5.0)
    assert not np.array_equal(r["q_meas"], other["q_meas"])


def test_threads_run_in_parallel_and_match_sequential(ident_out):
    jobs = [dict(controller=c, model="identified", out=ident_out, **RUN) for c in (1, 5)]
    ts.simulate(**jobs[0])  # identify once, outside the threads
    sequential = [ts.simulate(**j) for j in jobs]
    results = [None, None]
    spans = [None, None]
    barrier = threading.Barrier(2)

    def work(i):
        barrier.wait()
        start = time.perf_counter()
        results[i] = ts.simulate(**jobs[i])
        spans[i] = (start, time.perf_counter())

    # With no forced switches a thread gives up the GIL only where it blocks or the native
    # code releases it: were it held through `simulate`, one thread's call would end before
    # the other's began; released, the second call starts while the first is still inside.
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e6)
    try:
        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=300)
    finally:
        sys.setswitchinterval(interval)
    assert all(not t.is_alive() for t in threads)
    (a0, a1), (b0, b1) = spans
    assert a0 < b1 and b0 < a1, f"the two calls did not overlap: {spans}"
    for seq, par in zip(sequential, results):
        same(seq, par)


def test_paper_reproduces_the_committed_tables(ident_out):
    out = ts.paper(jobs=2, out=ident_out)
    committed = open(os.path.join(REPO, "results", "tables.md")).read()
    committed_csv = open(os.path.join(REPO, "results", "runs.csv")).read()
    report(f"paper from Python: {len(out['runs'])} runs, tables.md and runs.csv "
           f"{'identical to' if out['tables'] == committed else 'DIFFERENT from'} results/")
    assert len(out["runs"]) == 8 * 8 * 3
    assert out["runs_csv"] == committed_csv
    assert out["tables"] == committed


def test_paper_on_the_panda_reproduces_its_committed_tables():
    urdf, ee = PANDA
    out = ts.paper(tasks=[1, 7], robot=urdf, ee=ee, jobs=2)
    folder = os.path.join(REPO, "results", "arms", "panda")
    committed = open(os.path.join(folder, "tables.md")).read()
    committed_csv = open(os.path.join(folder, "runs.csv")).read()
    assert len(out["runs"]) == 8 * 2 * 3
    assert out["runs_csv"] == committed_csv
    assert out["tables"] == committed


def test_simulate_on_a_six_joint_arm():
    urdf = os.path.join(FIXTURES, "testarm6.urdf")
    r = ts.simulate(5, 7, robot=urdf, ee="tool", noiseless=True, frictionless=True, max_time=3.0)
    assert r["q"].shape == (len(r["t"]), 6) and r["tau_cmd"].shape[1] == 6
    assert r["diverged"] is None and r["rms_position"] < 0.01
    assert r["rms_orientation"] is not None


def test_robot_arguments_are_checked():
    urdf, ee = PANDA
    with pytest.raises(ts.LoadError, match="missing.urdf"):
        ts.simulate(5, 1, robot=os.path.join(FIXTURES, "missing.urdf"), ee=ee)
    with pytest.raises(ts.LoadError, match="nope"):
        ts.simulate(5, 1, robot=urdf, ee="nope")
    with pytest.raises(ValueError, match="--actuators pneumatic"):
        ts.simulate(5, 1, robot=urdf, ee=ee, actuators="pneumatic")
    with pytest.raises(ValueError, match="built-in arm"):
        ts.simulate(5, 1, ee=ee)
    with pytest.raises(ValueError, match="identification"):
        ts.simulate(5, 1, robot=urdf, ee=ee, model="identified:ols")
    with pytest.raises(ValueError, match="start"):
        ts.simulate(5, 1, robot=urdf, ee=ee, start="0,0,0")


def test_task_references():
    m = ts.Model.builtin("panda")
    q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    t = ts.Task(1)
    path = t.path(m, q0)
    p0, _ = m.fk(q0)
    assert np.allclose(path.desired(-1.0).p, p0) and np.allclose(path.desired(0.0).p, p0)
    ps = np.array([path.desired(tp).p for tp in np.linspace(0, t.duration, 400)])
    assert 0.1 < np.ptp(ps[:, 2]) < 0.3
    assert (t.m, t.gains, ts.Task(7).m, ts.Task(5).gains) == (3, "high", 6, "low")
