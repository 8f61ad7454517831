"""The maneuver optimal-control problem in CasADi, solved with IPOPT (H-OBCA style).

Decision variables: states s_k = (x, y, heading, v), k = 0..N; controls u_k = (steer, accel),
k = 0..N-1; one sampling time h (free final time T = N h); for every obstacle polygon
{p : A p <= b} and sample k >= 1 the OBCA dual variables lambda >= 0 and mu >= 0.

    min  w_T N h + w_E h sum_k (accel_k^2 + ((steer_{k+1} - steer_k) / h)^2)
    s.t. s_{k+1} = midpoint_step(s_k, u_k, h)           (kinematic bicycle, rear axle)
         s_0 = start (v = 0), s_N = goal (v = 0)
         |steer| <= max, |accel| <= max, v_min <= v <= v_max, |steer_{k+1} - steer_k| <= rate h
         every body corner inside every keep-in half-plane at k = 1..N-1 (exact for a rectangle)
         -g^T mu + (A t_k - b)^T lambda >= d_min,  G^T mu + R_k^T A^T lambda = 0,  ||A^T lambda||^2 <= 1
The body is {R_k z + t_k : G z <= g}: the rectangle around the rear axle t_k = (x_k, y_k).
"""

from __future__ import annotations

import functools
import os
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..config import VehicleConfig
from ..geometry import Pose2D, VehicleShape
from .model import midpoint_step
from .scene import Scene

if TYPE_CHECKING:  # CasADi is imported by the functions that build and solve a problem
    import casadi as ca

# IPOPT's linear algebra (MUMPS) runs on CasADi's bundled OpenBLAS, and its results depend on the
# number of threads OpenBLAS uses: a hard re-plan's iterates differ between 1 and 2 threads after
# about 35 iterations, so a re-plan could succeed on one machine and fail on another. One thread,
# set before the first solver loads the library (OpenBLAS reads it then), makes a solve the same
# everywhere, whatever the environment asks for; problems this small gain nothing from more.
os.environ["OPENBLAS_NUM_THREADS"] = "1"


@dataclass(frozen=True)
class SolverOptions:
    """IPOPT settings, explicit so a library records exactly how it was solved."""

    tol: float = 1e-8
    constr_viol_tol: float = 1e-9
    acceptable_tol: float = 1e-6
    max_iter: int = 3000
    max_wall_time_s: float = 1e6        # IPOPT's own wall-clock limit: effectively none (work is bounded by max_iter)
    max_hessian_perturbation: float = 1e20  # IPOPT's largest inertia-correction regularization (its default)
    max_resto_iter: int = 3000000       # successive iterations in IPOPT's restoration phase (its default)
    h_min_s: float = 0.02               # bounds of the sampling time
    h_max_s: float = 1.0

    def ipopt(self) -> dict:
        return {"ipopt.tol": self.tol, "ipopt.constr_viol_tol": self.constr_viol_tol,
                "ipopt.acceptable_tol": self.acceptable_tol, "ipopt.max_iter": self.max_iter,
                "ipopt.max_wall_time": self.max_wall_time_s,
                "ipopt.max_hessian_perturbation": self.max_hessian_perturbation,
                "ipopt.max_resto_iter": self.max_resto_iter, "ipopt.print_level": 0,
                "ipopt.sb": "yes", "print_time": False}


@dataclass(frozen=True)
class Limits:
    """Vehicle bounds of the optimization (SPEC "Maneuver library")."""

    max_steer: float
    max_accel: float
    min_speed: float
    max_speed: float
    max_steer_rate: float
    wheelbase: float

    @classmethod
    def from_vehicle(cls, v: VehicleConfig) -> "Limits":
        return cls(v.max_steer_rad, v.max_accel_mps2, v.min_speed_mps, v.max_speed_mps,
                   v.max_steer_rate_radps, v.wheelbase_m)


@dataclass(frozen=True)
class OcpResult:
    """IPOPT's answer. states (N+1, 4), controls (N, 2), h (s)."""

    success: bool
    status: str
    iterations: int
    solve_time_s: float
    objective: float
    states: np.ndarray
    controls: np.ndarray
    h: float
    info: dict = field(default_factory=dict)


def _halfspaces(poly: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A (k, 2) with unit outward rows and b (k,) with poly = {p : A p <= b} (counter-clockwise poly)."""
    e = np.roll(poly, -1, axis=0) - poly
    A = np.stack([e[:, 1], -e[:, 0]], axis=1)
    A = A / np.linalg.norm(A, axis=1)[:, None]
    return A, np.sum(A * poly, axis=1)


def _dual_guess(poses: np.ndarray, A: np.ndarray, b: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """lambda on the obstacle edge that separates best, mu to match: (n, k) and (n, 4)."""
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    local = np.array([[g[0], g[1]], [g[0], -g[3]], [-g[2], -g[3]], [-g[2], g[1]]])
    wx = poses[:, 0, None] + c[:, None] * local[:, 0] - s[:, None] * local[:, 1]
    wy = poses[:, 1, None] + s[:, None] * local[:, 0] + c[:, None] * local[:, 1]
    sep = (A[None, :, None, 0] * wx[:, None] + A[None, :, None, 1] * wy[:, None]).min(-1) - b[None]
    j = sep.argmax(axis=1)
    lam = np.zeros((len(poses), len(b)))
    lam[np.arange(len(poses)), j] = 1.0
    a = A[j]
    q = -np.stack([c * a[:, 0] + s * a[:, 1], -s * a[:, 0] + c * a[:, 1]], axis=1)  # -R^T a
    mu = np.concatenate([np.maximum(q, 0), np.maximum(-q, 0)], axis=1)
    return lam, mu


@dataclass(frozen=True)
class _Structure:
    """What fixes the NLP's shape; everything else (start, goal, obstacles, margins) is a parameter."""

    n: int
    poly_sizes: tuple[int, ...]
    n_half_planes: int
    shape: VehicleShape
    limits: Limits
    time_weight: float
    effort_weight: float
    options: SolverOptions
    max_multiplier: float = float("inf")  # stop a solve whose constraint multipliers pass this (diverging)


@functools.cache
def _divergence_stop_class() -> type:
    """The IPOPT iteration callback's class: a CasADi Callback, so it is defined when the first
    problem is built (CasADi imported then), not when this module is imported."""
    import casadi as ca

    class _DivergenceStop(ca.Callback):
        """IPOPT iteration callback: stop (status User_Requested_Stop) once the largest constraint
        multiplier passes `limit`. A count of the iterate, not of time, so the same solve stops at the
        same iteration under any load. In the diverging re-plans of docs/maneuvers.md the multipliers
        climb past 1e10 within a few iterations, right before IPOPT's inertia correction spends seconds
        in one iteration; no successful re-plan measured passed 4.5e7."""

        def __init__(self, nx: int, ng: int, n_params: int, limit: float) -> None:
            ca.Callback.__init__(self)
            self.nx, self.ng, self.n_params, self.limit = nx, ng, n_params, limit
            self.lam_g_index = ca.nlpsol_out().index("lam_g")
            self.stopped = False
            self.construct("divergence_stop", {})

        def get_n_in(self) -> int:
            return ca.nlpsol_n_out()

        def get_n_out(self) -> int:
            return 1

        def get_name_in(self, i: int) -> str:
            return ca.nlpsol_out(i)

        def get_name_out(self, i: int) -> str:
            return "stop"

        def get_sparsity_in(self, i: int) -> ca.Sparsity:
            name = ca.nlpsol_out(i)
            if name == "f":
                return ca.Sparsity.scalar()
            if name in ("x", "lam_x"):
                return ca.Sparsity.dense(self.nx)
            if name in ("g", "lam_g"):
                return ca.Sparsity.dense(self.ng)
            if name == "lam_p":
                return ca.Sparsity.dense(self.n_params)
            return ca.Sparsity(0, 0)

        def has_eval_buffer(self) -> bool:
            return True

        def eval_buffer(self, arg: list, res: list) -> int:
            # CasADi's own buffers: converting lam_g to an array (np.asarray of a DM) took 0.12 ms
            # per iteration, a viewed buffer takes microseconds.
            lam_g = np.frombuffer(arg[self.lam_g_index], dtype=np.float64)
            stop = bool(lam_g.size) and float(np.abs(lam_g).max()) > self.limit
            self.stopped = self.stopped or stop
            np.frombuffer(res[0], dtype=np.float64)[0] = 1.0 if stop else 0.0
            return 0

    return _DivergenceStop


@dataclass(frozen=True)
class _Compiled:
    solver: ca.Function
    lbg: np.ndarray
    ubg: np.ndarray
    n_params: int
    stop: ca.Callback | None = None   # _divergence_stop_class()'s


@functools.lru_cache(maxsize=32)
def _compile(st: _Structure) -> _Compiled:
    """Build the NLP once per structure (building takes longer than a re-plan's solve).

    A pure function of its frozen argument, memoised: a re-plan with the same number of samples and
    obstacles reuses the solver; starts, goals and obstacles enter as bounds and parameters.
    """
    import casadi as ca

    N, lim, shape = st.n, st.limits, st.shape
    X = ca.SX.sym("X", 4, N + 1)
    U = ca.SX.sym("U", 2, N)
    h = ca.SX.sym("h")
    g_vec = np.array([shape.front_m, shape.half_width_m, shape.rear_m, shape.half_width_m])
    w = [ca.vec(X), ca.vec(U), h]
    params = []
    cons, lbg, ubg = [], [], []
    inf = np.inf

    def con(expr: ca.SX, lo: float, hi: float) -> None:
        cons.append(ca.vec(expr))
        lbg.append(np.full(expr.numel(), lo))
        ubg.append(np.full(expr.numel(), hi))

    for k in range(N):
        con(X[:, k + 1] - midpoint_step(X[:, k], U[:, k], h, lim.wheelbase), 0.0, 0.0)
    dsteer = U[0, 1:] - U[0, :-1]
    if N > 1:
        con(dsteer - lim.max_steer_rate * h, -inf, 0.0)
        con(-dsteer - lim.max_steer_rate * h, -inf, 0.0)
    cth, sth = ca.cos(X[2, 1:]), ca.sin(X[2, 1:])
    corners = [(g_vec[0], g_vec[1]), (g_vec[0], -g_vec[3]), (-g_vec[2], -g_vec[3]), (-g_vec[2], g_vec[1])]
    # samples 1..N-1: the start and the goal are fixed (the goal's placement is the geometry's)
    ci, si = cth[:-1], sth[:-1]
    for _ in range(st.n_half_planes):
        hp = ca.SX.sym("hp", 3)                                      # a_x, a_y, b - sample margin
        params.append(hp)
        if N < 2:
            continue
        for cx, cy in corners:
            px = X[0, 1:N] + ci * cx - si * cy
            py = X[1, 1:N] + si * cx + ci * cy
            con(hp[0] * px + hp[1] * py - hp[2], -inf, 0.0)
    d_min = ca.SX.sym("d_min")
    params.append(d_min)
    for K in st.poly_sizes:
        A = ca.SX.sym("A", K, 2)
        b = ca.SX.sym("b", K)
        params += [ca.vec(A), b]
        lam = ca.SX.sym("lam", K, N)
        mu = ca.SX.sym("mu", 4, N)
        w += [ca.vec(lam), ca.vec(mu)]
        At = ca.mtimes(A, X[:2, 1:])                                  # (K, N)
        c1 = -ca.mtimes(ca.DM(g_vec).T, mu) + ca.sum1((At - ca.repmat(b, 1, N)) * lam)
        con(c1 - d_min, 0.0, inf)
        ATl = ca.mtimes(A.T, lam)                                     # (2, N)
        # G^T mu + R^T A^T lambda = 0
        con(mu[0, :] - mu[2, :] + cth * ATl[0, :] + sth * ATl[1, :], 0.0, 0.0)
        con(mu[1, :] - mu[3, :] - sth * ATl[0, :] + cth * ATl[1, :], 0.0, 0.0)
        con(ATl[0, :] ** 2 + ATl[1, :] ** 2, -inf, 1.0)
    effort = ca.sumsqr(U[1, :]) * h + (ca.sumsqr(dsteer) / h if N > 1 else 0)
    J = st.time_weight * N * h + st.effort_weight * effort
    P = ca.vertcat(*params)
    Wv, G = ca.vertcat(*w), ca.vertcat(*cons)
    nlp = {"x": Wv, "f": J, "g": G, "p": P}
    opts = st.options.ipopt()
    stop = None
    if np.isfinite(st.max_multiplier):
        stop = _divergence_stop_class()(int(Wv.numel()), int(G.numel()), int(P.numel()), st.max_multiplier)
        opts["iteration_callback"] = stop
    solver = ca.nlpsol("maneuver", "ipopt", nlp, opts)
    return _Compiled(solver, np.concatenate(lbg), np.concatenate(ubg), int(P.numel()), stop)


def solve_maneuver(start: Pose2D, goal: Pose2D, scene: Scene, shape: VehicleShape, limits: Limits,
                   init_states: np.ndarray, init_controls: np.ndarray, init_h: float,
                   time_weight: float, effort_weight: float,
                   options: SolverOptions = SolverOptions(), max_multiplier: float = float("inf")) -> OcpResult:
    """Solve the problem above from a warm start (states (N+1, 4), controls (N, 2), h).

    max_multiplier: end the solve as diverging (status "Diverging") once a constraint multiplier
    passes it; infinite (IPOPT alone) for the library."""
    N = len(init_controls)
    polys = [np.asarray(p, dtype=float) for p in scene.polygons]
    st = _Structure(N, tuple(len(p) for p in polys), len(scene.half_planes), shape, limits,
                    float(time_weight), float(effort_weight), options, float(max_multiplier))
    t0 = time.perf_counter()
    comp = _compile(st)
    build_s = time.perf_counter() - t0
    g_vec = np.array([shape.front_m, shape.half_width_m, shape.rear_m, shape.half_width_m])
    inf = np.inf
    lbx = np.tile(np.array([[-inf], [-inf], [-inf], [limits.min_speed]]), (1, N + 1))
    ubx = np.tile(np.array([[inf], [inf], [inf], [limits.max_speed]]), (1, N + 1))
    for k, pose in ((0, start), (N, goal)):
        lbx[:, k] = ubx[:, k] = [pose.x, pose.y, pose.heading, 0.0]
    xs = init_states.copy()
    xs[0, :], xs[-1, :] = lbx[:, 0], lbx[:, N]
    umax = np.array([limits.max_steer, limits.max_accel])
    x0 = [xs.ravel(), np.clip(init_controls, -umax, umax).ravel(),
          [np.clip(init_h, options.h_min_s, options.h_max_s)]]
    lb = [lbx.T.ravel(), np.tile(-umax, N), [options.h_min_s]]
    ub = [ubx.T.ravel(), np.tile(umax, N), [options.h_max_s]]
    par = [np.array([hp.a[0], hp.a[1], hp.b - hp.sample_margin]) for hp in scene.half_planes]
    par.append(np.array([scene.polygon_margin]))
    for poly in polys:
        A, b = _halfspaces(poly)
        par += [A.ravel(order="F"), b]
        lam0, mu0 = _dual_guess(xs[1:, :3], A, b, g_vec)
        x0 += [lam0.ravel(), mu0.ravel()]
        lb += [np.zeros(lam0.size + mu0.size)]
        ub += [np.full(lam0.size + mu0.size, inf)]
    t1 = time.perf_counter()
    if comp.stop is not None:
        comp.stop.stopped = False
    sol = comp.solver(x0=np.concatenate(x0), lbx=np.concatenate(lb), ubx=np.concatenate(ub),
                      lbg=comp.lbg, ubg=comp.ubg, p=np.concatenate(par))
    elapsed = time.perf_counter() - t1
    stats = comp.solver.stats()
    z = np.asarray(sol["x"]).ravel()
    n_x = 4 * (N + 1)
    states = z[:n_x].reshape(N + 1, 4)
    controls = z[n_x:n_x + 2 * N].reshape(N, 2)
    h_opt = float(z[n_x + 2 * N])
    status = str(stats.get("return_status", ""))
    if comp.stop is not None and comp.stop.stopped:
        status = "Diverging"
    return OcpResult(bool(stats.get("success", False)) and status != "Diverging", status,
                     int(stats.get("iter_count", -1)), elapsed, float(sol["f"]), states, controls, h_opt,
                     {"n_variables": int(z.size), "n_constraints": int(comp.lbg.size), "build_s": build_s})
