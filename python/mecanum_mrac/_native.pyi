"""Types of the native module (Rust, PyO3); use it through ``mecanum_mrac``."""

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class ScenarioError(ValueError):
    """A scenario that cannot be loaded or a setting it refuses (the command line's message)."""

class ParamError(ValueError):
    """A value out of its range: the field, the value and the valid range."""

class RenderError(RuntimeError):
    """No graphics adapter, a size beyond it, a device error, or ffmpeg failing."""

class Scenario:
    """A loaded, validated scenario: a built-in, a file or TOML text, with ``--set`` overrides in order."""

    @staticmethod
    def load(spec: str, overrides: Sequence[str] = ...) -> "Scenario":
        """A built-in scenario by name or a file by path, with ``"key=value"`` overrides applied in order."""
    @staticmethod
    def from_toml(text: str, name: str = "text") -> "Scenario":
        """A scenario from TOML text (missing fields take the defaults)."""
    def set(self, key: Union[str, Mapping[str, Any]], value: Any = None) -> "Scenario":
        """Sets ``key`` to ``value`` (or every item of a dict), in place; returns the scenario itself."""
    def copy(self) -> "Scenario": ...
    def __copy__(self) -> "Scenario": ...
    def to_toml(self) -> str:
        """TOML text that loads back to the same scenario."""
    def warnings(self) -> List[str]: ...
    @property
    def slug(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def spec(self) -> str: ...
    @property
    def overrides(self) -> List[str]: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def dt_s(self) -> float: ...

class Checkpoint:
    """An exact state with the plant and controller it had."""

    @property
    def t_s(self) -> float: ...

class Simulation:
    def __init__(self, scenario: Scenario) -> None: ...
    def step(self, n: int = 1) -> None: ...
    def run_until(self, t_s: float) -> None: ...
    def snapshot(self) -> Dict[str, Any]: ...
    def set_plant(self, **changes: Any) -> None: ...
    def set_gains(
        self,
        lam: Optional[List[float]] = None,
        k: Optional[List[float]] = None,
        gamma: Optional[List[float]] = None,
    ) -> None: ...
    def impulse(self, p_x: float = 0.0, p_y: float = 0.0, l_z: float = 0.0) -> None: ...
    def checkpoint(self) -> Checkpoint: ...
    def restore(self, checkpoint: Checkpoint) -> None: ...
    def derivative(self, t_s: float, x: List[float]) -> npt.NDArray[np.float64]: ...
    @property
    def state(self) -> npt.NDArray[np.float64]: ...
    @property
    def t_s(self) -> float: ...
    @property
    def step_count(self) -> int: ...
    @property
    def dt_s(self) -> float: ...

def scenarios() -> List[Tuple[str, str]]: ...
def columns() -> List[str]: ...
def simulate(scenario: Scenario, sample_hz: float = 100.0, compare: Optional[List[str]] = None) -> Dict[str, Any]: ...
def time_rust_run(scenario: Scenario, sample_hz: float = 100.0) -> float: ...
def sweep(
    scenario: Scenario,
    vary: List[Tuple[str, str]],
    jobs: Optional[int] = None,
    random: Optional[int] = None,
    seed: int = 0,
    yes: bool = False,
) -> Dict[str, Union[npt.NDArray[Any], List[str]]]: ...
def render(
    scenario: Scenario,
    times_s: List[float],
    size: Tuple[int, int] = (1280, 720),
    hud: bool = False,
    camera: str = "default",
    compare: Optional[List[str]] = None,
    msaa: int = 4,
    backend: str = "auto",
) -> List[npt.NDArray[np.uint8]]: ...
def video(
    scenario: Scenario,
    path: str,
    fps: float = 30.0,
    start_s: float = 0.0,
    end_s: Optional[float] = None,
    size: Tuple[int, int] = (1280, 720),
    hud: bool = False,
    camera: str = "default",
    compare: Optional[List[str]] = None,
    msaa: int = 4,
    backend: str = "auto",
) -> int: ...
