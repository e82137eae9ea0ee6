"""raypile: stresses in static sandpiles from light-ray Green functions.

Implements Wittmer, Cates & Claudin, "Stress propagation and arching in static sandpiles"
(J. Phys. I France 7, 39 (1997)), with the corrections of ERRATA.md.
"""

from . import plotting, shapes  # noqa: F401  (rp.plotting, rp.shapes)
from .axisym import AxisymMarch, march_axisym
from .closure import BCC, FPA, IFE, OSL, Closure
from .comparison import ComparisonProfile, edwards_oakeshott_profile, trollope_profile
from .cone import (
    D1,
    D2,
    D3,
    ConeProfile,
    CoulombWarning,
    FallbackWarning,
    Secondary,
    cone_profile,
    load_measurements,
)
from .conepile import (
    AxisWarning,
    Cone,
    ConeStability,
    ConeStress,
    CraterRepose,
    crater_repose,
)
from .errors import (
    AccuracyWarning,
    AngleRangeError,
    AxisFocusingError,
    ConvergenceError,
    CoulombBoundsError,
    HistoryError,
    IllPosedInterfaceError,
    InadmissibleShapeError,
    InputTypeError,
    InvalidGeometryError,
    InvalidInputError,
    NonFiniteInputError,
    OutsideMaterialError,
    RaypileError,
    SupportedRangeError,
    WeightBalanceError,
)
from .fit import FitResult, FitWarning, ModelComparison, compare_models, fit_profile
from .green import Rays
from .history import History, NonlinearHistory
from .loads import AreaLoad, LoadResponse, PointLoad, SurfaceLoad
from .march import ConeMarchResult, MarchResult, march, march_cone
from .material import Material
from .measured import Quantity, Reference, reference_data
from .medium import Interface, Medium
from .pile import Pile
from .profile import Profile, closed_form, normal_profile
from .repose import beta_max, tilted_repose
from .stability import Stability, stability
from .stress import Stress, psi, upsilon
from .supports import Support, Traction
from .tunnel import TunnelLoad, tunnel_load

__version__ = "0.1.0"

__all__ = [
    "Material",
    "Closure",
    "IFE",
    "OSL",
    "BCC",
    "FPA",
    "Medium",
    "Interface",
    "Support",
    "Traction",
    "TunnelLoad",
    "tunnel_load",
    "History",
    "NonlinearHistory",
    "Pile",
    "normal_profile",
    "closed_form",
    "Profile",
    "march",
    "march_cone",
    "Cone",
    "ConeStress",
    "ConeStability",
    "crater_repose",
    "CraterRepose",
    "AxisWarning",
    "march_axisym",
    "AxisymMarch",
    "ConeMarchResult",
    "cone_profile",
    "ConeProfile",
    "Secondary",
    "D1",
    "D2",
    "D3",
    "CoulombWarning",
    "FallbackWarning",
    "AccuracyWarning",
    "load_measurements",
    "fit_profile",
    "FitResult",
    "FitWarning",
    "compare_models",
    "ModelComparison",
    "reference_data",
    "Reference",
    "Quantity",
    "trollope_profile",
    "edwards_oakeshott_profile",
    "ComparisonProfile",
    "PointLoad",
    "SurfaceLoad",
    "AreaLoad",
    "LoadResponse",
    "MarchResult",
    "Rays",
    "Stability",
    "stability",
    "beta_max",
    "tilted_repose",
    "Stress",
    "upsilon",
    "psi",
    "RaypileError",
    "InvalidInputError",
    "InputTypeError",
    "NonFiniteInputError",
    "AngleRangeError",
    "CoulombBoundsError",
    "InvalidGeometryError",
    "OutsideMaterialError",
    "HistoryError",
    "IllPosedInterfaceError",
    "InadmissibleShapeError",
    "AxisFocusingError",
    "ConvergenceError",
    "SupportedRangeError",
    "WeightBalanceError",
]
