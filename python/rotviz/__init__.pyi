from typing import Any, Iterator, Mapping, Optional, Sequence, TypedDict

import numpy as np
import numpy.typing as npt

__version__: str

class Svg(str):
    def _repr_svg_(self) -> str: ...
    def _repr_pretty_(self, printer: Any, cycle: bool) -> None: ...

class SceneError(ValueError):
    line: Optional[int]
    column: Optional[int]
    origin: Optional[str]
    def __init__(
        self,
        message: str,
        line: Optional[int] = ...,
        column: Optional[int] = ...,
        origin: Optional[str] = ...,
    ) -> None: ...

class Conversion(TypedDict):
    """What :func:`convert` returns: the keys of ``rotviz convert --json``."""

    euler: npt.NDArray[np.float64]
    gimbal_lock: bool
    matrix: npt.NDArray[np.float64]
    euler_parameters: npt.NDArray[np.float64]
    cayley_klein: dict[str, complex]
    angle: float
    axis: npt.NDArray[np.float64]
    line_of_nodes: Any

def convert(
    euler: Optional[Sequence[float]] = ...,
    matrix: Optional[Any] = ...,
    quaternion: Optional[Sequence[float]] = ...,
    convention: str = ...,
    degrees: bool = ...,
) -> Conversion: ...
def presets() -> dict[str, str]: ...

class Animation:
    data: bytes
    format: str
    width: int
    height: int
    def __init__(self, data: bytes, format: str, width: int, height: int) -> None: ...
    @property
    def content_type(self) -> str: ...
    def save(self, path: str) -> None: ...
    def _repr_html_(self) -> str: ...

class Scene:
    def __init__(
        self,
        body: Optional[Mapping[str, Any]] = ...,
        motion: Optional[Mapping[str, Any]] = ...,
        output: Optional[Mapping[str, Any]] = ...,
        figure: Optional[Mapping[str, Any]] = ...,
        name: Optional[str] = ...,
    ) -> None: ...
    @classmethod
    def from_toml(cls, text: str, origin: str = ...) -> Scene: ...
    @classmethod
    def from_file(cls, path: str) -> Scene: ...
    @classmethod
    def preset(cls, name: str) -> Scene: ...
    @property
    def name(self) -> str: ...
    @property
    def duration(self) -> float: ...
    @property
    def fps(self) -> float: ...
    @property
    def size(self) -> tuple[int, int]: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def toml(self) -> str: ...
    @property
    def origin(self) -> str: ...
    def simulate(
        self, times: Optional[Sequence[float]] = ..., fps: Optional[float] = ...
    ) -> dict[str, npt.NDArray[np.float64]]: ...
    def to_pandas(
        self, times: Optional[Sequence[float]] = ..., fps: Optional[float] = ...
    ) -> Any: ...
    def size_for(
        self, width: Optional[int] = ..., height: Optional[int] = ...
    ) -> tuple[int, int]: ...
    def _repr_png_(self) -> Optional[bytes]: ...
    def render(
        self, t: float, width: Optional[int] = ..., height: Optional[int] = ...
    ) -> npt.NDArray[np.uint8]: ...
    def frames(
        self, n: Optional[int] = ..., width: Optional[int] = ..., height: Optional[int] = ...
    ) -> Iterator[npt.NDArray[np.uint8]]: ...
    def still(
        self,
        t: float,
        path: str,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
        text_as_paths: bool = ...,
    ) -> None: ...
    def svg(self, t: float, width: Optional[int] = ..., height: Optional[int] = ...) -> Svg: ...
    def animate(
        self,
        format: str = ...,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
        frames: Optional[int] = ...,
        fps: Optional[float] = ...,
        hold: Optional[float] = ...,
        loops: Optional[int] = ...,
        quality: Optional[int] = ...,
    ) -> Animation: ...
