"""Motion policies for the plan's actions and the scripts that train and evaluate them (imports `sim` only)."""

from policies.navigate import NavigatePolicy, PolicyError, load_navigate_policy

__all__ = ["NavigatePolicy", "PolicyError", "load_navigate_policy"]
