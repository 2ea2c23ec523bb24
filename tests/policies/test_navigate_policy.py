"""Loading a navigate policy: a missing, corrupt or mismatched `.pt` or JSON sidecar is a PolicyError naming the
file (exit 2 in a CLI), never another exception, and the sidecar cannot ask for a network too big for memory."""

from __future__ import annotations

import json

import pytest
import torch

from policies.navigate import SHIPPED, PolicyError, load_navigate_policy

META = json.loads(SHIPPED.with_suffix(".json").read_text())


def _policy(tmp_path, pt: bytes | None = None, sidecar: bytes | None = None):
    path = tmp_path / "p.pt"
    path.write_bytes(SHIPPED.read_bytes() if pt is None else pt)
    path.with_suffix(".json").write_bytes(SHIPPED.with_suffix(".json").read_bytes() if sidecar is None else sidecar)
    return path


def _network(**changes) -> bytes:
    return json.dumps({**META, "network": {**META["network"], **changes}}).encode()


def test_a_copy_of_the_shipped_policy_loads(tmp_path):
    assert load_navigate_policy(_policy(tmp_path)).image_size == tuple(META["network"]["image_size"])


@pytest.mark.parametrize(
    ("pt", "sidecar", "fragment"),
    [
        (b"", None, "p.pt: not a saved policy state_dict ("),
        (b"junk\x00\x01 not a pickle", None, "p.pt: not a saved policy state_dict ("),
        ("half", None, "p.pt: not a saved policy state_dict ("),
        ("tensor", None, "p.pt: expected a state_dict of tensors, got Tensor"),
        ("other", None, "p.pt: its weights do not fit the network"),
        (None, b"", "p.json: not a valid policy sidecar (JSON)"),
        (None, bytes(range(256)), "p.json: not a valid policy sidecar (JSON)"),
        (None, b"[" * 100_000, "p.json: not a valid policy sidecar (JSON)"),
        (None, b"[1, 2]", 'p.json: expected a JSON object with a "network" table'),
        (None, b'{"config": {}}', 'p.json: expected a JSON object with a "network" table'),
        (None, _network(image_size=[64, "a"]), "p.json: network.image_size: expected 2 integers from 8 to 512"),
        (None, _network(image_size=[64, True]), "network.image_size"),
        (None, _network(channels=[16, 32, 10**9]), "network.channels: expected 3 integers from 1 to 256"),
        (None, _network(features_dim=2.5), "network.features_dim: expected an integer from 1 to 4096"),
        (None, _network(n_actions=5), "network.n_actions: expected 4"),
        (None, _network(channels=[8, 8, 8]), "p.pt: its weights do not fit the network"),
    ],
    ids=[
        "empty pt",
        "pickle junk",
        "truncated pt",
        "a tensor",
        "other keys",
        "empty json",
        "binary json",
        "deep json",
        "json list",
        "no network",
        "string size",
        "bool size",
        "huge channels",
        "float features",
        "5 actions",
        "other shape",
    ],
)
def test_a_corrupt_or_mismatched_policy_is_a_policy_error_naming_the_file(tmp_path, pt, sidecar, fragment):
    if pt == "half":
        pt = SHIPPED.read_bytes()[: SHIPPED.stat().st_size // 2]
    elif pt in ("tensor", "other"):
        torch.save(torch.zeros(3) if pt == "tensor" else {"w": torch.zeros(2)}, tmp_path / "t.pt")
        pt = (tmp_path / "t.pt").read_bytes()
    path = _policy(tmp_path, pt, sidecar)
    with pytest.raises(PolicyError) as err:
        load_navigate_policy(path)
    assert fragment in str(err.value) and str(tmp_path) in str(err.value) and len(str(err.value)) < 2500


def test_a_missing_file_is_named_and_the_error_is_bad_input(tmp_path):
    path = _policy(tmp_path)
    path.with_suffix(".json").unlink()
    with pytest.raises(PolicyError, match=r"navigate policy file not found: .*p\.json") as err:
        load_navigate_policy(path)
    assert err.value.exit_code == 2 and isinstance(err.value, ValueError)
