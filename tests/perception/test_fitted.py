"""The fitted-model cache: a hit is the fit, anything the fit reads changes the key, a bad cache costs a refit,
and nothing in a cache file is run."""

from __future__ import annotations

import dataclasses
import io
import json
import logging
import pickle
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
import torch

from oceanplan.config import VLMConfig
from oceanplan.errors import InputError
from oceanplan.perception import fitted
from oceanplan.perception.embedded import EmbeddedPerception
from oceanplan.perception.references import REFERENCE_DIR, load_references
from oceanplan.perception.verifier import META, WEIGHTS, Verifier

CONFIG = VLMConfig()
REFS = load_references(REFERENCE_DIR)
KEY = fitted.digest(REFERENCE_DIR, CONFIG, REFS)


@pytest.fixture(scope="module")
def fresh():
    """The models fitted now, without any cache."""
    return fitted.fit(load_references(REFERENCE_DIR), CONFIG, Verifier.load(REFERENCE_DIR))


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("OCEANPLAN_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(fitted, "_MEMO", {})  # as a new process starts
    return tmp_path / "cache" / "perception"


@pytest.fixture
def fits(monkeypatch, fresh):
    """Counts the fits; each gives `fresh` without the two seconds."""
    calls: list[int] = []
    monkeypatch.setattr(fitted, "fit", lambda *a: calls.append(1) or fresh)
    return calls


class Payload:
    """Unpickling this touches `marker`: what a planted cache file could run instead."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (Path.touch, (self.marker,))


@pytest.fixture
def marker(tmp_path):
    """A file that appears only if a Payload is unpickled (checked once here)."""
    marker = tmp_path / "payload-ran"
    pickle.loads(pickle.dumps(Payload(marker)))
    assert marker.exists()
    marker.unlink()
    return marker


def load() -> fitted.Fitted:
    return fitted.load_or_fit(REFERENCE_DIR, load_references(REFERENCE_DIR), CONFIG, Verifier.load(REFERENCE_DIR))


def same(a, b) -> bool:
    """Field by field, arrays by dtype, shape, strides and bytes: the same numbers, however they were stored."""
    if dataclasses.is_dataclass(a):
        fields = dataclasses.fields(a)
        return type(a) is type(b) and all(same(getattr(a, f.name), getattr(b, f.name)) for f in fields)
    if isinstance(a, np.ndarray):
        return (
            type(b) is np.ndarray
            and (a.dtype, a.shape, a.strides) == (b.dtype, b.shape, b.strides)
            and a.tobytes() == b.tobytes()
        )
    if isinstance(a, dict):
        return type(b) is dict and list(a) == list(b) and all(same(a[k], b[k]) for k in a)
    if isinstance(a, tuple):
        return type(b) is tuple and len(a) == len(b) and all(map(same, a, b))
    return type(a) is type(b) and a == b


def write_npz(path: Path, arrays: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("wb") as file:
        np.savez(file, **arrays)  # pickles allowed: some of these plant them


def test_a_cache_hit_is_the_fit_and_sees_the_same(cache, fresh, monkeypatch, embedded):
    load()
    (path,) = cache.iterdir()
    assert path.name == f"{KEY}.npz"
    monkeypatch.setattr(fitted, "_MEMO", {})
    monkeypatch.setattr(fitted, "fit", lambda *a: pytest.fail("refitted although cached"))
    hit = load()
    assert same(hit, fresh)
    assert hit.colour.basis is hit.landscape.basis is hit.seabed.basis  # as the fit shares it
    from_cache = EmbeddedPerception(CONFIG)
    for view in load_references(REFERENCE_DIR).views[::7]:
        assert from_cache.describe(view.rgb, 0.0, view.rgb) == embedded.describe(view.rgb, 0.0, view.rgb)


def test_the_stored_data_reloads_to_identical_arrays(cache, fresh):
    stored = fitted.encode(fresh, KEY)
    path = cache / f"{KEY}.npz"
    fitted._store(path, stored)
    with zipfile.ZipFile(path) as archive:
        assert sorted(archive.namelist()) == sorted(f"{name}.npy" for name in stored)
    with np.load(path, allow_pickle=False) as data:
        assert sorted(data.files) == sorted(stored)
        assert all(same(data[name], np.asarray(array)) for name, array in stored.items())
    assert same(fitted._read(path, KEY, load_references(REFERENCE_DIR)), fresh)


def test_everything_the_fit_reads_is_in_the_key(tmp_path):
    folder = tmp_path / "refs"
    shutil.copytree(REFERENCE_DIR, folder)
    key = fitted.digest(folder, CONFIG, REFS)
    assert fitted.digest(folder, CONFIG, REFS) == key
    assert fitted.digest(folder, dataclasses.replace(CONFIG, min_area=0.002), REFS) != key
    weights = folder / "verifier.pt"
    weights.write_bytes(weights.read_bytes() + b"\0")
    assert fitted.digest(folder, CONFIG, REFS) != key


def planted(where: str, marker: Path, fresh) -> dict | bytes:
    payload = np.array([Payload(marker)], dtype=object)
    if where == "the whole file":
        return pickle.dumps(Payload(marker))
    if where == "the header":
        return {**fitted.encode(fresh, KEY), "header": payload}
    return {**fitted.encode(fresh, KEY), "colour_tables": payload}  # with a header that lists it


@pytest.mark.parametrize("where", ["the whole file", "the header", "an array"])
def test_a_pickle_planted_in_the_cache_is_not_run_but_refitted(where, cache, fresh, fits, marker, caplog):
    path = cache / f"{KEY}.npz"
    content = planted(where, marker, fresh)
    if isinstance(content, bytes):
        cache.mkdir(parents=True)
        path.write_bytes(content)
        (cache / f"{KEY}.pickle").write_bytes(content)  # where the cache used to be: never read
    else:
        write_npz(path, content)
    with caplog.at_level(logging.WARNING, logger="oceanplan.perception"):
        assert same(load(), fresh)
    assert not marker.exists()
    assert fits == [1] and "did not load" in caplog.text and "pickle" in caplog.text
    assert same(fitted._read(path, KEY, load_references(REFERENCE_DIR)), fresh)  # replaced by data


def _header(fresh) -> dict:
    raw = fitted.encode(fresh, KEY)["header"]
    return {k: v for k, v in json.loads(raw.tobytes()).items() if k != "sha256"}


def _arrays(fresh) -> dict:
    return {k: v for k, v in fitted.encode(fresh, KEY).items() if k != "header"}


def _resealed(fresh, header=None, **arrays) -> dict:
    """A cache file's arrays with a correct sha256 over whatever else is wrong in them."""
    return fitted.seal({**_header(fresh), **(header or {})}, {**_arrays(fresh), **arrays})


def _valid_bytes(fresh) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **fitted.encode(fresh, KEY))
    return buffer.getvalue()


def _flipped(data: bytes, at: int = 5000) -> bytes:
    """`data` with one bit of the byte at `at` (in the colour tables) flipped."""
    return data[:at] + bytes([data[at] ^ 1]) + data[at + 1 :]


def _npy() -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, np.zeros(3))
    return buffer.getvalue()


BAD = {
    "empty": lambda fresh: b"",
    "not an archive": lambda fresh: b"not a pickle",
    "truncated": lambda fresh: _valid_bytes(fresh)[:-4000],
    "a bit flipped": lambda fresh: _flipped(_valid_bytes(fresh)),
    "one .npy array": lambda fresh: _npy(),
    "an array missing": lambda fresh: {k: v for k, v in fitted.encode(fresh, KEY).items() if k != "seabed_scale"},
    "an array too many": lambda fresh: {**fitted.encode(fresh, KEY), "extra": np.zeros(1)},
    "no header": lambda fresh: _arrays(fresh),
    "a header that is not JSON": lambda fresh: {**_arrays(fresh), "header": np.frombuffer(b"{", np.uint8)},
    "a header field missing": lambda fresh: fitted.seal(
        {k: v for k, v in _header(fresh).items() if k != "digest"}, _arrays(fresh)
    ),
    "another format": lambda fresh: _resealed(fresh, {"format": fitted.FORMAT + 1}),
    "another digest": lambda fresh: _resealed(fresh, {"digest": "0" * 64}),
    "other kinds": lambda fresh: _resealed(fresh, {"landscape_kinds": ["plain", "hill", "canyon"]}),
    "a wrong dtype": lambda fresh: _resealed(fresh, colour_tables=fresh.colour.tables.astype(np.float64)),
    "the other byte order": lambda fresh: _resealed(fresh, basis_water=fresh.colour.basis.water.astype(">f4")),
    "a wrong shape": lambda fresh: _resealed(fresh, colour_tables=fresh.colour.tables[:, :, :-1]),
    "shapes that disagree": lambda fresh: _resealed(fresh, seabed_mean=fresh.seabed.mean[:-1]),
    "a value changed": lambda fresh: {
        **fitted.encode(fresh, KEY),
        "seabed_weights": fresh.seabed.weights + np.eye(*fresh.seabed.weights.shape),
    },
}


@pytest.mark.parametrize("bad", BAD)
def test_a_cache_file_that_fails_to_load_or_its_checks_is_refitted_and_replaced(bad, cache, fresh, fits, caplog):
    path = cache / f"{KEY}.npz"
    content = BAD[bad](fresh)
    if isinstance(content, bytes):
        cache.mkdir(parents=True)
        path.write_bytes(content)
    else:
        write_npz(path, content)
    with caplog.at_level(logging.WARNING, logger="oceanplan.perception"):
        assert same(load(), fresh)
    assert fits == [1] and "did not load" in caplog.text
    assert same(fitted._read(path, KEY, load_references(REFERENCE_DIR)), fresh)  # replaced


def test_a_cache_folder_that_cannot_be_written_only_costs_the_refit(tmp_path, monkeypatch, fresh, caplog):
    (tmp_path / "file").write_text("")
    monkeypatch.setenv("OCEANPLAN_CACHE", str(tmp_path / "file" / "cache"))
    monkeypatch.setattr(fitted, "_MEMO", {})
    with caplog.at_level(logging.WARNING, logger="oceanplan.perception"):
        assert same(load(), fresh)
    assert "were not cached" in caplog.text


def test_the_verifier_weights_are_read_as_data_only(tmp_path, marker):
    folder = tmp_path / "refs"
    folder.mkdir()
    shutil.copy(REFERENCE_DIR / META, folder / META)
    torch.save(Payload(marker), folder / WEIGHTS)
    with pytest.raises(InputError, match=r"not the weights of the network.*Weights only load failed"):
        Verifier.load(folder)
    assert not marker.exists()
