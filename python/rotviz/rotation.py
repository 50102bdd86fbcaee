"""``rotviz.Rotation``: one rotation, in the spirit of scipy's, in the chapter's convention.

A rotation is held as the chapter's passive matrix A (``x_body = A · x_space``: the
components of a fixed vector in the rotated axes). Every conversion goes through the same
library as ``rotviz convert`` (z-x-z Euler angles by default, or any convention it knows).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

import numpy as np


class Rotation:
    """One rotation, as the passive matrix A of the chapter (``A = B(ψ)·C(θ)·D(φ)`` for z-x-z
    Euler angles).

    ``r2 * r1`` is r1 followed by r2 (A = A₂·A₁); ``r.inv()`` the way back (Aᵀ); ``r.apply(v)``
    the components of the space vector(s) ``v`` in the rotated axes (A·v; ``r.inv().apply``
    goes back). scipy's ``Rotation`` rotates vectors (active): :meth:`to_scipy` and
    :meth:`from_scipy` convert between the two (scipy's matrix is Aᵀ).
    """

    __slots__ = ("_a",)

    def __init__(self, matrix: Any, orthonormalize: bool = False) -> None:
        from . import convert

        a = convert(matrix=matrix, orthonormalize=orthonormalize)["matrix"]
        a.setflags(write=False)
        self._a = a

    # --- made from ---

    @classmethod
    def identity(cls) -> "Rotation":
        return cls(np.eye(3))

    @classmethod
    def from_matrix(cls, matrix: Any, orthonormalize: bool = False) -> "Rotation":
        """The passive matrix A (3×3, orthogonal to 1e-9, or the nearest rotation with
        ``orthonormalize=True``)."""
        return cls(matrix, orthonormalize)

    @classmethod
    def from_euler(
        cls, angles: Sequence[float], convention: str = "zxz-passive", degrees: bool = False
    ) -> "Rotation":
        """Euler angles (φ, θ, ψ for the default z-x-z passive convention; radians unless
        ``degrees``) in any convention ``rotviz convert --convention`` knows."""
        from . import convert

        return cls(convert(euler=angles, convention=convention, degrees=degrees)["matrix"])

    @classmethod
    def from_euler_parameters(cls, e: Sequence[float]) -> "Rotation":
        """Euler parameters (e0, e1, e2, e3), unit norm to 1e-9."""
        from . import convert

        return cls(convert(quaternion=e)["matrix"])

    @classmethod
    def from_axis_angle(
        cls, axis: Sequence[float], angle: float, degrees: bool = False
    ) -> "Rotation":
        """Euler's theorem: the rotation by χ = ``angle`` about the unit ``axis`` (space
        coordinates), as :meth:`as_axis_angle` gives them."""
        n = np.asarray(axis, dtype=float).reshape(3)
        length = np.linalg.norm(n)
        if not (np.isfinite(length) and length > 0):
            raise ValueError("the axis must be a non-zero, finite vector")
        chi = np.radians(angle) if degrees else float(angle)
        e = np.concatenate([[np.cos(chi / 2)], n / length * np.sin(chi / 2)])
        return cls.from_euler_parameters(e)

    @classmethod
    def from_scipy(cls, rotation: Any) -> "Rotation":
        """A ``scipy.spatial.transform.Rotation`` (one rotation): its active matrix R is Aᵀ."""
        return cls(np.asarray(rotation.as_matrix()).T)

    # --- as ---

    def as_matrix(self) -> np.ndarray:
        """The passive matrix A (a copy)."""
        return self._a.copy()

    def _summary(self, convention: str = "zxz-passive") -> dict:
        from . import convert

        return convert(matrix=self._a, convention=convention)

    def as_euler(self, convention: str = "zxz-passive", degrees: bool = False) -> np.ndarray:
        """Canonical Euler angles in ``convention`` (φ, θ, ψ for z-x-z)."""
        e = self._summary(convention)["euler"]
        angles = np.array([e["phi"], e["theta"], e["psi"]])
        return np.degrees(angles) if degrees else angles

    def as_euler_parameters(self) -> np.ndarray:
        """(e0, e1, e2, e3)."""
        return self._summary()["euler_parameters"]

    def as_cayley_klein(self) -> dict:
        """α, β, γ, δ as complex numbers."""
        return self._summary()["cayley_klein"]

    def as_axis_angle(self) -> Tuple[Optional[np.ndarray], float]:
        """Euler's theorem: (axis, χ), χ in [0, π]; the axis is None for the identity."""
        s = self._summary()
        return s["axis"], s["angle"]

    def to_scipy(self) -> Any:
        """The same rotation as ``scipy.spatial.transform.Rotation`` (active: R = Aᵀ)."""
        try:
            from scipy.spatial.transform import Rotation as ScipyRotation
        except ImportError:
            raise ImportError("to_scipy needs scipy: pip install scipy") from None
        return ScipyRotation.from_matrix(self._a.T)

    # --- algebra ---

    def __mul__(self, other: "Rotation") -> "Rotation":
        if not isinstance(other, Rotation):
            return NotImplemented
        return Rotation(self._a @ other._a)

    def inv(self) -> "Rotation":
        return Rotation(self._a.T)

    def apply(self, vectors: Any) -> np.ndarray:
        """A·v for a vector (3,) or each row of (N, 3): the components in the rotated axes."""
        v = np.asarray(vectors, dtype=float)
        if v.shape[-1:] != (3,) or v.ndim > 2:
            raise ValueError(f"apply takes a vector (3,) or vectors (N, 3), got shape {v.shape}")
        return v @ self._a.T

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Rotation) and bool(np.array_equal(self._a, other._a))

    def __hash__(self) -> int:
        return hash(self._a.tobytes())

    def __reduce__(self):
        return (Rotation, (self._a.copy(),))

    def __repr__(self) -> str:
        phi, theta, psi = np.degrees(self.as_euler())
        return f"<rotviz.Rotation z-x-z φ={phi:.6g}° θ={theta:.6g}° ψ={psi:.6g}°>"
