"""Independent mission runs in parallel: one process per run (multiprocessing), or Ray tasks on a cluster
(`--runner ray`: the one at `--address` or $RAY_ADDRESS, else a local one).

Each run is a plain `RunSpec`; a worker builds its own world, planners and models, so runs share
nothing and a crash stays in its run (it comes back as a failed report with the error). A run owns its
folder: an experiment run again replaces each run's earlier files there (the summary is rewritten too),
and a run whose folder another batch is writing comes back as an error.
"""

from __future__ import annotations

import dataclasses
import multiprocessing as mp
import os
import socket
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from oceanplan.config import Config, load_config
from oceanplan.errors import EngineUnavailable, InputError

Progress = Callable[[dict], None]
"""Called with each run's report as it comes back."""


@dataclass(frozen=True)
class RunSpec:
    """One mission run: what to do, where, with which overrides of the configuration."""

    label: str
    command: str
    scenario: str
    seed: int
    out: str
    config_path: str | None = None
    overrides: tuple[tuple[str, str, object], ...] = field(default_factory=tuple)
    """(section, key, value) triples applied on top of the config file, e.g. ("llm", "backend", "no-llm")."""

    def absolute(self) -> RunSpec:
        """This run with its folder and config file as absolute paths (see `run_all`)."""
        config = self.config_path and os.path.abspath(self.config_path)
        return dataclasses.replace(self, out=os.path.abspath(self.out), config_path=config)

    def config(self) -> Config:
        config = load_config(Path(self.config_path) if self.config_path else None)
        for section, key, value in self.overrides:
            config = dataclasses.replace(
                config, **{section: dataclasses.replace(getattr(config, section), **{key: value})}
            )
        return config


def run_one(spec: RunSpec) -> dict:
    """A worker: run the mission, return its report (or the error, as a failed report)."""
    from oceanplan.mission.__main__ import run_mission

    try:
        report = run_mission(
            spec.command, spec.scenario, seed=spec.seed, out=Path(spec.out), config=spec.config(), overwrite=True
        )
    except Exception as exc:
        return failed(spec, exc, traceback.format_exc())
    return {"label": spec.label, "seed": spec.seed, **report}


def failed(spec: RunSpec, exc: BaseException, trace: str) -> dict:
    """The report of a run that errored (a crash or a bad setup, not a mission that failed)."""
    return {
        "label": spec.label,
        "seed": spec.seed,
        "success": False,
        "end": "error",
        "end_detail": f"{type(exc).__name__}: {exc}",
        "traceback": trace,
        "sim_time_s": None,
        "collisions": None,
    }


def _process_pool(specs: Sequence[RunSpec], jobs: int, progress: Progress) -> list[dict]:
    with mp.get_context("spawn").Pool(processes=jobs, maxtasksperchild=1) as pool:
        results = []
        for report in pool.imap_unordered(run_one, specs):
            progress(report)
            results.append(report)
    return results


def _ray(specs: Sequence[RunSpec], jobs: int, progress: Progress, address: str | None) -> list[dict]:
    """Ray tasks on the cluster at `address` (else $RAY_ADDRESS, else a new local instance), one CPU each
    and at most `jobs` in flight. A cluster's size is its own, so none is asked for; a worker that dies
    is its run's error, not the batch's."""
    try:
        import ray
    except ImportError:
        raise EngineUnavailable("Ray is not installed: pip install -e '.[ray]'", where="--runner ray") from None
    address = address or os.environ.get("RAY_ADDRESS") or None
    owned = not ray.is_initialized()
    if owned and address:
        try:
            _answers(address)
            ray.init(address=address, log_to_driver=False)
        except OSError as exc:  # refused, timed out, no such host, a token the cluster does not take
            raise InputError(f"cannot join the Ray cluster {address}: {exc}", where="--address") from None
    elif owned:
        ray.init(address="local", include_dashboard=False, log_to_driver=False)
    remote = ray.remote(num_cpus=1, max_retries=0)(run_one)
    waiting, results = list(specs), []
    pending: dict[object, RunSpec] = {}
    """Each task in flight (its ObjectRef) and its run."""
    try:
        while waiting or pending:
            while waiting and len(pending) < jobs:
                spec = waiting.pop(0)
                pending[remote.remote(spec)] = spec
            (done,), _ = ray.wait(list(pending), num_returns=1)
            spec = pending.pop(done)
            try:
                report = ray.get(done)
            except ray.exceptions.RayError as exc:  # the worker died (killed, out of memory)
                report = failed(spec, exc, "")
            progress(report)
            results.append(report)
    finally:
        if owned:
            ray.shutdown()
    return results


def _answers(address: str, timeout_s: float = 10.0) -> None:
    """Raise OSError unless something listens at a HOST:PORT address: Ray itself retries an unreachable
    one for minutes. Other forms (auto, ray://...) are left to Ray."""
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit() or "/" in host:
        return
    with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s):
        pass


RUNNERS = ("process", "ray")


def run_all(
    specs: Sequence[RunSpec],
    jobs: int,
    runner: str = "process",
    progress: Progress = lambda report: None,
    address: str | None = None,
) -> list[dict]:
    """Every spec's report, in the order of `specs`. Each run's folder and config file are taken as absolute
    paths, whichever the runner, so that a report reads the same from either: a Ray worker does not start in
    this process's working folder (a cluster's nodes need the same files at the same paths). `address`: the
    Ray cluster that `runner` "ray" joins."""
    order = {(s.label, s.seed): i for i, s in enumerate(specs)}
    specs = [s.absolute() for s in specs]
    if runner == "ray":
        results = _ray(specs, max(1, jobs), progress, address)
    else:
        results = _process_pool(specs, max(1, jobs), progress)
    return sorted(results, key=lambda r: order[(r["label"], r["seed"])])
