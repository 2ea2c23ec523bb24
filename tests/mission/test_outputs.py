"""report.json is strict JSON, and a picture that cannot be written costs that picture, never the report."""

from __future__ import annotations

import json
import logging
import math
from pathlib import Path
from types import SimpleNamespace

from oceanplan.mission import report as report_module
from oceanplan.mission.outputs import strict, write_report


def _strict_load(text: str):
    def refuse(name: str):
        raise ValueError(f"{name} is not JSON")

    return json.loads(text, parse_constant=refuse)


def test_non_finite_numbers_are_written_as_null_with_a_warning(tmp_path, caplog):
    report = {"budget_s": math.nan, "search": {"oracle_s": math.inf, "belief": [1.5, -math.inf]}, "ok": 2.0}
    with caplog.at_level(logging.WARNING, "oceanplan.mission"):
        written = write_report(tmp_path / "report.json", report)
    loaded = _strict_load((tmp_path / "report.json").read_text())
    assert loaded == written == {"budget_s": None, "search": {"oracle_s": None, "belief": [1.5, None]}, "ok": 2.0}
    assert "budget_s, search.oracle_s, search.belief[1] not a finite number" in caplog.text
    assert math.isnan(report["budget_s"])  # the caller's report is left as it was
    caplog.clear()
    assert strict({"a": 1.0}) == {"a": 1.0} and not caplog.text


def _drawn(text: str):
    return lambda path: Path(path).write_text(text)


def _disk_full(path: Path) -> None:
    Path(path).write_text("half a gif")
    raise OSError(28, "No space left on device")


def test_a_failed_picture_is_a_warning_listed_in_the_report(tmp_path, monkeypatch, caplog):
    (tmp_path / "photos").mkdir()
    mission = SimpleNamespace(
        out_dir=tmp_path, context=SimpleNamespace(unwritten=[tmp_path / "photos" / "glider_1.png"])
    )
    media = {"map.png": _drawn("map"), "camera.gif": _disk_full}
    monkeypatch.setattr(report_module, "_media", lambda m: media)
    with caplog.at_level(logging.WARNING, "oceanplan.mission"):
        written = report_module.write_media(mission, {"success": True, "budget_s": math.nan})
    assert written["missing_media"] == ["photos/glider_1.png", "camera.gif"] and written["success"]
    assert "camera.gif not written" in caplog.text and "No space left on device" in caplog.text
    assert _strict_load((tmp_path / "report.json").read_text()) == written
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.png", "photos", "report.json"]  # no partial gif
