"""The dense fit and the speed limit from Python: `Planner.fit` on a grid planner's path, its
errors naming the input pose, a `[dense]` scenario simulated bit for bit as the command line
does, and `Sequencer.set_speed_limit`."""

import math
import subprocess

import numpy as np
import pytest

import sordalen as so
from conftest import ROOT
from test_api import advance
from test_simulate import bits, read_csv

def dense_poses():
    """A quarter circle of radius 2 m and a straight line after it, a pose every 2 cm, no
    headings: a recorded drive."""
    a = np.arange(0, 158) * 0.01
    arc = np.column_stack([2.0 * np.sin(a), 2.0 - 2.0 * np.cos(a)])
    end = arc[-1]
    line = np.column_stack([np.full(100, end[0]), end[1] + 0.02 * np.arange(1, 101)])
    return np.vstack([arc, line])


def dense_csv():
    return "x,y\n" + "".join(f"{float(x)!r},{float(y)!r}\n" for x, y in dense_poses())


def planner():
    return so.Planner(0.3, 0.3, so.Gains(2.0, 2.0), eps=0.02)


def test_a_dense_path_is_fitted_within_its_tolerance_and_followed():
    """Checks proofs/python.md §7: a dense path is fitted within its tolerance and followed to
    arrival from Python.
    """
    poses = dense_poses()
    fitted = planner().fit(poses)
    r = fitted.report
    assert r.input == len(poses) and r.pieces >= 1 and r.max_deviation <= 0.01
    assert fitted.route.length > 0
    seq = so.Sequencer(fitted.route.path())
    q = (poses[0][0], poses[0][1], fitted.route.pose_at(0.0)[2])
    h = 0.02
    for k in range(int(120 / h)):
        s = seq.step(k * h, q)
        q = advance(q, s.v, s.omega, h)
        if seq.arrived:
            break
    assert seq.arrived
    goal = fitted.route.goal
    assert math.hypot(q[0] - goal[0], q[1] - goal[1]) < 1e-3


def test_headings_given_or_left_out():
    """Checks proofs/python.md §7: headings may be given, None or left out; left out they are
    derived.
    """
    line = [(0.05 * i, 0.0) for i in range(40)]
    with_none = [(x, y, None) for x, y in line]
    with_heading = [(x, y, 0.0) for x, y in line]
    a = planner().fit(line)
    b = planner().fit(with_none)
    c = planner().fit(np.array(with_heading))
    assert a.report == b.report
    assert a.report.derived_headings == len(line) and c.report.derived_headings == 0


def test_fit_errors_name_the_input_pose():
    """Checks proofs/python.md §5: a bad input pose or fit setting raises SordalenError naming it."""
    poses = [(0.05 * i, 0.0) for i in range(40)]
    poses[5] = (float("nan"), 0.0)
    with pytest.raises(so.SordalenError, match=r"\b5\b"):
        planner().fit(poses)
    with pytest.raises(so.SordalenError, match="tolerance"):
        planner().fit(poses, tolerance=-1.0)
    with pytest.raises(TypeError):
        planner().fit([(1.0,)])


DENSE = """[gains]
gamma = 2.0
k = 2.0

[planner]
kind = "fit"
radius = 0.3
cruise = 0.3
accuracy = 0.02

[simulation]
duration = 60.0
mode = "sampled"
step = 0.02

[dense]
file = "drive.csv"
"""


def test_a_dense_scenario_is_bit_for_bit_the_cli(cli, tmp_path):
    """Checks proofs/python.md §1: a `[dense]` scenario simulates bit for bit as `sordalen
    simulate`, from a file or text with a directory.
    """
    (tmp_path / "drive.csv").write_text(dense_csv())
    scenario = tmp_path / "drive.toml"
    scenario.write_text(DENSE)
    out = tmp_path / "out"
    subprocess.run([cli, "simulate", str(scenario), "--out", str(out)], check=True, capture_output=True)
    sim = so.simulate(scenario)
    header, rows = read_csv((out / "trajectory.csv").read_text())
    for j, name in enumerate(["t", "x", "y", "theta", "v", "omega"]):
        assert np.array_equal(bits(getattr(sim, name)), bits([float(r[j]) for r in rows])), name
    assert list(sim.phase) == [r[7] for r in rows]
    assert sim.summary_json == (out / "summary.json").read_text()
    # As text, the pose file is read relative to `directory`; without one a relative file is refused.
    by_text = so.simulate(DENSE, name="drive.toml", directory=tmp_path)
    assert by_text.summary_json == sim.summary_json
    with pytest.raises(so.SordalenError, match="dense"):
        so.simulate(DENSE)


def test_the_speed_limit_is_blended_in_and_kept():
    """Checks proofs/python.md §7: a speed limit set while running is blended in without a jump and
    kept.
    """
    gains = so.Gains(2.0, 2.0)
    path = so.Path([so.Waypoint((0.0, 0.0, 0.0), 0.5, 0.001)], (3.0, 0.0, 0.0), gains)
    seq = so.Sequencer(path)
    assert seq.speed_limit == ("none", None)
    q, h, last = (0.0, 0.0, 0.0), 0.02, 0.0
    for k in range(2000):
        if k == 100:
            seq.set_speed_limit(absolute=0.2)
        s = seq.step(k * h, q)
        assert abs(s.v - last) < 0.05  # no jump
        if k >= 200:
            assert s.v <= 0.2 * (1 + 1e-15)
        last = s.v
        q = advance(q, s.v, s.omega, h)
    assert seq.speed_limit == ("absolute", 0.2)
    assert seq.arrived
    seq.set_speed_limit(fraction=0.5)
    assert seq.speed_limit == ("fraction", 0.5)
    seq.set_speed_limit()
    assert seq.speed_limit == ("none", None)


def test_speed_limit_errors():
    """Checks proofs/python.md §5: a bad speed limit raises SordalenError."""
    path = so.Path([so.Waypoint((0.0, 0.0, 0.0), 0.5, 0.001)], (3.0, 0.0, 0.0), so.Gains(2.0, 2.0))
    seq = so.Sequencer(path)
    with pytest.raises(so.SordalenError):
        seq.set_speed_limit(fraction=0.0)
    with pytest.raises(so.SordalenError):
        seq.set_speed_limit(absolute=-1.0)
    with pytest.raises(so.SordalenError, match="not both"):
        seq.set_speed_limit(absolute=0.2, fraction=0.5)


def test_an_internal_error_is_an_exception_not_a_panic():
    """Checks proofs/python.md §5: a panic of the library is a RuntimeError naming the call.

    A case of the FFI's fuzz target on which `Planner::fit` panicked (proofs/ffi.md §4):
    subnormal settings and coordinates. From Python a panic of the library is a RuntimeError
    naming the call (an `Exception`), never PyO3's PanicException, which derives from
    BaseException and would escape `except Exception`; a route error or a route is fine too."""
    planner = so.Planner(1.265e-321, 1.4417760397e-314, so.Gains(1.68877e-319, 3.06953737e-315))
    poses = [
        (2.64424604e-314, 2.715491650646e-312, 3.4732834359435e-310),
        (4.859561154262343e-305, 3.67105271837e-312, 1.0),
    ]
    try:
        planner.fit(poses, tolerance=1.776582408901844e-307, heading_tolerance=3.033155889202398e-144)
    except RuntimeError as e:
        assert str(e).startswith("Planner.fit: internal error"), str(e)
    except so.SordalenError:
        pass
