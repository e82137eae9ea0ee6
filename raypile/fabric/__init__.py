"""Fabric: which medium holds where in a pile (construction histories and fabric maps)."""

from .history import History, NonlinearHistory
from .maps import FabricMap

__all__ = ["History", "NonlinearHistory", "FabricMap"]


def __getattr__(name):
    # the other public names raypile 0.2's module ``raypile.fabric`` had
    import importlib

    for module in ("raypile.fabric.maps", "raypile.fabric.history"):
        mod = importlib.import_module(module)
        if not name.startswith("__") and hasattr(mod, name):
            return getattr(mod, name)
    raise AttributeError(f"module 'raypile.fabric' has no attribute {name!r}")
