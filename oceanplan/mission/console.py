"""The live console view: phases, heuristic, s_init/s_goal, plan, current action and flags, with a
progress bar over the phase budget (on stderr, so `--json` output stays clean), and where the outputs go.

On a terminal the progress is a tqdm bar redrawn in place; on anything else (a log file, a pipe, CI) a
carriage-return bar would pile up as one unreadable line, so the progress is a plain line instead, at most
one per `interval_s` of wall time.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path
from typing import TextIO

from tqdm import tqdm

PLAIN_INTERVAL_S = 10.0
"""Wall seconds between two plain progress lines when the stream is not a terminal."""


class Console:
    def __init__(self, stream: TextIO | None = None, interval_s: float = PLAIN_INTERVAL_S) -> None:
        self.stream = stream or sys.stderr  # looked up now: a test (or a caller) may have replaced sys.stderr
        self.bar: tqdm | None = None
        self.live = self.stream.isatty()
        """A terminal: the tqdm bar; else plain progress lines."""
        self.interval_s = interval_s
        self._last_line = -math.inf
        self._phases = 0

    def _print(self, text: str) -> None:
        if self.bar is not None:
            self.bar.write(text, file=self.stream)
        else:
            print(text, file=self.stream, flush=True)

    def _progress(self, t: float, action: str | None = None) -> None:
        """The bar's postfix on a terminal; elsewhere a plain line, when `interval_s` has passed."""
        text = f"sim {t:.0f} s" + (f", {action}" if action else "")
        if self.bar is not None:
            self.bar.set_postfix_str(text)
        elif not self.live and time.monotonic() - self._last_line >= self.interval_s:
            self._last_line = time.monotonic()
            self._print(f"            ... phase {self._phases}, {text}")

    def event(self, event: dict) -> None:
        kind, t = event["kind"], event["sim_time_s"]
        if kind == "mission":
            self._print(f"mission  {event['command']!r} on {event['scenario']} (seed {event['seed']})")
            if self.live:
                self.bar = tqdm(total=None, unit=" phase", file=self.stream, leave=False, dynamic_ncols=True)
        elif kind == "phase":
            self._print(f"\n[{t:7.1f} s] phase {event['phase']}: {event['heuristic']}")
            self._print(f"            s_init = {event['s_init'] or '()'}\n            s_goal = {event['s_goal']}")
            self._phases += 1
            if self.bar is not None:
                self.bar.update(1)
                self.bar.set_postfix_str(f"sim {t:.0f} s")
        elif kind == "goal":
            self._print(f"\n[{t:7.1f} s] goal: {event['goal']!r} ({event['why']})")
        elif kind == "goal_reported":
            self._print(f"[{t:7.1f} s] goal reported: {event['goal']!r}, {event['open']} open")
        elif kind == "outline" and "plan" in event:
            self._print(f"            outline: {event['goal']} → [{', '.join(event['methods'])}]")
        elif kind == "plan":
            cause = f" (re-solved: {event['cause']})" if event.get("cause") else ""
            self._print(f"            plan   = [{', '.join(event['plan'])}]{cause}")
        elif kind == "action":
            self._progress(t, event["action"])
        elif kind == "flag":
            self._print(
                f"[{t:7.1f} s] flag {event['flag']} ({event['cause']}): {event['detail']} → {event['handled_by']}"
            )
        elif kind == "end":
            self._print(f"[{t:7.1f} s] end: {'success' if event['success'] else event['cause']}")

    def writing(self, folder: Path) -> None:
        """Before the pictures and report.json: drawing them takes a while after the mission has ended."""
        self.close()
        self._print(f"writing outputs to {folder}/ ...")

    def wrote(self, folder: Path, files: list[str], missing: list[str]) -> None:
        """What the run left in its folder, and what a failed write left out."""
        photos = sum(name.startswith("photos/") for name in files)
        shown = [name for name in files if not name.startswith("photos/")] + ([f"photos/ ({photos})"] if photos else [])
        self._print(f"wrote {', '.join(shown)} ({len(files)} files) in {folder}/")
        if missing:
            self._print(f"not written: {', '.join(missing)} (listed in report.json under missing_media)")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
