"""
riskplan::sim: simulation of a refined trajectory in the true scene: a double-precision Bullet rigid body with Fossen hydrodynamics (added mass, Coriolis, damping, restoring), eight thrusters, a cascaded controller on the estimated state, dead-reckoning error, an Ornstein-Uhlenbeck current, per-run object perturbation and FCL collision monitoring; Monte Carlo on a thread pool with results identical for any thread count. World frame x east, y north, z up; body frame x forward, y left, z up; SI units.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import riskplan._core.mapping
import riskplan._core.motion
import typing
__all__: list[str] = ['ControllerParams', 'CurrentParams', 'EnvironmentParams', 'History', 'Incident', 'MonteCarloResult', 'NavigationParams', 'ObjectOffset', 'Perturbation', 'RunResult', 'SimConfig', 'SimOptions', 'Simulator', 'Thruster', 'ThrusterModel', 'ThrusterParams', 'VehicleParams', 'bluerov2_heavy_layout']
class Thruster:
    """
    One thruster: position and unit thrust direction in the body frame (FLU, m).
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    @property
    def direction(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        unit direction of positive thrust (body FLU; ThrusterParams.validate checks it)
        """
    @direction.setter
    def direction(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def position_m(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        (x, y, z) relative to the centre of gravity (m, body FLU)
        """
    @position_m.setter
    def position_m(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
class ThrusterParams:
    """
    Thruster layout, T200 curve, lag and power model; see params.hpp.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def curve_coefficients(self) -> list[float]:
        """
        thrust F(V) = sum c_k V^(2k+1) (N), coefficients of V, V^3, V^5, ... for V in [-1, 1]
        """
    @curve_coefficients.setter
    def curve_coefficients(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def hotel_power_w(self) -> float:
        """
        electronics and sensors, always on (W)
        """
    @hotel_power_w.setter
    def hotel_power_w(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def layout(self) -> list[Thruster]:
        """
        list of Thruster (assign the whole list; default: BlueROV2 Heavy, 4 vectored horizontal + 4 vertical)
        """
    @layout.setter
    def layout(self, arg0: collections.abc.Sequence[Thruster]) -> None:
        ...
    @property
    def power_coefficient(self) -> float:
        """
        k of P = k |F|^1.5 per thruster (W/N^1.5)
        """
    @power_coefficient.setter
    def power_coefficient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time_constant_s(self) -> float:
        """
        first-order lag of the thrust (s)
        """
    @time_constant_s.setter
    def time_constant_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class VehicleParams:
    """
    Rigid body, hydrodynamics (Fossen, diagonal) and hull; see params.hpp.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def added_mass(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        added mass: 3 x kg, 3 x kg m^2 (surge, sway, heave, roll, pitch, yaw)
        """
    @added_mass.setter
    def added_mass(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(6)"]) -> None:
        ...
    @property
    def center_of_buoyancy_m(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        centre of buoyancy relative to the centre of gravity (m, body)
        """
    @center_of_buoyancy_m.setter
    def center_of_buoyancy_m(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def displaced_volume_m3(self) -> float:
        """
        buoyancy = rho g V (m^3)
        """
    @displaced_volume_m3.setter
    def displaced_volume_m3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hull_size_m(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        hull box (length, width, height) centred on the CG (m)
        """
    @hull_size_m.setter
    def hull_size_m(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def inertia_kgm2(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        principal inertia about the CG (kg m^2)
        """
    @inertia_kgm2.setter
    def inertia_kgm2(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def linear_damping(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        linear damping: 3 x N s/m, 3 x N m s/rad
        """
    @linear_damping.setter
    def linear_damping(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(6)"]) -> None:
        ...
    @property
    def mass_kg(self) -> float:
        """
        mass (kg)
        """
    @mass_kg.setter
    def mass_kg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def quadratic_damping(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        quadratic damping: 3 x N s^2/m^2, 3 x N m s^2/rad^2
        """
    @quadratic_damping.setter
    def quadratic_damping(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(6)"]) -> None:
        ...
    @property
    def thrusters(self) -> ThrusterParams:
        """
        ThrusterParams
        """
    @thrusters.setter
    def thrusters(self, arg0: ThrusterParams) -> None:
        ...
class EnvironmentParams:
    """
    Water density and gravity.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def gravity_mps2(self) -> float:
        """
        g (m/s^2)
        """
    @gravity_mps2.setter
    def gravity_mps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def water_density_kgpm3(self) -> float:
        """
        rho (kg/m^3)
        """
    @water_density_kgpm3.setter
    def water_density_kgpm3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CurrentParams:
    """
    Ocean current: exact Ornstein-Uhlenbeck process per world axis.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def correlation_time_s(self) -> float:
        """
        correlation time T (s)
        """
    @correlation_time_s.setter
    def correlation_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mean_mps(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        mean current, world frame (m/s)
        """
    @mean_mps.setter
    def mean_mps(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def sigma_mps(self) -> float:
        """
        stationary standard deviation per horizontal axis (m/s)
        """
    @sigma_mps.setter
    def sigma_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vertical_sigma_mps(self) -> float:
        """
        same for the vertical axis (m/s)
        """
    @vertical_sigma_mps.setter
    def vertical_sigma_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class NavigationParams:
    """
    Dead-reckoning error model (DVL + INS); see params.hpp.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def depth_sigma_m(self) -> float:
        """
        pressure-sensor depth noise (m)
        """
    @depth_sigma_m.setter
    def depth_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fix_sigma_m(self) -> float:
        """
        horizontal error left by a position fix (m per axis)
        """
    @fix_sigma_m.setter
    def fix_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fixes_at_inspections(self) -> bool:
        """
        riskplan simulate passes the inspection actions as fix_actions when set
        """
    @fixes_at_inspections.setter
    def fixes_at_inspections(self, arg0: bool) -> None:
        ...
    @property
    def heading_bias_sigma_rad(self) -> float:
        """
        per-run heading bias, 1 sigma (rad)
        """
    @heading_bias_sigma_rad.setter
    def heading_bias_sigma_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def random_walk_m_per_sqrt_m(self) -> float:
        """
        random walk per horizontal axis (m per sqrt(m) travelled)
        """
    @random_walk_m_per_sqrt_m.setter
    def random_walk_m_per_sqrt_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scale_factor_sigma(self) -> float:
        """
        per-run velocity scale-factor error, 1 sigma
        """
    @scale_factor_sigma.setter
    def scale_factor_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_sigma_mps(self) -> float:
        """
        noise of the velocity the controller sees (m/s)
        """
    @velocity_sigma_mps.setter
    def velocity_sigma_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Perturbation:
    """
    Per-run offset of one scene object: r uniform in [0, radius_m], angle uniform, dz uniform in [0, height_m].
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def height_m(self) -> float:
        """
        vertical offset bound, upwards (m)
        """
    @height_m.setter
    def height_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def object(self) -> str:
        """
        the scene object's name
        """
    @object.setter
    def object(self, arg0: str) -> None:
        ...
    @property
    def radius_m(self) -> float:
        """
        horizontal offset radius bound (m)
        """
    @radius_m.setter
    def radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ControllerParams:
    """
    Cascaded position/velocity PID with feed-forward on the estimated state; attitude PD.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def acceleration_feedforward(self) -> bool:
        """
        add the trajectory's acceleration
        """
    @acceleration_feedforward.setter
    def acceleration_feedforward(self, arg0: bool) -> None:
        ...
    @property
    def governor(self) -> bool:
        """
        progress-based reference time: it slows as the estimate lags (False: time-indexed tracking)
        """
    @governor.setter
    def governor(self, arg0: bool) -> None:
        ...
    @property
    def governor_lag_span_m(self) -> float:
        """
        further lag over which the reference time's rate falls from 1 to 0 (m)
        """
    @governor_lag_span_m.setter
    def governor_lag_span_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def governor_lag_start_m(self) -> float:
        """
        along-track lag below which the reference time runs at full rate (m)
        """
    @governor_lag_start_m.setter
    def governor_lag_start_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def governor_min_rate(self) -> float:
        """
        lower bound of the reference time's rate, in [0, 1]
        """
    @governor_min_rate.setter
    def governor_min_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def integral_limit_mps(self) -> float:
        """
        bound on the velocity integral's acceleration contribution (m/s^2)
        """
    @integral_limit_mps.setter
    def integral_limit_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kd_attitude(self) -> float:
        """
        attitude rate gain (1/s)
        """
    @kd_attitude.setter
    def kd_attitude(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ki_position(self) -> float:
        """
        position integral gain (1/s^2)
        """
    @ki_position.setter
    def ki_position(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ki_velocity(self) -> float:
        """
        velocity integral gain (1/s^2)
        """
    @ki_velocity.setter
    def ki_velocity(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp_attitude(self) -> float:
        """
        attitude gain (1/s^2)
        """
    @kp_attitude.setter
    def kp_attitude(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp_position(self) -> float:
        """
        position gain (1/s)
        """
    @kp_position.setter
    def kp_position(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp_velocity(self) -> float:
        """
        velocity gain (1/s)
        """
    @kp_velocity.setter
    def kp_velocity(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def model_compensation(self) -> bool:
        """
        damping and restoring compensation
        """
    @model_compensation.setter
    def model_compensation(self, arg0: bool) -> None:
        ...
    @property
    def rate_hz(self) -> float:
        """
        control rate (Hz; whole steps)
        """
    @rate_hz.setter
    def rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_feedforward(self) -> bool:
        """
        add the trajectory's velocity
        """
    @velocity_feedforward.setter
    def velocity_feedforward(self, arg0: bool) -> None:
        ...
class SimOptions:
    """
    Step, monitoring, end conditions and history rate of the runs.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def contact_ends_mission(self) -> bool:
        """
        a contact ends the run ('collision')
        """
    @contact_ends_mission.setter
    def contact_ends_mission(self, arg0: bool) -> None:
        ...
    @property
    def cull(self) -> bool:
        """
        broad-phase culling of the monitor (exact either way)
        """
    @cull.setter
    def cull(self, arg0: bool) -> None:
        ...
    @property
    def goal_tolerance_m(self) -> float:
        """
        goal reached within this of the end (estimate, m)
        """
    @goal_tolerance_m.setter
    def goal_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def history_rate_hz(self) -> float:
        """
        rate of History rows (Hz)
        """
    @history_rate_hz.setter
    def history_rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_excursion_m(self) -> float:
        """
        farther than this from its reference position a run is 'diverged' (m)
        """
    @max_excursion_m.setter
    def max_excursion_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_speed_mps(self) -> float:
        """
        above this speed a run is 'diverged' (m/s)
        """
    @max_speed_mps.setter
    def max_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step_s(self) -> float:
        """
        fixed physics step (s)
        """
    @step_s.setter
    def step_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def timeout_factor(self) -> float:
        """
        timeout = duration * factor + margin
        """
    @timeout_factor.setter
    def timeout_factor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def timeout_margin_s(self) -> float:
        """
        timeout margin (s)
        """
    @timeout_margin_s.setter
    def timeout_margin_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def warning_distance_m(self) -> float:
        """
        near miss below this clearance (m)
        """
    @warning_distance_m.setter
    def warning_distance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SimConfig:
    """
    Everything a Simulator needs besides the scene.
    """
    def __init__(self, **kwargs) -> None:
        """
        The defaults, with fields set by name.
        
        Parameters
        ----------
        **kwargs
            field values
        
        Raises
        ------
        TypeError
            For an unknown field name.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def controller(self) -> ControllerParams:
        """
        ControllerParams
        """
    @controller.setter
    def controller(self, arg0: ControllerParams) -> None:
        ...
    @property
    def current(self) -> CurrentParams:
        """
        CurrentParams
        """
    @current.setter
    def current(self, arg0: CurrentParams) -> None:
        ...
    @property
    def environment(self) -> EnvironmentParams:
        """
        EnvironmentParams
        """
    @environment.setter
    def environment(self, arg0: EnvironmentParams) -> None:
        ...
    @property
    def navigation(self) -> NavigationParams:
        """
        NavigationParams
        """
    @navigation.setter
    def navigation(self, arg0: NavigationParams) -> None:
        ...
    @property
    def options(self) -> SimOptions:
        """
        SimOptions
        """
    @options.setter
    def options(self, arg0: SimOptions) -> None:
        ...
    @property
    def perturbations(self) -> list[Perturbation]:
        """
        list of Perturbation (assign the whole list)
        """
    @perturbations.setter
    def perturbations(self, arg0: collections.abc.Sequence[Perturbation]) -> None:
        ...
    @property
    def vehicle(self) -> VehicleParams:
        """
        VehicleParams
        """
    @vehicle.setter
    def vehicle(self, arg0: VehicleParams) -> None:
        ...
class ThrusterModel:
    """
    Configuration matrix, curve inverse, allocation and power of a thruster set.
    """
    def __init__(self, params: ThrusterParams = ...) -> None:
        """
        Precompute the configuration matrix, its pseudo-inverse and the curve inverse.
        
        Parameters
        ----------
        params : ThrusterParams
            the thrusters
        
        Raises
        ------
        ValueError
            For bad parameters or a layout that cannot produce every wrench.
        """
    def __repr__(self) -> str:
        ...
    def allocate(self, wrench: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(6)"]) -> tuple[numpy.typing.NDArray[numpy.float64], float]:
        """
        Thrusts for a body wrench: the minimum-norm allocation, scaled down as a whole when saturated.
        
        Parameters
        ----------
        wrench : 6 floats
            (Fx, Fy, Fz, Mx, My, Mz), body frame (N, N m)
        
        Returns
        -------
        tuple[numpy.ndarray, float]
            The (n,) thrusts (N) and the scale in (0, 1] (1: not saturated).
        """
    def command(self, thrust_n: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        The command of a thrust (the curve inverted on its rising part).
        
        Parameters
        ----------
        thrust_n : float
            N, clamped to the saturation thrust
        
        Returns
        -------
        float
            V in [-1, 1]
        """
    def power_w(self, thrusts: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> float:
        """
        Thruster power k sum |F|^1.5 (hotel power excluded).
        
        Parameters
        ----------
        thrusts : list of float
            N
        
        Returns
        -------
        float
            W
        """
    def thrust(self, command: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        The thrust of a command.
        
        Parameters
        ----------
        command : float
            V, clamped to [-1, 1]
        
        Returns
        -------
        float
            N
        """
    def wrench(self, thrusts: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        The body wrench of thrusts.
        
        Parameters
        ----------
        thrusts : list of float
            one per thruster (N)
        
        Returns
        -------
        tuple of 6 floats
            (Fx, Fy, Fz, Mx, My, Mz)
        """
    @property
    def matrix(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (6, n) configuration matrix: column j is thruster j's body wrench per newton
        """
    @property
    def max_thrust_n(self) -> float:
        """
        saturation thrust: the curve's maximum (N)
        """
    @property
    def size(self) -> int:
        """
        number of thrusters
        """
class Incident:
    """
    A near-miss or contact episode with one object.
    """
    def __repr__(self) -> str:
        ...
    @property
    def distance_m(self) -> float:
        """
        smallest hull-to-object distance of the episode (m; <= 0: contact)
        """
    @property
    def duration_s(self) -> float:
        """
        how long it lasted (s)
        """
    @property
    def kind(self) -> str:
        """
        'near_miss' or 'contact'
        """
    @property
    def object(self) -> str:
        """
        the object's name
        """
    @property
    def position_m(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        vehicle position at the closest approach (m)
        """
    @property
    def run(self) -> int:
        """
        run index
        """
    @property
    def t_s(self) -> float:
        """
        when the episode began (s)
        """
class ObjectOffset:
    """
    The offset a run applied to one perturbed object.
    """
    def __init__(self, object: str, offset_m: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        """
        An object offset.
        
        Parameters
        ----------
        object : str
            the object's name
        offset_m : (dx, dy, dz)
            m
        """
    def __repr__(self) -> str:
        ...
    @property
    def object(self) -> str:
        """
        the object's name
        """
    @property
    def offset_m(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        (dx, dy, dz) (m)
        """
class RunResult:
    """
    What one run gives.
    """
    def __repr__(self) -> str:
        ...
    @property
    def contacts(self) -> int:
        """
        contact episodes
        """
    @property
    def distance_m(self) -> float:
        """
        true path length travelled (m)
        """
    @property
    def distance_queries(self) -> int:
        """
        primitive distance queries of the monitor
        """
    @property
    def energy_j(self) -> float:
        """
        thruster and hotel energy (J)
        """
    @property
    def exec_time_s(self) -> float:
        """
        simulated time until the run ended (s)
        """
    @property
    def final_nav_error_m(self) -> float:
        """
        |estimated - true position| at the end (m)
        """
    @property
    def final_position_m(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        true position at the end (m)
        """
    @property
    def incidents(self) -> list[Incident]:
        """
        list of Incident, in order of beginning
        """
    @property
    def max_tracking_error_m(self) -> float:
        """
        its maximum (m)
        """
    @property
    def min_clearance_m(self) -> float:
        """
        smallest hull-to-structure distance (m)
        """
    @property
    def min_clearance_object(self) -> str:
        """
        its object
        """
    @property
    def near_misses(self) -> int:
        """
        near-miss episodes
        """
    @property
    def offsets(self) -> list[ObjectOffset]:
        """
        list of ObjectOffset, one per perturbation
        """
    @property
    def outcome(self) -> str:
        """
        'completed', 'timeout', 'collision' or 'diverged'
        """
    @property
    def rms_tracking_error_m(self) -> float:
        """
        RMS of |true - reference position| (m)
        """
    @property
    def run(self) -> int:
        """
        run index
        """
    @property
    def steps(self) -> int:
        """
        physics steps
        """
class History:
    """
    A run's state at the history rate (arrays are read-only NumPy views).
    """
    def __len__(self) -> int:
        """
        The number of rows.
        """
    def __repr__(self) -> str:
        ...
    @property
    def attitude_rad(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) roll, pitch, yaw (rad)
        """
    @property
    def clearance_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) smallest distance to any object (m)
        """
    @property
    def current_mps(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) water velocity, world (m/s)
        """
    @property
    def estimated_position_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) the controller's estimate (m)
        """
    @property
    def position_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) true position, world (m)
        """
    @property
    def reference_position_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) the trajectory at t (m)
        """
    @property
    def run(self) -> int:
        """
        run index
        """
    @property
    def t_s(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) s
        """
    @property
    def thrust_n(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, thrusters) actual thrusts (N)
        """
    @property
    def velocity_mps(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) true velocity, world (m/s)
        """
class MonteCarloResult:
    """
    N runs of one trajectory: per-run NumPy columns and the runs.
    """
    def __len__(self) -> int:
        """
        The number of finished runs.
        """
    def __repr__(self) -> str:
        ...
    @property
    def collided(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        (N,) bool: at least one contact
        """
    @property
    def contacts(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (N,) int
        """
    @property
    def distance_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) m
        """
    @property
    def distance_queries(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (N,) primitive distance queries of the monitor
        """
    @property
    def energy_j(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) J
        """
    @property
    def exec_time_s(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) s
        """
    @property
    def final_nav_error_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) m
        """
    @property
    def histories(self) -> list[History]:
        """
        list of History of the requested runs
        """
    @property
    def incidents(self) -> list[Incident]:
        """
        every run's incidents (list of Incident), by run
        """
    @property
    def max_tracking_error_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) m
        """
    @property
    def min_clearance_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) m
        """
    @property
    def near_misses(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (N,) int
        """
    @property
    def outcome(self) -> typing.Any:
        """
        (N,) str: 'completed', 'timeout', 'collision', 'diverged'
        """
    @property
    def real_time_factor(self) -> float:
        """
        simulated_s / wall_s (all threads)
        """
    @property
    def rms_tracking_error_m(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) m
        """
    @property
    def run(self) -> numpy.typing.NDArray[numpy.int64]:
        """
        (N,) run indices
        """
    @property
    def runs(self) -> list[RunResult]:
        """
        list of RunResult, by run index (only finished runs when stopped)
        """
    @property
    def simulated_s(self) -> float:
        """
        sum of the runs' exec_time_s (s)
        """
    @property
    def stopped(self) -> bool:
        """
        stopped before every run finished
        """
    @property
    def threads(self) -> int:
        """
        worker threads used
        """
    @property
    def wall_s(self) -> float:
        """
        wall-clock time of the call (s)
        """
class Simulator:
    """
    Flies refined trajectories in the true scene (Bullet + FCL); see simulator.hpp.
    """
    def __init__(self, scene: riskplan._core.mapping.Scene, config: SimConfig = ...) -> None:
        """
        Build the shared collision shapes (Bullet, FCL) of the true scene.
        
        Parameters
        ----------
        scene : Scene
            the true scene (never the occupancy map)
        config : SimConfig
            the configuration
        
        Raises
        ------
        ValueError
            Naming the bad field, or a perturbed object missing from the scene.
        """
    def __repr__(self) -> str:
        ...
    def distances(self, position: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], attitude_rad: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"] = [0.0, 0.0, 0.0], offsets: collections.abc.Sequence[ObjectOffset] = []) -> list[float]:
        """
        The monitor's FCL distance from the hull to every object.
        
        Parameters
        ----------
        position : (x, y, z)
            hull centre (m)
        attitude_rad : (roll, pitch, yaw)
            Z-Y-X Euler angles (rad)
        offsets : list of ObjectOffset
            object offsets (e.g. a RunResult's)
        
        Returns
        -------
        list of float
            One per object_names entry (m; <= 0 in contact).
        """
    def monte_carlo(self, trajectory: riskplan._core.motion.Trajectory, runs: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 0, threads: typing.SupportsInt | typing.SupportsIndex = 0, fix_actions: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = [], history_runs: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = [], progress: collections.abc.Callable[[int, int], None] | None = None) -> MonteCarloResult:
        """
        Fly the trajectory `runs` times on a thread pool (the GIL is released); identical for any thread count.
        
        Parameters
        ----------
        trajectory : Trajectory
            the refined trajectory
        runs : int
            number of runs (indices 0 .. runs-1)
        seed : int
            experiment seed
        threads : int
            worker threads (0: all cores)
        fix_actions : list of int
            as run()
        history_runs : list of int
            runs whose History is kept
        progress : callable or None
            called as progress(done, total) about every 0.1 s and at the end; an exception it raises (KeyboardInterrupt) stops the runs
        
        Returns
        -------
        MonteCarloResult
        
        Raises
        ------
        ValueError
            For an invalid trajectory, fix action or history run.
        """
    def run(self, trajectory: riskplan._core.motion.Trajectory, seed: typing.SupportsInt | typing.SupportsIndex = 0, run_index: typing.SupportsInt | typing.SupportsIndex = 0, fix_actions: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> RunResult:
        """
        Fly the trajectory once (the GIL is released).
        
        Parameters
        ----------
        trajectory : Trajectory
            the refined trajectory
        seed : int
            experiment seed
        run_index : int
            the run's index: its random streams come from (seed, run_index)
        fix_actions : list of int
            action indices after whose end a position fix happens
        
        Returns
        -------
        RunResult
        
        Raises
        ------
        ValueError
            For an invalid trajectory or a fix action out of range.
        """
    def run_with_history(self, trajectory: riskplan._core.motion.Trajectory, seed: typing.SupportsInt | typing.SupportsIndex = 0, run_index: typing.SupportsInt | typing.SupportsIndex = 0, fix_actions: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> tuple[RunResult, History]:
        """
        Fly the trajectory once and record its History.
        
        Parameters
        ----------
        trajectory : Trajectory
            the refined trajectory
        seed : int
            experiment seed
        run_index : int
            the run's index
        fix_actions : list of int
            action indices after whose end a position fix happens
        
        Returns
        -------
        tuple[RunResult, History]
        
        Raises
        ------
        ValueError
            As run().
        """
    @property
    def config(self) -> SimConfig:
        """
        the SimConfig (a copy)
        """
    @property
    def object_names(self) -> list[str]:
        """
        the scene's object names
        """
def bluerov2_heavy_layout() -> list[Thruster]:
    """
    The default thruster layout (list of Thruster): BlueROV2 Heavy, FLU, from von Benzon et al. 2022.
    """
