"""Solvers behind one interface: :class:`Solver`, its registry and the ``method=``
vocabulary (``"auto"``, ``"rays"``, ``"march"``, ``"rsf"``), in the manner of scipy's
``solve_ivp`` and ``OdeSolver``. See :mod:`raypile.solvers.base`.
"""

from ..core.results import Force
from .axisym import ConeMarchSolver, ConeRSFSolver
from .base import Solver, register, registered, resolve
from .heap import HeapMarchSolver
from .plane import PlaneMarchSolver, RaySolver

__all__ = [
    "Force",
    "Solver",
    "register",
    "registered",
    "resolve",
    "RaySolver",
    "PlaneMarchSolver",
    "ConeRSFSolver",
    "ConeMarchSolver",
    "HeapMarchSolver",
]
