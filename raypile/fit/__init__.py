"""Fitting closures to measured base-stress profiles, and what is known of real piles.

``raypile.fit`` keeps the names it had as a module (``fit_profile``, ``compare_models``,
``FitResult``, ``ModelComparison``, ``FitWarning``).
"""

from ..core.errors import FitWarning
from .fitting import *  # noqa: F403
from .fitting import __all__ as _fitting_all
from .measured import Quantity, Reference, load_measurements, reference_data

__all__ = [
    *_fitting_all,
    "FitWarning",
    "Quantity",
    "Reference",
    "reference_data",
    "load_measurements",
]
