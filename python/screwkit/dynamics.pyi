from typing import Sequence, Union

import numpy as np
import numpy.typing as npt

from ._core import Chain

ArrayLike = Union[npt.ArrayLike, Sequence[float]]
F64 = npt.NDArray[np.float64]

class Dynamics:
    def __init__(self, chain: Chain, gravity: ArrayLike = (0.0, 0.0, -9.81)) -> None: ...
    @property
    def chain(self) -> Chain: ...
    @property
    def gravity(self) -> F64: ...
    @property
    def dof(self) -> int: ...
    def mass_matrix(self, q: ArrayLike) -> F64: ...  # (n, n)
    def bias(self, q: ArrayLike, qd: ArrayLike) -> F64: ...  # C(q, qd) qd
    def gravity_forces(self, q: ArrayLike) -> F64: ...
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> F64: ...
    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike) -> F64: ...
    def inverse_dynamics_batch(self, Q: ArrayLike, QD: ArrayLike, QDD: ArrayLike) -> F64: ...  # (m, n)
    def forward_dynamics_batch(self, Q: ArrayLike, QD: ArrayLike, TAU: ArrayLike) -> F64: ...  # (m, n)
    def kinetic_energy(self, q: ArrayLike, qd: ArrayLike) -> float: ...
    def potential_energy(self, q: ArrayLike) -> float: ...
    def mass_matrix_derivatives(self, q: ArrayLike) -> F64: ...  # (n, n, n), [k] = dA/dq_k
    def coriolis_coefficients(self, q: ArrayLike) -> F64: ...  # (n, n, n), B[i, j, k]

def spatial_inertia(mass: float, com: ArrayLike, inertia: ArrayLike) -> F64: ...  # (6, 6)
