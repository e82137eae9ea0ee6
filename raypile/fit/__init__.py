"""Fitting closures to measured base-stress profiles, and what is known of real piles.

``raypile.fit`` keeps the names it had as a module (``fit_profile``, ``compare_models``,
``FitResult``, ``ModelComparison``, ``FitWarning``).
"""

from ..core.deprecation import forward_names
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

# the other public names raypile 0.2's module ``raypile.fit`` had
__getattr__ = forward_names(__name__, ("raypile.fit.fitting", "raypile.fit.measured"))
