"""rotviz from Python: rigid-body rotation, simulated exactly and drawn headless.

The same library as the ``rotviz`` command, in-process::

    import rotviz
    scene = rotviz.Scene.preset("euler-sweep")
    scene.render(2.0)                 # numpy (H, W, 4) uint8
    scene.simulate()["psi"]           # numpy arrays of the CSV's columns
    scene.animate("mp4")              # shows inline in Jupyter; .save("sweep.mp4")
    rotviz.convert(euler=(60, 40, 75), degrees=True)["matrix"]

Conventions are the book's: z-x-z Euler angles, passive, A = B(psi) C(theta) D(phi),
x_body = A x_space. Rendering needs a graphics adapter; without a GPU, Mesa's llvmpipe or
lavapipe renders on the CPU.
"""

from __future__ import annotations

import base64
import io
import json
import math
import os
import tempfile
from typing import Any, Iterator, Mapping, Optional, Sequence

import numpy as np

# Mesa's Vulkan drivers look for a Wayland socket and complain on stderr without a runtime
# folder; a headless renderer has no use for the message (the command line does the same).
os.environ.setdefault("XDG_RUNTIME_DIR", tempfile.gettempdir())

from . import _rotviz  # noqa: E402

__version__ = _rotviz.__version__
__all__ = ["Animation", "Scene", "SceneError", "Svg", "convert", "presets"]


class Svg(str):
    """SVG text of one figure; Jupyter shows it inline."""

    def _repr_svg_(self) -> str:
        return str(self)


class SceneError(ValueError):
    """A scene that cannot be used: the same message as the command line's, with the
    1-based ``line`` and ``column`` where a key is to blame (else ``None``)."""

    def __init__(
        self,
        message: str,
        line: Optional[int] = None,
        column: Optional[int] = None,
        origin: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.line = line
        self.column = column
        self.origin = origin


def _scene_errors(call):
    """Runs ``call``, turning the extension's SceneError into :class:`SceneError`."""
    try:
        return call()
    except _rotviz.SceneError as e:
        raise SceneError(*e.args) from None


def _array_or_value(key: str, value: Any) -> Any:
    if key == "cayley_klein":
        return {k: complex(v[0], v[1]) for k, v in value.items()}
    if isinstance(value, list):
        return np.array(value, dtype=float)
    if isinstance(value, dict):
        return {k: _array_or_value(k, v) for k, v in value.items()}
    return value


def convert(
    euler: Optional[Sequence[float]] = None,
    matrix: Optional[Any] = None,
    quaternion: Optional[Sequence[float]] = None,
    convention: str = "zxz-passive",
    degrees: bool = False,
) -> dict:
    """One rotation in every representation, with the keys of ``rotviz convert --json``:
    ``euler``, ``gimbal_lock``, ``matrix`` (3×3 ndarray, the passive A), ``euler_parameters``,
    ``cayley_klein`` (complex alpha, beta, gamma, delta), ``angle`` and ``axis`` (Euler's
    theorem), ``line_of_nodes``. Give exactly one of ``euler`` (phi, theta, psi; radians unless
    ``degrees``), ``matrix`` (3×3) or ``quaternion`` (e0, e1, e2, e3)."""
    given = [(k, v) for k, v in (("euler", euler), ("matrix", matrix), ("quaternion", quaternion)) if v is not None]
    if len(given) != 1:
        raise ValueError("give exactly one of euler=, matrix= or quaternion=")
    kind, values = given[0]
    flat = [float(x) for x in np.asarray(values, dtype=float).reshape(-1)]
    raw = json.loads(_rotviz.convert_json(kind, flat, convention, degrees))
    return {k: _array_or_value(k, v) for k, v in raw.items()}


def presets() -> dict:
    """The built-in scenes: name → one line of what each shows."""
    return dict(_rotviz.SceneCore.presets())


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, np.ndarray):
        return _toml_value(value.tolist())
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} into a scene")


def _toml(tables: Mapping[str, Optional[Mapping[str, Any]]], name: Optional[str]) -> str:
    lines = [] if name is None else [f"name = {_toml_value(name)}"]
    for table, keys in tables.items():
        if keys is None:
            continue
        lines.append(f"[{table}]")
        for key, value in keys.items():
            lines.append(f"{key} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


class Animation:
    """An animation file in memory: shows itself inline in Jupyter (a ``<video>`` for MP4 and
    WebM, an ``<img>`` for APNG and GIF, the bytes embedded) and saves to a file."""

    _TYPES = {
        "mp4": "video/mp4",
        "webm": "video/webm",
        "mov": "video/quicktime",
        "apng": "image/apng",
        "gif": "image/gif",
    }

    def __init__(self, data: bytes, format: str, width: int, height: int) -> None:
        self.data = data
        self.format = format
        self.width = width
        self.height = height

    @property
    def content_type(self) -> str:
        return self._TYPES[self.format]

    def save(self, path: str) -> None:
        """Writes the file (its extension is yours to choose; the bytes are the format's)."""
        with open(path, "wb") as f:
            f.write(self.data)

    def _repr_html_(self) -> str:
        encoded = base64.b64encode(self.data).decode("ascii")
        src = f"data:{self.content_type};base64,{encoded}"
        if self.format in ("mp4", "webm", "mov"):
            return (
                f'<video width="{self.width}" height="{self.height}" controls autoplay loop muted '
                f'playsinline src="{src}"></video>'
            )
        return f'<img width="{self.width}" height="{self.height}" alt="rotviz animation" src="{src}"/>'

    def __repr__(self) -> str:
        return f"<rotviz.Animation {self.format}, {self.width}×{self.height}, {len(self.data)} bytes>"


class Scene:
    """A validated scene: a body, its motion and what to draw (see docs/scene-format.md).

    Made from TOML (:meth:`from_toml`, :meth:`from_file`), a built-in (:meth:`preset`), or
    keywords whose dicts mirror the TOML tables::

        Scene(body={"half_extents": [1, 1, 0.5], "mass": 3},
              motion={"type": "torque_free", "omega": [0.6, -0.2, 2], "duration": 10})

    A bad scene raises :class:`SceneError` with the command line's message, line and column.
    """

    def __init__(
        self,
        body: Optional[Mapping[str, Any]] = None,
        motion: Optional[Mapping[str, Any]] = None,
        output: Optional[Mapping[str, Any]] = None,
        figure: Optional[Mapping[str, Any]] = None,
        name: Optional[str] = None,
        *,
        _core: Any = None,
    ) -> None:
        if _core is None:
            text = _toml({"body": body, "motion": motion, "output": output, "figure": figure}, name)
            _core = _scene_errors(lambda: _rotviz.SceneCore.from_toml(text, "<keywords>"))
        self._core = _core

    @classmethod
    def from_toml(cls, text: str, origin: str = "<string>") -> "Scene":
        """Parses scene text; ``origin`` names it in errors."""
        return cls(_core=_scene_errors(lambda: _rotviz.SceneCore.from_toml(text, origin)))

    @classmethod
    def from_file(cls, path: str) -> "Scene":
        """Reads a scene file."""
        return cls(_core=_scene_errors(lambda: _rotviz.SceneCore.from_file(str(path))))

    @classmethod
    def preset(cls, name: str) -> "Scene":
        """A built-in scene (see :func:`presets`)."""
        return cls(_core=_scene_errors(lambda: _rotviz.SceneCore.preset(name)))

    @property
    def name(self) -> str:
        return self._core.name

    @property
    def duration(self) -> float:
        """Seconds."""
        return self._core.duration

    @property
    def fps(self) -> float:
        return self._core.fps

    @property
    def size(self) -> tuple:
        """(width, height) in pixels, as the scene sets it."""
        return self._core.size_default

    @property
    def frame_count(self) -> int:
        """round(duration · fps) + 1: frame k at k / fps, the last at the end of the motion."""
        return self._core.frame_count

    @property
    def toml(self) -> str:
        """The scene's source text."""
        return self._core.source

    def simulate(self) -> dict:
        """The state at every frame time, as ``rotviz simulate`` writes it: ``t``, ``phi``,
        ``theta``, ``psi`` (z-x-z, phi and psi continuous), ``omega`` (N, 3; body axes), ``L``
        (N, 3; space axes), ``energy``, ``A`` (N, 3, 3; the passive matrix), and the CSV's
        scalar columns under their own names (``omega_x``, ``L_z``, ``a11`` …)."""
        csv = _scene_errors(self._core.simulate_csv)
        header, _, body = csv.partition("\n")
        names = header.split(",")
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2)
        columns = {n: data[:, i].copy() for i, n in enumerate(names)}
        out = dict(columns)
        out["omega"] = data[:, [names.index(f"omega_{c}") for c in "xyz"]]
        out["L"] = data[:, [names.index(f"L_{c}") for c in "xyz"]]
        a = [names.index(f"a{i}{j}") for i in (1, 2, 3) for j in (1, 2, 3)]
        out["A"] = data[:, a].reshape(-1, 3, 3)
        return out

    def render(self, t: float, width: Optional[int] = None, height: Optional[int] = None) -> np.ndarray:
        """The frame at time ``t`` (seconds) as an (H, W, 4) uint8 array, RGBA, rows top to
        bottom; the same pixels as ``rotviz render --still t``."""
        pixels, w, h = _scene_errors(lambda: self._core.render(float(t), width, height))
        return np.frombuffer(pixels, dtype=np.uint8).reshape(h, w, 4)

    def frames(
        self, n: Optional[int] = None, width: Optional[int] = None, height: Optional[int] = None
    ) -> Iterator[np.ndarray]:
        """The frames one by one: the scene's own frame times, or ``n`` spanning the duration
        (first and last included)."""
        count = self.frame_count if n is None else int(n)
        for k in range(count):
            t = self._core.frame_time(k, n)
            yield self.render(t, width, height)

    def still(
        self,
        t: float,
        path: str,
        width: Optional[int] = None,
        height: Optional[int] = None,
        text_as_paths: bool = False,
    ) -> None:
        """Writes the frame at ``t`` to ``path``, the format by its extension: ``.png``, or
        ``.svg`` / ``.pdf`` drawn as vectors with exact hidden lines (for print and LaTeX);
        byte-identical to ``rotviz render --still T --out path``. ``text_as_paths`` writes glyph
        outlines instead of text (SVG and PDF only)."""
        kind = str(path).lower().rsplit(".", 1)[-1]
        if kind == "png":
            if text_as_paths:
                raise ValueError("text_as_paths is for .svg and .pdf")
            data = _scene_errors(lambda: self._core.still_png(float(t), width, height))
        elif kind in ("svg", "pdf"):
            data = _scene_errors(
                lambda: self._core.still_vector(float(t), kind, width, height, text_as_paths)
            )
        else:
            raise ValueError(f"{path}: still() writes .png, .svg or .pdf")
        with open(path, "wb") as f:
            f.write(data)

    def svg(self, t: float, width: Optional[int] = None, height: Optional[int] = None) -> "Svg":
        """The frame at ``t`` as SVG text (paths and real text); shown inline in Jupyter."""
        data = _scene_errors(lambda: self._core.still_vector(float(t), "svg", width, height, False))
        return Svg(data.decode("utf-8"))

    def animate(
        self,
        format: str = "mp4",
        width: Optional[int] = None,
        height: Optional[int] = None,
        frames: Optional[int] = None,
        fps: Optional[float] = None,
        hold: Optional[float] = None,
        loops: Optional[int] = None,
        quality: Optional[int] = None,
    ) -> Animation:
        """The whole motion as an :class:`Animation` ("mp4", "apng", "gif"; "webm" and "mov"
        need ffmpeg), as ``rotviz render --out FILE`` makes it."""
        data = _scene_errors(
            lambda: self._core.animate(format, width, height, frames, fps, hold, loops, quality)
        )
        w, h = self.size
        return Animation(data, format.lower(), width or w, height or h)

    def __repr__(self) -> str:
        return f"<rotviz.Scene {self.name!r}, {self.duration} s, {self.frame_count} frames>"
