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

__all__ = ["MOVED", "install"]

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
    ),
    "raypile.repose": ("raypile.studies.repose",),
    "raypile.tunnel": ("raypile.studies.tunnel",),
    "raypile.measured": ("raypile.fit.measured",),
}
#: names renamed when they became public in their subpackage (old -> new)
RENAMED = {"WEIGHT_RTOL": "WEIGHT_TOL", "_free_edges": "free_edges"}


class _Proxy(types.ModuleType):
    """An old module whose names now live in several modules."""

    def __init__(self, name, targets):
        super().__init__(name, f"Moved: see {', '.join(targets)}.")
        self._targets = targets

    def __getattr__(self, attr):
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
        targets = MOVED[spec.name]
        warnings.warn(
            f"{spec.name} moved to {' and '.join(targets)}; import the names from raypile "
            "(or from the new modules). The old path goes in the next release.",
            DeprecationWarning,
            stacklevel=6,
        )
        if len(targets) == 1:
            return importlib.import_module(targets[0])
        return _Proxy(spec.name, targets)

    def exec_module(self, module):
        pass


class _Finder(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname in MOVED:
            return importlib.util.spec_from_loader(fullname, _Loader())
        return None


def install():
    """Put the finder of the old module paths on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Finder) for f in sys.meta_path):
        sys.meta_path.append(_Finder())
