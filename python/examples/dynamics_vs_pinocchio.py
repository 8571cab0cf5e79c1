"""The Panda's dynamics from ``taskspace`` next to Pinocchio's (``pin``) on random states.

Loads ``tests/fixtures/panda.urdf`` into both (Pinocchio with the fingers locked at 0, as
``taskspace``'s loader does with joints off the chain) and prints the largest difference of
RNEA, CRBA, ABA, the end-effector Jacobian and ``Jdot qd``.

usage: python dynamics_vs_pinocchio.py [states]
"""
import sys

import numpy as np
import pinocchio as pin

import mujoco_panda
import taskspace as ts

states = int(sys.argv[1]) if len(sys.argv) > 1 else 20
model = ts.Model.from_urdf(mujoco_panda.URDF, "panda_hand_tcp")
full = pin.buildModelFromUrdf(mujoco_panda.URDF)
fingers = [full.getJointId(n) for n in mujoco_panda.FINGERS]
pmodel = pin.buildReducedModel(full, fingers, pin.neutral(full))
pdata = pmodel.createData()
frame = pmodel.getFrameId("panda_hand_tcp")
LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

rng = np.random.default_rng(0)
worst = dict.fromkeys(["rnea", "crba", "aba", "jacobian", "jdot_qd"], 0.0)
for _ in range(states):
    q = rng.uniform(pmodel.lowerPositionLimit, pmodel.upperPositionLimit)
    v, a, tau = (rng.uniform(-2, 2, 7) for _ in range(3))
    M = pin.crba(pmodel, pdata, q)
    pin.forwardKinematics(pmodel, pdata, q, v, 0 * v)
    acc = pin.getFrameClassicalAcceleration(pmodel, pdata, frame, LWA)
    pairs = {
        "rnea": (model.rnea(q, v, a), pin.rnea(pmodel, pdata, q, v, a)),
        "crba": (model.crba(q), np.triu(M) + np.triu(M, 1).T),
        "aba": (model.aba(q, v, tau), pin.aba(pmodel, pdata, q, v, tau)),
        "jacobian": (model.jacobian(q), pin.computeFrameJacobian(pmodel, pdata, q, frame, LWA)),
        "jdot_qd": (model.jdot_qd(q, v), np.concatenate([acc.linear, acc.angular])),
    }
    for k, (ours, theirs) in pairs.items():
        worst[k] = max(worst[k], float(np.abs(ours - theirs).max()))

print(f"Panda, {states} random states, largest |taskspace - pinocchio|:")
for k, e in worst.items():
    print(f"  {k:9s} {e:.2e}")
