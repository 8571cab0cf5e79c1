"""Controller 5 (simplified acceleration-based, null-space torque) driving MuJoCo's Panda
from Python at 500 Hz on benchmark task 1 (the slow figure 8) and its RMS error.

Each servo tick (2 ms): read ``q, qd`` from MuJoCo, ``Controller.tick`` on the controller's
model (the same URDF, loaded by ``taskspace``), apply the torques as ``qfrc_applied`` for ten
MuJoCo steps of 0.2 ms (semi-implicit Euler). The arm first holds the start point for the
task's settle time, then follows the pattern, which lies in the vertical plane through the
start hand position; the RMS position error is taken over the task's window, as in the
emulator. No sensor noise, no delay, the exact model: the ideal case of the controller.

usage: python controller_in_mujoco.py [pattern_seconds]
"""
import sys

import mujoco
import numpy as np

import mujoco_panda
import taskspace as ts

Q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
SERVO_DT = 0.002
SUBSTEPS = 10


def run(controller=5, task=1, pattern_time=None, dtype="float64"):
    """``(rms_position_m, peak_position_m, statuses)`` of one closed-loop run in MuJoCo, the
    controller computing in ``dtype`` (``"float32"``: the firmware's precision)."""
    model = ts.Model.from_urdf(mujoco_panda.URDF, mujoco_panda.EE)
    t = ts.Task(task)
    path = t.path(model, Q0)
    cfg = ts.Config.high(model, Q0) if t.gains == "high" else ts.Config.low(model, Q0)
    ctl = ts.Controller(controller, t.m, cfg, dtype)
    m, d = mujoco_panda.panda(SERVO_DT / SUBSTEPS)
    d.qpos[:] = Q0
    w0, w1 = t.window
    end = t.duration if pattern_time is None else min(pattern_time, t.duration)
    ticks = int(round((t.settle_time + end) / SERVO_DT))
    sq, n, peak, seen = 0.0, 0, 0.0, set()
    for k in range(ticks):
        tp = k * SERVO_DT - t.settle_time
        desired = path.desired(tp)
        tau, status = ctl.tick(model, d.qpos, d.qvel, desired, SERVO_DT)
        seen.add(status)
        e = np.linalg.norm(desired.p - model.fk(d.qpos)[0])
        if tp >= 0:
            peak = max(peak, e)
        if w0 <= tp < w1:
            sq, n = sq + e * e, n + 1
        d.qfrc_applied[:] = tau  # float32 torques widen exactly to MuJoCo's float64
        for _ in range(SUBSTEPS):
            mujoco.mj_step(m, d)
    return (np.sqrt(sq / n) if n else float("nan")), peak, seen


if __name__ == "__main__":
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else None
    rms, peak, seen = run(pattern_time=seconds)
    print(f"controller 5, task 1 (slow figure 8) on MuJoCo's Panda at 500 Hz: "
          f"rms position error {rms * 1e3:.3f} mm, peak {peak * 1e3:.3f} mm, "
          f"status bits seen {sorted(seen)}")
