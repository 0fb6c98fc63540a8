"""The README's API example runs as written and prints what its comments say."""

import re
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_api_example_runs_and_matches_its_comments():
    (block,) = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)
    qcsep = namespace["qcsep"]
    car = namespace["car"]
    assert np.round(qcsep.separation_points(car), 5).tolist() == [4.39574]  # the comment in the README


def test_the_module_table_lists_every_package_and_top_level_module():
    package = README.parent / "qcsep"
    names = {f"qcsep.{p.parent.name}" for p in package.glob("*/__init__.py")}
    names |= {f"qcsep.{p.stem}" for p in package.glob("*.py") if not p.stem.startswith("_")}
    text = README.read_text()
    table = text[text.index("| package or module | idea |") :].split("\n\n")[0]
    listed = set(re.findall(r"^\| `(qcsep\.\w+)`", table, flags=re.M))
    assert listed == names, f"missing from the README's table: {sorted(names - listed)}; not a package: {sorted(listed - names)}"
