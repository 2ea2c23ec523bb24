"""The embedded perception's fitted models, cached: fitting them on the reference images takes ~2 s.

A mission used to fit the colour model, the close model and the two landscape models at every start,
the biggest part of its set-up. The fit is deterministic, so its result is kept on disk under a digest
of everything it reads: the reference folders' files (the verifier's weights among them: the close
model is calibrated on what the verifier accepts), the object classes (each a knowledge-file entry, with
its own references folder if it names one), the perception package's source, the VLM config and the
versions of Python, numpy, OpenCV and torch. A class added to the knowledge file is fitted at the next
start and cached like the shipped ones. A hit holds the very numbers the same computation on
the same machine gives, so a mission runs the same with or without the cache (tested); anything that
could change the fit changes the digest and is refitted. A process keeps what it loaded or fitted.

The folder is $OCEANPLAN_CACHE, else $XDG_CACHE_HOME/oceanplan, else ~/.cache/oceanplan. One that cannot
be written or read only costs the refit. The cache holds data, never code: each file is an .npz of plain
numeric arrays and a JSON header (format, digest, the models' kinds, a sha256 of it all), read with
pickles refused. A file that does not load or fails a check (its arrays' names, dtypes and shapes, the
header's fields, the hash) is refitted and replaced with a warning, and nothing in it is run. The hash
catches damage, not forgery: whoever can write the cache folder can change what perception sees, but
not run code through it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import os
import platform
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import torch

from oceanplan.config import VLMConfig
from oceanplan.perception.colour import BINS, ColourModel, WaterBasis
from oceanplan.perception.detector import Check, Detector
from oceanplan.perception.geometry import CloseModel
from oceanplan.perception.landscape import LandscapeModel, SeabedModel
from oceanplan.perception.references import References, folders

LOG = logging.getLogger("oceanplan.perception")
_MEMO: dict[str, Fitted] = {}

FORMAT = 1
"""The layout of a cache file; a file of another is refitted."""
_DTYPES = {
    "basis_water": np.float32,
    "basis_e1": np.float32,
    "basis_e2": np.float32,
    "colour_tables": np.float32,
    "close_mean": np.float64,
    "close_scale": np.float64,
    "close_coef": np.float64,
    "landscape_centroids": np.float32,
    "landscape_scale": np.float32,
    "seabed_mean": np.float32,
    "seabed_scale": np.float32,
    "seabed_weights": np.float64,
}
"""The arrays of a cache file besides its header, and the dtype the fit gives each."""
_CLOSE = ("close_mean", "close_scale", "close_coef")
"""CloseModel.weights' three arrays per kind, stacked in the kinds' order."""
_HEADER = ("format", "digest", "close_kinds", "landscape_kinds", "seabed_kinds")
_MAX_BYTES = 64 << 20
"""A cache file is ~0.1 MB; one that would unpack to more than this is not read."""


@dataclass(frozen=True)
class Fitted:
    """What the embedded perception learns from the references; `seabed` has no background function (the
    detector it is used with supplies it)."""

    colour: ColourModel
    close: CloseModel
    landscape: LandscapeModel
    seabed: SeabedModel


def cache_dir() -> Path:
    if folder := os.environ.get("OCEANPLAN_CACHE"):
        return Path(folder)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "oceanplan"


def digest(folder: Path, config: VLMConfig, refs: References) -> str:
    """sha256 of everything the fit of `refs` (read from `folder`) reads (see the module docstring)."""
    h = hashlib.sha256()
    extra = folders(refs, Path(folder))[1:]
    for path in [
        *sorted(p for p in Path(folder).iterdir() if p.is_file()),
        *(p for f in extra for p in sorted(Path(f).iterdir()) if p.is_file()),
        *sorted(Path(__file__).parent.glob("*.py")),
    ]:
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(repr(dataclasses.asdict(config)).encode())
    h.update(repr(refs.classes).encode())
    h.update(f"{platform.python_version()} {np.__version__} {cv2.__version__} {torch.__version__}".encode())
    return h.hexdigest()


def fit(refs: References, config: VLMConfig, verifier: Check | None) -> Fitted:
    detector = Detector(refs, config, verifier)
    assert detector.close_model is not None  # fitted by the constructor (None only while it calibrates)
    seabed = SeabedModel.from_references(refs, detector.model.basis, detector.background)
    return Fitted(
        detector.model,
        detector.close_model,
        LandscapeModel.from_references(refs, detector.model.basis),
        dataclasses.replace(seabed, background=None),
    )


def load_or_fit(folder: Path, refs: References, config: VLMConfig, verifier: Check | None) -> Fitted:
    """The models fitted on `refs`, read from `folder`, with `config` and `verifier`: from this process's
    memory, the cache folder, or a fit."""
    key = digest(folder, config, refs)
    if key in _MEMO:
        return _MEMO[key]
    path = cache_dir() / "perception" / f"{key}.npz"
    fitted: Fitted | None
    try:
        fitted = _read(path, key, refs)
    except FileNotFoundError:
        fitted = None
    except Exception as exc:  # unreadable, not ours or failing a check: refit and replace it
        LOG.warning("refitting perception: the cached %s did not load (%s)", path, exc)
        fitted = None
    if fitted is None:
        fitted = fit(refs, config, verifier)
        _store(path, encode(fitted, key))
    _MEMO[key] = fitted
    return fitted


def encode(fitted: Fitted, key: str) -> dict[str, np.ndarray]:
    """`fitted` as the arrays of a cache file for the inputs with digest `key`, sealed (`seal`)."""
    basis = fitted.colour.basis
    assert fitted.landscape.basis is basis and fitted.seabed.basis is basis  # fit() shares one
    close = fitted.close.weights
    header = {
        "format": FORMAT,
        "digest": key,
        "close_kinds": list(close),
        "landscape_kinds": list(fitted.landscape.kinds),
        "seabed_kinds": list(fitted.seabed.kinds),
    }
    arrays = {
        "basis_water": basis.water,
        "basis_e1": basis.e1,
        "basis_e2": basis.e2,
        "colour_tables": fitted.colour.tables,
        **{name: np.stack([w[i] for w in close.values()]) for i, name in enumerate(_CLOSE)},
        "landscape_centroids": fitted.landscape.centroids,
        "landscape_scale": fitted.landscape.scale,
        "seabed_mean": fitted.seabed.mean,
        "seabed_scale": fitted.seabed.scale,
        "seabed_weights": fitted.seabed.weights,
    }
    return seal(header, arrays)


def seal(header: dict[str, Any], arrays: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """`arrays` and, as "header", `header` with the sha256 of both added, in UTF-8 JSON bytes."""
    text = json.dumps({**header, "sha256": _content_hash(header, arrays)})
    return {**arrays, "header": np.frombuffer(text.encode(), np.uint8)}


def decode(stored: Mapping[str, np.ndarray], key: str, refs: References) -> Fitted:
    """The models in the arrays of a cache file for the inputs with digest `key` and references `refs`,
    once they pass every check; ValueError names the first that fails."""
    names, expected = set(stored), {*_DTYPES, "header"}
    if names != expected:
        raise ValueError(f"arrays {sorted(expected - names)} missing, {sorted(names - expected)} unexpected")
    raw = stored["header"]
    if raw.dtype != np.uint8 or raw.ndim != 1:
        raise ValueError(f"header of dtype {raw.dtype} and shape {raw.shape}, expected uint8 bytes")
    header = json.loads(raw.tobytes().decode())
    if not isinstance(header, dict) or set(header) != {*_HEADER, "sha256"}:
        fields = sorted(header) if isinstance(header, dict) else header
        raise ValueError(f"header fields {fields!r}, expected {sorted([*_HEADER, 'sha256'])}")
    if header["format"] != FORMAT:
        raise ValueError(f"format {header['format']!r}, this version reads {FORMAT}")
    if header["digest"] != key:
        raise ValueError(f"fitted on other inputs (digest {header['digest']!r})")
    expected_kinds = {
        "close_kinds": list(refs.names),  # the detector calibrates one close model per class
        "landscape_kinds": list(dict.fromkeys(kind for kind, _ in refs.landscapes)),
        "seabed_kinds": list(dict.fromkeys(kind for kind, _ in refs.seabed)),
    }
    for field, kinds in expected_kinds.items():
        if header[field] != kinds:
            raise ValueError(f"{field} {header[field]!r}, expected {kinds}")
    a = {name: stored[name] for name in _DTYPES}
    for name, dtype in _DTYPES.items():
        if a[name].dtype != np.dtype(dtype):
            raise ValueError(f"{name} of dtype {a[name].dtype}, expected {np.dtype(dtype)}")
    c, lk, sk = (len(kinds) for kinds in expected_kinds.values())
    n, m, s = (a[name].shape[-1] if a[name].ndim else 0 for name in ("close_scale", "landscape_scale", "seabed_scale"))
    shapes = {
        "basis_water": (3,),
        "basis_e1": (3,),
        "basis_e2": (3,),
        "colour_tables": (3, len(refs.labels), int(np.prod(BINS))),
        "close_mean": (c, n),
        "close_scale": (c, n),
        "close_coef": (c, n + 1),
        "landscape_centroids": (lk, m),
        "landscape_scale": (m,),
        "seabed_mean": (s,),
        "seabed_scale": (s,),
        "seabed_weights": (s + 1, sk),
    }
    for name, shape in shapes.items():
        if a[name].shape != shape or not a[name].size:
            raise ValueError(f"{name} of shape {a[name].shape}, expected {shape}")
    if header["sha256"] != _content_hash({k: v for k, v in header.items() if k != "sha256"}, a):
        raise ValueError("its content does not match its sha256")

    a = {name: np.ascontiguousarray(array) for name, array in a.items()}
    basis = WaterBasis(a["basis_water"], a["basis_e1"], a["basis_e2"])
    mean, scale, coef = (a[name] for name in _CLOSE)
    return Fitted(
        ColourModel(basis, a["colour_tables"]),
        CloseModel(
            {kind: (mean[i].copy(), scale[i].copy(), coef[i].copy()) for i, kind in enumerate(header["close_kinds"])}
        ),
        LandscapeModel(basis, tuple(header["landscape_kinds"]), a["landscape_centroids"], a["landscape_scale"]),
        SeabedModel(basis, tuple(header["seabed_kinds"]), a["seabed_mean"], a["seabed_scale"], a["seabed_weights"]),
    )


def _content_hash(header: dict[str, Any], arrays: Mapping[str, np.ndarray]) -> str:
    h = hashlib.sha256(json.dumps(header, sort_keys=True).encode())
    for name in sorted(arrays):
        array = arrays[name]
        h.update(f"\0{name} {array.dtype.str} {array.shape}\0".encode() + array.tobytes())
    return h.hexdigest()


def _read(path: Path, key: str, refs: References) -> Fitted:
    with path.open("rb") as file:
        stored = np.load(file, allow_pickle=False)  # data only: a pickle, or an object array inside, raises
        if not isinstance(stored, np.lib.npyio.NpzFile):
            raise ValueError("not an .npz archive")
        with stored:
            sizes = [info.file_size for info in stored.zip.infolist()] if stored.zip else []
            if sum(sizes) > _MAX_BYTES:
                raise ValueError(f"unpacks to more than {_MAX_BYTES} bytes")
            return decode(stored, key, refs)


def _store(path: Path, stored: dict[str, np.ndarray]) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, delete=False) as tmp:
            np.savez(tmp, allow_pickle=False, **stored)
        os.replace(tmp.name, path)  # whole or not at all: a parallel run reads one or the other
    except OSError as exc:
        LOG.warning("perception's fitted models were not cached in %s (%s)", path.parent, exc)
