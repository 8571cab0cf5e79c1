"""The momentum observer (``taskspace.Observer``) against wrenches applied in MuJoCo 4.0.1.

MuJoCo's Panda (``examples/mujoco_panda.py``, rigid body only, semi-implicit Euler at 0.2
ms) holds its start posture at 500 Hz, the torques applied as ``qfrc_applied``: under a
stiff joint PD with the model's gravity (full torque at 0.2 rad, damping ratio 0.7 on the
diagonal of ``M``), so that the arm comes to rest under every wrench, and, for the two
smallest wrenches, under controller 5 (6 task rows, ``Config.high``), whose compliant hold
lets the arm turn away under the larger ones (up to 46 rad/s: the residual, a low-pass over
~0.1 s, then explains the torques of postures the arm has left). After 0.4 s a constant
wrench ``[f; n]`` (force at the end-effector origin, moment; world axes) is applied through
``xfrc_applied`` of the hand body, which acts at the body's centre of mass: ``[f, n + (p_ee
- x_com) x f]``. The observer sees only MuJoCo's ``q, qd`` and the applied torques (of the
period just ended); its wrench estimate must agree with the applied one within 5 % or 0.5 N
(0.05 N m for the moment) at every tick from the observer's settling time after the step (to
0.1 %: 140 ms; a pure force's moment estimate then needs no floor of its own) to the end of
the run.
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


class JointHold:
    """``tau = g(q) + Kp (Q0 - q) - Kd qd``, ``Kp = tau_max / 0.2 rad``,
    ``Kd = 1.4 sqrt(Kp M_ii(Q0))``."""

    def __init__(self, model):
        self.kp = model.limits["tau_max"] / 0.2
        self.kd = 1.4 * np.sqrt(self.kp * np.diag(model.crba(Q0)))

    def tick(self, model, q, qd, desired, dt):
        return model.gravity(q) + self.kp * (Q0 - q) - self.kd * qd, 0


def run(wrench, hold="pd"):
    """Worst force and moment errors (N, N m) of the estimate after settling, the arm held
    by the joint PD (``"pd"``) or controller 5 (``"c5"``)."""
    model = ts.Model.from_urdf(mujoco_panda.URDF, mujoco_panda.EE)
    ctl = JointHold(model) if hold == "pd" else ts.Controller(5, 6, ts.Config.high(model, Q0))
    p0, R0 = model.fk(Q0)
    desired = ts.Desired(p0, quat=quat_wxyz(R0))
    obs = ts.Observer(model, SERVO_DT)
    settle = obs.settling_time(0.001)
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


@pytest.mark.parametrize("hold,wrench", [("pd", w) for w in WRENCHES]
                         + [("c5", w) for w in WRENCHES[:2]])
def test_the_observer_estimates_the_wrench_applied_in_mujoco(hold, wrench):
    ef, en = run(wrench, hold)
    f, n = np.linalg.norm(wrench[:3]), np.linalg.norm(wrench[3:])
    pct = lambda e, x: f"{100 * e / x:.2f} %" if x > 0 else "of a zero moment"  # noqa: E731
    report(f"MuJoCo Panda ({hold}), wrench {wrench}: worst force error {ef:.4f} N "
           f"({pct(ef, f)}), moment {en:.4f} N m ({pct(en, n)})")
    assert ef <= max(0.05 * f, 0.5)
    assert en <= max(0.05 * n, 0.05)


def test_without_a_wrench_the_estimate_stays_near_zero():
    ef, en = run((0.0,) * 6, "c5")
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
