"""LLM-planner figures: the embedded planner's grounding accuracy and latency per phase.

    python benchmarks/bench_llm.py [--repeats 5] [--threads N] [--fuzz 2500]

1. Load time of the embedded model (all-MiniLM-L6-v2, CPU).
2. On labelled commands (the paper's missions, paraphrases and synonyms, unknown targets), each with
   a scene: target accuracy (an unknown target counts as right only when it is rejected) and goal
   accuracy (s_goal equal to the label), against a same-run keyword baseline that looks the
   knowledge file's names up as substrings.
3. The grounding threshold swept, to show where the configured one sits.
4. Latency per phase after load: a command's first phase (grounding included) and later phases of
   the same command (Mission 1's seven phases, Mission 2's two), median / p95 / max.
5. With --fuzz N: the answer-parser fuzzing properties, N generated answers each (4 malformed kinds
   and 1 chatter kind), run through pytest with hypothesis statistics.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from oceanplan.config import LLMConfig
from oceanplan.llm.embedded import EmbeddedPlanner
from oceanplan.llm.grounding import Grounder, UngroundableCommand
from oceanplan.llm.knowledge import load_knowledge
from oceanplan.llm.planner import default_problem
from oceanplan.llm.semantic_map import SemanticMap
from oceanplan.task.session import PlanningSession
from oceanplan.types import LandscapeDescriptor as Land
from oceanplan.types import Observation as Obs
from oceanplan.types import SceneDescription as Scene

ROOT = Path(__file__).resolve().parents[1]
SEEN_W = Scene((Obs("warship", "center-far", 0.9),))
SEEN_G = Scene((Obs("glider", "left-far", 0.8),))
SEEN_R = Scene((Obs("coral_reef", "right-far", 0.8),))
PLAINS = Scene((), (Land("bright plain", "left"), Land("narrow canyon", "right"), Land("dark rocky hill", "back")))
WRECK_RIGHT = Scene((Obs("warship", "right-far", 0.9),), (Land("bright plain", "left"),))
M2P1 = Scene((Obs("warship", "right-far"), Obs("glider", "right-far")))
REPORT = "(reported {})"
EXPLORE = "(explored {}) (detected {})"

# (command, scene, target or None for "must be rejected", s_goal)
CASES = [
    ("Search the aborted warship", SEEN_W, "warship", REPORT.format("warship")),
    ("Search the aborted warship", PLAINS, "warship", EXPLORE.format("right", "warship")),
    ("inspect the shipwreck", SEEN_W, "warship", REPORT.format("warship")),
    ("survey the sunken vessel", SEEN_W, "warship", REPORT.format("warship")),
    ("find the wreck", PLAINS, "warship", EXPLORE.format("right", "warship")),
    ("locate the frigate", SEEN_W, "warship", REPORT.format("warship")),
    ("look for the destroyer that sank", PLAINS, "warship", EXPLORE.format("right", "warship")),
    ("survey the wreckage", SEEN_W, "warship", REPORT.format("warship")),
    ("photograph the sunken navy ship", SEEN_W, "warship", REPORT.format("warship")),
    ("go and check the old battleship", SEEN_W, "warship", REPORT.format("warship")),
    ("report the position of the lost ship", SEEN_W, "warship", REPORT.format("warship")),
    ("Search the glider near coral reef", M2P1, "glider", EXPLORE.format("left", "glider")),
    ("Search the glider near coral reef", PLAINS, "glider", EXPLORE.format("left", "glider")),
    ("find the underwater glider close to the reef", PLAINS, "glider", EXPLORE.format("left", "glider")),
    ("Survey the glider", SEEN_G, "glider", REPORT.format("glider")),
    ("find the underwater glider", WRECK_RIGHT, "glider", EXPLORE.format("right", "glider")),
    ("locate the AUV glider", SEEN_G, "glider", REPORT.format("glider")),
    ("inspect the ocean glider", SEEN_G, "glider", REPORT.format("glider")),
    ("look for the sea glider next to the wreck", WRECK_RIGHT, "glider", EXPLORE.format("right", "glider")),
    ("check on the robotic glider", SEEN_G, "glider", REPORT.format("glider")),
    ("photograph the gliders", SEEN_G, "glider", REPORT.format("glider")),
    ("look for coral", PLAINS, "coral_reef", EXPLORE.format("left", "coral_reef")),
    ("Search the coral reef", PLAINS, "coral_reef", EXPLORE.format("left", "coral_reef")),
    ("survey the reef", SEEN_R, "coral_reef", REPORT.format("coral_reef")),
    ("find some corals", PLAINS, "coral_reef", EXPLORE.format("left", "coral_reef")),
    ("inspect the coral colony", SEEN_R, "coral_reef", REPORT.format("coral_reef")),
    ("photograph the reef system", SEEN_R, "coral_reef", REPORT.format("coral_reef")),
    ("explore the coral garden", PLAINS, "coral_reef", EXPLORE.format("left", "coral_reef")),
    ("report the reef beside the shipwreck", WRECK_RIGHT, "coral_reef", EXPLORE.format("right", "coral_reef")),
    ("look for the living reef", SEEN_R, "coral_reef", REPORT.format("coral_reef")),
    ("find the submarine", PLAINS, None, ""),
    ("bake a cake", PLAINS, None, ""),
    ("find my keys", PLAINS, None, ""),
    ("Find the lighthouse", PLAINS, None, ""),
    ("survey the kelp forest", PLAINS, None, ""),
    ("fly to the moon", PLAINS, None, ""),
    ("look for the whale", PLAINS, None, ""),
    ("inspect the oil rig", PLAINS, None, ""),
    ("find the pizza", PLAINS, None, ""),
    ("photograph a scuba diver", PLAINS, None, ""),
    ("search the jellyfish swarm", PLAINS, None, ""),
    ("what time is it", PLAINS, None, ""),
]

# Paraphrases whose words are in no name or synonym of the knowledge file: reported apart, as a harder set.
HARD = [
    ("inspect the derelict hulk", SEEN_W, "warship", REPORT.format("warship")),
    ("survey the sunken aircraft carrier", SEEN_W, "warship", REPORT.format("warship")),
    ("locate the sunken man-of-war", SEEN_W, "warship", REPORT.format("warship")),
    ("find the autonomous drifter", SEEN_G, "glider", REPORT.format("glider")),
    ("find the marine robot", SEEN_G, "glider", REPORT.format("glider")),
    ("find the sea drone", SEEN_G, "glider", REPORT.format("glider")),
    ("find the underwater vehicle", SEEN_G, "glider", REPORT.format("glider")),
    ("look for the atoll", SEEN_R, "coral_reef", REPORT.format("coral_reef")),
]

MISSION1 = [
    Scene(),
    Scene((), (Land("dark rocky hill", "left"), Land("narrow canyon", "front"))),
    Scene(),
    Scene((), (Land("bright plain", "right"), Land("narrow canyon", "back"))),
    SEEN_W,
    Scene((Obs("warship", "close"),)),
]
MISSION2 = [M2P1, Scene((), (Land("bright plain", "front"), Land("dark rocky hill", "back")))]


def keyword_baseline(knowledge, command: str) -> str | None:
    """A lookup table: the first target whose label or synonym occurs in the command as a substring."""
    text = command.lower()
    for t in knowledge.targets:
        if any(name.lower() in text for name in (t.label, *t.synonyms)):
            return t.name
    return None


def evaluate(planner: EmbeddedPlanner, grounder: Grounder, session: PlanningSession, cases, verbose: bool):
    right_target = right_goal = planned = 0
    for command, scene, target, goal in cases:
        try:
            got = grounder.ground(command).target
        except UngroundableCommand:
            got = None
        right_target += got == target
        if target is None:
            right_goal += got is None
            continue
        h = planner.plan(command, scene, SemanticMap().update(scene)) if got else None
        ok = h is not None and h.s_goal == goal
        right_goal += ok
        if h is not None:
            planned += bool(session.solve(h.task).steps)
        if verbose and (got != target or not ok):
            print(f"  MISS {command!r}: target {got} (want {target}), goal {h.s_goal if h else None!r} (want {goal!r})")
    return right_target, right_goal, planned


def latency(planner: EmbeddedPlanner, repeats: int, static: dict):
    """Seconds per plan() call; `static` is the embedding cache as the planner's constructor left it."""
    first, later = [], []
    for _ in range(repeats):
        for command, scene, target, _ in CASES:
            if target is None:
                continue
            # a new command: its grounding and the scene's descriptors are encoded in its first phase
            planner.grounder._cache.clear()
            planner.encoder._cache.clear()
            planner.encoder._cache.update(static)
            t0 = time.perf_counter()
            planner.plan(command, scene, SemanticMap().update(scene))
            first.append(time.perf_counter() - t0)
        for command, phases in (
            ("Search the aborted warship", MISSION1),
            ("Search the glider near coral reef", MISSION2),
        ):
            m, explored = SemanticMap(), []
            for i, scene in enumerate(phases):
                m = m.update(scene, explored=explored)  # M_t: the areas searched last phase, this phase's scene
                t0 = time.perf_counter()
                h = planner.plan(command, scene, m)
                if i:
                    later.append(time.perf_counter() - t0)
                explored = [h.area] if h.task.s_goal[0].predicate == "explored" else []
    return first, later


def trace(planner: EmbeddedPlanner, session: PlanningSession) -> None:
    """Each phase of the two missions: the heuristic and the task planner's plan for it."""
    for command, phases in (("Search the aborted warship", MISSION1), ("Search the glider near coral reef", MISSION2)):
        print(f"mission {command!r}:")
        m, explored = SemanticMap(), []
        for scene in phases:
            m = m.update(scene, explored=explored)
            h = planner.plan(command, scene, m)
            print(f"  phase {m.phase}: {h.text}\n           {h.s_init} -> {h.s_goal}: {session.solve(h.task)}")
            explored = [h.area] if h.task.s_goal[0].predicate == "explored" else []


def stats(samples: list[float]) -> str:
    ms = sorted(s * 1000 for s in samples)
    p95 = ms[min(len(ms) - 1, int(0.95 * len(ms)))]
    return f"median {statistics.median(ms):6.1f} ms  p95 {p95:6.1f} ms  max {ms[-1]:6.1f} ms  (n={len(ms)})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="latency repetitions of the whole command set")
    parser.add_argument("--fuzz", type=int, default=0, help="hypothesis examples per fuzzing property (0: skip)")
    parser.add_argument(
        "--threads", type=int, default=LLMConfig.threads, help="CPU threads of the model (0: torch's default)"
    )
    parser.add_argument("--verbose", action="store_true", help="print every miss")
    args = parser.parse_args()

    problem, knowledge, config = default_problem(), load_knowledge(), LLMConfig(threads=args.threads)
    t0 = time.perf_counter()
    planner = EmbeddedPlanner(problem, knowledge, config)
    planner.encoder.wait()
    static = dict(planner.encoder._cache)  # names, hints, landscape kinds: embedded once at start
    print(
        f"model load: {planner.load_s:.2f} s (planner ready after {time.perf_counter() - t0:.2f} s), "
        f"{args.threads or 'default'} CPU threads in its worker process, load average {os.getloadavg()[0]:.2f}"
    )
    session = PlanningSession(problem)
    known = sum(1 for c in CASES if c[2] is not None)
    print(f"commands: {len(CASES)} ({known} with a target, {len(CASES) - known} unknown targets)")
    tgt, goal, planned = evaluate(planner, planner.grounder, session, CASES, args.verbose)
    base = sum(keyword_baseline(knowledge, c) == t for c, _, t, _ in CASES)
    print(
        f"embedded target accuracy: {tgt}/{len(CASES)} = {tgt / len(CASES):.1%}  "
        f"(keyword baseline, same run: {base}/{len(CASES)} = {base / len(CASES):.1%})"
    )
    print(
        f"embedded goal accuracy:   {goal}/{len(CASES)} = {goal / len(CASES):.1%}  "
        f"(every grounded task planned: {planned}/{known})"
    )
    hard, hard_goal, _ = evaluate(planner, planner.grounder, session, HARD, args.verbose)
    hard_base = sum(keyword_baseline(knowledge, c) == t for c, _, t, _ in HARD)
    print(
        f"hard paraphrases (no word in the knowledge file's names): target {hard}/{len(HARD)}, goal "
        f"{hard_goal}/{len(HARD)} (keyword baseline: {hard_base}/{len(HARD)})"
    )
    print(f"threshold sweep (configured {config.ground_threshold}):")
    for threshold in (0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75):
        g = Grounder(planner.encoder, knowledge, threshold)
        ok = _targets_right(g)
        print(f"  {threshold:.2f}: target accuracy {ok}/{len(CASES)} = {ok / len(CASES):.1%}")
    trace(planner, session)
    first, later = latency(planner, args.repeats, static)
    print(f"latency, first phase of a command (grounding included): {stats(first)}")
    print(f"latency, later phases of a mission (same command):      {stats(later)}")
    session.close()
    if args.fuzz:
        env = dict(os.environ, OCEANPLAN_FUZZ_EXAMPLES=str(args.fuzz))
        cmd = [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "--hypothesis-show-statistics",
            str(ROOT / "tests" / "llm" / "test_fuzz_parsing.py"),
        ]
        t1 = time.perf_counter()
        out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
        lines = [
            ln for ln in out.stdout.splitlines() if "passing" in ln or "test_" in ln or "passed" in ln or "failed" in ln
        ]
        print(f"fuzzing ({args.fuzz} answers per property, {time.perf_counter() - t1:.1f} s):")
        print("\n".join(f"  {ln.strip()}" for ln in lines))


def _targets_right(grounder: Grounder) -> int:
    right = 0
    for command, _, target, _ in CASES:
        try:
            right += grounder.ground(command).target == target
        except UngroundableCommand:
            right += target is None
    return right


if __name__ == "__main__":
    main()
