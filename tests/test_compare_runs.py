"""benchmarks/compare_runs.py tells identical runs from different ones, wall-clock fields aside."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

_spec = importlib.util.spec_from_file_location(
    "compare_runs", Path(__file__).parents[1] / "benchmarks" / "compare_runs.py"
)
compare_runs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare_runs)


def _run(folder: Path, wall: float, sim: float, **extra) -> None:
    folder.mkdir(parents=True)
    (folder / "report.json").write_text(json.dumps({"wall_time_s": wall, "sim_time_s": sim, **extra}))
    (folder / "events.jsonl").write_text(json.dumps({"seq": 0, "kind": "end", "sim_time_s": sim, **extra}) + "\n")


def test_wall_times_differ_freely_the_rest_must_not(tmp_path: Path, capsys):
    _run(tmp_path / "ref" / "tiny", 6.5, 164.0)
    _run(tmp_path / "new" / "tiny", 9.1, 164.0, contacts=0)
    assert compare_runs.main([str(tmp_path / "ref"), str(tmp_path / "new")]) == 1  # a field only in new
    assert compare_runs.main([str(tmp_path / "ref"), str(tmp_path / "new"), "--ignore", "contacts"]) == 0
    _run(tmp_path / "other" / "tiny", 6.5, 170.0)
    assert compare_runs.main([str(tmp_path / "ref"), str(tmp_path / "other")]) == 1
    assert "report.sim_time_s: '164.0' != '170.0'" in capsys.readouterr().out
