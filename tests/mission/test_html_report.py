"""report.html: a mission on one self-contained page, checked as written and as a person sees it in headless
Chromium (Debian's package, driven by Playwright). The run is a small one made here: an events log written
through the mission's own EventLog, pictures, photos and a video through the mission's own writers."""

from __future__ import annotations

import contextlib
import html
import json
import re
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from oceanplan.mission import html_report
from oceanplan.mission.__main__ import open_page
from oceanplan.mission.events import EventLog, read_events
from oceanplan.mission.html_report import write_page
from sim.pictures import save_png, save_video

COMMAND = 'Search the <script>alert("pwned")</script> warship & its "friends"'
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
PHASES = (
    (0.5, 1, "Search an unexplored bright plain <about 40 m north>", "navigate(ecomapper, region_1_1)"),
    (20.0, 2, "Directly survey the warship", "approach(warship)"),
)


def _report() -> dict:
    return {
        "command": COMMAND,
        "scenario": "tiny",
        "seed": 3,
        "success": True,
        "reported": True,
        "verified": True,
        "end": "mission_done",
        "end_detail": "(reported warship) holds",
        "target": "warship",
        "sim_time_s": 41.5,
        "budget_s": 7200.0,
        "wall_time_s": 9.87,
        "distance_m": 61.25,
        "energy_wh": 0.217,
        "collisions": 0,
        "replans": {"0": 1, "1": 1, "2": 0, "3": 1},
        "phases": [{"phase": n, "heuristic": h, "plan": [step]} for _, n, h, step in PHASES],
        "targets": {"warship": {"estimate": [40.5, 12.25, -14.0], "error_m": 1.73, "nearest_object": "warship"}},
        "gps_fixes": [{"time_s": 30.0, "drift_m": 0.41}],
        "search": {"strategy": "belief", "recovered_fraction": 0.0123, "oracle_s": None, "belief": {"looks": 17}},
        "remote": {},
        "missing_media": [],
        "versions": {"oceanplan": "0.1.0"},
    }


def _run(folder: Path, video: str = "camera.mp4") -> dict:
    """A two-phase run's folder (flags 3, 1 and 0, an end) and its report."""
    with EventLog(folder / "events.jsonl") as log:
        log.write("mission", 0.0, command=COMMAND, scenario="tiny", seed=3, config_hash="abc123")
        log.write("action", 0.0, action="sense(ecomapper)")
        log.write("action_end", 0.5, action="sense(ecomapper)", status="success")
        for (t, n, heuristic, step), flag in zip(PHASES, ("1", "0"), strict=True):
            log.write(
                "phase",
                t,
                phase=n,
                heuristic=heuristic,
                target="warship",
                s_init=f"(not (detected warship)) (explored region_{n}_0)",
                s_goal=f"(explored region_{n}_1) (detected warship)",
                explanation="frontier place region_1_1 holds probability 0.002",
                scene=["a bright plain in front"],
                places=["an unexplored bright plain about 40 m north"],
                chosen="region_1_1",
                belief={"covered_ha": 0.1},
                semantic_map="",
            )
            log.write("plan", t, plan=[step, "sense(ecomapper, warship)"], planner="pyperplan", methods=[])
            log.write("action", t, action=step)
            if n == 1:
                log.write(
                    "flag", t + 5, flag="3", cause="obstacle", detail="laser 4.0 m", direction="up", handled_by="x"
                )
            log.write("action_end", t + 10, action=step, status="success" if n == 2 else "failure")
            cause = "effect_missing" if flag == "1" else "mission_done"
            log.write("flag", t + 19, flag=flag, cause=cause, detail=f"detail of flag {flag}", handled_by="llm planner")
        log.write("end", 41.5, success=True, cause="mission_done", detail="(reported warship) holds")
    picture = np.zeros((120, 160, 3), np.uint8)
    picture[:, :, 2] = np.linspace(0, 255, 160, dtype=np.uint8)
    for name in ("trajectory.png", "map.png", *(f"photos/warship_{k}.png" for k in range(3))):
        save_png(folder / name, picture)
    frames = [np.full((48, 48, 3), 10 * k, np.uint8) for k in range(16)]
    save_video(folder / video, frames, fps=8.0, scale=2)
    return _report()


def _leaves(value, key: str = ""):
    """(dotted key, JSON text) of every value in report.json but the phases: what the page must show."""
    if isinstance(value, dict) and value:
        for k, v in value.items():
            if k != "phases" or key:
                yield from _leaves(v, f"{key}.{k}" if key else k)
    elif isinstance(value, list) and any(isinstance(v, dict) for v in value):
        for i, v in enumerate(value):
            yield from _leaves(v, f"{key}[{i}]")
    else:
        yield key, value if isinstance(value, str) else json.dumps(value)


def test_the_page_is_one_file_with_every_text_escaped(tmp_path):
    page = write_page(tmp_path, _run(tmp_path)).read_text(encoding="utf-8")
    assert "<script" not in page and html.unescape(re.findall("<h1>(.*)</h1>", page)[0]) == COMMAND
    sources = re.findall(r'(?:src|href)="([^"]*)"', page)
    assert sources and all(s.startswith(("data:", "#phase-")) for s in sources)  # nothing to fetch, nothing beside it
    assert "data:video/mp4;base64," in page and page.count("data:image/jpeg;base64,") == 3
    for _, n, heuristic, _ in PHASES:
        assert f'id="phase-{n}"' in page and html.escape(heuristic) in page


def test_a_large_video_is_linked_and_a_missing_picture_said(tmp_path, monkeypatch):
    report = _run(tmp_path, video="camera.gif")
    (tmp_path / "trajectory.png").unlink()
    monkeypatch.setattr(html_report, "EMBED_MAX", 100)
    page = write_page(tmp_path, report).read_text(encoding="utf-8")
    assert '<img class="camera" id="camera" src="camera.gif"' in page and "too large to embed" in page
    assert "trajectory.png was not written" in page


def test_open_says_in_one_line_when_it_cannot(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr("webbrowser.open", lambda url: False)
    open_page(tmp_path / "report.html")
    (tmp_path / "report.html").write_text("<html></html>")
    open_page(tmp_path / "report.html")
    assert capsys.readouterr().err.splitlines() == [
        f"{tmp_path / 'report.html'} was not written: nothing to open",
        f"no web browser found to open {tmp_path / 'report.html'}",
    ]


@contextlib.contextmanager
def _seen(browser, path: Path) -> Iterator[tuple[Any, list[str], list[str]]]:
    """`path` loaded in a new tab, with what went wrong there (console errors and warnings, script errors,
    dialogs) and every URL it requested."""
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    problems: list[str] = []
    requests: list[str] = []
    page.on("console", lambda m: problems.append(m.text) if m.type in ("error", "warning") else None)
    page.on("pageerror", lambda e: problems.append(str(e)))
    page.on("dialog", lambda d: problems.append(f"dialog {d.message}"))
    page.on("request", lambda r: requests.append(r.url))
    page.goto(path.as_uri())
    page.wait_for_load_state("load")
    try:
        yield page, problems, requests
    finally:
        page.close()


def _images(page) -> dict[str, int]:
    """Each image's id (or alt text) and its natural width: 0 for one that did not load."""
    return dict(page.evaluate("[...document.images].map(i => [i.id || i.alt, i.complete ? i.naturalWidth : 0])"))


@pytest.mark.skipif(
    CHROMIUM is None,
    reason="no chromium on PATH (Debian: apt-get install chromium; .ci/run installs it): report.html not checked in "
    "a browser",
)
def test_a_person_sees_the_maps_phases_photos_video_and_figures(tmp_path, monkeypatch):
    """The page as Chromium shows it: every image loaded, the video playable, every phase of the log listed with
    its heuristic, s_init/s_goal, plan and flags, every figure of report.json; no console error, no request but
    the page itself (and, for a linked GIF, the file beside it), no dialog from the command's script."""
    from playwright.sync_api import sync_playwright

    embedded, linked = tmp_path / "embedded", tmp_path / "linked"
    embedded.mkdir(), linked.mkdir()
    report = _run(embedded)
    write_page(embedded, report)
    monkeypatch.setattr(html_report, "EMBED_MAX", 100)
    write_page(linked, _run(linked, video="camera.gif"))
    phases = [e for e in read_events(embedded / "events.jsonl") if e["kind"] == "phase"]
    pictures = {"trajectory.png", "map.png", *(f"photos/warship_{k}.png" for k in range(3))}
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM)  # headless, no sandbox: Playwright's defaults
        try:
            with _seen(browser, embedded / "report.html") as (page, problems, requests):
                images = _images(page)
                assert set(images) == pictures and all(images.values()), images
                page.wait_for_function("document.getElementById('camera').readyState >= 2", timeout=10_000)
                assert page.evaluate("document.getElementById('camera').duration") == pytest.approx(2.0, abs=0.2)
                assert page.inner_text("h1") == COMMAND
                text = page.inner_text("body")
                for event in phases:
                    summary = page.locator(f"#phase-{event['phase']} > summary")
                    assert summary.is_visible() and event["heuristic"] in summary.inner_text()
                    assert event["s_init"] in text and event["s_goal"] in text
                assert "navigate(ecomapper, region_1_1) → sense(ecomapper, warship)" in text
                assert "flag 1 (effect_missing): detail of flag 1" in text and "laser 4.0 m" in text
                for key, value in _leaves(report):
                    assert key in text and value in text, key
                page.screenshot(path=tmp_path / "report.png", full_page=True)
                assert problems == [] and requests == [(embedded / "report.html").as_uri()], (problems, requests)
            with _seen(browser, linked / "report.html") as (page, problems, requests):
                images = _images(page)
                assert set(images) == {*pictures, "camera"} and all(images.values()), images
                assert problems == [], problems
                assert set(requests) == {(linked / name).as_uri() for name in ("report.html", "camera.gif")}
        finally:
            browser.close()
    assert (tmp_path / "report.png").stat().st_size > 10_000


def test_a_run_that_left_nothing_but_its_report_still_gets_a_page(tmp_path):
    """A run killed before its first event, or whose pictures a full disk refused: the page says what is not there."""
    page = write_page(tmp_path, {"command": "Search the glider", "missing_media": ["map.png"]}).read_text()
    for said in ("trajectory.png was not written", "map.png was not written", "No camera video", "No photos taken"):
        assert said in page
