"""Command line: ``raypile gallery --out DIR`` renders every gallery script to PNG."""

from __future__ import annotations

import argparse
import runpy
import sys
from pathlib import Path

from . import __version__
from .errors import RaypileError

__all__ = ["main", "gallery_scripts", "render_gallery"]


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
    args = parser.parse_args(argv)
    try:
        if args.command == "gallery":
            files = render_gallery(args.out, args.only, args.dpi)
            if not files:
                raise RaypileError(f"no gallery script matches {args.only!r}.")
            print(f"{len(files)} figure(s) in {args.out}")
    except RaypileError as exc:
        print(f"raypile: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
