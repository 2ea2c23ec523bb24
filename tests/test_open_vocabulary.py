"""A fourth target class added as data only: a knowledge entry, reference images, a scenario object with its
shape. Grounding, perception and a tiny mission take it; nothing in oceanplan/ names the paper's classes."""

from __future__ import annotations

import ast
import dataclasses
import itertools
import json
import math
from pathlib import Path

import pytest

from oceanplan.config import Config, LLMConfig, MissionConfig, VLMConfig
from oceanplan.errors import InputError
from oceanplan.llm.grounding import make_grounder
from oceanplan.llm.knowledge import default_knowledge_path, load_knowledge
from oceanplan.mission.__main__ import run_mission
from oceanplan.perception import make_references
from oceanplan.perception.classes import object_classes
from oceanplan.perception.embedded import EmbeddedPerception
from oceanplan.perception.make_references import aim, target_point
from sim import OceanWorld

ROOT = Path(__file__).resolve().parents[1]
PAPER_CLASSES = {"warship", "glider", "coral_reef"}
ALLOWED = {("llm/prompts.py", "EXAMPLES")}
"""(module, top-level name) whose strings may name the paper's classes: the remote planner's few-shot
examples, made-up phases shown to the language model as a dialogue, which no code path keys on."""

ENTRY = """
  <target name="instrument_frame" label="instrument frame">
    <description>A lost frame of oceanographic instruments, a lime-green cage standing on the seabed</description>
    <synonym>lander</synonym>
    <synonym>instrument cage</synonym>
    <hint where="bright shallow plain">instrument frames are set down on flat sandy plains</hint>
    <perception references="frame_refs" close_m="4" view_range_m="3 22" aim_m="1"/>
  </target>
"""
LIME = "[0.55, 1.0, 0.1, 1]"
SCENARIO = f"""
name = "frame"
seed = 3

[world]
size_m = 200
tile_m = 32
tile_samples = 17
visibility_m = 25

[start]
x = 100
y = 100
depth_m = 9
heading_deg = 0

[[regions]]
kind = "plain"
x = 100
y = 100
radius_m = 400

[shapes.instrument_frame]
parts = [
  {{ geometry = "box", size = [1.0, 1.0, 0.12], at = [0, 0, 0.12], rgba = {LIME} }},
  {{ geometry = "box", size = [1.0, 1.0, 0.12], at = [0, 0, 2.0], rgba = {LIME} }},
  {{ geometry = "cylinder", size = [0.45, 1.8], at = [0, 0, 1.05], rgba = {LIME} }},
  {{ geometry = "box", size = [0.12, 0.12, 1.0], at = [0.9, 0.9, 1.05], rgba = {LIME} }},
  {{ geometry = "box", size = [0.12, 0.12, 1.0], at = [-0.9, -0.9, 1.05], rgba = {LIME} }},
]

[[objects]]
kind = "instrument_frame"
name = "frame"
x = 114
y = 100
"""


@pytest.fixture(scope="module")
def added(tmp_path_factory) -> Path:
    """A folder with the knowledge file (the shipped one plus the frame), the scenario, and the frame's references
    rendered from its shape by make_references: the knowledge file's path."""
    folder = tmp_path_factory.mktemp("vocabulary")
    shipped = default_knowledge_path().read_text()
    knowledge = folder / "knowledge.xml"
    knowledge.write_text(shipped.replace("\n  <landscape ", ENTRY + "\n  <landscape ", 1))
    (folder / "frame.toml").write_text(SCENARIO)
    (frame,) = (c for c in object_classes(str(knowledge)) if c.name == "instrument_frame")
    assert frame.references == folder / "frame_refs"
    args = ["--kind", "instrument_frame", "--knowledge", str(knowledge), "--scenario", str(folder / "frame.toml")]
    assert make_references.main([*args, "--out", str(frame.references)]) == 0
    record = json.loads((frame.references / "references.json").read_text())
    assert len(record["objects"]) >= 20 and {o["kind"] for o in record["objects"]} == {"instrument_frame"}
    return knowledge


def ground_command(command: str, config: LLMConfig):
    """The single-target grounding a mission does before it starts."""
    return make_grounder(config).ground(command)


def test_the_class_is_grounded_from_the_users_knowledge_file_only(added, tmp_path):
    config = LLMConfig(knowledge=str(added))
    assert ground_command("Find the lost instrument frame", config).target == "instrument_frame"
    with pytest.raises(InputError):
        ground_command("Find the lost instrument frame", LLMConfig())
    # the shipped file lists buoys among the things that are not targets; a file that makes one a target wins
    buoy = added.parent / "buoy.xml"
    entry = '<target name="mooring_buoy"><synonym>buoy</synonym></target>'
    buoy.write_text(default_knowledge_path().read_text().replace("<landscape ", entry + "\n  <landscape ", 1))
    assert "buoy" in load_knowledge().others and "buoy" not in load_knowledge(buoy).others
    assert ground_command("Find the mooring buoy", LLMConfig(knowledge=str(buoy))).target == "mooring_buoy"
    with pytest.raises(InputError):
        ground_command("Find the mooring buoy", LLMConfig())


def test_perception_labels_the_class_from_its_reference_images(added):
    perception = EmbeddedPerception(VLMConfig(), knowledge=str(added))
    assert perception.detector.labels == ("coral_reef", "glider", "instrument_frame", "warship", "none")
    world = OceanWorld(str(added.parent / "frame.toml"))
    try:
        classes = object_classes(str(added))
        for side in (150.0, 210.0):
            aim(world, target_point(world, "frame", classes), 7.0, side, 0.0, 0.0, 1.0)
            assert "instrument_frame" in {o.label for o in perception.detect(world.camera(64, 64).rgb)}
        world.set_pose(100.0, 100.0, -9.0, math.pi, 0.0)  # facing away: bare seabed and water
        assert "instrument_frame" not in {o.label for o in perception.detect(world.camera(64, 64).rgb)}
    finally:
        world.close()


def test_a_tiny_mission_finds_and_reports_the_class(added, tmp_path):
    config = dataclasses.replace(
        Config(), llm=LLMConfig(knowledge=str(added)), mission=MissionConfig(max_phases=4, video_frames=0)
    )
    report = run_mission(
        "Find the lost instrument frame", str(added.parent / "frame.toml"), out=tmp_path, config=config
    )
    assert report["success"], report["end_detail"]
    assert report["phases"][-1]["plan"][-1] == "report(instrument_frame)"
    assert (tmp_path / "report_instrument_frame.json").is_file()


def _code_strings(tree: ast.Module, module: str) -> list[ast.Constant]:
    """String constants that are not docstrings, nor within an ALLOWED top-level assignment of `module`."""
    allowed = {
        id(n)
        for top in tree.body
        if isinstance(top, ast.Assign)
        and any(isinstance(t, ast.Name) and (module, t.id) in ALLOWED for t in top.targets)
        for n in ast.walk(top)
    }
    docstrings = {
        id(node.body[0].value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
        and node.body
        and isinstance(node.body[0], ast.Expr)
        and isinstance(node.body[0].value, ast.Constant)
    }
    bodies = [node.body for node in ast.walk(tree) if isinstance(getattr(node, "body", None), list)]
    docstrings |= {  # attribute docstrings: a bare string after an assignment
        id(b.value)
        for body in bodies
        for a, b in itertools.pairwise(body)
        if isinstance(a, ast.Assign | ast.AnnAssign) and isinstance(b, ast.Expr) and isinstance(b.value, ast.Constant)
    }
    return [
        n
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docstrings | allowed
    ]


def test_nothing_in_oceanplan_is_keyed_to_the_paper_classes():
    """Per-class facts live in the knowledge file; code names no class (ALLOWED says which module may, and why)."""
    keyed = [
        f"{path.relative_to(ROOT)}:{node.lineno}: {node.value!r}"
        for path in sorted((ROOT / "oceanplan").rglob("*.py"))
        for node in _code_strings(ast.parse(path.read_text()), path.relative_to(ROOT / "oceanplan").as_posix())
        if node.value.strip() in PAPER_CLASSES or node.value.strip().replace(" ", "_") in PAPER_CLASSES
    ]
    assert not keyed, "\n".join(keyed)
