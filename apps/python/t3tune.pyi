# Type stub of the compiled module t3tune (apps/python/*.cpp): what editors complete. The docstrings
# (help(t3tune.simulate)) say what each argument means.
import os
from typing import Any, Callable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike]
FloatArray = npt.NDArray[np.float64]

class InputError(ValueError):
    """Bad input: one line naming the file and the line or key, as the command line prints it."""

class Model:
    @staticmethod
    def load(path: PathLike) -> Model: ...
    @staticmethod
    def from_dict(d: Mapping[str, Any]) -> Model: ...
    @staticmethod
    def grid(type: str, names: Sequence[str], ranges: Sequence[Tuple[float, float]], mfs: Sequence[int],
             upper_factor: float = 1.5, lower_factor: float = 1.0) -> Model: ...
    def save(self, path: PathLike) -> None: ...
    def to_dict(self) -> dict: ...
    def evaluate(self, x: Union[Sequence[float], FloatArray], regressor: bool = False) -> Any: ...
    @property
    def type(self) -> str: ...
    @property
    def input_names(self) -> list[str]: ...
    @property
    def num_inputs(self) -> int: ...
    @property
    def num_rules(self) -> int: ...
    def _time_cpp_batch(self, x: FloatArray, repeats: int = 1) -> float: ...

def load_model(path: PathLike) -> Model: ...
def save_model(model: Model, path: PathLike) -> None: ...
def evaluate(model: Model, x: Union[Sequence[float], FloatArray], regressor: bool = False) -> Any: ...

def identify(data: Union[PathLike, Mapping[str, Any], FloatArray], columns: Optional[Sequence[str]] = None, *,
             type: str = "t1", inputs: Sequence[str] = ("z1", "z2", "z3"), mfs: Sequence[int] = (3,),
             method: str = "equation", frame: str = "plant", loss: str = "none", loss_scale: float = ...,
             threads: int = ..., derivatives: str = "analytic", joint: bool = False, max_iterations: int = ...,
             window: int = ..., smoothing: float = ..., interaction: float = ..., shape_prior: float = ...,
             upper_width: float = ..., lower_width: float = ..., half_window: float = ...,
             progress: bool = False, chart: str = "x", wheels: Sequence[float] = (), block: float = ..., auto_window: bool = False, select: bool = False,
             select_types: Sequence[str] = ("t1", "t2", "t3"), select_mfs: Sequence[int] = ...,
             select_regularisations: Sequence[float] = ..., select_methods: Sequence[str] = ("equation",),
             folds: int = ..., seed: int = ..., max_fits: int = ..., table: Optional[PathLike] = None,
             bootstrap: Optional[int] = None, bootstrap_seed: int = ..., out: Optional[PathLike] = None,
             report: Optional[PathLike] = None) -> Tuple[Union[Model, list[Model]], dict]: ...

def simulate(config: Union[None, Mapping[str, Any], str, os.PathLike] = None, *, preset: Optional[str] = None,
             params: Union[None, PathLike, Mapping[str, Any]] = None,
             out_dir: Optional[PathLike] = None) -> dict: ...

def tune(spec: Union[None, Mapping[str, Any], str, os.PathLike] = None, *, config: Optional[PathLike] = None,
         out_dir: Optional[PathLike] = None, threads: int = 0, seed: Optional[int] = None,
         max_evaluations: Optional[int] = None, max_time: Optional[float] = None, algorithm: Optional[str] = None,
         starts: Optional[int] = None, checkpoint_interval: Optional[float] = None, resume: bool = False,
         progress: Optional[Callable[[dict], Any]] = None) -> dict: ...

def export(params: Optional[PathLike] = None, *, preset: Optional[str] = None, out_dir: PathLike,
           name: str = "t3tune_controller", precision: str = "double",
           header_only: bool = False) -> list[str]: ...
