# Type stubs of podia (the runtime is podia/__init__.py over the compiled podia._podia).
import os
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
import pandas as pd

from . import plot as plot

__all__: list[str]
__version__: str

_Path = Union[str, "os.PathLike[str]"]
_Value = Union[bool, int, float, str, Sequence[Any], Mapping[str, Any], np.ndarray]
_Progress = Callable[[int, int], Any]

class Run:
    feet: int
    columns: list[str]
    samples: npt.NDArray[np.float64]
    t: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    beta: npt.NDArray[np.float64]
    W: npt.NDArray[np.float64]
    theta: npt.NDArray[np.float64]
    l: npt.NDArray[np.float64]
    fa: npt.NDArray[np.float64]
    attached: npt.NDArray[np.bool_]
    mode: npt.NDArray[np.int8]
    events: pd.DataFrame
    verdict: dict[str, Any]
    status: str
    failure: str
    failure_time: Optional[float]
    gait: str
    measures: dict[str, Any]
    parameters: dict[str, Any]
    json: dict[str, Any]
    def __init__(self, d: dict[str, Any]) -> None: ...
    @property
    def trajectory(self) -> pd.DataFrame: ...

class Sweep:
    results_csv: str
    cells_csv: str
    results: pd.DataFrame
    cells: pd.DataFrame
    metadata: dict[str, Any]
    summary: dict[str, Any]
    limits: Optional[dict[str, Any]]
    axes: list[str]
    def __init__(self, d: dict[str, Any]) -> None: ...
    def to_xarray(self) -> Any: ...  # xarray.Dataset

class Boundary:
    boundary_csv: str
    probes_csv: str
    results_csv: str
    boundary: pd.DataFrame
    probes: pd.DataFrame
    results: pd.DataFrame
    fits: pd.DataFrame
    metadata: dict[str, Any]
    outer: Optional[str]
    inner: str
    runs: int
    grid_runs: int
    def __init__(self, d: dict[str, Any]) -> None: ...

def version() -> str: ...
def toml_value(v: _Value) -> str: ...
def toml_document(tables: Mapping[str, Mapping[str, _Value]]) -> str: ...
def simulate(preset: Optional[str] = "crawl", config: Optional[_Path] = None,
             set: Optional[Mapping[str, _Value]] = None, allow_large: bool = False,
             progress: Optional[Callable[[float, float], Any]] = None, **keys: _Value) -> Run: ...
def sweep(config: Union[None, _Path, Mapping[str, Mapping[str, _Value]]] = None, preset: Optional[str] = None,
          set: Optional[Mapping[str, _Value]] = None, threads: int = 0, precision: str = "double",
          isa: str = "auto", chunk: int = 64, backend: str = "cpu", progress: Optional[_Progress] = None,
          allow_large: bool = False) -> Sweep: ...
def boundary(config: Union[None, _Path, Mapping[str, Mapping[str, _Value]]] = None, preset: Optional[str] = None,
             set: Optional[Mapping[str, _Value]] = None, threads: int = 0, precision: str = "double",
             isa: str = "auto", chunk: int = 64, backend: str = "cpu", progress: Optional[_Progress] = None,
             allow_large: bool = False) -> Boundary: ...
def keys() -> pd.DataFrame: ...
def measures() -> pd.DataFrame: ...
