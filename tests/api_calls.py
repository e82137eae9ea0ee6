"""Typical calls of every public name of raypile, reduced to a few numbers each.

Shared by ``tests/package/test_public_api.py`` (which recomputes them and compares with the
stored snapshot) and ``tests/make_api_snapshot.py`` (which rewrites the snapshot,
``tests/data/api_snapshot.json``). Every call goes through ``import raypile as rp`` and
``rp.<name>`` only, as a user of the released API would write it.

Each entry is a function decorated with ``@_entry(name)`` returning ``{what: value}``;
the snapshot key is ``"name.what"`` and the value a float or a list of floats (NaN where
raypile returns NaN by design). The test compares them name by name, so that each test
stays under the quarter second of docs/conventions.rst (together about 1.5 s, half of it
the first import of lmfit); entries marked ``slow=True`` (the same calls on their default
grids) run only in the test marked ``@pytest.mark.slow``.
"""

from __future__ import annotations

import math
import os
import tempfile
import time
import warnings

import numpy as np
import shapely

import raypile as rp

_ENTRIES = []  # (name, slow, function)


def _entry(name, *, slow=False):
    def register(function):
        _ENTRIES.append((name, slow, function))
        return function

    return register


def _num(value):
    """A float, or a list of floats, from a number, an array, a tuple or a list."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return float(arr)
    return [float(v) for v in arr.ravel()]


def _run(function):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the warnings themselves are not frozen here
        return {what: _num(v) for what, v in function().items()}


def snapshot(*, slow=False, names=None, timings=None):
    """``{"Name.what": float or list of floats}`` of the fast entries (or the slow ones).

    ``names`` restricts it to the entries of those public names. If ``timings`` is a
    dict, it receives the wall time (s) of each entry.
    """
    out = {}
    for name, is_slow, function in _ENTRIES:
        if is_slow != slow or (names is not None and name not in names):
            continue
        start = time.perf_counter()
        for what, value in _run(function).items():
            key = f"{name}.{what}"
            assert key not in out, f"two entries give {key}"
            out[key] = value
        if timings is not None:
            timings[f"{name} ({function.__name__})"] = time.perf_counter() - start
    return out


def covered_names(*, slow=None):
    """The public names with at least one snapshot entry (only the fast or slow ones if
    ``slow`` is given)."""
    return {name for name, is_slow, _ in _ENTRIES if slow is None or is_slow == slow}


def name_of(key):
    """The public name a snapshot key belongs to (``"Pile.base_force"`` -> ``"Pile"``)."""
    return key.split(".", 1)[0]


def to_json(value):
    """A snapshot value as JSON: NaN as null, infinities as the strings "inf", "-inf"."""
    if isinstance(value, list):
        return [to_json(v) for v in value]
    if math.isnan(value):
        return None
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def from_json(value):
    """The inverse of :func:`to_json`, as a float array."""
    if isinstance(value, list):
        return np.array([from_json(v) for v in value], dtype=float)
    return np.asarray(np.nan if value is None else float(value))


# The piles and closures most examples start from (cheap to build, so built afresh by
# every entry: no entry depends on another).
def _sand(phi=30.0):
    return rp.Material(phi)


def _fpa_pile():
    return rp.Pile.normal(rp.FPA(_sand()))


def _fpa_cone(phi=30.0, secondary="D1"):
    return rp.Cone.normal(rp.FPA(_sand(phi)), secondary)


CULVERT = (-0.25, 0.0, 0.25, 0.2)


# ---------------------------------------------------------------- materials and closures


@_entry("Material")
def _material():
    out = {}
    for phi in (30.0, 33.0):
        m = rp.Material(phi)
        for attr in ("tan_phi", "sin_phi", "c", "psi", "psi_deg", "eta0", "eta_min", "eta_max"):
            out[f"{attr}({phi:g})"] = getattr(m, attr)
    return out


class _ConstantRatio(rp.Closure):
    """A user's closure, as the Closure docstring invites: s_rr/s_zz = 1/2 everywhere."""

    name = "constant"

    def C(self, U):
        return 0.5 + 0.0 * np.asarray(U, dtype=float)

    def dC(self, U):
        return 0.0 * np.asarray(U, dtype=float)


@_entry("Closure")
def _closure():
    user = _ConstantRatio(_sand())
    fpa = rp.FPA(_sand())
    return {
        "upsilon(user)": user.upsilon([0.0, 0.1, 0.3]),
        "upsilon(FPA)": fpa.upsilon([0.0, 0.2, 0.5]),
        "C(FPA)": fpa.C([0.0, 0.2]),
    }


@_entry("IFE")
def _ife():
    ife = rp.IFE(_sand())
    ife40 = rp.IFE(_sand(40))
    return {
        "C": ife.C([0.0, 0.2, 0.5]),
        "dC": ife.dC([0.0, 0.2]),
        "upsilon": ife.upsilon([0.0, 0.2]),
        "C(40)": ife40.C([0.0, 0.3]),
    }


def _osl_numbers(closure):
    out = {a: getattr(closure, a) for a in ("eta", "mu", "c1", "c2", "A1", "A2", "R", "T")}
    out["S0"] = closure.S0
    out["C"] = closure.C([0.0, 0.1, 0.2])
    out["dC"] = closure.dC([0.0, 0.2])
    out["upsilon"] = closure.upsilon([0.0, 0.2])
    return out


@_entry("OSL")
def _osl():
    out = _osl_numbers(rp.OSL(_sand(), eta=0.8))
    by_mu = rp.OSL(_sand(33), mu=-0.3)
    out["eta(mu=-0.3, phi=33)"] = by_mu.eta
    out["c1(mu=-0.3, phi=33)"] = by_mu.c1
    out["interface.coefficients"] = rp.OSL(_sand(), eta=0.8).interface(0.0).coefficients("right")
    return out


@_entry("BCC")
def _bcc():
    return _osl_numbers(rp.BCC(_sand()))


@_entry("FPA")
def _fpa():
    out = _osl_numbers(rp.FPA(_sand()))
    fpa_abs = rp.FPA(_sand(), form="abs")
    out["C(abs)"] = fpa_abs.C([-0.2, 0.0, 0.2])
    out["C(fixed-axes)"] = rp.FPA(_sand()).C([-0.2, 0.0, 0.2])
    fz, fx = rp.Pile.normal(rp.FPA(_sand())).base_force()
    out["pile.base_force"] = [fz, fx]
    return out


@_entry("Medium")
def _medium():
    m = rp.Medium.principal_axis(30)
    out = {a: getattr(m, a) for a in ("eta", "mu", "v_plus", "v_minus", "a_plus", "a_minus")}
    out["slopes"] = m.slopes
    out["sxx"] = m.sxx(1.0, 0.2)
    general = rp.Medium(0.6, 0.3)
    out["v_plus(0.6, 0.3)"] = general.v_plus
    out["a_plus(0.6, 0.3)"] = general.a_plus
    turned = general.rotated(10.0)
    out["rotated(10)"] = [turned.eta, turned.mu]
    mirror = general.mirrored()
    out["mirrored"] = [mirror.eta, mirror.mu]
    return out


@_entry("Interface")
def _interface():
    fpa = rp.FPA(_sand())
    iface = rp.Interface(0.0, fpa.left_medium, fpa.right_medium)
    osl = rp.OSL(_sand(), eta=0.8)
    other = rp.Interface(0.3, osl.left_medium, osl.right_medium)
    return {
        "coefficients(right)": iface.coefficients("right"),
        "coefficients(left)": iface.coefficients("left"),
        "x": other.x,
        "coefficients(OSL 0.8, right)": other.coefficients("right"),
    }


# ------------------------------------------------------------------ piles and their parts


@_entry("History")
def _history():
    sand = _sand()
    poured = rp.History.normal(rp.BCC(sand))
    uniform = rp.History.uniform(rp.Medium(sand.eta0, 0.0), sand, "filled in a bin")
    triangle = rp.Pile.normal(rp.BCC(sand)).polygon
    right = poured.medium_at(0.5)
    return {
        "interfaces": poured.interfaces,
        "band": poured.band([-1.0, 0.0, 1.0]),
        "medium_at(0.5)": [right.eta, right.mu],
        "szz(poured)": rp.Pile(triangle, poured).base_stress([0.0, 0.7]).szz,
        "szz(uniform)": rp.Pile(triangle, uniform).base_stress([0.0, 0.7]).szz,
    }


@_entry("NonlinearHistory")
def _nonlinear_history():
    pile = rp.Pile.normal(rp.IFE(_sand()))
    history = pile.history
    result = pile.march_solution(nx=64)
    return {
        "interfaces": history.interfaces,
        "apex_x": rp.NonlinearHistory(rp.IFE(_sand()), apex_x=0.3).apex_x,
        "march.force": result.force(),
        "march.szz": result.szz[::16],
    }


@_entry("Pile")
def _pile():
    pile = _fpa_pile()
    st = pile.base_stress([0.0, 0.5, 1.0])
    inside = pile.stress([0.2, -0.4], [0.3, 0.2])
    top = pile.truncate(0.5)
    one = pile.one_sided(15)
    osl = rp.Pile.normal(rp.OSL(_sand(33), eta=0.9), height=2.0, apex_x=0.5)
    return {
        "weight": pile.weight,
        "area": pile.area,
        "height": pile.height,
        "base_force": pile.base_force(),
        "base_stress.szz": st.szz,
        "base_stress.sxz": st.sxz,
        "base_stress.sxx": st.sxx,
        "stress.szz": inside.szz,
        "stress.sxz": inside.sxz,
        "upsilon": pile.upsilon([0.2, -0.4], [0.3, 0.2]),
        "psi": pile.psi([0.2, -0.4], [0.3, 0.2]),
        "base_breakpoints": pile.base_breakpoints(),
        "truncate(0.5).weight": top.weight,
        "truncate(0.5).base_force": top.base_force(),
        "one_sided(15).weight": one.weight,
        "one_sided(15).base_stress.szz": one.base_stress([-1.0, 0.0]).szz,
        "OSL(33, 0.9) h=2.weight": osl.weight,
        "OSL(33, 0.9) h=2.base_stress.szz": osl.base_stress([0.0, 0.5, 2.0]).szz,
        "asymmetric(25, 30).base_stress.szz": pile.asymmetric(25, 30).base_stress([0.0, 0.5]).szz,
        "flatten(20).base_stress.szz": pile.flatten(20).base_stress([0.0, 0.5]).szz,
    }


@_entry("Support")
def _support():
    pile = _fpa_pile()
    culvert = rp.Support(shapely.box(*CULVERT))
    buried = pile.with_supports(culvert)
    rough = pile.with_supports(rp.Support(shapely.box(*CULVERT), friction=0.5))
    return {
        "support_force(0)": buried.support_force(0),
        "base_force": buried.base_force(),
        "weight": buried.weight,
        "friction=0.5.support_force(0)": rough.support_force(0),
    }


@_entry("Traction")
def _traction():
    pile = _fpa_pile()
    half = 0.5 * pile.material.c
    cut = pile.traction(shapely.LineString([(-half, 0.5), (half, 0.5)]), n=5)
    return {
        "s": cut.s,
        "x": cut.x,
        "fz": cut.fz,
        "fx": cut.fx,
        "normal": cut.normal,
        "shear": cut.shear,
        "resultant": cut.resultant,
        "friction_needed": cut.friction_needed,
    }


@_entry("TunnelLoad")
def _tunnel_load_class():
    load = rp.tunnel_load(_fpa_pile(), shapely.box(*CULVERT))
    return {
        "vertical": load.vertical,
        "horizontal": load.horizontal,
        "overburden": load.overburden,
        "weight": load.weight,
        "by_history": [f for pair in load.by_history.values() for f in pair],
    }


@_entry("tunnel_load")
def _tunnel_load():
    load = rp.tunnel_load(_sand(), shapely.box(*CULVERT), n_eta=3)
    return {
        "vertical": load.vertical,
        "overburden": load.overburden,
        "by_history.fz": [fz for _, fz in load.by_history.values()],
    }


# ----------------------------------------------------------------------- plane profiles


@_entry("normal_profile")
def _normal_profile():
    fpa = rp.normal_profile(rp.FPA(_sand()), [0.0, 1 / 3, 0.8])
    osl = rp.normal_profile(rp.OSL(_sand(33), eta=0.8), [0.0, 0.4, 0.9])
    return {
        "FPA.szz": fpa.szz,
        "FPA.szr": fpa.szr,
        "OSL(33, 0.8).szz": osl.szz,
        "OSL(33, 0.8).srr": osl.srr,
        "OSL(33, 0.8).b0": osl.b0,
    }


@_entry("normal_profile")
def _normal_profile_ife():
    ife = rp.normal_profile(rp.IFE(_sand()), [0.0, 0.3, 0.9])
    return {"IFE.szz": ife.szz, "IFE.b0": ife.b0, "IFE.S0": ife.S0}


@_entry("closed_form")
def _closed_form():
    bcc = rp.BCC(_sand())
    prof = rp.closed_form(bcc, [0.0, bcc.S0, 0.8])
    osl = rp.closed_form(rp.OSL(_sand(), eta=1.2), [0.0, 0.3, 0.9])
    return {
        "BCC.szz": prof.szz,
        "BCC.szr": prof.szr,
        "BCC.srr": prof.srr,
        "BCC.S0": prof.S0,
        "BCC.b0": prof.b0,
        "OSL(1.2).szz": osl.szz,
        "OSL(1.2).upsilon": osl.upsilon,
    }


@_entry("Profile")
def _profile():
    prof = rp.normal_profile(rp.FPA(_sand()), [0.0, 1 / 6, 1 / 3, 2 / 3])
    return {
        "S": prof.S,
        "szz": prof.szz,
        "szr": prof.szr,
        "srr": prof.srr,
        "upsilon": prof.upsilon,
        "psi": prof.psi,
        "S0": prof.S0,
        "b0": prof.b0,
        "error": prof.error,
    }


@_entry("trollope_profile")
def _trollope():
    sand = _sand()
    S = [0.0, 0.25, 0.5, 0.75]
    return {
        "k=1": rp.trollope_profile(sand, 1.0, S).szz,
        "k=0.5": rp.trollope_profile(sand, 0.5, S).szz,
        "k=0.5, c0=0.4": rp.trollope_profile(sand, 0.5, S, c0=0.4).szz,
    }


@_entry("edwards_oakeshott_profile")
def _edwards_oakeshott():
    S = [0.0, 0.3, 0.7, 1.0]
    return {
        "plane": rp.edwards_oakeshott_profile(S).szz,
        "cone": rp.edwards_oakeshott_profile(S, "cone").szz,
    }


@_entry("ComparisonProfile")
def _comparison_profile():
    prof = rp.trollope_profile(_sand(), 0.5, [0.0, 0.5])
    return {"S": prof.S, "szz": prof.szz}


# ------------------------------------------------------------------- loads and the rays


@_entry("Rays")
def _rays():
    rays = _fpa_pile().green(0.2, 0.5)
    return {
        "x_start": rays.x_start,
        "y_start": rays.y_start,
        "x_end": rays.x_end,
        "y_end": rays.y_end,
        "slope": rays.slope,
        "amplitude": rays.amplitude,
        "reaches_base": rays.reaches_base,
        "x_base": rays.x_base,
        "base_amplitude": rays.base_amplitude,
    }


@_entry("PointLoad")
def _point_load():
    resp = _fpa_pile().load_response(rp.PointLoad(0.2, 0.5, 1.0))
    return {
        "delta_force": resp.delta_force,
        "delta_x": resp.delta_x,
        "delta_slope": resp.delta_slope,
        "force": resp.force(),
    }


@_entry("SurfaceLoad")
def _surface_load():
    footing = rp.SurfaceLoad(-0.1, 0.1, 2.0)
    resp = _fpa_pile().load_response(footing)
    return {
        "weight": footing.weight,
        "force": resp.force(),
        "base_stress.szz": resp.base_stress([0.0, 0.3, 0.9]).szz,
    }


@_entry("AreaLoad")
def _area_load():
    block = rp.AreaLoad(shapely.box(-0.2, 0.1, 0.2, 0.3), 3.0)
    resp = _fpa_pile().load_response(block)
    return {"force": resp.force(), "base_stress.szz": resp.base_stress([0.0, 0.3, 0.9]).szz}


@_entry("LoadResponse")
def _load_response():
    resp = _fpa_pile().load_response(rp.PointLoad(0.2, 0.5, 1.0), rp.SurfaceLoad(-0.1, 0.1, 2.0))
    st = resp.stress([0.1, -0.3], [0.2, 0.1])
    return {
        "weight": resp.weight,
        "net_force": resp.net_force(),
        "force(0, 10)": resp.force(0.0, 10.0),
        "base_stress.szz": resp.base_stress([-0.5, 0.05, 0.6]).szz,
        "stress.szz": st.szz,
        "stress.sxz": st.sxz,
    }


# --------------------------------------------------------------- stresses and stability


@_entry("Stress")
def _stress():
    st = _fpa_pile().base_stress([0.5, 1.2])
    own = rp.Stress(1.0, 0.2, 0.5)
    return {
        "szz": st.szz,
        "sxz": st.sxz,
        "sxx": st.sxx,
        "P": st.P,
        "R": st.R,
        "psi": st.psi,
        "upsilon(30)": st.upsilon(30),
        "Stress(1, 0.2, 0.5).P": own.P,
        "Stress(1, 0.2, 0.5).R": own.R,
        "Stress(1, 0.2, 0.5).psi": own.psi,
        "Stress(1, 0.2, 0.5).upsilon(33)": own.upsilon(33),
    }


@_entry("upsilon")
def _upsilon_function():
    # (0, 0, 0): no stress, NaN by design; (-1, 0, -1): tension, infinite by design
    return {
        "values": rp.upsilon(
            [1.0, 1.0, 1.0, 0.0, -1.0], [0.0, 0.0, 0.2, 0.0, 0.0], [1 / 3, 1.0, 0.5, 0.0, -1.0], 30
        ),
        "phi=40": rp.upsilon(1.0, 0.3, 0.4, 40),
    }


@_entry("psi")
def _psi_function():
    return {
        "values": rp.psi(
            [1.0, 0.5, 1.0, 1.0, 1.0], [0.0, 0.0, 0.5, -0.5, 0.2], [0.5, 1.0, 1.0, 1.0, 0.4]
        )
    }


@_entry("Stability")
def _stability_class():
    report = rp.stability(_fpa_pile(), n=20)
    return {
        "max_upsilon": report.max_upsilon,
        "where": report.where,
        "yield_fraction": report.yield_fraction,
        "stable": report.stable,
        "upsilon[10]": report.upsilon[10],
    }


@_entry("stability")
def _stability_function():
    pile = _fpa_pile()
    steep = rp.stability(pile.one_sided(25))  # the default grid, n = 150
    gentle = rp.stability(pile.one_sided(15), n=20)
    return {
        "one_sided(25).max_upsilon": steep.max_upsilon,
        "one_sided(25).yield_fraction": steep.yield_fraction,
        "one_sided(25).stable": steep.stable,
        "one_sided(15).max_upsilon": gentle.max_upsilon,
        "one_sided(15).stable": gentle.stable,
    }


@_entry("beta_max")
def _beta_max():
    return {
        "30": rp.beta_max(30),
        "33": rp.beta_max(33),
        "45": rp.beta_max(45),
    }


@_entry("tilted_repose")
def _tilted_repose():
    return {
        "30, 0": rp.tilted_repose(30, 0),
        "30, 10": rp.tilted_repose(30, 10),
        "33, 5": rp.tilted_repose(33, 5),
    }


# ------------------------------------------------------------------------ marches (2D)


@_entry("march")
def _march():
    pile = _fpa_pile()
    res = rp.march(pile, nx=200)
    return {
        "force": res.force(),
        "base_stress.szz": res.base_stress([0.0, 0.5, 1.0]).szz,
        "leaked": res.leaked,
    }


@_entry("MarchResult")
def _march_result():
    res = rp.march(_fpa_pile(), nx=64)
    return {
        "x": res.x[::16],
        "edges": res.edges[::16],
        "szz": res.szz[::16],
        "sxz": res.sxz[::16],
        "sxx": res.sxx[::16],
        "nz": res.nz,
        "dx": res.dx,
        "leaked": res.leaked,
        "levels": res.levels[::8],
        "field_szz.sum": res.field_szz.sum(),
        "stress.szz": res.stress([0.2, -0.3], [0.3, 0.5]).szz,
    }


# ------------------------------------------------------------------------------- cones


@_entry("Secondary")
def _secondary():
    fpa = rp.FPA(_sand())
    return {f"{type(d).__name__}.D(0)": d.D(0.0, fpa) for d in (rp.D1(), rp.D2(), rp.D3(0.0))}


@_entry("D1")
def _d1():
    fpa = rp.FPA(_sand())
    return {"D": rp.D1().D(np.array([0.0, 0.2]), fpa), "dD": rp.D1().dD(np.array([0.0, 0.2]), fpa)}


@_entry("D2")
def _d2():
    fpa = rp.FPA(_sand())
    return {"D": rp.D2().D(np.array([0.0, 0.2]), fpa), "dD": rp.D2().dD(np.array([0.0, 0.2]), fpa)}


@_entry("D3")
def _d3():
    bcc = rp.BCC(_sand())
    d3 = rp.D3(0.5)
    return {
        "mu_tilde": d3.mu_tilde,
        "D": d3.D(np.array([0.0, 0.2]), bcc),
        "dD": d3.dD(np.array([0.0, 0.2]), bcc),
    }


@_entry("cone_profile")
def _cone_profile():
    S = np.linspace(0, 1, 5)
    d1 = rp.cone_profile(rp.FPA(_sand(33)), secondary="D1", S=S)
    d2 = rp.cone_profile(rp.FPA(_sand(33)), "D2", S)
    bcc = rp.cone_profile(rp.BCC(_sand()), "D1", S)
    ife = rp.cone_profile(rp.IFE(_sand()), "D1", S)
    return {
        "FPA(33) + D1.szz": d1.szz,
        "FPA(33) + D1.b0": d1.b0,
        "FPA(33) + D2.szz": d2.szz,
        "FPA(33) + D2.scc": d2.scc,
        "BCC + D1.szz": bcc.szz,
        "BCC + D1.S0": bcc.S0,
        "IFE + D1.szz": ife.szz,
        "IFE + D1.b0": ife.b0,
    }


@_entry("ConeProfile")
def _cone_profile_class():
    S = np.linspace(0, 1, 201)
    prof = rp.cone_profile(rp.FPA(_sand()), "D1", S)
    r, p = prof.base_pressure(10.0, 1600.0)
    norm = prof.normalised()
    return {
        "b0": prof.b0,
        "S0": prof.S0,
        "c": prof.c,
        "error": prof.error,
        "szz": prof.szz[::50],
        "szr": prof.szr[::50],
        "srr": prof.srr[::50],
        "scc": prof.scc[::50],
        "upsilon": prof.upsilon[::50],
        "psi": prof.psi[::50],
        "base_pressure.r": r[::100],
        "base_pressure.p": p[::100],
        "normalised": norm[::100],
    }


@_entry("Cone")
def _cone():
    cone = _fpa_cone(33)
    part = cone.truncate(0.6)  # marched: on a coarse grid, to stay cheap
    part.march_nr = 64
    st = cone.stress([0.0, 0.4], [0.2, 0.3])
    return {
        "weight": cone.weight,
        "volume": cone.volume,
        "height": cone.height,
        "base_force": cone.base_force(),
        "truncate(0.6).weight": part.weight,
        "truncate(0.6).base_force": part.base_force(),
        "truncate(0.6).base_stress.szz": part.base_stress([0.0, 0.5]).szz,
        "stress.szz": st.szz,
        "stress.srr": st.srr,
        "upsilon": cone.upsilon([0.0, 0.4], [0.2, 0.3]),
    }


@_entry("ConeStress")
def _cone_stress():
    st = _fpa_cone().base_stress([0.0, 0.5, 1.5])
    return {
        "szz": st.szz,
        "szr": st.szr,
        "srr": st.srr,
        "scc": st.scc,
        "P": st.P,
        "R": st.R,
        "psi": st.psi,
        "upsilon(30)": st.upsilon(30),
        "upsilon(30, three_d)": st.upsilon(30, three_d=True),
    }


@_entry("ConeStability")
def _cone_stability():
    report = _fpa_cone().stability()  # the default grid, n = 120
    return {
        "stable": report.stable,
        "max_upsilon": report.max_upsilon,
        "where": report.where,
        "upsilon[60]": report.upsilon[60][::10],
    }


@_entry("march_cone")
def _march_cone():
    res = rp.march_cone(rp.FPA(_sand()), "D1", nr=50)
    return {"r": res.r[::10], "szz": res.szz[::10], "srz": res.srz[::10], "nz": res.nz}


@_entry("ConeMarchResult")
def _cone_march_result():
    res = rp.march_cone(rp.BCC(_sand()), "D2", nr=40)
    dr = res.r[1] - res.r[0]
    return {"weight": 2 * np.pi * np.sum(res.r * res.szz) * dr, "szz": res.szz[::10]}


@_entry("march_axisym")
def _march_axisym():
    res = rp.march_axisym(_fpa_cone(), nr=50)
    return {
        "force": res.force(),
        "axis_value(szz)": res.axis_value(res.szz),
        "leaked": res.leaked,
    }


@_entry("AxisymMarch")
def _axisym_march():
    res = rp.march_axisym(_fpa_cone(33, "D2"), nr=40)
    return {
        "r": res.r[::10],
        "edges": res.edges[::10],
        "szz": res.szz[::10],
        "srz": res.srz[::10],
        "nz": res.nz,
        "dr": res.dr,
        "leaked": res.leaked,
        "base": res.base([0.0, 0.7]),
        "at": res.at([0.2, 0.6], [0.3, 0.2]),
    }


@_entry("crater_repose")
def _crater_repose():
    # BCC: cheap (FPA's wall is set by its plane beta_max, an engine search: in the slow set)
    return {"BCC(33) + D2": rp.crater_repose(rp.BCC(_sand(33)), "D2", nr=32)}


@_entry("CraterRepose")
def _crater_repose_class():
    res = rp.crater_repose(rp.BCC(_sand()), "D1", nr=32, full=True)
    return {"angle": res.angle, "face": res.face, "depth": res.depth, "resolution": res.resolution}


# ------------------------------------------------------------- data, fits, comparisons


@_entry("load_measurements")
def _load_measurements():
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "base.csv")
        with open(path, "w") as f:
            for line in ["r/R,pressure", "# a measured dip", "0,0.9", "0.3,1.2", "1,0"]:
                print(line, file=f)
        r, p = rp.load_measurements(path)
    return {"r": r, "p": p}


def _numeric_facts(ref):
    return {
        key: q.value
        for key, q in sorted(ref.facts.items())
        if isinstance(q.value, (int, float)) and not isinstance(q.value, bool)
    }


@_entry("reference_data")
def _reference_data():
    out = {"len": len(rp.reference_data)}
    for key, ref in rp.reference_data.items():
        for fact, value in _numeric_facts(ref).items():
            out[f"{key}.{fact}"] = value
    return out


@_entry("Reference")
def _reference():
    ref = rp.reference_data["smid_novosad_1981"]
    return {"len(facts)": len(ref.facts), "len(findings)": len(ref.findings)}


@_entry("Quantity")
def _quantity():
    q = rp.reference_data["smid_novosad_1981"].facts["central_dip"]
    return {"value": q.value}


def _noisy_osl():
    x = np.linspace(0, 0.95, 20)
    p = 3.0 * rp.closed_form(rp.OSL(_sand(), eta=1.2), x).szz
    return x, p * (1 + 0.01 * np.sin(40 * x))


@_entry("fit_profile")
def _fit_profile():
    x, p = _noisy_osl()
    res = rp.fit_profile(x, p, family="OSL", phi=30.0, sigma=0.01)
    return {
        "eta": res.params["eta"],
        "scale": res.params["scale"],
        "stderr.eta": res.stderr["eta"],
        "chisqr": res.chisqr,
    }


@_entry("FitResult")
def _fit_result():
    x, p = _noisy_osl()
    res = rp.fit_profile(x, p, family="OSL", phi=30.0, sigma=0.01)
    return {
        "params": [res.params[k] for k in sorted(res.params)],
        "stderr": [res.stderr[k] for k in sorted(res.stderr)],
        "redchi": res.redchi,
        "aic": res.aic,
        "bic": res.bic,
        "ndata": res.ndata,
        "nvarys": res.nvarys,
        "residuals": res.residuals[::5],
        "predict": res.predict([0.0, 0.5, 0.9]),
    }


@_entry("compare_models")
def _compare_models():
    x = np.linspace(0, 0.95, 20)
    p = rp.closed_form(rp.FPA(_sand(33)), x).szz
    cmp = rp.compare_models(x, p * (1 + 0.01 * np.sin(40 * x)), phi=33.0)
    return {
        "best.aic": cmp.best.aic,
        "best.params": [cmp.best.params[k] for k in sorted(cmp.best.params)],
        "aic": [r.aic for r in cmp.results],
    }


@_entry("ModelComparison")
def _model_comparison():
    x, p = _noisy_osl()
    cmp = rp.compare_models(x, p, families=("OSL", "BCC"), phi=30.0, sigma=0.01)
    return {
        "len(results)": len(cmp.results),
        "chisqr": [r.chisqr for r in cmp.results],
        "best.params": [cmp.best.params[k] for k in sorted(cmp.best.params)],
    }


# ---------------------------------------------------------- warnings and errors, numbers


@_entry("FitWarning")
def _fit_warning():
    m = _sand()
    x = np.linspace(0, 0.95, 12)
    p = rp.closed_form(rp.OSL(m, eta=m.eta_max), x).szz  # on the passive bound
    res = rp.fit_profile(x, p, family="OSL", phi=30.0)
    return {"eta": res.params["eta"], "scale": res.params["scale"]}


@_entry("CoulombWarning")
def _coulomb_warning():
    osl = rp.OSL(_sand(33), eta=0.6)
    prof = rp.cone_profile(osl, "D3", np.linspace(0, 1, 5), mu_tilde=osl.mu + 0.3)
    return {"yield_ranges": prof.yield_ranges, "szz": prof.szz}


@_entry("FallbackWarning")
def _fallback_warning():
    osl = rp.OSL(_sand(), eta=0.35)
    prof = rp.cone_profile(osl, "D2", np.linspace(0, 1, 5), nr=32)
    return {"szz": prof.szz, "b0": prof.b0}


@_entry("AxisWarning")
def _axis_warning():
    crater = _fpa_cone().crater(0.3, 15)
    crater.march_nr = 32
    return {"crater.base_stress.szz": crater.base_stress([0.0, 0.5]).szz}


@_entry("InadmissibleShapeError")
def _inadmissible_shape_error():
    try:
        _fpa_pile().carve(shapely.box(-1, 0, 0.5, 0.3))
    except rp.InadmissibleShapeError as exc:
        return {"slope": exc.slope, "edge": exc.edge}
    raise AssertionError("carving the flank must be refused")


@_entry("AxisFocusingError")
def _axis_focusing_error():
    crater = _fpa_cone(30, "D2").crater(0.3, 15)
    try:
        rp.march_axisym(crater, nr=32)
    except rp.AxisFocusingError as exc:
        return {"K": exc.K}
    raise AssertionError("the FPA + D2 crater must be refused")


# ------------------------------------------- the same calls with their default resolution
# (slow: a march on its default grid takes 0.2 to 0.8 s; these freeze the defaults too)


@_entry("march", slow=True)
def _march_default():
    res = rp.march(_fpa_pile())  # nx = 800
    return {"default nx.base_stress.szz": res.base_stress([0.0, 0.5, 1.0]).szz}


@_entry("NonlinearHistory", slow=True)
def _nonlinear_history_default():
    pile = rp.Pile.normal(rp.IFE(_sand()))
    return {"default march.base_stress.szz": pile.base_stress([0.0, 0.5]).szz}


@_entry("Cone", slow=True)
def _cone_default():
    part = _fpa_cone(33).truncate(0.6)  # march_nr = 400
    return {
        "truncate(0.6).default march.base_stress.szz": part.base_stress([0.0, 0.5]).szz,
        "truncate(0.6).default march.base_force": part.base_force(),
    }


@_entry("tunnel_load", slow=True)
def _tunnel_load_default():
    load = rp.tunnel_load(_sand(), shapely.box(*CULVERT))  # n_eta = 7
    return {
        "default n_eta.vertical": load.vertical,
        "default n_eta.by_history.fz": [fz for _, fz in load.by_history.values()],
    }


@_entry("crater_repose", slow=True)
def _crater_repose_default():
    res = rp.crater_repose(rp.FPA(_sand()), "D1", full=True)
    return {
        "FPA + D1, default nr.angle": res.angle,
        "FPA + D1, default nr.face": res.face,
        "FPA + D1, nr=100": rp.crater_repose(rp.FPA(_sand()), "D1", nr=100),
    }


@_entry("march_cone", slow=True)
def _march_cone_default():
    res = rp.march_cone(rp.FPA(_sand()), "D1")  # nr = 400
    return {"default nr.szz": res.szz[::100], "default nr.nz": res.nz}


@_entry("march_axisym", slow=True)
def _march_axisym_default():
    res = rp.march_axisym(_fpa_cone())  # nr = 400
    return {"default nr.force": res.force(), "default nr.axis_value(szz)": res.axis_value(res.szz)}


@_entry("FallbackWarning", slow=True)
def _fallback_default():
    prof = rp.cone_profile(rp.OSL(_sand(), eta=0.35), "D2", np.linspace(0, 1, 5))  # nr = 400
    return {"default nr.szz": prof.szz}


@_entry("compare_models", slow=True)
def _compare_models_cone():
    r = np.linspace(0, 0.95, 15)
    p = rp.cone_profile(rp.FPA(_sand(33)), "D2", r).szz
    cmp = rp.compare_models(r, p, geometry="cone", families=["FPA", "BCC"], phi=33.0)
    return {"cone.aic": [res.aic for res in cmp.results]}


@_entry("fit_profile", slow=True)
def _fit_profile_cone():
    r = np.linspace(0, 0.95, 15)
    truth = rp.cone_profile(rp.OSL(_sand(33), eta=0.9), "D1", r).szz
    res = rp.fit_profile(
        r, 2.0 * truth, geometry="cone", family="OSL", secondary="D1", phi=33.0, sigma=0.01
    )
    return {"cone.eta": res.params["eta"], "cone.scale": res.params["scale"]}


@_entry("beta_max", slow=True)
def _beta_max_engine():
    return {
        "engine": rp.beta_max(30, method="engine"),
        "engine, OSL(0.8)": rp.beta_max(30, method="engine", closure=rp.OSL(_sand(), eta=0.8)),
    }


# ---------------------------------------------------- the refusals the docstrings show
# (name of the error class: a call that raises it)


def _bowtie():
    from shapely.geometry import Polygon

    history = rp.History.normal(rp.FPA(_sand()))
    rp.Pile(Polygon([(0, 0), (1, 1), (1, 0), (0, 1)]), history)


def _ill_posed():
    from shapely.geometry import Polygon

    left, right = rp.Medium(1.0, -1.0), rp.Medium(1.0, 1.0)
    tri = Polygon([(-3, 0), (3, 0), (0, 1)])
    a = tri.intersection(Polygon([(-5, 0), (1, 0), (0, 1), (-5, 1)]))
    rp.Pile.from_regions([(a, left), (tri.difference(a), right)], material=_sand())


def _at_rankine_limit():
    sand = _sand()
    rp.beta_max(30, method="engine", closure=rp.OSL(sand, eta=sand.eta_min))


REFUSALS = {
    "RaypileError": lambda: rp.Material(120),
    "InvalidInputError": lambda: rp.OSL(_sand()),
    "InputTypeError": lambda: rp.FPA(30),
    "NonFiniteInputError": lambda: rp.Material(float("nan")),
    "AngleRangeError": lambda: rp.Material(95),
    "CoulombBoundsError": lambda: rp.OSL(_sand(), eta=5),
    "InvalidGeometryError": _bowtie,
    "OutsideMaterialError": lambda: _fpa_pile().green(5, 5),
    "HistoryError": lambda: rp.History.normal(rp.IFE(_sand())),
    "IllPosedInterfaceError": _ill_posed,
    "InadmissibleShapeError": lambda: _fpa_pile().carve(shapely.box(-1, 0, 0.5, 0.3)),
    "AxisFocusingError": lambda: rp.march_axisym(_fpa_cone(30, "D2").crater(0.3, 15), nr=32),
    "ConvergenceError": _at_rankine_limit,
    "SupportedRangeError": lambda: rp.Pile.normal(rp.FPA(_sand()), 1e150),
}
