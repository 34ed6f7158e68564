"""The book's smooth-guidance study (Chapters 2-3): the settings it compares and the form of its data file.

Experiment code, not library code: the methods are in :mod:`lvlib.trajectory.smooth`.  Two products, both
written by ``scripts/smooth_guidance.py`` into ``data/smooth_guidance.json``:

* **the smoothed yardstick** of each wind case: the yardstick (the best flown solution of the reference
  multi-start, Chapter 2) followed by the lexicographic smoothness stage with :data:`EPSILON`, in the
  yardstick's own form (commands linear between grid points, eq. 3.34-3.35 kept).  Its cost is the
  yardstick's within ``EPSILON``; every method of Chapter 3 is still judged on the min-max value;
* **the flown guidance** of each wind case, the guidance handed to the closed-loop flight: attitude and
  rate as states, their acceleration as the control, bounded by :data:`ACC_MAX`, starting at the
  vertical flight's end (:data:`lvlib.trajectory.smooth.VERTICAL_END`), the min-max stage solved from
  the gravity-turn starts of the reference multi-start, the yardstick's guidance and the flyable guidance
  of Chapter 3 (sequential VMC as published + polish), and the smoothness stage with :data:`EPSILON` from
  the best of them.

The choices, each with its reason:

* :data:`EPSILON` = 0.5 %: a quarter of the 2 % by which the book calls two costs the same answer
  (:data:`lvlib.experiments.vmc_study.TO_WITHIN`), so the smoothed yardstick is the same answer as the
  min-max one by the book's own rule, with room for the flown-versus-nodal difference of a solution;
* :data:`ACC_MAX` = (1 deg/s) / (1.2 s): the flown guidance may change its rate by at most 1 deg/s within
  any 1.2 s (about the 1.15 s node spacing of the yardstick, where its rate jumps by up to 4 deg/s), so
  the criterion holds by construction, not by luck.
"""
from __future__ import annotations

import numpy as np

from lvlib.experiments.vmc_study import TABLE_3_3_CASES, TO_WITHIN
from lvlib.trajectory.result import Guidance
from lvlib.trajectory.smooth import SmoothGuidance

__all__ = ["EPSILON", "EPSILONS", "ACC_MAX", "ACC_VARIANTS", "SMOOTH_FILE", "WINDOW", "smoothed_yardstick_guidance",
           "flown_guidance", "smooth_record"]

#: the epsilon of the smoothness stage the book uses (a quarter of the "same answer" tolerance)
EPSILON: float = TO_WITHIN / 4
#: the epsilons of the curve of smoothness against epsilon
EPSILONS: tuple[float, ...] = (0.001, 0.002, 0.005, 0.01, 0.02, 0.05)
#: window of the largest rate change [s], and the acceleration bound of the flown guidance [rad/s^2]
WINDOW: float = 1.2
ACC_MAX: float = float(np.deg2rad(1.0) / WINDOW)
#: acceleration bounds of the comparison [rad/s^2] (None: unbounded)
ACC_VARIANTS: tuple[float | None, ...] = (None, float(np.deg2rad(2.0) / WINDOW), ACC_MAX,
                                          float(np.deg2rad(0.5) / WINDOW))
#: the data file, written by scripts/smooth_guidance.py
SMOOTH_FILE = "data/smooth_guidance.json"


def smooth_record(guidance: Guidance) -> dict:
    """A guidance as a JSON-friendly record: :meth:`SmoothGuidance.record`, or nodal commands if linear.

    Parameters
    ----------
    guidance : Guidance
        A piecewise-linear guidance or a :class:`~lvlib.trajectory.smooth.SmoothGuidance`.

    Returns
    -------
    dict
        The record (full precision).
    """
    if isinstance(guidance, SmoothGuidance):
        return guidance.record()
    if not isinstance(guidance, Guidance):
        raise TypeError(f"guidance: expected a Guidance, got {type(guidance).__name__}")
    return dict(kind=guidance.kind, t_nodes=np.asarray(guidance.t_nodes, float).tolist(),
                theta=np.asarray(guidance.theta, float).tolist(), psi=np.asarray(guidance.psi, float).tolist())


def _from_record(record: dict) -> Guidance:
    if record.get("kind") == "cubic":
        return SmoothGuidance.from_record(record)
    return Guidance(np.asarray(record["t_nodes"], float), np.asarray(record["theta"], float),
                    np.asarray(record["psi"], float), kind=record["kind"])


def _case_record(case: int, key: str, path) -> dict:
    from lvlib.experiments.provenance import ROOT, read_json

    if isinstance(case, bool) or case not in TABLE_3_3_CASES:
        raise ValueError(f"case: wind case must be 1, 2, 3 or 4, got {case!r}")
    data = read_json(ROOT / SMOOTH_FILE if path is None else path)
    return data["cases"][str(case)][key]


def smoothed_yardstick_guidance(case: int, path=None) -> Guidance:
    """The smoothed yardstick's guidance of a wind case (piecewise linear, 101 grid points).

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case of section 3.3.
    path : path-like, optional
        The data file (default ``data/smooth_guidance.json`` of the repository).

    Returns
    -------
    Guidance
        theta(t), psi(t) [rad].
    """
    return _from_record(_case_record(case, "smoothed_yardstick", path)["guidance"])


def flown_guidance(case: int, path=None) -> SmoothGuidance:
    """The flown guidance of a wind case: twice differentiable, continuous with the vertical flight.

    Parameters
    ----------
    case : {1, 2, 3, 4}
        Wind case of section 3.3.
    path : path-like, optional
        The data file (default ``data/smooth_guidance.json`` of the repository).

    Returns
    -------
    SmoothGuidance
        theta(t), psi(t) [rad] and their first two derivatives (``derivatives(t, order)``).
    """
    return _from_record(_case_record(case, "flown", path)["guidance"])
