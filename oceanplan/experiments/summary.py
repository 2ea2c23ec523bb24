"""Tables and charts from batches of mission reports, beside the paper's own figures."""

from __future__ import annotations

import statistics
from collections import defaultdict
from functools import cache
from pathlib import Path
from typing import Any

from oceanplan.mission.events import read_events

PAPER = {
    1: {"no-llm time ratio": "≈3×", "no-task-planner invalid": "6/10"},
    2: {"no-llm time ratio": "≈2×", "no-task-planner invalid": "7/10"},
}


def _mean(values: list[float]) -> float | None:
    return round(statistics.fmean(values), 1) if values else None


def summarize(reports: list[dict]) -> dict:
    """Per variant: success, completion time (successful runs), collisions, flags, invalid plans."""
    groups: dict[str, list[dict]] = defaultdict(list)
    for report in reports:
        groups[report["label"]].append(report)
    rows: dict[str, dict[str, Any]] = {}  # variant -> its figures, as the JSON summary has them
    for label, runs in groups.items():
        done = [r for r in runs if r.get("success")]
        flags: dict[str, int] = defaultdict(int)
        for r in runs:
            for flag, n in (r.get("replans") or {}).items():
                flags[flag] += n
        rows[label] = {
            "runs": len(runs),
            "successes": len(done),
            "success_rate": round(len(done) / len(runs), 3),
            "mean_time_s": _mean([r["sim_time_s"] for r in done]),
            # penalised mean (PAR-1, as planning competitions score): a run that did not complete the
            # mission - budget spent, wrong target reported - counts the whole budget it had
            "mean_time_all_s": _mean(
                [r["sim_time_s"] if r.get("success") else r["budget_s"] for r in runs if r.get("budget_s") is not None]
            ),
            "median_time_s": round(statistics.median([r["sim_time_s"] for r in done]), 1) if done else None,
            "mean_wall_s": _mean([r["wall_time_s"] for r in runs if r.get("wall_time_s") is not None]),
            "collisions": sum(r.get("collisions") or 0 for r in runs),
            "flags": dict(flags),
            "runs_with_invalid_plan": sum(1 for r in runs if (r.get("invalid_plans") or 0) > 0),
            "runs_citing_knowledge": sum(1 for r in runs if cites_knowledge(r)),
            "errors": [r["end_detail"] for r in runs if r.get("end") == "error"],
        }
    full, full_all = (rows.get("full", {}).get(k) for k in ("mean_time_s", "mean_time_all_s"))
    for row in rows.values():
        row["time_ratio_vs_full"] = round(row["mean_time_s"] / full, 2) if full and row["mean_time_s"] else None
        row["time_ratio_all_vs_full"] = (
            round(row["mean_time_all_s"] / full_all, 2) if full_all and row["mean_time_all_s"] else None
        )
    return {"variants": rows, "table": table(rows)}


def cites_knowledge(report: dict) -> bool:
    """Whether some phase's heuristic quotes a hint of the XML knowledge file (Mission 2's "ample sunlight")."""
    hints = _hint_texts()
    return any(h in phase.get("heuristic", "") for phase in report.get("phases") or [] for h in hints)


@cache
def _hint_texts() -> tuple[str, ...]:
    from oceanplan.llm.knowledge import load_knowledge

    return tuple(h.text for t in load_knowledge().targets for h in t.hints)


def table(rows: dict[str, dict]) -> str:
    """Times: mean of the successful runs, and of all runs (a failed one counts its whole budget)."""
    head = (
        f"{'variant':<16} {'success':>9} {'mean time s':>12} {'× full':>7} {'all runs s':>11} {'× full':>7} "
        f"{'collisions':>10} {'invalid plans':>14} {'cite XML':>9} {'flags 0/1/2/3':>14}"
    )
    lines = [head, "-" * len(head)]
    for label, r in rows.items():
        f = r["flags"]
        flags = "/".join(str(f.get(k, 0)) for k in ("0", "1", "2", "3"))
        ratio = "-" if r["time_ratio_vs_full"] is None else f"{r['time_ratio_vs_full']:.2f}"
        time = "-" if r["mean_time_s"] is None else f"{r['mean_time_s']:.0f}"
        ratio_all = "-" if r["time_ratio_all_vs_full"] is None else f"{r['time_ratio_all_vs_full']:.2f}"
        time_all = "-" if r["mean_time_all_s"] is None else f"{r['mean_time_all_s']:.0f}"
        lines.append(
            f"{label:<16} {r['successes']:>4}/{r['runs']:<4} {time:>12} {ratio:>7} {time_all:>11} "
            f"{ratio_all:>7} {r['collisions']:>10} {r['runs_with_invalid_plan']:>8}/{r['runs']:<5} "
            f"{r['runs_citing_knowledge']:>4}/{r['runs']:<4} {flags:>14}"
        )
    return "\n".join(lines)


def _events(report: dict) -> list[dict]:
    path = Path(report.get("out_dir", "")) / "events.jsonl"
    return read_events(path) if path.is_file() else []


def recovered(situation: str, report: dict) -> bool:
    """Whether a Mission 3 run shows the paper's recovery for its situation."""
    events = _events(report)
    flags = [e for e in events if e["kind"] == "flag"]
    if situation == "speed_drop":
        rescued = any(
            e["kind"] == "action_end" and e["action"].startswith("rescue(") and e["status"] == "success" for e in events
        )
        return rescued and any(e["cause"] == "speed_drop" and e["handled_by"] == "task planner" for e in flags)
    if situation == "gust":
        return any(
            e["cause"] == "lateral_acceleration" and e["direction"] == "left" and "turn right" in e["handled_by"]
            for e in flags
        )
    if situation == "obstacle":
        return report.get("collisions") == 0 and any(e["cause"] == "obstacle_ahead" for e in flags)
    raise ValueError(situation)


def mission3_checks(reports: list[dict]) -> dict:
    out: dict[str, dict] = {}
    for report in reports:
        row = out.setdefault(report["label"], {"runs": 0, "recovered": 0})
        row["runs"] += 1
        row["recovered"] += recovered(report["label"], report)
    return out


def ablation_chart(summary: dict, mission: int, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = summary["variants"]
    labels = list(rows)
    fig, (ax_t, ax_s) = plt.subplots(1, 2, figsize=(9, 3.6))
    ax_t.bar(labels, [rows[k]["mean_time_s"] or 0 for k in labels], color=["#2b7bba", "#e08a2c", "#7a5195"])
    ax_t.set_ylabel("mean completion time (sim s, successful runs)")
    ax_s.bar(labels, [rows[k]["success_rate"] for k in labels], color=["#2b7bba", "#e08a2c", "#7a5195"])
    ax_s.set_ylabel("success rate")
    ax_s.set_ylim(0, 1.05)
    paper = PAPER[mission]
    fig.suptitle(
        f"Mission {mission} ablation (paper: no-LLM {paper['no-llm time ratio']} time, "
        f"no-task-planner {paper['no-task-planner invalid']} invalid)",
        fontsize=10,
    )
    for ax in (ax_t, ax_s):
        ax.tick_params(axis="x", labelsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
