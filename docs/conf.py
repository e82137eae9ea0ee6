"""Sphinx configuration of the raypile documentation.

Build from the repository root with ``python -m sphinx -W -b html docs docs/_build/html``.
The API reference (``docs/api/index.rst``) is written here, at build time, from
``raypile.__all__``: a name added to ``__all__`` later appears without editing the docs.
"""

from __future__ import annotations

import inspect
import os
import sys
from pathlib import Path

import sphinx.ext.autosummary as _autosummary

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
# Document the raypile of this checkout, not whatever version is installed.
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(DOCS))  # sg_scrapers
os.environ.setdefault("MPLBACKEND", "Agg")

import raypile  # noqa: E402

# -- project ----------------------------------------------------------------------------------

project = "raypile"
author = "the raypile developers"
copyright = "the raypile developers"
release = raypile.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
]

templates_path = ["_templates"]
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]
default_role = "code"
# Docstrings write the absolute shear as |U| (the paper's notation), which reST would read
# as a substitution reference; define it to stand for itself.
rst_prolog = r"""
.. |U| replace:: \|U\|
"""
# MathJax is loaded from its CDN only when a page has math; the checker treats a failed
# load as a console error, so the site has no math markup and needs no network.

# -- API reference generated from raypile.__all__ -----------------------------------------

# Known names by group. A name not listed here is placed by the rules in _group_of, and
# anything still unplaced goes to "Other": nothing in __all__ is ever dropped.
API_GROUPS: list[tuple[str, str, list[str]]] = [
    (
        "materials",
        "Materials, media and closures",
        ["Material", "Closure", "IFE", "OSL", "BCC", "FPA", "Medium", "Interface"],
    ),
    (
        "histories",
        "Construction histories and piles",
        ["History", "NonlinearHistory", "Pile", "Stress", "Rays", "upsilon", "psi"],
    ),
    (
        "profiles",
        "Normal-pile profiles (radial stress fields)",
        [
            "normal_profile",
            "closed_form",
            "Profile",
            "trollope_profile",
            "edwards_oakeshott_profile",
            "ComparisonProfile",
        ],
    ),
    (
        "cones",
        "Conical piles and secondary closures",
        [
            "cone_profile",
            "ConeProfile",
            "Secondary",
            "D1",
            "D2",
            "D3",
            "Cone",
            "ConeStress",
            "ConeStability",
            "crater_repose",
            "CraterRepose",
            "load_measurements",
        ],
    ),
    (
        "solvers",
        "Finite-volume marches",
        ["march", "MarchResult", "march_cone", "ConeMarchResult", "march_axisym", "AxisymMarch"],
    ),
    (
        "loads",
        "Loads and supports",
        [
            "PointLoad",
            "SurfaceLoad",
            "AreaLoad",
            "LoadResponse",
            "Support",
            "Traction",
            "tunnel_load",
            "TunnelLoad",
        ],
    ),
    (
        "stability",
        "Stability and repose angles",
        ["stability", "Stability", "beta_max", "tilted_repose"],
    ),
    ("fitting", "Fitting measured profiles", []),
    ("errors", "Errors and warnings", []),
    ("other", "Other", []),
]


def _group_of(name: str) -> str:
    """The group key of a public name: listed, then by kind or module, else 'other'."""
    for key, _, names in API_GROUPS:
        if name in names:
            return key
    obj = getattr(raypile, name)
    if inspect.isclass(obj) and issubclass(obj, (raypile.RaypileError, Warning)):
        return "errors"
    module = getattr(obj, "__module__", "") or ""
    by_module = {
        "raypile.rsf.cone": "cones",
        "raypile.bodies.cone": "cones",
        "raypile.constitutive.secondary": "cones",
        "raypile.march": "solvers",
        "raypile.march.axisym": "solvers",
        "raypile.analysis.loads": "loads",
        "raypile.geometry.supports": "loads",
        "raypile.studies.tunnel": "loads",
        "raypile.analysis.stability": "stability",
        "raypile.studies.repose": "stability",
        "raypile.constitutive.material": "materials",
        "raypile.constitutive.closure": "materials",
        "raypile.constitutive.medium": "materials",
        "raypile.bodies.pile": "histories",
        "raypile.fabric.history": "histories",
        "raypile.rsf.profile": "profiles",
        "raypile.rsf.comparison": "profiles",
        "raypile.fit": "fitting",
    }
    return by_module.get(module, "other")


def api_groups() -> list[tuple[str, list[str]]]:
    """(title, names) for every non-empty group, names in the order of ``__all__``."""
    placed: dict[str, list[str]] = {key: [] for key, _, _ in API_GROUPS}
    for name in raypile.__all__:
        placed[_group_of(name)].append(name)
    return [(title, placed[key]) for key, title, _ in API_GROUPS if placed[key]]


def write_api_index(path: Path) -> None:
    lines = [
        ".. Generated by docs/conf.py from raypile.__all__ at build time; do not edit.",
        "",
        "API reference",
        "=============",
        "",
        "Every public name of ``raypile`` (``import raypile as rp``), generated from",
        "``raypile.__all__``. Angles are in degrees, stresses in units of ``rho_g`` times",
        "length (see :doc:`/conventions`).",
        "",
        ".. currentmodule:: raypile",
        "",
    ]
    for title, names in api_groups():
        lines += [title, "-" * len(title), "", ".. autosummary::", "   :toctree: generated", ""]
        lines += [f"   {name}" for name in names]
        lines.append("")
    text = "\n".join(lines)
    path.parent.mkdir(exist_ok=True)
    # Rewrite only on change, so an unchanged __all__ does not force a full rebuild.
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


write_api_index(DOCS / "api" / "index.rst")

autosummary_generate = True
autosummary_imported_members = True
# the API tables show each docstring's first sentence; the paper's abbreviations ("eq. (5)",
# "Sec. 3", "Fig. 6") do not end it
_autosummary.WELL_KNOWN_ABBREVIATIONS = (
    *_autosummary.WELL_KNOWN_ABBREVIATIONS,
    "eq.",
    "eqs.",
    "Eq.",
    "Sec.",
    "Secs.",
    "Fig.",
    "Figs.",
    "cf.",
)
autodoc_typehints = "none"
autodoc_member_order = "bysource"

numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()

# -- gallery ------------------------------------------------------------------------------------

sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "gallery"),
    "gallery_dirs": "auto_gallery",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": False,
    "only_warn_on_example_error": False,
    "reference_url": {},
    "show_memory": False,
    # The scripts draw one figure over several cells: show it finished, once (sg_scrapers).
    "image_scrapers": ("sg_scrapers.figures_at_end",),
    "write_computation_times": False,
}

# -- HTML ---------------------------------------------------------------------------------------

html_theme = "pydata_sphinx_theme"
html_title = f"raypile {release}"
html_static_path = ["_static"]
# A site without an icon makes the browser log a 404 for /favicon.ico.
html_favicon = "_static/favicon.png"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 4,
}
# Without a default mode the theme's script logs "Got invalid theme mode" on a first visit.
html_context = {"default_mode": "auto"}
html_sidebars = {"index": []}
html_show_sourcelink = False
