"""Belief-map tests (a package, so `test_places` here and in tests/task are distinct modules)."""
