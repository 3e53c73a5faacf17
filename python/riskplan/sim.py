"""The C++ module ``riskplan::sim`` (library target ``riskplan::sim``, headers
``riskplan/sim/*.hpp``): simulation of a refined ``Trajectory`` in the true ``Scene`` with a
double-precision Bullet rigid body and Fossen hydrodynamics (``VehicleParams``,
``EnvironmentParams``), eight thrusters (``ThrusterParams``, ``Thruster``, ``ThrusterModel``), a
cascaded controller on the estimated state (``ControllerParams``), dead-reckoning error
(``NavigationParams``), an Ornstein-Uhlenbeck current (``CurrentParams``), per-run object
perturbation (``Perturbation``) and FCL collision monitoring (``SimOptions``), all in
``SimConfig``; the ``Simulator`` runs one flight (``RunResult``, ``Incident``, ``ObjectOffset``,
``History``) or a Monte Carlo experiment on a thread pool (``MonteCarloResult``, per-run NumPy
columns), identical for any thread count. docs/simulation.md describes the model.

A plain re-export of ``riskplan._core.sim``.
"""

from riskplan._core.sim import (
    ControllerParams,
    CurrentParams,
    EnvironmentParams,
    History,
    Incident,
    MonteCarloResult,
    NavigationParams,
    ObjectOffset,
    Perturbation,
    RunResult,
    SimConfig,
    SimOptions,
    Simulator,
    Thruster,
    ThrusterModel,
    ThrusterParams,
    VehicleParams,
    bluerov2_heavy_layout,
)

__all__ = [
    "ControllerParams",
    "CurrentParams",
    "EnvironmentParams",
    "History",
    "Incident",
    "MonteCarloResult",
    "NavigationParams",
    "ObjectOffset",
    "Perturbation",
    "RunResult",
    "SimConfig",
    "SimOptions",
    "Simulator",
    "Thruster",
    "ThrusterModel",
    "ThrusterParams",
    "VehicleParams",
    "bluerov2_heavy_layout",
]
