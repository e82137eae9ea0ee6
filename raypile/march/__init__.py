"""Finite-volume marches in depth of the stress equations (no rays): the plane march of
any pile and fabric map, and the axisymmetric march of cones.
"""

from ..core.deprecation import forward_names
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

# the other public names raypile 0.2's module ``raypile.march`` had
__getattr__ = forward_names(__name__, ("raypile.march.plane", "raypile.march.axisym"))
