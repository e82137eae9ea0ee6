"""Fabric: which medium holds where in a pile (construction histories and fabric maps)."""

from ..core.deprecation import forward_names
from .history import History, NonlinearHistory
from .maps import FabricMap

__all__ = ["History", "NonlinearHistory", "FabricMap"]

# the other public names raypile 0.2's module ``raypile.fabric`` had
__getattr__ = forward_names(__name__, ("raypile.fabric.maps", "raypile.fabric.history"))
