"""The fitted-model cache: a hit is the fit, anything the fit reads changes the key, a bad cache costs a refit."""

from __future__ import annotations

import dataclasses
import logging
import pickle
import shutil

import pytest

from oceanplan.config import VLMConfig
from oceanplan.perception import fitted
from oceanplan.perception.embedded import EmbeddedPerception
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.perception.verifier import Verifier

CONFIG = VLMConfig()


@pytest.fixture(scope="module")
def fresh():
    """The models fitted now, without any cache."""
    return fitted.fit(load_references(REFERENCE_DIR), CONFIG, Verifier.load(REFERENCE_DIR))


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("OCEANPLAN_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(fitted, "_MEMO", {})  # as a new process starts
    return tmp_path / "cache" / "perception"


def load() -> fitted.Fitted:
    return fitted.load_or_fit(REFERENCE_DIR, load_references(REFERENCE_DIR), CONFIG, Verifier.load(REFERENCE_DIR))


def test_a_cache_hit_is_the_fit_and_sees_the_same(cache, fresh, monkeypatch, embedded):
    load()
    (path,) = cache.iterdir()
    assert path.name == f"{fitted.digest(REFERENCE_DIR, CONFIG)}.pickle"
    monkeypatch.setattr(fitted, "_MEMO", {})
    monkeypatch.setattr(fitted, "fit", lambda *a: pytest.fail("refitted although cached"))
    hit = load()
    assert pickle.dumps(hit) == pickle.dumps(fresh)
    from_cache = EmbeddedPerception(CONFIG)
    for view in load_references(REFERENCE_DIR).views[::7]:
        assert from_cache.describe(view.rgb, 0.0, view.rgb) == embedded.describe(view.rgb, 0.0, view.rgb)


def test_everything_the_fit_reads_is_in_the_key(tmp_path):
    folder = tmp_path / "refs"
    shutil.copytree(REFERENCE_DIR, folder)
    key = fitted.digest(folder, CONFIG)
    assert fitted.digest(folder, CONFIG) == key
    assert fitted.digest(folder, dataclasses.replace(CONFIG, min_area=0.002)) != key
    weights = folder / "verifier.pt"
    weights.write_bytes(weights.read_bytes() + b"\0")
    assert fitted.digest(folder, CONFIG) != key


def test_a_cache_file_that_does_not_load_is_refitted_and_replaced(cache, fresh, caplog):
    cache.mkdir(parents=True)
    path = cache / f"{fitted.digest(REFERENCE_DIR, CONFIG)}.pickle"
    path.write_bytes(b"not a pickle")
    with caplog.at_level(logging.WARNING, logger="oceanplan.perception"):
        assert pickle.dumps(load()) == pickle.dumps(fresh)
    assert "did not load" in caplog.text
    assert pickle.dumps(pickle.loads(path.read_bytes())) == pickle.dumps(fresh)


def test_a_cache_folder_that_cannot_be_written_only_costs_the_refit(tmp_path, monkeypatch, fresh, caplog):
    (tmp_path / "file").write_text("")
    monkeypatch.setenv("OCEANPLAN_CACHE", str(tmp_path / "file" / "cache"))
    monkeypatch.setattr(fitted, "_MEMO", {})
    with caplog.at_level(logging.WARNING, logger="oceanplan.perception"):
        assert pickle.dumps(load()) == pickle.dumps(fresh)
    assert "were not cached" in caplog.text
