"""The configuration file: TOML, one frozen dataclass per section, unknown keys and bad values rejected.

    [planner]
    engine = "pyperplan"     # a name from oceanplan.task.engines.ENGINES
    htn = false

    [llm.remote]             # a table inside a section: a dataclass field of that section
    base_url = "http://127.0.0.1:8000/v1"

This module is the bottom layer: it imports no backend. A name that picks a backend (an engine, an LLM or
perception backend, a search strategy) is checked by that backend's registry when asked, which the
mission does at start-up (`oceanplan.mission.__main__`), so the registries can import their sections.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import tomllib
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, get_type_hints

from oceanplan.errors import InputError


@dataclass(frozen=True)
class PlannerConfig:
    """The task planner."""

    engine: str = "pyperplan"
    """Engine name: pyperplan (default), pyperplan-opt, fast-downward, fast-downward-opt, aries."""
    htn: bool = False
    """Plan through the HTN methods (encoded to STRIPS, or solved natively by aries) instead of flat."""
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
    timeout_s: float = 30.0
    """Seconds to wait for one chat completion."""
    retries: int = 3
    """Retries after a timeout, connection error or 5xx, with exponential backoff."""
    backoff_s: float = 0.5
    """First backoff delay in seconds; doubled on each retry."""
    reprompts: int = 2
    """Times an invalid answer is sent back with the error before falling back to the embedded backend."""


@dataclass(frozen=True)
class LLMConfig:
    """The LLM planner: command + scene + semantic map -> plan heuristic -> s_init/s_goal."""

    backend: str = "embedded"
    """Backend name: embedded (offline sentence embeddings, default), openai, no-task-planner, no-llm."""
    knowledge: str = ""
    """Marine-knowledge XML file; empty means the shipped oceanplan/data/marine_knowledge.xml."""
    threads: int = 1
    """CPU threads of torch in the embedded model's worker process (0: torch's default). One thread keeps a
    phase under 50 ms when other processes load the cores; two are ~2x faster only on idle cores."""
    ground_threshold: float = 0.55
    """Least cosine similarity between a command's words and a target's names to ground it."""
    temperature: float = 0.1
    """Softmax temperature of the no-task-planner ablation's sampled action sequences."""
    prior_temperature: float = 0.05
    """Temperature turning the similarity of a map cell's classes (landscape kinds, depth trends) to the
    knowledge hints into prior weights exp((similarity - best) / temperature): lower trusts the hints more."""
    remote: RemoteConfig = field(default_factory=RemoteConfig)
    """The chat server of the openai backend (and of the openai proposer)."""
    proposer: str = field(default="embedded", metadata={"choices": ("embedded", "openai")})
    """Who orders the actions in the no-task-planner ablation: embedded (sampled) or openai (the chat model)."""
    seed: int = 0
    """Seed of the ablation backends' random choices (no-llm directions, no-task-planner sequences); the
    experiments set it to each run's world seed."""


@dataclass(frozen=True)
class VLMConfig:
    """Perception (the paper's VLM): camera frame -> objects with position categories + landscape descriptors."""

    backend: str = "embedded"
    """Backend name: embedded (OpenCV on pixels, default), oracle (simulator ground truth, ablations), openai."""
    references: str = ""
    """Folder of reference images; empty means the shipped oceanplan/perception/references."""
    fov_deg: float = 80.0
    """Horizontal field of view of the camera (degrees): turns apparent sizes into the 'close' decision."""
    verifier: str = field(default="learnt", metadata={"choices": ("rules", "learnt")})
    """How the embedded detector accepts a colour blob: learnt (the trained verifier in the references
    folder, verifier.pt, the default) or rules (the colour evidence reaching min_confidence, a warship's
    least size and fill: no weights, and the baseline in benchmarks/bench_perception.py)."""
    min_confidence: float = 0.4
    """With verifier = rules, detections below this colour evidence are dropped."""
    min_area: float = 0.001
    """Least object area as a fraction of the frame (and at least 3 pixels); smaller specks are not reported."""
    remote: RemoteConfig = field(default_factory=partial(RemoteConfig, reprompts=1))
    """The vision chat server of the openai backend (re-prompted once by default, not twice)."""
    image_size: int = 128
    """Edge (pixels) of the frame and reference images sent to the model."""


@dataclass(frozen=True)
class ReplanConfig:
    """Thresholds of the holistic replanner (oceanplan/replan)."""

    speed_drop_ratio: float = 0.5
    """Flag 2 when the speed over ground stays below this fraction of the commanded speed ..."""
    speed_drop_sustain_s: float = 3.0
    """... for at least this long (a turn or a wave does not count)."""
    lateral_accel_mps2: float = 1.0
    """Flag 3 when the lateral acceleration not explained by gravity or the turn exceeds this."""
    impact_decel_mps2: float = 2.0
    """Flag 3 (a collision, not a thruster failure) when the vehicle decelerates along its hull faster."""
    obstacle_range_m: float = 6.0
    """Flag 3 when the forward laser sees something closer than this (except the target on approach)."""


@dataclass(frozen=True)
class MotionConfig:
    """The motion planner's executors (oceanplan/motion)."""

    policy: str = ""
    """navigate policy: a saved .pt file, empty for the shipped DQN, or "scripted" for the laser fallback."""
    navigate_distance_m: float = 36.0
    """Dead-reckoned distance along the area's direction at which navigate has reached it (a course length)."""
    navigate_max_steps: int = 30
    """Control inputs navigate may spend (the paper's limit of 30)."""
    sense_views: int = 8
    """Camera frames in the sense sweep, evenly around the vehicle."""
    seabed_pitch_deg: float = -60.0
    """Camera pitch (deg, negative: down) of each sense view's second, seabed frame: a level view a few metres
    above the seabed is mostly water, so perception describes the landscapes from this one."""
    detect_size: int = 128
    """Edge (pixels) of the frames sense and approach hand to the detector."""
    approach_step_s: float = 1.0
    """Seconds each approach control is held between detections."""
    approach_max_steps: int = 120
    """Control cycles approach may spend before FAILURE."""
    approach_search_steps: int = 3
    """Looks around in a row (a camera sweep and a quarter turn each) without seeing the target before FAILURE."""
    approach_stop_m: float = 3.0
    """Forward-laser range under which approach stops advancing."""
    photos: int = 3
    """Photos capture takes of the target."""
    photo_size: int = 256
    """Edge (pixels) of those photos."""
    correction_s: float = 2.0
    """Seconds a flag-3 corrective control is held."""
    dr_step_s: float = 0.5
    """Seconds between dead-reckoning updates while a control is held."""


@dataclass(frozen=True)
class MissionConfig:
    """The end-to-end mission (oceanplan/mission)."""

    max_phases: int = 1000
    """LLM phases (heuristic → plan → execution) before the mission gives up: a guard against phases
    that take no time. A pattern's legs between near waypoints take about 15 s, so 2 h can hold ~500
    phases; the simulated-time budget must end a mission first."""
    max_sim_time_s: float = 7200.0
    """Simulated seconds before the mission gives up (its battery: two hours)."""
    video_frames: int = 400
    """At most this many forward-camera frames go into the mission video (0: no video)."""
    torch_threads: int = 1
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
    cell_m: float = 5.0
    """Edge of a belief-map cell (m)."""
    pd: float = 0.8
    """Probability that one look at a cell holding the target detects it."""
    candidates: int = 6
    """Places offered to the LLM planner each phase (PDDL area objects of that phase)."""
    switch_ratio: float = 1.3
    """A new place replaces the one being searched only when it is worth this many times more: no dithering
    between two far places as their scores change."""
    box_m: float = 0.0
    """Side of the lawnmower's box around the start (m); 0: the box its track can cover in the time budget."""
    lane_m: float = 0.0
    """Lawnmower lane and expanding-square leg spacing (m); 0: the widest swath the sensors sweep at the start."""
    multibeam: bool = False
    """Ping the downward multibeam once a second and fold it into the map (soundings, the swath searched,
    contacts), whatever the strategy; false (the default, as the paper's vehicle): cameras, depth and DVL."""
    sonar_pd: float = 0.5
    """P(the target makes a sonar contact | the swath covered it), for targets whose knowledge entry gives
    no `sonar_pd` of their own."""
    contact_false_rate: float = 4e-4
    """P(a contact | no target) per 5 m spot the swath covered: the seabed's own false contacts, 4.3e-4 on
    development worlds (`python benchmarks/bench_sonar.py`). A confirmed contact multiplies its spot's
    probability by sonar_pd / this: a strong lead until a camera looks."""
    contact_m: float = 1.5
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


def _check_value(where: str, key: str, value: Any, kind: type, spec: dataclasses.Field) -> Any:
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    if kind is tuple and isinstance(value, list):
        value = tuple(value)
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise InputError(f"{key} must be a {kind.__name__}, got {value!r}", where=where)
    allowed = spec.metadata.get("choices")
    if allowed is not None and value not in allowed:
        raise InputError(f"{key} = {value!r} is not one of: {', '.join(allowed)}", where=where)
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


def load_config(path: Path | str | None) -> Config:
    """Read a TOML config; `None` gives the defaults. Errors name the file, section and key."""
    if path is None:
        return Config()
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise InputError("no such config file", where=str(path)) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML: {exc}", where=str(path)) from None
    return _section(Config(), data, str(path))
