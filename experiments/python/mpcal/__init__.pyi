# Type stubs of the Python module mpcal (the compiled mpcal._mpcal and its package).
# A table is a pandas DataFrame, or a dict of numpy arrays when pandas is absent.

import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Table = Any  # pandas.DataFrame | dict[str, np.ndarray]
ArrayLike = npt.ArrayLike
PathLike = Union[str, os.PathLike]

class ConfigError(ValueError):
    """A bad study, key, value, argument or input file (the CLI's exit 2)."""

class CalibrationError(RuntimeError):
    """A log that cannot be calibrated as asked (the CLI's exit 1)."""

class Study:
    """A study as a value: what a study file says, validated."""

    @staticmethod
    def from_yaml(path: PathLike) -> Study: ...
    @staticmethod
    def from_dict(d: dict) -> Study: ...
    def set(self, key: str, value: Any) -> Study: ...
    def copy(self) -> Study: ...
    def to_yaml(self) -> str: ...
    def crlb(self) -> Table: ...
    def run(
        self,
        trials: Optional[int] = None,
        threads: Optional[int] = None,
        progress: bool = True,
        out: Optional[PathLike] = None,
    ) -> RunResult: ...
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def trials(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def source(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...

class RunResult:
    """What Study.run computed: the tables mpcal run writes."""

    @property
    def summary(self) -> Optional[Table]: ...
    @property
    def navigation(self) -> Optional[Table]: ...
    @property
    def trials(self) -> Optional[Table]: ...
    @property
    def report(self) -> Optional[str]: ...
    @property
    def files(self) -> dict[str, str]: ...
    @property
    def trials_done(self) -> int: ...
    @property
    def failed_fits(self) -> int: ...
    @property
    def wall_seconds(self) -> float: ...

class Calibration:
    """A calibration from calibrate(): calibration.json's numbers."""

    @property
    def sensor(self) -> str: ...
    @property
    def notes(self) -> list[str]: ...
    @property
    def json(self) -> dict: ...
    @property
    def covariance(
        self,
    ) -> Union[np.ndarray, Tuple[np.ndarray, np.ndarray]]: ...
    def to_json(self) -> str: ...
    def apply(
        self, readings: ArrayLike, gyro: Optional[ArrayLike] = None
    ) -> Union[np.ndarray, Tuple[np.ndarray, np.ndarray]]: ...

def calibrate(
    t: ArrayLike,
    acc: Optional[ArrayLike] = None,
    gyro: Optional[ArrayLike] = None,
    *,
    sensor: Optional[str] = None,
    units: str = "counts",
    method: Optional[str] = None,
    nominal_scale: Optional[Union[float, Sequence[float]]] = None,
    nominal_unit: Optional[str] = None,
    gravity_mps2: Optional[float] = None,
    turntable_rate_dps: Optional[float] = None,
    init_static_s: Optional[float] = None,
    min_interval_s: Optional[float] = None,
    window_s: Optional[float] = None,
    threshold: Optional[float] = None,
    reject_outliers: bool = False,
    weighting: str = "diagonal",
    gyro_units: Optional[str] = None,
    gyro_nominal_scale: Optional[Union[float, Sequence[float]]] = None,
    gyro_nominal_unit: Optional[str] = None,
    gyro_bias: Optional[str] = None,  # "all-rests" (the default) or "initial-rest"
    # "estimate" (the default), "none", or the gyroscope stream's delay in seconds
    gyro_time_offset: Optional[Union[str, float]] = None,
) -> Calibration: ...

class Design:
    """The best design mpcal design finds."""

    directions: np.ndarray
    method: str
    criterion: str
    a: Optional[float]
    d: Optional[float]
    condition_number: Optional[float]
    rank: int
    evaluations: int
    csv: str

def design(
    positions: int,
    *,
    criterion: str = "A",
    method: str = "mpm",
    max_tilt_deg: Optional[float] = None,
    reachable: str = "",
    starts: int = 32,
    seed: int = 1,
) -> Design: ...

class Plan:
    """The shortest procedure mpcal plan finds."""

    reached: bool
    best: Optional[dict]
    alternatives: list
    study: Optional[Study]
    checks: dict
    yields: dict
    closest: dict
    tightened: dict
    text: str
    markdown: str
    positions_csv: str
    study_yaml: str

def plan(
    study: Study,
    *,
    targets: Sequence[str],
    rig: str = "turntable",
    max_tilt_deg: Optional[float] = None,
    remount_s: float = 10.0,
    transition_s: Optional[float] = None,
    yield_pct: Optional[float] = None,
    max_total_s: float = 3600.0,
    max_rate_dps: Optional[float] = None,
    reverse_s: float = 2.0,
    trials: Optional[int] = None,
    threads: int = 1,
) -> Plan: ...

class SimulatedLog:
    """One trial of a study as the log mpcal simulate-log writes."""

    t: np.ndarray
    acc: np.ndarray
    gyro: np.ndarray
    truth: dict
    text: str
    truth_json: str

def simulate_log(study: Study, *, seed: Optional[int] = None) -> SimulatedLog: ...
