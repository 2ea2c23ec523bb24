# The checks of tests/test_lint.py before each commit. Local hooks only: they run the tools of the environment
# you commit from (pip install -e '.[test]', activated), so nothing is downloaded and the versions are CI's.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: python -m ruff check --force-exclude
        language: system
        types_or: [python, pyi]
        files: ^(oceanplan|sim|policies|tests|benchmarks)/
      - id: ruff-format
        name: ruff format
        entry: python -m ruff format --force-exclude
        language: system
        types_or: [python, pyi]
        files: ^(oceanplan|sim|policies|tests|benchmarks)/
      - id: mypy
        name: mypy
        # all the files that setup.cfg's [mypy] names, whichever were staged
        entry: python -m mypy
        language: system
        types_or: [python, pyi]
        files: ^(oceanplan|sim|policies)/
        pass_filenames: false
