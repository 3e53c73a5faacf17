"""The simulation's sections: the vehicle's physics (in ``vehicle``, beside its speeds), the
``environment`` (water, current, navigation error, perturbations of scene objects) and the
``simulation`` (run options, controller gains, Monte Carlo defaults).

Every key carries the name of the ``riskplan::sim`` field it sets (``riskplan/sim/*.hpp``), unit
suffix included, with the C++ default: ``vehicle`` the fields of ``VehicleParams`` (its
``thrusters`` those of ``ThrusterParams``, each ``layout`` entry a ``Thruster``),
``environment.current`` those of ``CurrentParams``, ``environment.navigation`` those of
``NavigationParams``, each ``environment.perturbations`` entry a ``Perturbation``,
``simulation`` those of ``SimOptions`` (and ``controller`` those of ``ControllerParams``).
Vectors are in the body frame (x forward, y left, z up) for the vehicle, in the world frame
(x east, y north, z up) for the current.
"""

from __future__ import annotations

from typing import Annotated, Tuple

from pydantic import Field, model_validator

from riskplan.scenario.base import Bool, Integer, Label, Name, Number, Section, Vec3, seed_field
from riskplan.scenario.errors import FieldProblem

Positive = Annotated[Number, Field(gt=0.0)]
NonNegative = Annotated[Number, Field(ge=0.0)]
PositiveVec3 = Tuple[Positive, Positive, Positive]
#: Six values of a 6-DOF diagonal: surge, sway, heave (N s/m, ...), roll, pitch, yaw.
Six = Tuple[NonNegative, NonNegative, NonNegative, NonNegative, NonNegative, NonNegative]
#: Most Monte Carlo runs of one plan (or added by the adaptive assessment): every run keeps a row of
#: results in memory and in the runs CSV.
MAX_RUNS = 1_000_000
#: Shortest physics step (s): a run of T seconds takes T / step_s steps.
MIN_STEP_S = 1e-4
_S45 = 0.7071067811865476  # cos 45 deg = sin 45 deg, as the C++ layout computes it


# --- the vehicle's physics -----------------------------------------------------------------------


class ThrusterMount(Section):
    """One thruster (``riskplan::sim::Thruster``): where it sits and the direction of its positive
    thrust, body frame (x forward, y left, z up)."""

    position_m: Vec3 = Field(description="position relative to the centre of gravity [x, y, z] (m)")
    direction: Vec3 = Field(description="unit vector of positive thrust [x, y, z]")

    @model_validator(mode="after")
    def _unit(self) -> "ThrusterMount":
        n = sum(c * c for c in self.direction) ** 0.5
        if abs(n - 1.0) > 1e-6:
            raise FieldProblem(("direction",), list(self.direction), "a unit vector (length 1 within 1e-6)")
        return self


def _mount(x: float, y: float, z: float, dx: float, dy: float, dz: float) -> ThrusterMount:
    return ThrusterMount.model_construct(position_m=(x, y, z), direction=(dx, dy, dz))


#: The BlueROV2 Heavy's eight T200 (von Benzon et al. 2022, in FLU): front-right, front-left,
#: rear-right, rear-left horizontal at 45 deg, then the four vertical ones at the frame's corners.
BLUEROV2_HEAVY_LAYOUT = (
    _mount(0.156, -0.111, -0.085, _S45, _S45, 0.0), _mount(0.156, 0.111, -0.085, _S45, -_S45, 0.0),
    _mount(-0.156, -0.111, -0.085, _S45, -_S45, 0.0), _mount(-0.156, 0.111, -0.085, _S45, _S45, 0.0),
    _mount(0.120, -0.218, 0.0, 0.0, 0.0, 1.0), _mount(0.120, 0.218, 0.0, 0.0, 0.0, 1.0),
    _mount(-0.120, -0.218, 0.0, 0.0, 0.0, 1.0), _mount(-0.120, 0.218, 0.0, 0.0, 0.0, 1.0),
)


class ThrusterConfig(Section):
    """The thrusters (``riskplan::sim::ThrusterParams``): layout, the T200 thrust curve, their
    first-order dynamics and the power model P = power_coefficient |F|^1.5 per thruster plus
    hotel_power_w."""

    layout: Tuple[ThrusterMount, ...] = Field(
        BLUEROV2_HEAVY_LAYOUT, min_length=6,
        description="the thrusters (default: the BlueROV2 Heavy's 8 T200); together they must produce every "
                    "body wrench (a 6 x n configuration matrix of rank 6)")
    curve_coefficients: Tuple[Number, ...] = Field(
        (8.9, 176.0, -404.1, 389.9, -140.3), min_length=1,
        description="thrust F(V) = sum_k c_k V^(2k+1) (N) of the command V in [-1, 1]: coefficients of V^1, V^3, "
                    "V^5, ... (default: the T200 fit, 30.4 N at V = 1)")
    time_constant_s: Positive = Field(0.05, description="first-order lag of each thruster's thrust (s)")
    power_coefficient: NonNegative = Field(0.93, description="k of the electrical power k |F|^1.5 per thruster "
                                                            "(W per N^1.5)")
    hotel_power_w: NonNegative = Field(30.0, description="electronics, sensors and lights, always on (W)")

    @model_validator(mode="after")
    def _curve(self) -> "ThrusterConfig":
        c = self.curve_coefficients
        if c[0] < 0.0 or not sum(c) > 0.0:
            raise FieldProblem(("curve_coefficients",), list(c), "coefficients of a curve rising from F(0) = 0 "
                                                                 "(first coefficient >= 0) with F(1) = their sum > 0")
        return self


class VehicleConfig(Section):
    """The vehicle: its speeds (for the planner and the refiner) and its physics
    (``riskplan::sim::VehicleParams``, Fossen's model with diagonal matrices, body frame x
    forward, y left, z up). Defaults: the BlueROV2 Heavy (von Benzon et al. 2022), whose
    thrust-limited steady surge speed is about 0.73 m/s."""

    name: Label = Field("bluerov2_heavy", description="label")
    max_speed_mps: Number = Field(0.7, gt=0.0, description="top speed used by plans (m/s)")
    cruise_speed_mps: Number = Field(0.6, gt=0.0, description="nominal speed in open water (m/s), <= max_speed_mps")
    slow_speed_mps: Number = Field(0.2, gt=0.0,
                                   description="nominal speed at the free-space limit (m/s), <= cruise_speed_mps")
    max_accel_mps2: Number = Field(0.3, gt=0.0, description="acceleration limit of the speed profile (m/s^2)")
    mass_kg: Positive = Field(13.5, description="mass (kg)")
    displaced_volume_m3: Positive = Field(
        0.0134, description="displaced volume (m^3): buoyancy is water_density_kgpm3 g V (slightly more than the "
                            "weight for the default)")
    center_of_buoyancy_m: Vec3 = Field((0.0, 0.0, 0.01), description="centre of buoyancy relative to the centre of "
                                                                     "gravity [x, y, z] (m)")
    inertia_kgm2: PositiveVec3 = Field((0.26, 0.23, 0.37), description="moments of inertia about the centre of "
                                                                       "gravity, body axes (kg m^2)")
    added_mass: Six = Field((6.36, 7.12, 18.68, 0.189, 0.135, 0.222),
                            description="added mass: surge, sway, heave (kg), roll, pitch, yaw (kg m^2)")
    linear_damping: Six = Field((13.7, 0.0, 33.0, 0.0, 0.8, 0.0),
                                description="linear damping: surge, sway, heave (N s/m), roll, pitch, yaw (N m s/rad)")
    quadratic_damping: Six = Field((141.0, 217.0, 190.0, 1.19, 0.47, 1.5),
                                   description="quadratic damping: surge, sway, heave (N s^2/m^2), roll, pitch, yaw "
                                               "(N m s^2/rad^2)")
    hull_size_m: PositiveVec3 = Field((0.457, 0.575, 0.254), description="hull box (length x, width y, height z) "
                                                                         "centred on the centre of gravity (m): the "
                                                                         "collision shape")
    thrusters: ThrusterConfig = Field(ThrusterConfig.model_construct(), description="the thrusters")

    @model_validator(mode="after")
    def _ordered(self) -> "VehicleConfig":
        if self.cruise_speed_mps > self.max_speed_mps:
            raise FieldProblem(("cruise_speed_mps",), self.cruise_speed_mps,
                               f"a speed <= max_speed_mps ({self.max_speed_mps:g})")
        if self.slow_speed_mps > self.cruise_speed_mps:
            raise FieldProblem(("slow_speed_mps",), self.slow_speed_mps,
                               f"a speed <= cruise_speed_mps ({self.cruise_speed_mps:g})")
        return self


# --- the environment -----------------------------------------------------------------------------


class CurrentConfig(Section):
    """The ocean current (``riskplan::sim::CurrentParams``), world frame: an exact
    Ornstein-Uhlenbeck process per axis around ``mean_mps``, started from its stationary law."""

    mean_mps: Vec3 = Field((0.0, 0.0, 0.0), description="mean current [east, north, up] (m/s)")
    sigma_mps: NonNegative = Field(0.0, description="stationary standard deviation of each horizontal axis (m/s)")
    vertical_sigma_mps: NonNegative = Field(0.0, description="stationary standard deviation of the vertical axis (m/s)")
    correlation_time_s: Positive = Field(60.0, description="correlation time T of the process (s)")


class NavigationConfig(Section):
    """The simulated navigation error (``riskplan::sim::NavigationParams``): dead reckoning from
    DVL and INS without GPS, whose horizontal error grows with the distance travelled (a per-run
    heading bias and scale-factor error, and a random walk); depth from a pressure sensor. The
    defaults give about 0.5 % of the distance travelled (one sigma). (The planner's assumption is
    ``roadmap.nav_sigma_m``.)"""

    heading_bias_sigma_rad: NonNegative = Field(0.004, description="standard deviation of the per-run heading bias "
                                                                   "(rad)")
    scale_factor_sigma: NonNegative = Field(0.003, description="standard deviation of the per-run scale-factor error "
                                                               "of the DVL's speed")
    random_walk_m_per_sqrt_m: NonNegative = Field(0.01, description="random walk of the horizontal position per "
                                                                    "square root of distance travelled (m/sqrt(m))")
    depth_sigma_m: NonNegative = Field(0.01, description="white noise of the estimated depth (m)")
    velocity_sigma_mps: NonNegative = Field(0.005, description="white noise of the velocity the controller sees (m/s)")
    fix_sigma_m: NonNegative = Field(0.1, description="horizontal error left by a position fix, per axis (m)")
    fixes_at_inspections: Bool = Field(False, description="a position fix at the end of each inspection of the "
                                                          "trajectory (inspect actions of its model's action table)")


class PerturbationConfig(Section):
    """A per-run displacement of one scene object (all its parts together;
    ``riskplan::sim::Perturbation``): r uniform in [0, radius_m] (as the paper drew it), angle
    uniform, dz uniform in [0, height_m]."""

    object: Name = Field(description="name of a scene object")
    radius_m: NonNegative = Field(0.5, description="radius of the horizontal disc of offsets (m)")
    height_m: NonNegative = Field(1.0, description="vertical range of offsets, upwards (m)")


class EnvironmentConfig(Section):
    """What the simulation flies in besides the scene (``riskplan::sim::EnvironmentParams`` and the
    current, navigation and perturbation structs)."""

    water_density_kgpm3: Positive = Field(1025.0, description="density of the water (kg/m^3)")
    gravity_mps2: NonNegative = Field(9.81, description="gravitational acceleration (m/s^2)")
    current: CurrentConfig = Field(CurrentConfig.model_construct(), description="ocean current")
    navigation: NavigationConfig = Field(NavigationConfig.model_construct(), description="navigation error")
    perturbations: Tuple[PerturbationConfig, ...] = Field(
        (), description="objects displaced per run (each object at most once)")


# --- the simulation ------------------------------------------------------------------------------


class ControllerConfig(Section):
    """Trajectory tracking on the estimated state (``riskplan::sim::ControllerParams``): a
    cascaded position -> velocity PID in the world frame with velocity and acceleration
    feed-forward and a model-based wrench; roll and pitch held level, yaw tracking the heading.
    The reference follows a reference time that the governor slows while the vehicle lags."""

    kp_position: NonNegative = Field(0.8, description="position gain (1/s)")
    ki_position: NonNegative = Field(0.0, description="position integral gain (1/s^2)")
    kp_velocity: NonNegative = Field(3.0, description="velocity gain (1/s)")
    ki_velocity: NonNegative = Field(0.5, description="velocity integral gain (1/s^2)")
    integral_limit_mps: NonNegative = Field(0.3, description="bound on each axis of the velocity integral's "
                                                             "contribution")
    kp_attitude: NonNegative = Field(6.0, description="attitude gain (1/s^2)")
    kd_attitude: NonNegative = Field(5.0, description="attitude rate gain (1/s)")
    velocity_feedforward: Bool = Field(True, description="feed the trajectory's velocity forward")
    acceleration_feedforward: Bool = Field(True, description="feed the trajectory's acceleration forward")
    model_compensation: Bool = Field(True, description="compensate damping and restoring forces in the wrench")
    rate_hz: Positive = Field(100.0, description="control rate (Hz; the period is rounded to whole steps)")
    governor: Bool = Field(True, description="progress-based reference: the reference time advances at "
                                             "clamp(1 - (lag - governor_lag_start_m) / governor_lag_span_m, "
                                             "governor_min_rate, 1) per second, lag the estimate's along-track lag "
                                             "behind the reference (false: time-indexed tracking)")
    governor_lag_start_m: NonNegative = Field(0.1, description="along-track lag below which the reference time runs "
                                                               "at full rate (m)")
    governor_lag_span_m: Positive = Field(4.0, description="further lag over which the reference time's rate falls "
                                                           "from 1 to 0 (m)")
    governor_min_rate: Annotated[Number, Field(ge=0.0, le=1.0)] = Field(0.0, description="lower bound of the reference "
                                                                                         "time's rate")


class SimulationConfig(Section):
    """How the simulation runs (``riskplan::sim::SimOptions``), the controller, and the Monte Carlo
    defaults of ``riskplan simulate`` (``--runs``, ``--seed``, ``--workers`` override them)."""

    step_s: Annotated[Number, Field(ge=MIN_STEP_S, le=0.1)] = Field(0.01, description="fixed physics step (s; 0.01 as "
                                                                                       "the paper's Gazebo)")
    warning_distance_m: NonNegative = Field(1.0, description="a near miss is a clearance below this (m)")
    contact_ends_mission: Bool = Field(True, description="a contact with a structure ends the run (outcome collision)")
    timeout_factor: NonNegative = Field(2.0, description="a run times out after the trajectory's duration times this "
                                                      "plus timeout_margin_s")
    timeout_margin_s: NonNegative = Field(60.0, description="see timeout_factor (s)")
    goal_tolerance_m: Positive = Field(0.5, description="the goal is reached past the trajectory's end time within "
                                                        "this of its last point (m)")
    cull: Bool = Field(True, description="broad-phase culling of the collision monitor (false: every object at every "
                                         "step; the same results, slower)")
    history_rate_hz: Positive = Field(10.0, description="rate of the state history of the runs that keep one (Hz), "
                                                        "<= 1 / step_s")
    max_speed_mps: Positive = Field(20.0, description="a run faster than this (or with a non-finite state) is "
                                                      "recorded as diverged (m/s)")
    max_excursion_m: Positive = Field(100.0, description="a run whose vehicle strays farther than this from its "
                                                         "reference position (flown off, sunk, surfaced) is recorded "
                                                         "as diverged (m)")
    controller: ControllerConfig = Field(ControllerConfig.model_construct(), description="the tracking controller")
    runs: Integer = Field(100, ge=1, le=MAX_RUNS, description="Monte Carlo runs of riskplan simulate")
    seed: Integer = seed_field("experiment seed: run i's random streams come from it and i (C++ std::uint64_t)")
    workers: Integer = Field(0, ge=0, le=1024, description="threads of the Monte Carlo (0: all cores); the results do "
                                                           "not depend on it")

    @model_validator(mode="after")
    def _rate(self) -> "SimulationConfig":
        if self.step_s * self.controller.rate_hz > 1.0 + 1e-9:
            raise FieldProblem(("controller", "rate_hz"), self.controller.rate_hz,
                               f"a rate <= 1 / step_s ({1.0 / self.step_s:g} Hz): one control update per step at most")
        if self.step_s * self.history_rate_hz > 1.0 + 1e-9:
            raise FieldProblem(("history_rate_hz",), self.history_rate_hz,
                               f"a rate <= 1 / step_s ({1.0 / self.step_s:g} Hz): one history sample per step at most")
        return self
