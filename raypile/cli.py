"""Command line.

``raypile gallery --out DIR`` renders every gallery script to PNG.
``raypile base POLYGON ...`` writes the base stress of a pile given as WKT, GeoJSON or CSV.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import runpy
import sys
import warnings
from pathlib import Path

import numpy as np
import shapely

from . import __version__
from .core.errors import InvalidInputError, RaypileError

__all__ = ["main", "gallery_scripts", "render_gallery", "read_polygon", "base_command"]


def _gallery_dir() -> Path:
    here = Path(__file__).resolve().parent
    for cand in (here / "_gallery", here.parent / "gallery"):
        if cand.is_dir() and any(cand.glob("plot_*.py")):
            return cand
    raise InvalidInputError("the gallery scripts were not found next to the raypile package.")


def gallery_scripts(only: str | None = None) -> list[Path]:
    """The gallery scripts, sorted; ``only`` keeps those whose name contains it."""
    scripts = sorted(_gallery_dir().glob("plot_*.py"))
    if only:
        scripts = [s for s in scripts if only in s.stem]
    return scripts


def render_gallery(out, only: str | None = None, dpi: int = 110, log=print) -> list[Path]:
    """Run each gallery script headless (Agg) and save its figures as PNG in ``out``."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .core.validation import integer

    dpi = integer(dpi, "--dpi", 10, 1200)
    if not str(out).strip():
        raise InvalidInputError("--out must name a folder, got an empty string.")
    scripts = gallery_scripts(only)
    if not scripts:
        raise InvalidInputError(f"no gallery script matches {only!r}.")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for script in scripts:
        plt.close("all")
        runpy.run_path(str(script), run_name="__main__")
        nums = plt.get_fignums()
        for k, num in enumerate(nums):
            name = script.stem + ("" if len(nums) == 1 else f"_{k + 1}") + ".png"
            plt.figure(num).savefig(out / name, dpi=dpi, bbox_inches="tight")
            written.append(out / name)
            log(f"wrote {out / name}")
        plt.close("all")
    return written


def read_polygon(spec: str):
    """A polygon from WKT text, or from a ``.wkt``, ``.geojson``/``.json`` or ``.csv`` file.

    A CSV file holds the exterior ring as two columns ``x, y`` (a header line is allowed).
    The polygon is checked (valid, 2D, finite, in the supported range) before it is returned.
    """
    import shapely
    from shapely.geometry import Polygon, shape

    from .core.errors import InputTypeError, InvalidInputError
    from .core.validation import polygon, two_columns

    if not isinstance(spec, str):
        raise InputTypeError(f"the polygon must be WKT text or a file name, got {spec!r:.60}.")
    path = Path(spec)
    text = spec
    if path.is_file() or not spec.lstrip().upper().startswith(("POLYGON", "MULTIPOLYGON")):
        if not path.is_file():
            raise InvalidInputError(
                f"{spec!r:.80} is neither POLYGON/MULTIPOLYGON WKT text nor an existing file."
            )
        try:
            text = path.read_bytes().decode("utf-8")
        except UnicodeDecodeError:
            raise InvalidInputError(
                f"{path}: not a text file (expected WKT, GeoJSON or CSV)."
            ) from None
        suffix = path.suffix.lower()
        if suffix in (".geojson", ".json"):
            try:
                data = json.loads(text)
            except json.JSONDecodeError as exc:
                raise InvalidInputError(f"{path}: not valid JSON ({exc}).") from None
            if not isinstance(data, dict):
                raise InvalidInputError(
                    f"{path}: expected a GeoJSON object (a Polygon, a Feature or a "
                    f"FeatureCollection of one feature), found a JSON {type(data).__name__}."
                )
            if data.get("type") == "FeatureCollection":
                feats = data.get("features")
                if not isinstance(feats, list) or len(feats) != 1:
                    n = len(feats) if isinstance(feats, list) else 0
                    raise InvalidInputError(f"{path}: expected one feature, found {n}.")
                data = feats[0]
            if isinstance(data, dict) and data.get("type") == "Feature":
                data = data.get("geometry")
            if not isinstance(data, dict):
                raise InvalidInputError(f"{path}: the feature holds no GeoJSON geometry.")
            try:
                geom = shape(data)
            except Exception as exc:  # shapely raises several kinds here
                raise InvalidInputError(f"{path}: not a GeoJSON geometry ({exc}).") from None
            return polygon(geom, str(path))
        if suffix == ".csv":
            rows = two_columns(text, str(path))
            if len(rows) < 3:
                raise InvalidInputError(f"{path}: a polygon needs at least 3 points.")
            if not np.all(np.isfinite(rows)):
                raise InvalidInputError(f"{path}: NaN or infinite coordinates.")
            return polygon(Polygon(rows), str(path))
    try:
        with warnings.catch_warnings():  # NaN coordinates: refused below, in one line
            warnings.simplefilter("ignore", RuntimeWarning)
            geom = shapely.from_wkt(text.strip())
    except Exception as exc:
        where = "WKT text" if text is spec else str(path)
        raise InputTypeError(f"could not read {where}: {' '.join(str(exc).split())}") from None
    return polygon(geom, "the WKT polygon" if text is spec else str(path))


def base_command(args) -> dict:
    """Run ``raypile base``; returns the table written.

    Everything is computed and checked (the base carries the weight) before anything is
    written, so a failure leaves no partial table, file or figure behind.
    """
    from . import Material
    from .core.errors import InvalidInputError
    from .core.validation import integer

    sand = Material(args.phi)
    points = integer(args.points, "--points", 2, 10_000_000)
    ops = getattr(args, "ops", None)
    if ops is not None:
        for flag, value in (
            ("--history bin", args.history == "bin" or None),
            ("--closure", args.closure),
            ("--eta", args.eta),
            ("--apex-x", args.apex_x),
            ("--height", args.height),
        ):
            if value is not None:
                raise InvalidInputError(
                    f"{flag} does not go with --ops: the operations file says how the pile was "
                    "built (give the closure and sizes in its 'normal' step)."
                )
        pile = pile_from_ops(read_ops(ops), sand, rho_g=args.rho_g)
        if args.polygon is not None:
            poly = read_polygon(args.polygon)
            pile = pile.carve(poly.intersection(pile.polygon) if args.clip else poly)
    elif args.polygon is None:
        raise InvalidInputError("give the pile's polygon, or its history with --ops FILE.json.")
    else:
        pile = _base_pile(args, read_polygon(args.polygon), sand)
    if args.support:
        from . import Support

        bodies = []
        for k, text in enumerate(args.support):
            try:
                geom = shapely.from_wkt(text)
            except shapely.errors.GEOSException as exc:
                raise InvalidInputError(f"--support {k + 1}: not a WKT polygon ({exc}).") from None
            bodies.append(Support(geom, friction=args.friction))
        pile = pile.with_supports(*bodies)
    elif args.friction is not None:
        raise InvalidInputError("--friction goes with --support (the wall it applies to).")
    return _base_output(args, pile, points)


def read_ops(path):
    """The list of construction operations in a JSON file (see :func:`pile_from_ops`)."""
    p = Path(path)
    if not p.is_file():
        raise InvalidInputError(f"--ops {path!r}: no such file.")
    try:
        data = json.loads(p.read_bytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InvalidInputError(f"--ops {path}: not a JSON file ({exc}).") from None
    if not isinstance(data, list) or not data:
        raise InvalidInputError(
            f"--ops {path}: expected a non-empty JSON list of operations, got a "
            f"{type(data).__name__}."
        )
    return data


def _medium(spec, sand, where):
    from . import BCC, FPA, OSL, Medium

    if not isinstance(spec, dict):
        raise InvalidInputError(f"{where}: a medium is a JSON object, got {spec!r:.60}.")
    forms = ({"principal_axis"}, {"closure", "side"}, {"closure", "side", "eta"}, {"eta", "mu"})
    if set(spec) not in forms:
        raise InvalidInputError(
            f"{where}: a medium is {{'closure': 'FPA', 'side': 'right'}} (with 'eta' for OSL), "
            f"{{'principal_axis': 30}} or {{'eta': 1.0, 'mu': -1.15}}; got keys {sorted(spec)}."
        )
    if "principal_axis" in spec:
        return Medium.principal_axis(spec["principal_axis"])
    if "closure" in spec:
        name, side = spec["closure"], spec["side"]
        if name not in ("FPA", "BCC", "OSL") or side not in ("left", "right"):
            raise InvalidInputError(
                f"{where}: closure must be FPA, BCC or OSL and side left or right, got "
                f"{name!r}, {side!r}."
            )
        cl = (
            OSL(sand, eta=spec.get("eta"))
            if name == "OSL"
            else {"FPA": FPA, "BCC": BCC}[name](sand)
        )
        return cl.left_medium if side == "left" else cl.right_medium
    if "eta" in spec and "mu" in spec:
        return Medium(spec["eta"], spec["mu"])
    raise InvalidInputError(
        f"{where}: give a medium as {{'closure': 'FPA', 'side': 'right'}}, "
        "{'principal_axis': 30} or {'eta': 1.0, 'mu': -1.15}."
    )


def _closure(spec, sand, where):
    from . import BCC, FPA, OSL

    name = spec.get("closure", "FPA")
    if name == "OSL":
        return OSL(sand, eta=spec.get("eta"))
    if name not in ("FPA", "BCC"):
        raise InvalidInputError(f"{where}: closure must be FPA, BCC or OSL, got {name!r}.")
    return {"FPA": FPA, "BCC": BCC}[name](sand)


def pile_from_ops(ops, sand, *, rho_g=1.0):
    """Build a pile from construction operations (the ``raypile base --ops`` file).

    The first is ``{"op": "normal", "height": 1, "apex_x": 0, "closure": "FPA"}`` (or
    ``"bin"`` with a ``"polygon"`` in WKT and an optional ``"eta"``); then any of
    ``{"op": "pour", "x": 0.9, "height": 0.8}``, ``{"op": "add", "region": WKT,
    "medium": M}``, ``{"op": "refabric", "region": WKT, "medium": M}`` and
    ``{"op": "carve", "polygon": WKT}``. A medium ``M`` is ``{"closure": "FPA", "side":
    "right"}`` (with ``"eta"`` for OSL), ``{"principal_axis": 30}`` or ``{"eta": 1, "mu": -1}``.
    """
    import shapely

    from . import Pile

    def wkt(op, key, where):
        if not isinstance(op.get(key), str):
            raise InvalidInputError(f"{where}: '{key}' must be WKT text.")
        return read_polygon(op[key])

    keys = {
        "normal": {"closure", "eta", "height", "apex_x"},
        "bin": {"polygon", "eta"},
        "pour": {"x", "height", "closure", "eta"},
        "add": {"region", "medium"},
        "refabric": {"region", "medium"},
        "carve": {"polygon"},
    }
    pile = None
    for k, op in enumerate(ops):
        where = f"--ops step {k + 1}"
        if not isinstance(op, dict) or "op" not in op:
            raise InvalidInputError(f"{where}: expected an object with an 'op', got {op!r:.60}.")
        name = op["op"]
        extra = set(op) - {"op"} - keys.get(name, set(op))
        if extra:
            raise InvalidInputError(
                f"{where}: {name!r} takes {sorted(keys[name])}, not {sorted(extra)} (misspelt?)."
            )
        if k == 0:
            if name == "normal":
                pile = Pile.normal(
                    _closure(op, sand, where),
                    op.get("height", 1.0),
                    op.get("apex_x", 0.0),
                    rho_g=rho_g,
                )
            elif name == "bin":
                pile = Pile.bin(sand, wkt(op, "polygon", where), eta=op.get("eta"), rho_g=rho_g)
            else:
                raise InvalidInputError(f"{where}: the first step must be 'normal' or 'bin'.")
            continue
        if name == "pour":
            cl = _closure(op, sand, where) if "closure" in op else None
            pile = pile.pour(op.get("x"), op.get("height"), cl)
        elif name in ("add", "refabric"):
            region = wkt(op, "region", where)
            pile = getattr(pile, name)(region, _medium(op.get("medium"), sand, where))
        elif name == "carve":
            pile = pile.carve(shapely.intersection(wkt(op, "polygon", where), pile.polygon))
        else:
            raise InvalidInputError(
                f"{where}: unknown op {name!r}; use normal, bin, pour, add, refabric or carve."
            )
    return pile


def _base_pile(args, poly, sand):
    """The pile of ``raypile base POLYGON``: carved from a normal pile, or bin-filled."""
    from . import BCC, FPA, IFE, OSL, Pile
    from .core.errors import InvalidInputError

    if args.history == "bin":
        if args.closure is not None:
            raise InvalidInputError(
                f"--closure {args.closure} does not apply to --history bin: a bin fill has "
                "BCC-like fabric (no centreline); set its ratio with --eta."
            )
        for flag, value in (
            ("--apex-x", args.apex_x),
            ("--height", args.height),
            ("--clip", args.clip or None),
        ):
            if value is not None:
                raise InvalidInputError(
                    f"{flag} does not apply to --history bin: a bin-filled pile has no parent "
                    "normal pile."
                )
        pile = Pile.bin(sand, poly, eta=args.eta, rho_g=args.rho_g)
    else:
        name = args.closure or "FPA"
        if name == "OSL":
            if args.eta is None:
                raise InvalidInputError("--closure OSL needs --eta.")
            closure = OSL(sand, eta=args.eta)
        else:
            if args.eta is not None:
                raise InvalidInputError(
                    f"--eta {args.eta:g} does not apply to --closure {name}, whose eta is fixed "
                    "by the angle of repose; use --closure OSL to choose eta."
                )
            closure = {
                "FPA": FPA,
                "BCC": BCC,
                "IFE": IFE,
                "FPA-abs": lambda m: FPA(m, form="abs"),
            }[name](sand)
        apex_x = 0.0 if args.apex_x is None else args.apex_x
        xy = np.asarray(__import__("shapely").get_coordinates(poly))
        height = args.height
        if height is None:  # the smallest normal pile that contains the polygon
            height = float(np.max(xy[:, 1] + np.abs(xy[:, 0] - apex_x) * sand.tan_phi))
        parent = Pile.normal(closure, height, apex_x, rho_g=args.rho_g)
        pile = parent.carve(poly.intersection(parent.polygon) if args.clip else poly)
    return pile


def _base_output(args, pile, points):
    """Compute, check and only then write the table (and figure) of ``raypile base``."""
    from .core.errors import InvalidInputError

    if args.x is not None:
        if not args.x.strip():
            raise InvalidInputError("--x is empty; give comma-separated positions or leave it out.")
        try:
            x = np.array([float(v) for v in args.x.split(",")])
        except ValueError:
            raise InvalidInputError(
                f"--x must be comma-separated numbers, got {args.x!r}."
            ) from None
        if not np.all(np.isfinite(x)):
            raise InvalidInputError(f"--x must be finite numbers, got {args.x!r}.")
    else:
        minx, _, maxx, _ = pile.polygon.bounds
        x = np.linspace(minx, maxx, points)
        if not pile.nonlinear:  # the march has cell averages, not exact breakpoints
            x = np.unique(np.concatenate([x, pile.base_breakpoints()]))
    st = pile.base_stress(x)
    fz = pile.base_force().fz
    supports = [pile.support_force(i) for i in range(len(pile.supports))]
    carried = fz + sum(f.fz for f in supports)
    rtol = 1e-6 if pile.nonlinear else 1e-9
    if not math.isclose(carried, pile.weight, rel_tol=rtol, abs_tol=0.0):
        raise InvalidInputError(
            f"internal check failed: base and supports carry {carried} != weight {pile.weight}."
        )
    table = {
        "x": x.tolist(),
        "szz": st.szz.tolist(),
        "sxz": st.sxz.tolist(),
        "sxx": st.sxx.tolist(),
        "weight": pile.weight,
        "base_force": fz,
        "history": pile.history.description,
        "method": st.method,
    }
    if st.error is not None:
        table["error"] = st.error.tolist()
    if supports:
        table["support_forces"] = [{"Fx": a, "Fz": b} for a, b in supports]
    fmt = args.format or ("json" if args.out and args.out.endswith(".json") else "csv")
    if fmt == "json":
        text = json.dumps(table, indent=1)
    else:
        buf = io.StringIO()
        buf.write(
            f"# {pile.history.description}; weight {pile.weight:.10g}, base force {fz:.10g}\n"
        )
        if st.error is not None:
            buf.write(
                f"# solved by the finite-volume march; estimated error of szz up to "
                f"{float(np.max(st.error)):.3g}\n"
            )
        for i, (a, b) in enumerate(supports):
            buf.write(f"# support {i}: Fx {a:.10g}, Fz {b:.10g}\n")
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["x", "szz", "sxz", "sxx"])
        for row in zip(x, st.szz, st.sxz, st.sxx):
            w.writerow([f"{v:.12g}" for v in row])
        text = buf.getvalue()
    figure = _base_figure(pile) if args.figure else None
    _write(args, text, figure)
    return table


def _write(args, text, figure):
    """Write the figure and the table (``--figure``, ``--out``; else the table to stdout),
    all or nothing: what was written is removed if a later write fails."""
    written = []
    try:
        if figure is not None:
            Path(args.figure).write_bytes(figure)
            written.append(Path(args.figure))
        if args.out:
            Path(args.out).write_text(text)
            written.append(Path(args.out))
    except OSError:
        for f in written:
            f.unlink(missing_ok=True)
        raise
    if not args.out:
        sys.stdout.write(text)


def _base_figure(pile) -> bytes:
    """PNG bytes of the pile and its base stress (rendered before anything is written)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .plotting import draw_pile, plot_base_stress

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
    try:
        draw_pile(a1, pile)
        a1.set_title(pile.history.description, fontsize=9)
        plot_base_stress(a2, pile, components=("szz", "sxz", "sxx"))
        a2.legend()
        a2.set_ylabel("base stress")
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=120)
    finally:
        plt.close(fig)
    return buf.getvalue()


def fit_command(args):
    """Run ``raypile fit``: fit a closure (or rank them all) to a measured base profile."""
    import json

    from .fit.fitting import compare_models, fit_profile
    from .fit.measured import load_measurements

    x, p = load_measurements(args.data)
    kw = dict(phi=args.phi, sigma=args.sigma, weight=args.weight)
    if args.geometry == "plane" and args.secondary is not None:
        from .core.errors import InvalidInputError

        raise InvalidInputError("--secondary goes with --geometry cone.")
    if args.compare:
        cmp = compare_models(
            x,
            p,
            geometry=args.geometry,
            secondaries=[args.secondary] if args.secondary else ("D1", "D2"),
            **kw,
        )
        res = cmp.best
        text = cmp.table() + "\n"
    else:
        sec = args.secondary or ("D1" if args.geometry == "cone" else None)
        res = fit_profile(
            x,
            p,
            geometry=args.geometry,
            family=args.family,
            secondary=sec,
            intervals=args.intervals,
            **kw,
        )
        text = res.summary() + "\n"
    fmt = args.format or ("json" if args.out and args.out.endswith(".json") else "text")
    if fmt == "json":
        results = cmp.results if args.compare else [res]

        def one(r):
            return {
                "model": r.label,
                "geometry": r.geometry,
                "params": r.params,
                "stderr": {k: (v if v == v else None) for k, v in r.stderr.items()},
                "vary": r.vary,
                "correl": r.correl,
                "redchi": r.redchi,
                "chisqr": r.chisqr,
                "aic": r.aic,
                "bic": r.bic,
                "at_bound": r.at_bound,
                "intervals": r.intervals,
                "ndata": r.ndata,
            }

        text = json.dumps([one(r) for r in results], indent=2) + "\n"
    figure = _fit_figure(res) if args.figure else None
    _write(args, text, figure)
    return res


def _fit_figure(res) -> bytes:
    import io

    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .plotting import plot_fit

    ax, _ = plot_fit(res)
    buf = io.BytesIO()
    try:
        ax.figure.savefig(buf, format="png", dpi=110)
    finally:
        plt.close(ax.figure)
    return buf.getvalue()


def cone_command(args) -> dict:
    """Run ``raypile cone``: the base stress of a normal or carved cone; returns the table.

    Everything is computed and checked (the base carries the weight) before anything is
    written."""
    from . import BCC, FPA, IFE, OSL, Cone, Material
    from .core.errors import InvalidInputError
    from .core.validation import integer

    sand = Material(args.phi)
    if args.eta is not None and args.closure != "OSL":
        raise InvalidInputError("--eta goes with --closure OSL.")
    if args.closure == "OSL":
        if args.eta is None:
            raise InvalidInputError("--closure OSL needs --eta.")
        primary = OSL(sand, eta=args.eta)
    else:
        primary = {"FPA": FPA, "BCC": BCC, "IFE": IFE}[args.closure](sand)
    if args.mu_tilde is not None and args.secondary != "D3":
        raise InvalidInputError("--mu-tilde goes with --secondary D3.")
    cone = Cone.normal(
        primary, args.height, secondary=args.secondary, mu_tilde=args.mu_tilde, rho_g=args.rho_g
    )
    if args.nr is not None:
        cone.march_nr = args.nr
    if args.truncate is not None:
        cone = cone.truncate(args.truncate)
    if args.crater is not None:
        try:
            depth, wall = (float(v) for v in args.crater.split(","))
        except ValueError:
            raise InvalidInputError(
                f"--crater must be DEPTH,WALL_DEG (e.g. 0.4,15), got {args.crater!r}."
            ) from None
        cone = cone.crater(depth, wall)
    if args.terraced is not None:
        try:
            lv, bench = args.terraced.split(":")
            levels = [float(v) for v in lv.split(",")]
            bench = float(bench)
        except ValueError:
            raise InvalidInputError(
                f"--terraced must be LEVELS:BENCH (e.g. 0.3,0.6:0.1), got {args.terraced!r}."
            ) from None
        cone = cone.terraced(levels, bench)
    if args.polygon is not None:
        poly = read_polygon(args.polygon)
        cone = cone.carve(poly.intersection(cone.polygon) if args.clip else poly)
    points = integer(args.points, "--points", 2, 10_000_000)
    if args.r is not None:
        try:
            r = np.array([float(v) for v in args.r.split(",")])
        except ValueError:
            raise InvalidInputError(f"--r must be comma-separated radii, got {args.r!r}.") from None
    else:
        r = np.linspace(0.0, cone.polygon.bounds[2], points)
    st = cone.base_stress(r, method=args.method)
    force = cone.base_force(method=args.method).fz
    if not math.isclose(force, cone.weight, rel_tol=1e-6, abs_tol=0.0):
        raise InvalidInputError(
            f"internal check failed: the base carries {force} != weight {cone.weight}."
        )
    table = {
        "r": r.tolist(),
        "szz": st.szz.tolist(),
        "srz": st.srz.tolist(),
        "srr": st.srr.tolist(),
        "scc": st.scc.tolist(),
        "weight": cone.weight,
        "base_force": force,
        "closure": f"{primary!r} + {cone.secondary!r}",
        "method": st.method,
    }
    if st.error is not None:
        table["error"] = st.error.tolist()
    fmt = args.format or ("json" if args.out and args.out.endswith(".json") else "csv")
    if fmt == "json":
        text = json.dumps(table, indent=1)
    else:
        buf = io.StringIO()
        buf.write(
            f"# {table['closure']}; {cone!r}; weight {cone.weight:.10g}, base force "
            f"{force:.10g}; method {st.method}\n"
        )
        if st.error is not None:
            buf.write(f"# estimated error of szz up to {float(np.max(st.error)):.3g}\n")
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["r", "szz", "srz", "srr", "scc"])
        for row in zip(r, st.szz, st.srz, st.srr, st.scc):
            w.writerow([f"{v:.12g}" for v in row])
        text = buf.getvalue()
    figure = _cone_figure(cone) if args.figure else None
    _write(args, text, figure)
    return table


def _cone_figure(cone) -> bytes:
    """PNG bytes: the cone's section, its base stress and the base pressure map."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .plotting import draw_cone, plot_base_map

    fig = plt.figure(figsize=(11, 4.2), constrained_layout=True)
    a1, a2, a3 = fig.subplots(1, 3, width_ratios=[1.3, 1.2, 1])
    try:
        draw_cone(a1, cone)
        a1.set(title=repr(cone.secondary) + " + " + cone.closure.name, xlabel="x", ylabel="y")
        r = np.linspace(0.0, cone.polygon.bounds[2], 801)
        st = cone.base_stress(r)
        for name, lab in (
            ("szz", r"$\sigma_{zz}$"),
            ("srz", r"$\sigma_{rz}$"),
            ("scc", r"$\sigma_{\chi\chi}$"),
        ):
            a2.plot(r, getattr(st, name), label=lab)
        a2.set(xlabel="r", ylabel="base stress", title=f"base ({st.method})")
        a2.legend()
        im = plot_base_map(a3, cone, 151)
        a3.legend(loc="upper right", fontsize=7)
        fig.colorbar(im, ax=a3, label=r"$\sigma_{zz}$ on the base", shrink=0.8)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=110)
    finally:
        plt.close(fig)
    return buf.getvalue()


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr with status 2, like every error."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see --help)\n")


def main(argv=None) -> int:
    parser = _Parser(
        prog="raypile", description="Stresses in static sandpiles (light-ray Green functions)."
    )
    parser.add_argument("--version", action="version", version=f"raypile {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    g = sub.add_parser("gallery", help="render every gallery script to PNG")
    g.add_argument("--out", default="gallery_out", help="output folder (default: gallery_out)")
    g.add_argument("--only", default=None, help="render only scripts whose name contains this")
    g.add_argument("--dpi", type=int, default=110)
    b = sub.add_parser(
        "base",
        help="base stress of a pile given as WKT, GeoJSON or CSV",
        description="Base stress of a pile carved from a normal pile (or a bin-filled pile). "
        "Lengths in metres if --rho-g is in N/m^3 (stresses then in Pa).",
    )
    b.add_argument(
        "polygon",
        nargs="?",
        default=None,
        help="WKT text, or a .wkt/.geojson/.json/.csv file (with --ops: carve the pile to it)",
    )
    b.add_argument(
        "--ops",
        default=None,
        help="JSON file: the pile's construction history as a list of operations "
        "(normal or bin, then pour, add, refabric, carve)",
    )
    b.add_argument(
        "--closure",
        choices=["FPA", "BCC", "OSL", "IFE", "FPA-abs"],
        default=None,
        help="closure of the normal parent pile (default FPA; IFE and FPA-abs, the |U| form "
        "of FPA, are non-linear and solved by the finite-volume march)",
    )
    b.add_argument("--phi", type=float, default=30.0, help="angle of repose, degrees")
    b.add_argument(
        "--eta", type=float, default=None, help="eta of --closure OSL, or of --history bin"
    )
    b.add_argument(
        "--history",
        choices=["normal", "bin"],
        default="normal",
        help="normal: carved from a pile poured at --apex-x; bin: walls removed",
    )
    b.add_argument(
        "--apex-x", type=float, default=None, help="where the parent was poured (default 0)"
    )
    b.add_argument(
        "--height",
        type=float,
        default=None,
        help="parent height (default: the smallest normal pile containing it)",
    )
    b.add_argument(
        "--clip", action="store_true", help="intersect the polygon with the parent first"
    )
    b.add_argument("--rho-g", type=float, default=1.0, help="weight per unit volume")
    b.add_argument(
        "--support",
        action="append",
        default=None,
        metavar="WKT",
        help="a rigid support (tunnel, plate, wall) as a WKT polygon; repeatable",
    )
    b.add_argument(
        "--friction",
        type=float,
        default=None,
        help="wall friction mu_w of every --support (default: perfectly rough)",
    )
    b.add_argument("--points", type=int, default=201, help="evaluation points (plus breakpoints)")
    b.add_argument("--x", default=None, help="comma-separated x positions instead")
    b.add_argument("--out", default=None, help="output file (.csv or .json); default stdout")
    b.add_argument("--format", choices=["csv", "json"], default=None)
    b.add_argument("--figure", default=None, help="also write a PNG figure")
    c = sub.add_parser(
        "cone",
        help="base stress of a normal or carved conical pile",
        description="Base stress of a conical pile (normal, or carved: truncated, cratered, "
        "terraced or cut to a polygon in the meridional half-plane (r, y)). Lengths in metres "
        "if --rho-g is in N/m^3 (stresses then in Pa).",
    )
    c.add_argument(
        "polygon",
        nargs="?",
        default=None,
        help="carve to this polygon in the (r, y) half-plane: WKT text or a .wkt/.geojson/.csv "
        "file",
    )
    c.add_argument("--closure", choices=["FPA", "BCC", "OSL", "IFE"], default="FPA")
    c.add_argument("--eta", type=float, default=None, help="eta of --closure OSL")
    c.add_argument("--secondary", choices=["D1", "D2", "D3"], default="D1")
    c.add_argument("--mu-tilde", type=float, default=None, help="mu~ of --secondary D3")
    c.add_argument("--phi", type=float, default=33.0, help="angle of repose, degrees")
    c.add_argument("--height", type=float, default=1.0, help="height of the normal cone")
    c.add_argument("--rho-g", type=float, default=1.0, help="weight per unit volume")
    c.add_argument("--truncate", type=float, default=None, metavar="H", help="cut at y = H")
    c.add_argument(
        "--crater",
        default=None,
        metavar="DEPTH,WALL_DEG",
        help="open a crater down from the apex, walls at WALL_DEG",
    )
    c.add_argument(
        "--terraced",
        default=None,
        metavar="LEVELS:BENCH",
        help="benches of width BENCH at the comma-separated LEVELS",
    )
    c.add_argument("--clip", action="store_true", help="intersect the polygon with the cone")
    c.add_argument("--method", choices=["auto", "rsf", "march"], default="auto")
    c.add_argument("--nr", type=int, default=None, help="cells of the march (default 400)")
    c.add_argument("--points", type=int, default=201, help="evaluation points across the base")
    c.add_argument("--r", default=None, help="comma-separated radii instead")
    c.add_argument("--out", default=None, help="output file (.csv or .json); default stdout")
    c.add_argument("--format", choices=["csv", "json"], default=None)
    c.add_argument("--figure", default=None, help="also write a PNG figure")
    f = sub.add_parser(
        "fit",
        help="fit a closure to a measured base-pressure profile",
        description="Fit eta (OSL) or the scale (FPA, BCC), and phi unless --phi is given, to "
        "a two-column CSV of x/R (or r/R) and base pressure in any unit; print the fitted "
        "parameters with standard errors (or, with --compare, rank every family and secondary "
        "closure by AIC).",
    )
    f.add_argument("data", help="CSV file: x/R, pressure (header and # lines allowed)")
    f.add_argument("--geometry", choices=["plane", "cone"], default="plane")
    f.add_argument("--family", choices=["OSL", "FPA", "BCC"], default="OSL")
    f.add_argument("--secondary", choices=["D1", "D2", "D3"], default=None, help="for cones")
    f.add_argument("--phi", type=float, default=None, help="angle of repose (default: fitted)")
    f.add_argument("--sigma", type=float, default=None, help="measurement error of a point")
    f.add_argument("--weight", type=float, default=None, help="the pile's weight: fixes the scale")
    f.add_argument("--intervals", choices=["profile", "emcee"], default=None)
    f.add_argument("--compare", action="store_true", help="fit and rank every model")
    f.add_argument("--out", default=None, help="output file (.json or text); default stdout")
    f.add_argument("--format", choices=["text", "json"], default=None)
    f.add_argument("--figure", default=None, help="also write a PNG of data, fit and residuals")
    args = parser.parse_args(argv)
    try:
        if args.command == "base":
            base_command(args)
        elif args.command == "cone":
            cone_command(args)
        elif args.command == "fit":
            fit_command(args)
        elif args.command == "gallery":
            files = render_gallery(args.out, args.only, args.dpi)
            print(f"{len(files)} figure(s) in {args.out}")
    except (RaypileError, OSError, ValueError, TypeError) as exc:
        print(f"raypile: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except Exception as exc:  # still one line and status 2, but say it is ours
        msg = " ".join(str(exc).split())
        print(
            f"raypile: internal error ({type(exc).__name__}): {msg}; please report it.",
            file=sys.stderr,
        )
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
