"""Every quantity of ``taskspace.Model`` against Pinocchio's Python bindings (``pin``) on 100
random states of the Panda and the iiwa, models from the URDFs in ``tests/fixtures``.

States: q uniform within the joint limits, qd, qdd, tau uniform in [-2, 2] (seeded).
Pinocchio side: ``buildModelFromUrdf``, the Panda's fingers locked at 0
(``buildReducedModel``), the end-effector frame's placement, ``LOCAL_WORLD_ALIGNED``
Jacobian and classical acceleration. Tolerance per entry ``|x - ref| <= tol max(1, |ref|)``,
``tol = 1e-10`` in float64 and ``1e-4`` in float32.
"""
import numpy as np
import pinocchio as pin
import pytest

import taskspace as ts
from conftest import IIWA, PANDA, report

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def pin_model(urdf, ee):
    full = pin.buildModelFromUrdf(urdf)
    lock = [full.getJointId(n) for n in ("panda_finger_joint1", "panda_finger_joint2")
            if full.existJointName(n)]
    model = pin.buildReducedModel(full, lock, pin.neutral(full)) if lock else full
    return model, model.getFrameId(ee)


def reference(model, data, fid, q, v, a, tau):
    out = {}
    out["rnea"] = pin.rnea(model, data, q, v, a).copy()
    out["nle"] = pin.nonLinearEffects(model, data, q, v).copy()
    out["gravity"] = pin.computeGeneralizedGravity(model, data, q).copy()
    M = pin.crba(model, data, q)
    out["crba"] = np.triu(M) + np.triu(M, 1).T
    out["aba"] = pin.aba(model, data, q, v, tau).copy()
    pin.forwardKinematics(model, data, q, v, 0 * v)
    pin.updateFramePlacements(model, data)
    out["p"] = data.oMf[fid].translation.copy()
    out["R"] = data.oMf[fid].rotation.copy()
    out["jacobian"] = pin.computeFrameJacobian(model, data, q, fid, LWA).copy()
    acc = pin.getFrameClassicalAcceleration(model, data, fid, LWA)
    out["jdot_qd"] = np.concatenate([acc.linear, acc.angular])
    return out


def ours(m, q, v, a, tau, f32=False):
    s = "_f32" if f32 else ""
    cast = (lambda x: x.astype(np.float32)) if f32 else (lambda x: x)
    q, v, a, tau = map(cast, (q, v, a, tau))
    p, R = getattr(m, "fk" + s)(q)
    out = {name: getattr(m, name + s)(*args) for name, args in (
        ("rnea", (q, v, a)), ("nle", (q, v)), ("gravity", (q,)), ("crba", (q,)),
        ("aba", (q, v, tau)), ("jacobian", (q,)), ("jdot_qd", (q, v)))}
    out["p"], out["R"] = p, R
    all_ = getattr(m, "compute_all" + s)(q, v)
    for k, ref in (("M", "crba"), ("nle", "nle"), ("J", "jacobian"), ("jdot_qd", "jdot_qd"),
                   ("p", "p"), ("R", "R")):
        out["compute_all " + k] = all_[k]
        out.setdefault("_pairs", []).append(("compute_all " + k, ref))
    return out


def states(model, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    for _ in range(n):
        yield (rng.uniform(lo, hi), rng.uniform(-2, 2, model.nv), rng.uniform(-2, 2, model.nv),
               rng.uniform(-2, 2, model.nv))


@pytest.mark.parametrize("robot", [PANDA, IIWA], ids=["panda", "iiwa"])
@pytest.mark.parametrize("f32,tol", [(False, 1e-10), (True, 1e-4)], ids=["f64", "f32"])
def test_matches_pinocchio_on_100_states(robot, f32, tol):
    urdf, ee = robot
    m = ts.Model.from_urdf(urdf, ee)
    model, fid = pin_model(urdf, ee)
    data = model.createData()
    assert m.dof == model.nv == 7
    worst = {}
    for q, v, a, tau in states(model, 100, seed=16):
        ref = reference(model, data, fid, q, v, a, tau)
        got = ours(m, q, v, a, tau, f32)
        pairs = [(k, k) for k in ref] + got.pop("_pairs")
        for k, r in pairs:
            x = np.asarray(got[k], dtype=np.float64)
            assert x.shape == ref[r].shape, (k, x.shape, ref[r].shape)
            assert got[k].dtype == (np.float32 if f32 else np.float64)
            err = float(np.max(np.abs(x - ref[r]) / np.maximum(1.0, np.abs(ref[r]))))
            worst[k] = max(worst.get(k, 0.0), err)
    name = "panda" if robot is PANDA else "iiwa"
    report(f"{name} {'f32' if f32 else 'f64'} vs pinocchio, worst per quantity: "
           + ", ".join(f"{k} {e:.1e}" for k, e in worst.items()))
    bad = {k: e for k, e in worst.items() if not e <= tol}
    assert not bad, bad


def test_urdf_and_json_models_agree():
    m_urdf = ts.Model.from_urdf(*PANDA)
    m_json = ts.Model.from_json(PANDA[0].replace("panda.urdf", "panda_public.json"))
    q = np.linspace(-1, 1, 7)
    assert np.allclose(m_urdf.crba(q), m_json.crba(q), rtol=0, atol=1e-12)
    assert m_json.joint_names == m_urdf.joint_names
