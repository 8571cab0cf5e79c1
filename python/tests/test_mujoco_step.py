"""The emulator's rigid-body step (``taskspace.rollout``: ABA + semi-implicit Euler, the
plant of ``taskspace-sim`` with actuators and friction off) against MuJoCo 4.0.1's
``mj_step`` on the same Panda (``examples/mujoco_panda.py``: the URDF through MuJoCo's
importer, rigid body only, ``mjINT_EULER``), the same torque sequence, the same step.

2 s at 5 kHz (10,000 steps) from a fixed start, the torques of a smooth joint motion of
0.3-0.5 rad per joint (computed in advance, not feedback). Both integrate ``qd += dt qdd; q += dt qd``; the joint trajectories must agree
within 1e-8 rad at every step.
"""
import mujoco
import numpy as np

import mujoco_panda
import taskspace as ts
from conftest import report

DT = 2e-4
STEPS = 10_000
Q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


def torques(model):
    """Inverse dynamics (RNEA) of a smooth reference ``Q0 + A sin(2 pi f t)``, at every step:
    open loop, so the arm moves about that far while both simulators integrate freely."""
    t = np.arange(STEPS)[:, None] * DT
    amp = np.array([0.4, 0.3, 0.4, 0.3, 0.5, 0.4, 0.5])
    w = 2 * np.pi * np.array([0.7, 0.5, 0.9, 0.6, 1.3, 1.1, 1.7])
    q, qd, qdd = Q0 + amp * np.sin(w * t), amp * w * np.cos(w * t), -amp * w**2 * np.sin(w * t)
    return np.array([model.rnea(q[k], qd[k], qdd[k]) for k in range(STEPS)])


def test_rigid_body_step_matches_mujoco():
    model = ts.Model.from_urdf(mujoco_panda.URDF, mujoco_panda.EE)
    tau = torques(model)
    qd0 = np.array([0.4, 0.3, 0.4, 0.3, 0.5, 0.4, 0.5]) * 2 * np.pi * np.array(
        [0.7, 0.5, 0.9, 0.6, 1.3, 1.1, 1.7])
    q_ours, qd_ours = ts.rollout(model, Q0, qd0, tau, DT)

    m, d = mujoco_panda.panda(DT)
    d.qpos[:] = Q0
    d.qvel[:] = qd0
    q_mj = np.empty((STEPS + 1, 7))
    q_mj[0] = d.qpos
    for k in range(STEPS):
        d.qfrc_applied[:] = tau[k]
        mujoco.mj_step(m, d)
        q_mj[k + 1] = d.qpos

    diff = np.abs(q_ours - q_mj).max()
    travel = np.abs(q_mj - Q0).max()
    report(f"rollout vs MuJoCo mj_step (Euler, {DT} s, {STEPS} steps = 2 s, Panda): max |q diff| "
           f"{diff:.2e} rad; largest joint excursion {travel:.2f} rad")
    assert q_ours.shape == (STEPS + 1, 7) and qd_ours.shape == (STEPS + 1, 7)
    assert travel > 0.3, "the torque sequence should move the arm"
    assert diff < 1e-8
