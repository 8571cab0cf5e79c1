"""Hostile robot files never crash the interpreter: each, loaded by the package in a
subprocess (a crash there cannot take the test run with it), raises a clean ``LoadError``
naming the loaders' limit, and the subprocess exits normally, not by a signal. Before the
limits, 200,000 nested elements spun for minutes and overflowed the stack, 100,000 inside a
``<link>`` killed the interpreter with a segmentation fault, and a chain of 100,000 links was
read whole (1.4 GB). The files are generated here, not committed."""
import json
import os
import subprocess
import sys

import pytest

from conftest import FIXTURES

LINK = ('<link name="base"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" '
        'iyy="0.01" iyz="0" izz="0.01"/></inertial></link>')

# Loads argv[2] as argv[1] ("urdf" or "json"); prints the LoadError and exits 0, or exits 3
# if the file was accepted.
LOAD = """
import sys
import taskspace as ts
kind, path = sys.argv[1], sys.argv[2]
try:
    ts.Model.from_urdf(path, "base") if kind == "urdf" else ts.Model.from_json(path)
except ts.LoadError as e:
    print("LoadError:", e)
    sys.exit(0)
sys.exit(3)
"""


def nested(n, inside_link=False):
    if inside_link:
        return f'<robot name="r"><link name="base">{"<a>" * n}{"</a>" * n}</link></robot>'
    return f'<robot name="r">{LINK}{"<a>" * n}{"</a>" * n}</robot>'


def chain(n):
    parts = ['<robot name="r"><link name="l0"/>']
    for i in range(1, n + 1):
        parts.append(f'<link name="l{i}"/><joint name="j{i}" type="revolute">'
                     f'<parent link="l{i - 1}"/><child link="l{i}"/></joint>')
    return "".join(parts) + "</robot>"


def laughs():
    s = '<?xml version="1.0"?>\n<!DOCTYPE robot [\n<!ENTITY l0 "lol">\n'
    for i in range(1, 10):
        s += f'<!ENTITY l{i} "' + f"&l{i - 1};" * 10 + '">\n'
    return s + f']>\n<robot name="&l9;">{LINK}</robot>\n'


def panda_json(edit):
    with open(os.path.join(FIXTURES, "panda_public.json")) as f:
        doc = json.load(f)
    edit(doc["model"])
    return json.dumps(doc)


def many_joints(model):
    model["joints"] = [model["joints"][0]] * 1025
    del model["nq"], model["nv"]


def long_name(model):
    model["joints"][0]["name"] = "n" * 1_000_000


CASES = [
    ("deep.urdf", "urdf", lambda: nested(200_000), "nested deeper than 32 levels"),
    ("deep_link.urdf", "urdf", lambda: nested(100_000, True), "nested deeper than 32 levels"),
    ("chain.urdf", "urdf", lambda: chain(100_000), "larger than 8388608 bytes"),
    ("links.urdf", "urdf", lambda: chain(2_000), "more than 1024 links"),
    ("attribute.urdf", "urdf",
     lambda: f'<robot name="r">{LINK}<link name="{"x" * 50_000_000}"/></robot>',
     "larger than 8388608 bytes"),
    ("value.urdf", "urdf",
     lambda: f'<robot name="r">{LINK}<link name="{"x" * 100_000}"/></robot>',
     "longer than 4096 bytes"),
    ("laughs.urdf", "urdf", laughs, "document type declaration"),
    ("joints.json", "json", lambda: panda_json(many_joints), "more than 1024 joints"),
    ("name.json", "json", lambda: panda_json(long_name), "longer than 4096 bytes"),
]


@pytest.mark.parametrize("name,kind,make,expect", CASES, ids=[c[0] for c in CASES])
def test_hostile_file_gives_a_clean_load_error(tmp_path, name, kind, make, expect):
    path = tmp_path / name
    path.write_text(make())
    done = subprocess.run([sys.executable, "-c", LOAD, kind, str(path)],
                          capture_output=True, text=True, timeout=120)
    # A negative code is the signal that killed it (-11: segmentation fault, -6: abort).
    assert done.returncode == 0, (done.returncode, done.stdout, done.stderr[-2000:])
    line = done.stdout.strip()
    assert line.startswith("LoadError: ") and expect in line, line[:500]
    assert "\n" not in line and len(line) < 600, line[:500]
