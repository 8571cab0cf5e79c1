"""Controller 5 in closed loop with MuJoCo as the plant, Python driving the loop at 500 Hz:
the slow figure 8 (task 1) on the Panda (``examples/controller_in_mujoco.py``).

Ideal case (exact model, no noise, no delay): the RMS position error over the task's window
must stay below 2 mm and the peak below 5 mm (0.49 mm and 1.2 mm when written), every tick
must be healthy, and without the controller (zero torque) the same loop must leave the path
by far, so the bound says something about the controller.
"""
import numpy as np

import controller_in_mujoco as loop
import taskspace as ts
from conftest import report


def test_controller_5_tracks_figure_8_in_mujoco():
    rms, peak, seen = loop.run(controller=5, task=1)
    report(f"controller 5, task 1, MuJoCo Panda at 500 Hz: rms {rms * 1e3:.3f} mm, "
           f"peak {peak * 1e3:.3f} mm")
    assert rms < 2e-3 and peak < 5e-3
    assert all(not ts.Status(s) & (ts.Status.MODEL_FAULT | ts.Status.INPUT_FAULT) for s in seen)


def test_the_float32_controller_tracks_as_well():
    rms, peak, seen = loop.run(controller=5, task=1, dtype="float32")
    report(f"controller 5 in float32, task 1, MuJoCo Panda at 500 Hz: rms {rms * 1e3:.3f} mm, "
           f"peak {peak * 1e3:.3f} mm")
    assert rms < 2e-3 and peak < 5e-3
    assert all(not ts.Status(s) & (ts.Status.MODEL_FAULT | ts.Status.INPUT_FAULT) for s in seen)


def test_the_bound_needs_the_controller():
    class Idle:
        """Stands in for the controller: gravity compensation at the start posture only."""

        def __init__(self, kind, m, cfg, dtype="float64"):
            self.model = ts.Model.from_urdf(loop.mujoco_panda.URDF, loop.mujoco_panda.EE)

        def tick(self, model, q, qd, desired, dt):
            return self.model.gravity(loop.Q0), 0

    real = ts.Controller
    try:
        ts.Controller = Idle
        rms, _, _ = loop.run(controller=5, task=1, pattern_time=6.0)
    finally:
        ts.Controller = real
    assert not np.isfinite(rms) or rms > 2e-2
