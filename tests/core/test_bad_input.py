"""Bad and edge-case input across the public API and the CLI (issue 12).

Each case names the exact RaypileError subclass it must raise and a piece of text the
message must contain (the offending input, or what to do); the "correct result" cases check
the answer instead. Every RaypileError must also be a ValueError or a TypeError.
"""

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from shapely.geometry import LineString, MultiPolygon, Point, Polygon, box
from shapely.geometry.collection import GeometryCollection

import raypile as rp
from raypile.cli import main

SAND = rp.Material(30)
FPA = rp.FPA(SAND)
PILE = rp.Pile.normal(FPA, 1.0)
BIN = rp.Pile.bin(SAND, PILE.truncate(0.5).polygon)
C = SAND.c
TRI = Polygon([(-C, 0), (C, 0), (0, 1)])
BOWTIE = Polygon([(0, 0), (1, 1), (1, 0), (0, 1)])
HOLE = Polygon([(-C, 0), (C, 0), (0, 1)], [[(-0.2, 0.2), (0.2, 0.2), (0.0, 0.3), (-0.2, 0.2)]])
S = np.linspace(0, 1, 11)
M = rp.Medium(1.0, -1.0)
X = np.linspace(-1, 1, 5)
E = rp  # every error class is public at the top level

CASES = [
    # ---------------------------------------------------------------- Material
    ("material-str", lambda: rp.Material("30"), E.InputTypeError, "phi_deg"),
    ("material-none", lambda: rp.Material(None), E.InputTypeError, "phi_deg"),
    ("material-bool", lambda: rp.Material(True), E.InputTypeError, "phi_deg"),
    ("material-complex", lambda: rp.Material(30 + 1j), E.InputTypeError, "phi_deg"),
    ("material-list", lambda: rp.Material([30]), E.InputTypeError, "phi_deg"),
    ("material-nan", lambda: rp.Material(math.nan), E.NonFiniteInputError, "phi_deg"),
    ("material-inf", lambda: rp.Material(math.inf), E.NonFiniteInputError, "phi_deg"),
    ("material-zero", lambda: rp.Material(0), E.AngleRangeError, "phi_deg"),
    ("material-negative", lambda: rp.Material(-5), E.AngleRangeError, "phi_deg"),
    ("material-90", lambda: rp.Material(90), E.AngleRangeError, "[1, 89]"),
    ("material-radians", lambda: rp.Material(0.5), E.AngleRangeError, "radians"),
    ("material-89.5", lambda: rp.Material(89.5), E.AngleRangeError, "89.5"),
    ("material-tiny", lambda: rp.Material(1e-6), E.AngleRangeError, "1e-06"),
    # ---------------------------------------------------------------- closures
    ("fpa-number", lambda: rp.FPA(30), E.InputTypeError, "rp.Material(30)"),
    ("bcc-str", lambda: rp.BCC("sand"), E.InputTypeError, "material"),
    ("ife-none", lambda: rp.IFE(None), E.InputTypeError, "material"),
    ("osl-neither", lambda: rp.OSL(SAND), E.InvalidInputError, "exactly one of eta or mu"),
    ("osl-both", lambda: rp.OSL(SAND, eta=0.8, mu=0.1), E.InvalidInputError, "exactly one"),
    ("osl-eta-low", lambda: rp.OSL(SAND, eta=0.2), E.CoulombBoundsError, "eta = 0.2"),
    ("osl-eta-high", lambda: rp.OSL(SAND, eta=3.5), E.CoulombBoundsError, "eta = 3.5"),
    ("osl-eta-neg", lambda: rp.OSL(SAND, eta=-1), E.CoulombBoundsError, "eta = -1"),
    ("osl-eta-nan", lambda: rp.OSL(SAND, eta=math.nan), E.NonFiniteInputError, "eta"),
    ("osl-mu-str", lambda: rp.OSL(SAND, mu="a"), E.InputTypeError, "mu"),
    ("osl-mu-huge", lambda: rp.OSL(SAND, mu=50.0), E.CoulombBoundsError, "mu = 50"),
    ("ife-low-phi", lambda: rp.IFE(rp.Material(3)), E.AngleRangeError, "phi = 3"),
    ("ife-high-phi", lambda: rp.IFE(rp.Material(85)), E.AngleRangeError, "phi = 85"),
    # ---------------------------------------------------------------- media, interfaces
    ("medium-eta-zero", lambda: rp.Medium(0, 0), E.InvalidInputError, "eta = 0"),
    ("medium-eta-neg", lambda: rp.Medium(-1, 0.5), E.InvalidInputError, "eta = -1"),
    ("medium-nan", lambda: rp.Medium(math.nan, 0), E.NonFiniteInputError, "eta"),
    ("medium-mu-str", lambda: rp.Medium(1, "x"), E.InputTypeError, "mu"),
    ("principal-0", lambda: rp.Medium.principal_axis(0), E.InvalidInputError, "psi_deg"),
    ("principal-90", lambda: rp.Medium.principal_axis(90), E.InvalidInputError, "psi_deg"),
    ("principal-nan", lambda: rp.Medium.principal_axis(math.nan), E.NonFiniteInputError, "psi"),
    ("rotated-str", lambda: M.rotated("a"), E.InputTypeError, "angle_deg"),
    ("rotated-inf", lambda: M.rotated(math.inf), E.NonFiniteInputError, "angle_deg"),
    (
        "interface-side",
        lambda: rp.Interface(0.0, M, M).coefficients("up"),
        E.InvalidInputError,
        "from_side",
    ),
    # ---------------------------------------------------------------- histories
    ("history-empty", lambda: rp.History((), (), SAND), E.InputTypeError, "media"),
    ("history-count", lambda: rp.History((M, M), (), SAND), E.HistoryError, "interfaces"),
    ("history-order", lambda: rp.History((M, M, M), (1, 0), SAND), E.HistoryError, "increasing"),
    ("history-two", lambda: rp.History((M, M, M), (0, 1), SAND), E.HistoryError, "at most one"),
    ("history-material", lambda: rp.History((M,), (), "sand"), E.InputTypeError, "material"),
    (
        "history-nan",
        lambda: rp.History((M, M), (math.nan,), SAND),
        E.NonFiniteInputError,
        "interface",
    ),
    ("history-ife", lambda: rp.History.normal(rp.IFE(SAND)), E.HistoryError, "IFE"),
    ("history-str", lambda: rp.History.normal("FPA"), E.InputTypeError, "closure"),
    ("history-apex-nan", lambda: rp.History.normal(FPA, math.nan), E.NonFiniteInputError, "apex_x"),
    # ---------------------------------------------------------------- Pile.normal
    ("normal-h0", lambda: rp.Pile.normal(FPA, 0), E.InvalidInputError, "height"),
    ("normal-hneg", lambda: rp.Pile.normal(FPA, -1), E.InvalidInputError, "height"),
    ("normal-hnan", lambda: rp.Pile.normal(FPA, math.nan), E.NonFiniteInputError, "height"),
    ("normal-hstr", lambda: rp.Pile.normal(FPA, "1"), E.InputTypeError, "height"),
    ("normal-h1e150", lambda: rp.Pile.normal(FPA, 1e150), E.SupportedRangeError, "height"),
    ("normal-h1e200", lambda: rp.Pile.normal(FPA, 1e200), E.SupportedRangeError, "height"),
    ("normal-h1e-40", lambda: rp.Pile.normal(FPA, 1e-40), E.SupportedRangeError, "height"),
    ("normal-apex-1e15", lambda: rp.Pile.normal(FPA, 1, 1e15), E.SupportedRangeError, "offsets"),
    ("normal-apex-inf", lambda: rp.Pile.normal(FPA, 1, math.inf), E.NonFiniteInputError, "apex_x"),
    ("ife-green", lambda: rp.Pile.normal(rp.IFE(SAND)).green(0, 0.5), E.HistoryError, "non-line"),
    (
        "ife-rays",
        lambda: rp.Pile.normal(rp.IFE(SAND)).base_stress([0.0], method="rays"),
        E.HistoryError,
        "method='march'",
    ),
    (
        "method-unknown",
        lambda: rp.Pile.normal(rp.FPA(SAND)).stress([0.0], [0.5], method="ray"),
        E.InvalidInputError,
        "method must be one of",
    ),
    ("fpa-form", lambda: rp.FPA(SAND, form="absolute"), E.InvalidInputError, "form must be"),
    ("fpa-form-type", lambda: rp.FPA(SAND, form=None), E.InvalidInputError, "form must be"),
    (
        "ife-supports",
        lambda: rp.Pile.normal(rp.IFE(SAND)).with_supports(rp.Support(box(-0.1, 0, 0.1, 0.2))),
        E.HistoryError,
        "supports",
    ),
    (
        "ife-steeper-than-repose",
        lambda: rp.Pile.normal(rp.IFE(SAND)).one_sided(40).base_stress([-0.5]),
        E.InadmissibleShapeError,
        "steeper (40 deg) than the angle of repose",
    ),
    (
        "abs-face-a-ray-leaves",
        lambda: rp.Pile.normal(rp.FPA(SAND, form="abs")).one_sided(75).base_stress([-0.5]),
        E.InadmissibleShapeError,
        "free surface from",
    ),
    (
        "ife-loads",
        lambda: rp.Pile.normal(rp.IFE(SAND)).base_stress(
            [0.0], loads=[rp.SurfaceLoad(-0.1, 0.1, 1.0)]
        ),
        E.HistoryError,
        "linear closure",
    ),
    (
        "ife-pour",
        lambda: rp.Pile.normal(rp.IFE(SAND)).pour(2.0, 1.0),
        E.HistoryError,
        "linear closure",
    ),
    (
        "march-nx",
        lambda: rp.Pile.normal(rp.IFE(SAND)).march_solution(nx=4),
        E.InvalidInputError,
        "nx",
    ),
    ("normal-str", lambda: rp.Pile.normal("FPA"), E.InputTypeError, "closure"),
    ("normal-rho0", lambda: rp.Pile.normal(FPA, rho_g=0), E.InvalidInputError, "rho_g"),
    ("normal-rhonan", lambda: rp.Pile.normal(FPA, rho_g=math.nan), E.NonFiniteInputError, "rho_g"),
    (
        "normal-rho-overflow",
        lambda: rp.Pile.normal(FPA, 1e25, rho_g=1e300),
        E.SupportedRangeError,
        "rho_g",
    ),
    # ---------------------------------------------------------------- Pile(polygon, ...)
    ("pile-history-str", lambda: rp.Pile(TRI, "normal"), E.InputTypeError, "history"),
    ("pile-wkt", lambda: rp.Pile(TRI.wkt, PILE.history), E.InputTypeError, "from_wkt"),
    (
        "pile-line",
        lambda: rp.Pile(LineString([(0, 0), (1, 0)]), PILE.history),
        E.InputTypeError,
        "LineString",
    ),
    ("pile-point", lambda: rp.Pile(Point(0, 0), PILE.history), E.InputTypeError, "Point"),
    (
        "pile-collection",
        lambda: rp.Pile(GeometryCollection([TRI]), PILE.history),
        E.InputTypeError,
        "GeometryCollection",
    ),
    ("pile-empty", lambda: rp.Pile(Polygon(), PILE.history), E.InvalidGeometryError, "empty"),
    (
        "pile-bowtie",
        lambda: rp.Pile(BOWTIE, PILE.history),
        E.InvalidGeometryError,
        "Self-intersection",
    ),
    (
        "pile-3d",
        lambda: rp.Pile(Polygon([(-1, 0, 0), (1, 0, 0), (0, 0.5, 0)]), PILE.history),
        E.InvalidGeometryError,
        "force_2d",
    ),
    (
        "pile-below",
        lambda: rp.Pile(box(-1, -0.5, 1, 0.2), PILE.history),
        E.OutsideMaterialError,
        "below the base",
    ),
    (
        "pile-floating",
        lambda: rp.Pile(box(-0.1, 0.2, 0.1, 0.3), PILE.history),
        E.InadmissibleShapeError,
        "does not rest",
    ),
    ("pile-hole", lambda: rp.Pile(HOLE, PILE.history), E.InadmissibleShapeError, "free surface"),
    (
        "pile-huge-coords",
        lambda: rp.Pile(box(-1e200, 0, 1e200, 1e200), PILE.history),
        E.SupportedRangeError,
        "coordinates",
    ),
    (
        "pile-far",
        lambda: rp.Pile(Polygon([(1e12, 0), (1e12 + 1, 0), (1e12 + 0.5, 0.1)]), BIN.history),
        E.SupportedRangeError,
        "offsets",
    ),
    ("pile-rho-str", lambda: rp.Pile(TRI, PILE.history, rho_g="1"), E.InputTypeError, "rho_g"),
    # ---------------------------------------------------------------- carving
    (
        "carve-outside",
        lambda: PILE.carve(box(-1, 0, 3, 0.3)),
        E.OutsideMaterialError,
        "outside the pile",
    ),
    (
        "carve-vertical",
        lambda: PILE.carve(box(-1, 0, 0.5, 0.3)),
        E.InadmissibleShapeError,
        "free surface",
    ),
    ("carve-str", lambda: PILE.carve("POLYGON"), E.InputTypeError, "polygon"),
    ("carve-none", lambda: PILE.carve(None), E.InputTypeError, "NoneType"),
    (
        "carve-multi-invalid",
        lambda: PILE.carve(MultiPolygon([TRI, TRI])),
        E.InvalidGeometryError,
        "valid",
    ),
    ("truncate-0", lambda: PILE.truncate(0), E.InvalidInputError, "top"),
    ("truncate-above", lambda: PILE.truncate(2), E.InvalidInputError, "top = 2"),
    ("truncate-nan", lambda: PILE.truncate(math.nan), E.NonFiniteInputError, "top"),
    ("flatten-0", lambda: PILE.flatten(0), E.AngleRangeError, "alpha_deg"),
    ("flatten-steep", lambda: PILE.flatten(45), E.AngleRangeError, "alpha_deg = 45"),
    ("one-sided-0", lambda: PILE.one_sided(0), E.AngleRangeError, "beta_deg"),
    ("one-sided-side", lambda: PILE.one_sided(15, side="up"), E.InvalidInputError, "side"),
    ("one-sided-foot", lambda: PILE.one_sided(15, foot=-1), E.InvalidInputError, "foot"),
    ("one-sided-steep", lambda: PILE.one_sided(40), E.InadmissibleShapeError, "free surface"),
    ("asym-0", lambda: PILE.asymmetric(30, 0), E.AngleRangeError, "alpha_right_deg"),
    ("asym-steep", lambda: PILE.asymmetric(35, 20), E.AngleRangeError, "alpha_left_deg"),
    ("crater-depth", lambda: PILE.crater(0, 15), E.InvalidInputError, "depth"),
    ("crater-steep", lambda: PILE.crater(0.5, 45), E.InadmissibleShapeError, "free surface"),
    ("crater-90", lambda: PILE.crater(0.5, 90), E.AngleRangeError, "inner_deg"),
    ("terraced-wide", lambda: PILE.terraced([0.2, 0.5], bench=5), E.InvalidInputError, "bench = 5"),
    ("terraced-empty", lambda: PILE.terraced([], 0.1), E.InvalidInputError, "levels"),
    ("terraced-high", lambda: PILE.terraced([1.5], 0.1), E.InvalidInputError, "1.5"),
    ("terraced-scalar", lambda: PILE.terraced(0.2, 0.1), E.InputTypeError, "levels"),
    ("terraced-repeat", lambda: PILE.terraced([0.2, 0.2], 0.1), E.InvalidInputError, "repeat"),
    ("terraced-neg-bench", lambda: PILE.terraced([0.2], -0.1), E.InvalidInputError, "bench"),
    ("bin-truncate", lambda: BIN.truncate(0.3), E.HistoryError, "no normal parent"),
    # ---------------------------------------------------------------- Pile.bin, tilted
    ("bin-material", lambda: rp.Pile.bin(30, TRI), E.InputTypeError, "material"),
    ("bin-eta-low", lambda: rp.Pile.bin(SAND, TRI, eta=0.1), E.CoulombBoundsError, "eta = 0.1"),
    ("bin-eta-neg", lambda: rp.Pile.bin(SAND, TRI, eta=-1), E.CoulombBoundsError, "eta = -1"),
    ("bin-eta-nan", lambda: rp.Pile.bin(SAND, TRI, eta=math.nan), E.NonFiniteInputError, "eta"),
    ("bin-poly-str", lambda: rp.Pile.bin(SAND, "TRI"), E.InputTypeError, "polygon"),
    ("tilted-ife", lambda: rp.Pile.tilted(rp.IFE(SAND), 20, 5), E.InputTypeError, "linear closure"),
    ("tilted-alpha", lambda: rp.Pile.tilted(FPA, 40, 5), E.AngleRangeError, "alpha_deg"),
    ("tilted-t", lambda: rp.Pile.tilted(FPA, 20, 95), E.AngleRangeError, "t_deg"),
    ("tilted-sum", lambda: rp.Pile.tilted(FPA, 20, -25), E.InvalidInputError, "alpha + t"),
    # ---------------------------------------------------------------- evaluation
    ("base-str", lambda: PILE.base_stress("a"), E.InputTypeError, "x"),
    ("base-none", lambda: PILE.base_stress(None), E.InputTypeError, "x"),
    ("base-nan", lambda: PILE.base_stress([0.0, math.nan]), E.NonFiniteInputError, "x contains 1"),
    ("base-complex", lambda: PILE.base_stress(np.array([1j])), E.InputTypeError, "complex"),
    ("base-bool", lambda: PILE.base_stress(np.array([True])), E.InputTypeError, "booleans"),
    ("base-object", lambda: PILE.base_stress([0.1, "a"]), E.InputTypeError, "x"),
    ("base-sources-str", lambda: PILE.base_stress(X, sources="a"), E.InputTypeError, "sources"),
    (
        "base-sources-line",
        lambda: PILE.base_stress(X, sources=LineString([(0, 0), (1, 1)])),
        E.InputTypeError,
        "sources",
    ),
    ("stress-shapes", lambda: PILE.stress([0, 1, 2], [0, 1]), E.InvalidInputError, "broadcast"),
    ("stress-str", lambda: PILE.stress("a", 0), E.InputTypeError, "x"),
    ("stress-inf", lambda: PILE.stress([math.inf], [0]), E.NonFiniteInputError, "x"),
    ("stress-y-complex", lambda: PILE.stress([0.1], [0.1j]), E.InputTypeError, "y"),
    ("upsilon-nan", lambda: PILE.upsilon(math.nan, 0), E.NonFiniteInputError, "x"),
    ("psi-bool", lambda: PILE.psi([True], [0]), E.InputTypeError, "x"),
    ("green-outside", lambda: PILE.green(5, 5), E.OutsideMaterialError, "(5, 5)"),
    ("green-str", lambda: PILE.green("a", 0), E.InputTypeError, "x0"),
    ("green-nan", lambda: PILE.green(0, math.nan), E.NonFiniteInputError, "y0"),
    # ---------------------------------------------------------------- stress functions
    ("upsilon-fn-str", lambda: rp.upsilon("a", 0, 0, 30), E.InputTypeError, "szz"),
    ("upsilon-fn-phi", lambda: rp.upsilon(1, 0, 0, 95), E.AngleRangeError, "phi_deg"),
    ("upsilon-fn-phi-str", lambda: rp.upsilon(1, 0, 0, "30"), E.InputTypeError, "phi_deg"),
    ("upsilon-fn-complex", lambda: rp.upsilon([1j], 0, 0, 30), E.InputTypeError, "szz"),
    (
        "upsilon-fn-shapes",
        lambda: rp.upsilon([1, 2], [1, 2, 3], 0, 30),
        E.InvalidInputError,
        "broadcast",
    ),
    ("psi-fn-none", lambda: rp.psi(None, 0, 0), E.InputTypeError, "szz"),
    ("psi-fn-object", lambda: rp.psi(1, [object()], 0), E.InputTypeError, "sxz"),
    # ---------------------------------------------------------------- loads
    (
        "point-negative",
        lambda: rp.PointLoad(0, 0.5, -1),
        E.InvalidInputError,
        "PointLoad.weight = -1",
    ),
    ("point-str", lambda: rp.PointLoad("a", 0, 1), E.InputTypeError, "PointLoad.x"),
    ("point-nan", lambda: rp.PointLoad(math.nan, 0, 1), E.NonFiniteInputError, "PointLoad.x"),
    ("surface-order", lambda: rp.SurfaceLoad(0.5, 0.2, 1), E.InvalidInputError, "x0 < x1"),
    ("surface-negative", lambda: rp.SurfaceLoad(0, 0.2, -1), E.InvalidInputError, "SurfaceLoad.q"),
    (
        "surface-inf",
        lambda: rp.SurfaceLoad(0, math.inf, 1),
        E.NonFiniteInputError,
        "SurfaceLoad.x1",
    ),
    (
        "area-negative",
        lambda: rp.AreaLoad(box(0, 0, 0.1, 0.1), -1),
        E.InvalidInputError,
        "AreaLoad.density",
    ),
    ("area-str", lambda: rp.AreaLoad("box", 1), E.InputTypeError, "AreaLoad.region"),
    ("area-bowtie", lambda: rp.AreaLoad(BOWTIE, 1), E.InvalidGeometryError, "AreaLoad.region"),
    (
        "load-point-outside",
        lambda: PILE.load_response(rp.PointLoad(5, 5, 1)),
        E.OutsideMaterialError,
        "point load",
    ),
    (
        "load-surface-outside",
        lambda: PILE.load_response(rp.SurfaceLoad(5, 6, 1)),
        E.OutsideMaterialError,
        "surface load",
    ),
    (
        "load-area-outside",
        lambda: PILE.load_response(rp.AreaLoad(box(1, 0, 3, 1), 1)),
        E.OutsideMaterialError,
        "area load",
    ),
    ("load-str", lambda: PILE.load_response("x"), E.InputTypeError, "loads"),
    ("load-number", lambda: PILE.load_response(3), E.InputTypeError, "int"),
    ("load-dict", lambda: PILE.base_stress(X, loads={"q": 1}), E.InputTypeError, "dict"),
    (
        "base-point-load",
        lambda: PILE.base_stress(X, loads=[rp.PointLoad(0, 0.5, 1)]),
        E.InvalidInputError,
        "point load",
    ),
    ("base-loads-int", lambda: PILE.base_stress(X, loads=5), E.InputTypeError, "int"),
    # ---------------------------------------------------------------- stability
    ("stability-0", lambda: PILE.stability(n=0), E.InvalidInputError, "n (grid points"),
    ("stability-1", lambda: PILE.stability(n=1), E.InvalidInputError, "n (grid points"),
    ("stability-str", lambda: PILE.stability(n="a"), E.InputTypeError, "n (grid points"),
    ("stability-float", lambda: PILE.stability(n=2.5), E.InputTypeError, "n (grid points"),
    ("stability-huge", lambda: PILE.stability(n=10**6), E.InvalidInputError, "5000"),
    ("stability-fn-str", lambda: rp.stability("pile"), E.InputTypeError, "Pile"),
    (
        "beta-mismatch",
        lambda: rp.beta_max(30, method="rays", closure=rp.FPA(rp.Material(40))),
        E.InvalidInputError,
        "phi = 40",
    ),
    ("beta-method", lambda: rp.beta_max(30, method="bogus"), E.InvalidInputError, "method"),
    (
        "beta-closed-bcc",
        lambda: rp.beta_max(30, closure=rp.BCC(SAND)),
        E.InputTypeError,
        "FPA only",
    ),
    (
        "beta-ife",
        lambda: rp.beta_max(30, method="rays", closure=rp.IFE(SAND)),
        E.InputTypeError,
        "linear closure",
    ),
    ("beta-95", lambda: rp.beta_max(95), E.AngleRangeError, "95"),
    ("beta-str", lambda: rp.beta_max("30"), E.InputTypeError, "phi_deg"),
    ("tilted-repose-neg", lambda: rp.tilted_repose(30, -1), E.AngleRangeError, "t_deg"),
    (
        "tilted-repose-mismatch",
        lambda: rp.tilted_repose(30, 5, closure=rp.FPA(rp.Material(40))),
        E.InvalidInputError,
        "phi = 40",
    ),
    # ---------------------------------------------------------------- profiles
    ("profile-str", lambda: rp.normal_profile("FPA", S), E.InputTypeError, "closure"),
    ("profile-neg-S", lambda: rp.normal_profile(FPA, [-0.1]), E.InvalidInputError, "S"),
    ("profile-S-str", lambda: rp.normal_profile(FPA, "a"), E.InputTypeError, "S"),
    ("profile-S-nan", lambda: rp.normal_profile(FPA, [math.nan]), E.NonFiniteInputError, "S"),
    (
        "profile-method",
        lambda: rp.normal_profile(FPA, S, method="x"),
        E.InvalidInputError,
        "method",
    ),
    ("closed-ife", lambda: rp.closed_form(rp.IFE(SAND), S), E.InputTypeError, "IFE"),
    # ---------------------------------------------------------------- cones
    ("cone-secondary", lambda: rp.cone_profile(FPA, "D4", S), E.InvalidInputError, "D4"),
    ("cone-no-S", lambda: rp.cone_profile(FPA, "D1"), E.InvalidInputError, "S"),
    (
        "cone-method",
        lambda: rp.cone_profile(FPA, "D1", S, method="x"),
        E.InvalidInputError,
        "method",
    ),
    ("cone-str", lambda: rp.cone_profile("FPA", "D1", S), E.InputTypeError, "closure"),
    (
        "cone-d2-passive",
        lambda: rp.cone_profile(rp.OSL(SAND, eta=1.5), "D2", S),
        E.InvalidInputError,
        "D2",
    ),
    (
        "cone-nr",
        lambda: rp.cone_profile(FPA, "D1", S, method="march", nr=0),
        E.InvalidInputError,
        "nr",
    ),
    (
        "cone-mu-tilde-ignored",
        lambda: rp.cone_profile(FPA, "D1", S, mu_tilde=0.3),
        E.InvalidInputError,
        "mu_tilde",
    ),
    ("d3-str", lambda: rp.D3("a"), E.InputTypeError, "mu_tilde"),
    (
        "cone-pressure-height",
        lambda: rp.cone_profile(FPA, "D1", S).base_pressure(height=-1, rho=1600),
        E.InvalidInputError,
        "height",
    ),
    # ---------------------------------------------------------------- marches
    ("march-nx0", lambda: rp.march(PILE, nx=0), E.InvalidInputError, "nx"),
    ("march-cfl0", lambda: rp.march(PILE, cfl=0), E.InvalidInputError, "cfl = 0"),
    ("march-cfl5", lambda: rp.march(PILE, cfl=5), E.InvalidInputError, "cfl = 5"),
    ("march-cfl-nan", lambda: rp.march(PILE, cfl=math.nan), E.NonFiniteInputError, "cfl"),
    ("march-str", lambda: rp.march("pile"), E.InputTypeError, "Pile"),
    ("march-nx-float", lambda: rp.march(PILE, nx=10.5), E.InputTypeError, "nx"),
    ("march-sub0", lambda: rp.march(PILE, subsamples=0), E.InvalidInputError, "subsamples"),
    ("march-cone-nr0", lambda: rp.march_cone(FPA, nr=0), E.InvalidInputError, "nr"),
    ("march-cone-cfl5", lambda: rp.march_cone(FPA, cfl=5), E.InvalidInputError, "cfl = 5"),
    ("march-cone-str", lambda: rp.march_cone("FPA"), E.InputTypeError, "primary"),
    ("march-cone-sec", lambda: rp.march_cone(FPA, "D9"), E.InvalidInputError, "D9"),
    # ---------------------------------------------------------------- comparison models
    ("trollope-k", lambda: rp.trollope_profile(SAND, -1, S), E.InvalidInputError, "k = -1"),
    ("trollope-material", lambda: rp.trollope_profile(30, 0.5, S), E.InputTypeError, "material"),
    ("trollope-c0", lambda: rp.trollope_profile(SAND, 0.5, S, c0=-1), E.InvalidInputError, "c0"),
    (
        "eo-geometry",
        lambda: rp.edwards_oakeshott_profile(S, "sphere"),
        E.InvalidInputError,
        "geometry",
    ),
    ("eo-S", lambda: rp.edwards_oakeshott_profile("a"), E.InputTypeError, "S"),
    # ---------------------------------------------------------------- measurements
    ("measure-none", lambda: rp.load_measurements(None), E.InputTypeError, "path"),
    ("measure-int", lambda: rp.load_measurements(3), E.InputTypeError, "path"),
    (
        "measure-missing",
        lambda: rp.load_measurements("/nonexistent/x.csv"),
        E.InvalidInputError,
        "no such file",
    ),
]


@pytest.mark.parametrize("call, error, text", [pytest.param(c, e, t, id=i) for i, c, e, t in CASES])
def test_refused_with_a_clear_error(call, error, text):
    with pytest.raises(rp.RaypileError) as info:
        call()
    assert type(info.value) is error, f"{type(info.value).__name__}: {info.value}"
    assert isinstance(info.value, (ValueError, TypeError))
    assert text in str(info.value), str(info.value)


def test_at_least_150_cases():
    assert len(CASES) + len(FILE_CASES) + len(CLI_CASES) >= 150


# ------------------------------------------------------------------ files
def _write(tmp_path, name, data):
    p = tmp_path / name
    p.write_bytes(data if isinstance(data, bytes) else data.encode())
    return str(p)


FILE_CASES = [
    ("binary", "m.csv", b"\x00\xff\xfe\x89PNG", E.InvalidInputError, "not a text"),
    ("empty", "m.csv", "", E.InvalidInputError, "no data rows"),
    ("negative-r", "m.csv", "0.5,1\n-0.1,2\n", E.InvalidInputError, "non-negative"),
    ("text-row", "m.csv", "0.1,1\nabc,def\n", E.InvalidInputError, "line 2"),
    ("nan", "m.csv", "0.1,nan\n", E.InvalidInputError, "NaN"),
]


@pytest.mark.parametrize(
    "name, data, error, text", [pytest.param(*c[1:], id=c[0]) for c in FILE_CASES]
)
def test_measurement_files(tmp_path, name, data, error, text):
    with pytest.raises(rp.RaypileError) as info:
        rp.load_measurements(_write(tmp_path, name, data))
    assert type(info.value) is error and text in str(info.value), str(info.value)


# ------------------------------------------------------------------ correct results
def test_a_single_load_is_a_list_of_one():
    load = rp.SurfaceLoad(0.1, 0.3, 2.0)
    assert_allclose(PILE.base_stress(X, loads=load).szz, PILE.base_stress(X, loads=[load]).szz)
    a = PILE.load_response([load, rp.PointLoad(0, 0.5, 1.0)])
    b = PILE.load_response(load, rp.PointLoad(0, 0.5, 1.0))
    assert a.force() == pytest.approx(b.force()) == pytest.approx(1.4)


def test_zero_loads_are_allowed_and_carry_nothing():
    r = PILE.load_response(rp.PointLoad(0, 0.5, 0.0), rp.SurfaceLoad(0.1, 0.2, 0.0))
    assert r.force() == 0.0


@pytest.mark.parametrize("phi", [1, 2, 4, 30, 60, 89])
def test_beta_max_engine_matches_the_closed_form_over_the_whole_range(phi):
    assert rp.beta_max(phi, method="rays") == pytest.approx(rp.beta_max(phi), abs=1e-7)


@pytest.mark.parametrize("phi", [1, 89])
def test_linear_profiles_at_the_ends_of_the_range(phi):
    cl = rp.BCC(rp.Material(phi))
    assert_allclose(rp.normal_profile(cl, S).szz, rp.closed_form(cl, S).szz, atol=1e-9)
    pile = rp.Pile.normal(cl, 1.0)
    assert pile.base_force().fz == pytest.approx(pile.weight, rel=1e-9)


@pytest.mark.parametrize("phi", [6, 80])
def test_ife_at_the_ends_of_its_range(phi):
    s = np.linspace(0, 1, 2001)
    prof = rp.normal_profile(rp.IFE(rp.Material(phi)), s)
    assert np.trapezoid(prof.szz, s) == pytest.approx(0.5, abs=1e-4)


@pytest.mark.parametrize("height", [1e-29, 1e-12, 1e12, 1e29])
def test_extreme_sizes_are_exact(height):
    pile = rp.Pile.normal(FPA, height).crater(0.3 * height, 30)
    force = pile.base_force()
    fz, fx = force.fz, force.fx
    assert fz == pytest.approx(pile.weight, rel=1e-9) and abs(fx) <= 1e-9 * pile.weight
    x = np.array([0.2, 0.9]) * height
    ref = rp.Pile.normal(FPA, 1.0).crater(0.3, 30).base_stress(x / height).szz
    assert_allclose(pile.base_stress(x).szz / height, ref, rtol=1e-12)


@pytest.mark.parametrize("offset", [-1e6, 1e3, 1e6])
def test_far_offsets_are_exact(offset):
    pile = rp.Pile.normal(FPA, 1.0, apex_x=offset).crater(0.3, 30)
    fz = pile.base_force().fz
    assert fz == pytest.approx(pile.weight, rel=1e-9)
    ref = rp.Pile.normal(FPA, 1.0).crater(0.3, 30).base_stress(X).szz
    assert_allclose(pile.base_stress(X + offset).szz, ref, atol=1e-9)


def test_complex_arrays_do_not_lose_their_imaginary_part_silently():
    with pytest.raises(rp.InputTypeError, match="complex"):
        PILE.stress(np.array([0.1 + 0j]), np.array([0.1 + 0j]))


def test_stability_verdict_is_not_stable_on_nothing():
    st = PILE.stability(n=2)  # the smallest grid still samples the free surfaces
    assert st.stable and np.isfinite(st.max_upsilon) and st.max_upsilon > 0.5


def test_convergence_error_is_a_value_error():
    assert issubclass(rp.ConvergenceError, ValueError)
    assert issubclass(rp.WeightBalanceError, ValueError)


# ------------------------------------------------------------------ the CLI
TRI_WKT = "POLYGON ((-1.7 0, 1.7 0, 0.3 0.6, -0.3 0.6, -1.7 0))"

CLI_CASES = [
    ("missing-file", ["base", "/nonexistent/pile.geojson"], "neither"),
    ("geojson-list", ["base", ("p.geojson", "[1, 2]")], "JSON list"),
    ("geojson-string", ["base", ("p.geojson", '"POLYGON"')], "JSON str"),
    ("geojson-number", ["base", ("p.json", "3")], "JSON int"),
    (
        "geojson-point",
        ["base", ("p.geojson", json.dumps({"type": "Point", "coordinates": [0, 0]}))],
        "Point",
    ),
    (
        "geojson-two",
        ["base", ("p.geojson", json.dumps({"type": "FeatureCollection", "features": [1, 2]}))],
        "found 2",
    ),
    ("geojson-bad", ["base", ("p.geojson", "{not json")], "not valid JSON"),
    ("binary", ["base", ("p.wkt", b"\x00\xff\x10\x80")], "not a text file"),
    ("csv-short", ["base", ("p.csv", "0,0\n1,0\n")], "at least 3"),
    ("csv-text", ["base", ("p.csv", "0,0\nfoo,bar\n")], "line 2"),
    ("wkt-1e300", ["base", "POLYGON ((-1e300 0, 1e300 0, 0 1e300, -1e300 0))"], "1e+300"),
    ("wkt-bad", ["base", "POLYGON ((0 0, 1"], "could not read WKT"),
    ("wkt-z", ["base", "POLYGON Z ((-1 0 0, 1 0 0, 0 0.5 0, -1 0 0))"], "z coordinates"),
    ("wkt-bowtie", ["base", BOWTIE.wkt], "Self-intersection"),
    ("eta-fpa", ["base", TRI_WKT, "--eta", "0.8"], "--eta 0.8 does not apply"),
    ("eta-neg-fpa", ["base", TRI_WKT, "--eta", "-1"], "--eta -1"),
    ("eta-bcc", ["base", TRI_WKT, "--closure", "BCC", "--eta", "0.8"], "--closure BCC"),
    ("eta-bin-neg", ["base", TRI_WKT, "--history", "bin", "--eta", "-1"], "eta = -1"),
    ("closure-bin", ["base", TRI_WKT, "--history", "bin", "--closure", "OSL"], "--closure OSL"),
    ("apex-bin", ["base", TRI_WKT, "--history", "bin", "--apex-x", "1"], "--apex-x"),
    ("osl-no-eta", ["base", TRI_WKT, "--closure", "OSL"], "needs --eta"),
    ("osl-eta-bounds", ["base", TRI_WKT, "--closure", "OSL", "--eta", "5"], "eta = 5"),
    ("x-text", ["base", TRI_WKT, "--x", "a,b"], "--x"),
    ("x-nan", ["base", TRI_WKT, "--x", "0,nan"], "--x"),
    ("phi-95", ["base", TRI_WKT, "--phi", "95"], "95"),
    ("phi-nan", ["base", TRI_WKT, "--phi", "nan"], "phi_deg"),
    ("points-0", ["base", TRI_WKT, "--points", "0"], "--points"),
    ("rho-neg", ["base", TRI_WKT, "--rho-g", "-1"], "rho_g"),
    ("height-neg", ["base", TRI_WKT, "--height", "-1"], "height"),
    ("outside-parent", ["base", TRI_WKT, "--height", "0.5"], "outside the pile"),
    ("vertical-cut", ["base", "POLYGON ((-1 0, 0.5 0, 0.5 0.3, -1 0))"], "free surface"),
    ("unknown-flag", ["base", TRI_WKT, "--bogus"], "unrecognized"),
    ("bad-closure", ["base", TRI_WKT, "--closure", "XYZ"], "invalid choice"),
    ("phi-text", ["base", TRI_WKT, "--phi", "thirty"], "invalid float"),
    ("no-command", [], "required"),
    ("gallery-none", ["gallery", "--only", "no-such-figure"], "no gallery script"),
    ("unwritable-out", ["base", TRI_WKT, "--out", "/nonexistent/dir/base.csv"], "No such file"),
]


@pytest.mark.slow
@pytest.mark.parametrize("argv, text", [pytest.param(a, t, id=i) for i, a, t in CLI_CASES])
def test_cli_errors_are_one_line_with_status_2_and_write_nothing(
    tmp_path, capsys, monkeypatch, argv, text
):
    monkeypatch.chdir(tmp_path)
    args = [_write(tmp_path, *a) if isinstance(a, tuple) else a for a in argv]
    figure = tmp_path / "fig.png"
    if args[:1] == ["base"]:
        args += ["--figure", str(figure)]
    try:
        code = main(args)
    except SystemExit as exc:  # argparse usage errors
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert text in lines[0], lines[0]
    assert not figure.exists()
    written = {p.name for p in tmp_path.iterdir()} - {a[0] for a in argv if isinstance(a, tuple)}
    assert written == set(), written


@pytest.mark.slow
def test_cli_success_writes_the_table_and_only_the_table(tmp_path, capsys):
    out = tmp_path / "base.csv"
    fig = tmp_path / "base.png"
    assert main(["base", TRI_WKT, "--out", str(out), "--figure", str(fig)]) == 0
    text = out.read_text()
    assert text.startswith("# normal pile") and fig.stat().st_size > 1000
    assert capsys.readouterr().out == ""
    assert main(["base", TRI_WKT, "--history", "bin", "--eta", "0.6", "--format", "json"]) == 0
    table = json.loads(capsys.readouterr().out)
    assert table["base_force"] == pytest.approx(table["weight"], rel=1e-9)
