"""Properties of the Python surface (hypothesis): `Sequencer.step` raises nothing and commands
finite numbers on finite input; the batch functions equal the element-wise calls, bit for bit."""

import math

import numpy as np
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

import sordalen as so

finite = st.floats(allow_nan=False, allow_infinity=False)
# Poses a cart visits, and beyond: every scale from round-off to far beyond a map.
coordinate = st.one_of(
    st.floats(-1e3, 1e3, allow_nan=False),
    st.floats(-1e-9, 1e-9, allow_nan=False),
    finite,
)
pose = st.tuples(coordinate, coordinate, finite)


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def corridor():
    half = math.pi / 2
    legs = [
        so.Waypoint((1.0, 1.0, half), 0.0, 0.001),
        so.Waypoint((1.0, 2.0, half), 0.5, 0.01),
        so.Waypoint((2.0, 3.0, 0.0), 0.5, 0.01),
    ]
    return so.Path(legs, (4.0, 3.0, 0.0), so.Gains(2.0, 2.0))


PATH = corridor()


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(finite, pose), min_size=1, max_size=40), st.booleans())
def test_sequencer_step_is_finite_on_finite_input(steps, paper):
    """Checks proofs/python.md §6: `Sequencer.step` raises nothing and commands finite numbers on
    drawn finite input.
    """
    seq = so.Sequencer(PATH, paper=paper)
    for t, q in steps:
        s = seq.step(t, q)
        assert math.isfinite(s.v) and math.isfinite(s.omega), (t, q, s)
        assert 1 <= s.index <= 4 and s.phase in so.PHASES


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(finite, pose), min_size=1, max_size=20))
def test_sequencer_step_under_limits_is_finite_and_within_them(steps):
    """Checks proofs/python.md §6: under limits, `Sequencer.step` raises nothing and stays within
    them on drawn finite input.
    """
    seq = so.Sequencer(PATH, limits=so.Limits(v_max=0.3, omega_max=0.5))
    for t, q in steps:
        s = seq.step(t, q)
        assert abs(s.v) <= 0.3 and abs(s.omega) <= 0.5, (t, q, s)


law_strategy = st.builds(
    lambda g, k, r, lim: so.PointLaw(
        so.Gains(g, k), r, limits=so.Limits(v_max=0.5, omega_max=1.0) if lim else None
    ),
    st.floats(1e-3, 1e3),
    st.floats(1e-3, 1e3),
    st.tuples(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6), st.floats(-4.0, 4.0)),
    st.booleans(),
)
poses_strategy = st.integers(0, 64).flatmap(
    lambda n: arrays(np.float64, (n, 3), elements=coordinate)
)


@settings(max_examples=300, deadline=None)
@given(law_strategy, poses_strategy)
def test_batch_commands_equal_the_elementwise_calls(law, poses):
    """Checks proofs/python.md §4: `PointLaw.commands` equals the element-wise `command`, bit for
    bit.
    """
    batch = law.commands(poses)
    assert batch.shape == (len(poses), 2) and batch.dtype == np.float64
    one_by_one = np.array([law.command(row) for row in poses], dtype=np.float64).reshape(-1, 2)
    assert np.array_equal(bits(batch), bits(one_by_one))


@settings(max_examples=300, deadline=None)
@given(law_strategy, poses_strategy)
def test_batch_circle_maps_equal_the_elementwise_calls(law, poses):
    """Checks proofs/python.md §4: `PointLaw.circle_maps` equals the element-wise `circle_map`, bit
    for bit.
    """
    batch = law.circle_maps(poses)
    maps = [law.circle_map(row) for row in poses]
    for name in ("theta_d", "a", "alpha", "b1", "b2", "b2_a"):
        expected = np.array([getattr(z, name) for z in maps], dtype=np.float64)
        assert batch[name].shape == (len(poses),)
        assert np.array_equal(bits(batch[name]), bits(expected)), name


@settings(max_examples=50, deadline=None)
@given(law_strategy, poses_strategy)
def test_batch_takes_non_contiguous_arrays(law, poses):
    """Checks proofs/python.md §4: a strided (non-contiguous) array gives the batch of its
    contiguous copy, bit for bit.
    """
    wide = np.zeros((len(poses), 6))
    wide[:, ::2] = poses  # a strided view: every other column
    assert np.array_equal(bits(law.commands(wide[:, ::2])), bits(law.commands(poses)))


# Fields of a scenario dict, how the error names them (waypoints counted from 1, as p_i), and
# values out of their range: every field refuses NaN and infinities; the gains, the accuracy and
# the step refuse <= 0, the overrun < 0, coordinates beyond 1e12 m; headings take any finite value.
non_finite = st.sampled_from([float("nan"), float("inf"), float("-inf")])
not_positive = st.one_of(non_finite, st.floats(max_value=0.0, allow_nan=False))
negative = st.one_of(non_finite, st.floats(max_value=-1e-300, allow_nan=False))
too_far = st.one_of(non_finite, st.floats(min_value=1.0000001e12), st.floats(max_value=-1.0000001e12))
BAD_FIELDS = [
    (("gains", "gamma"), "gains.gamma", not_positive),
    (("gains", "k"), "gains.k", not_positive),
    (("gains", "lambda_start"), "gains.lambda_start", not_positive),
    (("gains", "overrun"), "gains.overrun", negative),
    (("simulation", "duration"), "simulation.duration", not_positive),
    (("simulation", "step"), "simulation.step", not_positive),
    (("waypoints", 0, "accuracy"), "waypoints[1].accuracy", not_positive),
    (("waypoints", 2, "accuracy"), "waypoints[3].accuracy", not_positive),
    (("start", "pose", 0), "start.pose.x", too_far),
    (("start", "pose", 2), "start.pose.theta", non_finite),
    (("waypoints", 1, "pose", 1), "waypoints[2].pose.y", too_far),
    (("waypoints", 4, "pose", 0), "waypoints[5].pose.x", too_far),
]


def corridor_dict():
    import pathlib

    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib

    with open(pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "corridor.toml", "rb") as f:
        return tomllib.load(f)


CORRIDOR = corridor_dict()


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_a_bad_value_raises_an_error_naming_its_field(data):
    """Checks proofs/python.md §5: a drawn bad value of a scenario field raises SordalenError
    starting with the field.
    """
    import copy

    import pytest

    path, name, values = data.draw(st.sampled_from(BAD_FIELDS))
    bad = data.draw(values)
    d = copy.deepcopy(CORRIDOR)
    target = d
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = bad
    with pytest.raises(so.SordalenError) as e:
        so.simulate(d)
    assert str(e.value).startswith(name + ":"), (name, bad, str(e.value))
