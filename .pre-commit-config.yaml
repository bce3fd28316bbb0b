# pre-commit hooks (`.venv/bin/pre-commit install`): the same checks as scripts/test.sh, run with
# the project's own pinned tools from .venv, so they work offline and agree with CI.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --check --force-exclude
        language: system
        types: [python]
      - id: mypy
        name: mypy swarmphys
        entry: .venv/bin/mypy
        language: system
        pass_filenames: false
        files: ^swarmphys/
