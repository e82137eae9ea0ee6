"""Command line.

``raypile gallery --out DIR`` renders every gallery script to PNG.
``raypile base POLYGON ...`` writes the base stress of a pile given as WKT, GeoJSON or CSV.
``raypile cone`` and ``raypile heap`` do the same for a conical pile and a 3D heap.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import re
import runpy
import sys
import warnings
from pathlib import Path

import numpy as np
import shapely

from . import __version__
from .core.errors import InvalidInputError, RaypileError
from .core.progress import ProgressBar

__all__ = [
    "main",
    "gallery_scripts",
    "render_gallery",
    "read_polygon",
    "base_command",
    "heap_command",
    "read_points",
    "ProgressBar",
]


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
    """Write the figure and the table (``--figure``, ``--out``; else the table, unless it
    is ``None``, to stdout), all or nothing: what was written is removed if a later write
    fails."""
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
    if not args.out and text is not None:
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


# ---- raypile heap ---------------------------------------------------------------------------

#: options whose values are plan coordinates, which often start with a minus sign that
#: argparse would take for an option (``--path -1,0;1,0``): main() attaches them with ``=``
_COORDINATE_OPTIONS = ("--path", "--pour", "--support")
_POINTS_HINT = "points are x,y separated by ';', e.g. \"-1,0;1,0\""


#: the largest plan grid ``raypile heap`` marches on: the march's set-up holds arrays of 16
#: sub-columns per cell (about 1 GB per million cells at its peak)
_MAX_PLAN_CELLS = 2_000_000


def _attach_coordinates(argv):
    """``argv`` with ``--path -1,0;1,0`` rewritten as ``--path=-1,0;1,0``."""
    out = []
    for arg in argv:
        if out and out[-1] in _COORDINATE_OPTIONS and re.match(r"-[\d.]", arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


def read_points(text: str, flag: str) -> list[tuple[float, float]]:
    """The plan points ``"x,y;x,y;..."`` of the command-line option ``flag`` (named in the
    errors): at least one point, finite numbers.

    Examples
    --------
    >>> read_points("-1,0; 1,0.5", "--path")
    [(-1.0, 0.0), (1.0, 0.5)]
    >>> read_points("0,0;1", "--path")
    Traceback (most recent call last):
    ...
    raypile.core.errors.InvalidInputError: --path: point 2 is '1', not x,y (points are x,y ...
    """
    if not text.strip():
        raise InvalidInputError(f"{flag} is empty ({_POINTS_HINT}).")
    points = []
    for k, item in enumerate(text.split(";"), 1):
        parts = item.split(",")
        try:
            if len(parts) != 2:
                raise ValueError
            x, y = float(parts[0]), float(parts[1])
        except ValueError:
            raise InvalidInputError(
                f"{flag}: point {k} is {item.strip()!r}, not x,y ({_POINTS_HINT})."
            ) from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise InvalidInputError(f"{flag}: point {k} ({item.strip()}) is not finite.")
        points.append((x, y))
    return points


def _read_pour(text: str, flag: str):
    """``(points, height)`` of ``--pour "x,y;x,y@height"``."""
    path, at, height = text.rpartition("@")
    if not at:
        raise InvalidInputError(
            f'{flag}: {text!r} is not POINTS@HEIGHT (e.g. "1.5,0@0.8", or '
            '"0,0;2,0@0.6" for a path).'
        )
    points = read_points(path, flag)
    try:
        h = float(height)
    except ValueError:
        raise InvalidInputError(
            f"{flag}: the height {height!r} after '@' is not a number."
        ) from None
    if not (math.isfinite(h) and h > 0):
        raise InvalidInputError(f"{flag}: the height {height.strip()} must be a positive number.")
    return points, h


def _read_box(text: str, flag: str):
    """The six numbers of ``--support "xmin,ymin,zmin,xmax,ymax,zmax"``."""
    try:
        box = [float(v) for v in text.split(",")]
    except ValueError:
        box = []
    if len(box) != 6:
        raise InvalidInputError(
            f"{flag}: {text!r} is not six numbers xmin,ymin,zmin,xmax,ymax,zmax (a box, z up "
            "from the base)."
        )
    return box


def _heap(args):
    """The :class:`~raypile.Heap` of ``raypile heap``'s options (nothing solved yet)."""
    from . import BCC, FPA, OSL, Heap, Material, Support3D
    from .core.validation import integer

    sand = Material(args.phi)
    if args.eta is not None and args.closure != "OSL":
        raise InvalidInputError(
            f"--eta goes with --closure OSL (the eta of {args.closure} is fixed by the angle "
            "of repose)."
        )
    if args.closure == "OSL":
        if args.eta is None:
            raise InvalidInputError("--closure OSL needs --eta.")
        closure = OSL(sand, eta=args.eta)
    else:
        closure = {"FPA": FPA, "BCC": BCC}[args.closure](sand)
    if args.mu_tilde is not None and args.secondary != "D3":
        raise InvalidInputError("--mu-tilde goes with --secondary D3.")
    if args.secondary == "D3" and args.mu_tilde is None:
        raise InvalidInputError("--secondary D3 needs --mu-tilde (the hoop coupling mu_t).")
    if not (math.isfinite(args.rho_g) and args.rho_g > 0):
        raise InvalidInputError(f"--rho-g {args.rho_g:g} must be a positive number.")
    cells = integer(args.cells, "--cells", 16, 4096)
    if not (math.isfinite(args.height) and args.height > 0):
        raise InvalidInputError(f"--height {args.height:g} must be a positive number.")
    path = read_points(args.path, "--path")
    pours = [_read_pour(t, f"--pour {k}") for k, t in enumerate(args.pour or (), 1)]
    boxes = [_read_box(t, f"--support {k}") for k, t in enumerate(args.support or (), 1)]
    kw = dict(secondary=args.secondary, mu_tilde=args.mu_tilde, rho_g=args.rho_g, cells=cells)
    if len(set(path)) == 1:
        heap = Heap.cone(closure, args.height, at=path[0], **kw)
    else:
        heap = Heap.stockpile(closure, path, args.height, **kw)
    for points, height in pours:
        heap = heap.pour(points[0] if len(set(points)) == 1 else points, height)
    supports = []
    for k, box in enumerate(boxes, 1):
        try:
            s = Support3D(box)
            for m, other in enumerate(supports, 1):
                if s.overlaps(other):
                    raise InvalidInputError(
                        f"the box {s.box} overlaps that of --support {m} {other.box}: merge "
                        "them into one box or separate them."
                    )
            heap.with_supports(s)  # refuses a box that misses the heap
        except InvalidInputError as exc:
            raise InvalidInputError(f"--support {k}: {exc}") from None
        supports.append(s)
    if supports:
        heap = heap.with_supports(*supports)
    ny, nx = heap.grid.shape
    if nx * ny > _MAX_PLAN_CELLS:
        raise InvalidInputError(
            f"--cells {cells}: the march's plan grid would be {nx} x {ny} cells, more than the "
            f"{_MAX_PLAN_CELLS:,} the command line takes (its arrays would need several GB "
            "of memory); use fewer --cells."
        )
    return heap


#: the CSV of ``raypile heap`` leaves out the cells beyond the footprint whose stresses are
#: below this fraction of the peak base pressure
_ROW_FLOOR = 1e-12


def heap_command(args) -> dict:
    """Run ``raypile heap``: the base stress of a 3D heap; returns the summary's values.

    Everything is computed and checked (the base and the supports carry the weight) before
    anything is written; the summary is printed last."""
    from .core.errors import WeightBalanceError

    heap = _heap(args)
    secondary = "D1" if args.secondary == "D1" else f"D3 (mu~ = {args.mu_tilde:g})"
    bar = None
    if args.progress or (args.progress is None and sys.stderr.isatty()):
        bar = heap.progress = ProgressBar(sys.stderr)
    try:
        solver = heap.solver()
        res = solver.result
    finally:
        if bar is not None:
            bar.close()
    grid = res.grid
    area = grid.dx**2
    # the march's cells in the heap's frame (a straight oblique ridge is marched on a grid
    # turned along it: its centres and shears turned back)
    X, Y, szz, sxz, syz = solver.base_cells()
    footprint = ~np.isnan(heap.base_stress(X, Y).szz)
    error = solver.base_fields(X, Y)[1]
    weight = heap.weight
    base = heap.base_force()
    supports = [heap.support_force(i) for i in range(len(heap.supports))]
    carried = base.fz + sum(f.fz for f in supports)
    if not math.isclose(carried, weight, rel_tol=1e-9, abs_tol=0.0):
        raise WeightBalanceError(
            f"internal check failed: base and supports carry {carried!r} != weight {weight!r}."
        )
    # the footprint, and the cells just beyond its toe to which the march's numerical
    # diffusion spreads stress: the sum over the rows needs them to give the base force
    # (cells with less than ROW_FLOOR of the peak pressure add nothing at the 1e-9 of the
    # balance check: left out)
    floor = _ROW_FLOOR * float(np.max(szz))
    rows = footprint | (np.maximum(np.abs(szz), np.hypot(sxz, syz)) > floor)
    beyond = rows & ~footprint
    j, i = np.unravel_index(np.argmax(szz), szz.shape)
    peak = (float(X[j, i]), float(Y[j, i]), float(szz[j, i]), float(error[j, i]))
    ny, nx = grid.shape
    turned = (
        f" (in the frame turned by {solver.frame:.6g} degrees along the ridge)"
        if solver.frame
        else ""
    )
    lines = [
        f"heap: {heap!r}",
        f"closure: {heap.closure!r} + {secondary}, rho_g {args.rho_g:g}",
        f"march: {nx} x {ny} cells of {grid.dx:.6g} over x [{grid.xe[0]:.6g}, "
        f"{grid.xe[-1]:.6g}], y [{grid.ye[0]:.6g}, {grid.ye[-1]:.6g}]{turned}; {res.nz} "
        "depth steps",
        f"weight: {weight:.12g}",
        f"base force: fx {base.fx:.6g}, fy {base.fy:.6g}, fz {base.fz:.12g}",
    ]
    for k, (s, f) in enumerate(zip(heap.supports, supports), 1):
        box = ",".join(f"{v:g}" for v in s.box)
        lines.append(f"support {k} ({box}): fx {f.fx:.6g}, fy {f.fy:.6g}, fz {f.fz:.12g}")
    lines.append(
        f"max base szz: {peak[2]:.6g} at x {peak[0]:.6g}, y {peak[1]:.6g} (estimated error "
        f"{peak[3]:.2g})"
    )
    summary = "\n".join(lines) + "\n"
    text = None
    if args.out:
        buf = io.StringIO()
        buf.write(
            "# raypile heap: base stress on the march's cell centres (cells of width "
            f"{grid.dx:.12g}: sum(szz) * width^2 = base fz)\n"
            "# z up from the base; szz compression positive; sxz, syz > 0 where the grains "
            "push the base towards +x, +y; stresses in units of rho_g * length\n"
            f"# {heap!r}; {heap.closure!r} + {secondary}; rho_g {args.rho_g:.12g}\n"
            f"# weight {weight:.12g}; base force fx {base.fx:.12g}, fy {base.fy:.12g}, fz "
            f"{base.fz:.12g}\n"
        )
        for k, (s, f) in enumerate(zip(heap.supports, supports), 1):
            box = ",".join(f"{v:g}" for v in s.box)
            buf.write(f"# support {k} ({box}): fx {f.fx:.12g}, fy {f.fy:.12g}, fz {f.fz:.12g}\n")
        buf.write(
            f"# {int(beyond.sum())} of the {int(rows.sum())} cells lie beyond the footprint "
            f"(the march's spread at the toe: {np.sum(szz[beyond]) * area / weight:.2g} "
            f"of the weight; cells below {_ROW_FLOOR:g} of the peak szz left out); error: "
            "the estimated error of szz\n"
        )
        buf.write("x,y,szz,sxz,syz,error\n")
        cols = (X[rows], Y[rows], szz[rows], sxz[rows], syz[rows], error[rows])
        np.savetxt(buf, np.column_stack(cols), fmt="%.12g", delimiter=",")
        text = buf.getvalue()
    figure = _heap_figure(heap, solver, footprint, peak, secondary) if args.figure else None
    _write(args, text, figure)
    sys.stdout.write(summary)
    return {
        "weight": weight,
        "base_force": base,
        "support_forces": supports,
        "max_szz": peak[2],
        "max_at": peak[:2],
        "grid": grid,
        "steps": res.nz,
        "cells": int(rows.sum()),
    }


def _heap_figure(heap, solver, footprint, peak, secondary) -> bytes:
    """PNG bytes: a plan map of the base pressure with contours, the footprint's outline,
    the pours' sources and the supports."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    res = solver.result
    g = res.grid
    X, Y, szz = solver.base_cells()[:3]
    XE, YE = solver.to_user(*np.meshgrid(g.xe, g.ye))  # the cells' corners
    m = heap.medium
    title = (
        f"base pressure: {heap.closure.name} + {secondary}, phi {m.phi_deg:g} deg; "
        f"{len(heap.history.pours)} pour(s), {len(heap.supports)} support(s)\n"
        f"march on {g.shape[1]} x {g.shape[0]} cells of {g.dx:.3g}, {res.nz} depth steps"
        + (f" (grid turned by {solver.frame:.3g} deg)" if solver.frame else "")
    )
    fig, ax = plt.subplots(figsize=(7.5, 6), constrained_layout=True)
    try:
        shown = np.where(footprint, szz, np.nan)
        im = ax.pcolormesh(XE, YE, shown, cmap="viridis", shading="flat")
        levels = np.linspace(0.0, peak[2], 9)[1:-1]
        cs = ax.contour(X, Y, szz, levels=levels, colors="white", linewidths=0.7)
        ax.clabel(cs, fmt="%.3g", fontsize=7)
        # the footprint's outline, from the surface sampled finely enough that the contour
        # of h = 0+ shows no staircase
        n = max(600, 4 * max(g.shape))
        x0, x1, y0, y1 = XE.min(), XE.max(), YE.min(), YE.max()
        step = max(x1 - x0, y1 - y0) / n
        xs = np.arange(x0, x1 + step, step)
        ys = np.arange(y0, y1 + step, step)
        XS, YS = np.meshgrid(xs, ys)
        ax.contour(xs, ys, heap.surface(XS, YS), levels=[1e-9 * heap.top], colors="k")
        for k, pour in enumerate(heap.history.pours, 1):
            v = pour.source.vertices
            label = f"pour {k} (height {pour.height:g})"
            color = "red" if k == 1 else f"C{k % 10}"
            if len(v) == 1:
                ax.plot(v[:, 0], v[:, 1], "+", color=color, ms=12, mew=2, label=label)
            else:
                ax.plot(v[:, 0], v[:, 1], ".-", color=color, lw=2, label=label)
        for k, s in enumerate(heap.supports, 1):
            x0, y0, _, x1, y1, _ = s.box
            ax.add_patch(
                Rectangle(
                    (x0, y0),
                    x1 - x0,
                    y1 - y0,
                    fill=False,
                    ls="--",
                    ec="magenta",
                    label=f"support {k}",
                )
            )
        ax.plot(peak[0], peak[1], "*", color="white", mec="k", ms=11, label="max szz")
        ax.set(
            xlim=(x0, x1),
            ylim=(y0, y1),
            aspect="equal",
            xlabel="x",
            ylabel="y",
            title=title,
        )
        ax.title.set_fontsize(9)
        ax.legend(loc="upper right", fontsize=7)
        fig.colorbar(im, ax=ax, label=r"$\sigma_{zz}$ on the base", shrink=0.8)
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
    from .bodies.heap import DEFAULT_CELLS

    hp = sub.add_parser(
        "heap",
        help="base stress of a 3D heap: a cone or a stockpile, more pours, buried supports",
        description="Base stress of a 3D heap poured from a point (a cone) or along a path "
        "(a stockpile), with more pours and rigid boxes buried in it, by the 3D depth march. "
        "Plan coordinates x, y; z up from the base. Stresses compression positive, in units "
        "of --rho-g times length (Pa if --rho-g is in N/m^3 and lengths in metres). Prints a "
        "summary; --out writes the base stress on the march's cells as CSV, --figure a plan "
        "map. A list of points is x,y pairs separated by ';' (quote it).",
        epilog='example: raypile heap --path "-1,0;1,0" --pour "1.5,0.8@0.7" --support '
        '"-3,-0.2,0,3,0.2,0.25" --cells 96 --out base.csv --figure map.png',
    )
    hp.add_argument(
        "--path",
        required=True,
        metavar="X,Y;X,Y...",
        help="where the first pour is poured from: one point gives a cone, a polyline a "
        "stockpile (a ridge with conical ends)",
    )
    hp.add_argument(
        "--height", type=float, default=1.0, help="height of the first pour (default 1)"
    )
    hp.add_argument(
        "--pour",
        action="append",
        default=None,
        metavar="X,Y[;X,Y...]@HEIGHT",
        help="then pour from a point or a path up to HEIGHT (e.g. 1.5,0.8@0.7); repeatable, "
        "poured in order",
    )
    hp.add_argument(
        "--support",
        action="append",
        default=None,
        metavar="XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX",
        help="a rigid box buried in the heap (a reclaim tunnel), z up from the base; repeatable",
    )
    hp.add_argument(
        "--closure",
        type=str.upper,
        choices=["FPA", "BCC", "OSL"],
        default="FPA",
        help="the linear closure (any case; default FPA)",
    )
    hp.add_argument("--eta", type=float, default=None, help="eta of --closure OSL")
    hp.add_argument("--phi", type=float, default=33.0, help="angle of repose, degrees (default 33)")
    hp.add_argument(
        "--secondary",
        type=str.upper,
        choices=["D1", "D3"],
        default="D1",
        help="hoop coupling: D1 (mu_t = mu, the default) or D3 (mu_t = --mu-tilde)",
    )
    hp.add_argument("--mu-tilde", type=float, default=None, help="mu~ of --secondary D3")
    hp.add_argument(
        "--rho-g",
        type=float,
        default=1.0,
        help="weight per unit volume (default 1: stresses in units of the weight of a unit column)",
    )
    hp.add_argument(
        "--cells",
        type=int,
        default=DEFAULT_CELLS,
        help=f"cells of the march across the shorter side of the heap's plan (default "
        f"{DEFAULT_CELLS}, the library's: about 1 s on one core for one pour, 3-4 s "
        "for two or three; 96 gives a quick look in a few seconds; at most 2 million "
        "plan cells)",
    )
    hp.add_argument("--out", default=None, help="write the base stress as CSV to this file")
    hp.add_argument("--figure", default=None, help="write a PNG plan map of the base pressure")
    hp.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="a progress bar of the march on stderr (default: when stderr is a terminal)",
    )
    from .cli_response import add_parsers as add_response_parsers

    add_response_parsers(sub)
    args = parser.parse_args(_attach_coordinates(sys.argv[1:] if argv is None else argv))
    with warnings.catch_warnings():
        warnings.showwarning = _warning_line
        return _run(args)


def _warning_line(message, category, filename, lineno, file=None, line=None):
    """A warning as one line on stderr, named, without the source line it came from."""
    text = " ".join(str(message).split())
    print(
        f"raypile: warning ({category.__name__}): {text}", file=sys.stderr if file is None else file
    )


def _run(args) -> int:
    try:
        if args.command == "base":
            base_command(args)
        elif args.command == "cone":
            cone_command(args)
        elif args.command == "fit":
            fit_command(args)
        elif args.command == "heap":
            heap_command(args)
        elif args.command == "response":
            from .cli_response import response_command

            response_command(args)
        elif args.command == "response-fit":
            from .cli_response import response_fit_command

            response_fit_command(args)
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
