"""Perception, the paper's VLM role: a camera frame -> objects with position categories + landscapes.

    from oceanplan.perception import make_perception
    perception = make_perception(config.vlm)                  # "embedded" (default), "oracle", "openai"
    scene = perception.describe(rgb, heading_deg=90.0, seabed=down, seabed_pitch_deg=-60.0)
                                    # SceneDescription for the LLM planner (down: the view looking at the seabed)
    targets = perception.detect(rgb, heading_offset, pitch_offset)   # Observations, every approach step

Modules, one job each: `classes` (the object classes and their facts, from the knowledge file),
`references` (the reference images, read), `make_references` (renders them from the simulator), `colour`
(water-invariant pixel features, per-class colour models), `detector` (pixels -> detections), `geometry`
(position categories, the close model), `landscape` (per-third landscape descriptors, from a seabed frame
when there is one), `embedded`, `oracle`, `openai_vision` + `vision_prompt` (backends), `backends`
(protocol and registry). Only `make_references` and `oracle` import the simulator.
"""

from oceanplan.perception.backends import BACKENDS, Perception, make_perception

__all__ = ["BACKENDS", "Perception", "make_perception"]
