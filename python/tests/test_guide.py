"""The guide's Python example (docs/guide/python.md, its first ```python block) runs as written,
with the arrays it leaves to the reader (xy for the fuzzy system, a state q, v, a) defined first."""

import os
import re

import numpy as np

from conftest import ROOT


def test_the_guides_python_example_runs(tmp_path):
    page = (ROOT / "docs" / "guide" / "python.md").read_text()
    block = re.search(r"^```python\n(.*?)^```", page, re.S | re.M)
    assert block, "docs/guide/python.md has no python block"
    code = block.group(1)
    assert "import halfstep" in code
    env = {
        "xy": np.array([[0.0, 0.0], [0.05, -0.02]]),
        "q": np.zeros(54),
        "v": np.zeros(54),
        "a": np.zeros(54),
    }
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        # `edited.toml` goes to the temporary folder, not the repository.
        exec(compile(code.replace('"edited.toml"', repr(str(tmp_path / "edited.toml"))), "python.md", "exec"), env)
    finally:
        os.chdir(cwd)
    assert (tmp_path / "edited.toml").read_text().strip()
    assert env["rec"].q.shape[1] == 54
