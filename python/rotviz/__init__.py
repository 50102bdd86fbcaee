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
import html as _html
import io
import json
import math
import os
import tempfile
import uuid
import warnings
from typing import Any, Iterator, Mapping, Optional, Sequence, TypedDict

import numpy as np

from . import _rotviz

__version__ = _rotviz.__version__
__all__ = [
    "Animation",
    "Conversion",
    "Png",
    "Rotation",
    "Scene",
    "SceneError",
    "SceneWarning",
    "Svg",
    "convert",
    "nearest_rotation",
    "presets",
]


class Svg(str):
    """SVG text of one figure; Jupyter shows it inline (once: as an image, with a one-line
    text form, not the whole SVG again as text)."""

    def _repr_svg_(self) -> str:
        return str(self)

    def __repr__(self) -> str:
        return f"<rotviz.Svg, {len(self)} characters>"

    def _repr_pretty_(self, printer: Any, cycle: bool) -> None:
        printer.text(repr(self))


class Png(bytes):
    """A PNG file in memory (a contact sheet, a plot): Jupyter shows it inline; ``save(path)``
    writes it."""

    def _repr_png_(self) -> bytes:
        return bytes(self)

    def save(self, path: str) -> None:
        with open(path, "wb") as f:
            f.write(self)

    def __repr__(self) -> str:
        return f"<rotviz.Png, {len(self)} bytes>"


def _png_or_file(data: bytes, path: Optional[str]) -> Optional[Png]:
    """The picture as an inline :class:`Png`, or written to ``path`` (then None)."""
    if path is None:
        return Png(data)
    with open(path, "wb") as f:
        f.write(data)
    return None


def _progress_bar(progress: Any, what: str) -> Any:
    """What ``progress=`` asks for, as a callable (done, total), or None. None (the default): a
    tqdm bar (notebook-aware) when tqdm is installed and the work is 50 frames or more; True:
    tqdm, else a line on stderr; False: nothing; a callable: itself. The bar is made at the
    first frame, when the total is known."""
    if progress is False:
        return None
    if callable(progress):
        return progress
    try:
        from tqdm.auto import tqdm
    except ImportError:
        if progress is None:
            return None
        tqdm = None
    bar = None

    def update(done: int, total: int) -> None:
        nonlocal bar
        if progress is None and total < 50:
            return
        if tqdm is None:
            import sys

            sys.stderr.write(f"\r{what}: {done}/{total} frames" + ("\n" if done >= total else ""))
            sys.stderr.flush()
            return
        if bar is None:
            bar = tqdm(total=total, desc=what, unit="frame")
        bar.n = done
        bar.refresh()
        if done >= total:
            bar.close()

    return update


class SceneWarning(UserWarning):
    """A scene that reads oddly but is drawn as written: ``euler = [0, 30, 0]`` is thirty
    radians, where ``euler_deg`` was likely meant."""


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
    """Runs ``call``, turning the extension's SceneError into :class:`SceneError`.

    Mesa's Vulkan drivers look for a Wayland socket when an adapter is opened and complain on
    stderr without a runtime folder; a headless renderer has no use for the message (the
    command line does the same). The folder is set for the call only, where the process has
    none: the rest of the program's environment is left as it was."""
    unset = "XDG_RUNTIME_DIR" not in os.environ
    if unset:
        os.environ["XDG_RUNTIME_DIR"] = tempfile.gettempdir()
    try:
        return call()
    except _rotviz.SceneError as e:
        raise SceneError(*e.args) from None
    finally:
        if unset:
            os.environ.pop("XDG_RUNTIME_DIR", None)


def _array_or_value(key: str, value: Any) -> Any:
    if key == "cayley_klein":
        return {k: complex(v[0], v[1]) for k, v in value.items()}
    if isinstance(value, list):
        return np.array(value, dtype=float)
    if isinstance(value, dict):
        return {k: _array_or_value(k, v) for k, v in value.items()}
    return value


class Conversion(TypedDict):
    """What :func:`convert` returns: the keys of ``rotviz convert --json``."""

    euler: dict
    gimbal_lock: bool
    matrix: np.ndarray
    euler_parameters: np.ndarray
    cayley_klein: dict
    angle: float
    axis: np.ndarray
    line_of_nodes: Optional[np.ndarray]


def convert(
    euler: Optional[Sequence[float]] = None,
    matrix: Optional[Any] = None,
    quaternion: Optional[Sequence[float]] = None,
    convention: str = "zxz-passive",
    degrees: bool = False,
    orthonormalize: bool = False,
) -> Conversion:
    """One rotation in every representation, with the keys of ``rotviz convert --json``:
    ``euler``, ``gimbal_lock``, ``matrix`` (3×3 ndarray, the passive A), ``euler_parameters``,
    ``cayley_klein`` (complex alpha, beta, gamma, delta), ``angle`` and ``axis`` (Euler's
    theorem), ``line_of_nodes``. Give exactly one of ``euler`` (phi, theta, psi; radians unless
    ``degrees``), ``matrix`` (3×3) or ``quaternion`` (e0, e1, e2, e3). A matrix must be
    orthogonal to 1e-9; ``orthonormalize=True`` takes the nearest rotation instead (the polar
    decomposition's orthogonal factor), for a rounded or float32 matrix."""
    given = [(k, v) for k, v in (("euler", euler), ("matrix", matrix), ("quaternion", quaternion)) if v is not None]
    if len(given) != 1:
        raise ValueError("give exactly one of euler=, matrix= or quaternion=")
    kind, values = given[0]
    if orthonormalize:
        if kind != "matrix":
            raise ValueError("orthonormalize applies to matrix= only")
        values = nearest_rotation(values)
    flat = [float(x) for x in np.asarray(values, dtype=float).reshape(-1)]
    try:
        raw = json.loads(_rotviz.convert_json(kind, flat, convention, degrees))
    except ValueError as e:
        if kind == "matrix" and "exceeds" in str(e):
            raise ValueError(
                f"{e}; pass orthonormalize=True to use the nearest rotation (polar decomposition)"
            ) from None
        raise
    return {k: _array_or_value(k, v) for k, v in raw.items()}


def nearest_rotation(matrix: Any) -> np.ndarray:
    """The rotation matrix nearest to ``matrix`` (3×3) in the Frobenius norm: the orthogonal
    factor U·Vᵀ of its polar decomposition, from the SVD M = U·S·Vᵀ. Refuses a matrix whose
    nearest orthogonal matrix is a reflection (determinant −1) or that is singular."""
    m = np.asarray(matrix, dtype=float).reshape(3, 3)
    if not np.all(np.isfinite(m)):
        raise ValueError("the matrix has NaN or infinite entries")
    u, singular, vt = np.linalg.svd(m)
    if singular[-1] <= 1e-12 * max(singular[0], 1e-300):
        raise ValueError("the matrix is singular: no rotation is near it")
    r = u @ vt
    if np.linalg.det(r) < 0:
        raise ValueError("the matrix is nearest a reflection (determinant −1), not a rotation")
    return r


def presets() -> dict:
    """The built-in scenes: name → one line of what each shows."""
    return dict(_rotviz.SceneCore.presets())


def _plain(value: Any) -> Any:
    """numpy scalars and arrays as the Python values they hold (np.float64(3) → 3.0)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    return value


def _toml_value(value: Any) -> str:
    value = _plain(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} ({type(value).__name__}) into a scene")


def _toml_key(key: str) -> str:
    return key if key and all(c.isalnum() or c in "-_" for c in key) else json.dumps(key)


def _is_table(value: Any) -> bool:
    return isinstance(value, Mapping)


def _is_array_of_tables(value: Any) -> bool:
    value = _plain(value)
    return isinstance(value, (list, tuple)) and len(value) > 0 and all(map(_is_table, value))


def _emit_table(header: str, path: str, keys: Mapping[str, Any], lines: list) -> None:
    """``keys`` as TOML under ``header``: plain keys first, then nested tables
    (``[path.sub]``) and arrays of tables (``[[path.sub]]``)."""
    lines.append(header)
    nested = []
    for key, value in keys.items():
        if _is_table(value) or _is_array_of_tables(value):
            nested.append((key, value))
        else:
            lines.append(f"{_toml_key(key)} = {_toml_value(value)}")
    for key, value in nested:
        sub = f"{path}.{_toml_key(key)}"
        if _is_table(value):
            _emit_table(f"[{sub}]", sub, value, lines)
        else:
            for item in _plain(value):
                _emit_table(f"[[{sub}]]", sub, item, lines)


def _toml(tables: Mapping[str, Optional[Mapping[str, Any]]], name: Optional[str]) -> str:
    lines = [] if name is None else [f"name = {_toml_value(name)}"]
    for table, keys in tables.items():
        if keys is None:
            continue
        _emit_table(f"[{table}]", table, keys, lines)
    return "\n".join(lines) + "\n"


def _quaternions_of(r: np.ndarray) -> np.ndarray:
    """Unit quaternions (w, x, y, z) of rotation matrices (N×3×3), by Shepperd's method: each
    from its largest diagonal term, for accuracy at every angle. Refuses what is not a
    rotation, naming the row."""
    n = len(r)
    off = np.abs(np.einsum("nji,njk->nik", r, r) - np.eye(3)).max(axis=(1, 2)) if n else np.array([])
    det = np.linalg.det(r) if n else np.array([])
    for i in range(n):
        if not off[i] <= 1e-6:
            raise ValueError(f"matrix {i} is not a rotation: RᵀR differs from I by {off[i]:.3g}")
        if det[i] < 0:
            raise ValueError(f"matrix {i} has determinant −1: a reflection, not a rotation")
    q = np.empty((n, 4))
    for i, m in enumerate(r):
        trace = m[0, 0] + m[1, 1] + m[2, 2]
        if trace > 0:
            s = 2.0 * math.sqrt(1.0 + trace)
            q[i] = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
        elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
            s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
            q[i] = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
        elif m[1, 1] > m[2, 2]:
            s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
            q[i] = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
        else:
            s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
            q[i] = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _scene_from_pickle(text: str, origin: str, name: str) -> "Scene":
    return Scene(_core=_scene_errors(lambda: _rotviz.SceneCore.from_toml(text, origin, name)))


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


class Interactive:
    """The scene as rotviz's interactive page — drag to orbit, wheel to zoom, scrub, play —
    the same file as ``rotviz render --out figure.html``. Shown inline in Jupyter as an
    ``<iframe>`` holding the page; where a front end strips scripts (an untrusted notebook, a
    static viewer) ``fallback`` (a still or the video, HTML) shows instead. Saves as .html."""

    def __init__(self, page: str, width: int, height: int, fallback: str = "") -> None:
        self.page = page
        self.width = width
        self.height = height
        self.fallback = fallback

    def save(self, path: str) -> None:
        """Writes the page: one file, opened offline in any browser."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.page)

    def _repr_html_(self) -> str:
        frame = (
            f'<iframe srcdoc="{_html.escape(self.page, quote=True)}" width="{self.width}" '
            f'height="{self.height}" style="border:0" '
            'sandbox="allow-scripts allow-downloads" title="rotviz figure"></iframe>'
        )
        if not self.fallback:
            return frame
        # The fallback is what shows; a script swaps the page in, and where scripts are
        # stripped the swap (and the page) go with them.
        key = f"rotviz-{uuid.uuid4().hex}"
        return (
            f'<div id="{key}">{self.fallback}</div>'
            f'<template id="{key}-page">{frame}</template>'
            f'<script>(function () {{ const d = document.getElementById("{key}"); '
            f'd.replaceChildren(document.getElementById("{key}-page").content.cloneNode(true)); '
            "})();</script>"
        )

    def __repr__(self) -> str:
        return f"<rotviz.Interactive page, {len(self.page)} bytes>"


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
        for warning in _core.warnings:
            warnings.warn(warning, SceneWarning, stacklevel=3)

    @property
    def warnings(self) -> list:
        """What the scene was read with but reads oddly (angles in a radians key that look like
        degrees), each ``origin:line:col: message``; each is also issued as a
        :class:`SceneWarning` when the scene is made."""
        return list(self._core.warnings)

    @classmethod
    def from_toml(cls, text: str, origin: str = "<string>") -> "Scene":
        """Parses scene text; ``origin`` names it in errors."""
        return cls(_core=_scene_errors(lambda: _rotviz.SceneCore.from_toml(text, origin)))

    @classmethod
    def from_orientations(
        cls,
        times: Any,
        quaternions: Any = None,
        *,
        order: str = "wxyz",
        euler: Any = None,
        convention: str = "zxz-passive",
        degrees: bool = False,
        matrices: Any = None,
        maps: str = "body_to_space",
        omega: Any = None,
        body: Optional[Mapping[str, Any]] = None,
        figure: Optional[Mapping[str, Any]] = None,
        output: Optional[Mapping[str, Any]] = None,
        name: Optional[str] = None,
        **motion: Any,
    ) -> "Scene":
        """A scene of a motion you have: orientations at ``times`` (seconds, increasing), drawn
        as ``[motion] type = "recorded"`` with the samples inline (the same frames as the
        command line's for the same data written as a CSV).

        Give one of ``quaternions`` (N×4 in ``order`` "wxyz" or "xyzw"; a
        ``scipy.spatial.transform.Rotation`` of the body's attitude; DataFrame columns),
        ``matrices`` (N×3×3) or ``euler`` (N×3, in ``convention`` as ``rotviz convert`` reads
        it, radians unless ``degrees``). ``maps`` says which way quaternions and matrices take
        components ("body_to_space", as PX4, ROS and scipy have it, or "space_to_body").
        ``omega`` (N×3, rad/s, body axes) is the measured rate; otherwise it is derived.
        Other keywords are ``[motion]`` keys: ``interpolation``, ``speed``, ``start``, ``end``,
        ``gaps``, ``max_gap``, ``time_unit``. ``body`` defaults to a box 1.2 × 0.8 × 0.3.
        """
        t = np.asarray(times, dtype=float).reshape(-1)
        if sum(x is not None for x in (quaternions, euler, matrices)) != 1:
            raise ValueError("give one of quaternions, euler and matrices")
        if quaternions is not None and hasattr(quaternions, "as_quat"):
            # scipy's Rotation of an attitude turns body vectors into space ones: x, y, z, w.
            quaternions, order = np.asarray(quaternions.as_quat()).reshape(-1, 4), "xyzw"
        if quaternions is not None:
            q = np.asarray(quaternions, dtype=float).reshape(-1, 4)
            if order == "xyzw":
                q = q[:, [3, 0, 1, 2]]
            elif order != "wxyz":
                raise ValueError(f'order is "wxyz" or "xyzw", got {order!r}')
        elif matrices is not None:
            q = _quaternions_of(np.asarray(matrices, dtype=float).reshape(-1, 3, 3))
        else:
            if maps != "body_to_space":
                raise ValueError("maps does not apply to Euler angles: their convention says what they give")
            from .rotation import Rotation

            angles = np.asarray(euler, dtype=float).reshape(-1, 3)
            # A by the convention; R = Aᵀ takes body components to space ones.
            q = _quaternions_of(
                np.array([Rotation.from_euler(a, convention, degrees).as_matrix().T for a in angles])
            )
        if len(q) != len(t):
            raise ValueError(f"{len(t)} times but {len(q)} orientations")
        rows = np.column_stack([t, q])
        if omega is not None:
            w = np.asarray(omega, dtype=float).reshape(-1, 3)
            if len(w) != len(t):
                raise ValueError(f"{len(t)} times but {len(w)} rates")
            rows = np.column_stack([rows, w])
        keys = {"type": "recorded", "samples": rows}
        if maps != "body_to_space":
            keys["maps"] = maps
        keys.update(motion)
        body = body if body is not None else {"half_extents": [0.6, 0.4, 0.15], "mass": 1.0}
        return cls(body=body, motion=keys, output=output, figure=figure, name=name)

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

    @property
    def origin(self) -> str:
        """Where it came from: a path, ``preset:NAME``, or the origin given with its text."""
        return self._core.origin

    def __reduce__(self):
        # A scene is its text, origin and name: pickling (multiprocessing, joblib, Dask) and
        # copy.deepcopy parse it again on the other side.
        return (_scene_from_pickle, (self.toml, self.origin, self.name))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scene) and (self.toml, self.origin) == (other.toml, other.origin)

    def __hash__(self) -> int:
        return hash((self.toml, self.origin))

    def _table(self, times: Optional[Sequence[float]], fps: Optional[float]) -> tuple:
        if times is not None:
            times = [float(t) for t in np.asarray(times, dtype=float).reshape(-1)]
        csv = _scene_errors(lambda: self._core.simulate_csv(times, None if fps is None else float(fps)))
        header, _, body = csv.partition("\n")
        names = header.split(",")
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2).reshape(-1, len(names))
        return names, data

    def simulate(self, times: Optional[Sequence[float]] = None, fps: Optional[float] = None) -> dict:
        """The state at every frame time, as ``rotviz simulate`` writes it — or at ``times``
        (seconds, in order, within the duration) or at ``fps`` over the duration: ``t``,
        ``phi``, ``theta``, ``psi`` (z-x-z, phi and psi continuous), ``omega`` (N, 3; body
        axes), ``L`` (N, 3; space axes), ``energy``, ``A`` (N, 3, 3; the passive matrix), and
        the CSV's scalar columns under their own names (``omega_x``, ``L_z``, ``a11`` …)."""
        names, data = self._table(times, fps)
        columns = {n: data[:, i].copy() for i, n in enumerate(names)}
        out = dict(columns)
        out["omega"] = data[:, [names.index(f"omega_{c}") for c in "xyz"]]
        out["L"] = data[:, [names.index(f"L_{c}") for c in "xyz"]]
        a = [names.index(f"a{i}{j}") for i in (1, 2, 3) for j in (1, 2, 3)]
        out["A"] = data[:, a].reshape(-1, 3, 3)
        return out

    def inertia(self) -> dict:
        """The body's mass properties, as ``rotviz inertia --json`` gives them (model axes):
        ``mass``, ``center_of_mass`` and ``fixed_point`` (3,), ``inertia_at_fixed_point``
        (3, 3; products of inertia with the chapter's sign, ``I_xy = −Σ m x y``),
        ``principal_moments`` (3, ascending) with ``principal_axes`` (3, 3; unit rows,
        right-handed), and ``body_axes`` (rows x′ y′ z′) with ``body_moments``, the frame the
        motion and the figure use."""
        raw = json.loads(self._core.inertia_json())
        return {k: (v if isinstance(v, (str, float, int)) else np.array(v, dtype=float)) for k, v in raw.items()}

    def to_pandas(self, times: Optional[Sequence[float]] = None, fps: Optional[float] = None):
        """The same states as a pandas DataFrame with the CSV's flat columns (``t``, ``phi`` …
        ``a33``), one row per time; ``times`` and ``fps`` as in :meth:`simulate`. Needs pandas
        (not a dependency of rotviz)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_pandas needs pandas: pip install pandas") from None
        names, data = self._table(times, fps)
        return pd.DataFrame(data, columns=names)

    def size_for(self, width: Optional[int] = None, height: Optional[int] = None) -> tuple:
        """The image size a call with ``width`` and ``height`` draws: the scene's size, or one
        side given and the other in the scene's aspect (``width=640`` of 1280×720 is 640×360)."""
        return _scene_errors(lambda: self._core.size_for(width, height))

    def render(self, t: float, width: Optional[int] = None, height: Optional[int] = None) -> np.ndarray:
        """The frame at time ``t`` (seconds) as an (H, W, 4) uint8 array, RGBA, rows top to
        bottom, writable and the caller's own; the same pixels as ``rotviz render --still t``.
        Give ``width`` or ``height`` alone to keep the scene's aspect."""
        pixels, w, h = _scene_errors(lambda: self._core.render(float(t), width, height))
        return np.frombuffer(pixels, dtype=np.uint8).reshape(h, w, 4).copy()

    def frames(
        self,
        n: Optional[int] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        progress: Any = None,
    ) -> Iterator[np.ndarray]:
        """The frames one by one, as (H, W, 4) uint8 arrays: the scene's own frame times, or
        ``n`` spanning the duration (first and last included). The same pixels as
        ``rotviz render`` writes into its PNG sequence (labels keep their places from frame to
        frame, as there). Ctrl-C stops it between frames with KeyboardInterrupt. ``progress``:
        a bar as for :meth:`animate`."""
        count = self.frame_count if n is None else int(n)
        chunk = 8
        report = _progress_bar(progress, self.name)
        done = 0
        for start in range(0, count, chunk):
            images, w, h = _scene_errors(
                lambda: self._core.frames_chunk(start, chunk, n, width, height)
            )
            for pixels in images:
                done += 1
                if report is not None:
                    report(done, count)
                yield np.frombuffer(pixels, dtype=np.uint8).reshape(h, w, 4).copy()

    def still(
        self,
        t: float,
        path: str,
        width: Optional[int] = None,
        height: Optional[int] = None,
        text_as_paths: bool = False,
        crop: Optional[float] = None,
        print_width: Optional[str] = None,
    ) -> None:
        """Writes the frame at ``t`` to ``path``, the format by its extension: ``.png``, or
        ``.svg`` / ``.pdf`` drawn as vectors with exact hidden lines (for print and LaTeX);
        byte-identical to ``rotviz render --still T --out path``. ``text_as_paths`` writes glyph
        outlines instead of text (SVG and PDF only). ``crop`` cuts the figure to what it draws
        with that margin (pixels at 720 lines; ``--crop M``); ``print_width`` (``"8cm"``,
        ``"80mm"``, ``"3in"``, ``"226pt"``) is its printed width (``--width``), where the scene's
        ``label_size_pt`` is measured. ``width`` and ``height`` are pixels."""
        kind = str(path).lower().rsplit(".", 1)[-1]
        crop = None if crop is None else float(crop)
        if kind == "png":
            data = _scene_errors(
                lambda: self._core.still_png(
                    float(t), width, height, crop, print_width, text_as_paths
                )
            )
        elif kind in ("svg", "pdf"):
            data = _scene_errors(
                lambda: self._core.still_vector(
                    float(t), kind, width, height, text_as_paths, crop, print_width
                )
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
        progress: Any = None,
        interactive: bool = False,
    ) -> "Animation | Interactive":
        """The whole motion as an :class:`Animation` ("mp4", "apng", "gif"; "webm" and "mov"
        need ffmpeg), as ``rotviz render --out FILE`` makes it. ``progress``: None (default) a
        tqdm bar, notebook-aware, when tqdm is installed and there are 50 frames or more; True
        a bar always (tqdm, else a line on stderr); False none; or a callable(done, total).
        Ctrl-C stops it at the next frame with KeyboardInterrupt. ``interactive=True``: the
        interactive page instead, with this video beneath for front ends that strip scripts
        (see :meth:`interactive`)."""
        if interactive:
            w, h = self.size_for(width, height)
            page = _scene_errors(lambda: self._core.page(0.0))
            video = self.animate(format, width, height, frames, fps, hold, loops, quality, progress)
            return Interactive(page, w, h, video._repr_html_())
        report = _progress_bar(progress, self.name)
        data = _scene_errors(
            lambda: self._core.animate(
                format, width, height, frames, fps, hold, loops, quality, report
            )
        )
        w, h = self.size_for(width, height)
        return Animation(data, format.lower(), w, h)

    def latex(
        self,
        path: str,
        frames: Optional[int] = None,
        fps: Optional[float] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
        poster: Optional[float] = None,
        controls: bool = False,
        loops: Optional[int] = None,
        print_width: Optional[str] = None,
        steps: Optional[Sequence[float]] = None,
        text_as_paths: bool = False,
        progress: Any = None,
    ) -> None:
        """Writes the motion for LaTeX's ``animate`` package to ``path`` (``NAME.tex``), with
        ``NAME-frames.pdf`` (a vector page per frame) and ``NAME.timeline`` beside it, as
        ``rotviz render --out NAME.tex`` does: ``\\input`` it in a document that loads
        ``animate``. ``poster`` is the time shown where the animation cannot play (default: a
        sweep's last frame, else the middle one), ``controls`` adds the control bar, ``loops``
        is 0 (again and again, the default) or 1 (once), ``print_width`` (``"8cm"``) its width
        on the page. ``steps=[0, 1.5, 3]`` writes Beamer steps instead: a page at each time
        and a snippet of overlays. ``progress`` as for :meth:`animate`."""
        report = _progress_bar(progress, self.name)
        times = None if steps is None else [float(t) for t in steps]
        _scene_errors(
            lambda: self._core.latex(
                str(path), frames, fps, width, height,
                None if poster is None else float(poster), bool(controls), loops,
                print_width, times, bool(text_as_paths), report,
            )
        )

    def sheet(
        self,
        cols: int,
        rows: int,
        path: Optional[str] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
    ) -> Optional[Png]:
        """A contact sheet of ``cols``×``rows`` frames evenly spanning the motion (first and
        last included), each tile ``width``×``height``, as ``rotviz render --sheet CxR`` makes
        it: written to ``path`` (.png, .svg or .pdf), or returned as a :class:`Png` that
        Jupyter shows inline."""
        kind = "png" if path is None else str(path).lower().rsplit(".", 1)[-1]
        data = _scene_errors(lambda: self._core.sheet(int(cols), int(rows), kind, width, height))
        return _png_or_file(data, path)

    def plot(
        self,
        series: Optional[Sequence[str]] = None,
        path: Optional[str] = None,
        width: Optional[int] = None,
        height: Optional[int] = None,
    ) -> Optional[Png]:
        """The motion's time series as ``rotviz plot`` draws them: ``series`` among "omega",
        "energy", "euler", "euler_parameters", "cayley_klein" (default: the scene's panels',
        else ω and the energy); written to ``path`` (.png, .svg, .pdf) or returned as a
        :class:`Png`."""
        kind = "png" if path is None else str(path).lower().rsplit(".", 1)[-1]
        names = None if series is None else [str(x) for x in series]
        data = _scene_errors(lambda: self._core.plot(names, kind, width, height))
        return _png_or_file(data, path)

    def interactive(
        self, t: float = 0.0, width: int = 640, height: Optional[int] = None, fallback: str = "still"
    ) -> Interactive:
        """The scene as the interactive page (see :class:`Interactive`), opening at ``t``, its
        frame ``width``×``height`` in the notebook (height: the scene's aspect). ``fallback``
        where scripts are stripped: "still" (a PNG at ``t``), "video" (the MP4, as
        :meth:`animate` makes it) or "none"."""
        page = _scene_errors(lambda: self._core.page(float(t)))
        w, h = self.size_for(width, height)
        if fallback == "still":
            png = _scene_errors(lambda: self._core.still_png(float(t), w, h))
            encoded = base64.b64encode(png).decode("ascii")
            shown = f'<img width="{w}" height="{h}" alt="{_html.escape(self.name)}" src="data:image/png;base64,{encoded}"/>'
        elif fallback == "video":
            shown = self.animate("mp4", width=w, height=h, progress=False)._repr_html_()
        elif fallback == "none":
            shown = ""
        else:
            raise ValueError(f'fallback is "still", "video" or "none", got {fallback!r}')
        return Interactive(page, w, h, shown)

    def _repr_html_(self) -> Optional[str]:
        """The interactive figure, for Jupyter, with a still beneath for front ends that strip
        scripts (None where the scene does not stand alone as text, or no graphics adapter
        opens: Jupyter then shows the still or the text form)."""
        try:
            return self.interactive(self.duration / 2)._repr_html_()
        except Exception:
            return None

    def _repr_png_(self) -> Optional[bytes]:
        """A still in the middle of the motion, 640 pixels wide, for Jupyter (None where no
        graphics adapter can be opened: Jupyter then shows the text form)."""
        try:
            return _scene_errors(lambda: self._core.still_png(self.duration / 2, 640, None))
        except Exception:
            return None

    def __repr__(self) -> str:
        return f"<rotviz.Scene {self.name!r}, {self.duration} s, {self.frame_count} frames>"


from .rotation import Rotation  # noqa: E402  (it converts through convert above)
