"""The attitude controller as the flight steps it: the sampled 2-DOF controller, one per channel.

A :class:`FlightController` holds the per-step matrices of the sampled controller
(:class:`lvlib.scheduling.DiscreteSchedule`: the polytopic controller of eq. 4.38 interpolated at
every sample, then discretized by Tustin; ZOH and one sample of computation delay), from lift-off
(``t = 0``, so the first vertex is used in the vertical phase) to the end of the flight.  A single
unscheduled controller is the schedule of one vertex (constant matrices).  The same controller serves
the pitch and the yaw channel (the vehicle is axisymmetric, :mod:`lvlib.scheduling.channels`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import control
import numpy as np

from lvlib.scheduling.discrete import DiscreteSchedule, check_dt, discretize_schedule
from lvlib.scheduling.polytopic import PolytopicController, polytopic_controller

__all__ = ["FlightController", "flight_controller"]


@dataclass(frozen=True)
class FlightController:
    """A sampled 2-DOF attitude controller ready to fly (inputs ``[r, y]``, output ``u``).

    Attributes
    ----------
    name : str
        Label (tables, legends).
    schedule : DiscreteSchedule
        Per-step matrices from ``t = 0``.
    source : tuple or None
        ``(K, dt, t_end, name)`` of :func:`flight_controller` when it built the schedule (not
        compared): a pickled controller carries this small recipe instead of the per-step matrices
        (tens of MB over a whole ascent) and is rebuilt from it on unpickling.

    Raises
    ------
    TypeError
        If ``schedule`` is not a DiscreteSchedule or ``name`` not a string.
    ValueError
        A schedule that does not start at ``t = 0``.
    """

    name: str
    schedule: DiscreteSchedule
    source: tuple | None = field(default=None, compare=False, repr=False)

    def __reduce__(self):
        if self.source is not None:
            return (flight_controller, self.source)
        return (FlightController, (self.name, self.schedule))

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a string, got {type(self.name).__name__}")
        if not isinstance(self.schedule, DiscreteSchedule):
            raise TypeError(f"schedule must be a lvlib.scheduling.DiscreteSchedule, got "
                            f"{type(self.schedule).__name__}")
        if abs(self.schedule.t_start) > 1e-12:
            raise ValueError(f"schedule must start at lift-off (t_start = 0), got {self.schedule.t_start!r}")

    @property
    def n_states(self) -> int:
        """Controller order."""
        return self.schedule.n_states

    @property
    def dt(self) -> float:
        """Sample period [s]."""
        return float(self.schedule.dt)

    def matrices(self, k0: int, k1: int) -> np.ndarray:
        """The step matrices of steps ``k0 .. k1 - 1``, one column each (column-major flattening).

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last step, ``0 <= k0 < k1 <= n_steps``.

        Returns
        -------
        numpy.ndarray
            Shape ``((n + 1)(n + 2), k1 - k0)``.

        Raises
        ------
        ValueError
            Steps outside the schedule.
        """
        s = self.schedule
        if not (0 <= k0 < k1 <= s.n_steps):
            raise ValueError(f"steps [{k0}, {k1}) outside the schedule's {s.n_steps} steps")
        idx = np.arange(k0, k1) // s.hold
        M = s.M[idx]                                            # (K, n + 1, n + 2)
        return np.ascontiguousarray(np.transpose(M, (0, 2, 1)).reshape(k1 - k0, -1).T)


    def matrices_into(self, k0: int, k1: int, out: np.ndarray, work: np.ndarray) -> None:
        """:meth:`matrices` of steps ``k0 .. k1 - 1`` written into ``out`` as rows, allocating nothing.

        For a compiled step evaluated on preallocated buffers: row ``j`` of ``out`` is column ``j``
        of :meth:`matrices` (the same numbers).

        Parameters
        ----------
        k0, k1 : int
            First and one-past-last step, ``0 <= k0 < k1 <= n_steps``.
        out : numpy.ndarray
            C-contiguous, shape ``(>= k1 - k0, (n + 1)(n + 2))``; its first ``k1 - k0`` rows are written.
        work : numpy.ndarray
            C-contiguous scratch of shape ``(>= k1 - k0, n + 1, n + 2)``.

        Raises
        ------
        ValueError
            Steps outside the schedule, buffers of the wrong shape or layout.
        """
        s = self.schedule
        if not (0 <= k0 < k1 <= s.n_steps):
            raise ValueError(f"steps [{k0}, {k1}) outside the schedule's {s.n_steps} steps")
        K, n = k1 - k0, s.n_states
        for name, a, shape in (("out", out, ((n + 1) * (n + 2),)), ("work", work, (n + 1, n + 2))):
            if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous
                    and a.shape[1:] == shape and a.shape[0] >= K):
                dims = ", ".join(map(str, shape))
                raise ValueError(f"{name}: a C-contiguous float64 array of shape (>= {K}, {dims}) is needed")
        idx = self._index[k0:k1]
        np.take(s.M, idx, axis=0, out=work[:K], mode="clip")   # valid indices; "raise" would buffer
        np.copyto(out[:K].reshape(K, n + 2, n + 1), work[:K].transpose(0, 2, 1))

    @cached_property
    def _index(self) -> np.ndarray:
        return np.arange(self.schedule.n_steps) // self.schedule.hold


def flight_controller(K: object, dt: float, t_end: float, name: str = "") -> FlightController:
    """A controller sampled at ``dt`` from lift-off to ``t_end``: a schedule, a single controller, or ready matrices.

    Parameters
    ----------
    K : PolytopicController, control.StateSpace or DiscreteSchedule
        The polytopic schedule (eq. 4.38), one continuous 2-DOF controller (inputs ``[r, y]``, one
        output; held constant over the flight), or per-step matrices already sampled at ``dt`` from
        ``t = 0``.
    dt : float
        Sample period [s].
    t_end : float
        End of the flight [s], > 0.
    name : str
        Label.

    Returns
    -------
    FlightController
        Matrices for every step of ``[0, t_end]``.

    Raises
    ------
    TypeError
        A controller of another type, a discrete-time StateSpace.
    ValueError
        A controller of the wrong size (not two inputs ``[r, y]`` and one output), non-finite
        matrices, a schedule with another sample period, start or span, a bad ``dt`` or ``t_end``.
    """
    dt = check_dt(dt)
    if isinstance(t_end, bool) or not isinstance(t_end, (int, float, np.integer, np.floating)):
        raise TypeError(f"t_end must be a real number of seconds, got {type(t_end).__name__}")
    if not (np.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end must be finite and > 0, got {t_end!r}")
    n_steps = int(np.floor(t_end / dt + 1e-9)) + 1
    if isinstance(K, DiscreteSchedule):
        if abs(K.dt - dt) > 1e-12 * dt:
            raise ValueError(f"K: schedule sampled at {K.dt!r} s, the flight at {dt!r} s")
        if K.n_steps < n_steps:
            raise ValueError(f"K: schedule of {K.n_steps} steps, the flight needs {n_steps}")
        return FlightController(str(name), K)
    if isinstance(K, control.StateSpace):
        if K.isdtime(strict=True):
            raise TypeError("K: give the continuous controller (it is discretized by Tustin at dt)")
        if K.ninputs != 2 or K.noutputs != 1:
            raise ValueError(f"K: a controller of the wrong size: the flight needs inputs [r, y] and one output, "
                             f"got {K.ninputs} inputs and {K.noutputs} outputs")
        if not all(np.all(np.isfinite(np.asarray(getattr(K, m), float))) for m in "ABCD"):
            raise ValueError("K: matrices must be finite")
        K = polytopic_controller([K], [0.0], name=str(name))
    if not isinstance(K, PolytopicController):
        raise TypeError(f"K must be a PolytopicController, a control.StateSpace or a DiscreteSchedule, got "
                        f"{type(K).__name__}")
    label = str(name or K.name)
    return FlightController(label, discretize_schedule(K, dt, 0.0, (n_steps - 1) * dt),
                            source=(K, dt, float(t_end), label))
