"""The search benchmark: search strategies side by side on procedural worlds, scored by PAR-1.

Every planner runs on the same procedural worlds (one per family and seed), so their rows compare like
with like; the oracle (straight to the target) and the lawnmower (no knowledge at all) bracket the rest.
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from oceanplan.errors import InputError
from oceanplan.experiments.runner import RunSpec

PLANNERS: dict[str, tuple[tuple[str, str, object], ...]] = {
    "full": (),
    "no-llm": (("llm", "backend", "no-llm"), ("search", "strategy", "random")),
    "uniform": (("search", "prior", "uniform"),),
    "lawnmower": (("search", "strategy", "lawnmower"),),
    "expanding-square": (("search", "strategy", "expanding-square"),),
    "oracle": (("search", "strategy", "oracle"),),
}
"""Each planner is a set of (section, key, value) overrides on top of the run's configuration."""

FAMILIES: dict[str, str] = {
    "wreck": "Search the aborted warship",
    "against-knowledge": "Search the aborted warship",
    "glider-reef": "Search the glider near coral reef",
}
"""Procedural world family -> the command its runs are given (the sim loads `procedural:<family>`)."""

DEFAULT_FAMILIES = ("wreck",)

OUT = Path("runs") / "experiments"
"""Where every experiment writes without `--out`, each in its own folder (this one: search-<families>)."""

DEFAULT_BUDGET_S = 7200.0
"""PAR-1 charge for a failed run whose report names no budget (an errored run): the default mission budget."""

SEP = "/"
"""Between family and planner in a run's label: run_all keys runs by (label, seed), so the label must
name both when several families share seeds."""


@dataclass(frozen=True)
class SearchSelection:
    """What one `search` invocation runs: families x planners x seeds."""

    families: tuple[str, ...]
    planners: tuple[str, ...]
    seeds: tuple[int, ...]


def _names(values: Iterable[str] | None, known: dict, default: Sequence[str], where: str) -> tuple[str, ...]:
    """Repeated options and comma lists flattened, duplicates dropped in order, unknown names refused."""
    names = [n.strip() for v in (values or []) for n in v.split(",") if n.strip()] or list(default)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise InputError(f"unknown {', '.join(map(repr, unknown))}; expected one of {', '.join(known)}", where=where)
    return tuple(dict.fromkeys(names))


def selection(families: Iterable[str] | None, planners: Iterable[str] | None, seeds: Sequence[int]) -> SearchSelection:
    """The checked selection; an empty seed range (`5-3`) is refused rather than reported as zero runs."""
    if not seeds:
        raise InputError("the seed selection is empty (A-B needs A <= B)", where="--seeds")
    return SearchSelection(
        _names(families, FAMILIES, DEFAULT_FAMILIES, "--family"),
        _names(planners, PLANNERS, list(PLANNERS), "--planner"),
        tuple(dict.fromkeys(seeds)),
    )


def default_out(families: Sequence[str]) -> Path:
    return OUT / ("search-" + "+".join(families))


def label(family: str, planner: str) -> str:
    return f"{family}{SEP}{planner}"


def specs_for(sel: SearchSelection, out: Path, config_path: str | None = None) -> list[RunSpec]:
    """One run per family x planner x seed; each run's random choices follow its world seed."""
    return [
        RunSpec(
            label(family, planner),
            FAMILIES[family],
            f"procedural:{family}",
            seed,
            str(out / family / f"{planner}-{seed}"),
            config_path,
            (*PLANNERS[planner], ("llm", "seed", seed)),
        )
        for family in sel.families
        for planner in sel.planners
        for seed in sel.seeds
    ]


def _mean(values: list[float], digits: int = 1) -> float | None:
    return round(statistics.fmean(values), digits) if values else None


def _search(report: dict, key: str) -> float | None:
    value = (report.get("search") or {}).get(key)
    return None if value is None else float(value)


def par1(report: dict) -> float:
    """A successful run's simulated time; a failed one (wrong target, budget spent, error) its whole budget."""
    if report.get("success") and report.get("sim_time_s") is not None:
        return float(report["sim_time_s"])
    budget = report.get("budget_s")
    return float(budget) if budget is not None else DEFAULT_BUDGET_S


def row(runs: list[dict]) -> dict:
    """One family x planner: success, times, PAR-1, coverage, collisions, errors (ratios come later)."""
    done = [r for r in runs if r.get("success") and r.get("sim_time_s") is not None]
    recovered = [v for r in runs if (v := _search(r, "recovered_fraction")) is not None]
    bound = [r["sim_time_s"] / b for r in done if (b := _search(r, "oracle_s")) is not None and b > 0]
    return {
        "runs": len(runs),
        "successes": len(done),
        "success_rate": round(len(done) / len(runs), 3),
        "mean_time_s": _mean([r["sim_time_s"] for r in done]),
        "median_time_s": round(statistics.median([r["sim_time_s"] for r in done]), 1) if done else None,
        "par1_s": _mean([par1(r) for r in runs]),
        "par1_vs_oracle": None,
        "par1_vs_lawnmower": None,
        # how far above the straight-line lower bound the successful runs were (1.0 = straight to the target)
        "time_vs_oracle_bound": _mean(bound, 2),
        "recovered_fraction": _mean(recovered, 3),
        "collisions": sum(r.get("collisions") or 0 for r in runs),
        "mean_wall_s": _mean([r["wall_time_s"] for r in runs if r.get("wall_time_s") is not None]),
        "errors": [r.get("end_detail") or "error" for r in runs if r.get("end") == "error"],
    }


def _ratio(value: float | None, reference: float | None) -> float | None:
    return round(value / reference, 2) if value is not None and reference else None


def summarize_search(reports: list[dict]) -> dict:
    """Rows per family and planner, in the order the runs came; PAR-1 ratios against the oracle and the
    lawnmower of the same family, when those ran in this invocation."""
    groups: dict[str, dict[str, list[dict]]] = {}
    for report in reports:
        family, _, planner = report["label"].partition(SEP)
        groups.setdefault(family, {}).setdefault(planner, []).append(report)
    families: dict[str, dict[str, dict]] = {}
    for family, planners in groups.items():
        rows = {planner: row(runs) for planner, runs in planners.items()}
        for r in rows.values():
            for reference in ("oracle", "lawnmower"):
                r[f"par1_vs_{reference}"] = _ratio(r["par1_s"], rows.get(reference, {}).get("par1_s"))
        families[family] = rows
    all_errored = bool(reports) and all(r.get("end") == "error" for r in reports)
    return {"families": families, "all_errored": all_errored, "table": search_table(families)}


def _fmt(value: float | None, spec: str) -> str:
    return "-" if value is None else format(value, spec)


COLUMNS = (
    "family",
    "planner",
    "success",
    "mean s",
    "median s",
    "PAR-1 s",
    "×oracle",
    "×lawnm",
    "×bound",
    "recovered",
    "collisions",
    "wall s",
    "errors",
)


def search_table(families: dict[str, dict[str, dict]]) -> str:
    """One line per family x planner, then the first error of each row that had some."""
    head = (
        f"{COLUMNS[0]:<18} {COLUMNS[1]:<17} {COLUMNS[2]:>9} {COLUMNS[3]:>7} {COLUMNS[4]:>8} {COLUMNS[5]:>8} "
        f"{COLUMNS[6]:>7} {COLUMNS[7]:>7} {COLUMNS[8]:>7} {COLUMNS[9]:>9} {COLUMNS[10]:>10} {COLUMNS[11]:>7} "
        f"{COLUMNS[12]:>6}"
    )
    lines = [head, "-" * len(head)]
    notes = []
    for family, rows in families.items():
        for planner, r in rows.items():
            lines.append(
                f"{family:<18} {planner:<17} {r['successes']:>4}/{r['runs']:<4} "
                f"{_fmt(r['mean_time_s'], '.0f'):>7} {_fmt(r['median_time_s'], '.0f'):>8} "
                f"{_fmt(r['par1_s'], '.0f'):>8} {_fmt(r['par1_vs_oracle'], '.2f'):>7} "
                f"{_fmt(r['par1_vs_lawnmower'], '.2f'):>7} {_fmt(r['time_vs_oracle_bound'], '.2f'):>7} "
                f"{_fmt(r['recovered_fraction'], '.2f'):>9} {r['collisions']:>10} "
                f"{_fmt(r['mean_wall_s'], '.1f'):>7} {len(r['errors']):>6}"
            )
            if r["errors"]:
                first = (r["errors"][0].splitlines() or [""])[0][:200]
                notes.append(f"  {label(family, planner)}: {len(r['errors'])} errored, first: {first}")
    if notes:
        lines += ["", "errors:", *notes]
    return "\n".join(lines)
