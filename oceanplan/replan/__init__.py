"""The holistic replanner: feedback, conditions and progress → a flag with a named cause, for its owner.

`replanner.Replanner` is what the mission loop asks; flag N is decided in `flag<N>_<owner>.py`.
"""
