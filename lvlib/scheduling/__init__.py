"""Gain scheduling along the flight (Kim 2018, section 4.4): the joining layer of models, trajectories and control.

Modules (lowest first):

- :mod:`lvlib.scheduling.plant`      the pitch plant along a flight: ``mu_alpha(t)``, ``mu_c(t)`` of
  eq. 4.1 with the mass properties of :mod:`lvlib.models.mass_properties`, ``K_i(t)``; the flight
  from lift-off (:func:`ascent_flight`)
- :mod:`lvlib.scheduling.vertices`   one design per vertex time (2-DOF H-infinity, LQI)
- :mod:`lvlib.scheduling.polytopic`  the polytopic controller of eq. 4.37-4.38 and realization tools
- :mod:`lvlib.scheduling.analysis`   frozen-time margins, sampled robustness, LTV simulation,
  the plant's interpolation error, smoothness of ``K(t)`` (Fig. 4.26)
- :mod:`lvlib.scheduling.discrete`   ZOH and delay, discrete-loop margins, precomputed per-step
  matrices for fast stepping
- :mod:`lvlib.scheduling.channels`   pitch and yaw (by symmetry) gimbal signs; the roll decision
- :mod:`lvlib.scheduling.coordinates` shared state coordinates of vertex controllers, tested directly
- :mod:`lvlib.scheduling.stability`  the sampled time-varying loop: common Lyapunov LMI, transition matrix

Typical use::

    plant = scheduled_plant(sc, ascent_flight(sc, result))
    K = polytopic_controller([v.controller for v in hinf_vertices(plant, weights)], VERTEX_TIMES)
    stepper = discretize_schedule(K, dt=1/200, t_start=0.0, t_end=125.0)
"""
from lvlib.scheduling.analysis import (
    FrozenMargins,
    InterpolationError,
    LTVResult,
    SampledStability,
    Smoothness,
    check_controller,
    controller_at,
    frozen_margins,
    plant_interpolation_error,
    sampled_stability,
    simulate_ltv,
    smoothness,
)
from lvlib.scheduling.channels import PITCH_SIGN, YAW_SIGN, channel_commands, gimbal_deflections
from lvlib.scheduling.coordinates import SHARED_RATIO, Similarity, shared_coordinates, similarity
from lvlib.scheduling.discrete import (
    DiscreteFrozenMargins,
    DiscreteSchedule,
    check_dt,
    discrete_frozen_margins,
    discrete_loop,
    discrete_margins,
    discrete_sampled_stability,
    discretize_schedule,
    tustin,
    w_plane,
    zoh,
)
from lvlib.scheduling.plant import ScheduledPlant, ascent_flight, check_times, scheduled_plant
from lvlib.scheduling.polytopic import (
    PolytopicController,
    balanced_realization,
    controller_distance,
    polytopic_controller,
    realization_distance,
)
from lvlib.scheduling.stability import (
    ClosedLoopSteps,
    LyapunovResult,
    TransitionGrowth,
    closed_loop_steps,
    common_lyapunov,
    lyapunov_decrease,
    transition_growth,
)
from lvlib.scheduling.vertices import (
    MU_ALPHA_FLOOR,
    VERTEX_TIMES,
    VertexDesign,
    check_plant,
    design_vertices,
    hinf_vertices,
    lqi_vertices,
)

__all__ = [
    # plant along the flight
    "ascent_flight", "ScheduledPlant", "scheduled_plant", "check_times",
    # vertices
    "VERTEX_TIMES", "MU_ALPHA_FLOOR", "VertexDesign", "design_vertices", "hinf_vertices", "lqi_vertices",
    "check_plant",
    # polytopic controller
    "PolytopicController", "polytopic_controller", "balanced_realization", "controller_distance",
    "realization_distance",
    # checks
    "FrozenMargins", "frozen_margins", "SampledStability", "sampled_stability", "InterpolationError",
    "plant_interpolation_error", "LTVResult", "simulate_ltv", "Smoothness", "smoothness", "controller_at",
    "check_controller",
    # discrete time
    "tustin", "zoh", "w_plane", "discrete_loop", "discrete_margins", "DiscreteFrozenMargins",
    "discrete_frozen_margins", "discrete_sampled_stability", "DiscreteSchedule", "discretize_schedule", "check_dt",
    # shared coordinates; the time-varying sampled loop
    "SHARED_RATIO", "Similarity", "similarity", "shared_coordinates",
    "ClosedLoopSteps", "closed_loop_steps", "LyapunovResult", "common_lyapunov", "lyapunov_decrease",
    "TransitionGrowth", "transition_growth",
    # channels
    "PITCH_SIGN", "YAW_SIGN", "gimbal_deflections", "channel_commands",
]
