"""Motion policies for the plan's actions and the scripts that train and evaluate them (imports `sim` only)."""
