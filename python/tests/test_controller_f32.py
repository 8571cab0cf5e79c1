"""The controllers in ``float32``, the firmware's precision: every controller at both task
dimensions on the Panda gives ``float32`` torques within single-precision rounding of the
``float64`` controller's on the same inputs, along 50 ticks of a moving reference (so the
filters and the reference integrator are exercised too), and is a computation of its own
(not the ``float64`` result rounded)."""
import numpy as np
import pytest

import taskspace as ts
from conftest import PANDA, report

Q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


@pytest.mark.parametrize("m", [3, 6])
@pytest.mark.parametrize("kind", range(1, 9))
def test_float32_follows_float64(kind, m):
    model = ts.Model.from_urdf(*PANDA)
    cfg = ts.Config.high(model, Q0)
    c64, c32 = ts.Controller(kind, m, cfg), ts.Controller(kind, m, cfg, "float32")
    assert (c64.dtype, c32.dtype) == ("float64", "float32")
    p0, _ = model.fk(Q0)
    rng = np.random.default_rng(kind * 10 + m)
    worst, differs = 0.0, False
    for k in range(50):
        q = Q0 + 0.01 * np.sin(0.1 * k + np.arange(7))
        qd = 0.05 * rng.standard_normal(7)
        desired = ts.Desired(p0 + [0.0, 0.0, 0.001 * k], p_dot=[0.0, 0.0, 0.5])
        t64, s64 = c64.tick(model, q, qd, desired)
        t32, s32 = c32.tick(model, q, qd, desired)
        assert t32.dtype == np.float32 and t64.dtype == np.float64 and s32 == s64
        scale = max(1.0, float(np.max(np.abs(t64))))
        worst = max(worst, float(np.max(np.abs(t32 - t64))) / scale)
        differs |= not np.array_equal(t32, t64.astype(np.float32))
    report(f"controller {kind}, m = {m}: float32 vs float64 torque, worst {worst:.1e} of the "
           f"largest torque")
    assert worst < 1e-3 and differs
