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
