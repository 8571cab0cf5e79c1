"""taskspace: rigid-body dynamics, the eight task-space controllers and the emulated
hydraulic arm of the ``taskspace`` Rust crates, from Python.

- :class:`Model`: a robot from URDF (``Model.from_urdf(path, ee, locked=None)``), the JSON
  model format (``Model.from_json``) or the built-in list (``Model.builtin("panda")``), with
  ``rnea, nle, gravity, crba, aba, jacobian, fk, jdot_qd, compute_all`` on NumPy arrays
  (``float64``; ``*_f32`` in ``float32``), 1 to 7 joints.
- :class:`Controller` (``kind`` 1-8, ``m`` 3 or 6, a :class:`Config`, ``dtype`` ``"float64"``
  or ``"float32"``), ``tick(model, q, qd, desired) -> (tau, status)`` with a :class:`Desired` task state; :class:`Status` decodes
  the bits.
- :class:`Observer` (``model, dt, bandwidth_hz=None, viscous=False``): the
  generalised-momentum observer of the external joint torques, ``update(model, q, qd, tau)
  -> residual`` once per period with the torque of the period just ended, and
  ``wrench(model, q) -> [f; n]`` at the end effector. Not part of any controller.
- :func:`motion_plan` (start, target ``[p, v, a]`` and limits ``[v_max, a_max, j_max]`` per
  axis): the jerk-limited, time-synchronised motion of ``taskspace-motion``, sampled.
- The emulator: :func:`simulate` (one run, the per-tick log as arrays), :func:`paper` (the
  benchmark grid and its tables), :class:`Task` (the benchmark references), :func:`rollout`
  (the plant's rigid-body step), :func:`hydraulic_one_link` (the hydraulic actuator
  on a one-link arm, as compared with Exudyn). ``simulate`` and ``paper`` release the GIL and run on the
  built-in arm or, with ``robot=PATH, ee=FRAME`` (and ``actuators``, ``start``, as the
  command line's ``--robot``), on a 6- or 7-joint arm of one's own.

Conventions: SI units; Jacobians and ``jdot_qd`` rows ``[linear; angular]`` in world axes
at the end-effector origin; quaternions ``[w, x, y, z]``. Errors are :class:`ValueError`
(subclasses :class:`LoadError`, :class:`ConfigError`) with the Rust message.

Robot files are read within the loaders' limits (``rbd_dynamics::io::limits``), and a file
beyond them raises :class:`LoadError` at once, naming the limit, before it is parsed: at most
8 MiB; URDF elements nested at most 32 deep, names, attribute values and text runs of at most
4 KiB, at most 64 attributes per element, 65,536 elements, 1024 links and 1024 joints, no
document type declaration (so no entity expansion); a JSON model of at most 1024 joints with
names of at most 4 KiB. A hostile file (deep nesting, a huge attribute, a chain of 100,000
links, the billion laughs) never crashes the interpreter.
"""
from enum import IntFlag

from . import _native
from ._native import (
    MAX_DOF,
    ConfigError,
    Controller,
    Desired,
    LoadError,
    Model,
    Observer,
    Task,
    TaskPath,
    hydraulic_one_link,
    paper,
    rollout,
    motion_plan,
    simulate,
)
from .config import AccelGains, Config, Damping, JointGains, NullSpace, VelocityGains


#: Status bits of a controller tick (``taskspace_control::Status``), e.g. ``Status(bits)``.
Status = IntFlag("Status", _native.STATUS_BITS)

__all__ = [
    "MAX_DOF", "AccelGains", "Config", "ConfigError", "Controller", "Damping", "Desired",
    "JointGains", "LoadError", "Model", "NullSpace", "Observer", "Status", "Task", "TaskPath",
    "VelocityGains", "hydraulic_one_link", "motion_plan", "paper", "rollout", "simulate",
]
