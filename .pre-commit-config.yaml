# pre-commit (pip install -e '.[lint]'; pre-commit install): the checks of `make lint` on each commit.
# Local hooks run the ruff and mypy of the project's environment, the versions pyproject.toml asks for, so the
# hooks and `make lint` agree and nothing is downloaded at commit time.
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types_or: [python, pyi, jupyter]
      - id: ruff-format
        name: ruff format
        entry: ruff format --force-exclude
        language: system
        types_or: [python, pyi]
      - id: mypy
        name: mypy (the model modules, as configured in pyproject.toml)
        entry: mypy
        language: system
        pass_filenames: false
        files: ^qcsep/.*\.py$
