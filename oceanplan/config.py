"""The configuration file: TOML, one frozen dataclass per section, unknown keys and bad values rejected.

    [planner]
    engine = "pyperplan"     # a name from oceanplan.task.engines.ENGINES
    htn = true               # false plans flat

    [llm.remote]             # a table inside a section: a dataclass field of that section
    base_url = "http://127.0.0.1:8000/v1"

Every number key declares its range in its field's metadata (`at_least`, `positive`, `probability`, `within`,
`between`), chosen from how the code uses it; the loader refuses a value outside it, and NaN or infinity for
any float key, naming the file, section, key, value and what was expected.

This module is the bottom layer: it imports no backend. A name that picks a backend (an engine, an LLM or
perception backend, a search strategy) is checked by that backend's registry when asked, which the
mission does at start-up (`oceanplan.mission.__main__`), so the registries can import their sections.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, get_args, get_origin, get_type_hints

from oceanplan.errors import InputError

SEED_MAX = 2**32 - 1
"""The largest `[llm] seed`: numpy's seed range, as for world seeds (`sim.seeds`, not imported here: the
config loads without the simulator)."""


@dataclass(frozen=True)
class Range:
    """The values a numeric key may take, in a field's metadata (`metadata={"range": Range(...)}`): from `lo`
    to `hi` (None: unbounded), each end included unless open. NaN and infinity are refused besides."""

    lo: float | None = None
    hi: float | None = None
    open_lo: bool = False
    open_hi: bool = False

    def __contains__(self, value: float) -> bool:
        above = self.lo is None or (value > self.lo if self.open_lo else value >= self.lo)
        return above and (self.hi is None or (value < self.hi if self.open_hi else value <= self.hi))

    def __str__(self) -> str:
        lo, hi = (f"{x:g}" if isinstance(x, float) else str(x) for x in (self.lo, self.hi))
        if self.hi is None:
            return f"{'>' if self.open_lo else '>='} {lo}"
        if self.lo is None:
            return f"{'<' if self.open_hi else '<='} {hi}"
        return f"in {'(' if self.open_lo else '['}{lo}, {hi}{')' if self.open_hi else ']'}"


def at_least(lo: float) -> dict[str, Range]:
    """A count or a threshold from `lo` up (an int `lo` for an int key)."""
    return {"range": Range(lo)}


def positive() -> dict[str, Range]:
    """A length, duration, rate or temperature: above 0."""
    return {"range": Range(0.0, open_lo=True)}


def probability() -> dict[str, Range]:
    """A probability that is never certain either way: in (0, 1)."""
    return {"range": Range(0.0, 1.0, open_lo=True, open_hi=True)}


def within(lo: float, hi: float) -> dict[str, Range]:
    """From `lo` to `hi`, both included."""
    return {"range": Range(lo, hi)}


def between(lo: float, hi: float) -> dict[str, Range]:
    """Strictly between `lo` and `hi`."""
    return {"range": Range(lo, hi, open_lo=True, open_hi=True)}


@dataclass(frozen=True)
class PlannerConfig:
    """The task planner."""

    engine: str = "pyperplan"
    """Engine name: pyperplan (default), pyperplan-opt, fast-downward, fast-downward-opt, aries."""
    htn: bool = True
    """Plan through the HTN methods (encoded to STRIPS, or solved natively by aries); false plans flat."""
    domain: str = ""
    """PDDL domain file; empty means the shipped AUV domain."""


@dataclass(frozen=True)
class RemoteConfig:
    """An OpenAI-compatible chat server of an openai backend: `[llm.remote]` and `[vlm.remote]`."""

    base_url: str = "http://127.0.0.1:8000/v1"
    """OpenAI-compatible server (vLLM, Ollama, llama.cpp server)."""
    model: str = "default"
    """Model name sent to that server."""
    api_key_env: str = "OPENAI_API_KEY"
    """Environment variable holding the API key; the key itself is never written to config or logs."""
    timeout_s: float = field(default=30.0, metadata=positive())
    """Seconds to wait for the connection and for each read (httpx's timeouts: a server that sends a byte now
    and then never meets them; `deadline_s` bounds the whole attempt)."""
    deadline_s: float = field(default=60.0, metadata=positive())
    """Wall-clock seconds one attempt may take, from the connect to the reply's last byte."""
    budget_s: float = field(default=120.0, metadata=positive())
    """Wall-clock seconds one completion may take over all its attempts and backoff delays: what a hung
    server costs a phase (or a VLM view) before the embedded fallback answers."""
    max_reply_bytes: int = field(default=256 * 1024, metadata=at_least(1))
    """Longest reply body read (a valid answer takes a few KB); a longer one stops the read and fails the
    attempt, which is not retried."""
    retries: int = field(default=3, metadata=at_least(0))
    """Retries after a timeout, a missed deadline, a connection error, 429 or 5xx, with exponential backoff,
    while `budget_s` lasts."""
    backoff_s: float = field(default=0.5, metadata=at_least(0.0))
    """First backoff delay in seconds; doubled on each retry."""
    reprompts: int = field(default=2, metadata=at_least(0))
    """Times an invalid answer is sent back with the error before falling back to the embedded backend."""
    max_failures: int = field(default=3, metadata=at_least(1))
    """Consecutive remote failures (a completion that failed after its retries, answers rejected after every
    re-prompt, for the planner a phase whose plan the mission found blocked by a violated precondition)
    after which the backend stays on its embedded fallback for the rest of the mission."""


@dataclass(frozen=True)
class LLMConfig:
    """The LLM planner: command + scene + semantic map -> plan heuristic -> s_init/s_goal."""

    backend: str = "embedded"
    """Backend name: embedded (offline sentence embeddings, default), openai, no-task-planner, no-llm."""
    knowledge: str = ""
    """Marine-knowledge XML file; empty means the shipped oceanplan/data/marine_knowledge.xml."""
    threads: int = field(default=1, metadata=within(0, 1024))
    """CPU threads of torch in the embedded model's worker process (0: torch's default). One thread keeps a
    phase under 50 ms when other processes load the cores; two are ~2x faster only on idle cores."""
    ground_threshold: float = field(default=0.55, metadata=within(-1.0, 1.0))
    """Least cosine similarity between the head noun of a command's object (or of its reference) and a target's
    names to ground it (`oceanplan.llm.grounding`)."""
    ground_margin: float = field(default=0.05, metadata=within(0.0, 1.0))
    """A head is refused when another target, or a non-target thing, matches it within this much of its best
    target: a near-tie is ambiguous, and a pilot is better asked than answered with the wrong object."""
    temperature: float = field(default=0.1, metadata=positive())
    """Softmax temperature of the no-task-planner ablation's sampled action sequences."""
    prior_temperature: float = field(default=0.05, metadata=positive())
    """Temperature turning the similarity of a map cell's classes (landscape kinds, depth trends) to the
    knowledge hints into prior weights exp((similarity - best) / temperature): lower trusts the hints more."""
    remote: RemoteConfig = field(default_factory=RemoteConfig)
    """The chat server of the openai backend (and of the openai proposer)."""
    proposer: str = field(default="embedded", metadata={"choices": ("embedded", "openai")})
    """Who orders the actions in the no-task-planner ablation: embedded (one action sampled per word of the
    heuristic: no planning) or openai (the chat model of [llm.remote]). `with_backend` sets openai for an openai
    config's ablation."""
    seed: int = field(default=0, metadata=within(0, SEED_MAX))
    """Seed of the ablation backends' random choices (no-llm directions, no-task-planner sequences); the
    experiments set it to each run's world seed."""

    def with_backend(self, backend: str) -> LLMConfig:
        """This config with `backend` in place of its own (an ablation, a `--backend` option). The
        no-task-planner ablation of an openai config keeps the chat model to order the actions, so that it
        differs from the full system by the missing task planner alone."""
        proposer = "openai" if backend == "no-task-planner" and self.backend == "openai" else self.proposer
        return dataclasses.replace(self, backend=backend, proposer=proposer)


@dataclass(frozen=True)
class VLMConfig:
    """Perception (the paper's VLM): camera frame -> objects with position categories + landscape descriptors."""

    backend: str = "embedded"
    """Backend name: embedded (OpenCV on pixels, default), oracle (simulator ground truth, ablations), openai."""
    references: str = ""
    """Folder of reference images; empty means the shipped oceanplan/perception/references."""
    fov_deg: float = field(default=80.0, metadata=between(0.0, 180.0))
    """Horizontal field of view of the camera (degrees): turns apparent sizes into the 'close' decision."""
    verifier: str = field(default="learnt", metadata={"choices": ("rules", "learnt")})
    """How the embedded detector accepts a colour blob: learnt (the trained verifier in the references
    folder, verifier.pt, the default) or rules (the colour evidence reaching min_confidence, a warship's
    least size and fill: no weights, and the baseline in benchmarks/bench_perception.py)."""
    min_confidence: float = field(default=0.4, metadata=within(0.0, 1.0))
    """With verifier = rules, detections below this colour evidence are dropped."""
    min_area: float = field(default=0.001, metadata=within(0.0, 1.0))
    """Least object area as a fraction of the frame (and at least 3 pixels); smaller specks are not reported."""
    remote: RemoteConfig = field(default_factory=partial(RemoteConfig, reprompts=1))
    """The vision chat server of the openai backend (re-prompted once by default, not twice)."""
    image_size: int = field(default=128, metadata=at_least(1))
    """Edge (pixels) of the frame and reference images sent to the model."""


@dataclass(frozen=True)
class ReplanConfig:
    """Thresholds of the holistic replanner (oceanplan/replan)."""

    speed_drop_ratio: float = field(default=0.5, metadata=between(0.0, 1.0))
    """Flag 2 when the speed over ground stays below this fraction of the commanded speed ..."""
    speed_drop_sustain_s: float = field(default=3.0, metadata=at_least(0.0))
    """... for at least this long (a turn or a wave does not count)."""
    lateral_accel_mps2: float = field(default=1.0, metadata=positive())
    """Flag 3 when the lateral acceleration not explained by gravity or the turn exceeds this."""
    impact_decel_mps2: float = field(default=2.0, metadata=positive())
    """Flag 3 (a collision, not a thruster failure) when the vehicle decelerates along its hull faster."""
    obstacle_range_m: float = field(default=6.0, metadata=at_least(0.0))
    """Flag 3 when the forward laser sees something closer than this (except the target on approach)."""


@dataclass(frozen=True)
class MotionConfig:
    """The motion planner's executors (oceanplan/motion)."""

    policy: str = ""
    """navigate policy: a saved .pt file, empty for the shipped DQN, or "scripted" for the laser fallback."""
    navigate_distance_m: float = field(default=36.0, metadata=positive())
    """Dead-reckoned distance along the area's direction at which navigate has reached it (a course length)."""
    navigate_max_steps: int = field(default=30, metadata=at_least(1))
    """Control inputs navigate may spend (the paper's limit of 30)."""
    survey_altitude_m: float = field(default=0.0, metadata=at_least(0.0))
    """Altitude (m) navigate holds above the seabed (DVL), as survey AUVs fly, never shallower than the launch
    depth: from a fixed depth a canyon floor lies near the visibility limit, seen in a narrow footprint and
    with half the detection chance. 0 (the default, as the paper's vehicle): hold the launch depth; 12 m
    did not find more wrecks on development worlds (docs/results.md) and lost Mission 2's seeds."""
    survey_max_dive_m: float = field(default=8.0, metadata=at_least(0.0))
    """How far below the launch depth the survey altitude may take the vehicle: a canyon's wall must stay
    low enough to climb over once the forward laser sees it (20 m out, climbing at 20 degrees)."""
    sense_views: int = field(default=8, metadata=at_least(1))
    """Camera frames in the sense sweep, evenly around the vehicle."""
    seabed_pitch_deg: float = field(default=-60.0, metadata=within(-90.0, 0.0))
    """Camera pitch (deg, negative: down) of each sense view's second, seabed frame: a level view a few metres
    above the seabed is mostly water, so perception describes the landscapes from this one."""
    detect_size: int = field(default=128, metadata=at_least(1))
    """Edge (pixels) of the frames sense and approach hand to the detector."""
    approach_step_s: float = field(default=1.0, metadata=positive())
    """Seconds each approach control is held between detections."""
    approach_max_steps: int = field(default=120, metadata=at_least(1))
    """Control cycles approach may spend before FAILURE."""
    approach_search_steps: int = field(default=3, metadata=at_least(1))
    """Looks around in a row (a camera sweep and a quarter turn each) without seeing the target before FAILURE."""
    approach_stop_m: float = field(default=3.0, metadata=positive())
    """Forward-laser range under which approach stops advancing."""
    photos: int = field(default=3, metadata=at_least(1))
    """Photos capture takes of the target."""
    photo_size: int = field(default=256, metadata=at_least(1))
    """Edge (pixels) of those photos."""
    correction_s: float = field(default=2.0, metadata=positive())
    """Seconds a flag-3 corrective control is held."""
    dr_step_s: float = field(default=0.5, metadata=positive())
    """Seconds between dead-reckoning updates while a control is held."""


@dataclass(frozen=True)
class MissionConfig:
    """The end-to-end mission (oceanplan/mission)."""

    max_phases: int = field(default=1000, metadata=at_least(1))
    """LLM phases (heuristic → plan → execution) before the mission gives up: a guard against phases
    that take no time. A pattern's legs between near waypoints take about 15 s, so 2 h can hold ~500
    phases; the simulated-time budget must end a mission first."""
    max_sim_time_s: float = field(default=7200.0, metadata=positive())
    """Simulated seconds before the mission gives up (its battery: two hours)."""
    video_frames: int = field(default=400, metadata=at_least(0))
    """At most this many forward-camera frames go into the mission video (0: no video)."""
    video: str = field(default="mp4", metadata={"choices": ("mp4", "webm", "gif")})
    """The mission video's format: mp4 (H.264, camera.mp4) or webm (VP9, camera.webm), which browsers and
    report.html play, or gif (camera.gif, some ten times larger)."""
    torch_threads: int = field(default=1, metadata=within(0, 1024))
    """CPU threads of torch in the mission's process: the navigate policy and the detection verifier (0:
    torch's default). Their batches of one gain nothing from more; one leaves the other core to the
    language model's worker, and to the other runs of an experiment."""


@dataclass(frozen=True)
class SearchConfig:
    """Where to look when the target is not in view (oceanplan/search, over the belief map oceanplan/map)."""

    strategy: str = "belief"
    """belief (the map's places, most target probability per unit of travel time, default), lawnmower,
    expanding-square, oracle (straight to the true target: the lower bound) or random (the no-LLM ablation's)."""
    prior: str = field(default="knowledge", metadata={"choices": ("knowledge", "uniform")})
    """knowledge: the language model scores each cell's landscape and depth belief against the knowledge hints;
    uniform: every cell alike (the same map with no knowledge)."""
    cell_m: float = field(default=5.0, metadata=positive())
    """Edge of a belief-map cell (m)."""
    pd: float = field(default=0.8, metadata=probability())
    """Probability that one look at a cell holding the target detects it."""
    candidates: int = field(default=6, metadata=at_least(1))
    """Places offered to the LLM planner each phase (PDDL area objects of that phase)."""
    switch_ratio: float = field(default=1.3, metadata=at_least(1.0))
    """A new place replaces the one being searched only when it is worth this many times more: no dithering
    between two far places as their scores change."""
    box_m: float = field(default=0.0, metadata=at_least(0.0))
    """Side of the lawnmower's box around the start (m); 0: the box its track can cover in the time budget."""
    lane_m: float = field(default=0.0, metadata=at_least(0.0))
    """Lawnmower lane and expanding-square leg spacing (m); 0: the widest swath the sensors sweep at the start."""
    multibeam: bool = False
    """Ping the downward multibeam once a second and fold it into the map (soundings, the swath searched,
    contacts), whatever the strategy; false (the default, as the paper's vehicle): cameras, depth and DVL."""
    sonar_pd: float = field(default=0.5, metadata=probability())
    """P(the target makes a sonar contact | the swath covered it), for targets whose knowledge entry gives
    no `sonar_pd` of their own."""
    contact_false_rate: float = field(default=4e-4, metadata=probability())
    """P(a contact | no target) per 5 m spot the swath covered: the seabed's own false contacts, 4.3e-4 on
    development worlds (`python benchmarks/bench_sonar.py`). A confirmed contact multiplies its spot's
    probability by sonar_pd / this: a strong lead until a camera looks."""
    contact_m: float = field(default=1.5, metadata=positive())
    """A sonar return this far above the local seabed is something standing on it (a contact)."""


@dataclass(frozen=True)
class Config:
    """The whole configuration; every section has working offline defaults."""

    planner: PlannerConfig = field(default_factory=PlannerConfig)
    llm: LLMConfig = field(default_factory=LLMConfig)
    vlm: VLMConfig = field(default_factory=VLMConfig)
    replan: ReplanConfig = field(default_factory=ReplanConfig)
    motion: MotionConfig = field(default_factory=MotionConfig)
    mission: MissionConfig = field(default_factory=MissionConfig)
    search: SearchConfig = field(default_factory=SearchConfig)

    def digest(self) -> str:
        """A short stable hash of the effective configuration, recorded with every result."""
        text = json.dumps(dataclasses.asdict(self), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:12]


def _check_value(where: str, key: str, value: Any, kind: Any, spec: dataclasses.Field) -> Any:
    """`value` of the key `key` as its field declares it: its type (each element's, for a tuple), its choices,
    and a number's range (a float finite besides); anything else is an InputError naming the key."""
    if kind is tuple or get_origin(kind) is tuple:
        if isinstance(value, list):
            value = tuple(value)
        if not isinstance(value, tuple):
            raise InputError(f"{key} must be a list, got {value!r}", where=where)
        element = next(iter(get_args(kind)), None)  # tuple[X, ...]: every element an X
        if element is None:
            return value
        return tuple(_check_value(where, f"{key}[{i}]", v, element, spec) for i, v in enumerate(value))
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value) if abs(value) < 2**1023 else math.inf  # refused below, as infinity is
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise InputError(f"{key} must be a {kind.__name__}, got {value!r}", where=where)
    allowed = spec.metadata.get("choices")
    if allowed is not None and value not in allowed:
        raise InputError(f"{key} = {value!r} is not one of: {', '.join(allowed)}", where=where)
    if kind in (int, float):
        bounds = spec.metadata.get("range")
        if (kind is float and not math.isfinite(value)) or (bounds is not None and value not in bounds):
            expected = ("an integer" if kind is int else "a finite number") + ("" if bounds is None else f" {bounds}")
            raise InputError(f"{key} must be {expected}, got {value!r}", where=where)
    return value


def _section(defaults: Any, data: Any, path: str, name: str = "") -> Any:
    """`defaults` (a section's dataclass) with the keys of `data` (its TOML table, `name`) checked and set;
    a table inside it starts from the section's own defaults for that table."""
    where = f"{path} [{name}]" if name else path
    if not isinstance(data, dict):
        raise InputError(f"expected a table of keys, got {data!r}", where=where)
    cls = type(defaults)
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    tables = [key for key in fields if dataclasses.is_dataclass(hints[key])]
    home = {f.name: table for table in tables for f in dataclasses.fields(hints[table])}
    values = {}
    for key, value in data.items():
        if key not in fields:
            if name and key in home:  # a file written before the key moved into a table must not be half read
                raise InputError(f"key {key!r} has moved to the [{name}.{home[key]}] table", where=where)
            raise InputError(f"unknown key {key!r}; expected one of: {', '.join(fields)}", where=where)
        if key in tables:
            values[key] = _section(getattr(defaults, key), value, path, f"{name}.{key}" if name else key)
        else:
            values[key] = _check_value(where, key, value, hints[key], fields[key])
    return dataclasses.replace(defaults, **values)


MAX_CONFIG_BYTES = 1_000_000
"""The largest config file read (a full one takes a few KB): a bigger one is refused unread."""


def _read_toml(path: Path) -> Any:
    """The decoded TOML of `path`; a missing, unreadable, oversized, binary or malformed file is an InputError."""
    try:
        with path.open("rb") as stream:
            raw = stream.read(MAX_CONFIG_BYTES + 1)
    except FileNotFoundError:
        raise InputError("no such config file", where=str(path)) from None
    except IsADirectoryError:
        raise InputError("is a folder; expected a TOML config file", where=str(path)) from None
    except OSError as exc:
        raise InputError(f"cannot read the config file: {exc.strerror or exc}", where=str(path)) from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise InputError(f"larger than {MAX_CONFIG_BYTES} bytes; expected a TOML config file", where=str(path))
    try:
        return tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.start}); expected a TOML config file", where=str(path)) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML: {exc}", where=str(path)) from None
    except RecursionError:
        raise InputError("not valid TOML: nested too deeply", where=str(path)) from None


def load_config(path: Path | str | None) -> Config:
    """Read a TOML config; `None` gives the defaults. Errors name the file, section and key."""
    if path is None:
        return Config()
    return _section(Config(), _read_toml(Path(path)), str(path))


def check_config(config: Config, source: str = "config") -> Config:
    """A Config built in code (the experiments' overrides) checked as a file's keys are: a value out of
    range or NaN is refused before a mission opens anything. Errors name `source` and the section."""
    return _section(Config(), dataclasses.asdict(config), source)
