"""Finite-volume marches in depth of the stress equations (no rays): the plane march of
any pile and fabric map, and the axisymmetric march of cones.
"""

from .axisym import AxisymDomain, AxisymMarch, ConeMarchResult, march_axisym, march_cone
from .plane import MarchResult, march

__all__ = [
    "MarchResult",
    "march",
    "AxisymDomain",
    "AxisymMarch",
    "ConeMarchResult",
    "march_axisym",
    "march_cone",
]
