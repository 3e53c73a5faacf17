"""
riskplan::motion: refinement of a plan's actions into a trajectory on the occupancy map (FCL collision checks, OMPL planners, helical and station inspections, time parameterization by the clearance speed law); trajectory JSON files.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import riskplan._core.mapping
import typing
__all__: list[str] = ['ActionSpec', 'HelixSpec', 'RefineOptions', 'RefinedAction', 'RefinedPlan', 'Refiner', 'TimingOptions', 'Trajectory']
class TimingOptions:
    """
    Speed law and limits of the time parameterization (m/s, m/s^2, m, Hz); see timing.hpp.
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
    def clearance_speed(self, clearance_m: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        The clearance law v(c).
        
        Parameters
        ----------
        clearance_m : float
            clearance c (m)
        
        Returns
        -------
        float
            m/s
        """
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def corner_radius_m(self) -> float:
        """
        blend radius at corners (m; 0: stop at corners)
        """
    @corner_radius_m.setter
    def corner_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def critical_clearance_m(self) -> float:
        """
        clearance law: cruise from here on (m)
        """
    @critical_clearance_m.setter
    def critical_clearance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cruise_speed_mps(self) -> float:
        """
        clearance law: speed in open water (m/s)
        """
    @cruise_speed_mps.setter
    def cruise_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def free_clearance_m(self) -> float:
        """
        clearance law: the free-space limit, vehicle radius + margin (m)
        """
    @free_clearance_m.setter
    def free_clearance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_accel_mps2(self) -> float:
        """
        tangential and lateral acceleration limit (m/s^2)
        """
    @max_accel_mps2.setter
    def max_accel_mps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_samples(self) -> int:
        """
        limit on the trajectory's samples (duration x sample_rate_hz) and speed-profile points (length / profile_spacing_m), checked before they are made
        """
    @max_samples.setter
    def max_samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_speed_mps(self) -> float:
        """
        absolute speed limit (m/s)
        """
    @max_speed_mps.setter
    def max_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def profile_spacing_m(self) -> float:
        """
        spacing of the speed-profile points (m)
        """
    @profile_spacing_m.setter
    def profile_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_rate_hz(self) -> float:
        """
        trajectory sample rate (Hz)
        """
    @sample_rate_hz.setter
    def sample_rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def slow_speed_mps(self) -> float:
        """
        clearance law: speed at the free-space limit (m/s)
        """
    @slow_speed_mps.setter
    def slow_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RefineOptions:
    """
    How plans are refined (lengths m, times s); see refiner.hpp.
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
    def bounds(self) -> typing.Annotated[list[float], "FixedSize(6)"] | None:
        """
        planning region [xmin, ymin, zmin, xmax, ymax, zmax] (m) or None (the map's known box)
        """
    @bounds.setter
    def bounds(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(6)"] | None) -> None:
        ...
    @property
    def collision_radius_m(self) -> float:
        """
        vehicle_radius_m + margin_m
        """
    @property
    def helix_max_expansion_m(self) -> float:
        """
        a helix that is not free is pushed outwards up to this much (m; 0: report it)
        """
    @helix_max_expansion_m.setter
    def helix_max_expansion_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def margin_m(self) -> float:
        """
        safety margin added to the radius (m)
        """
    @margin_m.setter
    def margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_clearance_m(self) -> float:
        """
        clearance is capped here (m)
        """
    @max_clearance_m.setter
    def max_clearance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        iterations of the optimizing planners
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def planner(self) -> str:
        """
        'rrt_connect' (default), 'rrt_star', 'informed_rrt_star' or 'bit_star'
        """
    @planner.setter
    def planner(self, arg1: str) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        seed of the planning queries
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def simplify(self) -> bool:
        """
        OMPL shortcutting and vertex reduction of planned paths
        """
    @simplify.setter
    def simplify(self, arg0: bool) -> None:
        ...
    @property
    def time_limit_s(self) -> float:
        """
        wall-clock budget of one move query (s)
        """
    @time_limit_s.setter
    def time_limit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def timing(self) -> TimingOptions:
        """
        speed law and limits (TimingOptions)
        """
    @timing.setter
    def timing(self, arg0: TimingOptions) -> None:
        ...
    @property
    def try_straight_line(self) -> bool:
        """
        take the straight segment when it is free (no OMPL query)
        """
    @try_straight_line.setter
    def try_straight_line(self, arg0: bool) -> None:
        ...
    @property
    def unknown_space(self) -> str:
        """
        'obstacle' (default) or 'free'
        """
    @unknown_space.setter
    def unknown_space(self, arg1: str) -> None:
        ...
    @property
    def vehicle_radius_m(self) -> float:
        """
        radius of the sphere bounding the vehicle (m)
        """
    @vehicle_radius_m.setter
    def vehicle_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class HelixSpec:
    """
    A helical inspection path (see refiner.hpp for the closed form).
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
    def point(self, u: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        A point of the helix.
        
        Parameters
        ----------
        u : float
            parameter in [0, 1]
        
        Returns
        -------
        (x, y, z)
            m
        """
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    def vertices(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The (points, 3) vertices (m).
        """
    @property
    def center(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        [x, y, z] (m)
        """
    @center.setter
    def center(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def dz_m(self) -> float:
        """
        rise over the whole helix (m)
        """
    @dz_m.setter
    def dz_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def length_m(self) -> float:
        """
        arc length of the exact helix (m)
        """
    @property
    def points(self) -> int:
        """
        vertices, >= 2
        """
    @points.setter
    def points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def radius_m(self) -> float:
        """
        radius (m)
        """
    @radius_m.setter
    def radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_mps(self) -> float:
        """
        speed limit along the helix (m/s)
        """
    @speed_mps.setter
    def speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def start_angle_rad(self) -> float:
        """
        angle of the first vertex (rad)
        """
    @start_angle_rad.setter
    def start_angle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def turns(self) -> float:
        """
        number of turns n
        """
    @turns.setter
    def turns(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ActionSpec:
    """
    One plan action to refine: a move, a helix inspection or a station inspection.
    """
    @staticmethod
    def inspect_helix(name: str, helix: HelixSpec) -> ActionSpec:
        """
        A helical inspection; it starts and ends at the helix's first vertex.
        
        Parameters
        ----------
        name : str
            the plan's action
        helix : HelixSpec
            the pattern
        
        Returns
        -------
        ActionSpec
        """
    @staticmethod
    def inspect_station(name: str, position: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], dwell_s: typing.SupportsFloat | typing.SupportsIndex) -> ActionSpec:
        """
        A station inspection.
        
        Parameters
        ----------
        name : str
            the plan's action
        position : (x, y, z)
            the station (m)
        dwell_s : float
            time held there (s), >= 0
        
        Returns
        -------
        ActionSpec
        """
    @staticmethod
    def move(name: str, from_: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], to: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], speed_mps: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> ActionSpec:
        """
        A move.
        
        Parameters
        ----------
        name : str
            the plan's action
        from_ : (x, y, z)
            where it starts: the previous action's end (m)
        to : (x, y, z)
            where it ends (m)
        speed_mps : float
            speed limit (m/s; 0: none beyond the speed law)
        
        Returns
        -------
        ActionSpec
        """
    def __repr__(self) -> str:
        ...
    @property
    def end(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        where the action ends (m)
        """
    @property
    def kind(self) -> str:
        """
        'move', 'helix' or 'station'
        """
    @property
    def name(self) -> str:
        """
        the plan's action (e.g. 'move-start-lg_tank')
        """
    @property
    def start(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        where the action starts (m)
        """
class Trajectory:
    """
    A refined plan sampled at a fixed rate (DESIGN section 4); arrays are read-only views.
    """
    @staticmethod
    def from_json(text: str, file: str = 'trajectory JSON') -> Trajectory:
        """
        Read a trajectory JSON's text.
        
        Parameters
        ----------
        text : str
            the JSON
        file : str
            its name in messages
        
        Returns
        -------
        Trajectory
        
        Raises
        ------
        ArtifactError
            A ValueError naming file and the key when it is not a trajectory.
        """
    @staticmethod
    def load(path: str) -> Trajectory:
        """
        Read a trajectory JSON file.
        
        Parameters
        ----------
        path : str
            the file
        
        Returns
        -------
        Trajectory
        
        Raises
        ------
        ArtifactError
            A ValueError naming the file and the key when it is not a trajectory.
        FileError
            An OSError, when it cannot be read.
        """
    def __len__(self) -> int:
        """
        The number of samples.
        """
    def __repr__(self) -> str:
        ...
    def save(self, path: str) -> None:
        """
        Write the JSON atomically.
        
        Parameters
        ----------
        path : str
            the file
        
        Raises
        ------
        FileError
            An OSError, on I/O errors.
        """
    def to_json(self) -> str:
        """
        The trajectory JSON's text (docs/formats.md); ValueError for an invalid one.
        """
    @property
    def action(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (N,) int32 index into action_names
        """
    @property
    def action_names(self) -> list[str]:
        """
        the plan's actions
        """
    @property
    def duration_s(self) -> float:
        """
        nominal duration, the last t (s)
        """
    @property
    def heading(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) rad, yaw of the horizontal velocity
        """
    @property
    def length_m(self) -> float:
        """
        arc length of the blended path (m)
        """
    @property
    def min_clearance_m(self) -> float:
        """
        smallest clearance along the path (m; NaN when unknown)
        """
    @property
    def plan_id(self) -> str:
        """
        the candidate plan (e.g. 'P1')
        """
    @property
    def position(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) m, world frame, z up
        """
    @property
    def sample_rate_hz(self) -> float:
        """
        rate of the samples (Hz)
        """
    @property
    def t(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N,) s, from 0, strictly increasing
        """
    @property
    def velocity(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N, 3) m/s
        """
class RefinedAction:
    """
    What refining one action gave (C++ ActionReport).
    """
    def __repr__(self) -> str:
        ...
    @property
    def helix_radius_m(self) -> float:
        """
        helix: the radius flown (m)
        """
    @property
    def hit_time_limit(self) -> bool:
        """
        the OMPL query stopped at time_limit_s (not reproducible)
        """
    @property
    def index(self) -> int:
        """
        index of the action in the plan
        """
    @property
    def kind(self) -> str:
        """
        'move', 'helix' or 'station'
        """
    @property
    def method(self) -> str:
        """
        'straight', the planner's name, 'helix' or 'station'
        """
    @property
    def name(self) -> str:
        """
        the plan's action
        """
    @property
    def ok(self) -> bool:
        """
        whether it was refined
        """
    @property
    def path(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (vertices, 3) polyline (m)
        """
    @property
    def path_length_m(self) -> float:
        """
        length of its polyline path (m, before blending)
        """
    @property
    def planning_s(self) -> float:
        """
        time spent refining it (s)
        """
    @property
    def reason(self) -> str:
        """
        why it failed (empty when ok)
        """
    @property
    def straight_length_m(self) -> float:
        """
        the straight-line lower bound (m; a helix's exact length plus the way back)
        """
    @property
    def vertices(self) -> int:
        """
        path vertices
        """
class RefinedPlan:
    """
    One refined plan (C++ PlanResult): its actions' reports and (when ok) its trajectory.
    """
    def __repr__(self) -> str:
        ...
    @property
    def actions(self) -> list[RefinedAction]:
        """
        RefinedAction list
        """
    @property
    def blends_reduced(self) -> int:
        """
        corner blends whose radius had to shrink to stay free
        """
    @property
    def failed_action(self) -> int:
        """
        index of the first action not refined, or -1
        """
    @property
    def ok(self) -> bool:
        """
        every action was refined
        """
    @property
    def plan_id(self) -> str:
        """
        the candidate plan
        """
    @property
    def reason(self) -> str:
        """
        its reason ('' when ok)
        """
    @property
    def refine_s(self) -> float:
        """
        wall time of the whole plan (s)
        """
    @property
    def timing_s(self) -> float:
        """
        of which the time parameterization and its validation (s)
        """
    @property
    def trajectory(self) -> Trajectory:
        """
        the Trajectory (empty unless ok)
        """
class Refiner:
    """
    Refines plans on one occupancy map (FCL + OMPL); see refiner.hpp.
    """
    def __init__(self, map: riskplan._core.mapping.OccupancyMap, options: RefineOptions = ...) -> None:
        """
        Build the collision structures of a map (FCL's octree, a dense grid and its distance transform).
        
        Parameters
        ----------
        map : OccupancyMap
            The map (copied).
        options : RefineOptions
            Vehicle, unknown space, planner, region and speed law.
        
        Raises
        ------
        ValueError
            For bad options or an empty map.
        """
    def __repr__(self) -> str:
        ...
    def clearance(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        Clearance c(p) at each point.
        
        Parameters
        ----------
        points : (N, 3) array
            positions (m)
        
        Returns
        -------
        (N,) array
            m; NaN outside the planning region.
        """
    def is_free(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.bool]:
        """
        Whether the vehicle sphere at each point is free.
        
        Parameters
        ----------
        points : (N, 3) array
            positions (m)
        
        Returns
        -------
        (N,) bool array
        """
    def refine_plan(self, plan_id: str, actions: collections.abc.Sequence[ActionSpec]) -> RefinedPlan:
        """
        Refine a plan's actions in order into one trajectory.
        
        Parameters
        ----------
        plan_id : str
            The candidate plan (e.g. 'P1').
        actions : list of ActionSpec
            Each move starts where the previous action ended.
        
        Returns
        -------
        RefinedPlan
            A failed action stops the plan (ok False with its index and reason); no exception.
        
        Raises
        ------
        ValueError
            For malformed actions (a move that does not start where the previous action ended, a bad helix).
        """
    def segment_free(self, a: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], b: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> bool:
        """
        Whether the vehicle sphere moving straight between two points stays free.
        
        Parameters
        ----------
        a, b : (x, y, z)
            the segment's ends (m)
        
        Returns
        -------
        bool
        """
    def why_blocked(self, p: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> str:
        """
        Why a position is not free.
        
        Parameters
        ----------
        p : (x, y, z)
            the position (m)
        
        Returns
        -------
        str
            Which obstacle (occupied / unknown / outside); '' when it is free.
        """
    @property
    def bounds(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        the planning region [xmin, ymin, zmin, xmax, ymax, zmax] (m)
        """
    @property
    def options(self) -> RefineOptions:
        """
        the RefineOptions (a copy)
        """
    @property
    def setup_s(self) -> float:
        """
        time the constructor took (s)
        """
