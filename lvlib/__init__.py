"""lvlib: launch-vehicle ascent trajectory optimization and robust flexible-body control.

A reproduction library for S. Kim, *Optimal Trajectory Generation and Robust Control of a
Launch Vehicle during Ascent Phase* (Seoul National University, 2018).  Modules:

- :mod:`lvlib.atmosphere`   US Standard Atmosphere 1976 (0-86 km geometric)
- :mod:`lvlib.aerodynamics` C_D(M), C_N_alpha(M), Mach, dynamic pressure, aerodynamic angles
- :mod:`lvlib.propulsion`   thrust T = T_vac - A_e p(h), mass flow (eq. 2.18), throttle schedule
- :mod:`lvlib.wind`         parametric wind profiles and the four wind cases of section 3.3
- :mod:`lvlib.frames`       direction-cosine matrix and Euler kinematics (eq. 2.3, 2.7)
- :mod:`lvlib.dynamics`     3-DOF (eq. 3.18) and 6-DOF (eq. 2.1-2.22) equations of motion
- :mod:`lvlib.scenario`     Tables 3.1-3.2 plus every assumed value, with provenance
- :mod:`lvlib.trajectory`   common trajectory result type, guidance interpolation, re-integration
- :mod:`lvlib.reference`    full-space reference optimizer (CasADi + IPOPT, exact derivatives)
- :mod:`lvlib.lgl`          Legendre-Gauss-Lobatto nodes, weights, differentiation, interpolation
- :mod:`lvlib.sqp`          the SQP solver shared by VMC, DIP and PSM (CasADi derivatives)
- :mod:`lvlib.vmc`, :mod:`lvlib.svmc`  virtual motion camouflage and sequential VMC
- :mod:`lvlib.dip`, :mod:`lvlib.psm`   direct input programming and pseudospectral baselines
- :mod:`lvlib.control_params` every assumed Chapter-4 value with its provenance
- :mod:`lvlib.flexplant`, :mod:`lvlib.uncertainty`  flexible pitch plant and Table 4.1 uncertainty
- :mod:`lvlib.lqg`          set-point LQG and LQI controllers
- :mod:`lvlib.margins`, :mod:`lvlib.montecarlo`, :mod:`lvlib.mu`  margins, sampling, mu bounds
- :mod:`lvlib.weights`, :mod:`lvlib.hinf`, :mod:`lvlib.twoloop`  H-infinity weights, synthesis, two-loop
- :mod:`lvlib.report`       fixed-format tables for the book
"""

__version__ = "0.1.0"
