"""One SQP solver for every trajectory method of Chapter 3 (VMC, DIP, PSM): a fair comparison.

Strategy
--------
The dissertation solves VMC, direct input programming and the pseudospectral method "by sequential
quadratic programming".  To compare the methods and not the solvers, all of them go through
:class:`NLP` here:

* the problem ``min f(z)  s.t.  c_ineq(z) >= 0,  c_eq(z) = 0,  lbz <= z <= ubz`` is given as CasADi
  expressions of the decision vector ``z`` (and optionally of a parameter vector ``p`` that changes
  between solves without recompiling: the VMC subspace, a wind case...);
* gradient and Jacobians are exact (CasADi algorithmic differentiation), compiled ONCE into
  ``casadi.Function`` objects (one evaluates ``f`` and ``grad f``, one ``c`` and ``dc/dz``);
* the solver is SciPy's SLSQP (Kraft's SQP: BFGS-updated Hessian of the Lagrangian, least-squares
  QP subproblems, L1 merit line search) with FIXED tolerances (:class:`SQPOptions`): the same for every
  method; scale ``f`` to O(1) and ``z`` to O(1) yourself;
* the result (:class:`SQPResult`) carries the status, iterations, function and Jacobian evaluations,
  the largest constraint violation and the wall time.  ``success`` means SLSQP reported convergence
  AND the violation is below ``SQPOptions.feas_tol``;
* SLSQP runs with single-threaded BLAS (:func:`lvlib.util.threads.single_thread_blas`): its
  subproblems are tiny dense least-squares problems, for which threads only add synchronisation.

No warning is filtered: none occurs in the book's and the tests' solves (checked with
``-W error::RuntimeWarning``); one that does is a symptom worth seeing.  An iterate that becomes
non-finite (NaN or inf from the model) ends the solve as a failure with
``status = STATUS_NONFINITE`` and ``success = False``, returning the last iterate at which the model
was finite; never the start point dressed up as a solution.

Example
-------
>>> import casadi as ca
>>> z = ca.SX.sym("z", 2)
>>> nlp = NLP(z, (z[0] - 1) ** 2 + (z[1] - 2) ** 2, c_ineq=1 - z[0] - z[1])
>>> res = nlp.solve([0.0, 0.0])
>>> bool(res.success), [round(float(v), 6) for v in res.z]
(True, [0.0, 1.0])
"""
from __future__ import annotations

import numbers
import time
from dataclasses import dataclass

import numpy as np

from lvlib.util.checks import check_bool, check_int, check_real
from lvlib.util.jitter import active, perturb
from lvlib.util.threads import single_thread_blas

__all__ = ["SQPOptions", "SQPResult", "NLP", "solve_nlp", "STATUS_NONFINITE"]

#: :attr:`SQPResult.status` when an SLSQP iterate became non-finite (SLSQP's own exit modes are 0-9)
STATUS_NONFINITE = -1


@dataclass(frozen=True)
class SQPOptions:
    """Fixed SLSQP settings shared by every method.

    Attributes
    ----------
    ftol : float
        SLSQP's accuracy goal (relative change of the objective / KKT measure).
    maxiter : int
        Iteration limit.
    feas_tol : float
        Largest constraint violation accepted as feasible (in the problem's scaled units).

    Raises
    ------
    TypeError
        ``ftol`` or ``feas_tol`` not a real number, ``maxiter`` not an integer.
    ValueError
        ``ftol`` not finite and > 0, ``maxiter < 1``, ``feas_tol`` not finite and >= 0.
    """

    ftol: float = 1e-9
    maxiter: int = 300
    feas_tol: float = 1e-6

    def __post_init__(self):
        check_real(self.ftol, "SQPOptions: ftol", lo=0.0, lo_open=True)
        check_int(self.maxiter, "SQPOptions: maxiter", lo=1)
        check_real(self.feas_tol, "SQPOptions: feas_tol", lo=0.0)


@dataclass(frozen=True)
class SQPResult:
    """Outcome of :meth:`NLP.solve`.

    Attributes
    ----------
    z : numpy.ndarray
        Solution (last iterate if not converged), clipped to the bounds.  When an iterate became
        non-finite: the last iterate at which the objective and its gradient were finite (the start
        point if there was none), with ``status = STATUS_NONFINITE`` and ``success = False``.
    f : float
        Objective at ``z``.
    success : bool
        Converged and ``violation <= feas_tol``.
    status : int
        SLSQP exit mode (0 = converged, 4 = incompatible constraints, 8 = positive directional
        derivative in line search, 9 = iteration limit, ...) or :data:`STATUS_NONFINITE`.
    message : str
        SLSQP's message, or what went non-finite.
    iterations : int
        SQP iterations.
    n_fev, n_jev : int
        Objective and constraint-Jacobian evaluations.
    violation : float
        max(0, -c_ineq, |c_eq|, bound violation) at ``z``.
    wall_time : float
        [s] (the SLSQP call only; compilation excluded).
    c_ineq, c_eq : numpy.ndarray
        Constraint values at ``z``.
    """

    z: np.ndarray
    f: float
    success: bool
    status: int
    message: str
    iterations: int
    n_fev: int
    n_jev: int
    violation: float
    wall_time: float
    c_ineq: np.ndarray
    c_eq: np.ndarray


class NLP:
    """A smooth NLP compiled once from CasADi expressions and solved by SLSQP (see module docstring).

    Parameters
    ----------
    z : casadi.SX or casadi.MX, shape (n, 1)
        Decision variables.
    f : casadi.SX or casadi.MX
        Scalar objective to minimize (scale it to O(1)).
    c_ineq : expression or list of expressions, optional
        Constraints required ``>= 0``.
    c_eq : expression or list of expressions, optional
        Constraints required ``= 0``.
    p : casadi.SX or casadi.MX, optional
        Parameter vector the expressions depend on (changed between solves without recompiling).
    name : str
        Label of the compiled functions.
    expand : bool
        With MX expressions, expand the compiled functions to SX (slower to build, faster to evaluate).
    jac_ineq : expression, optional
        Jacobian of ``c_ineq`` w.r.t. ``z`` (e.g. assembled by the chain rule from structure that AD
        would not exploit); default: CasADi AD.

    Raises
    ------
    TypeError
        ``z`` or ``p`` not a CasADi symbol (``casadi.SX`` or ``casadi.MX``); ``f``, ``c_ineq``, ``c_eq``
        (or an entry of their lists) or ``jac_ineq`` not a CasADi expression (``SX``, ``MX`` or ``DM``;
        list entries may also be real numbers); ``name`` not a str or ``expand`` not a bool.
    ValueError
        ``z`` not a column, ``f`` not scalar, or ``jac_ineq`` of the wrong shape.
    """

    def __init__(self, z, f, c_ineq=None, c_eq=None, p=None, name: str = "nlp", expand: bool = False,
                 jac_ineq=None):
        import casadi as ca

        symbol, expr = (ca.SX, ca.MX), (ca.SX, ca.MX, ca.DM)
        # type checks only (O(1)): the expressions themselves are not inspected
        if not isinstance(z, symbol):
            raise TypeError(f"z: expected a CasADi symbol (casadi.SX or casadi.MX column), got {type(z).__name__}")
        if not isinstance(f, expr):
            raise TypeError(f"f: expected a CasADi expression (casadi.SX, MX or DM), got {type(f).__name__}")
        for label, c in (("c_ineq", c_ineq), ("c_eq", c_eq)):
            if c is None or isinstance(c, expr):
                continue
            if not isinstance(c, (list, tuple)):
                raise TypeError(f"{label}: expected a CasADi expression, a list of them or None, "
                                f"got {type(c).__name__}")
            for i, ci in enumerate(c):
                if isinstance(ci, (bool, np.bool_)) or not isinstance(ci, (*expr, numbers.Real)):
                    raise TypeError(f"{label}[{i}]: expected a CasADi expression, got {type(ci).__name__}")
        if p is not None and not isinstance(p, symbol):
            raise TypeError(f"p: expected a CasADi symbol (casadi.SX or casadi.MX) or None, got {type(p).__name__}")
        if jac_ineq is not None and not isinstance(jac_ineq, expr):
            raise TypeError(f"jac_ineq: expected a CasADi expression or None, got {type(jac_ineq).__name__}")
        if not isinstance(name, str):
            raise TypeError(f"name: expected a str, got {type(name).__name__}")
        check_bool(expand, "expand")

        def cat(c):
            if c is None:
                return ca.DM.zeros(0, 1) if isinstance(z, ca.DM) else type(z).zeros(0, 1)
            if isinstance(c, (list, tuple)):
                c = ca.vertcat(*c) if len(c) else type(z).zeros(0, 1)
            return ca.vec(c)

        if z.shape[1] != 1:
            raise ValueError("NLP: z must be a column vector")
        if f.numel() != 1:
            raise ValueError("NLP: f must be scalar")
        self.nz = int(z.shape[0])
        gi, ge = cat(c_ineq), cat(c_eq)
        self.ni, self.ne = int(gi.shape[0]), int(ge.shape[0])
        args = [z] if p is None else [z, p]
        self.np = 0 if p is None else int(p.shape[0])
        self._f = ca.Function(f"{name}_f", args, [f, ca.gradient(f, z)])
        Ji = ca.jacobian(gi, z) if jac_ineq is None else jac_ineq
        if Ji.shape != (self.ni, self.nz):
            raise ValueError(f"NLP: jac_ineq must be {self.ni} x {self.nz}, got {Ji.shape}")
        self._gi = ca.Function(f"{name}_gi", args, [gi, Ji])
        self._ge = ca.Function(f"{name}_ge", args, [ge, ca.jacobian(ge, z)])
        if expand and isinstance(z, ca.MX):
            # MX graphs build fast; expanded to SX they evaluate faster (no per-node call overhead)
            self._f, self._gi, self._ge = self._f.expand(), self._gi.expand(), self._ge.expand()

    # ------------------------------------------------------------------------------------------
    def _args(self, z, p):
        return (z,) if self.np == 0 else (z, p)

    def evaluate(self, z, p=None):
        """Objective, constraints and their derivatives at a point.

        Parameters
        ----------
        z : array_like, shape (n,)
            Decision vector.
        p : array_like, optional
            Parameters (if the problem has any).

        Returns
        -------
        tuple
            ``(f, grad f, c_ineq, J_ineq, c_eq, J_eq)`` as NumPy arrays.
        """
        z = np.asarray(z, float)
        a = self._args(z, p)
        f, g = self._f(*a)
        ci, Ji = self._gi(*a)
        ce, Je = self._ge(*a)
        return (float(f), np.asarray(g).ravel(), np.asarray(ci).ravel(), np.asarray(Ji),
                np.asarray(ce).ravel(), np.asarray(Je))

    def violation(self, z, p=None, lbz=None, ubz=None) -> float:
        """Largest constraint (and bound) violation at a point.

        Parameters
        ----------
        z : array_like, shape (n,)
            Decision vector.
        p : array_like, optional
            Parameters (if the problem has any).
        lbz, ubz : array_like, optional
            Bounds on ``z``.

        Returns
        -------
        float
            ``max(0, -c_ineq, |c_eq|, lbz - z, z - ubz)``.
        """
        _, _, ci, _, ce, _ = self.evaluate(z, p)
        v = [0.0]
        if ci.size:
            v.append(float(np.max(-ci)))
        if ce.size:
            v.append(float(np.max(np.abs(ce))))
        z = np.asarray(z, float)
        if lbz is not None:
            v.append(float(np.max(np.asarray(lbz, float) - z)))
        if ubz is not None:
            v.append(float(np.max(z - np.asarray(ubz, float))))
        return max(v)

    def solve(self, z0, lbz=None, ubz=None, p=None, options: SQPOptions = SQPOptions(),
              precondition=None) -> SQPResult:
        """Solve by SLSQP from a start point.

        Parameters
        ----------
        z0 : array_like, shape (n,)
            Start point (finite; clipped to the bounds).
        lbz, ubz : array_like, optional
            Bounds on ``z`` (``-inf``/``inf`` entries allowed).
        p : array_like, optional
            Parameters (required if the problem has any).
        options : SQPOptions
            Tolerances and iteration limit.
        precondition : array_like, shape (k, k), optional
            Matrix ``T`` acting on the first k variables: SLSQP then iterates on ``y`` with
            ``z[:k] = z0[:k] + T y`` (gradients and Jacobians transformed in NumPy), which fixes badly
            scaled or strongly coupled variables without recompiling.  Those k variables must be
            unbounded (put their bounds in ``c_ineq``).

        Returns
        -------
        SQPResult
            Solution, status and effort.

        Raises
        ------
        TypeError
            ``options`` not an SQPOptions.
        ValueError
            ``z0`` of the wrong size or not finite; ``lbz`` or ``ubz`` not of shape (n,) or NaN; ``lbz > ubz``
            anywhere; ``p`` missing, of the wrong size or not finite; a bad ``precondition``.
        """
        from scipy.optimize import minimize

        z0 = np.asarray(z0, float).ravel()
        if z0.shape != (self.nz,):
            raise ValueError(f"NLP.solve: z0 has {z0.size} entries, expected {self.nz}")
        if not np.all(np.isfinite(z0)):
            raise ValueError("NLP.solve: z0 must be finite")
        if self.np:
            if p is None:
                raise ValueError(f"NLP.solve: p is missing: the problem has {self.np} parameters")
            p = np.asarray(p, float).ravel()
            if p.shape != (self.np,):
                raise ValueError(f"NLP.solve: p must have {self.np} entries")
            if not np.all(np.isfinite(p)):
                raise ValueError("NLP.solve: p must be finite")
        if not isinstance(options, SQPOptions):
            raise TypeError(f"NLP.solve: options must be an SQPOptions, got {type(options).__name__}")
        lb = np.full(self.nz, -np.inf) if lbz is None else np.asarray(lbz, float)
        ub = np.full(self.nz, np.inf) if ubz is None else np.asarray(ubz, float)
        for label, b in (("lbz", lb), ("ubz", ub)):
            if b.shape != (self.nz,):
                raise ValueError(f"NLP.solve: {label} must have shape ({self.nz},) like z, got {b.shape}")
            if np.any(np.isnan(b)):
                raise ValueError(f"NLP.solve: {label} must not be NaN (use -inf/inf for no bound)")
        if np.any(lb > ub):
            k = int(np.argmax(lb > ub))
            raise ValueError(f"NLP.solve: lbz > ubz at entry {k} ({lb[k]:g} > {ub[k]:g})")
        z0 = np.clip(perturb(z0, "slsqp"), lb, ub)     # the identity unless a harness asks for perturbed starts
        if precondition is None:
            T, k = None, 0
        else:
            T = np.asarray(precondition, float)
            k = T.shape[0]
            if T.shape != (k, k) or k > self.nz or not np.all(np.isfinite(T)):
                raise ValueError("NLP.solve: precondition must be a finite square matrix of size <= nz")
            if np.any(np.isfinite(lb[:k])) or np.any(np.isfinite(ub[:k])):
                raise ValueError("NLP.solve: preconditioned variables must be unbounded")
        zbase = z0.copy()

        def to_z(y):
            if T is None:
                return y
            z = y.copy()
            z[:k] = zbase[:k] + T @ y[:k]
            return z

        def to_y_jac(J):
            if T is None:
                return J
            J = J.copy()
            J[..., :k] = J[..., :k] @ T
            return J

        noisy = active() is not None
        counts = {"f": 0, "j": 0}
        cache: dict = {}
        last_finite = {"y": None}      # the last iterate whose objective and gradient were finite

        def fg(y):
            key = y.tobytes()
            if cache.get("fz") != key:
                counts["f"] += 1
                f, g = self._f(*self._args(to_z(y), p))
                fv, gv = float(f), to_y_jac(np.asarray(g).ravel())
                if noisy:      # rounding noise of another machine's arithmetic, when a harness asks for it
                    gv = perturb(gv, "slsqp-eval", zeros=False)
                cache["fz"], cache["fv"] = key, (fv, gv)
                if np.isfinite(fv) and np.all(np.isfinite(gv)):
                    last_finite["y"] = np.array(y, float)
            return cache["fv"]

        def make(fun, tag):
            def val(y):
                key = y.tobytes()
                if cache.get(tag) != key:
                    c, J = fun(*self._args(to_z(y), p))
                    if tag == "gi":
                        counts["j"] += 1
                    c, J = np.asarray(c).ravel(), to_y_jac(np.asarray(J))
                    if noisy:
                        c, J = perturb(c, "slsqp-eval", zeros=False), perturb(J, "slsqp-eval", zeros=False)
                    cache[tag], cache[tag + "v"] = key, (c, J)
                return cache[tag + "v"]
            return (lambda y: val(y)[0]), (lambda y: val(y)[1])

        cons = []
        if self.ni:
            fi, ji = make(self._gi, "gi")
            cons.append({"type": "ineq", "fun": fi, "jac": ji})
        if self.ne:
            fe, je = make(self._ge, "ge")
            cons.append({"type": "eq", "fun": fe, "jac": je})
        y0 = z0.copy()
        y0[:k] = 0.0
        lby, uby = lb.copy(), ub.copy()
        bounds = None if lbz is None and ubz is None else list(zip(
            [None if not np.isfinite(v) else v for v in lby], [None if not np.isfinite(v) else v for v in uby]))
        tic = time.perf_counter()
        with single_thread_blas():
            r = minimize(lambda y: fg(y)[0], y0, jac=lambda y: fg(y)[1], method="SLSQP", bounds=bounds,
                         constraints=cons, options={"ftol": options.ftol, "maxiter": options.maxiter})
        wall = time.perf_counter() - tic
        y = np.asarray(r.x, float)
        status, message = int(r.status), str(r.message)
        f_end = fg(y)[0] if np.all(np.isfinite(y)) else float("nan")
        if np.all(np.isfinite(y)) and np.isfinite(f_end):
            z = np.clip(to_z(y), lb, ub)
        else:
            # never dress a start point up as a solution: report the last iterate at which the model was
            # finite, as a failure
            status = STATUS_NONFINITE
            yl = last_finite["y"]
            z = z0 if yl is None else np.clip(to_z(yl), lb, ub)
            where = "the start point" if yl is None else "the last iterate with a finite objective"
            message = (f"SLSQP iterate became non-finite (SLSQP exit mode {r.status}: {r.message}); "
                       f"z is {where}, not a solution")
        f, _, ci, _, ce, _ = self.evaluate(z, p)
        viol = self.violation(z, p, lbz, ubz)
        ok = bool(status == 0 and np.isfinite(f) and viol <= options.feas_tol)
        return SQPResult(z=z, f=f, success=ok, status=status, message=message,
                         iterations=int(r.get("nit", 0)), n_fev=counts["f"], n_jev=counts["j"],
                         violation=viol, wall_time=wall, c_ineq=ci, c_eq=ce)


def solve_nlp(z, f, z0, c_ineq=None, c_eq=None, lbz=None, ubz=None, options: SQPOptions = SQPOptions()
              ) -> SQPResult:
    """One-shot convenience: compile an :class:`NLP` without parameters and solve it.

    Parameters
    ----------
    z : casadi.SX or casadi.MX, shape (n, 1)
        Decision variables.
    f : casadi.SX or casadi.MX
        Scalar objective.
    z0 : array_like, shape (n,)
        Start point.
    c_ineq : expression or list of expressions, optional
        Constraints required ``>= 0``.
    c_eq : expression or list of expressions, optional
        Constraints required ``= 0``.
    lbz, ubz : array_like, optional
        Bounds on ``z``.
    options : SQPOptions
        Tolerances and iteration limit.

    Returns
    -------
    SQPResult
        See :meth:`NLP.solve`.
    """
    return NLP(z, f, c_ineq, c_eq).solve(z0, lbz, ubz, options=options)
