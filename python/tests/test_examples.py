"""Every script in ``python/examples`` runs and prints what it says (short arguments)."""
import os
import subprocess
import sys

from conftest import EXAMPLES


def run(script, *args):
    p = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args],
                       capture_output=True, text=True, timeout=600, cwd=EXAMPLES)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_dynamics_vs_pinocchio():
    out = run("dynamics_vs_pinocchio.py", "5")
    errors = [float(line.split()[1]) for line in out.splitlines()[1:]]
    assert len(errors) == 5 and max(errors) < 1e-10, out


def test_controller_in_mujoco():
    out = run("controller_in_mujoco.py", "5.0")
    assert "rms position error" in out and "status bits seen [0]" in out, out


def test_paper_table(ident_out):
    out = run("paper_table.py", "--controllers", "1,5", "--tasks", "1", "--seeds", "1",
              "--out", ident_out)
    assert "## RMS position error (mm)" in out and "| 1 figure 8, slow |" in out, out
    assert "best single run: controller" in out
