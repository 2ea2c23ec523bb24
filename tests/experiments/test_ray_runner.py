"""`--runner ray` for real: a cluster started here with `ray start --head` on 127.0.0.1 runs two tiny
missions, whose reports and event logs equal the process runner's (wall-clock fields aside); then the
cluster is stopped. Ray is in the `test` extra."""

from __future__ import annotations

import importlib.util
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from oceanplan.experiments import __main__ as cli
from oceanplan.experiments.runner import RunSpec, run_all

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("compare_runs", ROOT / "benchmarks" / "compare_runs.py")
compare_runs = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare_runs)

TINY = '[llm]\nbackend = "no-llm"\n[mission]\nmax_phases = 1\nmax_sim_time_s = 30\nvideo_frames = 0\n'
"""A run of seconds: the tiny scenario, one phase of at most 30 simulated seconds, no model to load."""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass(frozen=True)
class Cluster:
    address: str
    temp: Path
    """Its temporary folder: sessions, logs, sockets."""


@pytest.fixture(scope="module")
def cluster() -> Iterator[Cluster]:
    """A one-node Ray cluster of 2 CPUs, this module's alone: its own temporary folder and token,
    everything on the loopback address, its processes those of the `ray start --block` it stops."""
    temp = Path(tempfile.mkdtemp(prefix="oceanplan-ray-"))  # short: Ray's socket paths must fit in 107 bytes
    token = temp / "token"
    token.write_text(secrets.token_hex(32))
    env = {
        "RAY_USAGE_STATS_ENABLED": "0",
        "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",  # a cluster on the loopback address, not the machine's
        "RAY_AUTH_TOKEN_PATH": str(token),
    }
    port = _free_port()
    ray_cli = Path(sys.executable).with_name("ray")
    log = (temp / "start.log").open("w")
    head = subprocess.Popen(
        [
            str(ray_cli),
            *("start", "--head", "--block", "--node-ip-address=127.0.0.1", f"--port={port}", "--num-cpus=2"),
            *("--include-dashboard=false", "--disable-usage-stats", f"--temp-dir={temp}"),
        ],
        cwd=temp,  # not the checkout: the runs must not depend on a worker's working folder
        env={**os.environ, **env, "PYTHONPATH": str(ROOT)},  # the workers import this checkout
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 90
        while "Ray runtime started" not in (temp / "start.log").read_text():
            if head.poll() is not None or time.monotonic() > deadline:
                pytest.fail(f"ray start failed:\n{(temp / 'start.log').read_text()[-3000:]}")
            time.sleep(0.5)
        with pytest.MonkeyPatch.context() as mp:  # the driver (this process) joins the same way
            for key, value in env.items():
                mp.setenv(key, value)
            mp.delenv("RAY_ADDRESS", raising=False)
            yield Cluster(f"127.0.0.1:{port}", temp)
    finally:
        head.send_signal(signal.SIGTERM)  # --block: it stops the processes it started
        try:
            head.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(head.pid, signal.SIGKILL)
            head.wait()
        log.close()
        shutil.rmtree(temp, ignore_errors=True)


def test_ray_runs_on_a_cluster_report_as_process_runs_do(cluster, tmp_path):
    config = tmp_path / "tiny.toml"
    config.write_text(TINY)

    def specs(folder: str) -> list[RunSpec]:
        return [
            RunSpec("full", "Search the aborted warship", "tiny", seed, str(tmp_path / folder / str(seed)), str(config))
            for seed in (1, 2)
        ]

    seen: list[int] = []
    on_ray = run_all(
        specs("ray"), jobs=2, runner="ray", address=cluster.address, progress=lambda r: seen.append(r["seed"])
    )
    assert [r["seed"] for r in on_ray] == [1, 2] and sorted(seen) == [1, 2]
    assert list(cluster.temp.glob("session_*/logs/worker-*")), "the runs were not that cluster's"
    assert all(r["end"] != "error" for r in on_ray), [r.get("end_detail") for r in on_ray]
    in_processes = run_all(specs("process"), jobs=2)
    for a, b in zip(in_processes, on_ray):
        assert Path(b["out_dir"]) == tmp_path / "ray" / str(b["seed"])
        differences, _ = compare_runs.compare(Path(a["out_dir"]), Path(b["out_dir"]), compare_runs.WALL)
        assert not differences, differences
        assert not list(compare_runs.diff(a, b, compare_runs.WALL))


def test_an_address_where_no_cluster_listens_is_bad_input_at_once(tmp_path, capsys):
    """Ray would retry it for minutes: a plain connect says no first."""
    argv = ["mission1", "--seeds", "3", "--runner", "ray", "--address", f"127.0.0.1:{_free_port()}"]
    assert cli.main([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: --address: cannot join the Ray cluster 127.0.0.1:") and err.count("\n") == 1, err


def test_without_ray_installed_the_ray_runner_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError
    assert cli.main(["mission1", "--seeds", "3", "--runner", "ray", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err == "error: --runner ray: Ray is not installed: pip install -e '.[ray]'\n"
