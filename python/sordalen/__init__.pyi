"""Type stubs of sordalen: the Sørdalen–Canudas de Wit law, sequencer, planner and tools."""

import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

__version__: str

__all__ = [
    "PHASES",
    "CircleMap",
    "FitReport",
    "Fitted",
    "Gains",
    "Limits",
    "Path",
    "Planner",
    "PointLaw",
    "Route",
    "Sequencer",
    "Simulation",
    "SordalenError",
    "StepResult",
    "Sweep",
    "Waypoint",
    "merge",
    "robustness",
    "simulate",
]

PoseLike = Union[Tuple[float, float, float], Sequence[float], npt.NDArray[np.float64]]
"""A pose (x [m], y [m], theta [rad]): a tuple, a list or a numpy row."""

Scenario = Union[str, "os.PathLike[str]", Dict[str, Any]]
"""A scenario file path, TOML text (a str with a newline) or a dict in the file's layout."""

PHASES: Tuple[str, ...]
"""The sequencer's phases, in the order of ``Simulation.phase_code``."""

class SordalenError(ValueError):
    """Invalid input: the message names the field, waypoint or route pose at fault."""

@final
class Gains:
    """The gains gamma and k of eqs. (14)-(15), both finite and > 0 [1/s]."""
    def __new__(cls, gamma: float, k: float) -> Gains: ...
    @property
    def gamma(self) -> float: ...
    @property
    def k(self) -> float: ...
    @property
    def h_max(self) -> float:
        """1/(2 max(gamma(1 + pi^2/4), k)) [s]."""

@final
class Limits:
    """Actuator limits, each optional, finite and > 0; velocity limits keep the curvature."""
    def __new__(
        cls,
        *,
        v_max: Optional[float] = None,
        omega_max: Optional[float] = None,
        accel_max: Optional[float] = None,
        alpha_max: Optional[float] = None,
    ) -> Limits: ...
    @property
    def v_max(self) -> Optional[float]: ...
    @property
    def omega_max(self) -> Optional[float]: ...
    @property
    def accel_max(self) -> Optional[float]: ...
    @property
    def alpha_max(self) -> Optional[float]: ...

@final
class Waypoint:
    """p_i: pose, speed v_i [m/s] (0 a stop, < 0 reversing), accuracy eps_i [m], dwell [s]."""
    def __new__(cls, pose: PoseLike, v: float, eps: float, dwell: float = 0.0) -> Waypoint: ...
    @property
    def pose(self) -> Tuple[float, float, float]: ...
    @property
    def v(self) -> float: ...
    @property
    def eps(self) -> float: ...
    @property
    def dwell(self) -> float: ...

@final
class Path:
    """A validated path p_1..p_n with the gains it was validated for."""
    def __new__(cls, waypoints: Sequence[Waypoint], goal: PoseLike, gains: Gains) -> Path: ...
    @property
    def waypoints(self) -> List[Waypoint]: ...
    @property
    def goal(self) -> Tuple[float, float, float]: ...
    @property
    def gains(self) -> Gains: ...
    def poses(self) -> List[Tuple[float, float, float]]: ...
    def __len__(self) -> int: ...

@final
class CircleMap:
    """The circle map of a pose about the reference, eqs. (6)-(13)."""
    @property
    def theta_d(self) -> float: ...
    @property
    def a(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def b1(self) -> float: ...
    @property
    def b2(self) -> float: ...
    @property
    def b2_a(self) -> float: ...

@final
class PointLaw:
    """The Section II point law towards one reference pose, with its arrival rule."""
    def __new__(
        cls,
        gains: Gains,
        reference: PoseLike = ...,  # (0.0, 0.0, 0.0)
        *,
        limits: Optional[Limits] = None,
        arrival: Optional[Tuple[float, float]] = None,
    ) -> PointLaw: ...
    @property
    def gains(self) -> Gains: ...
    @property
    def reference(self) -> Tuple[float, float, float]: ...
    @property
    def arrival_distance(self) -> float: ...
    @property
    def arrival_heading(self) -> float: ...
    def command(self, pose: PoseLike) -> Tuple[float, float]:
        """(v, omega) at the pose, with the arrival rule and the velocity limits."""
    def raw_command(self, pose: PoseLike) -> Tuple[float, float]:
        """Eqs. (14)-(15) alone."""
    def circle_map(self, pose: PoseLike) -> CircleMap: ...
    def commands(self, poses: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """``command`` for each row of an (N, 3) float64 array: (N, 2) of (v, omega)."""
    def circle_maps(self, poses: npt.NDArray[np.float64]) -> Dict[str, npt.NDArray[np.float64]]:
        """``circle_map`` for each row: theta_d, a, alpha, b1, b2, b2_a as (N,) arrays."""

@final
class StepResult:
    """What one sequencer step decided."""
    @property
    def v(self) -> float: ...
    @property
    def omega(self) -> float: ...
    @property
    def command(self) -> Tuple[float, float]: ...
    @property
    def index(self) -> int: ...
    @property
    def phase(self) -> str: ...
    @property
    def a(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def switch(self) -> Optional[str]:
        """"Reached", "Crossed" or None."""
    @property
    def scale(self) -> float: ...

@final
class Sequencer:
    """The Section III sequencer on a path it owns."""
    def __new__(
        cls,
        path: Path,
        *,
        paper: bool = False,
        limits: Optional[Limits] = None,
        arrival: Optional[Tuple[float, float]] = None,
    ) -> Sequencer: ...
    def step(self, t: float, pose: PoseLike) -> StepResult: ...
    @property
    def arrived(self) -> bool: ...
    def reengage(self, t: float) -> None: ...
    def set_speed_limit(
        self, *, absolute: Optional[float] = None, fraction: Optional[float] = None
    ) -> None:
        """|v| <= absolute [m/s], or every speed times fraction in (0, 1]; neither: none."""
    @property
    def speed_limit(self) -> Tuple[str, Optional[float]]: ...
    @property
    def index(self) -> int: ...
    @property
    def phase(self) -> str: ...
    @property
    def target(self) -> Tuple[float, float, float]: ...
    @property
    def path(self) -> Path: ...
    @property
    def arrival_distance(self) -> float: ...
    @property
    def speed_scale(self) -> Optional[float]: ...

@final
class Route:
    """A planned route: validated waypoints, goal, gains and the planned curve."""
    def path(self) -> Path: ...
    @property
    def waypoints(self) -> List[Waypoint]: ...
    @property
    def goal(self) -> Tuple[float, float, float]: ...
    @property
    def gains(self) -> Gains: ...
    @property
    def length(self) -> float: ...
    @property
    def cusps(self) -> int: ...
    def merges(self) -> List[Dict[str, Any]]: ...
    def pose_at(self, s: float) -> Tuple[float, float, float]: ...

RoutePoseLike = Union[PoseLike, Tuple[float, float, float, float]]
DensePoseLike = Union[Tuple[float, float], Tuple[float, float, Optional[float]], Sequence[float]]

@final
class FitReport:
    """What the fit of a dense path did."""
    @property
    def input(self) -> int: ...
    @property
    def pieces(self) -> int: ...
    @property
    def max_deviation(self) -> float: ...
    @property
    def cusps(self) -> List[int]: ...
    @property
    def duplicates(self) -> List[int]: ...
    @property
    def derived_headings(self) -> int: ...

@final
class Fitted:
    """A fitted dense path: its route and the fit's report."""
    @property
    def route(self) -> Route: ...
    @property
    def report(self) -> FitReport: ...

@final
class Planner:
    """Routes from a few poses and a turning radius into validated paths."""
    def __new__(
        cls,
        r_min: float,
        v_cruise: float,
        gains: Gains,
        *,
        omega_max: Optional[float] = None,
        limits: Optional[Limits] = None,
        max_angle: Optional[float] = None,
        eps: Optional[float] = None,
        dwell: Optional[float] = None,
        min_leg_time: Optional[float] = None,
        rate: Optional[float] = None,
        lateral_accel: Optional[float] = None,
    ) -> Planner: ...
    def dubins(self, poses: Sequence[RoutePoseLike]) -> Route: ...
    def reeds_shepp(self, poses: Sequence[RoutePoseLike]) -> Route: ...
    def fit(
        self,
        poses: Union[Sequence[DensePoseLike], npt.NDArray[np.float64]],
        *,
        tolerance: Optional[float] = None,
        heading_tolerance: Optional[float] = None,
    ) -> Fitted:
        """A dense path fitted with lines and arcs of radius >= r_min within tolerance [m]."""
    @property
    def lateral_accel(self) -> Optional[float]: ...
    @property
    def r_min(self) -> float: ...
    @property
    def v_cruise(self) -> float: ...
    @property
    def rate(self) -> float: ...
    @property
    def resolution_length(self) -> float: ...

@dataclass(frozen=True, eq=False)
class Simulation:
    t: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    theta: npt.NDArray[np.float64]
    v: npt.NDArray[np.float64]
    omega: npt.NDArray[np.float64]
    index: npt.NDArray[np.int64]
    phase: npt.NDArray[np.str_]
    phase_code: npt.NDArray[np.uint8]
    switches: Dict[str, np.ndarray]
    summary: Dict[str, Any]
    summary_json: str
    warnings: List[str] = ...
    def __len__(self) -> int: ...

def simulate(
    scenario: Scenario,
    *,
    name: Optional[str] = None,
    directory: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Simulation:
    """Run a scenario as ``sordalen simulate`` does."""

@dataclass(frozen=True, eq=False)
class Sweep:
    runs: Dict[str, np.ndarray]
    cells: List[Dict[str, Any]]
    header: Dict[str, Any]
    shard: Optional[Tuple[int, int]]
    runs_csv: str
    cells_json: str
    svg: str
    table: str
    def write(self, directory: Union[str, "os.PathLike[str]"]) -> None: ...

def robustness(
    scenario: Scenario,
    *,
    runs: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    name: Optional[str] = None,
    directory: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Sweep:
    """Run the [robustness] sweep of a scenario, or its shard (k, n)."""

def merge(shards: Sequence[Union[Sweep, str, "os.PathLike[str]"]]) -> Sweep:
    """Merge shards 1/n..n/n into the whole sweep, byte for byte."""
