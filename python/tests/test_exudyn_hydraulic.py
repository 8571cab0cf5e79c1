"""The emulator's hydraulic actuator (``taskspace.hydraulic_one_link``, Rust:
``taskspace_sim::emulator::hydraulic``) against Exudyn's ``ObjectConnectorHydraulicActuatorSimple``
on the same one-link arm under gravity, driven by a cylinder on a lever.

Same geometry (mounts, offset and stroke lengths), link mass and inertia, piston areas, hose
volumes, oil and hose bulk moduli, supply and tank pressure, flow coefficient, and the same
piecewise-constant valve-opening sequence (Exudyn: ``valveOpening0 = x``,
``valveOpening1 = -x`` set by a pre-step function; ours: the spool position). Our spool
dynamics, leakage and seal friction are off, and the cylinder term of Exudyn's effective bulk
modulus (``cylinderBulkModulus = 0``), so both integrate

    p_A' = beta_A / V_A (Q_A - A_A s'),  p_B' = beta_B / V_B (Q_B + A_B s'),
    1 / beta = 1 / beta_oil + V_h / (V beta_hose),

with the link's rigid-body motion. Exudyn: generalised-alpha (implicit, second order) with
the revolute joint as a constraint; ours: RK4 of joint and chambers together. Our orifice
law has a laminar region below 50 kPa, never reached here (the pressures stay megapascals
away from supply and tank). Over 2 s the chamber pressures agree within 1 % of the pressure
range ``p_s - p_t`` and the joint angle within 1e-3 rad at every step size tried; the worst
differences are reported per step size, and shrink with it. Measured: 0.098 / 0.076 / 0.041 %
and 5.5e-5 / 3.7e-5 / 2.3e-5 rad at 2e-4 / 1e-4 / 5e-5 s; halving the step from 5e-5 s moves
Exudyn's pressure by 0.06 % and ours by 1e-9 %, so what remains is Exudyn's integration error.
"""
import math

import numpy as np

import exudyn as exu
from exudyn.itemInterface import (
    LoadMassProportional,
    MarkerBodyMass,
    MarkerBodyPosition,
    NodeGenericODE1,
    NodeRigidBody2D,
    ObjectConnectorHydraulicActuatorSimple,
    ObjectGround,
    ObjectRigidBody2D,
    RevoluteJoint2D,
    SensorNode,
)

import taskspace as ts
from conftest import report

DURATION = 2.0
PERIOD = 0.1
MASS, LC, LENGTH = 50.0, 0.5, 1.0
I_COM = MASS * LENGTH**2 / 12


def setup():
    p = dict(
        area_a=1.0e-3, area_b=0.6e-3, base=[0.0, -0.3], link=[0.3, 0.0], stroke_length=0.2,
        hose_volume_a=5e-5, hose_volume_b=5e-5, oil_bulk_modulus=1.5e9, hose_bulk_modulus=1.5e8,
        flow_coefficient=5e-8, transition_pressure=5e4, supply_pressure=20e6, tank_pressure=0.2e6,
        gravity=9.81, q0=0.0, inertia=I_COM + MASS * LC**2, mass_moment=MASS * LC,
    )
    d = (p["link"][0] - p["base"][0], p["link"][1] - p["base"][1])
    length0 = math.hypot(*d)
    p["offset_length"] = length0 - 0.1  # mid stroke at q = 0
    arm0 = d[1] * p["link"][0] / length0  # dL/dq at q = 0
    force = MASS * p["gravity"] * LC / arm0
    p["pb0"] = 5e6
    p["pa0"] = (force + p["pb0"] * p["area_b"]) / p["area_a"]  # holding the link at rest
    openings = np.random.default_rng(3).uniform(-0.15, 0.15, int(DURATION / PERIOD))
    return p, openings


def exudyn_run(p, openings, h):
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[LC, 0, 0]))
    body = mbs.AddObject(ObjectRigidBody2D(nodeNumber=node, mass=MASS, inertia=I_COM))
    m_axis_g = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ground, localPosition=[0, 0, 0]))
    m_axis_b = mbs.AddMarker(MarkerBodyPosition(bodyNumber=body, localPosition=[-LC, 0, 0]))
    mbs.AddObject(RevoluteJoint2D(markerNumbers=[m_axis_g, m_axis_b]))
    m_mass = mbs.AddMarker(MarkerBodyMass(bodyNumber=body))
    mbs.AddLoad(LoadMassProportional(markerNumber=m_mass, loadVector=[0, -p["gravity"], 0]))
    m_base = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ground, localPosition=[*p["base"], 0]))
    m_rod = mbs.AddMarker(
        MarkerBodyPosition(bodyNumber=body, localPosition=[p["link"][0] - LC, p["link"][1], 0])
    )
    pressures = mbs.AddNode(NodeGenericODE1(
        referenceCoordinates=[0, 0], initialCoordinates=[p["pa0"], p["pb0"]],
        numberOfODE1Coordinates=2,
    ))
    cyl = mbs.AddObject(ObjectConnectorHydraulicActuatorSimple(
        markerNumbers=[m_base, m_rod], nodeNumbers=[pressures],
        offsetLength=p["offset_length"], strokeLength=p["stroke_length"],
        chamberCrossSection0=p["area_a"], chamberCrossSection1=p["area_b"],
        hoseVolume0=p["hose_volume_a"], hoseVolume1=p["hose_volume_b"],
        valveOpening0=0, valveOpening1=0, actuatorDamping=0,
        oilBulkModulus=p["oil_bulk_modulus"], cylinderBulkModulus=0,
        hoseBulkModulus=p["hose_bulk_modulus"], nominalFlow=p["flow_coefficient"],
        systemPressure=p["supply_pressure"], tankPressure=p["tank_pressure"],
        useChamberVolumeChange=True,
    ))

    def pre_step(mbs, t):
        # The opening of the step that starts at t (the same offset as on our side).
        k = min(int(math.floor((t + 1e-9 * h) / PERIOD)), len(openings) - 1)
        mbs.SetObjectParameter(cyl, "valveOpening0", float(openings[k]))
        mbs.SetObjectParameter(cyl, "valveOpening1", float(-openings[k]))
        return True

    mbs.SetPreStepUserFunction(pre_step)
    s_p = mbs.AddSensor(SensorNode(nodeNumber=pressures, storeInternal=True,
                                   outputVariableType=exu.OutputVariableType.Coordinates))
    s_q = mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True,
                                   outputVariableType=exu.OutputVariableType.Coordinates))
    mbs.Assemble()
    s = exu.SimulationSettings()
    s.timeIntegration.numberOfSteps = int(round(DURATION / h))
    s.timeIntegration.endTime = DURATION
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.generalizedAlpha.spectralRadius = 1.0
    s.timeIntegration.newton.relativeTolerance = 1e-10
    s.timeIntegration.newton.absoluteTolerance = 1e-8
    s.solution.file.write = False
    s.solution.sensors.writePeriod = h
    mbs.SolveDynamic(s)
    pr, qq = mbs.GetSensorStoredData(s_p), mbs.GetSensorStoredData(s_q)
    return pr[:, 1], pr[:, 2], qq[:, 3]


def test_one_link_cylinder_matches_exudyn():
    p, openings = setup()
    p_range = p["supply_pressure"] - p["tank_pressure"]
    worst = []
    for h in (2e-4, 1e-4, 5e-5):
        pa_x, pb_x, q_x = exudyn_run(p, openings, h)
        ours = ts.hydraulic_one_link(p, openings, PERIOD, h, DURATION)
        n = min(len(q_x), len(ours["q"]))
        assert abs(n - DURATION / h - 1) <= 1
        dpa = np.max(np.abs(ours["pa"][:n] - pa_x[:n])) / p_range
        dpb = np.max(np.abs(ours["pb"][:n] - pb_x[:n])) / p_range
        dq = np.max(np.abs(ours["q"][:n] - q_x[:n]))
        # The run moves: the comparison is not of two resting states.
        assert np.ptp(q_x) > 0.01 and np.ptp(pa_x) > 0.1 * p_range
        report(
            f"hydraulic vs Exudyn, h = {h:.0e} s: worst |dp_A| {100 * dpa:.4f} %, "
            f"|dp_B| {100 * dpb:.4f} % of p_s - p_t, |dq| {dq:.2e} rad"
        )
        assert dpa < 0.01 and dpb < 0.01 and dq < 1e-3, (h, dpa, dpb, dq)
        worst.append(max(dpa, dpb))
    assert worst[-1] < worst[0], worst
    # Which side the remaining difference comes from: each against itself at half the step.
    pa_x, _, q_x = exudyn_run(p, openings, 5e-5)
    pa_x2, _, q_x2 = exudyn_run(p, openings, 2.5e-5)
    ours = ts.hydraulic_one_link(p, openings, PERIOD, 5e-5, DURATION)
    ours2 = ts.hydraulic_one_link(p, openings, PERIOD, 2.5e-5, DURATION)
    ex_self = np.max(np.abs(pa_x2[::2] - pa_x)) / p_range
    our_self = np.max(np.abs(ours2["pa"][::2] - ours["pa"])) / p_range
    report(
        f"step halved 5e-5 -> 2.5e-5 s: Exudyn's p_A moves by {100 * ex_self:.4f} %, ours by "
        f"{100 * our_self:.2e} % of p_s - p_t; q by {np.max(np.abs(q_x2[::2] - q_x)):.2e} and "
        f"{np.max(np.abs(ours2['q'][::2] - ours['q'])):.2e} rad"
    )
    assert our_self < ex_self


def test_bad_inputs_are_value_errors():
    p, openings = setup()
    for bad, msg in (
        ({k: v for k, v in p.items() if k != "area_a"}, "missing key"),
        ({**p, "hose_volume_a": 0.0}, "hose_volume_a"),
        ({**p, "supply_pressure": 0.1e6}, "supply"),
    ):
        try:
            ts.hydraulic_one_link(bad, openings, PERIOD, 1e-4, 0.1)
        except ValueError as e:
            assert msg in str(e), e
        else:
            raise AssertionError(f"accepted {msg}")
    try:
        ts.hydraulic_one_link(p, openings, PERIOD, 0.0, 0.1)
    except ValueError as e:
        assert "dt" in str(e)
    else:
        raise AssertionError("accepted dt = 0")
