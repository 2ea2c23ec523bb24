"""Quiet access to pybullet.

``import pybullet`` prints its build date from C code (stdout or stderr, depending on the build);
CLIs built on ``sim`` must keep their output clean (they may print JSON), so the import runs with
file descriptors 1 and 2 pointed at /dev/null.
"""

from __future__ import annotations

import ctypes
import os
import sys


def _quiet_import():
    sys.stdout.flush()
    sys.stderr.flush()
    saved = (os.dup(1), os.dup(2))
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        import pybullet as module

        ctypes.CDLL(None).fflush(None)  # the line may sit in C's stdio buffer: flush it to /dev/null
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)
    return module


p = _quiet_import()


def connect() -> int:
    """A new headless physics client (``DIRECT``): one per world, so worlds never share state."""
    return p.connect(p.DIRECT)
