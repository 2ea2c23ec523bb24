"""The detection verifier: the shipped one and its record, the training loop, loading errors, the rules swap."""

from __future__ import annotations

import dataclasses
import json
import shutil

import numpy as np
import pytest

from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception.detector import Detector
from oceanplan.perception.embedded import EmbeddedPerception
from oceanplan.perception.make_references import aim, target_point
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.perception.train_verifier import TrainConfig, main
from oceanplan.perception.verifier import CUES, META, WEIGHTS, Candidate, Verifier, features

FEATURES = features(load_references(REFERENCE_DIR).names)


def test_the_shipped_verifier_comes_with_the_config_and_figures_that_made_it():
    meta = json.loads((REFERENCE_DIR / META).read_text())
    assert meta["features"] == list(FEATURES)
    assert meta["config"] == dataclasses.asdict(TrainConfig())  # the defaults made it
    val = meta["validation"]
    assert val["threshold"] == meta["threshold"] and val["tp"] + val["fn"] > 100
    assert min(val["precision"], val["recall"]) >= 0.9
    assert meta["loss_curve"][-1]["loss"] < meta["loss_curve"][0]["loss"]


def test_the_embedded_backend_uses_the_learnt_check_unless_rules_are_configured(embedded):
    assert isinstance(embedded.detector.verifier, Verifier)
    assert EmbeddedPerception(VLMConfig(verifier="rules")).detector.verifier is None


def test_a_verifier_rejects_below_its_threshold_and_reports_its_probability():
    verifier = Verifier.load(REFERENCE_DIR)
    blob = Candidate("warship", 0.5, 40, (10, 50, 29, 53), (64, 64), np.array([1.0, 1.5, 0.1, 0.3, 0.05]))
    p = float(verifier.probabilities(blob.features(verifier.classes)[None])[0])
    assert 0.0 <= p <= 1.0
    assert verifier(blob) == (p if p >= verifier.threshold else None)


def test_a_missing_verifier_names_the_files_and_the_way_out(tmp_path):
    for name in ("coral_reef.png", "references.json"):
        shutil.copy(REFERENCE_DIR / name, tmp_path / name)
    with pytest.raises(InputError, match=r"verifier\.json and verifier\.pt.*vlm\.verifier = \"rules\""):
        Verifier.load(tmp_path)


def test_a_verifier_trained_on_other_features_is_refused(tmp_path):
    shutil.copy(REFERENCE_DIR / WEIGHTS, tmp_path / WEIGHTS)
    meta = json.loads((REFERENCE_DIR / META).read_text())
    (tmp_path / META).write_text(json.dumps({**meta, "features": meta["features"][:-1]}))
    with pytest.raises(InputError, match="train it again"):
        Verifier.load(tmp_path)


def test_training_smoke_run_writes_a_verifier_the_detector_loads(tmp_path, tiny, capsys):
    assert main(["--smoke", "--out", str(tmp_path)]) == 0
    assert "validation" in json.loads(capsys.readouterr().out)
    meta = json.loads((tmp_path / META).read_text())
    assert meta["config"]["frames"] == 12 and meta["frames"]["train"] > 0 and meta["frames"]["validation"] > 0
    trained = Verifier.load(tmp_path)
    detector = Detector(load_references(REFERENCE_DIR), VLMConfig(), trained)
    seen = []
    for name in ("reef", "glider", "warship"):
        aim(tiny, target_point(tiny, name), 8.0, 90.0)
        seen += detector.detect(tiny.camera(64, 64).rgb)
    assert all(trained.threshold <= d.confidence <= 1.0 for d in seen)  # accepted ones carry their probability


SHIPPED_META = json.loads((REFERENCE_DIR / META).read_text())


@pytest.mark.parametrize(
    ("meta", "weights", "fragment"),
    [
        (b"{", None, "verifier.json: not a readable verifier JSON"),
        (bytes(range(256)), None, "verifier.json: not a readable verifier JSON"),
        (b"[" * 100_000, None, "verifier.json: not a readable verifier JSON"),
        (b"[]", None, "verifier.json: expected a JSON object"),
        ({"hidden": 10**9}, None, "'hidden' must be an integer from 1 to 1024, got 1000000000"),
        ({"hidden": "32"}, None, "'hidden' must be an integer"),
        ({"mean": [0.0] * 3}, None, f"'mean' must be {len(FEATURES)} numbers"),
        ({"scale": [0.0] * len(FEATURES)}, None, "none 0"),
        ({"scale": [1e999] * len(FEATURES)}, None, "'scale' must be"),
        ({"threshold": "high"}, None, "'threshold' must be a number in [0, 1]"),
        ({"features": [f"c{k}" for k in range(300)] + list(CUES)}, None, "reads 1 to 256 class names then"),
        ({"hidden": 8}, None, "verifier.pt: not the weights of the network verifier.json describes"),
        (None, b"not a checkpoint", "verifier.pt: not the weights of the network verifier.json describes"),
    ],
    ids=[
        "cut json",
        "binary json",
        "deep json",
        "json list",
        "huge hidden",
        "string hidden",
        "short mean",
        "zero scale",
        "infinite scale",
        "string threshold",
        "too many classes",
        "other width",
        "corrupt weights",
    ],
)
def test_a_corrupt_verifier_is_an_input_error_naming_the_file(tmp_path, meta, weights, fragment):
    shutil.copy(REFERENCE_DIR / WEIGHTS, tmp_path / WEIGHTS)
    if weights is not None:
        (tmp_path / WEIGHTS).write_bytes(weights)
    if isinstance(meta, dict):
        meta = json.dumps({**SHIPPED_META, **meta}).encode()
    (tmp_path / META).write_bytes((REFERENCE_DIR / META).read_bytes() if meta is None else meta)
    with pytest.raises(InputError, match="train it again") as err:
        Verifier.load(tmp_path)
    assert fragment in str(err.value) and str(err.value).startswith("vlm.verifier: ")
