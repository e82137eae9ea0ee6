"""Non-linear closures (IFE, the |U| form of FPA, a user's C(U)) on the generalised march.

Independent references: the IFE shooting solution of the RSF ODE (``normal_profile``), the
exact ray engine (for closures that are linear, or coincide with a linear one), force
balance, and the paper's statement about the one-sided pile under the |U| form.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from strategies import carved_polygons, closures

import raypile as rp

SAND = rp.Material(30)


def _l1(a, b):
    return float(np.sum(np.abs(a - b)) / np.sum(np.abs(b)))


class UserOSL(rp.Closure):
    """An OSL closure written as a user's closure: the march does not know it is linear."""

    name = "user OSL"

    def __init__(self, material, eta, mu):
        super().__init__(material)
        self.eta, self.mu = eta, mu

    def C(self, U):
        return self.eta + self.mu * np.asarray(U, dtype=float)

    def dC(self, U):
        return np.full_like(np.asarray(U, dtype=float), self.mu)


# ----------------------------------------------------------------------------- IFE
@pytest.mark.slow
@pytest.mark.parametrize("phi", [15.0, 30.0, 45.0])
def test_ife_normal_pile_reproduces_the_shooting_profile(phi):
    sand = rp.Material(phi)
    ife = rp.IFE(sand)
    pile = rp.Pile.normal(ife, height=1.0)
    prof = rp.normal_profile(ife, np.linspace(0.0, 1.0, 4001))
    errs, shears = [], []
    for nx in (200, 800):
        r = pile.march_solution(nx)
        exact = np.interp(np.abs(r.x) / sand.c, prof.S, prof.szz, right=0.0)
        errs.append(_l1(r.szz, exact))
        shear = np.sign(r.x) * np.interp(np.abs(r.x) / sand.c, prof.S, prof.sxz, right=0.0)
        shears.append(np.sum(np.abs(r.sxz - shear)) / np.sum(exact))
    # the issue asks for 1e-3; measured at 800 cells: szz 1.6e-5, 3.4e-5, 5.3e-5 and sxz
    # 4.4e-5, 5.1e-5, 4.8e-5 at 15, 30, 45 deg (5x: 2.7e-4, 2.6e-4)
    assert errs[1] < 3e-4 and shears[1] < 3e-4
    # converging: x4 refinement, second order inside gives 16, the free surface (a slip line,
    # where the limiter clips) first order, 4; the bound 2.5 is order 0.66, the rate of a
    # limited scheme at a jump. Measured 6.9-7.0 for szz, 6.5-6.9 for sxz (order 1.4)
    assert errs[0] / errs[1] > 2.5 and shears[0] / shears[1] > 2.5
    # inside, on the level y = 0.4 (depth 0.6): sigma = rho g z s(S)
    x = np.linspace(-0.55 * sand.c, 0.55 * sand.c, 201)
    st_ = pile.stress(x, np.full_like(x, 0.4))
    assert st_.method == "march"
    exact = 0.6 * np.interp(np.abs(x) / (0.6 * sand.c), prof.S, prof.szz)
    assert _l1(st_.szz, exact) < 5e-4
    # IFE: every stress state the march returns is at incipient failure
    ups = pile.upsilon(x, np.full_like(x, 0.4))
    np.testing.assert_allclose(ups, 1.0, atol=1e-9)


@pytest.mark.slow
def test_ife_weight_is_carried():
    pile = rp.Pile.normal(rp.IFE(SAND), height=1.0)
    force = pile.base_force()
    fz, fx = force.fz, force.fx
    assert abs(fz / pile.weight - 1.0) < 1e-6
    assert abs(fx) < 1e-9 * pile.weight


@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(
    phi=st.floats(15.0, 45.0),
    kind=st.sampled_from(["truncate", "crater", "flatten", "terraced"]),
    t=st.floats(0.25, 0.8),
)
def test_carved_ife_piles_carry_their_weight(phi, kind, t):
    pile = rp.Pile.normal(rp.IFE(rp.Material(phi)), height=1.0)
    part = {
        "truncate": lambda: pile.truncate(t),
        "crater": lambda: pile.crater(0.5 * t, phi * t),
        "flatten": lambda: pile.flatten(phi * t),
        "terraced": lambda: pile.terraced([0.3 * t, 0.6 * t], 0.1 * pile.material.c * t),
    }[kind]()
    r = part.march_solution(400)
    assert abs(r.force().fz / part.weight - 1.0) < 1e-6
    assert abs(r.force().fx) < 1e-9 * part.weight
    assert r.leaked < 1e-3
    b = part.base_stress(np.linspace(*part.polygon.bounds[::2], 50))
    assert b.method == "march" and np.all(np.isfinite(b.error))


# ------------------------------------------------------------------ the |U| form of FPA
@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(
    phi=st.floats(15.0, 45.0),
    kind=st.sampled_from(["normal", "truncate", "flatten"]),
    t=st.floats(0.3, 0.8),
    height=st.floats(0.5, 2.0),
    apex=st.floats(-1.0, 1.0),
)
def test_abs_form_agrees_with_fixed_axes_on_symmetric_piles(phi, kind, t, height, apex):
    sand = rp.Material(phi)

    def carve(p):
        return {
            "normal": lambda: p,
            "truncate": lambda: p.truncate(t * height),
            "flatten": lambda: p.flatten(phi * t),
        }[kind]()

    fixed = carve(rp.Pile.normal(rp.FPA(sand), height, apex))
    absf = carve(rp.Pile.normal(rp.FPA(sand, form="abs"), height, apex))
    r = absf.march_solution(800)
    # against the exact rays: measured 1.0e-4 (default examples), 2.1e-4 (HYPOTHESIS_PROFILE=dev)
    assert _l1(r.szz, fixed.base_stress(r.x).szz) < 1.5e-3
    # and the very march of the fixed-axes media: everywhere the sign of the shear picks the
    # medium the history gave (sign(sxz) = sign(x - apex))
    lin = rp.march(fixed, nx=800)
    assert _l1(r.szz, lin.szz) < 1e-12


@pytest.mark.slow
def test_the_forms_differ_under_a_crater():
    """A symmetric pile, yet not equivalent: beside the crater's walls the shear changes
    sign inside a half of the pile, and the |U| form switches medium there."""
    fixed = rp.Pile.normal(rp.FPA(SAND)).crater(0.3, 12.0)
    absf = rp.Pile.normal(rp.FPA(SAND, form="abs")).crater(0.3, 12.0)
    r = absf.march_solution(800)
    lin = rp.march(fixed, nx=800)
    # the march's own error: measured 2.3e-4 (5x: 1.1e-3)
    assert _l1(lin.szz, fixed.base_stress(lin.x).szz) < 1.2e-3
    # the forms differ by 1.3e-2: the bound is 5x below that, twice the bound above
    assert _l1(r.szz, lin.szz) > 2.5e-3
    y = r.levels[:, None] * np.ones_like(r.x)[None, :]
    X = np.ones_like(r.levels)[:, None] * r.x[None, :]
    wrong = (r.field_szz > 1e-3) & (np.sign(r.field_sxz) != np.sign(X)) & (np.abs(X) > 0.05)
    assert wrong.any() and np.all(y[wrong] < 1.0)


@pytest.mark.slow
@pytest.mark.parametrize("phi", [20.0, 30.0, 40.0])
def test_one_sided_pile_at_repose_stands_under_the_abs_form(phi):
    """Sec. 4: with s_xx/s_zz = 1 - 2 tan(phi) |U| the one-sided pile of Fig. 10 stands with
    its new face at beta = phi, and its stress is the normal pile's about its own apex."""
    sand = rp.Material(phi)
    c = sand.c
    one = rp.Pile.normal(rp.FPA(sand, form="abs"), height=1.0).one_sided(phi)
    ref = rp.Pile.normal(rp.FPA(sand), height=0.5, apex_x=-c / 2)
    x = np.linspace(-c, 0.0, 401)
    b = one.base_stress(x)
    assert b.method == "march"
    assert _l1(b.szz, ref.base_stress(x).szz) < 1e-3
    X, Y = np.meshgrid(np.linspace(-c, 0, 41), np.linspace(0.02, 0.45, 23))
    s1, s2 = one.stress(X, Y), ref.stress(X, Y)
    both = ~np.isnan(s1.szz) & ~np.isnan(s2.szz)
    assert _l1(s1.szz[both], s2.szz[both]) < 3e-3  # measured 5.4e-4 at most (40 deg)
    assert _l1(s1.sxz[both], s2.sxz[both]) < 5e-3 * np.sum(np.abs(s2.szz[both])) / np.sum(
        np.abs(s2.sxz[both])
    )
    assert one.stability(40).stable
    # fixed principal axes: the same shape yields (beta_max < phi), or cannot stand at all
    try:
        fixed = rp.Pile.normal(rp.FPA(sand), height=1.0).one_sided(phi)
    except rp.InadmissibleShapeError:
        pass
    else:
        assert not fixed.stability(40).stable
    # and the |U| form cannot go steeper than repose
    assert not rp.Pile.normal(rp.FPA(sand, form="abs"), 1.0).one_sided(phi + 3).stability(40).stable


def test_the_two_forms_differ_on_an_asymmetric_pile():
    """Fig. 10c (beta = 15 deg): the two forms give different base stresses."""
    fixed = rp.Pile.normal(rp.FPA(SAND)).one_sided(15)
    absf = rp.Pile.normal(rp.FPA(SAND, form="abs")).one_sided(15)
    x = np.linspace(*fixed.polygon.bounds[::2], 300)
    # measured 0.072; the |U| form's march estimates its own error at 6e-4 (L1): 0.01 is 7x
    # below the difference and 16x above that error
    assert _l1(absf.base_stress(x).szz, fixed.base_stress(x).szz) > 0.01
    for p in (fixed, absf):
        assert abs(p.base_force().fz / p.weight - 1) < 1e-6


def test_abs_form_closure_itself():
    fa = rp.FPA(SAND, form="abs")
    U = np.array([-0.3, -0.1, 0.0, 0.2])
    np.testing.assert_allclose(fa.C(U), 1.0 - 2.0 * SAND.tan_phi * np.abs(U))
    np.testing.assert_allclose(fa.dC(U), -2.0 * SAND.tan_phi * np.where(U >= 0, 1.0, -1.0))
    assert not fa.linear and rp.FPA(SAND).linear
    # on the right of a normal pile (U >= 0) it is the fixed-axes closure
    prof_abs = rp.normal_profile(fa, np.linspace(0, 1, 11))
    prof_fix = rp.normal_profile(rp.FPA(SAND), np.linspace(0, 1, 11))
    np.testing.assert_allclose(prof_abs.szz, prof_fix.szz, atol=1e-9)


# ------------------------------------------------------------ any closure, any pile
@pytest.mark.slow
@settings(max_examples=6, deadline=None)
@given(st.data())
def test_a_users_closure_on_carved_piles_matches_the_rays(data):
    """A linear closure the march does not know is linear (the non-linear code path, with
    the centreline's side rule) against the exact rays on random carved piles."""
    closure = data.draw(closures())
    height = data.draw(st.floats(0.5, 2.0))
    apex = data.draw(st.floats(-1.0, 1.0))
    poly = data.draw(carved_polygons(closure, height, apex))
    rays = rp.Pile.normal(closure, height, apex).carve(poly)
    user = rp.Pile.normal(UserOSL(closure.material, closure.eta, closure.mu), height, apex)
    user = user.carve(poly)
    assert user.nonlinear and not rays.nonlinear
    try:
        r = user.march_solution(800)
    except rp.InadmissibleShapeError as exc:
        # the march supports |U| <= 10 tan(phi) for a closure without a domain; the rays
        # show the refusal is right: the exact stress goes beyond that next to the point
        assert "beyond the range" in str(exc)
        x, y = exc.where
        d = 0.02 * height
        X, Y = np.meshgrid(np.linspace(x - d, x + d, 41), np.linspace(y - d, y + d, 41))
        s = rays.stress(X, Y)
        assert np.nanmax(np.abs(s.sxz / s.szz)) > 5.0 * closure.material.tan_phi
        return
    lin = rp.march(rays, nx=800)
    assert _l1(r.szz, lin.szz) < 1e-9  # the same scheme on the same waves
    minx, _, maxx, _ = rays.polygon.bounds
    if rays.height > 0.2 * height and rays.area > 0.1 * rays.height * (maxx - minx):
        # measured 8.6e-4 (default examples), up to 3.0e-3 in HYPOTHESIS_PROFILE=dev runs (a
        # face nearly parallel to a ray, where a jump runs along it): 5x
        assert _l1(r.szz, rays.base_stress(r.x).szz) < 1.5e-2
    assert abs(r.force().fz / rays.weight - 1) < 1e-6


# -------------------------------------------------------------- linear closures
@pytest.mark.parametrize(
    "build",
    [
        lambda f: rp.Pile.normal(f).truncate(0.5),
        lambda f: rp.Pile.normal(f).crater(0.4, 15),
        lambda f: rp.Pile.normal(f).one_sided(19),
        lambda f: rp.Pile.normal(f).asymmetric(30, 12),
    ],
    ids=["truncated", "crater", "one-sided", "fig11"],
)
def test_method_march_reproduces_the_rays_on_carved_piles(build):
    pile = build(rp.FPA(SAND))
    x = np.linspace(*pile.polygon.bounds[::2], 1001)
    m = pile.base_stress(x, method="march")
    r = pile.base_stress(x)
    assert r.method == "rays" and r.error is None and m.method == "march"
    # measured 4.9e-4 at most (the Fig. 11 pile; the others 4e-5 .. 2.7e-4): 5x
    assert _l1(m.szz, r.szz) < 2.5e-3
    # the error estimate is honest: no smaller than the actual error (in L1). It is twice the
    # difference from half the cells, so it covers the error if the march converges at order
    # >= 0.6; measured actual / estimate 0.23 .. 0.24 (0.54 on Fig. 11)
    assert np.sum(m.error) >= np.sum(np.abs(m.szz - r.szz))
    X, Y = np.meshgrid(np.linspace(*pile.polygon.bounds[::2], 60), np.linspace(0.01, 0.4, 20))
    a, b = pile.stress(X, Y, method="march"), pile.stress(X, Y)
    ok = ~np.isnan(b.szz)
    assert _l1(a.szz[ok], b.szz[ok]) < 3e-3


@pytest.mark.slow
def test_method_march_reproduces_the_rays_on_fabric_maps():
    f = rp.FPA(SAND)
    for pile in (rp.Pile.normal(f).pour(1.5, 0.8), rp.Pile.normal(f).pour(0.8, 1.0).pour(1.6, 1.0)):
        errs = [
            _l1(r.szz, pile.base_stress(r.x).szz) for r in map(pile.march_solution, (400, 1600))
        ]
        # cells take the medium at their centre, so inclined interfaces converge like dx: x4
        # refinement gives 4, the bound 2 is order 1/2. Measured errs[1] = 6.6e-4 and 9.9e-4
        # (bound 5x), errs[0] / errs[1] = 3.7 and 4.3
        assert errs[1] < 5e-3 and errs[0] / errs[1] > 2


@pytest.mark.slow
def test_march_converges_at_second_order_where_the_stress_is_smooth():
    for pile in (rp.Pile.normal(rp.FPA(SAND)), rp.Pile.normal(rp.OSL(SAND, eta=0.7)).truncate(0.6)):
        kinks = pile.base_breakpoints()
        errs = []
        for nx in (400, 1600):
            r = pile.march_solution(nx)
            far = np.min(np.abs(r.x[:, None] - kinks[None, :]), axis=1) > 0.1
            exact = pile.base_stress(r.x).szz
            errs.append(np.sum(np.abs(r.szz - exact)[far]) / np.sum(np.abs(exact[far])))
        # second order: x4 refinement divides the error by 16, first order by 4; the bound 8
        # (order 1.5) tells them apart. Measured 26.7 and 20.9 (order 2.37, 2.19)
        assert errs[0] / errs[1] > 8


@pytest.mark.slow
def test_method_auto_picks_the_solver():
    lin = rp.Pile.normal(rp.FPA(SAND))
    non = rp.Pile.normal(rp.IFE(SAND))
    assert lin.stress([0.0], [0.5]).method == "rays"
    assert non.stress([0.0], [0.5]).method == "march"
    assert lin.base_stress([0.0], method="march").method == "march"
    assert non.nonlinear and isinstance(non.history, rp.NonlinearHistory)
    assert not lin.nonlinear
    with pytest.raises(rp.HistoryError, match="method='march'"):
        non.stress([0.0], [0.5], method="rays")
    with pytest.raises(rp.HistoryError, match="fabric"):
        _ = non.fabric
    # carving keeps the closure and the centreline
    part = non.truncate(0.5)
    assert part.history.closure is non.history.closure and part.history.apex_x == 0.0


@pytest.mark.slow
def test_shapes_a_closure_cannot_carry_are_refused_naming_the_place():
    with pytest.raises(rp.InadmissibleShapeError, match=r"steeper \(35 deg\)") as info:
        rp.Pile.normal(rp.IFE(SAND)).one_sided(35)
    assert info.value.edge is not None
    with pytest.raises(rp.InadmissibleShapeError, match="free surface from") as info:
        rp.Pile.normal(rp.FPA(SAND, form="abs")).one_sided(75).base_stress([-0.5])
    assert info.value.edge is not None
    # an IFE pile at repose on one side stands: it is the normal IFE pile about its apex
    one = rp.Pile.normal(rp.IFE(SAND)).one_sided(30)
    ref = rp.Pile.normal(rp.IFE(SAND), height=0.5, apex_x=-SAND.c / 2)
    x = np.linspace(-SAND.c, 0, 301)
    assert _l1(one.base_stress(x).szz, ref.base_stress(x).szz) < 1e-3


@pytest.mark.slow
def test_cli_base_with_a_non_linear_closure(tmp_path, capsys):
    import json

    from raypile.cli import main

    poly = "POLYGON ((-1.7 0, 1.7 0, 0.5 0.5, -0.5 0.5, -1.7 0))"
    out = tmp_path / "ife.json"
    assert main(["base", poly, "--closure", "IFE", "--points", "41", "--out", str(out)]) == 0
    table = json.loads(out.read_text())
    assert table["method"] == "march" and len(table["error"]) == 41
    from shapely import wkt

    pile = rp.Pile.normal(rp.IFE(SAND), height=1.7 * SAND.tan_phi).carve(wkt.loads(poly))
    np.testing.assert_allclose(table["szz"], pile.base_stress(table["x"]).szz, atol=1e-12)
    assert abs(table["base_force"] / table["weight"] - 1) < 1e-6
    # steeper than repose: refused in one line, naming the point
    steep = "POLYGON ((-1.7 0, 1.7 0, 0.5 0.7, -0.5 0.7, -1.7 0))"
    assert main(["base", steep, "--closure", "IFE"]) != 0
    err = capsys.readouterr().err
    assert "cannot stand under IFE" in err and "steeper" in err and err.count("\n") == 1


class _Bad(rp.Closure):
    name = "bad"

    def __init__(self, material, C=None, dC=None, U_max=None):
        super().__init__(material)
        self._C, self._dC = C, dC
        if U_max is not None:
            self.U_max = U_max

    def C(self, U):
        return self._C(np.asarray(U, dtype=float))

    def dC(self, U):
        return self._dC(np.asarray(U, dtype=float))


def _ok_C(U):
    return 0.8 + 0.0 * U


def _ok_dC(U):
    return 0.0 * U


@pytest.mark.parametrize(
    "kwargs, error, text",
    [
        (dict(C=lambda U: "x", dC=_ok_dC), rp.InvalidInputError, "real numbers"),
        (dict(C=lambda U: np.ones((2, 2)), dC=_ok_dC), rp.InvalidInputError, "shape"),
        (dict(C=lambda U: 0.8 + U[:3], dC=_ok_dC), rp.InvalidInputError, "shape"),
        (dict(C=lambda U: float(U), dC=_ok_dC), rp.InvalidInputError, "failed on an array"),
        (dict(C=lambda U: U / 0.0, dC=_ok_dC), rp.InvalidInputError, "not finite"),
        (dict(C=_ok_C, dC=lambda U: np.nan * U), rp.InvalidInputError, "dC(U) is not finite"),
        (dict(C=lambda U: 0.8 + 0.1 * U, dC=_ok_dC), rp.InvalidInputError, "not the derivative"),
        (dict(C=lambda U: 0.1 + 0.0 * U, dC=_ok_dC), rp.CoulombBoundsError, "C(0) = 0.1"),
        (dict(C=lambda U: 0.8 + 1j * U, dC=_ok_dC), rp.InvalidInputError, "real numbers"),
        (dict(C=_ok_C, dC=_ok_dC, U_max=0.0), rp.InvalidInputError, "U_max = 0.0 must be"),
        (dict(C=_ok_C, dC=_ok_dC, U_max=-1.0), rp.InvalidInputError, "must be positive"),
        (dict(C=_ok_C, dC=_ok_dC, U_max=float("nan")), rp.InvalidInputError, "must be positive"),
        (dict(C=_ok_C, dC=_ok_dC, U_max="x"), rp.InputTypeError, "U_max must be a number"),
    ],
)
def test_badly_behaved_user_closures_are_refused_when_the_pile_is_made(kwargs, error, text):
    with pytest.raises(error, match=None) as info:
        rp.Pile.normal(_Bad(SAND, **kwargs))
    assert type(info.value) is error and text in str(info.value), str(info.value)
    assert isinstance(info.value, (ValueError, TypeError))


def test_closures_that_forget_their_parts_are_refused():
    class NoDC(rp.Closure):
        def C(self, U):
            return 0.8 + 0.0 * np.asarray(U)

    with pytest.raises(rp.InputTypeError, match="needs both C"):
        rp.Pile.normal(NoDC(SAND))

    class NoInit(rp.Closure):
        def __init__(self, material):
            pass

    with pytest.raises(rp.InputTypeError, match="super"):
        rp.Pile.normal(NoInit(SAND))

    class ClaimsLinear(rp.Closure):
        linear = True

    with pytest.raises(rp.InputTypeError, match="linear"):
        rp.Pile.normal(ClaimsLinear(SAND))

    class SecretlyCurved(rp.FPA):
        def C(self, U):
            return super().C(U) + 0.1 * np.asarray(U) ** 2

    with pytest.raises(rp.HistoryError, match="linear = False"):
        rp.Pile.normal(SecretlyCurved(SAND))


@pytest.mark.slow
def test_a_vertical_ife_face_is_refused_not_half_carried(monkeypatch):
    """The hostile reviews' column and craters: refused from the geometry, and the march's
    own weight balance refuses the column too (it would carry 42% of the weight)."""
    import shapely

    hist = rp.NonlinearHistory(rp.IFE(SAND))
    with pytest.raises(rp.InadmissibleShapeError, match="steeper"):
        rp.Pile(shapely.box(-0.1, 0, 0.1, 1), hist)
    p = rp.Pile.normal(rp.IFE(SAND))
    with pytest.raises(rp.InadmissibleShapeError, match="steeper"):
        p.carve(p.polygon.intersection(shapely.box(-5, 0, -0.5, 5)))
    for depth, wall in ((0.1, 80), (0.3, 85), (0.6, 89)):
        with pytest.raises(rp.InadmissibleShapeError, match="steeper"):
            p.crater(depth, wall)
    fa = rp.Pile.normal(rp.FPA(SAND, form="abs"))
    with pytest.raises(rp.InadmissibleShapeError, match="of the medium it holds"):
        fa.crater(0.3, 80)  # each wall holds the medium of the way it looks
    fa.crater(0.3, 55)  # within the ray of its medium (60 deg): stands
    with pytest.raises(rp.HistoryError, match="linear closure"):
        p.support_force(0)
    # without the geometric check, the march's balance catches the column
    monkeypatch.setattr(rp.Pile, "_check_nonlinear_faces", lambda self: None)
    col = rp.Pile(shapely.box(-0.1, 0, 0.1, 1), hist)
    with pytest.raises(rp.InadmissibleShapeError, match="misses 0.5"):
        col.base_force()


@pytest.mark.slow
def test_march_resolution_is_the_users_to_choose():
    p = rp.Pile.normal(rp.IFE(SAND)).truncate(0.5)
    x = np.linspace(-1.5, 1.5, 61)
    coarse = p.base_stress(x)
    p.march_nx = 1600
    fine = p.base_stress(x)
    assert np.max(fine.error) < np.max(coarse.error) and p.march_solution().edges.size > 1600
    with pytest.raises(rp.SupportedRangeError, match="fewer cells"):
        rp.Pile.normal(rp.FPA(rp.Material(89)), 1.0).base_stress([0.0], method="march")
