"""Bad input never crashes: loader errors, wrong shapes and non-finite numbers raise
``ValueError`` (``LoadError``, ``ConfigError``) with the Rust message; a controller answers a
non-finite state with its safe torque and ``INPUT_FAULT``, as on the firmware."""
import numpy as np
import pytest

import taskspace as ts
from conftest import FIXTURES, PANDA


def test_loader_errors(tmp_path):
    with pytest.raises(ts.LoadError, match="not found"):
        ts.Model.from_urdf(str(tmp_path / "missing.urdf"), "x")
    with pytest.raises(ts.LoadError, match="nope"):
        ts.Model.from_urdf(PANDA[0], "nope")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='r'><link name='a'>")
    with pytest.raises(ts.LoadError):
        ts.Model.from_urdf(str(bad), "a")
    nan = tmp_path / "nan.json"
    text = open(f"{FIXTURES}/panda_public.json").read()
    nan.write_text(text.replace('"mass": ', '"mass": -', 1))
    with pytest.raises(ts.LoadError):
        ts.Model.from_json(str(nan))
    with pytest.raises(ts.LoadError, match="known"):
        ts.Model.builtin("nope")
    with pytest.raises(ValueError, match="locked"):
        ts.Model.from_urdf(PANDA[0], PANDA[1], locked=3)
    assert issubclass(ts.LoadError, ValueError) and issubclass(ts.ConfigError, ValueError)


def test_shapes_and_non_finite():
    m = ts.Model.from_urdf(*PANDA)
    z = np.zeros(7)
    with pytest.raises(ValueError, match=r"expected shape \(7,\), got \(6,\)"):
        m.rnea(np.zeros(6), z, z)
    with pytest.raises(ValueError, match="qd"):
        m.nle(z, "abc")
    with pytest.raises(ValueError):
        m.crba(np.zeros((7, 1)))
    for bad in (np.nan, np.inf):
        q = z.copy()
        q[3] = bad
        with pytest.raises(ValueError, match=r"q\[3\] is not finite"):
            m.aba(q, z, z)
        with pytest.raises(ValueError, match="not finite"):
            m.jacobian_f32(q.astype(np.float32))
    with pytest.raises(ValueError, match="positive"):
        ts.rollout(m, z, z, np.zeros((3, 7)), 0.0)
    with pytest.raises(ValueError, match=r"\(K, 7\)"):
        ts.rollout(m, z, z, np.zeros((3, 6)), 1e-3)
    assert np.allclose(m.rnea(list(z), tuple(z), z.astype(np.int64)), m.gravity(z))


def test_controller_errors_and_fault_path():
    m = ts.Model.from_urdf(*PANDA)
    q0 = np.zeros(7)
    cfg = ts.Config.high(m, q0)
    with pytest.raises(ValueError, match="1 to 8"):
        ts.Controller(9, 3, cfg)
    with pytest.raises(ValueError, match="m = 4"):
        ts.Controller(5, 4, cfg)
    cfg.acc.kp = -1.0
    with pytest.raises(ts.ConfigError):
        ts.Controller(5, 3, cfg)
    cfg.acc.kp = float("nan")
    with pytest.raises(ts.ConfigError):
        ts.Controller(5, 3, cfg)
    with pytest.raises(ValueError, match="gains"):
        ts.Config.from_dict(ts._native.default_config(m, q0, "medium"))
    ctl = ts.Controller(5, 6, ts.Config.high(m, q0))
    p, _ = m.fk(q0)
    small = ts.Model.from_urdf(PANDA[0], "panda_link4")
    with pytest.raises(ValueError, match="7 joints, the model 4"):
        ctl.tick(small, np.zeros(4), np.zeros(4), ts.Desired(p))
    q = q0.copy()
    q[0] = np.nan
    tau, status = ctl.tick(m, q, q0, ts.Desired(p))
    assert ts.Status(status) & ts.Status.INPUT_FAULT and np.all(np.isfinite(tau))
    tau, status = ctl.tick(m, q0, q0, ts.Desired(p, quat=[np.nan, 0, 0, 0]))
    assert ts.Status(status) & ts.Status.INPUT_FAULT
    with pytest.raises(ValueError):
        ts.Task(9)
    with pytest.raises(ValueError, match="no controller"):
        ts.simulate(9, 1, model="true", max_time=0.1)
    with pytest.raises(ValueError, match="robot"):
        ts.simulate(5, 1, robot="nope")
    with pytest.raises(ValueError, match="unknown model"):
        ts.simulate(5, 1, model="guess")
    with pytest.raises(ValueError, match="payload"):
        ts.simulate(5, 1, model="true", payload=-1.0)
    with pytest.raises(ValueError, match="max_time"):
        ts.simulate(5, 1, model="true", max_time=float("nan"))
