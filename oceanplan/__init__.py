"""OceanPlan: hierarchical LLM-task-motion planning and replanning for natural-language AUV piloting."""

__version__ = "0.1.0"
