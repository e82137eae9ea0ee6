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


def __getattr__(name):
    # the other public names raypile 0.2's module ``raypile.fit`` had
    import importlib

    for module in ("raypile.fit.fitting", "raypile.fit.measured"):
        mod = importlib.import_module(module)
        if not name.startswith("__") and hasattr(mod, name):
            return getattr(mod, name)
    raise AttributeError(f"module 'raypile.fit' has no attribute {name!r}")
