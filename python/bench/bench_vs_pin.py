"""Per-call time from Python of ``taskspace.Model`` against Pinocchio's Python bindings
(``pin``) on the Panda: rnea, crba, aba, jacobian, in one interleaved run.

What is timed: a Python ``for`` loop of ``CALLS`` calls with the same float64 NumPy inputs
(a random state within the limits), boundary conversion included, read with
``time.perf_counter_ns``; the per-call time is the loop time / ``CALLS``. Rounds alternate
ours and Pinocchio's for each algorithm (ABAB...), so machine load hits both alike; the
figure is the median over the rounds, and the ratio ours / pin of the medians.

Pinocchio calls: ``pin.rnea(model, data, q, v, a)``, ``pin.crba(model, data, q)`` (upper
triangle; ours returns the full matrix), ``pin.aba(model, data, q, v, tau)``, and
``pin.computeFrameJacobian(model, data, q, frame, LOCAL_WORLD_ALIGNED)`` (kinematics plus the
frame Jacobian, as ``Model.jacobian``). Both copy nothing else.

usage: python bench_vs_pin.py [rounds] [calls]
"""
import os
import statistics
import sys
import time
from importlib.metadata import version

import numpy as np
import pinocchio as pin

import taskspace as ts

HERE = os.path.dirname(os.path.abspath(__file__))
URDF = os.path.join(HERE, "..", "..", "tests", "fixtures", "panda.urdf")
EE = "panda_hand_tcp"


def per_call(f, args, calls):
    t0 = time.perf_counter_ns()
    for _ in range(calls):
        f(*args)
    return (time.perf_counter_ns() - t0) / calls


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 9
    calls = int(sys.argv[2]) if len(sys.argv) > 2 else 20000
    ours = ts.Model.from_urdf(URDF, EE)
    full = pin.buildModelFromUrdf(URDF)
    fingers = [full.getJointId(n) for n in ("panda_finger_joint1", "panda_finger_joint2")]
    model = pin.buildReducedModel(full, fingers, pin.neutral(full))
    data = model.createData()
    frame = model.getFrameId(EE)
    lwa = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    rng = np.random.default_rng(1)
    q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
    v, a, tau = (rng.uniform(-2, 2, 7) for _ in range(3))
    cases = {
        "rnea": ((ours.rnea, (q, v, a)), (pin.rnea, (model, data, q, v, a))),
        "crba": ((ours.crba, (q,)), (pin.crba, (model, data, q))),
        "aba": ((ours.aba, (q, v, tau)), (pin.aba, (model, data, q, v, tau))),
        "jacobian": ((ours.jacobian, (q,)),
                     (pin.computeFrameJacobian, (model, data, q, frame, lwa))),
    }
    print(f"# Panda, {rounds} interleaved rounds x {calls} calls, median ns per call "
          f"(taskspace {version('taskspace')}, pin {pin.__version__})")
    print(f"{'call':10s} {'taskspace':>10s} {'pin':>10s} {'ratio':>7s}")
    for name, ((f1, a1), (f2, a2)) in cases.items():
        per_call(f1, a1, calls // 10)
        per_call(f2, a2, calls // 10)
        t1, t2 = [], []
        for _ in range(rounds):
            t1.append(per_call(f1, a1, calls))
            t2.append(per_call(f2, a2, calls))
        m1, m2 = statistics.median(t1), statistics.median(t2)
        print(f"{name:10s} {m1:10.0f} {m2:10.0f} {m1 / m2:7.2f}")


if __name__ == "__main__":
    main()
