"""The momentum observer (``taskspace.Observer``) against wrenches applied in MuJoCo 4.0.1.

MuJoCo's Panda (``examples/mujoco_panda.py``, rigid body only, semi-implicit Euler at
0.2 ms) holds its start pose under controller 5 (6 task rows, ``Config.high``) at 500 Hz,
the torques applied as ``qfrc_applied``. After 0.4 s a constant wrench ``[f; n]`` (force at
the end-effector origin, moment; world axes) is applied through ``xfrc_applied`` of the hand
body, which acts at the body's centre of mass: ``[f, n + (p_ee - x_com) x f]``. The
observer sees only MuJoCo's ``q, qd`` and the applied torques (of the period just ended);
its wrench estimate must agree with the applied one within 5 % or 0.5 N (0.05 N m for the
moment) at every tick from the observer's settling time after the step (99 %, 94 ms) to the
end of the run.
"""
import mujoco
import numpy as np
import pytest

import mujoco_panda
import taskspace as ts
from conftest import report

Q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
SERVO_DT = 0.002
SUBSTEPS = 10
T_ON, T_END = 0.4, 1.0

WRENCHES = [
    (5.0, 0.0, 0.0, 0.0, 0.0, 1.0),
    (0.0, -10.0, 0.0, 2.0, 0.0, 0.0),
    (0.0, 0.0, -30.0, 0.0, 0.0, 0.0),
    (12.0, 8.0, -15.0, 0.0, -3.0, 1.5),
    (-20.0, 10.0, 18.0, 1.0, 2.0, -5.0),
]


def quat_wxyz(R):
    """Rotation matrix to a unit quaternion ``[w, x, y, z]`` (Shepperd's method)."""
    t = np.trace(R)
    if t > 0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    return np.array(q)


def run(wrench):
    """Worst force and moment errors (N, N m) of the estimate after settling."""
    model = ts.Model.from_urdf(mujoco_panda.URDF, mujoco_panda.EE)
    ctl = ts.Controller(5, 6, ts.Config.high(model, Q0))
    p0, R0 = model.fk(Q0)
    desired = ts.Desired(p0, quat=quat_wxyz(R0))
    obs = ts.Observer(model, SERVO_DT)
    settle = obs.settling_time(0.01)
    m, d = mujoco_panda.panda(SERVO_DT / SUBSTEPS)
    hand = m.nbody - 1
    d.qpos[:] = Q0
    mujoco.mj_forward(m, d)
    w = np.array(wrench, dtype=float)
    tau = np.zeros(7)
    worst_f = worst_n = 0.0
    for k in range(int(round(T_END / SERVO_DT))):
        t = k * SERVO_DT
        obs.update(model, d.qpos, d.qvel, tau)
        if t >= T_ON + settle + SERVO_DT:
            est = obs.wrench(model, d.qpos)
            worst_f = max(worst_f, np.linalg.norm(est[:3] - w[:3]))
            worst_n = max(worst_n, np.linalg.norm(est[3:] - w[3:]))
        tau, _ = ctl.tick(model, d.qpos, d.qvel, desired, SERVO_DT)
        d.qfrc_applied[:] = tau
        on = t >= T_ON
        for _ in range(SUBSTEPS):
            if on:
                p_ee = model.fk(d.qpos)[0]
                r = p_ee - d.xipos[hand]
                d.xfrc_applied[hand, :3] = w[:3]
                d.xfrc_applied[hand, 3:] = w[3:] + np.cross(r, w[:3])
            mujoco.mj_step(m, d)
    return worst_f, worst_n


@pytest.mark.parametrize("wrench", WRENCHES)
def test_the_observer_estimates_the_wrench_applied_in_mujoco(wrench):
    ef, en = run(wrench)
    f, n = np.linalg.norm(wrench[:3]), np.linalg.norm(wrench[3:])
    report(f"MuJoCo Panda, wrench {wrench}: worst force error {ef:.4f} N "
           f"({100 * ef / max(f, 1e-12):.2f} %), moment {en:.4f} N m "
           f"({100 * en / max(n, 1e-12):.2f} %)")
    assert ef <= max(0.05 * f, 0.5)
    assert en <= max(0.05 * n, 0.05)


def test_without_a_wrench_the_estimate_stays_near_zero():
    ef, en = run((0.0,) * 6)
    report(f"MuJoCo Panda, no wrench: worst |f| {ef:.4f} N, |n| {en:.4f} N m")
    assert ef < 0.5 and en < 0.05


def test_bad_observer_gains_are_refused():
    model = ts.Model.from_urdf(mujoco_panda.URDF, mujoco_panda.EE)
    with pytest.raises(ValueError, match="gains refused"):
        ts.Observer(model, 0.002, bandwidth_hz=-1.0)
    with pytest.raises(ValueError, match="gains refused"):
        ts.Observer(model, 0.0)
    with pytest.raises(ValueError, match="expected 1 or 7"):
        ts.Observer(model, 0.002, bandwidth_hz=[5.0, 5.0])
    obs = ts.Observer(model, 0.002, bandwidth_hz=[5.0] * 7)
    assert np.allclose(obs.gain, 2 * np.pi * 5.0)
    with pytest.raises(ValueError, match="not finite"):
        obs.update(model, Q0, np.full(7, np.nan), np.zeros(7))
