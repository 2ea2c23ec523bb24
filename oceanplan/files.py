"""Files written whole or not at all, so that a full disk or a kill never leaves half a picture or report.

A writer gets a temporary name in the target's folder, with the target's suffix (the image writers pick
the format from it); only a complete file, synced, is renamed onto the target (`os.replace`, atomic within
one filesystem). A reader sees the earlier file or the new one, never a part of either.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

TEMPORARY = ".*.tmp*"
"""Glob of the temporary names `replacing` gives: what a killed writer may leave behind."""


@contextmanager
def replacing(path: Path) -> Iterator[Path]:
    """Yield a temporary path beside `path` to write; on leaving, rename it onto `path`. When the writer
    raises, the temporary file is removed and `path` is left as it was."""
    tmp = path.with_name(f".{path.stem}.tmp{os.getpid()}{path.suffix}")
    try:
        yield tmp
        fd = os.open(tmp, os.O_RDONLY)  # a writer that reported success without a file fails here
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_text(path: Path, text: str) -> Path:
    """`text` into `path` (UTF-8) through `replacing`."""
    with replacing(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path
