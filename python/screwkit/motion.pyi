# Type stubs for screwkit.motion (classes from the compiled extension).
from typing import Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.ArrayLike, Sequence[float]]
F64 = npt.NDArray[np.float64]

class Curve:
    @property
    def t_begin(self) -> float: ...
    @property
    def t_end(self) -> float: ...
    def jets(self, ts: ArrayLike) -> F64: ...  # (m, 5, 3)
    def frenet_scalars(self, ts: ArrayLike) -> F64: ...  # (m, 3): v, kappa, tau

class PiecewisePolynomial(Curve):
    def __init__(self, breaks: ArrayLike, coeffs: ArrayLike) -> None: ...
    @property
    def breaks(self) -> list[float]: ...
    @property
    def coeffs(self) -> F64: ...  # (pieces, 3, degree + 1)

class Helix(Curve):
    def __init__(self, radius: float, pitch: float, t_begin: float, t_end: float, frame: Optional[ArrayLike] = None) -> None: ...
    @property
    def radius(self) -> float: ...
    @property
    def pitch(self) -> float: ...
    @property
    def frame(self) -> F64: ...  # (4, 4)

def cubic_spline(points: ArrayLike, t: Optional[ArrayLike] = None, end: str = "natural",
                 d_begin: Optional[ArrayLike] = None, d_end: Optional[ArrayLike] = None) -> PiecewisePolynomial: ...
class Motion:
    def sample(self, ts: ArrayLike) -> Tuple[F64, F64, F64]: ...

class ProjectedMotion(Motion):
    def __init__(self, poses: ArrayLike, basis: str = "bernstein", W: Optional[ArrayLike] = None) -> None: ...
    @staticmethod
    def from_points(poses: ArrayLike, basis: str, points: ArrayLike) -> ProjectedMotion: ...
    @property
    def W(self) -> F64: ...
    @property
    def centre(self) -> F64: ...

class FrenetMotion(Motion):
    def __init__(self, curve: Curve) -> None: ...
    def sample(self, ts: ArrayLike) -> Tuple[F64, F64, F64]: ...  # poses (m,4,4), twists (m,6), twist dots (m,6)

class BishopMotion(Motion):
    def __init__(self, curve: Curve, normal0: Optional[ArrayLike] = None, tol: float = 1e-13) -> None: ...
    def sample(self, ts: ArrayLike) -> Tuple[F64, F64, F64]: ...
    @property
    def knots(self) -> list[float]: ...
    @property
    def normals(self) -> F64: ...

def follow_path(chain: object, motion: Motion, theta0: ArrayLike, ts: ArrayLike, rtol: float = 1e-10,
                atol: float = 1e-12, min_sigma: float = 1e-4, gain: float = 0.0, order: int = 1) -> F64: ...  # (m, 6)
def path_drift(chain: object, motion: Motion, ts: ArrayLike, thetas: ArrayLike) -> F64: ...  # (m, 2)
