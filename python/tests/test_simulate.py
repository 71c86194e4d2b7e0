"""`simulate` against the command line: on every shipped scenario the arrays are bit for bit
the numbers of trajectory.csv and switches.csv, and summary.json is byte for byte the CLI's;
the three forms of a scenario (path, text, dict) run alike; errors name the field."""

import csv
import io
import subprocess
import sys

import numpy as np
import pytest

import sordalen as so
from conftest import SCENARIOS

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = pytest.importorskip("tomli")


def bits(a):
    """The bit patterns of a float64 array: equal exactly when the numbers are identical,
    signed zeros and NaNs included."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def read_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def column(rows, j, kind=float):
    return [kind(r[j]) for r in rows]


@pytest.mark.parametrize("scenario", SCENARIOS, ids=lambda p: p.name)
def test_simulate_is_bit_for_bit_the_cli(cli, scenario, tmp_path):
    """Checks proofs/python.md §1: on every shipped scenario the arrays are trajectory.csv and
    switches.csv bit for bit, summary.json byte for byte.
    """
    out = tmp_path / "out"
    subprocess.run([cli, "simulate", str(scenario), "--out", str(out)], check=True, capture_output=True)
    sim = so.simulate(str(scenario))

    header, rows = read_csv((out / "trajectory.csv").read_text())
    assert header == ["t", "x", "y", "theta", "v", "omega", "index", "phase"]
    assert len(rows) == len(sim) > 0
    for j, name in enumerate(["t", "x", "y", "theta", "v", "omega"]):
        expected = np.array(column(rows, j), dtype=np.float64)
        assert np.array_equal(bits(getattr(sim, name)), bits(expected)), name
    assert np.array_equal(sim.index, np.array(column(rows, 6, int), dtype=np.int64))
    assert list(sim.phase) == column(rows, 7, str)

    header, rows = read_csv((out / "switches.csv").read_text())
    assert header == ["t", "to_index", "v_before", "v_after", "x", "y", "theta"]
    assert len(sim.switches["t"]) == len(rows)
    for j, name in enumerate(header):
        kind = int if name == "to_index" else float
        expected = np.array(column(rows, j, kind), dtype=np.int64 if kind is int else np.float64)
        if kind is int:
            assert np.array_equal(sim.switches[name], expected), name
        else:
            assert np.array_equal(bits(sim.switches[name]), bits(expected)), name

    assert sim.summary_json == (out / "summary.json").read_text()
    assert sim.summary["samples"] == len(sim)


def test_text_dict_and_path_run_alike():
    """Checks proofs/python.md §1: a scenario as a path, TOML text or a dict runs alike, bit for
    bit.
    """
    path = next(p for p in SCENARIOS if p.name == "corridor.toml")
    by_path = so.simulate(path)
    text = path.read_text()
    by_text = so.simulate(text, name="corridor.toml")
    with open(path, "rb") as f:
        by_dict = so.simulate(tomllib.load(f), name="corridor.toml")
    for other in (by_text, by_dict):
        for name in ["t", "x", "y", "theta", "v", "omega"]:
            assert np.array_equal(bits(getattr(by_path, name)), bits(getattr(other, name)))
        assert other.summary_json == by_path.summary_json


def test_a_dict_with_numpy_values_runs():
    """Checks proofs/python.md §1: a dict with numpy values runs."""
    d = {
        "gains": {"gamma": np.float64(1.35), "k": 4.6},
        "start": {"pose": np.array([0.5, 0.5, 1.0])},
        "waypoints": [{"pose": [0.0, 0.0, 0.0]}],
        "simulation": {"duration": 2, "mode": "sampled", "step": 0.01},
    }
    sim = so.simulate(d)
    assert sim.summary["kind"] == "point" and sim.summary["samples"] == len(sim) == 201


def corridor_text(**replace):
    text = next(p for p in SCENARIOS if p.name == "corridor.toml").read_text()
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new, 1)
    return text


def test_errors_name_the_field():
    """Checks proofs/python.md §5: a bad scenario field raises SordalenError starting with the
    field.
    """
    with pytest.raises(so.SordalenError, match=r"^gains\.k"):
        so.simulate(corridor_text(**{"k = 2.0": "k = -2.0"}))
    with pytest.raises(so.SordalenError, match=r"^simulation\.mode"):
        so.simulate(corridor_text(**{'mode = "continuous"': 'mode = "fast"'}))
    with pytest.raises(so.SordalenError, match=r"^gains\.bogus"):
        so.simulate({"gains": {"gamma": 1.0, "k": 1.0, "bogus": 1.0}})


def test_errors_name_the_waypoint():
    """Checks proofs/python.md §5: a bad waypoint raises SordalenError starting with
    `waypoints[i]`.
    """
    d = tomllib.loads(corridor_text())
    d["waypoints"][2]["velocity"] = -0.5  # against the 0.5 before it, without a stop
    with pytest.raises(so.SordalenError, match=r"^waypoints\[\d+\]"):
        so.simulate(d)


def test_a_file_error_starts_with_the_file(tmp_path):
    """Checks proofs/python.md §5: a bad or missing file raises SordalenError starting with the
    file; a non-scenario is a TypeError.
    """
    bad = tmp_path / "bad.toml"
    bad.write_text(corridor_text(**{"k = 2.0": "k = 0"}))
    with pytest.raises(so.SordalenError, match=r"bad\.toml: gains\.k"):
        so.simulate(bad)
    with pytest.raises(so.SordalenError, match="cannot read scenario"):
        so.simulate(str(tmp_path / "missing.toml"))
    with pytest.raises(TypeError):
        so.simulate(42)
