from dataclasses import dataclass
from typing import Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from ._core import Chain
from .control import OpenLoopController
from .variational import Force, Lagrangian, VariationalIntegrator

ArrayLike = Union[npt.ArrayLike, Sequence[float]]
F64 = npt.NDArray[np.float64]

class Block:
    e_begin: int
    e_end: int
    q_begin: int
    q_end: int
    u_begin: int
    u_end: int

class Transcription:
    def __init__(self, integrator: VariationalIntegrator, N: int, qd0: ArrayLike, qdT: ArrayLike,
                 free_time: bool = False) -> None: ...
    @property
    def free_time(self) -> bool: ...
    @property
    def dof(self) -> int: ...
    @property
    def steps(self) -> int: ...
    @property
    def step_controls(self) -> int: ...
    @property
    def num_variables(self) -> int: ...
    @property
    def num_equations(self) -> int: ...
    def block(self, e_begin: int, e_end: int) -> Block: ...
    def shape(self, block: Block) -> Tuple[int, int]: ...
    def evaluate(self, block: Block, x: ArrayLike, jacobian: bool = False) -> Union[F64, Tuple[F64, F64]]: ...
    def sparsity(self, block: Block) -> npt.NDArray[np.int64]: ...  # (k, 2) rows, columns
    def effort_weights(self, R: Optional[ArrayLike] = None) -> F64: ...
    @property
    def step_variables(self) -> int: ...
    def lagrangian_hessian(self, q: ArrayLike, u: ArrayLike, h: float, lam: ArrayLike) -> F64: ...  # (N, d, d)

@dataclass
class Solution:
    t: F64
    q: F64
    p: F64
    qd: F64
    u: F64
    u_times: F64
    cost: float
    success: bool
    status: str
    solver: str
    iterations: Optional[int]
    evaluations: int
    kkt: Dict[str, float]
    solve_time: float
    def control(self, t: ArrayLike) -> F64: ...
    def state(self, t: ArrayLike) -> Tuple[F64, F64]: ...
    def controller(self) -> OpenLoopController: ...

class Problem:
    system: Lagrangian
    force: Force
    N: int
    T: float
    h: float
    method: str
    q0: F64
    qd0: F64
    qT: F64
    qdT: F64
    integrator: VariationalIntegrator
    transcription: Transcription
    samples: int
    m: int
    weights: F64
    unit_weights: F64
    free_time: bool
    T_bounds: Tuple[float, float]
    time_weight: float
    def __init__(self, system: Union[Lagrangian, Chain], N: int, T: float, q0: ArrayLike, qd0: ArrayLike,
                 qT: ArrayLike, qdT: ArrayLike, *, force: Optional[Force] = None,
                 bounds: Optional[Mapping[str, Tuple[ArrayLike, ArrayLike]]] = None, method: str = "midpoint",
                 effort: Optional[ArrayLike] = None, gravity: ArrayLike = (0.0, 0.0, -9.81), free_time: bool = False,
                 T_bounds: Optional[Tuple[float, float]] = None, time_weight: float = 0.0) -> None: ...
    @property
    def dof(self) -> int: ...
    def q_scaling(self) -> F64: ...
    def initial_guess(self) -> Tuple[F64, F64]: ...
    def residuals(self, q: ArrayLike, u: ArrayLike, h: Optional[float] = None) -> F64: ...
    def solve(self, solver: str = "ipopt", initial_guess: Optional[Tuple[ArrayLike, ArrayLike]] = None, *,
              tol: float = 1e-8, max_iterations: int = 3000, options: Optional[dict] = None,
              verbose: bool = False) -> Solution: ...

PUMA560_ARMATURE: Tuple[float, ...]
PUMA560_TORQUE_LIMITS: Tuple[float, ...]
TWO_LINK_GRAVITY: Tuple[float, float, float]

def orbit_transfer(N: int = 100, method: str = "midpoint", r0: float = 1.0, rT: float = 2.0, gm: float = 1.0) -> Problem: ...
def orbit_replay_miss(sol: Solution, r0: float = 1.0, rT: float = 2.0, gm: float = 1.0) -> float: ...
def two_link_chain(mass: float = 1.0, length: float = 1.0, radius: float = 0.01) -> Chain: ...
def two_link(N: int = 100, method: str = "midpoint", qT: ArrayLike = (0.5, -0.5), T: float = 1.0) -> Problem: ...
def puma560_chain() -> Chain: ...
def puma560_point_to_point(N: int = 100, method: str = "midpoint", qT: ArrayLike = ..., T: float = 1.5) -> Problem: ...
