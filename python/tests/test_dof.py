"""Any DOF the loaders accept (1 to 7 here): the Panda cut at each link, and a few locked
joints, against Pinocchio on random states; ABA inverts RNEA at every size."""
import numpy as np
import pinocchio as pin
import pytest

import taskspace as ts
from conftest import PANDA


@pytest.mark.parametrize("n", range(1, 8))
def test_every_dof_against_pinocchio(n):
    urdf = PANDA[0]
    ee = f"panda_link{n}"
    m = ts.Model.from_urdf(urdf, ee)
    assert m.dof == n and len(m.joint_names) == n
    full = pin.buildModelFromUrdf(urdf)
    lock = [full.getJointId(f"panda_joint{k}") for k in range(n + 1, 8)]
    lock += [full.getJointId(f"panda_finger_joint{k}") for k in (1, 2)]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    data = model.createData()
    rng = np.random.default_rng(n)
    for _ in range(10):
        q, v, a = rng.uniform(-1, 1, n), rng.uniform(-2, 2, n), rng.uniform(-2, 2, n)
        assert np.allclose(m.rnea(q, v, a), pin.rnea(model, data, q, v, a), rtol=0, atol=1e-10)
        M = pin.crba(model, data, q)
        assert np.allclose(m.crba(q), np.triu(M) + np.triu(M, 1).T, rtol=0, atol=1e-10)
        tau = m.rnea(q, v, a)
        assert np.allclose(m.aba(q, v, tau), a, rtol=0, atol=1e-9)
        J = pin.computeFrameJacobian(model, data, q, model.getFrameId(ee),
                                     pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        J = np.reshape(J, (6, n))  # eigenpy returns a 6-vector when n = 1
        assert m.jacobian(q).shape == (6, n) and np.allclose(m.jacobian(q), J, atol=1e-12)


def test_locked_joints():
    fingers = {"panda_finger_joint1": 0.04, "panda_finger_joint2": 0.04}
    opened = ts.Model.from_urdf(*PANDA, locked=fingers)
    closed = ts.Model.from_urdf(*PANDA)
    assert opened.dof == closed.dof == 7
    q = np.linspace(-0.5, 0.5, 7)
    full = pin.buildModelFromUrdf(PANDA[0])
    qf = pin.neutral(full)
    for name, x in fingers.items():
        qf[full.joints[full.getJointId(name)].idx_q] = x
    ids = [full.getJointId(n) for n in fingers]
    model = pin.buildReducedModel(full, ids, qf)
    M = pin.crba(model, model.createData(), q)
    assert np.allclose(opened.crba(q), np.triu(M) + np.triu(M, 1).T, rtol=0, atol=1e-12)
    assert not np.allclose(opened.crba(q), closed.crba(q), rtol=0, atol=1e-6)
    assert ts.Model.from_urdf(*PANDA, locked=list(fingers)).dof == 7
    with pytest.raises(ts.LoadError, match="on the chain"):
        ts.Model.from_urdf(*PANDA, locked={"panda_joint7": 0.5})
