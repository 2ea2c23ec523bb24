"""The live console view: phases, heuristic, s_init/s_goal, plan, current action and flags, with a
progress bar over the phase budget (on stderr, so `--json` output stays clean)."""

from __future__ import annotations

import sys

from tqdm import tqdm


class Console:
    def __init__(self, stream=sys.stderr) -> None:
        self.stream = stream
        self.bar: tqdm | None = None

    def _print(self, text: str) -> None:
        if self.bar is not None:
            self.bar.write(text, file=self.stream)
        else:
            print(text, file=self.stream)

    def event(self, event: dict) -> None:
        kind, t = event["kind"], event["sim_time_s"]
        if kind == "mission":
            self._print(f"mission  {event['command']!r} on {event['scenario']} (seed {event['seed']})")
            self.bar = tqdm(total=None, unit=" phase", file=self.stream, leave=False, dynamic_ncols=True)
        elif kind == "phase":
            self._print(f"\n[{t:7.1f} s] phase {event['phase']}: {event['heuristic']}")
            self._print(f"            s_init = {event['s_init'] or '()'}\n            s_goal = {event['s_goal']}")
            if self.bar is not None:
                self.bar.update(1)
                self.bar.set_postfix_str(f"sim {t:.0f} s")
        elif kind == "goal":
            self._print(f"\n[{t:7.1f} s] goal: {event['goal']!r} ({event['why']})")
        elif kind == "goal_reported":
            self._print(f"[{t:7.1f} s] goal reported: {event['goal']!r}, {event['open']} open")
        elif kind == "outline" and "plan" in event:
            self._print(f"            outline: {event['goal']} → [{', '.join(event['methods'])}]")
        elif kind == "plan":
            cause = f" (re-solved: {event['cause']})" if event.get("cause") else ""
            self._print(f"            plan   = [{', '.join(event['plan'])}]{cause}")
        elif kind == "action":
            if self.bar is not None:
                self.bar.set_postfix_str(f"sim {t:.0f} s, {event['action']}")
        elif kind == "flag":
            self._print(
                f"[{t:7.1f} s] flag {event['flag']} ({event['cause']}): {event['detail']} → {event['handled_by']}"
            )
        elif kind == "end":
            self._print(f"[{t:7.1f} s] end: {'success' if event['success'] else event['cause']}")

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
