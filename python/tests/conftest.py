"""Shared paths and fixtures of the Python tests (run by ``cargo xtask test``)."""
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
FIXTURES = os.path.join(REPO, "tests", "fixtures")
EXAMPLES = os.path.join(os.path.dirname(HERE), "examples")
sys.path.insert(0, EXAMPLES)

PANDA = (os.path.join(FIXTURES, "panda.urdf"), "panda_hand_tcp")
IIWA = (os.path.join(FIXTURES, "iiwa_pybullet.urdf"), "lbr_iiwa_link_7")


@pytest.fixture(scope="session")
def ident_out(tmp_path_factory):
    """A results folder of its own, so identified models are written there, not in the repo."""
    return str(tmp_path_factory.mktemp("results"))


def report(line):
    """A measured figure, printed in the test log (pytest runs with ``-s``)."""
    print(f"\n[report] {line}", flush=True)
