from typing import Any, Iterator, Mapping, Optional, Sequence, TypedDict

import numpy as np
import numpy.typing as npt

__version__: str

class Svg(str):
    def _repr_svg_(self) -> str: ...
    def _repr_pretty_(self, printer: Any, cycle: bool) -> None: ...

class Png(bytes):
    def _repr_png_(self) -> bytes: ...
    def save(self, path: str) -> None: ...

class SceneWarning(UserWarning): ...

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

    euler: dict[str, float]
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
    orthonormalize: bool = ...,
) -> Conversion: ...
def nearest_rotation(matrix: Any) -> npt.NDArray[np.float64]: ...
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

class Interactive:
    page: str
    width: int
    height: int
    fallback: str
    def __init__(self, page: str, width: int, height: int, fallback: str = ...) -> None: ...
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
    def from_orientations(
        cls,
        times: Any,
        quaternions: Any = ...,
        *,
        order: str = ...,
        euler: Any = ...,
        convention: str = ...,
        degrees: bool = ...,
        matrices: Any = ...,
        maps: str = ...,
        omega: Any = ...,
        body: Optional[Mapping[str, Any]] = ...,
        figure: Optional[Mapping[str, Any]] = ...,
        output: Optional[Mapping[str, Any]] = ...,
        name: Optional[str] = ...,
        **motion: Any,
    ) -> Scene: ...
    @classmethod
    def from_file(cls, path: str) -> Scene: ...
    @classmethod
    def preset(cls, name: str) -> Scene: ...
    @property
    def name(self) -> str: ...
    @property
    def warnings(self) -> list[str]: ...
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
    def inertia(self) -> dict[str, Any]: ...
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
        self,
        n: Optional[int] = ...,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
        progress: Any = ...,
    ) -> Iterator[npt.NDArray[np.uint8]]: ...
    def sheet(
        self,
        cols: int,
        rows: int,
        path: Optional[str] = ...,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
    ) -> Optional[Png]: ...
    def plot(
        self,
        series: Optional[Sequence[str]] = ...,
        path: Optional[str] = ...,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
    ) -> Optional[Png]: ...
    def still(
        self,
        t: float,
        path: str,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
        text_as_paths: bool = ...,
        crop: Optional[float] = ...,
        print_width: Optional[str] = ...,
    ) -> None: ...
    def latex(
        self,
        path: str,
        frames: Optional[int] = ...,
        fps: Optional[float] = ...,
        width: Optional[int] = ...,
        height: Optional[int] = ...,
        poster: Optional[float] = ...,
        controls: bool = ...,
        loops: Optional[int] = ...,
        print_width: Optional[str] = ...,
        steps: Optional[Sequence[float]] = ...,
        text_as_paths: bool = ...,
        progress: Any = ...,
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
        progress: Any = ...,
        interactive: bool = ...,
    ) -> Animation | Interactive: ...
    def interactive(
        self,
        t: float = ...,
        width: int = ...,
        height: Optional[int] = ...,
        fallback: str = ...,
    ) -> Interactive: ...
    def _repr_html_(self) -> Optional[str]: ...

class Rotation:
    def __init__(self, matrix: Any, orthonormalize: bool = ...) -> None: ...
    @classmethod
    def identity(cls) -> Rotation: ...
    @classmethod
    def from_matrix(cls, matrix: Any, orthonormalize: bool = ...) -> Rotation: ...
    @classmethod
    def from_euler(
        cls, angles: Sequence[float], convention: str = ..., degrees: bool = ...
    ) -> Rotation: ...
    @classmethod
    def from_euler_parameters(cls, e: Sequence[float]) -> Rotation: ...
    @classmethod
    def from_axis_angle(
        cls, axis: Sequence[float], angle: float, degrees: bool = ...
    ) -> Rotation: ...
    @classmethod
    def from_scipy(cls, rotation: Any) -> Rotation: ...
    def as_matrix(self) -> npt.NDArray[np.float64]: ...
    def as_euler(self, convention: str = ..., degrees: bool = ...) -> npt.NDArray[np.float64]: ...
    def as_euler_parameters(self) -> npt.NDArray[np.float64]: ...
    def as_cayley_klein(self) -> dict[str, complex]: ...
    def as_axis_angle(self) -> tuple[Optional[npt.NDArray[np.float64]], float]: ...
    def to_scipy(self) -> Any: ...
    def __mul__(self, other: Rotation) -> Rotation: ...
    def inv(self) -> Rotation: ...
    def apply(self, vectors: Any) -> npt.NDArray[np.float64]: ...
