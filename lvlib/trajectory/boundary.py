"""The boundary conditions every trajectory method shares (eq. 3.38-3.41), the cubic prey that meets
them (eq. 3.31), and the check of a node count.

:class:`Boundary` is the ascent's two-point boundary-value data: the state at t_0 after the
vertical flight and the target of Table 3.2 at t_f.  :func:`hermite_prey` is the cubic polynomial per
axis meeting the 12 boundary conditions (positions and velocities at both ends): VMC's initial
virtual prey (eq. 3.31) and PSM's initial guess.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvlib.models.dynamics import initial_state
from lvlib.models.scenario import Scenario, check_scenario
from lvlib.util.checks import check_real

__all__ = ["Boundary", "hermite_prey", "check_n_nodes", "check_time_grid"]


@dataclass(frozen=True)
class Boundary:
    """Boundary conditions eq. 3.38-3.41 of the transition turn.

    Attributes
    ----------
    t0, tf : float
        Initial and final time [s], ``tf > t0``.
    r0, v0 : numpy.ndarray, shape (3,)
        Position [m] and velocity [m/s] at t0 (the velocity must be non-zero: eq. 3.30 uses its
        direction).
    rf, vf : numpy.ndarray, shape (3,)
        Position [m] and velocity [m/s] required at tf.

    Raises
    ------
    TypeError
        ``t0`` or ``tf`` not a real number.
    ValueError
        Non-finite values, ``tf <= t0``, a vector without 3 components or ``v0 = 0``.
    """

    t0: float
    tf: float
    r0: np.ndarray
    v0: np.ndarray
    rf: np.ndarray
    vf: np.ndarray

    def __post_init__(self):
        check_real(self.t0, "Boundary: t0")
        check_real(self.tf, "Boundary: tf")
        if self.tf <= self.t0:
            raise ValueError(f"Boundary: need tf > t0, got t0={self.t0}, tf={self.tf}")
        for name in ("r0", "v0", "rf", "vf"):
            a = np.asarray(getattr(self, name), float)
            if a.shape != (3,):
                raise ValueError(f"Boundary: {name} must have 3 components")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"Boundary: {name} must be finite, got {a}")
            object.__setattr__(self, name, a)
        if np.linalg.norm(self.v0) <= 0:
            raise ValueError("Boundary: the initial velocity must be non-zero (eq. 3.30 uses its direction)")

    @classmethod
    def from_scenario(cls, sc: Scenario) -> Boundary:
        """The scenario's boundary conditions: the state after the vertical flight, Table 3.2's target.

        Parameters
        ----------
        sc : Scenario
            Vehicle, mission and wind (the wind shapes the vertical flight's drag).

        Returns
        -------
        Boundary
            ``t0 = sc.t0``, ``(r0, v0) = initial_state(sc)``, ``tf = sc.tf``, ``(rf, vf)`` of Table 3.2.
        """
        r0, v0 = initial_state(check_scenario(sc))
        return cls(float(sc.t0), float(sc.tf), r0, v0, sc.r_f, sc.v_f)

    def same_as(self, sc: Scenario) -> bool:
        """Whether these are exactly the scenario's boundary conditions (then a re-integration applies).

        Parameters
        ----------
        sc : Scenario
            The scenario to compare with.

        Returns
        -------
        bool
            True if every time and vector equals :meth:`from_scenario`'s.
        """
        b = Boundary.from_scenario(sc)
        return (self.t0 == b.t0 and self.tf == b.tf and all(
            np.array_equal(getattr(self, n), getattr(b, n)) for n in ("r0", "v0", "rf", "vf")))


def hermite_prey(bc: Boundary, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The cubic per axis meeting the 12 boundary conditions (eq. 3.31, Hermite form), with derivatives.

    Parameters
    ----------
    bc : Boundary
        Times, positions and velocities at both ends.
    t : array_like, shape (n,)
        Times [s], finite, within ``[t0, tf]`` (to 1e-9 of ``max(|t0|, |tf|)``, the rounding of computed
        node times): the prey is a curve between the boundary conditions, every caller evaluates it
        there, and outside them the cubic would extrapolate.

    Returns
    -------
    position : numpy.ndarray, shape (n, 3)
        [m]; equals ``r0`` at t0 and ``rf`` at tf.
    velocity : numpy.ndarray, shape (n, 3)
        [m/s]; equals ``v0`` at t0 and ``vf`` at tf.
    acceleration : numpy.ndarray, shape (n, 3)
        [m/s^2] (linear in time).

    Raises
    ------
    TypeError
        If ``bc`` is not a Boundary.
    ValueError
        If ``t`` is not a finite 1-D array of times within ``[t0, tf]``.
    """
    if not isinstance(bc, Boundary):
        raise TypeError(f"bc: expected a Boundary, got {type(bc).__name__}")
    t = np.atleast_1d(np.asarray(t, float))
    if t.ndim != 1 or not np.all(np.isfinite(t)):
        raise ValueError("t: expected a finite 1-D array of times")
    tol = 1e-9 * max(abs(bc.t0), abs(bc.tf))
    if t.size and (t.min() < bc.t0 - tol or t.max() > bc.tf + tol):
        raise ValueError(f"t: times in [{t.min():g}, {t.max():g}] s leave the boundary interval "
                         f"[{bc.t0:g}, {bc.tf:g}] s (the cubic prey is not extrapolated)")
    T = bc.tf - bc.t0
    s = (t - bc.t0) / T
    s = s[:, None]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    e00, e10, e01, e11 = 12 * s - 6, 6 * s - 4, -12 * s + 6, 6 * s - 2
    a, b, c, d = bc.r0, T * bc.v0, bc.rf, T * bc.vf
    pos = h00 * a + h10 * b + h01 * c + h11 * d
    vel = (d00 * a + d10 * b + d01 * c + d11 * d) / T
    acc = (e00 * a + e10 * b + e01 * c + e11 * d) / T**2
    return pos, vel, acc


def check_n_nodes(n_nodes, minimum: int = 4) -> int:
    """Validate a method's node count (the dissertation's tables' "Number of nodes").

    Parameters
    ----------
    n_nodes : int
        Number of nodes, end points included.
    minimum : int
        Smallest count the method accepts.

    Returns
    -------
    int
        ``n_nodes`` as a Python int.

    Raises
    ------
    ValueError
        If ``n_nodes`` is not an integer (bools and floats are rejected) or is below ``minimum``.
    """
    if isinstance(n_nodes, bool) or not isinstance(n_nodes, (int, np.integer)):
        raise ValueError(f"n_nodes must be an integer, got {n_nodes!r}")
    if n_nodes < minimum:
        raise ValueError(f"n_nodes must be >= {minimum}, got {n_nodes}")
    return int(n_nodes)


def check_time_grid(t, name: str = "t") -> np.ndarray:
    """Validate a time grid: finite, strictly increasing, at least two times.

    Parameters
    ----------
    t : array_like, shape (n,)
        Times [s].
    name : str
        Argument name for the error message.

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``t`` as a float array.

    Raises
    ------
    ValueError
        If ``t`` is not a finite, strictly increasing 1-D array of >= 2 times.
    """
    t = np.asarray(t, float)
    if t.ndim != 1 or len(t) < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ValueError(f"{name}: expected a finite, strictly increasing 1-D grid of >= 2 times")
    return t
