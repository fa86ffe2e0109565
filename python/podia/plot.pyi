# Type stubs of podia.plot (matplotlib figures; the runtime is podia/plot.py).
import os
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from . import Run, Sweep

__all__: list[str]
GAITS: tuple[str, str, str]

_Path = Union[str, "os.PathLike[str]"]

def save(fig: Figure, path: _Path, formats: Sequence[str] = ..., dpi: int = 150) -> list[str]: ...
def gait_of_cells(cells: pd.DataFrame, fail_threshold: float = 0.5) -> npt.NDArray[np.int_]: ...
def phase_map(sweep: Sweep, kind: str = "gait", value: str = "bounce_fraction", limits: bool = True,
              ax: Optional[Axes] = None, path: Optional[_Path] = None, formats: Sequence[str] = ...) -> Figure: ...
def robustness(sweep: Sweep, path: Optional[_Path] = None, formats: Sequence[str] = ...) -> Figure: ...
def run_figure(run: Run, path: Optional[_Path] = None, formats: Sequence[str] = ...,
               window: Optional[tuple[float, float]] = None) -> Figure: ...
