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


def __getattr__(name):
    # the other public names raypile 0.2's module ``raypile.march`` had
    import importlib

    for module in ("raypile.march.plane", "raypile.march.axisym"):
        mod = importlib.import_module(module)
        if not name.startswith("__") and hasattr(mod, name):
            return getattr(mod, name)
    raise AttributeError(f"module 'raypile.march' has no attribute {name!r}")
