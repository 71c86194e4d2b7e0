"""The Python surface: the types, the sequencer and the point law, the planner, and errors that
name the field, waypoint or route pose."""

import math

import numpy as np
import pytest

import sordalen as so

HALF_PI = math.pi / 2
# The distance [m] and |heading error| [rad] within which the corridor's Python loop ends at p_n.
ARRIVAL_TOL = 1e-6


def corridor_path():
    gains = so.Gains(2.0, 2.0)
    legs = [
        so.Waypoint((1.0, 1.0, HALF_PI), 0.0, 0.001),
        so.Waypoint((1.0, 2.0, HALF_PI), 0.5, 0.01),
    ]
    return so.Path(legs, (2.0, 3.0, 0.0), gains)


def run_loop(seq, q, steps, h=1e-3):
    for k in range(steps):
        s = seq.step(k * h, q)
        q = advance(q, s.v, s.omega, h)
    return q


def advance(q, v, omega, h):
    """The exact motion of eq. (1) for a held (v, omega), as Pose::advance (to round-off)."""
    x, y, th = q
    d = omega * h
    if abs(d) < 1e-9:
        return (x + v * h * math.cos(th + d / 2), y + v * h * math.sin(th + d / 2), th + d)
    r = v / omega
    return (x + r * (math.sin(th + d) - math.sin(th)), y - r * (math.cos(th + d) - math.cos(th)), th + d)


def test_the_readme_corridor_arrives_in_a_python_loop():
    """Checks proofs/python.md §7: the corridor's sequencer, stepped in a Python loop at 1 kHz,
    arrives within ARRIVAL_TOL of p_n.
    """
    seq = so.Sequencer(corridor_path())
    q = run_loop(seq, (0.9, 0.9, 0.5), 60_000)
    assert seq.arrived and seq.phase == "Arrived"
    assert math.hypot(q[0] - 2.0, q[1] - 3.0) < ARRIVAL_TOL and abs(q[2]) < ARRIVAL_TOL


def test_step_returns_a_typed_frozen_result():
    """Checks proofs/python.md §7: `step` returns a frozen `StepResult` with the index, phase,
    switch and scale.
    """
    seq = so.Sequencer(corridor_path())
    s = seq.step(0.0, (0.9, 0.9, 0.5))
    assert isinstance(s, so.StepResult)
    assert s.index == 1 and s.phase == "Start" and s.switch is None and s.scale == 1.0
    assert s.command == (s.v, s.omega)
    assert s.phase in so.PHASES
    with pytest.raises(AttributeError):
        s.v = 1.0


def test_poses_accept_tuples_lists_and_numpy_rows():
    """Checks proofs/python.md §7: a pose is a tuple, a list or a numpy row, alike; two numbers are
    a TypeError.
    """
    law = so.PointLaw(so.Gains(1.35, 4.60))
    rows = np.array([[-2.0, 0.0, 0.0], [0.3, -0.4, 1.0]])
    for row in rows:
        assert law.command(tuple(row)) == law.command(list(row)) == law.command(row)
    assert law.command((-2.0, 0.0, 0.0)) == (2.7, 0.0)
    with pytest.raises(TypeError):
        law.command((1.0, 2.0))


def test_sequencer_after_arrival_commands_zero_until_reengaged():
    """Checks proofs/python.md §7: after arrival the command is zero until `reengage`."""
    seq = so.Sequencer(corridor_path())
    q = run_loop(seq, (0.9, 0.9, 0.5), 60_000)
    assert seq.arrived
    pushed = (q[0] + 0.05, q[1], q[2])
    assert seq.step(60.0, pushed).command == (0.0, 0.0)
    seq.reengage(60.0)
    assert not seq.arrived
    assert seq.step(60.001, pushed).v != 0.0


def test_sequencer_with_limits_keeps_them():
    """Checks proofs/python.md §7: a sequencer with limits keeps |v| <= v_max and |omega| <=
    omega_max and arrives.
    """
    gains = so.Gains(2.0, 2.0)
    path = so.Path([so.Waypoint((0.0, 0.0, 0.0), 0.0, 0.001)], (3.0, 0.0, 0.0), gains)
    limits = so.Limits(v_max=0.3, omega_max=0.5, accel_max=0.5)
    seq = so.Sequencer(path, limits=limits)
    q, h = (0.0, -0.2, 0.0), 0.02
    for k in range(3000):
        s = seq.step(k * h, q)
        assert abs(s.v) <= 0.3 and abs(s.omega) <= 0.5
        q = advance(q, s.v, s.omega, h)
    assert seq.arrived


def test_point_law_matches_its_documented_values():
    """Checks proofs/python.md §7: the point law's documented values (the alignment turn, zero at
    the goal, the circle map).
    """
    law = so.PointLaw(so.Gains(1.35, 4.60), (0.0, 0.0, 0.0))
    v, omega = law.command((0.0, 0.0, 0.1))
    assert v == 0.0 and abs(omega + 0.46) < 1e-12
    assert law.command((0.0, 0.0, 0.0)) == (0.0, 0.0)
    z = law.circle_map((1.0, 1.0, HALF_PI))
    assert abs(z.a - HALF_PI) < 1e-15 and abs(z.alpha) < 1e-15 and abs(z.b1 - 1.0) < 1e-15


def test_planner_routes_are_followed_to_the_goal():
    """Checks proofs/python.md §7: a Reeds-Shepp route's path is followed to arrival; a Dubins
    route has no cusp.
    """
    planner = so.Planner(0.5, 0.4, so.Gains(2.0, 2.0), omega_max=1.0)
    route = planner.reeds_shepp([(0.0, 0.0, 0.0), (1.0, 1.5, 3.0)])
    assert route.length > 0 and len(route.waypoints) >= 1
    seq = so.Sequencer(route.path())
    run_loop(seq, (0.0, 0.0, 0.0), 120_000)
    assert seq.arrived
    dubins = planner.dubins([(0.0, 0.0, 0.0), (2.0, 1.0, 1.5, 0.3), (0.0, 2.0, 3.1)])
    assert dubins.cusps == 0


def test_gains_errors_name_the_gain():
    """Checks proofs/python.md §5: a bad gain raises SordalenError, a ValueError, naming the gain."""
    with pytest.raises(so.SordalenError, match="gain gamma"):
        so.Gains(0.0, 1.0)
    with pytest.raises(ValueError, match="gain k"):
        so.Gains(1.0, float("nan"))


def test_limits_errors_name_the_limit():
    """Checks proofs/python.md §5: a bad limit raises SordalenError naming the limit."""
    with pytest.raises(so.SordalenError, match="omega_max"):
        so.Limits(omega_max=-1.0)


def test_path_errors_name_the_leg_and_waypoints():
    """Checks proofs/python.md §5: a bad path raises SordalenError naming the leg and its
    waypoints.
    """
    gains = so.Gains(2.0, 2.0)
    legs = [
        so.Waypoint((0.0, 0.0, 0.0), 0.0, 0.01),
        so.Waypoint((1.0, 0.0, 0.0), 0.5, 0.01),
        so.Waypoint((2.0, 0.0, 0.0), -0.5, 0.01),
    ]
    with pytest.raises(so.SordalenError, match=r"leg 3: .*waypoint 2.*waypoint 3"):
        so.Path(legs, (3.0, 0.0, 0.0), gains)


def test_planner_errors_name_the_setting_and_the_route_pose():
    """Checks proofs/python.md §5: a bad planner setting or route pose raises SordalenError naming
    it.
    """
    gains = so.Gains(2.0, 2.0)
    with pytest.raises(so.SordalenError, match="r_min"):
        so.Planner(-1.0, 0.4, gains)
    planner = so.Planner(0.5, 0.4, gains)
    with pytest.raises(so.SordalenError, match="route pose 1: x"):
        planner.dubins([(0.0, 0.0, 0.0), (float("inf"), 0.0, 0.0)])
    with pytest.raises(so.SordalenError, match="at least two poses"):
        planner.dubins([(0.0, 0.0, 0.0)])


def test_sequencer_config_errors_name_the_field():
    """Checks proofs/python.md §5: a bad sequencer setting raises SordalenError naming the field."""
    with pytest.raises(so.SordalenError, match="arrival"):
        so.Sequencer(corridor_path(), arrival=(-1.0, 1e-3))


def test_help_shows_the_docstrings():
    """Checks proofs/python.md §7: `help()` shows the docstrings of the extension."""
    assert "Section III" in so.Sequencer.__doc__
    assert "GIL" in so.simulate.__doc__
    assert "(N, 2)" in so.PointLaw.commands.__doc__


def test_the_extension_is_one_abi3_module():
    """Checks proofs/python.md §8: the extension is built for the stable ABI of CPython 3.9
    (`abi3-py39`) and loads as `_sordalen.abi3.so`.
    """
    import pathlib
    import re

    from sordalen import _sordalen

    assert pathlib.Path(_sordalen.__file__).name == "_sordalen.abi3.so"
    root = pathlib.Path(__file__).resolve().parents[2]
    cargo = (root / "python" / "Cargo.toml").read_text()
    assert re.search(r'^pyo3 = \{[^}]*features = \["abi3-py39"\]', cargo, re.M), "pyo3 abi3-py39"


def test_the_readme_example_runs(monkeypatch):
    """Checks proofs/python.md §7: the example of python/README.md (and of the top README's
    "From Python"), as pasted, runs."""
    import pathlib
    import re

    root = pathlib.Path(__file__).resolve().parents[2]
    text = (root / "python" / "README.md").read_text()
    code = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    monkeypatch.chdir(root)
    namespace = {}
    exec(compile(code, "README.md", "exec"), namespace)
    assert namespace["uv"].shape == (len(namespace["run"]), 2)
    assert namespace["run"].summary["arrived"]
