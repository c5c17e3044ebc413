"""Rigid-body dynamics of the 54-joint model on NumPy arrays, for cross-checks.

Each function takes per-joint arrays of shape (54,) or (n, 54) (paper joint order 1..54;
q in rad, v in rad/s, a in rad/s², tau in N·m) and returns one result per row. The model is
the plain rigid-body tree of ``halfstep dynamics`` and the URDF export, or a scenario's model
(actuator armature included) with ``scenario=``.
"""

from ._halfstep import aba, com, crba, rnea, zmp

__all__ = ["rnea", "aba", "crba", "com", "zmp"]
