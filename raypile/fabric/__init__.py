"""Fabric: which medium holds where in a pile (construction histories and fabric maps)."""

from .history import History, NonlinearHistory
from .maps import FabricMap

__all__ = ["History", "NonlinearHistory", "FabricMap"]
