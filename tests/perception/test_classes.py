"""The object classes perception reads from the knowledge file: the shipped three, defaults, bad values."""

from __future__ import annotations

import pytest

from oceanplan.errors import InputError
from oceanplan.llm.knowledge import parse_knowledge
from oceanplan.perception import make_references
from oceanplan.perception.classes import ObjectClass, object_class, object_classes


def _target(perception: str):
    text = f'<marine_knowledge><target name="frame">{perception}</target></marine_knowledge>'
    return parse_knowledge(text, "/data/k.xml").targets[0]


def test_the_shipped_classes_come_in_name_order_with_their_facts():
    classes = object_classes()
    assert [c.name for c in classes] == sorted(c.name for c in classes) and len(classes) == 3
    assert all(c.references is None and 0 < c.prior < 1 and c.close_m > 0 for c in classes)


def test_a_target_without_perception_gets_the_documented_defaults():
    assert object_class(_target(""), "/data/k.xml") == ObjectClass("frame")


def test_attributes_are_read_and_references_are_relative_to_the_file():
    spec = object_class(
        _target('<perception close_m="3" smooth_px="2" part_of="reef:0.5" references="refs" view_range_m="1 9"/>'),
        "/data/k.xml",
    )
    assert (spec.close_m, spec.smooth_px, spec.part_of) == (3.0, 3, (("reef", 0.5),))  # a smoothing box is odd
    assert str(spec.references) == "/data/refs" and spec.view_range_m == (1.0, 9.0)


@pytest.mark.parametrize(
    ("perception", "fragment"),
    [
        ('<perception close_m="near"/>', "close_m='near': expected a number from 0.5 to 1000"),
        ('<perception prior="0.9"/>', "prior='0.9': expected a number from 1e-06 to 0.5"),
        ('<perception view_range_m="9 1"/>', "expected two ranges, nearest first"),
        ('<perception part_of="reef"/>', "expected CLASS:SHARE pairs"),
        ('<perception colour="green"/>', "unknown attribute 'colour'; expected one of: aim_m, close_m"),
    ],
)
def test_a_bad_value_names_the_file_target_and_attribute(perception, fragment):
    with pytest.raises(InputError) as err:
        object_class(_target(perception), "/data/k.xml")
    assert str(err.value).startswith("/data/k.xml: <target name='frame'> <perception>") and fragment in str(err.value)


def test_a_part_of_naming_no_target_is_refused(tmp_path):
    path = tmp_path / "k.xml"
    path.write_text('<marine_knowledge><target name="frame"><perception part_of="reef:0"/></target></marine_knowledge>')
    with pytest.raises(InputError, match="'reef' is not a target"):
        object_classes(str(path))


def test_make_references_renders_an_added_class_only_from_its_shape(tmp_path, capsys):
    assert make_references.main(["--kind", "frame", "--out", str(tmp_path)]) == 2
    assert "no <target name='frame'> in the knowledge file" in capsys.readouterr().err
    assert make_references.main(["--kind", "glider", "--out", str(tmp_path)]) == 2
    assert "--kind needs --scenario" in capsys.readouterr().err
    assert make_references.main(["--kind", "glider", "--scenario", "tiny", "--out", str(tmp_path)]) == 2
    assert "no object of kind 'glider' with a [shapes.glider] table" in capsys.readouterr().err
