"""The flat module paths of raypile 0.2 (``raypile.pile``, ``raypile.profile``, ...).

They still import, with a ``DeprecationWarning`` naming the new path. A path that moved to
one module is that module (so ``monkeypatch.setattr`` on it reaches the real thing); one
whose names went to several modules is a proxy that finds each name where it went.
``raypile.fabric``, ``raypile.march`` and ``raypile.fit`` are packages now, which export
the names the modules had.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import types
import warnings

__all__ = ["MOVED", "RENAMED", "PRELOADED", "install", "module_for", "warn_moved"]

#: old module -> the module(s) its names live in now
MOVED = {
    "raypile.errors": ("raypile.core.errors",),
    "raypile._validate": ("raypile.core.validation",),
    "raypile.stress": ("raypile.core.stress",),
    "raypile.material": ("raypile.constitutive.material",),
    "raypile.medium": ("raypile.constitutive.medium",),
    "raypile.closure": ("raypile.constitutive.closure",),
    "raypile.secondary": ("raypile.constitutive.secondary",),
    "raypile.interface": ("raypile.constitutive.split",),
    "raypile.shapes": ("raypile.geometry.shapes",),
    "raypile.supports": ("raypile.geometry.supports",),
    "raypile.history": ("raypile.fabric.history",),
    "raypile.engine": ("raypile.rays.engine",),
    "raypile.green": ("raypile.rays.green",),
    "raypile.reference": ("raypile.rays.reference",),
    "raypile.strips": ("raypile.rays.tables", "raypile.geometry.polygons", "raypile.core.errors"),
    "raypile.axisym": ("raypile.march.axisym",),
    "raypile.profile": ("raypile.rsf.profile", "raypile.rsf.system"),
    "raypile.bvp": ("raypile.rsf.bvp",),
    "raypile.cone": (
        "raypile.rsf.cone",
        "raypile.constitutive.secondary",
        "raypile.core.errors",
        "raypile.fit.measured",
    ),
    "raypile.comparison": ("raypile.rsf.comparison",),
    "raypile.stability": ("raypile.analysis.stability",),
    "raypile.loads": ("raypile.analysis.loads",),
    "raypile.pile": ("raypile.bodies.pile", "raypile.geometry.polygons"),
    "raypile.conepile": (
        "raypile.bodies.cone",
        "raypile.core.stress",
        "raypile.studies.crater",
        "raypile.core.errors",
        "raypile.solvers.axisym",
    ),
    "raypile.repose": ("raypile.studies.repose",),
    "raypile.tunnel": ("raypile.studies.tunnel",),
    "raypile.measured": ("raypile.fit.measured",),
}
#: names renamed when they became public in their subpackage (old -> new)
RENAMED = {
    "WEIGHT_RTOL": "WEIGHT_TOL",
    "_free_edges": "free_edges",
    "_hoop_gain": "hoop_gain",
    "_ClosureLaw": "ClosureLaw",
    "_Checker": "Checker",
    "_limiter": "limiter",
    "_column_material": "column_material",
    "_LEAK_CELLS": "LEAK_CELLS",
    "_RSF": "RSF",
    "_surface": "surface_slopes",
    "_osl_cone": "osl_cone",
    "_plain_osl": "is_plain_osl",
    "_ode_solution_uncached": "general_solution",
    "_shoot_from_centre": "shoot_from_centre",
}
#: old modules whose name is now also a public function of raypile (``rp.stability``):
#: aliased when raypile is imported, so that importing the old path cannot rebind the
#: package's attribute to the module (raypile 0.2 had them loaded already, too). They
#: therefore import without a warning.
PRELOADED = ("raypile.stability",)


class _Proxy(types.ModuleType):
    """An old module whose names now live in several modules."""

    def __init__(self, name, targets):
        super().__init__(name, f"Moved: see {', '.join(targets)}.")
        self._targets = targets

    def __getattr__(self, attr):
        if attr == "__all__":  # from <old path> import *: every target's names
            names = []
            for target in self._targets:
                names += [
                    n
                    for n in getattr(importlib.import_module(target), "__all__", ())
                    if n not in names
                ]
            return names
        for target in self._targets:
            mod = importlib.import_module(target)
            for candidate in (attr, RENAMED.get(attr)):
                if candidate and hasattr(mod, candidate):
                    return getattr(mod, candidate)
        raise AttributeError(
            f"module {self.__name__!r} has no attribute {attr!r} (its names moved to "
            f"{', '.join(self._targets)})"
        )

    def __dir__(self):
        names = set()
        for target in self._targets:
            names.update(getattr(importlib.import_module(target), "__all__", ()))
        return sorted(names)


class _Loader(importlib.abc.Loader):
    def create_module(self, spec):
        warn_moved(spec.name, stacklevel=2)  # the import machinery's own frames are skipped
        return module_for(spec.name)

    def exec_module(self, module):
        pass


def warn_moved(name, stacklevel):
    """The DeprecationWarning of an old module path."""
    warnings.warn(
        f"{name} moved to {' and '.join(MOVED[name])}; import the names from raypile "
        "(or from the new modules). The old path goes in the next release.",
        DeprecationWarning,
        stacklevel=stacklevel + 1,
    )


def module_for(name):
    """The module an old path stands for: its one target, or a proxy of several."""
    targets = MOVED[name]
    if len(targets) == 1:
        return importlib.import_module(targets[0])
    return _Proxy(name, targets)


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname in MOVED:
            return importlib.util.spec_from_loader(fullname, _Loader())
        return None


def install():
    """Put the finder of the old module paths on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())
    for name in PRELOADED:
        sys.modules.setdefault(name, module_for(name))
