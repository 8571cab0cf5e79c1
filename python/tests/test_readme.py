"""The README's Python quick start runs as printed (from the repository root)."""
import os
import re
import subprocess
import sys

from conftest import REPO


def test_readme_python_example_runs():
    text = open(os.path.join(REPO, "README.md")).read()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(code.strip().splitlines()) == 5
    p = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    tau = [float(x) for x in p.stdout.split("]")[0].strip("[ \n").split()]
    assert len(tau) == 7
