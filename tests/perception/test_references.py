"""The shipped reference images: what make_references writes, and what the detector learns from them."""

from __future__ import annotations

import json
import shutil
from collections import Counter

import numpy as np
import pytest

from oceanplan.config import MotionConfig, VLMConfig, load_config
from oceanplan.errors import InputError
from oceanplan.llm.knowledge import default_knowledge_path
from oceanplan.perception import make_references
from oceanplan.perception.classes import close_m, object_classes
from oceanplan.perception.embedded import EmbeddedPerception
from oceanplan.perception.landscape import SEABED_EDGE
from oceanplan.perception.references import REFERENCE_DIR, load_references

CLASSES = object_classes()


def test_make_references_reproduces_the_shipped_glider_sheet(tmp_path):
    glider = tuple(c for c in CLASSES if c.name == "glider")
    record = make_references.write_references(tmp_path, classes=glider)
    made = load_references(tmp_path, glider)
    shipped = load_references()
    assert [v.distance_m for v in made.of("glider")] == [v.distance_m for v in shipped.of("glider")]
    for a, b in zip(made.of("glider"), shipped.of("glider")):
        assert np.array_equal(a.mask, b.mask)
        assert np.abs(a.rgb.astype(int) - b.rgb.astype(int)).mean() < 1.0
    for (kind_a, a), (kind_b, b) in zip(made.landscapes + made.seabed, shipped.landscapes + shipped.seabed):
        assert kind_a == kind_b and np.abs(a.astype(int) - b.astype(int)).mean() < 1.0
    shipped_record = json.loads((REFERENCE_DIR / "references.json").read_text())
    assert record["objects"] == [o for o in shipped_record["objects"] if o["kind"] == "glider"]


def test_shipped_references_are_small_and_complete():
    refs = load_references()
    # about 0.86 MB of object and level landscape sheets, 0.5 MB of seabed views at 32 px
    assert sum(f.stat().st_size for f in REFERENCE_DIR.iterdir()) < 1_450_000
    for kind in refs.names:
        views, near = refs.of(kind), close_m(CLASSES, kind)
        assert len(views) >= 20 and all(v.mask.any() for v in views)
        assert any(v.distance_m <= near for v in views) and any(v.distance_m > near for v in views)
    assert {kind for kind, _ in refs.landscapes} == {"plain", "hill", "canyon"}
    assert Counter(kind for kind, _ in refs.seabed) == {
        kind: make_references.SEABED_VIEWS + make_references.PROCEDURAL_SEABED_VIEWS
        for kind in ("plain", "hill", "canyon")
    }
    assert all(img.shape == (SEABED_EDGE, SEABED_EDGE, 3) for _, img in refs.seabed)
    assert (
        json.loads((REFERENCE_DIR / "references.json").read_text())["seabed_pitch_deg"]
        == MotionConfig().seabed_pitch_deg
    )


def test_the_close_model_is_fitted_on_the_reference_views(embedded):
    refs = load_references()
    model = embedded.detector.close_model
    for kind in refs.names:  # it separates the reference views it was fitted on, nearly always
        right = total = 0
        for view in refs.of(kind):
            for d, cues in embedded.detector._found(view.rgb):
                if d.label == kind:
                    right += model.close(kind, cues) == (view.distance_m <= close_m(CLASSES, kind))
                    total += 1
        assert total >= 0.8 * len(refs.of(kind)) and right >= 0.9 * total, (kind, right, total)


def test_a_references_folder_without_the_images_is_a_clear_error(tmp_path):
    shutil.copy(REFERENCE_DIR / "references.json", tmp_path / "references.json")
    with pytest.raises(InputError, match="make_references"):
        EmbeddedPerception(VLMConfig(references=str(tmp_path)))


def test_vlm_config_section(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[vlm]\nbackend = "oracle"\nmin_confidence = 0.7\n')
    assert load_config(path).vlm == VLMConfig(backend="oracle", min_confidence=0.7)
    path.write_text('[vlm]\nverifier = "sonar"\n')
    with pytest.raises(InputError, match="verifier = 'sonar' is not one of: rules, learnt"):
        load_config(path)


@pytest.mark.parametrize(
    ("change", "fragment"),
    [
        (lambda r: b"{", "no valid references.json"),
        (lambda r: bytes(range(256)), "no valid references.json"),
        (lambda r: {**r, "frame": "64x64"}, "references.json does not describe its images (ValueError"),
        (lambda r: {**r, "frame": [0, 64]}, "frame 0x64 is not 8 to 1024 pixels a side"),
        (lambda r: {k: v for k, v in r.items() if k != "objects"}, "(KeyError: 'objects')"),
        (lambda r: {**r, "objects": [{**r["objects"][0], "row": 10**6}]}, "lies outside"),
        (lambda r: {**r, "objects": [{**r["objects"][0], "row": -1}]}, "lies outside"),
        (lambda r: {**r, "objects": [7]}, "(TypeError"),
        (lambda r: {**r, "landscapes": []}, "expected a list of landscape names"),
        (lambda r: {**r, "landscapes": ["plain"] * 10**4}, "cannot hold 10000 landscapes"),
    ],
    ids=["cut", "binary", "frame text", "frame 0", "no objects", "row far", "row -1", "view 7", "none", "too many"],
)
def test_a_corrupt_references_json_is_an_input_error_naming_the_folder(tmp_path, change, fragment):
    for file in REFERENCE_DIR.iterdir():
        shutil.copy(file, tmp_path / file.name)
    changed = change(json.loads((REFERENCE_DIR / "references.json").read_text()))
    (tmp_path / "references.json").write_bytes(changed if isinstance(changed, bytes) else json.dumps(changed).encode())
    with pytest.raises(InputError) as err:
        load_references(tmp_path)
    assert str(err.value).startswith(f"{tmp_path}: ") and fragment in str(err.value)


def test_a_class_without_reference_views_says_how_to_give_them(tmp_path):
    path = tmp_path / "knowledge.xml"
    path.write_text(
        default_knowledge_path().read_text().replace("<landscape ", '<target name="frame"/>\n<landscape ', 1)
    )
    with pytest.raises(InputError, match=r"no reference views of 'frame'; give its knowledge entry <perception refer"):
        load_references(REFERENCE_DIR, object_classes(str(path)))
    (tmp_path / "refs").mkdir()
    (tmp_path / "refs" / "references.json").write_text(json.dumps({"frame": [32, 32], "objects": []}))
    own = tmp_path / "own.xml"  # another file: the classes of a path are read once
    own.write_text(
        path.read_text().replace(
            '<target name="frame"/>', '<target name="frame"><perception references="refs"/></target>'
        )
    )
    with pytest.raises(InputError, match=r"frame \[32, 32\] differs from the references folder's \[64, 64\]"):
        load_references(REFERENCE_DIR, object_classes(str(own)))
