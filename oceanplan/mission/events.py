"""The mission's event log: one JSON object per line, flushed and synced per event.

A run killed half-way keeps every event up to the kill, so the log is always readable. The log is
created new, never truncated: an earlier run's log is refused (FileExistsError) rather than overwritten
(oceanplan/mission/folder.py clears or avoids it first). Lines are strict JSON: a NaN or an infinity is
written as null. A write the disk refuses (full, gone) is a warning, once: the mission goes on, and
`lost` counts the events not written (the report carries it).
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import os
from pathlib import Path
from typing import IO, Any

LOG = logging.getLogger("oceanplan.mission")


def _plain(value: Any) -> Any:
    """JSON-ready values: dataclasses and enums in the log are written as their str(), NaN and infinity as None."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, (str, int, float, bool)) or value is None:
        return value
    return str(value)


class EventLog:
    """Append-only JSONL; every event carries its kind, the sim time and a sequence number."""

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        self._file: IO[str] = path.open("x", encoding="utf-8")
        self.count = 0
        self.lost = 0
        """Events not written: from the first write the disk refused on."""

    def write(self, kind: str, time_s: float, **data: Any) -> dict:
        event = _plain({"seq": self.count, "kind": kind, "sim_time_s": round(time_s, 3), **data})
        self.count += 1
        if self.lost:
            self.lost += 1
            return event
        try:
            self._file.write(json.dumps(event, ensure_ascii=False, allow_nan=False) + "\n")
            self._file.flush()
            os.fsync(self._file.fileno())
        except OSError as exc:
            self.lost = 1
            LOG.warning("%s: %s; the mission goes on without writing its later events", self.path, exc)
        return event

    def close(self) -> None:
        with contextlib.suppress(OSError):  # what the disk refused was counted as lost and warned of
            self._file.close()

    def __enter__(self) -> EventLog:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def read_events(path: Path) -> list[dict]:
    """Every complete event of a log; a line cut short by a kill is skipped."""
    events = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            events.append(json.loads(line))
        except json.JSONDecodeError:
            continue
    return events
