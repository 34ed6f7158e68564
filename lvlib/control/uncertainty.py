"""Parametric uncertainty of the flexible pitch plant (section 4.1.1, Table 4.1).

Eleven real parameters are uncertain.  Each is written in normalized form

    p = p0 (1 + r delta),   delta in [-1, 1],

with the relative half-widths ``r`` of :data:`lvlib.control.params.UNCERTAINTY`
(mu_alpha, mu_c: 10 %; K_i: 40 %; omega_i: 25 %; zeta_i: 30 %).  A *sample* is a
vector ``delta`` of length 11 ordered as :data:`lvlib.control.plant.PARAM_NAMES`; many
samples are an array of shape ``(N, 11)``.  The perturbed plants are built by the plant's one
builder, :func:`lvlib.control.plant.plant_matrices_batch`, and closed with the one 2-DOF
closed loop, :func:`lvlib.control.lti.closed_loop_2dof_matrices` (controller convention: see
:mod:`lvlib.control.lti`).
"""
from __future__ import annotations

import itertools

import control
import numpy as np

from lvlib.control import params as cp
from lvlib.control.lti import closed_loop_2dof_matrices
from lvlib.control.plant import (
    P_K,
    P_MU_ALPHA,
    P_MU_C,
    P_OMEGA,
    P_ZETA,
    PARAM_NAMES,
    PlantParams,
    param_vector,
    plant_freqresp_batch,
    plant_matrices_batch,
)
from lvlib.util.checks import check_int, check_real, check_seed

__all__ = [
    "NPARAM",
    "relative_ranges",
    "check_delta",
    "perturbed_params",
    "param_values",
    "sample_uniform",
    "sample_vertices",
    "batch_plant_matrices",
    "batch_freqresp",
    "closed_loop_eigvals",
    "spectral_abscissa",
]

#: Number of normalized uncertain parameters (``len(PARAM_NAMES)``).
NPARAM: int = len(PARAM_NAMES)
_BOX_TOL = 1e-9


def relative_ranges(ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> np.ndarray:
    """Relative half-widths ``r`` in :data:`~lvlib.control.plant.PARAM_NAMES` order (Table 4.1).

    Parameters
    ----------
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths by parameter kind.

    Returns
    -------
    numpy.ndarray
        Shape (11,) [-].

    Raises
    ------
    TypeError
        If ``ranges`` is not an :class:`~lvlib.control.params.UncertaintyRanges`.
    """
    if not isinstance(ranges, cp.UncertaintyRanges):
        raise TypeError(f"ranges must be an UncertaintyRanges, got {type(ranges).__name__}")
    r = np.empty(NPARAM)
    r[P_MU_ALPHA], r[P_MU_C] = ranges.mu_alpha, ranges.mu_c
    r[list(P_K)], r[list(P_OMEGA)], r[list(P_ZETA)] = ranges.K, ranges.omega, ranges.zeta
    return r


def check_delta(delta: np.ndarray, scale: float = 1.0) -> np.ndarray:
    """Validate normalized samples and return them as float array of shape (N, 11).

    Parameters
    ----------
    delta : numpy.ndarray
        One sample (11,) or many (N, 11) [-].
    scale : float
        Allowed box half-width (1 = the uncertainty box of Table 4.1; ``inf``: no check).

    Returns
    -------
    numpy.ndarray
        Shape (N, 11).

    Raises
    ------
    ValueError
        Wrong shape, non-finite entries, a sample outside ``[-scale, scale]^11``, or ``scale <= 0``.
    """
    scale = check_real(scale, "scale", lo=0.0, lo_open=True, finite=False)
    d = np.asarray(delta, dtype=float)
    if d.ndim == 1:
        d = d[None, :]
    if d.ndim != 2 or d.shape[1] != NPARAM:
        raise ValueError(f"delta must have shape (11,) or (N, 11), got {np.shape(delta)}")
    if not np.all(np.isfinite(d)):
        raise ValueError("delta must be finite")
    worst = float(np.max(np.abs(d))) if d.size else 0.0
    if worst > scale * (1.0 + _BOX_TOL):
        raise ValueError(f"sample outside the uncertainty box: max |delta| = {worst:.6g} > {scale:g}")
    return d


def param_values(nominal: PlantParams, delta: np.ndarray,
                 ranges: cp.UncertaintyRanges = cp.UNCERTAINTY,
                 allow_outside: bool = False) -> np.ndarray:
    """Physical parameter values ``p0 (1 + r delta)`` for many samples.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant ``p0``.
    delta : numpy.ndarray
        Normalized samples (11,) or (N, 11).
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths ``r``.
    allow_outside : bool
        Skip the box check (used by bisection on the box scale); the result must still be
        a physical plant (positive frequencies and damping).

    Returns
    -------
    numpy.ndarray
        Shape (N, 11), order :data:`~lvlib.control.plant.PARAM_NAMES`.

    Raises
    ------
    TypeError
        If ``nominal`` is not a :class:`~lvlib.control.plant.PlantParams` or ``ranges`` not an
        :class:`~lvlib.control.params.UncertaintyRanges`.
    ValueError
        Bad samples (:func:`check_delta`).
    """
    if not isinstance(nominal, PlantParams):
        raise TypeError(f"nominal must be a PlantParams, got {type(nominal).__name__}")
    d = check_delta(delta, scale=np.inf if allow_outside else 1.0)
    return param_vector(nominal)[None, :] * (1.0 + relative_ranges(ranges)[None, :] * d)


def perturbed_params(nominal: PlantParams, delta: np.ndarray,
                     ranges: cp.UncertaintyRanges = cp.UNCERTAINTY) -> PlantParams:
    """The plant of one normalized sample.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    delta : numpy.ndarray
        Normalized sample, shape (11,), entries in [-1, 1], order
        :data:`~lvlib.control.plant.PARAM_NAMES`.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.

    Returns
    -------
    PlantParams
        Perturbed parameters (actuator unchanged: it is not uncertain in Table 4.1).

    Raises
    ------
    ValueError
        If ``delta`` is not one sample inside the box.
    """
    d = np.asarray(delta, dtype=float)
    if d.shape != (NPARAM,):
        raise ValueError(f"delta must be one sample of shape (11,), got {d.shape}")
    p = param_values(nominal, d, ranges)[0]
    return nominal.replace(mu_alpha=p[P_MU_ALPHA], mu_c=p[P_MU_C], K=tuple(p[list(P_K)]),
                           omega=tuple(p[list(P_OMEGA)]), zeta=tuple(p[list(P_ZETA)]))


def sample_uniform(n: int, seed: int, scale: float = 1.0) -> np.ndarray:
    """Seeded samples uniform in the box ``[-scale, scale]^11``.

    Parameters
    ----------
    n : int
        Number of samples, >= 0.
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    scale : float
        Box half-width.

    Returns
    -------
    numpy.ndarray
        Shape (n, 11).

    Raises
    ------
    TypeError
        If ``n`` is not an integer or ``seed`` is not an integer (``None``, an unseeded draw, is
        refused).
    ValueError
        If ``n < 0``, ``seed < 0`` or ``scale`` is not finite and positive.
    """
    n = check_int(n, "n", lo=0)
    seed = check_seed(seed)
    scale = check_real(scale, "scale", lo=0.0, lo_open=True)
    rng = np.random.default_rng(seed)
    return scale * rng.uniform(-1.0, 1.0, size=(n, NPARAM))


def sample_vertices(n: int | None = None, seed: int | None = None) -> np.ndarray:
    """Vertices of the box: all ``2^11 = 2048`` or ``n`` random ones (seeded).

    Parameters
    ----------
    n : int, optional
        Number of random vertices; ``None`` returns all 2048 in lexicographic order.
    seed : int, optional
        Seed of :func:`numpy.random.default_rng` (required with ``n``).

    Returns
    -------
    numpy.ndarray
        Shape (2048, 11) or (n, 11), entries +-1.

    Raises
    ------
    ValueError
        If ``n`` is given without a seed, or ``n < 0``.
    """
    if n is None:
        return np.array(list(itertools.product((-1.0, 1.0), repeat=NPARAM)))
    n = check_int(n, "n", lo=0)
    if seed is None:
        raise ValueError("random vertices need an explicit seed")
    rng = np.random.default_rng(check_seed(seed))
    return rng.choice(np.array([-1.0, 1.0]), size=(n, NPARAM))


def batch_plant_matrices(nominal: PlantParams, delta: np.ndarray,
                         ranges: cp.UncertaintyRanges = cp.UNCERTAINTY, actuator: bool = True,
                         allow_outside: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stacked plant matrices of eq. (4.8) for many samples (:func:`~lvlib.control.plant.plant_matrices_batch`).

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant (its actuator is used unperturbed).
    delta : numpy.ndarray
        Normalized samples (N, 11).
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.
    actuator : bool
        Include the actuator (eq. 4.6).
    allow_outside : bool
        Skip the box check.

    Returns
    -------
    A : numpy.ndarray
        Shape (N, n, n).
    B : numpy.ndarray
        Shape (N, n, 1).
    C : numpy.ndarray
        Shape (1, n); the output matrix does not depend on the parameters.
    """
    p = param_values(nominal, delta, ranges, allow_outside=allow_outside)
    A, B, C, _ = plant_matrices_batch(p, (nominal.omega_act, nominal.zeta_act) if actuator else None)
    return A, B, C


def batch_freqresp(nominal: PlantParams, delta: np.ndarray, omega: np.ndarray,
                   ranges: cp.UncertaintyRanges = cp.UNCERTAINTY, actuator: bool = True,
                   allow_outside: bool = False) -> np.ndarray:
    """Plant frequency responses ``G(j omega)`` for many samples (transfer functions, exact).

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    delta : numpy.ndarray
        Normalized samples (N, 11).
    omega : numpy.ndarray
        Frequencies [rad/s], shape (F,).
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.
    actuator : bool
        Include the actuator.
    allow_outside : bool
        Skip the box check.

    Returns
    -------
    numpy.ndarray
        Complex, shape (N, F) [rad/rad].
    """
    p = param_values(nominal, delta, ranges, allow_outside=allow_outside)
    return plant_freqresp_batch(p, omega, (nominal.omega_act, nominal.zeta_act) if actuator else None)


def closed_loop_eigvals(nominal: PlantParams, delta: np.ndarray,
                        controller: control.StateSpace,
                        ranges: cp.UncertaintyRanges = cp.UNCERTAINTY,
                        allow_outside: bool = False, chunk: int = 2000) -> np.ndarray:
    """Closed-loop eigenvalues [1/s] for many samples, vectorized.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    delta : numpy.ndarray
        Normalized samples (N, 11).
    controller : control.StateSpace
        2-DOF (or feedback-only) controller, see :mod:`lvlib.control.lti`.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.
    allow_outside : bool
        Skip the box check.
    chunk : int
        Samples per batched eigenvalue call (bounds memory).

    Returns
    -------
    numpy.ndarray
        Complex, shape (N, 10 + nk).

    Raises
    ------
    TypeError
        If ``controller`` is not an LTI system.
    ValueError
        Bad samples, a bad controller (:func:`~lvlib.control.lti.controller_matrices`) or
        ``chunk < 1``.
    """
    d = check_delta(delta, scale=np.inf if allow_outside else 1.0)
    chunk = check_int(chunk, "chunk", lo=1)
    out = []
    for i0 in range(0, d.shape[0], chunk):
        A, B, C = batch_plant_matrices(nominal, d[i0:i0 + chunk], ranges,
                                       allow_outside=allow_outside)
        out.append(np.linalg.eigvals(closed_loop_2dof_matrices(A, B, C, controller)[0]))
    nk = controller.A.shape[0]
    return np.concatenate(out) if out else np.zeros((0, 10 + nk), complex)


def spectral_abscissa(nominal: PlantParams, delta: np.ndarray, controller: control.StateSpace,
                      ranges: cp.UncertaintyRanges = cp.UNCERTAINTY,
                      allow_outside: bool = False) -> np.ndarray:
    """Largest closed-loop real part [1/s] per sample; > 0 means unstable.

    Parameters
    ----------
    nominal : PlantParams
        Nominal plant.
    delta : numpy.ndarray
        Normalized samples (N, 11).
    controller : control.StateSpace
        2-DOF (or feedback-only) controller.
    ranges : lvlib.control.params.UncertaintyRanges
        Relative half-widths.
    allow_outside : bool
        Skip the box check.

    Returns
    -------
    numpy.ndarray
        Shape (N,).
    """
    return closed_loop_eigvals(nominal, delta, controller, ranges,
                               allow_outside=allow_outside).real.max(axis=1)
