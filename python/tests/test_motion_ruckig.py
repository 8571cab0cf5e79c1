"""The jerk-limited motion generator (``taskspace.motion_plan``, crate ``taskspace-motion``)
against Ruckig (``ruckig==0.19.4``, Berscheid & Kröger, RSS 2021) on seeded random cases.

3,000 cases (1,500 single-axis, 1,500 of 2 to 6 axes) with limits of one order of magnitude,
and 10,000 with limits over several (log-uniform); limits, start and target states drawn
at random, a fifth of the starts outside the velocity or acceleration limits (Ruckig's brake
pre-trajectory), half of the targets with a non-zero acceleration, a third at rest.
Asserted: both solve every case (of the wide cases Ruckig refuses a few whose common
duration is hours; ours must still pass every check there); the durations agree within 1e-6 relative (time-optimal
for one axis, the synchronised duration with Ruckig's blocked intervals for several); every
sample after the brake is inside the limits; the phases, integrated, reach the target
position, velocity and acceleration; all axes end together. The worst differences are
printed.
"""
import numpy as np
import pytest

import taskspace

ruckig = pytest.importorskip("ruckig")

CASES = 3000
WIDE_CASES = 10000
REL = 1e-6
LIMIT_TOL = 1e-9


def random_case(rng, dofs, wide=False):
    if wide:
        # Limits over three to seven orders of magnitude (log-uniform).
        lim = np.exp(np.column_stack([rng.uniform(-2, 2, dofs), rng.uniform(-2, 3, dofs),
                                      rng.uniform(-1, 6, dofs)]))
    else:
        lim = np.column_stack([rng.uniform(0.5, 3.0, dofs), rng.uniform(0.5, 5.0, dofs),
                               rng.uniform(1.0, 20.0, dofs)])
    start = np.zeros((dofs, 3))
    target = np.zeros((dofs, 3))
    for i in range(dofs):
        vm, am, jm = lim[i]
        out = rng.uniform() < 0.2
        scale = 1.5 if out else 1.0
        start[i] = [rng.uniform(-2, 2), rng.uniform(-scale, scale) * vm,
                    rng.uniform(-scale, scale) * am]
        if not out:
            # Inside means the acceleration can be brought to zero without passing v_max.
            drift = start[i, 1] + start[i, 2] * abs(start[i, 2]) / (2 * jm)
            if abs(drift) > vm:
                start[i, 2] *= 0.3
                start[i, 1] *= 0.5
        kind = rng.uniform()
        if kind < 1 / 3:
            target[i] = [rng.uniform(-2, 2), 0.0, 0.0]
        else:
            vf = rng.uniform(-0.9, 0.9) * vm
            af = rng.uniform(-0.9, 0.9) * am if kind < 2 / 3 else 0.0
            while abs(vf - af * abs(af) / (2 * jm)) > vm:
                af *= 0.5
            target[i] = [rng.uniform(-2, 2), vf, af]
    return start, target, lim


def ruckig_duration(start, target, lim):
    dofs = len(lim)
    inp = ruckig.InputParameter(dofs)
    inp.current_position, inp.current_velocity, inp.current_acceleration = (
        list(start[:, 0]), list(start[:, 1]), list(start[:, 2]))
    inp.target_position, inp.target_velocity, inp.target_acceleration = (
        list(target[:, 0]), list(target[:, 1]), list(target[:, 2]))
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (
        list(lim[:, 0]), list(lim[:, 1]), list(lim[:, 2]))
    traj = ruckig.Trajectory(dofs)
    try:
        result = ruckig.Ruckig(dofs).calculate(inp, traj)
    except (ruckig.RuckigError, ValueError):  # a refusal, or an error code the enum lacks
        return None
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        return None
    return traj.duration


def check_ours(plan, start, target, lim):
    """The problems of one plan of ours (empty when it is valid)."""
    problems = []
    samples, t, phases = plan["samples"], plan["t"], plan["phases"]
    brake = phases[:, :2, 1].sum(axis=1)
    for i, (vm, am, jm) in enumerate(lim):
        # After the brake; the velocity once it is back inside (a braked start may still be
        # beyond v_max while its acceleration brings it back, as in Ruckig).
        after = t > brake[i] + 1e-12
        back = np.cumsum(after & (np.abs(samples[:, i, 1]) <= vm * (1 + LIMIT_TOL))) > 0
        for c, m, name in ((1, vm, "velocity"), (2, am, "acceleration"), (3, jm, "jerk")):
            s = samples[after & back, i] if c == 1 else samples[after, i]
            worst = np.max(np.abs(s[:, c])) if len(s) else 0.0
            if worst > m * (1 + LIMIT_TOL):
                problems.append(f"axis {i}: {name} {worst} > {m}")
        # Integrate the phases exactly from the start.
        p, v, a = start[i]
        for j, d in phases[i]:
            p, v, a = p + d * (v + d * (a / 2 + j * d / 6)), v + d * (a + j * d / 2), a + j * d
        scale = 1 + abs(target[i, 0]) + vm * plan["duration"]
        if abs(p - target[i, 0]) > 1e-8 * scale or abs(v - target[i, 1]) > 1e-8 * vm \
                or abs(a - target[i, 2]) > 1e-8 * am:
            problems.append(f"axis {i}: ends at {(p, v, a)}, target {target[i]}")
        if not np.allclose(samples[-1, i, :3], target[i], rtol=0, atol=1e-12):
            problems.append(f"axis {i}: last sample {samples[-1, i]} is not the target")
        if abs(phases[i, :, 1].sum() - plan["duration"]) > 1e-8 * (1 + plan["duration"]):
            problems.append(f"axis {i}: lasts {phases[i, :, 1].sum()}, not {plan['duration']}")
    if not plan["synchronised"]:
        problems.append("not synchronised")
    return problems


def compare(cases, seed, wide):
    """Runs `cases` seeded cases; returns the report line's numbers and the failures."""
    rng = np.random.default_rng(seed)
    worst = {1: (0.0, None), 2: (0.0, None)}
    failures, refused = [], []
    braked = blocked = 0
    for case in range(cases):
        dofs = 1 if case < cases // 2 else int(rng.integers(2, 7))
        start, target, lim = random_case(rng, dofs, wide)
        ref = ruckig_duration(start, target, lim)
        try:
            plan = taskspace.motion_plan(start.tolist(), target.tolist(), lim.tolist(), 401)
        except ValueError as e:
            failures.append((case, f"ours failed: {e}", ref))
            continue
        problems = check_ours(plan, start, target, lim)
        failures.extend((case, p, dofs) for p in problems)
        if ref is None:
            refused.append((case, plan["duration"], not problems))
            continue
        braked += int(plan["phases"][:, :2, 1].sum() > 0)
        if dofs > 1:
            alone = [ruckig_duration(start[i:i + 1], target[i:i + 1], lim[i:i + 1])
                     for i in range(dofs)]
            # The common duration is past every axis's minimum: a blocked interval moved it.
            blocked += int(None not in alone and ref > max(alone) * (1 + 1e-9))
        rel = abs(plan["duration"] - ref) / max(ref, 1e-9)
        key = 1 if dofs == 1 else 2
        if rel > worst[key][0]:
            worst[key] = (rel, case)
        if rel > REL:
            failures.append((case, f"duration {plan['duration']!r} vs ruckig {ref!r}", dofs))
    print(f"\nmotion vs ruckig ({'wide' if wide else 'default'} limits): {cases} cases, "
          f"worst relative duration difference single-axis {worst[1][0]:.3e} "
          f"(case {worst[1][1]}), multi-axis {worst[2][0]:.3e} (case {worst[2][1]}); "
          f"{braked} with a brake, {blocked} synchronised past a blocked interval; "
          f"{len(refused)} refused by ruckig, {len(failures)} failures of ours")
    for f in failures[:20]:
        print("  ", f)
    return braked, blocked, refused, failures


def test_against_ruckig():
    braked, blocked, refused, failures = compare(CASES, 20261222, wide=False)
    assert not refused, refused[:5]
    assert not failures, failures[:5]
    # The cases exercise the brake and the blocked intervals, not only the easy paths.
    assert braked > 100 and blocked > 10, (braked, blocked)


def test_against_ruckig_wide_limits():
    """Limits over orders of magnitude. Ruckig refuses a few multi-axis cases whose common
    duration is hours (a blocked interval of one axis ending that late); ours are checked
    all the same (limits, target, simultaneous arrival) and must be valid."""
    braked, blocked, refused, failures = compare(WIDE_CASES, 99, wide=True)
    assert not failures, failures[:5]
    assert all(ok and d > 1000 for _, d, ok in refused), refused[:5]
    assert len(refused) <= WIDE_CASES // 200, len(refused)
    assert braked > 1000 and blocked > 20, (braked, blocked)


def test_bad_limits_are_refused():
    good = [[0.0, 0.0, 0.0]]
    for bad in ([0.0, 1.0, 1.0], [1.0, -1.0, 1.0], [1.0, 1.0, float("nan")],
                [float("inf"), 1.0, 1.0]):
        with pytest.raises(ValueError, match="limit must be positive and finite"):
            taskspace.motion_plan(good, [[1.0, 0.0, 0.0]], [bad])
    with pytest.raises(ValueError, match="target state"):
        taskspace.motion_plan(good, [[1.0, 2.0, 0.0]], [[1.0, 1.0, 1.0]])
    with pytest.raises(ValueError, match="start state"):
        taskspace.motion_plan([[float("nan"), 0.0, 0.0]], good, [[1.0, 1.0, 1.0]])
