"""The embedded perception's fitted models, cached: fitting them on the reference images takes ~2 s.

A mission used to fit the colour model, the close model and the two landscape models at every start,
the biggest part of its set-up. The fit is deterministic, so its result is kept on disk under a digest
of everything it reads: the reference folder's files (the verifier's weights among them: the close
model is calibrated on what the verifier accepts), the perception package's source, the VLM config and
the versions of Python, numpy, OpenCV and torch. A hit is the pickled result of the same computation on
the same machine, so a mission runs the same with or without the cache (tested); anything that could
change the fit changes the digest and is refitted. A process keeps what it loaded or fitted.

The folder is $OCEANPLAN_CACHE, else $XDG_CACHE_HOME/oceanplan, else ~/.cache/oceanplan. One that cannot
be written or read only costs the refit; a file that does not unpickle is refitted and replaced. Only
load a cache folder you trust: it holds pickles.
"""

from __future__ import annotations

import dataclasses
import hashlib
import logging
import os
import pickle
import platform
import tempfile
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
import torch

from oceanplan.config import VLMConfig
from oceanplan.perception.colour import ColourModel
from oceanplan.perception.detector import Check, Detector
from oceanplan.perception.geometry import CloseModel
from oceanplan.perception.landscape import LandscapeModel, SeabedModel
from oceanplan.perception.references import References

LOG = logging.getLogger("oceanplan.perception")
_MEMO: dict[str, Fitted] = {}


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


def digest(folder: Path, config: VLMConfig) -> str:
    """sha256 of everything the fit reads (see the module docstring)."""
    h = hashlib.sha256()
    for path in [
        *sorted(p for p in Path(folder).iterdir() if p.is_file()),
        *sorted(Path(__file__).parent.glob("*.py")),
    ]:
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(repr(dataclasses.asdict(config)).encode())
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
    key = digest(folder, config)
    if key in _MEMO:
        return _MEMO[key]
    path = cache_dir() / "perception" / f"{key}.pickle"
    try:
        fitted = pickle.loads(path.read_bytes())
    except FileNotFoundError:
        fitted = None
    except Exception as exc:  # unreadable or not a pickle of ours: refit and replace it
        LOG.warning("refitting perception: the cached %s did not load (%s)", path, exc)
        fitted = None
    if not isinstance(fitted, Fitted):
        fitted = fit(refs, config, verifier)
        _store(path, fitted)
    _MEMO[key] = fitted
    return fitted


def _store(path: Path, fitted: Fitted) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, delete=False) as tmp:
            tmp.write(pickle.dumps(fitted))
        os.replace(tmp.name, path)  # whole or not at all: a parallel run reads one or the other
    except OSError as exc:
        LOG.warning("perception's fitted models were not cached in %s (%s)", path.parent, exc)
