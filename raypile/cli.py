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
from pathlib import Path

import numpy as np

from . import __version__
from .errors import RaypileError

__all__ = ["main", "gallery_scripts", "render_gallery", "read_polygon", "base_command"]


def _gallery_dir() -> Path:
    here = Path(__file__).resolve().parent
    for cand in (here / "_gallery", here.parent / "gallery"):
        if cand.is_dir() and any(cand.glob("plot_*.py")):
            return cand
    raise RaypileError("the gallery scripts were not found next to the raypile package.")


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

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for script in gallery_scripts(only):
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
    """
    import shapely
    from shapely.geometry import Polygon, shape

    from ._validate import two_columns
    from .errors import InputTypeError, InvalidInputError

    path = Path(spec)
    text = spec
    if not spec.lstrip().upper().startswith(("POLYGON", "MULTIPOLYGON")):
        if not path.is_file():
            raise InvalidInputError(f"{spec!r} is neither WKT nor an existing file.")
        text = path.read_text()
        suffix = path.suffix.lower()
        if suffix in (".geojson", ".json"):
            try:
                data = json.loads(text)
            except json.JSONDecodeError as exc:
                raise InvalidInputError(f"{path}: not valid JSON ({exc}).") from None
            if data.get("type") == "FeatureCollection":
                feats = data.get("features") or []
                if len(feats) != 1:
                    raise InvalidInputError(f"{path}: expected one feature, found {len(feats)}.")
                data = feats[0]
            if data.get("type") == "Feature":
                data = data.get("geometry")
            try:
                return shape(data)
            except Exception as exc:  # shapely raises several kinds here
                raise InvalidInputError(f"{path}: not a GeoJSON geometry ({exc}).") from None
        if suffix == ".csv":
            rows = two_columns(text, str(path))
            if len(rows) < 3:
                raise InvalidInputError(f"{path}: a polygon needs at least 3 points.")
            return Polygon(rows)
    try:
        return shapely.from_wkt(text.strip())
    except Exception as exc:
        raise InputTypeError(f"could not read WKT: {exc}") from None


def base_command(args) -> dict:
    """Run ``raypile base``; returns the table written."""
    from . import BCC, FPA, OSL, Material, Pile
    from .errors import InvalidInputError

    poly = read_polygon(args.polygon)
    sand = Material(args.phi)
    if args.history == "bin":
        pile = Pile.bin(sand, poly, rho_g=args.rho_g)
    else:
        closures = {"FPA": lambda: FPA(sand), "BCC": lambda: BCC(sand)}
        if args.closure == "OSL":
            if args.eta is None:
                raise InvalidInputError("--closure OSL needs --eta.")
            closure = OSL(sand, eta=args.eta)
        else:
            closure = closures[args.closure]()
        xy = np.asarray(__import__("shapely").get_coordinates(poly))
        height = args.height
        if height is None:  # the smallest normal pile that contains the polygon
            height = float(np.max(xy[:, 1] + np.abs(xy[:, 0] - args.apex_x) * sand.tan_phi))
        parent = Pile.normal(closure, height, args.apex_x, rho_g=args.rho_g)
        pile = parent.carve(poly.intersection(parent.polygon) if args.clip else poly)
    if args.x:
        try:
            x = np.array([float(v) for v in args.x.split(",")])
        except ValueError:
            raise InvalidInputError(
                f"--x must be comma-separated numbers, got {args.x!r}."
            ) from None
    else:
        minx, _, maxx, _ = pile.polygon.bounds
        x = np.unique(
            np.concatenate([np.linspace(minx, maxx, args.points), pile.base_breakpoints()])
        )
    st = pile.base_stress(x)
    fz, fx = pile.base_force()
    table = {
        "x": x.tolist(),
        "szz": st.szz.tolist(),
        "sxz": st.sxz.tolist(),
        "sxx": st.sxx.tolist(),
        "weight": pile.weight,
        "base_force": fz,
        "history": pile.history.description,
    }
    fmt = args.format or ("json" if args.out and args.out.endswith(".json") else "csv")
    if fmt == "json":
        text = json.dumps(table, indent=1)
    else:
        buf = io.StringIO()
        buf.write(
            f"# {pile.history.description}; weight {pile.weight:.10g}, base force {fz:.10g}\n"
        )
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(["x", "szz", "sxz", "sxx"])
        for row in zip(x, st.szz, st.sxz, st.sxx):
            w.writerow([f"{v:.12g}" for v in row])
        text = buf.getvalue()
    if args.out:
        Path(args.out).write_text(text)
    else:
        sys.stdout.write(text)
    if args.figure:
        import matplotlib

        matplotlib.use("Agg", force=True)
        import matplotlib.pyplot as plt

        from .plotting import draw_pile, plot_base_stress

        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True, constrained_layout=True)
        draw_pile(a1, pile)
        a1.set_title(pile.history.description, fontsize=9)
        plot_base_stress(a2, pile, components=("szz", "sxz", "sxx"))
        a2.legend()
        a2.set_ylabel("base stress")
        fig.savefig(args.figure, dpi=120)
        plt.close(fig)
    if not math.isclose(fz, pile.weight, rel_tol=1e-9, abs_tol=1e-12):
        raise InvalidInputError(f"internal check failed: base force {fz} != weight {pile.weight}.")
    return table


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="raypile", description="Stresses in static sandpiles (light-ray Green functions)."
    )
    parser.add_argument("--version", action="version", version=f"raypile {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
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
    b.add_argument("polygon", help="WKT text, or a .wkt/.geojson/.json/.csv file")
    b.add_argument("--closure", choices=["FPA", "BCC", "OSL"], default="FPA")
    b.add_argument("--phi", type=float, default=30.0, help="angle of repose, degrees")
    b.add_argument("--eta", type=float, default=None, help="OSL eta (with --closure OSL)")
    b.add_argument(
        "--history",
        choices=["normal", "bin"],
        default="normal",
        help="normal: carved from a pile poured at --apex-x; bin: walls removed",
    )
    b.add_argument("--apex-x", type=float, default=0.0, help="where the parent was poured")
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
    b.add_argument("--points", type=int, default=201, help="evaluation points (plus breakpoints)")
    b.add_argument("--x", default=None, help="comma-separated x positions instead")
    b.add_argument("--out", default=None, help="output file (.csv or .json); default stdout")
    b.add_argument("--format", choices=["csv", "json"], default=None)
    b.add_argument("--figure", default=None, help="also write a PNG figure")
    args = parser.parse_args(argv)
    try:
        if args.command == "base":
            base_command(args)
        elif args.command == "gallery":
            files = render_gallery(args.out, args.only, args.dpi)
            if not files:
                raise RaypileError(f"no gallery script matches {args.only!r}.")
            print(f"{len(files)} figure(s) in {args.out}")
    except (RaypileError, OSError, ValueError, TypeError) as exc:
        print(f"raypile: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
