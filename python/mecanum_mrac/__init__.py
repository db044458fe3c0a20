"""A four-Mecanum-wheel robot on an inclined plane under Model Reference Adaptive Control.

The simulator, sweeps and rendered frames of mecanum-mrac, from the same Rust core as its command line: a
Python result and the command line's are the same numbers, bit for bit. SI units and radians throughout.

>>> import mecanum_mrac as mm
>>> run = mm.simulate(mm.Scenario.load("paper-slope"))
>>> run["theta_hat1"][-1]   # the mass estimate at the end, kg

See ``docs/PYTHON.md`` in the repository for the whole API.
"""

from __future__ import annotations

import atexit
import json
import os
import shutil
import tempfile
from dataclasses import dataclass
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import Checkpoint, ParamError, RenderError, Scenario, ScenarioError

__version__ = _native.__version__

__all__ = [
    "Checkpoint",
    "ParamError",
    "RenderError",
    "Run",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "Snapshot",
    "columns",
    "render",
    "scenarios",
    "simulate",
    "sweep",
    "video",
]

ScenarioLike = Union[Scenario, str]
Compare = Union[None, bool, Mapping[str, Any], Sequence[str]]


def _scenario(scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None) -> Scenario:
    """A Scenario from a Scenario, a built-in name or a path, with ``overrides`` set in order."""
    if isinstance(scenario, str):
        scenario = Scenario.load(scenario)
    elif not isinstance(scenario, Scenario):
        raise TypeError(f"scenario: expected a Scenario or a name/path, got {type(scenario).__name__}")
    if overrides:
        scenario = scenario.copy().set(dict(overrides))
    return scenario


def _value_text(value: Any) -> str:
    """A Python value as the TOML text of a ``--compare-set KEY=VALUE``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_value_text(v) for v in value) + "]"
    return repr(float(value)) if isinstance(value, (float, np.floating)) else str(value)


def _compare(compare: Compare) -> Optional[List[str]]:
    """The ``--compare-set`` arguments for ``compare``: None (no second robot), True (the scenario's own
    ``[compare]``, or adaptation off), a mapping of fields to values, or ``"key=value"`` strings."""
    if compare is None or compare is False:
        return None
    if compare is True:
        return []
    if isinstance(compare, Mapping):
        return [f"{k}={_value_text(v)}" for k, v in compare.items()]
    if isinstance(compare, str):
        return [compare]
    return [str(c) for c in compare]


def _ensure_runtime_dir() -> None:
    """Points ``XDG_RUNTIME_DIR`` at a private (0700) directory, removed at exit, when it is unset or empty, as
    the command line does for the commands that draw: without one, the Wayland client library that Mesa's
    Vulkan drivers load prints "error: XDG_RUNTIME_DIR is invalid or not set" although nothing is wrong."""
    if os.environ.get("XDG_RUNTIME_DIR"):
        return
    path = tempfile.mkdtemp(prefix="mecanum-mrac-runtime-")
    os.environ["XDG_RUNTIME_DIR"] = path
    atexit.register(shutil.rmtree, path, True)


def scenarios() -> Dict[str, str]:
    """The built-in scenarios: name → title, in the command line's order."""
    return dict(_native.scenarios())


def columns() -> List[str]:
    """The columns of a run, in the CSV's order (``t``, ``x`` … ``theta_hat7``, ``V``, ``rho``, ``info_min``)."""
    return list(_native.columns())


class Run(Mapping[str, np.ndarray]):
    """One robot's run: every CSV column as a float64 array by its CSV name (``run["theta_hat1"]``, ``run.t``),
    the metrics as ``simulate --metrics`` writes them, and the second robot's ``Run`` when one was asked for.

    A run that diverged holds the samples up to the last finite state; ``divergence`` says why it stopped.
    """

    def __init__(self, raw: Dict[str, Any], metrics: Dict[str, Any]):
        self._columns: Dict[str, np.ndarray] = raw["columns"]
        for array in self._columns.values():
            array.flags.writeable = False
        self.metrics: Dict[str, Any] = metrics
        self.divergence: Optional[str] = raw["divergence"]
        self.label: Optional[str] = raw.get("label")
        self.compare: Optional[Run] = None

    @property
    def completed(self) -> bool:
        """The run reached the scenario's duration without diverging."""
        return self.divergence is None

    @property
    def t(self) -> np.ndarray:
        """Sample times, s."""
        return self._columns["t"]

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; the columns are {', '.join(self._columns)}") from None

    def __getattr__(self, name: str) -> np.ndarray:
        columns = self.__dict__.get("_columns", {})
        if name in columns:
            return columns[name]
        raise AttributeError(name)

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def __repr__(self) -> str:
        end = self.t[-1] if len(self.t) else 0.0
        state = "completed" if self.completed else f"diverged: {self.divergence}"
        return f"<Run {len(self.t)} samples to t = {end:g} s, {state}>"

    def to_pandas(self):
        """The columns as a pandas DataFrame (pandas must be installed)."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Run.to_pandas needs pandas: pip install pandas") from e
        return pd.DataFrame(dict(self._columns))

    def to_polars(self):
        """The columns as a polars DataFrame (polars must be installed)."""
        try:
            import polars as pl
        except ImportError as e:
            raise ImportError("Run.to_polars needs polars: pip install polars") from e
        return pl.DataFrame(dict(self._columns))


def simulate(
    scenario: ScenarioLike,
    sample_hz: float = 100.0,
    compare: Compare = None,
    overrides: Optional[Mapping[str, Any]] = None,
) -> Run:
    """Runs ``scenario`` from t = 0 to its duration, sampled ``sample_hz`` times per simulated second (it must
    divide 1/sim.dt), as ``mecanum-mrac simulate`` does.

    ``compare`` asks for a second robot: True for the scenario's ``[compare]`` (or adaptation off), or its
    fields to change, as a mapping or ``"key=value"`` strings (``--compare-set``). ``overrides`` are ``--set``
    fields applied to ``scenario`` first.

    Raises ``ScenarioError`` or ``ParamError`` (both ``ValueError``) with the command line's message, and
    ``KeyboardInterrupt`` on Ctrl-C. The GIL is released while it runs.
    """
    raw = _native.simulate(_scenario(scenario, overrides), float(sample_hz), _compare(compare))
    metrics = json.loads(raw["metrics"])
    second_metrics = metrics.get("compare")
    run = Run(raw, metrics)
    if raw["compare"] is not None:
        run.compare = Run(raw["compare"], second_metrics or {})
    return run


@dataclass(frozen=True)
class Snapshot:
    """One instant of a ``Simulation``: state, reference, forces, limits, estimates and V."""

    t_s: float
    """Simulated time, s."""
    pose: np.ndarray
    """q = (x, y, φ): m, m, rad."""
    velocity_b: np.ndarray
    """Body-frame velocity (v_bx, v_by, ω): m/s, m/s, rad/s."""
    desired_pose: np.ndarray
    """q_d: m, m, rad."""
    pose_error: np.ndarray
    """q − q_d: m, m, rad."""
    s: np.ndarray
    """The sliding variable s = ė + Λe."""
    command_n: np.ndarray
    """Wheel forces u the controller asked for, N."""
    applied_n: np.ndarray
    """Wheel forces u_s the tyres delivered (saturated at μN), N."""
    limits_n: np.ndarray
    """Friction limits μN_i, N."""
    normal_n: np.ndarray
    """Normal forces N_i, N."""
    wheel_speed_m_s: np.ndarray
    """Wheel rim speeds, m/s."""
    theta_hat: np.ndarray
    """The estimate θ̂ (θ̂₁ is the mass, kg)."""
    theta: np.ndarray
    """The true θ."""
    lyapunov: float
    """V."""
    rho: float
    """Feasibility ρ (1: every wheel at its limit)."""
    info_min: float
    """λ_min of the windowed information matrix."""
    last_event: Optional[str]
    """The name of the last event that fired, if any."""


class Simulation:
    """One robot stepped from Python, with the viewer's live edits and exact checkpoints.

    >>> sim = mm.Simulation("paper-slope")
    >>> sim.run_until(10.0); sim.set_plant(slope_rad=0.2); sim.impulse(p_x=5.0)
    >>> sim.snapshot().theta_hat
    """

    def __init__(self, scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None):
        self.scenario = _scenario(scenario, overrides)
        self._sim = _native.Simulation(self.scenario)

    def step(self, n: int = 1) -> "Simulation":
        """Takes ``n`` integration steps (GIL released; ``KeyboardInterrupt`` on Ctrl-C, ``RuntimeError`` if the
        state diverges)."""
        self._sim.step(int(n))
        return self

    def run_until(self, t_s: float) -> "Simulation":
        """Steps to the step nearest ``t_s`` (s), which must not be before now."""
        self._sim.run_until(float(t_s))
        return self

    def snapshot(self) -> Snapshot:
        """The current instant."""
        return Snapshot(**self._sim.snapshot())

    def set_plant(self, **changes: Any) -> None:
        """Changes the world the controller is not told about: ``mass_kg``, ``inertia_kg_m2``, ``cog_m``,
        ``slope_rad``, ``friction``, ``gravity_m_s2``. ``ParamError`` names a value out of range."""
        self._sim.set_plant(**changes)

    def set_gains(self, lam=None, k=None, gamma=None) -> None:
        """Changes the gains: ``lam`` (λ_x, λ_y, λ_φ), ``k`` (K_x, K_y, K_φ), ``gamma`` (Γ₁ … Γ₇)."""
        as_list = lambda v: None if v is None else [float(x) for x in v]  # noqa: E731
        self._sim.set_gains(as_list(lam), as_list(k), as_list(gamma))

    def impulse(self, p_x: float = 0.0, p_y: float = 0.0, l_z: float = 0.0) -> None:
        """A push now: ``p_x``, ``p_y`` N·s along the body's x and y, ``l_z`` N·m·s about the vertical."""
        self._sim.impulse(float(p_x), float(p_y), float(l_z))

    def checkpoint(self) -> Checkpoint:
        """The exact state now; ``restore`` continues from it bit for bit."""
        return self._sim.checkpoint()

    def restore(self, checkpoint: Checkpoint) -> None:
        """Goes to ``checkpoint`` (taken from this simulation), with the plant and gains it had."""
        self._sim.restore(checkpoint)

    @property
    def t_s(self) -> float:
        """Simulated time, s."""
        return self._sim.t_s

    @property
    def state(self) -> np.ndarray:
        """The state x now: pose q (x, y, φ), body velocity (v_bx, v_by, ω), θ̂ (7): 13 values."""
        return self._sim.state

    def derivative(self, t_s: float, x) -> np.ndarray:
        """The closed loop's right-hand side ẋ = f(t, x): what ``step`` integrates (by RK4 at sim.dt), for another
        integrator such as ``scipy.integrate.solve_ivp`` (the projection box and events are not part of it)."""
        return self._sim.derivative(float(t_s), [float(v) for v in x])

    @property
    def step_count(self) -> int:
        """Steps taken."""
        return self._sim.step_count

    @property
    def dt_s(self) -> float:
        """Integration step, s."""
        return self._sim.dt_s

    def __repr__(self) -> str:
        return f"<Simulation of {self.scenario.spec!r} at t = {self.t_s:g} s>"


def sweep(
    scenario: ScenarioLike,
    vary: Mapping[str, str],
    jobs: Optional[int] = None,
    random: Optional[int] = None,
    seed: int = 0,
    as_frame: bool = False,
    yes: bool = False,
):
    """Runs ``mecanum-mrac sweep`` over ``vary`` (field → spec, the ``--vary KEY=SPEC`` grammar, e.g.
    ``{"controller.k[*]": "lin:20:200:20"}``) on ``jobs`` threads (None: one per core), the grid or ``random``
    samples drawn with ``seed``.

    Returns the ``sweep.csv`` table: a dict of column name → float64 array (a list of str for a column that is
    not all numbers), or a pandas DataFrame with ``as_frame=True``. The rows are the command line's rows.
    """
    table = _native.sweep(
        _scenario(scenario), [(str(k), str(v)) for k, v in vary.items()], jobs, random, int(seed), bool(yes)
    )
    if as_frame:
        import pandas as pd

        return pd.DataFrame(table)
    return table


def render(
    scenario: ScenarioLike,
    times_s: Sequence[float],
    size: Tuple[int, int] = (1280, 720),
    hud: bool = False,
    camera: str = "default",
    compare: Compare = None,
    msaa: int = 4,
    backend: str = "auto",
) -> List[np.ndarray]:
    """Frames of ``scenario`` at ``times_s`` (non-decreasing, s) from the headless renderer ``render`` uses (Mesa's
    software adapters where there is no GPU): ``uint8`` arrays of shape (height, width, 4), RGBA.

    ``camera``: default, chase, top, side, or ``"AZIMUTH_DEG,ELEVATION_DEG,DISTANCE_M"``. The camera follows
    the robot from frame to frame, so the times of ``render --fps F`` give its frames exactly. Where
    ``XDG_RUNTIME_DIR`` is unset, it is pointed at a private directory first (as the command line does).
    """
    _ensure_runtime_dir()
    return _native.render(
        _scenario(scenario),
        [float(t) for t in times_s],
        (int(size[0]), int(size[1])),
        bool(hud),
        str(camera),
        _compare(compare),
        int(msaa),
        str(backend),
    )


def video(
    scenario: ScenarioLike,
    path,
    fps: float = 30.0,
    start_s: float = 0.0,
    end_s: Optional[float] = None,
    size: Tuple[int, int] = (1280, 720),
    hud: bool = False,
    camera: str = "default",
    compare: Compare = None,
    msaa: int = 4,
    backend: str = "auto",
) -> int:
    """Writes a video (MP4, WebM or GIF by ``path``'s extension) through ``render --video``'s path, ffmpeg
    included; the file appears whole or not at all. Returns the number of frames."""
    _ensure_runtime_dir()
    return _native.video(
        _scenario(scenario),
        str(path),
        float(fps),
        float(start_s),
        None if end_s is None else float(end_s),
        (int(size[0]), int(size[1])),
        bool(hud),
        str(camera),
        _compare(compare),
        int(msaa),
        str(backend),
    )
