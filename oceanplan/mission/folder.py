"""The mission's output folder: one run owns it, and an earlier run's files are never truncated.

- The folder is locked for the whole run (`fcntl.flock` on `.lock` in it); a second run on a locked
  folder is refused at once (an InputError: exit 2), naming the folder.
- An output folder given explicitly (`--out`) that already holds a run (`events.jsonl` or
  `report.json`) is refused unless `overwrite` (`--overwrite`), which deletes that run's files (RUN_FILES,
  RUN_GLOBS; nothing else in the folder) under the lock before the new run starts.
- Without `--out` the run takes its default folder (runs/<scenario>-<seed>), or, when that holds a
  run or is in use, the first free one of runs/<scenario>-<seed>-2, -3, ... (with `overwrite`, the
  default folder, as if it were given).
- A path that is a file, lies under a file, cannot be created or is not writable is refused in one line.

The lock is POSIX only (fcntl): Windows is not covered. It is released when the run ends or its process
dies; the `.lock` file stays (removing it would let two runs lock two different files).
"""

from __future__ import annotations

import fcntl
import itertools
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from oceanplan.errors import InputError
from oceanplan.files import TEMPORARY

LOCK = ".lock"
MARKERS = ("events.jsonl", "report.json")
"""Either of these means the folder holds a run."""
RUN_FILES = (
    "events.jsonl",
    "report.json",
    "report.html",
    "trajectory.png",
    "map.png",
    "camera.mp4",
    "camera.webm",
    "camera.gif",
    "rescue.json",
)
RUN_GLOBS = ("report_*.json", "photos/*.png", TEMPORARY, f"photos/{TEMPORARY}")
"""What a run writes besides RUN_FILES: the report actions' records, the photos, unfinished writes."""


@dataclass(frozen=True)
class Claim:
    """An output folder this process holds locked until `release()` (or the end of a `with`)."""

    path: Path
    fd: int
    """The open lock file: closing it releases the lock."""

    def release(self) -> None:
        os.close(self.fd)

    def __enter__(self) -> Claim:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def holds_run(path: Path) -> bool:
    return any((path / name).exists() for name in MARKERS)


def claim(out: Path | None, default: Path, overwrite: bool = False) -> Claim:
    """Lock the run's output folder: `out` (or, to overwrite, `default`) as the module docstring says, or
    else `default` or the first free numbered folder beside it."""
    if out is not None or overwrite:
        return _claim_given(Path(out or default), overwrite)
    free = (_claim_free(path) for path in _numbered(default))
    return next(found for found in free if found is not None)


def run_files(path: Path) -> list[str]:
    """The run's files in `path` (RUN_FILES, then the records and photos), relative to it; unfinished
    writes left out."""
    done = [name for name in RUN_FILES if (path / name).is_file()]
    globs = [g for g in RUN_GLOBS if not g.endswith(TEMPORARY)]
    return done + sorted(str(f.relative_to(path)) for g in globs for f in path.glob(g) if f.is_file())


def clear_run(path: Path) -> None:
    """Delete a run's files from `path` (the caller holds its lock); other files stay."""
    for name in RUN_FILES:
        (path / name).unlink(missing_ok=True)
    for pattern in RUN_GLOBS:
        for file in path.glob(pattern):
            file.unlink(missing_ok=True)
    photos = path / "photos"
    if photos.is_dir() and not any(photos.iterdir()):
        photos.rmdir()


def _claim_given(path: Path, overwrite: bool) -> Claim:
    fd = _lock(path)
    if fd is None:
        raise InputError(
            f"output folder {path} is in use by another run (its {LOCK} is locked); wait or choose another --out"
        )
    try:
        if holds_run(path):
            if not overwrite:
                found = ", ".join(name for name in MARKERS if (path / name).exists())
                raise InputError(
                    f"output folder {path} holds an earlier run ({found}): choose another --out, "
                    "or --overwrite to replace it"
                )
            clear_run(path)
    except OSError as exc:
        os.close(fd)
        raise InputError(f"cannot delete the earlier run in output folder {path}: {exc}") from None
    except BaseException:
        os.close(fd)
        raise
    return Claim(path, fd)


def _claim_free(path: Path) -> Claim | None:
    """`path` locked when it holds no run and no other run holds it, else None."""
    fd = _lock(path)
    if fd is not None and holds_run(path):
        os.close(fd)
        fd = None
    return None if fd is None else Claim(path, fd)


def _numbered(default: Path) -> Iterator[Path]:
    yield default
    for n in itertools.count(2):
        yield default.with_name(f"{default.name}-{n}")


def _lock(path: Path) -> int | None:
    """The open lock file of `path` (created, with the folder, as needed) holding its exclusive lock; None
    when another run holds it. A folder that cannot be one is an InputError."""
    _make(path)
    try:
        fd = os.open(path / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    except OSError as exc:
        raise InputError(f"cannot lock output folder {path}: {exc.strerror or exc}") from None
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        return None
    except BaseException:
        os.close(fd)
        raise
    return fd


def _make(path: Path) -> None:
    """Create `path` and its parents, or say in one line why it cannot be an output folder."""
    try:
        if path.exists() and not path.is_dir():
            raise InputError(f"output folder {path} is a file, not a folder")
        blocker = next((p for p in path.parents if p.exists() and not p.is_dir()), None)
        if blocker is not None:
            raise InputError(f"cannot create output folder {path}: {blocker} is a file")
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create output folder {path}: {exc.strerror or exc}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise InputError(f"output folder {path} is not writable")
