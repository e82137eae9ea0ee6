"""Measured facts about real piles, each with its source and what exactly was measured.

raypile ships no digitised data points: the published curves are not ours to redistribute,
and a digit read off a figure would be invented precision. What is held here is what the
sources (and the paper's account of them) state in words and numbers, with the route by
which each number reached raypile (``provenance``). Use it to annotate figures, to set the
angle of repose of a material, or as the target of a fit (``gallery/plot_fit_dip.py`` fits
``eta`` to the dip of Smid & Novosad's largest pile).

Examples
--------
>>> import raypile as rp
>>> sn = rp.reference_data["smid_novosad_1981"]
>>> sn.facts["repose_deg"].value, sn.facts["repose_deg"].uncertainty
(33.0, 1.0)
>>> sorted(rp.reference_data)
['smid_novosad_1981', 'vanel_1999']
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.errors import InputTypeError, InvalidInputError
from ..core.validation import two_columns

__all__ = ["Quantity", "Reference", "reference_data", "load_measurements"]


@dataclass(frozen=True)
class Quantity:
    """One measured number (or range) with its uncertainty, unit and meaning.

    Attributes
    ----------
    value : float or tuple of float
        The value, or ``(lo, hi)`` for a range.
    uncertainty : float or None
        The stated uncertainty (same unit); ``None`` when the source gives none (for example
        "about 30 %").
    unit : str
    meaning : str
        What exactly the number is.
    provenance : str
        Where raypile took it from.

    Examples
    --------
    >>> import raypile as rp
    >>> q = rp.reference_data["smid_novosad_1981"].facts["central_dip"]
    >>> q.value, q.unit, q.uncertainty is None
    (0.3, 'fraction of the maximum', True)
    """

    value: object
    uncertainty: float | None
    unit: str
    meaning: str
    provenance: str


@dataclass(frozen=True)
class Reference:
    """An experiment: its source, the system measured, the facts and the findings.

    Attributes
    ----------
    key : str
    citation : str
        The publication.
    system : str
        The piles: material, size, how they were built.
    measured : str
        What was measured, and how it was normalised.
    facts : dict of str to Quantity
    findings : tuple of str
        What the source (or the paper's account of it) states in words.
    provenance : str
        How these facts reached raypile.

    Examples
    --------
    >>> import raypile as rp
    >>> v = rp.reference_data["vanel_1999"]
    >>> "Phys. Rev. E" in v.citation, len(v.facts)
    (True, 0)
    """

    key: str
    citation: str
    system: str
    measured: str
    facts: dict = field(default_factory=dict)
    findings: tuple = ()
    provenance: str = ""

    def __str__(self):
        lines = [f"{self.key}: {self.citation}", f"  system: {self.system}"]
        lines.append(f"  measured: {self.measured}")
        for k, q in self.facts.items():
            v = q.value if not isinstance(q.value, tuple) else f"{q.value[0]:g}-{q.value[1]:g}"
            u = f" +/- {q.uncertainty:g}" if q.uncertainty is not None else ""
            lines.append(f"  {k} = {v}{u} {q.unit}: {q.meaning} [{q.provenance}]")
        lines += [f"  - {f}" for f in self.findings]
        lines.append(f"  provenance: {self.provenance}")
        return "\n".join(lines)


class _ReferenceData(Mapping):
    """Read-only mapping ``key -> Reference`` (``rp.reference_data``).

    Examples
    --------
    >>> import raypile as rp
    >>> [ref.key for ref in rp.reference_data.values()]
    ['smid_novosad_1981', 'vanel_1999']
    >>> rp.reference_data["vanel_1999"].findings[0]
    'a localized source gives a dip of the base pressure under the apex'
    """

    def __init__(self, refs):
        self._refs = {r.key: r for r in refs}

    def __getitem__(self, key):
        try:
            return self._refs[key]
        except (KeyError, TypeError):
            raise InvalidInputError(
                f"no reference data {key!r}; available: {', '.join(sorted(self._refs))}."
            ) from None

    def __iter__(self):
        return iter(self._refs)

    def __len__(self):
        return len(self._refs)

    def __repr__(self):
        return f"reference_data({', '.join(self._refs)})"


_PAPER = (
    "Wittmer, Cates & Claudin, 'Stress propagation and arching in static sandpiles' "
    "(J. Phys. I France 7, 39 (1997))"
)

reference_data = _ReferenceData(
    [
        Reference(
            key="smid_novosad_1981",
            citation=(
                "J. Smid and J. Novosad, 'Pressure distribution under heaped bulk solids', "
                "Proc. 1981 Powtech Conference, Ind. Chem. Eng. Symp. 63, D3V 1-12 (1981)"
            ),
            system=(
                "conical piles poured from a point source onto a rough rigid base, of quartz "
                "sand and of NPK-1 fertiliser, 20-60 cm high"
            ),
            measured=(
                "the vertical normal stress on the base against r/R, normalised by the pile's "
                "weight (Fig. 6 of the paper shows it with the FPA predictions)"
            ),
            facts={
                "height_m": Quantity(
                    (0.20, 0.60), None, "m", "heights of the piles", f"{_PAPER}, Secs. 2.3, 3"
                ),
                "repose_deg": Quantity(
                    33.0,
                    1.0,
                    "degrees",
                    "angle of repose of both materials",
                    f"{_PAPER}, caption of Fig. 6",
                ),
                "central_dip": Quantity(
                    0.30,
                    None,
                    "fraction of the maximum",
                    "the pressure under the apex is about 30 % below the maximum of the base "
                    "pressure, for the largest pile ('about': no digits beyond these)",
                    "raypile issue 10, reading the data shown in Fig. 6 of the paper",
                ),
            },
            findings=(
                f"a pronounced dip of the base pressure beneath the apex ({_PAPER}, Sec. 1)",
                "stresses normalised by the weight collapse for piles of different heights: "
                f"RSF scaling holds to experimental accuracy ({_PAPER}, Sec. 3)",
                "the depth of the dip depends on the pile size (raypile issue 10)",
                "FPA with D1 fits the sand slightly better and with D2 the fertiliser, with no "
                f"adjustable parameter ({_PAPER}, Sec. 3)",
            ),
            provenance=(
                "numbers as stated in the text and captions of the paper and in raypile issue "
                "10; no point of the measured curves is shipped"
            ),
        ),
        Reference(
            key="vanel_1999",
            citation=(
                "L. Vanel, D. Howell, D. Clark, R. P. Behringer and E. Clement, 'Memories in "
                "sand: experimental tests of construction history on stress distributions "
                "under sandpiles', Phys. Rev. E 60, R5040 (1999)"
            ),
            system=(
                "sandpiles built in two ways on the same base: from a localized source above "
                "the apex, and by raining the grains uniformly over the area"
            ),
            measured="the vertical normal stress on the base against the distance from the axis",
            facts={},
            findings=(
                "a localized source gives a dip of the base pressure under the apex",
                "raining gives a maximum of the base pressure at the centre (no dip)",
            ),
            provenance=(
                "the qualitative findings as stated in raypile issue 10; no numbers are "
                "shipped (gallery/plot_fabric_vanel.py contrasts the two histories)"
            ),
        ),
    ]
)


def load_measurements(path):
    """Read a two-column CSV of ``r/R`` and base pressure (header and ``#`` lines allowed).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file. Radii must be non-negative and pressures non-negative
        (compression positive).

    Returns
    -------
    (r_over_R, pressure) : tuple of ndarray

    Examples
    --------
    >>> import os
    >>> import tempfile
    >>> import raypile as rp
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     path = os.path.join(tmp, "base.csv")
    ...     with open(path, "w") as f:
    ...         for line in ["r/R,pressure", "# a measured dip", "0,0.9", "0.3,1.2", "1,0"]:
    ...             print(line, file=f)
    ...     r, p = rp.load_measurements(path)
    >>> r.tolist(), p.tolist()
    ([0.0, 0.3, 1.0], [0.9, 1.2, 0.0])
    >>> bool(p[0] < p.max())  # less pressure under the apex than around it
    True
    """
    if not isinstance(path, (str, os.PathLike)):
        raise InputTypeError(
            f"path must be a file name (str or os.PathLike), got {type(path).__name__}."
        )
    p = Path(path)
    if not p.is_file():
        what = "is a directory, not a file" if p.is_dir() else "no such file"
        raise InvalidInputError(f"{str(path)!r}: {what}.")
    try:
        text = p.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise InvalidInputError(f"{path}: not a text (CSV) file.") from None
    a = two_columns(text, str(path), exact=True)
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{path}: NaN or infinite values.")
    if np.any(a[:, 0] < 0):
        raise InvalidInputError(f"{path}: r/R must be non-negative.")
    if np.any(a[:, 1] < 0):
        raise InvalidInputError(
            f"{path}: a base pressure is negative ({a[:, 1].min():g}); a cohesionless pile "
            "cannot pull on its base. Check the sign convention (compression positive)."
        )
    return a[:, 0], a[:, 1]
