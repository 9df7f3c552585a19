"""Numbers typed in from the paper, with provenance: the files of ``data/paper/``.

Each file records the figure or page it comes from (see ``data/README.md``). Notebooks set
these beside the computed results in their "compared with the paper" cells. Other published
data (``data/literature/``, notebooks 5.x) are read by :func:`literature`, which checks that
every number names its source, where in it, its units and whether it is a model input or a
comparison.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path
from dataclasses import dataclass

import numpy as np

from anguilla import _paths
from anguilla.common import midline_table, validation

DATA_DIR = _paths.DATA / "paper"
LITERATURE_DIR = DATA_DIR.parent / "literature"
#: what every entry of a data/literature file must say
LITERATURE_FIELDS = ("id", "quantity", "value", "units", "use", "source", "where")


def path(name):
    """Path of ``data/paper/name``; a clear error if it is missing."""
    p = DATA_DIR / name
    if not p.is_file():
        available = ", ".join(sorted(f.name for f in DATA_DIR.glob("*"))) if DATA_DIR.is_dir() else "none"
        raise FileNotFoundError(f"data/paper/{name} not found (available: {available})")
    return p


def load(name):
    """Load ``data/paper/name``: JSON as a dict, CSV (``#`` comment lines allowed) as a list of dicts."""
    p = path(name)
    if p.suffix == ".json":
        return json.loads(p.read_text())
    if p.suffix == ".csv":
        lines = [line for line in p.read_text().splitlines() if line and not line.startswith("#")]
        return list(csv.DictReader(lines))
    raise ValueError(f"name = {name!r}: unsupported file type {p.suffix!r} (use .json or .csv)")


def literature(name):
    """Load ``data/literature/name`` (JSON): ``sources`` (citation, DOI) and ``values``.

    Returns the dict with ``values`` also indexed by id under ``by_id``. A clear error names any
    entry without one of :data:`LITERATURE_FIELDS` or whose source is not in ``sources``.
    """
    p = LITERATURE_DIR / name
    if not p.is_file():
        available = ", ".join(sorted(f.name for f in LITERATURE_DIR.glob("*"))) if LITERATURE_DIR.is_dir() else "none"
        raise FileNotFoundError(f"data/literature/{name} not found (available: {available})")
    data = json.loads(p.read_text())
    for key, source in data["sources"].items():
        if not source.get("citation") or not source.get("doi"):
            raise ValueError(f"data/literature/{name}: source {key!r} needs a citation and a DOI")
    for entry in data["values"]:
        missing = [f for f in LITERATURE_FIELDS if f not in entry]
        if missing:
            raise ValueError(f"data/literature/{name}: entry {entry.get('id')!r} lacks {missing}")
        if entry["source"] not in data["sources"]:
            raise ValueError(f"data/literature/{name}: entry {entry['id']!r} cites unknown source {entry['source']!r}")
    data["by_id"] = {entry["id"]: entry for entry in data["values"]}
    return data


@dataclass(frozen=True)
class MidlineTrial:
    """A digitised swimming trial (SI units): ``t`` (n_frames,) s, ``x`` and ``y`` (n_frames,
    n_points) m, head first, NaN where a point was not tracked; ``width`` (n_points,) the body's
    width at each point as a fraction of the body length (mass-centre weights); ``source`` its
    citation and licence."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    width: np.ndarray
    source: str


#: the lamprey trial's citation (the package and the chapter that describes its method)
FISHMECHR_CITATION = ("Tytell, E. D. & Hawkins, O. H., fishmechr 1.0.3, R package (github.com/tytell/fishmechr, "
                      "commit 6655ac9), dataset 'lampreydata', licence CC BY 4.0; method: Hawkins, O. H., Di Santo, "
                      "V. & Tytell, E. D. (2025), Biomechanics and energetics of swimming, in Integrative Fish "
                      "Biomechanics, Fish Physiology, Academic Press, doi:10.1016/bs.fp.2025.06.003")


def _literature_table(name):
    """A ``data/literature`` CSV (``#`` comment lines allowed) as a dict of float columns (NaN where empty)."""
    p = LITERATURE_DIR / name
    if not p.is_file():
        raise FileNotFoundError(f"data/literature/{name} not found")
    rows = list(csv.DictReader(line for line in p.read_text().splitlines() if not line.startswith("#")))
    return {key: np.array([float(r[key]) if r[key] else np.nan for r in rows]) for key in rows[0]}


#: the width profiles' citation (fishmechr's dataset 'fishwidth', digitised by E. D. Tytell)
FISHMECHR_WIDTH_CITATION = ("Tytell, E. D. & Hawkins, O. H., fishmechr 1.0.3, R package (github.com/tytell/fishmechr, "
                            "commit 6655ac9), dataset 'fishwidth' (R/data.R: 'Body width (diameter) as a function of "
                            "fractional arc length'), licence CC BY 4.0")


def body_widths():
    """Published body-width profiles: fishmechr's ``fishwidth`` (``data/literature/fishmechr-body-widths.csv``).

    Returns a dict: ``s`` (fractions of the body length, 20 points head to tail) and the full
    width (diameter) as a fraction of the body length of an American eel (``"eel"``, *Anguilla
    rostrata*) and a sea lamprey (``"ammocoete"``, *Petromyzon marinus*; fishmechr's column
    ``ammowidth``, a larva's), with ``"source"`` its citation. The source gives them for
    estimating a mass centre, where their scale cancels; it gives no height, depth, median-fin
    profile or mass.
    """
    widths = _literature_table("fishmechr-body-widths.csv")
    return {"s": widths["s"], "eel": widths["eel_width"], "ammocoete": widths["ammocoete_width"],
            "source": FISHMECHR_WIDTH_CITATION}


def lamprey_trial(trim=True):
    """The sea lamprey trial that ships with fishmechr (``data/literature/fishmechr-lamprey-trial.csv``).

    20 points from head to tail, 50 frames per second, a 15.5 cm animal swimming steadily; the
    width profile is fishmechr's ammocoete (``fishmechr-body-widths.csv``), as its vignette uses.
    ``trim`` leaves out the first two frames, in which no point was tracked (78 frames remain).
    Returns a :class:`MidlineTrial` (SI).
    """
    # the shared reader of long-format midline tables (kinematics.read_midline_csv uses it too)
    t, x, y, _ = midline_table.read(LITERATURE_DIR / "fishmechr-lamprey-trial.csv", trim=trim)
    points = np.arange(x.shape[1])
    widths = body_widths()
    # the width table is given at 20 equally spaced fractions of the length, as the trial's points are
    width = np.interp(np.linspace(0.0, 1.0, points.size), widths["s"], widths["ammocoete"])
    return MidlineTrial(t=t, x=x, y=y, width=width, source=FISHMECHR_CITATION)


#: the immersed-boundary lamprey's mode files (tytell/Viscosity, the only two files of it used here)
VISCOSITY_IB_CITATION = ("Tytell, E. D., Cooper, Lin & Reis (2023), J. Exp. Biol. 226, jeb245457, its repository "
                         "github.com/tytell/Viscosity (commit 89986f3), Data/sim{1,10}xcod.csv: the complex orthogonal "
                         "modes of the immersed-boundary lamprey's midline at 1x and 10x the viscosity of water "
                         "(notebooks Lamprey_COD-sim-data-v1x/-v10x, by Y. L. Lin); the repository states no licence")
#: the simulated lamprey's length in the simulation's units (cm): 4 pi (compare_cfd_live.Rmd: len.mm = 4*pi*10)
VISCOSITY_IB_LENGTH_CM = 4.0 * np.pi


def immersed_boundary_modes(viscosity):
    """The complex orthogonal modes of the immersed-boundary lamprey at ``viscosity`` 1 or 10 (x water).

    ``data/literature/tytell-viscosity-sim{1,10}xcod.csv``, unchanged from the repository (see
    :data:`VISCOSITY_IB_CITATION`): 321 points, equally spaced in arc length from the head, and the
    first three modes (unit vectors of an arbitrary phase) of the midline's lateral displacement in
    each frame's principal axes. The files hold no modal energies and no amplitude: only shapes.
    Returns a dict: ``s`` (fractions of the length), ``shapes`` (3, 321) complex, and the values the
    repository's notebooks stored beside them: ``travelling_index`` (3,), and for mode 1
    ``wavelength`` (in body lengths: the stored cm over :data:`VISCOSITY_IB_LENGTH_CM`) and
    ``winding_number`` (their unsigned sum; :func:`anguilla.analysis.kinematics.winding_number`);
    ``source``.
    """
    factor = validation.choice("viscosity", viscosity, (1, 10))
    p = LITERATURE_DIR / f"tytell-viscosity-sim{factor}xcod.csv"
    rows = list(csv.DictReader(p.read_text().splitlines()))
    points = np.array(sorted({int(r["point"]) for r in rows}))
    n_modes = max(int(r["mode"]) for r in rows)
    shapes = np.zeros((n_modes, points.size), complex)
    index = {int(p_): i for i, p_ in enumerate(points)}
    travelling = np.zeros(n_modes)
    for r in rows:
        k = int(r["mode"]) - 1
        shapes[k, index[int(r["point"])]] = float(r["modereal"]) + 1j * float(r["modeimag"])
        travelling[k] = float(r["traveling"])
    first = rows[0]
    return {"s": points / points[-1], "shapes": shapes, "travelling_index": travelling,
            "wavelength": float(first["wavelength"]) / VISCOSITY_IB_LENGTH_CM,
            "winding_number": float(first["windingnum"]), "source": VISCOSITY_IB_CITATION}


#: where the lamprey muscle's isometric records come from (notebook 5.5, section 2)
ISOMETRIC_CITATION = ("Lamprey myotomal muscle, preparation S15 (the work-loop data's preparation), isometric records "
                      "by T. L. Williams ('S15iso.dat' in the spreadsheet), MuscleData/isometric_data.csv of "
                      "github.com/tytell/muscle (commit 7ae9fa4, 2013, 'Added raw muscle data from Thelma'); the "
                      "repository states no licence, and the records state no lengths, stimulus or force unit")


def isometric_twitches():
    """The isometric force records of the lamprey muscle preparation S15, at three lengths.

    ``data/literature/tytell-muscle-s15-isometric.csv``, unchanged from the repository (see
    :data:`ISOMETRIC_CITATION`; old Mac line endings). 201 samples, 5 ms apart, of the force of the
    muscle held at a "short", a "middle" and a "long" length. Not used in the fit of
    :data:`anguilla.drives.williams.WILLIAMS_2010` (which was fitted to the work loops of
    ``s15sines``), so a test of the model out of its fit. The file states neither the lengths,
    nor the stimulus, nor the force's unit: its largest value is 0.946, read here as a fraction of
    P0 (67 mN/mm^2), an assumption that the comparison must state. Returns a dict: ``t`` (s),
    ``force`` ({"short", "middle", "long"}: arrays, as stored), ``source``.
    """
    p = LITERATURE_DIR / "tytell-muscle-s15-isometric.csv"
    lines = [line for line in p.read_text().replace("\r\n", "\n").replace("\r", "\n").split("\n") if line.strip()]
    rows = list(csv.reader(lines))
    header, values = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    return {"t": values[:, 0], "force": {name: values[:, k] for k, name in enumerate(header) if k > 0},
            "source": ISOMETRIC_CITATION}
