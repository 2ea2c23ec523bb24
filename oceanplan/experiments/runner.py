"""Independent mission runs in parallel: one process per run (multiprocessing), or Ray for a cluster.

Each run is a plain `RunSpec`; a worker builds its own world, planners and models, so runs share
nothing and a crash stays in its run (it comes back as a failed report with the error). A run owns its
folder: an experiment run again replaces each run's earlier files there (the summary is rewritten too),
and a run whose folder another batch is writing comes back as an error.
"""

from __future__ import annotations

import dataclasses
import multiprocessing as mp
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from oceanplan.config import Config, load_config
from oceanplan.errors import EngineUnavailable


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
        report = {
            "success": False,
            "end": "error",
            "end_detail": f"{type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(),
            "sim_time_s": None,
            "collisions": None,
        }
    return {"label": spec.label, "seed": spec.seed, **report}


def _process_pool(specs: Sequence[RunSpec], jobs: int, progress: Callable[[dict], None]) -> list[dict]:
    with mp.get_context("spawn").Pool(processes=jobs, maxtasksperchild=1) as pool:
        results = []
        for report in pool.imap_unordered(run_one, specs):
            progress(report)
            results.append(report)
    return results


def _ray(specs: Sequence[RunSpec], jobs: int, progress: Callable[[dict], None]) -> list[dict]:
    try:
        import ray
    except ImportError:
        raise EngineUnavailable("the ray runner needs Ray: pip install 'oceanplan[ray]'", where="--runner") from None
    ray.init(ignore_reinit_error=True, num_cpus=jobs, include_dashboard=False, log_to_driver=False)
    remote = ray.remote(run_one)
    pending = [remote.remote(s) for s in specs]
    results = []
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        report = ray.get(done[0])
        progress(report)
        results.append(report)
    return results


RUNNERS: dict[str, Callable[[Sequence[RunSpec], int, Callable[[dict], None]], list[dict]]] = {
    "process": _process_pool,
    "ray": _ray,
}


def run_all(
    specs: Sequence[RunSpec], jobs: int, runner: str = "process", progress: Callable[[dict], None] = lambda report: None
) -> list[dict]:
    """Every spec's report, in the order of `specs`."""
    order = {(s.label, s.seed): i for i, s in enumerate(specs)}
    results = RUNNERS[runner](specs, max(1, jobs), progress)
    return sorted(results, key=lambda r: order[(r["label"], r["seed"])])
