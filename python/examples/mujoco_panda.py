"""The Panda of ``tests/fixtures/panda.urdf`` as a MuJoCo model, for the examples and tests.

MuJoCo's own URDF importer reads the file after three edits made here, so that MuJoCo and
``taskspace.Model.from_urdf(URDF, "panda_hand_tcp")`` describe the same rigid body:
every ``<visual>``/``<collision>`` is dropped (no meshes, no geoms), the two prismatic
finger joints become fixed at q = 0 (what the loader does with joints off the chain), and
``fusestatic`` merges every jointless body into its parent. After loading, joint damping,
armature, friction loss, contacts and joint limits are switched off, so ``mj_step`` is the
articulated rigid body plus the integrator; the integrator is semi-implicit Euler
(``mjINT_EULER``) at the step ``dt``, gravity ``(0, 0, -9.81)``.
"""
import os
import xml.etree.ElementTree as ET

import mujoco

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
URDF = os.path.join(REPO, "tests", "fixtures", "panda.urdf")
EE = "panda_hand_tcp"
FINGERS = ("panda_finger_joint1", "panda_finger_joint2")


def urdf_text(path=URDF):
    """The URDF without meshes, fingers fixed, with MuJoCo's compiler options."""
    robot = ET.parse(path).getroot()
    for link in robot.findall("link"):
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                link.remove(el)
    for joint in robot.findall("joint"):
        if joint.get("name") in FINGERS:
            joint.set("type", "fixed")
            for tag in ("axis", "limit", "dynamics", "mimic"):
                for el in joint.findall(tag):
                    joint.remove(el)
    ext = ET.SubElement(robot, "mujoco")
    ET.SubElement(ext, "compiler", fusestatic="true", discardvisual="true")
    return ET.tostring(robot, encoding="unicode")


def panda(dt=2e-4, path=URDF):
    """``(MjModel, MjData)`` of the Panda: 7 hinges, rigid body only, Euler at ``dt``."""
    m = mujoco.MjModel.from_xml_string(urdf_text(path))
    m.opt.timestep = dt
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    m.opt.gravity[:] = (0.0, 0.0, -9.81)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    m.dof_damping[:] = 0.0
    m.dof_armature[:] = 0.0
    m.dof_frictionloss[:] = 0.0
    m.jnt_limited[:] = 0
    if (m.nq, m.nv, m.nu) != (7, 7, 0):
        raise RuntimeError(f"unexpected MuJoCo Panda: nq {m.nq}, nv {m.nv}, nu {m.nu}")
    return m, mujoco.MjData(m)
