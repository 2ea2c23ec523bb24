"""The live console: a bar on a terminal, plain lines anywhere else, and where the outputs go. No mission
runs here: the events are written by hand."""

from __future__ import annotations

import io
from pathlib import Path

from oceanplan.mission.console import Console

MISSION = {"kind": "mission", "sim_time_s": 0.0, "command": "Search the aborted warship", "scenario": "tiny", "seed": 3}
PHASE = {
    "kind": "phase",
    "sim_time_s": 0.0,
    "phase": 1,
    "heuristic": "Explore the canyon",
    "s_init": "",
    "s_goal": "(explored canyon)",
}
ACTIONS = [{"kind": "action", "sim_time_s": float(t), "action": f"navigate(p{t})"} for t in range(1, 6)]
END = {"kind": "end", "sim_time_s": 6.0, "success": True}


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def _run(console: Console) -> None:
    for event in (MISSION, PHASE, *ACTIONS, END):
        console.event(event)
    console.writing(Path("runs/tiny-3"))
    console.wrote(Path("runs/tiny-3"), ["events.jsonl", "report.json", "photos/a.png", "photos/b.png"], [])
    console.close()


def test_off_a_terminal_the_progress_is_plain_lines_never_carriage_returns():
    stream = io.StringIO()
    _run(Console(stream, interval_s=0.0))
    text = stream.getvalue()
    assert "\r" not in text and "\x1b" not in text
    assert [line.strip() for line in text.splitlines() if "..." in line][:5] == [
        f"... phase 1, sim {t} s, navigate(p{t})" for t in range(1, 6)
    ]


def test_off_a_terminal_the_progress_lines_are_spaced_out():
    """Five actions within the interval: the first is shown, the rest wait for the next interval."""
    stream = io.StringIO()
    _run(Console(stream, interval_s=3600.0))
    assert [line for line in stream.getvalue().splitlines() if "... phase" in line] == [
        "            ... phase 1, sim 1 s, navigate(p1)"
    ]


def test_the_console_says_when_it_writes_the_outputs_and_what_it_wrote():
    stream = io.StringIO()
    console = Console(stream)
    console.writing(Path("runs/tiny-3"))
    console.wrote(Path("runs/tiny-3"), ["report.json", "photos/a.png", "photos/b.png"], ["camera.gif"])
    assert stream.getvalue() == (
        "writing outputs to runs/tiny-3/ ...\n"
        "wrote report.json, photos/ (2) (3 files) in runs/tiny-3/\n"
        "not written: camera.gif (listed in report.json under missing_media)\n"
    )


def test_on_a_terminal_the_bar_is_drawn_in_place():
    stream = Terminal()
    _run(Console(stream))
    text = stream.getvalue()
    assert "\r" in text and "phase" in text and "... phase" not in text
    assert "writing outputs to runs/tiny-3/ ..." in text
