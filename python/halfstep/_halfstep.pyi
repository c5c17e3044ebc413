"""Type stubs of the native module halfstep._halfstep (PyO3). SI units: m, rad, s, N·m.

Every function raises ValueError with the message the ``halfstep`` CLI prints (after
``halfstep: ``) for bad input; the GIL is released while the core computes.
"""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_F64 = npt.NDArray[np.float64]
_Path = Union[str, PathLike]
_Value = Union[bool, int, float, str]

class Scenario:
    """A scenario (body, timing, gait, perturbation, sensing, control), validated on load and set."""

    @staticmethod
    def load(path: _Path) -> Scenario:
        """Reads and validates a scenario file (TOML)."""
    @staticmethod
    def builtin(name: str) -> Scenario:
        """A built-in scenario: "paper-pid" (the CLI's default) or "paper-fuzzy"."""
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Scenario:
        """Parses and validates scenario TOML text; `name` stands for the file in messages."""
    def to_toml(self) -> str:
        """The scenario as TOML text (what `halfstep run FILE` and the workbench read)."""
    def save(self, path: _Path) -> None:
        """Writes to_toml() to `path` atomically."""
    def set(self, path: str, value: _Value) -> None:
        """Sets the leaf at a dotted TOML path (`control.zmp_pid.kp.2.max`), validated as a
        scenario file and as `halfstep sweep --param`; unchanged on ValueError."""
    def get(self, path: str) -> _Value:
        """The leaf at a dotted TOML path."""
    def paths(self) -> List[str]:
        """Every path `set` accepts, in the file's order."""
    def with_values(self, values: Dict[str, _Value]) -> Scenario:
        """A copy with every {path: value} set at once."""
    def inline_fuzzy(self) -> None:
        """Copies the fuzzy system in use into control.fuzzy.inline (its MFs become paths)."""
    def fuzzy_system(self) -> Fis:
        """The fuzzy system the scenario's fuzzy regulator uses."""
    def copy(self) -> Scenario:
        """A copy."""
    @property
    def name(self) -> str:
        """Short name."""
    @property
    def hash(self) -> str:
        """Stable hash of the canonical TOML (16 hex digits)."""
    @property
    def controller(self) -> str:
        """The scenario's local regulator: "pid" or "fuzzy"."""
    @property
    def sample_s(self) -> float:
        """Control sample time, s."""
    @property
    def duration_s(self) -> float:
        """Planned half-step duration, s."""

class Recording:
    """Every sample of one run; arrays float64, one row per recorded sample, SI units."""

    @property
    def t(self) -> _F64:
        """Sample times, s: (samples,)."""
    @property
    def q(self) -> _F64:
        """Joint angles, rad: (samples, 54), paper joint order 1..54."""
    @property
    def v(self) -> _F64:
        """Joint velocities, rad/s: (samples, 54)."""
    @property
    def q_ref(self) -> _F64:
        """Reference joint angles, rad: (samples, 54)."""
    @property
    def u(self) -> _F64:
        """Total actuator input u_ref + du_zmp + du_local: (samples, 54), V (N·m if ideal)."""
    @property
    def u_ref(self) -> _F64:
        """Reference actuator input: (samples, 54), V (N·m if ideal)."""
    @property
    def du_zmp(self) -> _F64:
        """ZMP correction: (samples, 54), V."""
    @property
    def du_local(self) -> _F64:
        """Local correction: (samples, 54), V."""
    @property
    def gains(self) -> _F64:
        """Scheduled gains and k_fuzzy: (samples, len(gain_names)); NaN where undefined."""
    @property
    def gain_names(self) -> List[str]:
        """Column names of `gains`."""
    @property
    def zmp(self) -> _F64:
        """True ZMP, m: (samples, 2)."""
    @property
    def zmp_sensed(self) -> _F64:
        """The ZMP the regulators read, m: (samples, 2)."""
    @property
    def zmp_ref(self) -> _F64:
        """ZMP reference, m: (samples, 2)."""
    @property
    def com(self) -> _F64:
        """Centre of mass, m: (samples, 3)."""
    @property
    def com_vel(self) -> _F64:
        """Centre-of-mass velocity, m/s: (samples, 3)."""
    @property
    def capture_point(self) -> _F64:
        """Capture point, m: (samples, 2)."""
    @property
    def capture_point_ref(self) -> _F64:
        """The reference's capture point, m: (samples, 2)."""
    @property
    def reach_region(self) -> _F64:
        """The region the step reaches, m: (vertices, 2)."""
    @property
    def omega(self) -> float:
        """ω of the capture point, 1/s."""
    @property
    def sample_s(self) -> float:
        """Control sample time, s."""
    @property
    def samples(self) -> int:
        """Rows of every array."""
    @property
    def controller(self) -> str:
        """"baseline", "zmp_only", "pid" or "fuzzy"."""
    @property
    def outcome(self) -> str:
        """The outcome in words."""
    @property
    def metrics(self) -> Dict[str, Any]:
        """The keys and values of `halfstep run --json`."""
    @property
    def core_s(self) -> float:
        """Wall time spent in the core for this run, s."""
    def __len__(self) -> int: ...

class Fis:
    """A fuzzy inference system (Mamdani or Sugeno)."""

    @staticmethod
    def load(path: _Path) -> Fis:
        """Reads .fis, .fll, .toml or .json."""
    @staticmethod
    def paper() -> Fis:
        """The paper's built-in regulator."""
    def eval(self, inputs: npt.ArrayLike) -> _F64:
        """(k,) -> (m,) or (n, k) -> (n, m) crisp outputs; inputs clamped to their ranges."""
    @property
    def inputs(self) -> List[str]:
        """Input names."""
    @property
    def outputs(self) -> List[str]:
        """Output names."""
    @property
    def input_ranges(self) -> _F64:
        """(k, 2) [min, max] per input."""
    @property
    def name(self) -> str:
        """System name."""

class ReferenceCache:
    """Model and reference solved once per distinct body and gait, shared across threads."""

    def __init__(self) -> None: ...
    def __len__(self) -> int: ...

class Sweep:
    """The points of `halfstep sweep` (grid or Latin hypercube); run() gives its lines."""

    def __init__(
        self,
        scenario: Scenario,
        params: Sequence[str],
        controllers: Optional[Sequence[str]] = None,
        random: Optional[int] = None,
        seed: Optional[int] = None,
        cache: Optional[ReferenceCache] = None,
    ) -> None:
        """params as --param (PATH=START:STOP:N | PATH=a,b,c), controllers as --controllers."""
    def __len__(self) -> int: ...
    def indices(self, shard: Optional[str] = None) -> List[int]:
        """Indices of shard "I/N" (None: all), in order."""
    def point(self, index: int) -> Dict[str, Any]:
        """{"index", "params", "controller"} of one point."""
    def run(self, indices: Optional[Sequence[int]] = None, threads: int = 1) -> List[str]:
        """The lines of `indices`, in that order, as `halfstep sweep` writes them."""
    def resume(self, text: str, name: str) -> Tuple[List[int], int]:
        """(done indices, bytes of whole lines) of an output file's text, as --resume reads it."""
    @property
    def cache(self) -> ReferenceCache:
        """The shared reference cache."""
    @property
    def paths(self) -> List[str]:
        """The parameter paths."""

def run(scenario: Scenario, controller: Optional[str] = None, cache: Optional[ReferenceCache] = None) -> Recording:
    """One perturbed run, as `halfstep run --json` (controller None: the scenario's)."""

def compare(scenario: Scenario) -> Dict[str, Any]:
    """The ablation and claims: the dict of `halfstep compare --json`."""

def version() -> str:
    """The halfstep core's version."""

def rnea(q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike, scenario: Optional[Scenario] = None) -> _F64:
    """Joint torques, N·m: (54,) or (n, 54)."""

def aba(q: npt.ArrayLike, v: npt.ArrayLike, tau: npt.ArrayLike, scenario: Optional[Scenario] = None) -> _F64:
    """Joint accelerations, rad/s²: (54,) or (n, 54)."""

def crba(q: npt.ArrayLike, scenario: Optional[Scenario] = None) -> _F64:
    """Joint-space inertia matrix, kg·m²: (54, 54) or (n, 54, 54)."""

def com(q: npt.ArrayLike, scenario: Optional[Scenario] = None) -> _F64:
    """Centre of mass, m: (3,) or (n, 3)."""

def zmp(q: npt.ArrayLike, v: npt.ArrayLike, a: npt.ArrayLike, scenario: Optional[Scenario] = None) -> _F64:
    """ZMP on the ground, m: (2,) or (n, 2); NaN where f_z <= 0."""
