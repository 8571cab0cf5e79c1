"""Controller configuration as dataclasses (the fields of ``taskspace_control::Config``).

Build one with :meth:`Config.high` / :meth:`Config.low` (SPEC sec. 7 defaults for a model
and rest posture), change fields freely, and pass it to :class:`taskspace.Controller`,
which validates it (:class:`taskspace.ConfigError` on a non-finite value or negative gain).
Vectors are ``(N,)`` NumPy arrays; units are those of the Rust docs (gains in 1/s, 1/s^2).
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Dict, Optional

import numpy as np

from . import _native


@dataclass
class VelocityGains:
    """Task gains of controllers 1, 2: ``K_p`` (1/s), ``K_o`` (1/s)."""

    kp: float
    ko: float


@dataclass
class AccelGains:
    """Task gains of controllers 3-8: ``K_p`` (1/s^2), ``K_d`` (1/s), ``K_o``, ``K_w_o``."""

    kp: float
    kd: float
    ko: float
    kwo: float


@dataclass
class JointGains:
    """Per-joint gains ``K_qp``, ``K_qd``, the safe-torque damping ``K_safe`` and the servo's
    soft-limit stiffness ``klimit`` (N m/rad) and damping ``dlimit`` (N m s/rad), ``(N,)``."""

    kqp: np.ndarray
    kqd: np.ndarray
    ksafe: np.ndarray
    klimit: np.ndarray
    dlimit: np.ndarray


@dataclass
class NullSpace:
    """Null-space objective ``G = 1/2 (q - q_rest)^T K_w (q - q_rest)`` and its gains
    (``alpha_velocity``: controllers 1, 2's ``alpha``, derived from their joint loop)."""

    alpha: float
    alpha_velocity: float
    kw: np.ndarray
    q_rest: np.ndarray
    kn: float
    kqd: np.ndarray
    inertia: np.ndarray
    osc_inertia: np.ndarray
    kinematic_inertia: float


@dataclass
class Damping:
    """Pseudo-inverse damping: threshold ``eps`` on the smallest singular value, ``lambda_max``."""

    eps: float
    lambda_max: float


_PARTS = {"vel": VelocityGains, "acc": AccelGains, "hhs": AccelGains, "joint": JointGains,
          "null": NullSpace, "damping": Damping}


@dataclass
class Config:
    """Everything a controller needs besides the model (``taskspace_control::Config``)."""

    vel: VelocityGains
    acc: AccelGains
    hhs: AccelGains
    joint: JointGains
    null: NullSpace
    damping: Damping
    cutoff_hz: Optional[float] = None
    hhs_derivatives: str = "analytic"
    mass_check: str = "always"
    shortest_path: bool = True

    @classmethod
    def from_dict(cls, d: Dict[str, Any]) -> "Config":
        """The configuration from nested dicts (as :meth:`Controller.config_dict` returns)."""
        kw = {k: (_PARTS[k](**v) if k in _PARTS else v) for k, v in d.items()}
        return cls(**kw)

    @classmethod
    def high(cls, model: "_native.Model", q_rest: Any) -> "Config":
        """SPEC sec. 7 "high" gains for ``model`` around the rest posture ``q_rest``."""
        return cls.from_dict(_native.default_config(model, q_rest, "high"))

    @classmethod
    def low(cls, model: "_native.Model", q_rest: Any) -> "Config":
        """SPEC sec. 7 "low" gains for ``model`` around the rest posture ``q_rest``."""
        return cls.from_dict(_native.default_config(model, q_rest, "low"))

    def to_dict(self) -> Dict[str, Any]:
        """Nested dicts of the fields."""
        out: Dict[str, Any] = {}
        for f in fields(self):
            v = getattr(self, f.name)
            out[f.name] = {g.name: getattr(v, g.name) for g in fields(v)} if f.name in _PARTS else v
        return out
