"""World seeds: the range every CLI's `--seed` accepts (numpy's seed range)."""

from __future__ import annotations

import argparse

SEED_MAX = 2**32 - 1
"""The largest world seed: seeds run from 0 to this."""


def seed_arg(text: str) -> int:
    """A seed option's argparse `type` (every CLI's `--seed`, each of the experiments' `--seeds`): a decimal
    integer from 0 to SEED_MAX, anything else refused with a one-line error and exit 2, never a traceback."""
    try:
        value = int(text)
    except ValueError:
        value = -1
    if not 0 <= value <= SEED_MAX:
        raise argparse.ArgumentTypeError(f"expected a seed, an integer from 0 to {SEED_MAX}, got {text!r}")
    return value
