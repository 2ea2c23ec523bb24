"""report.html: a mission on one page for a person, from its events log, report.json and pictures.

The page shows the verdict and the headline figures, the trajectory over the top-down map, the belief
map, the camera video and the photos, a timeline of the phases (each with its heuristic, s_init/s_goal,
plans, actions and flags) and every figure of report.json. It is one file that needs nothing else:
pictures are embedded as data URIs (photos as downscaled JPEG), and so is a video up to EMBED_MAX bytes;
a larger one (a GIF) is linked as the file beside the page. It runs no script and loads nothing from
the network (its Content-Security-Policy forbids both), and every text is escaped (a command is a
user's text).
"""

from __future__ import annotations

import base64
import json
from pathlib import Path
from typing import Any

import cv2
import jinja2

from oceanplan.files import write_text
from oceanplan.mission.events import read_events

EMBED_MAX = 3_000_000
"""Bytes of the largest video embedded in the page; a larger one is linked beside it."""
VIDEOS = {"camera.mp4": "video/mp4", "camera.webm": "video/webm", "camera.gif": "image/gif"}
PICTURES = {"trajectory.png": "Trajectory over the top-down map (ground truth)", "map.png": "Belief map"}
PHOTO_EDGE = 256
"""Longest side (pixels) of a photo on the page."""
FLAG_COLOURS = {"0": "#2e7d32", "1": "#1565c0", "2": "#c62828", "": "#757575"}
"""A phase's colour by the flag that ended it (none: grey)."""
CORRECTION = "#ef6c00"
"""The colour of a flag-3 correction: a tick on the timeline strip."""


def write_page(folder: Path, report: dict) -> Path:
    """Write `folder`/report.html from the folder's events.jsonl and pictures and `report`; returns its path."""
    log = folder / "events.jsonl"
    events = read_events(log) if log.is_file() else []
    return write_text(folder / "report.html", render(report, events, folder))


def render(report: dict, events: list[dict], folder: Path) -> str:
    """The page's HTML for `report` (report.json's data), `events` (the log's) and the pictures in `folder`."""
    phases = _timeline(events)
    span = max([report.get("sim_time_s") or 0.0, *(p["end_s"] for p in phases)]) or 1.0
    return _TEMPLATE.render(
        report=report,
        headline=_headline(report, phases),
        figures=_figures(report),
        phases=phases,
        strip=_strip(phases, span),
        span=span,
        colours=FLAG_COLOURS,
        correction=CORRECTION,
        pictures={name: (caption, _data_uri(folder / name, "image/png")) for name, caption in PICTURES.items()},
        video=_video(folder),
        photos=[(p.relative_to(folder).as_posix(), _photo(p)) for p in sorted(folder.glob("photos/*.png"))],
    )


def _timeline(events: list[dict]) -> list[dict]:
    """The phases in order: each the fields of its phase event, its steps (the events up to the next phase,
    an action and its end as one), its end time and the flag that ended it. What happened before the first
    phase (the first sense sweep) is a phase numbered None."""
    phases: list[dict[str, Any]] = [{"phase": None, "sim_time_s": 0.0, "steps": []}]
    for event in events:
        kind, time_s = event["kind"], event["sim_time_s"]
        steps = phases[-1]["steps"]
        if kind == "phase":
            phases.append({**event, "steps": []})
        elif kind == "action_end":
            started = next((s for s in reversed(steps) if s["kind"] == "action" and s["text"] == event["action"]), None)
            if started is not None:
                started.update(status=event["status"], end_s=time_s)
        elif kind != "mission":
            flag, cause = (str(event["flag"]), event["cause"]) if kind == "flag" else ("", "")
            text = _step_text(event)
            steps.append({"kind": kind, "time_s": time_s, "text": text, "flag": flag, "cause": cause, "status": ""})
    if not phases[0]["steps"]:
        phases.pop(0)
    ends = [p["sim_time_s"] for p in phases[1:]] + ([events[-1]["sim_time_s"]] if phases else [])
    for phase, end in zip(phases, ends, strict=True):
        ending = [s for s in phase["steps"] if s["flag"] not in ("", "3")]
        phase.update(
            end_s=end,
            label=f"Phase {phase['phase']}" if phase["phase"] else "Start",
            anchor=f"phase-{phase['phase'] or 'start'}",
            ending=f"flag {ending[-1]['flag']} {ending[-1]['cause']}" if ending else "",
            colour=FLAG_COLOURS[ending[-1]["flag"] if ending else ""],
        )
    return phases


def _strip(phases: list[dict], span: float) -> list[dict]:
    """The timeline strip's bars (SVG units: 1000 across `span` seconds): a phase each, coloured by the flag
    that ended it, and a thin one at each flag-3 correction."""
    bars = []
    for p in phases:
        width = max(1000 * (p["end_s"] - p["sim_time_s"]) / span - 0.6, 0.8)
        title = f"{p['label']}: {p['sim_time_s']} to {p['end_s']} s"
        bars.append(
            {
                "x": 1000 * p["sim_time_s"] / span,
                "width": width,
                "colour": p["colour"],
                "title": title,
                "href": f"#{p['anchor']}",
            }
        )
        bars += [
            {"x": 1000 * s["time_s"] / span, "width": 1.5, "colour": CORRECTION, "title": s["text"], "href": None}
            for s in p["steps"]
            if s["flag"] == "3"
        ]
    return bars


def _step_text(event: dict) -> str:
    """One line of the timeline for an event other than a phase."""
    kind = event["kind"]
    if kind == "plan":
        cause = f" (re-solved after {event['cause']})" if event.get("cause") else ""
        return f"plan by {event.get('planner', '?')}{cause}: {' → '.join(event['plan']) or '()'}"
    if kind == "action":
        return str(event["action"])
    if kind == "flag":
        return f"flag {event['flag']} ({event['cause']}): {event['detail']} → {event['handled_by']}"
    if kind == "proposal":
        verdict = "valid" if event["valid"] else f"invalid: {event['reason']}"
        return f"proposal by {event['proposer']}: {event['plan']} ({verdict})"
    if kind == "end":
        return f"end: {'success' if event['success'] else event['cause']}, {event['detail']}"
    rest = {k: v for k, v in event.items() if k not in ("seq", "kind", "sim_time_s")}
    return f"{kind}: {rest['text'] if set(rest) == {'text'} else json.dumps(rest, ensure_ascii=False)}"


def _headline(report: dict, phases: list[dict]) -> list[tuple[str, str]]:
    """The few figures a person looks at first, as (label, text)."""
    if report.get("success"):
        verdict = "success"
    elif report.get("reported"):
        verdict = "reported, not verified against ground truth"
    else:
        verdict = f"ended: {report.get('end', '?')}"
    target = report.get("targets", {}).get(report.get("target"), {})
    replans = report.get("replans", {})
    return [
        ("result", verdict),
        ("sim time", f"{_number(report.get('sim_time_s'))} s of {_number(report.get('budget_s'))} s"),
        ("phases", str(sum(p["phase"] is not None for p in phases))),
        ("distance", f"{_number(report.get('distance_m'))} m"),
        ("energy", f"{_number(report.get('energy_wh'))} Wh"),
        ("collisions", _number(report.get("collisions"))),
        ("flags raised", " · ".join(f"{flag}: {n}" for flag, n in sorted(replans.items())) or "none"),
        ("target error", f"{_number(target.get('error_m'))} m"),
        ("wall time", f"{_number(report.get('wall_time_s'))} s"),
    ]


def _number(value: Any) -> str:
    return "–" if value is None else f"{value:g}" if isinstance(value, float) else str(value)


def _figures(report: dict) -> list[tuple[str, str]]:
    """Every value of report.json but its phases (the timeline shows them) by its dotted key, as JSON (a text as
    itself)."""
    rows: list[tuple[str, str]] = []

    def walk(value: Any, key: str) -> None:
        if isinstance(value, dict) and value:
            for k in sorted(value):
                walk(value[k], f"{key}.{k}" if key else str(k))
        elif isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
            for i, v in enumerate(value):
                walk(v, f"{key}[{i}]")
        else:
            rows.append((key, value if isinstance(value, str) else json.dumps(value, ensure_ascii=False)))

    walk({k: v for k, v in report.items() if k != "phases"}, "")
    return rows


def _data_uri(path: Path, mime: str) -> str | None:
    """`path` as a data URI, or None when the file is not there (a picture the run could not write)."""
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode()}" if path.is_file() else None


def _photo(path: Path) -> str | None:
    """A photo as a JPEG data URI, its longest side at most PHOTO_EDGE; None when it cannot be read."""
    image = cv2.imread(str(path))
    if image is None:
        return None
    scale = PHOTO_EDGE / max(image.shape[:2])
    if scale < 1:
        image = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
    ok, jpeg = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, 85])
    return f"data:image/jpeg;base64,{base64.b64encode(jpeg.tobytes()).decode()}" if ok else None


def _video(folder: Path) -> dict | None:
    """The camera video: its name, MIME type and source (a data URI, or its file name when too large)."""
    for name, mime in VIDEOS.items():
        path = folder / name
        if path.is_file():
            linked = path.stat().st_size > EMBED_MAX
            source = name if linked else _data_uri(path, mime)
            return {"name": name, "mime": mime, "src": source, "linked": linked, "image": mime.startswith("image/")}
    return None


_TEMPLATE = jinja2.Environment(
    autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True
).from_string(
    """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy"
 content="default-src 'none'; img-src data: 'self'; media-src data: 'self'; style-src 'unsafe-inline'">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>OceanPlan mission: {{ report.get("command", "") }}</title>
<style>
body { font: 15px/1.45 system-ui, sans-serif; margin: 0 auto; max-width: 1280px; padding: 1em 1.5em; }
body { color: #1c2430; } h1 { font-size: 1.5em; margin: .2em 0; }
h2 { font-size: 1.2em; margin: 1.4em 0 .5em; border-bottom: 1px solid #d0d7de; }
.sub { color: #57606a; } code, .mono { font-family: ui-monospace, monospace; font-size: .9em; }
.cards { display: flex; flex-wrap: wrap; gap: .6em; margin: 1em 0; }
.card { background: #f3f6f9; border-radius: 6px; padding: .4em .8em; min-width: 7em; }
.card b { display: block; font-size: 1.15em; } .card span { color: #57606a; font-size: .85em; }
.card.success b { color: #2e7d32; } .card.failure b { color: #c62828; }
.media { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; margin-bottom: 1em; }
figure { margin: 0; } figcaption { color: #57606a; font-size: .85em; }
.media img.map { width: 560px; max-width: 100%; border: 1px solid #d0d7de; }
.media.wide img.map { width: 720px; }
.camera { width: 288px; image-rendering: pixelated; border: 1px solid #d0d7de; }
.photos { display: flex; gap: .5em; flex-wrap: wrap; } .photos img { width: 200px; border: 1px solid #d0d7de; }
.missing { color: #c62828; }
svg.strip { width: 100%; height: 34px; display: block; }
.legend span { display: inline-block; margin-right: 1em; font-size: .85em; }
.legend i { display: inline-block; width: .9em; height: .9em; margin-right: .3em; vertical-align: -.1em; }
details.phase { border-left: 4px solid; margin: .25em 0; padding: .1em .6em; background: #fafbfc; }
details.phase > summary { cursor: pointer; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
summary .n { font-weight: 600; display: inline-block; min-width: 5.5em; }
summary .t { color: #57606a; display: inline-block; min-width: 9em; }
summary .flag { font-size: .85em; padding: 0 .4em; border-radius: 3px; color: #fff; margin-right: .5em; }
dl { display: grid; grid-template-columns: 6em 1fr; gap: .15em .8em; margin: .4em 0; } dt { color: #57606a; }
ol.steps { margin: .3em 0; padding-left: 1.6em; } ol.steps li { margin: .1em 0; }
li.flag { font-weight: 600; } li.plan { color: #0b5394; } .status-failure { color: #c62828; }
.figures { columns: 2 30em; column-gap: 2em; }
.figures div { break-inside: avoid; border-bottom: 1px solid #eaeef2; padding: .1em .3em; display: flex; gap: 1em; }
.figures div span:first-child { color: #57606a; flex: 0 0 16em; overflow-wrap: anywhere; }
.figures div span:last-child { overflow-wrap: anywhere; }
</style>
</head>
<body>
<h1>{{ report.get("command", "") }}</h1>
<div class="sub">scenario {{ report.get("scenario", "?") }}, seed {{ report.get("seed", "?") }};
 {{ report.get("end", "?") }}: {{ report.get("end_detail", "") }}</div>

<div class="cards">
{% for label, text in headline %}
<div class="card {{ ('success' if report.get('success') else 'failure') if loop.first else '' }}">
<b>{{ text }}</b><span>{{ label }}</span></div>
{% endfor %}
</div>

{% macro picture(name) %}
{% set caption, src = pictures[name] %}
<figure>
{% if src %}<img class="map" id="{{ name }}" src="{{ src }}" alt="{{ caption }}">
{% else %}<p class="missing">{{ name }} was not written</p>{% endif %}
<figcaption>{{ caption }} ({{ name }})</figcaption>
</figure>
{% endmacro %}
<div class="media">
{{ picture("trajectory.png") }}
<div>
<figure>
{% if not video %}<p class="sub">No camera video</p>
{% elif video.image %}<img class="camera" id="camera" src="{{ video.src }}" alt="forward camera">
{% else %}<video class="camera" id="camera" src="{{ video.src }}" controls loop muted autoplay playsinline></video>
{% endif %}
{% if video %}<figcaption>Forward camera ({{ video.name }}
{%- if video.linked %}, the file beside this page: too large to embed{% endif %})</figcaption>{% endif %}
</figure>
<h2>Photos</h2>
<div class="photos">
{% for name, src in photos %}
<figure>
{% if src %}<img src="{{ src }}" alt="{{ name }}">{% else %}<p class="missing">{{ name }} cannot be read</p>{% endif %}
<figcaption>{{ name }}</figcaption></figure>
{% else %}<p class="sub">No photos taken</p>
{% endfor %}
</div>
</div>
</div>
<div class="media wide">{{ picture("map.png") }}</div>

<h2>Timeline</h2>
<svg class="strip" viewBox="0 0 1000 34" preserveAspectRatio="none" role="img" aria-label="phases over sim time">
{% for bar in strip %}
{% if bar.href %}<a href="{{ bar.href }}">{% endif %}
<rect x="{{ bar.x }}" y="{{ 4 if bar.href else 0 }}" width="{{ bar.width }}" height="{{ 22 if bar.href else 34 }}"
 fill="{{ bar.colour }}"><title>{{ bar.title }}</title></rect>{% if bar.href %}</a>{% endif %}
{% endfor %}
</svg>
<div class="legend sub">0 to {{ span }} s of sim time; a phase's colour is the flag that ended it:
{% for flag, meaning in (("0", "done"), ("1", "re-assess"), ("2", "re-solve")) %}
<span><i style="background: {{ colours[flag] }}"></i>{{ flag }} {{ meaning }}</span>
{% endfor %}
<span><i style="background: {{ correction }}"></i>3 correction</span></div>

{% for p in phases %}
<details class="phase" id="{{ p.anchor }}" style="border-left-color: {{ p.colour }}"
{{- " open" if loop.last or p.phase == 1 else "" }}>
<summary><span class="n">{{ p.label }}</span><span class="t">{{ p.sim_time_s }} – {{ p.end_s }} s</span>
{% if p.ending %}<span class="flag" style="background: {{ p.colour }}">{{ p.ending }}</span>{% endif %}
{{ p.get("heuristic", "the first sense sweep") }}</summary>
{% if p.phase %}
<dl>
<dt>heuristic</dt><dd>{{ p.heuristic }}</dd>
<dt>why</dt><dd class="sub">{{ p.explanation }}</dd>
<dt>target</dt><dd>{{ p.target }}{% if p.chosen %}, at {{ p.chosen }}{% endif %}</dd>
<dt>s_init</dt><dd><code>{{ p.s_init or "()" }}</code></dd>
<dt>s_goal</dt><dd><code>{{ p.s_goal }}</code></dd>
</dl>
{% endif %}
<ol class="steps">
{% for s in p.steps %}
<li class="{{ s.kind }}"><span class="sub mono">{{ s.time_s }} s</span> {{ s.text }}{% if s.status %}
 <span class="status-{{ s.status }}">→ {{ s.status }} at {{ s.end_s }} s</span>{% endif %}</li>
{% endfor %}
</ol>
{% if p.get("places") %}
<details><summary class="sub">In view and the places offered</summary>
<p>{{ p.scene | join("; ") or "nothing in view" }}</p>
<ul>{% for place in p.places %}<li>{{ place }}</li>{% endfor %}</ul></details>
{% endif %}
</details>
{% endfor %}

<h2>Figures (report.json)</h2>
<div class="figures">
{% for key, value in figures %}<div><span>{{ key }}</span><span class="mono">{{ value }}</span></div>
{% endfor %}
</div>
</body>
</html>
"""
)
