"""
riskplan::mapping: the true scene (primitives, meshes, seafloor; ray casting), the simulated multibeam sonar and surveys, the OctoMap occupancy map, the roadmap of a mission on the map (waypoints, edges with clearance, travel time and collision probability; roadmap.json), and PPDDL model generation from it. World frame, metres, seconds, radians, z up.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ActionKind', 'ArtifactError', 'BeamStatus', 'CollisionOutcome', 'FileError', 'GeneratedModel', 'InspectAction', 'InspectionSpec', 'MapFileError', 'MapQuality', 'MeshError', 'MissionSpec', 'ModelOptions', 'MoveAction', 'NamedWaypoint', 'OccupancyMap', 'Roadmap', 'RoadmapAction', 'RoadmapEdge', 'RoadmapError', 'RoadmapOptions', 'RoadmapStats', 'RoadmapWaypoint', 'Scene', 'SensorModel', 'SonarModel', 'SonarScan', 'UnknownSpace', 'VoxelState', 'WaypointKind', 'build_roadmap', 'collision_probability', 'generate_model', 'map_quality', 'normal_cdf', 'octomap_insert_baseline_s', 'sonar_survey', 'survey_poses']
class MeshError(ValueError):
    """
    A mesh file (OBJ, STL) that cannot be read (a ValueError); str() is 'file:line: reason'.
    
    Attributes
    ----------
    file : str
    line : int
        0 when the problem is not tied to a line
    reason : str
        the message without the location
    """
    file: typing.ClassVar[str] = ''
    line: typing.ClassVar[int] = 0
    reason: typing.ClassVar[str] = ''
class FileError(OSError):
    """
    A file that cannot be read or written (an OSError); str() is 'path: reason'.
    
    Attributes
    ----------
    path : str
    reason : str
        the message without the path
    """
    path: typing.ClassVar[str] = ''
    reason: typing.ClassVar[str] = ''
class MapFileError(FileError):
    """
    An occupancy map file that cannot be written or read: bad path, not an octree, truncated (a FileError).
    
    Attributes
    ----------
    path : str
    """
class ArtifactError(ValueError):
    """
    A JSON artifact (roadmap.json, a trajectory; docs/formats.md) that is not what its format says (a ValueError); str() is 'file: key: reason', or 'file:line:column: invalid JSON: reason'.
    
    Attributes
    ----------
    file : str
    key : str
        the key path of the offending value ('' for the document or a syntax error)
    line, column : int
        of a syntax error, else 0
    reason : str
    """
    column: typing.ClassVar[int] = 0
    file: typing.ClassVar[str] = ''
    key: typing.ClassVar[str] = ''
    line: typing.ClassVar[int] = 0
    reason: typing.ClassVar[str] = ''
class RoadmapError(ValueError):
    """
    A fixed waypoint that is blocked, or a goal or required target that cannot be reached (a ValueError).
    
    Attributes
    ----------
    waypoint : str
        its name
    """
    waypoint: typing.ClassVar[str] = ''
class BeamStatus:
    """
    Why a beam has or lacks a return (SonarScan.status).
    
    Members:
    
      no_return : clear water up to max range
    
      hit : a return; the endpoint is the noisy hit
    
      dropout : a surface was there but the echo was lost
    
      too_close : only surfaces inside the blind zone
    
      beyond : the noisy range fell beyond max range
    """
    __members__: typing.ClassVar[dict[str, BeamStatus]]
    beyond: typing.ClassVar[BeamStatus]
    dropout: typing.ClassVar[BeamStatus]
    hit: typing.ClassVar[BeamStatus]
    no_return: typing.ClassVar[BeamStatus]
    too_close: typing.ClassVar[BeamStatus]
    @typing.overload
    def __eq__(self, other: BeamStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: BeamStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class VoxelState:
    """
    OccupancyMap.state codes.
    
    Members:
    
      unknown : never observed (or outside the octree)
    
      free : observed free
    
      occupied : observed occupied
    """
    __members__: typing.ClassVar[dict[str, VoxelState]]
    free: typing.ClassVar[VoxelState]
    occupied: typing.ClassVar[VoxelState]
    unknown: typing.ClassVar[VoxelState]
    @typing.overload
    def __eq__(self, other: VoxelState) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: VoxelState) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class UnknownSpace:
    """
    How never-observed voxels count in the roadmap.
    
    Members:
    
      risk : free for the collision check, occupied with unknown_probability in the risk
    
      free : free, no risk
    
      occupied : obstacles (the clearance counts them)
    """
    __members__: typing.ClassVar[dict[str, UnknownSpace]]
    free: typing.ClassVar[UnknownSpace]
    occupied: typing.ClassVar[UnknownSpace]
    risk: typing.ClassVar[UnknownSpace]
    @typing.overload
    def __eq__(self, other: UnknownSpace) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: UnknownSpace) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class WaypointKind:
    """
    Role of a roadmap waypoint.
    
    Members:
    
      start : the mission's start
    
      goal : the mission's goal
    
      inspection : where an inspection target's pattern starts
    
      critical : in a narrow passage (named by the user or found in the map)
    """
    __members__: typing.ClassVar[dict[str, WaypointKind]]
    critical: typing.ClassVar[WaypointKind]
    goal: typing.ClassVar[WaypointKind]
    inspection: typing.ClassVar[WaypointKind]
    start: typing.ClassVar[WaypointKind]
    @typing.overload
    def __eq__(self, other: WaypointKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: WaypointKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CollisionOutcome:
    """
    What a collision does in the generated model.
    
    Members:
    
      recovery : back off to the edge's origin, pay recovery_cost_s, try again
    
      dead_end : the mission is lost
    """
    __members__: typing.ClassVar[dict[str, CollisionOutcome]]
    dead_end: typing.ClassVar[CollisionOutcome]
    recovery: typing.ClassVar[CollisionOutcome]
    @typing.overload
    def __eq__(self, other: CollisionOutcome) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CollisionOutcome) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ActionKind:
    """
    What a ground action of the generated model does.
    
    Members:
    
      move : a move along a roadmap edge
    
      inspect : an inspection at a target's waypoint
    """
    __members__: typing.ClassVar[dict[str, ActionKind]]
    inspect: typing.ClassVar[ActionKind]
    move: typing.ClassVar[ActionKind]
    @typing.overload
    def __eq__(self, other: ActionKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ActionKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Scene:
    """
    The true scene: primitives, triangle meshes and a seafloor grouped into named objects, with BVH-accelerated ray casting and distance queries. World frame, metres, z up.
    """
    def __copy__(self) -> Scene:
        """
        A deep copy.
        """
    def __deepcopy__(self, memo: dict) -> Scene:
        """
        A deep copy.
        
        Parameters
        ----------
        memo : dict
            copy.deepcopy's memo (not used)
        """
    def __init__(self) -> None:
        """
        An empty scene.
        """
    def __repr__(self) -> str:
        ...
    def add_box(self, center: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], half_extents: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], yaw_rad: typing.SupportsFloat | typing.SupportsIndex = 0.0, object: str = '') -> int:
        """
        Add a box.
        
        Parameters
        ----------
        center : (x, y, z)
            its centre (m)
        half_extents : (x, y, z)
            half extents in its own frame (m), > 0
        yaw_rad : float
            rotation about +z (rad)
        object : str
            the object's name ('' makes a new object '<kind>_<index>')
        
        Returns
        -------
        int
            The primitive index.
        """
    def add_capsule(self, p0: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], p1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], radius: typing.SupportsFloat | typing.SupportsIndex, object: str = '') -> int:
        """
        Add a capsule: all points within radius of the segment p0-p1.
        
        Parameters
        ----------
        p0, p1 : (x, y, z)
            the segment's ends (m; equal ends make a sphere)
        radius : float
            radius (m)
        object : str
            the object's name ('' makes a new object)
        
        Returns
        -------
        int
            The primitive index.
        """
    def add_cylinder(self, center: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], radius: typing.SupportsFloat | typing.SupportsIndex, height: typing.SupportsFloat | typing.SupportsIndex, axis: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"] = [0.0, 0.0, 1.0], object: str = '') -> int:
        """
        Add a closed cylinder.
        
        Parameters
        ----------
        center : (x, y, z)
            the middle of its axis (m)
        radius : float
            radius (m)
        height : float
            full length along the axis (m)
        axis : (x, y, z)
            axis direction (normalised here)
        object : str
            the object's name ('' makes a new object)
        
        Returns
        -------
        int
            The primitive index.
        """
    def add_mesh(self, path: str, pose: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(4)"] = [0.0, 0.0, 0.0, 0.0], scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, object: str = '') -> int:
        """
        Add a triangle mesh from an OBJ or STL file.
        
        Parameters
        ----------
        path : str
            The file.
        pose : (x, y, z, yaw_rad)
            The file's coordinates are scaled, yawed about +z and moved to (x, y, z) (m).
        scale : float
            Scale factor.
        object : str
            The object's name ('' makes a new object).
        
        Returns
        -------
        int
            The primitive index.
        
        Raises
        ------
        MeshError
            Naming file and line, for a file that cannot be read.
        """
    def add_seafloor(self, z0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Add (or move) the seafloor plane (object 'seafloor').
        
        Parameters
        ----------
        z0 : float
            its height z = z0 (m)
        """
    def add_sphere(self, center: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], radius: typing.SupportsFloat | typing.SupportsIndex, object: str = '') -> int:
        """
        Add a sphere.
        
        Parameters
        ----------
        center : (x, y, z)
            its centre (m)
        radius : float
            radius (m)
        object : str
            the object's name ('' makes a new object)
        
        Returns
        -------
        int
            The primitive index.
        """
    def distance(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], threads: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float64]:
        """
        Unsigned distance (m) from each point to the nearest surface.
        
        Parameters
        ----------
        points : (N, 3) array
            Points (m).
        threads : int
            Threads (0: all cores); results do not depend on it.
        
        Returns
        -------
        (N,) array
            inf for an empty scene.
        """
    def find_object(self, name: str) -> int:
        """
        Find an object.
        
        Parameters
        ----------
        name : str
            its name
        
        Returns
        -------
        int
            Its index, or -1.
        """
    def raycast(self, origins: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], directions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], max_range: typing.SupportsFloat | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> dict[str, numpy.ndarray]:
        """
        The nearest hit of each ray within max_range.
        
        Parameters
        ----------
        origins, directions : (N, 3) array
            Ray origins (m) and directions (normalised here, non-zero).
        max_range : float
            Longest distance along a ray (m).
        threads : int
            Threads (0: all cores); results do not depend on it.
        
        Returns
        -------
        dict of arrays
            distance (N,) (inf for a miss); point (N, 3) and normal (N, 3) (NaN for a miss; normals face
            the ray); object (N,) (index into object_names, -1 for a miss); primitive (N,) (-2 for the
            seafloor).
        """
    @property
    def bounds(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (min, max) corners of the finite primitives; the seafloor extends z only
        """
    @property
    def num_primitives(self) -> int:
        """
        number of primitives
        """
    @property
    def num_triangles(self) -> int:
        """
        triangles of the meshes
        """
    @property
    def object_names(self) -> list[str]:
        """
        object names, by index
        """
    @property
    def seafloor_z(self) -> float:
        """
        the seafloor's height (m), NaN without a seafloor
        """
class SonarModel:
    """
    Forward-looking multibeam sonar (P900-90 class defaults). Keyword arguments set fields.
    """
    def __init__(self, **kwargs) -> None:
        """
        The P900-90 defaults, with fields set by name.
        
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
    def dropout_probability(self, incidence_rad: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        Probability that a return drops out.
        
        Parameters
        ----------
        incidence_rad : float
            incidence angle (rad) from 0 (head-on) to pi/2 (grazing)
        
        Returns
        -------
        float
        """
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def beams(self) -> int:
        """
        beams across the horizontal aperture, >= 1
        """
    @beams.setter
    def beams(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dropout_exponent(self) -> float:
        """
        p(theta) = normal + (grazing - normal) * (theta / 90 deg) ** exponent
        """
    @dropout_exponent.setter
    def dropout_exponent(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dropout_grazing(self) -> float:
        """
        dropout probability at grazing incidence
        """
    @dropout_grazing.setter
    def dropout_grazing(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dropout_normal(self) -> float:
        """
        dropout probability head-on
        """
    @dropout_normal.setter
    def dropout_normal(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def elevation_ambiguity(self) -> bool:
        """
        True: endpoints on the beam's centre plane (a 2-D imaging sonar)
        """
    @elevation_ambiguity.setter
    def elevation_ambiguity(self, arg0: bool) -> None:
        ...
    @property
    def elevation_rays(self) -> int:
        """
        rays per beam across the vertical aperture
        """
    @elevation_rays.setter
    def elevation_rays(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def horizontal_fov_deg(self) -> float:
        """
        total horizontal aperture (deg), (0, 360)
        """
    @horizontal_fov_deg.setter
    def horizontal_fov_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_range_m(self) -> float:
        """
        no return beyond (m)
        """
    @max_range_m.setter
    def max_range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_range_m(self) -> float:
        """
        blind zone (m)
        """
    @min_range_m.setter
    def min_range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ping_rate_hz(self) -> float:
        """
        pings per second for surveys built from a path (Hz)
        """
    @ping_rate_hz.setter
    def ping_rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_noise_sigma_m(self) -> float:
        """
        Gaussian range noise (m)
        """
    @range_noise_sigma_m.setter
    def range_noise_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rays_per_ping(self) -> int:
        """
        beams * elevation_rays
        """
    @property
    def vertical_fov_deg(self) -> float:
        """
        vertical aperture of each beam's fan (deg)
        """
    @vertical_fov_deg.setter
    def vertical_fov_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SonarScan:
    """
    A sonar survey. Array properties are read-only views (no copy).
    """
    def __repr__(self) -> str:
        ...
    @property
    def endpoints(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (pings, beams, 3) noisy hits (m); max-range points on the beam axis where hit is False
        """
    @property
    def hit(self) -> numpy.typing.NDArray[numpy.bool]:
        """
        (pings, beams) bool
        """
    @property
    def incidence(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (pings, beams) incidence angle (rad) of the true return, NaN where none
        """
    @property
    def max_range(self) -> float:
        """
        the sonar's max range (m)
        """
    @property
    def min_range(self) -> float:
        """
        the sonar's blind zone (m)
        """
    @property
    def num_beams(self) -> int:
        """
        beams per ping
        """
    @property
    def num_pings(self) -> int:
        """
        number of pings
        """
    @property
    def origins(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (pings, 3) sensor positions (m)
        """
    @property
    def poses(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (pings, 5) x, y, z, yaw, pitch (m, rad)
        """
    @property
    def rays(self) -> int:
        """
        rays cast in total
        """
    @property
    def status(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        (pings, beams) uint8 BeamStatus values
        """
    @property
    def true_points(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (pings, beams, 3) noise-free nearest return in range (m; NaN where none)
        """
class MapQuality:
    """
    Map quality against the true scene (map_quality).
    """
    def __repr__(self) -> str:
        ...
    @property
    def occupied_voxels(self) -> int:
        """
        full-resolution occupied voxels counted for precision
        """
    @property
    def precision(self) -> float:
        """
        share of occupied voxels within one voxel of a surface
        """
    @property
    def recall(self) -> float:
        """
        share of visible surface voxels the map has occupied (or next to it)
        """
    @property
    def visible_voxels(self) -> int:
        """
        full-resolution voxels holding visible surface samples
        """
class SensorModel:
    """
    OctoMap's sensor model (defaults are OctoMap's).
    """
    def __init__(self, prob_hit: typing.SupportsFloat | typing.SupportsIndex = 0.7, prob_miss: typing.SupportsFloat | typing.SupportsIndex = 0.4, clamp_min: typing.SupportsFloat | typing.SupportsIndex = 0.1192, clamp_max: typing.SupportsFloat | typing.SupportsIndex = 0.971, occupancy_threshold: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> None:
        """
        A sensor model.
        
        Parameters
        ----------
        prob_hit : float
            occupancy probability a hit updates a voxel with, (0.5, 1)
        prob_miss : float
            the same for a miss, (0, 0.5)
        clamp_min, clamp_max : float
            clamping bounds of the stored probability
        occupancy_threshold : float
            occupied above this probability
        
        Raises
        ------
        ValueError
            Naming a bad field and its range.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field and its range.
        """
    @property
    def clamp_max(self) -> float:
        """
        upper clamping bound of the stored probability
        """
    @clamp_max.setter
    def clamp_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def clamp_min(self) -> float:
        """
        lower clamping bound of the stored probability
        """
    @clamp_min.setter
    def clamp_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def occupancy_threshold(self) -> float:
        """
        occupied above this probability
        """
    @occupancy_threshold.setter
    def occupancy_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def prob_hit(self) -> float:
        """
        occupancy probability a hit updates a voxel with, (0.5, 1)
        """
    @prob_hit.setter
    def prob_hit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def prob_miss(self) -> float:
        """
        occupancy probability a miss updates a voxel with, (0, 0.5)
        """
    @prob_miss.setter
    def prob_miss(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class OccupancyMap:
    """
    OctoMap occupancy octree filled from sonar pings; .bt/.ot files readable by OctoMap's tools.
    """
    @staticmethod
    def load(path: str) -> OccupancyMap:
        """
        Read a map.
        
        Parameters
        ----------
        path : str
            a .bt or .ot file
        
        Returns
        -------
        OccupancyMap
        
        Raises
        ------
        MapFileError
            When it cannot be opened or is not an octree.
        ValueError
            For another extension.
        """
    def __copy__(self) -> OccupancyMap:
        """
        A deep copy.
        """
    def __deepcopy__(self, memo: dict) -> OccupancyMap:
        """
        A deep copy.
        
        Parameters
        ----------
        memo : dict
            copy.deepcopy's memo (not used)
        """
    @typing.overload
    def __init__(self, resolution_m: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> None:
        """
        An empty map with OctoMap's sensor model.
        
        Parameters
        ----------
        resolution_m : float
            voxel edge (m), > 0
        
        Raises
        ------
        ValueError
            For a resolution that is not positive.
        """
    @typing.overload
    def __init__(self, resolution_m: typing.SupportsFloat | typing.SupportsIndex, sensor: SensorModel) -> None:
        """
        An empty map.
        
        Parameters
        ----------
        resolution_m : float
            voxel edge (m), > 0
        sensor : SensorModel
            the sensor model of insertions and queries
        
        Raises
        ------
        ValueError
            For a resolution that is not positive.
        """
    def __repr__(self) -> str:
        ...
    def clearance(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], max_distance_m: typing.SupportsFloat | typing.SupportsIndex, bounds: tuple[typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]] | None = None, unknown_as_occupied: bool = False) -> numpy.typing.NDArray[numpy.float64]:
        """
        Distance to the nearest occupied voxel (dynamicEDT3D), voxel centre to voxel centre.
        
        Parameters
        ----------
        points : (N, 3) array
            Query points (m).
        max_distance_m : float
            Distances are clamped here (m), > 0.
        bounds : (min, max) or None
            Region of the distance transform (about 40 bytes per voxel); None: the known space.
        unknown_as_occupied : bool
            Treat unknown voxels as obstacles.
        
        Returns
        -------
        (N,) array
            m; NaN outside the bounds.
        """
    def free_voxels(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (centers (N, 3), probabilities (N,), sizes (N,)) of the free leaves (m).
        """
    def insert_ping(self, origin: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], max_range_m: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        One scan as OctoMap's insertPointCloud.
        
        Parameters
        ----------
        origin : (x, y, z)
            The sensor (m).
        points : (N, 3) array
            Endpoints (m), inserted occupied; the voxels along each ray free.
        max_range_m : float
            A point farther than this (> 0) inserts free space up to max_range_m only.
        """
    def insert_scan(self, scan: SonarScan, dropouts_as_free: bool = False, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        """
        Insert every ping of a survey, each as one insertPointCloud. Ctrl-C stops it within a
        few pings (KeyboardInterrupt; the map keeps the pings inserted so far).
        
        Parameters
        ----------
        scan : SonarScan
            Hits insert occupied endpoints, clear-water beams free space up to max range.
        dropouts_as_free : bool
            Also count dropped, too-close and beyond beams as clear water (else they insert nothing).
        threads : int
            Threads (0: all cores); results do not depend on it.
        """
    def occupied_voxels(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (centers (N, 3), probabilities (N,), sizes (N,)) of the occupied leaves (m; a pruned node is one voxel).
        """
    def probability(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        Occupancy probability of each point's voxel.
        
        Parameters
        ----------
        points : (N, 3) array
            query points (m)
        
        Returns
        -------
        (N,) array
            NaN where unknown.
        """
    def quality(self, scene: Scene, scan: SonarScan) -> tuple[float, float]:
        """
        Map quality against the true scene (map_quality's two figures).
        
        Parameters
        ----------
        scene : Scene
            the true scene
        scan : SonarScan
            the survey (its noise-free returns sample the visible surface)
        
        Returns
        -------
        (precision, recall)
            The share of occupied voxels within one voxel of a surface; the share of visible
            surface voxels with an occupied voxel among themselves and their 26 neighbours.
        """
    def save(self, path: str) -> None:
        """
        Write the map atomically (temp file + rename).
        
        Parameters
        ----------
        path : str
            .bt (free/occupied) or .ot (log-odds), by the extension
        
        Raises
        ------
        MapFileError
            On I/O errors.
        ValueError
            For another extension.
        """
    def state(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.uint8]:
        """
        State of each point's voxel.
        
        Parameters
        ----------
        points : (N, 3) array
            query points (m)
        
        Returns
        -------
        (N,) uint8 array
            VoxelState codes: 0 unknown, 1 free, 2 occupied.
        """
    @property
    def bounds(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]] | None:
        """
        mapped volume (min, max) (m) or None: voxels whose centre lies outside are dropped after each insertion
        """
    @bounds.setter
    def bounds(self, arg1: tuple[typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]] | None) -> None:
        ...
    @property
    def known_bounds(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (min, max) corners of the known space (m)
        """
    @property
    def num_free(self) -> int:
        """
        free leaves (a pruned node counts once)
        """
    @property
    def num_occupied(self) -> int:
        """
        occupied leaves (a pruned node counts once)
        """
    @property
    def resolution(self) -> float:
        """
        voxel edge (m)
        """
    @property
    def sensor_model(self) -> SensorModel:
        """
        sensor model of later insertions and of occupancy queries (files do not store it)
        """
    @sensor_model.setter
    def sensor_model(self, arg1: SensorModel) -> None:
        ...
class InspectionSpec:
    """
    An inspection target: its waypoint is where the pattern starts.
    """
    def __init__(self, name: str, position: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], required: bool = True, duration_s: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        """
        An inspection target.
        
        Parameters
        ----------
        name : str
            target and waypoint name (a PPDDL name)
        position : (x, y, z)
            where its pattern starts (m)
        required : bool
            the mission's goal needs it
        duration_s : float
            time from and back to its waypoint (s), >= 0
        """
    def __repr__(self) -> str:
        ...
    @property
    def duration_s(self) -> float:
        """
        time of the inspection (s)
        """
    @duration_s.setter
    def duration_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def name(self) -> str:
        """
        target and waypoint name (PPDDL object name)
        """
    @name.setter
    def name(self, arg0: str) -> None:
        ...
    @property
    def position(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        [x, y, z] (m)
        """
    @position.setter
    def position(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def required(self) -> bool:
        """
        the mission's goal needs it
        """
    @required.setter
    def required(self, arg0: bool) -> None:
        ...
class NamedWaypoint:
    """
    A waypoint named by the user (a known critical spot).
    """
    def __init__(self, name: str, position: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        """
        A named waypoint.
        
        Parameters
        ----------
        name : str
            a PPDDL name
        position : (x, y, z)
            m
        """
    def __repr__(self) -> str:
        ...
    @property
    def name(self) -> str:
        """
        its name (PPDDL object name)
        """
    @name.setter
    def name(self, arg0: str) -> None:
        ...
    @property
    def position(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        [x, y, z] (m)
        """
    @position.setter
    def position(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
class MissionSpec:
    """
    The fixed waypoints of a mission.
    """
    def __init__(self, start: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], goal: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"], targets: collections.abc.Sequence[InspectionSpec] = [], critical_waypoints: collections.abc.Sequence[NamedWaypoint] = []) -> None:
        """
        A mission.
        
        Parameters
        ----------
        start, goal : (x, y, z)
            where it starts and ends (m)
        targets : list of InspectionSpec
            the inspection targets
        critical_waypoints : list of NamedWaypoint
            known critical spots
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad name or value.
        """
    @property
    def critical_waypoints(self) -> list[NamedWaypoint]:
        """
        NamedWaypoint list
        """
    @critical_waypoints.setter
    def critical_waypoints(self, arg0: collections.abc.Sequence[NamedWaypoint]) -> None:
        ...
    @property
    def goal(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        [x, y, z] (m)
        """
    @goal.setter
    def goal(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def start(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        [x, y, z] (m)
        """
    @start.setter
    def start(self, arg1: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(3)"]) -> None:
        ...
    @property
    def targets(self) -> list[InspectionSpec]:
        """
        InspectionSpec list
        """
    @targets.setter
    def targets(self, arg0: collections.abc.Sequence[InspectionSpec]) -> None:
        ...
class RoadmapOptions:
    """
    How the roadmap is built (lengths m, speeds m/s); see roadmap.hpp for the model.
    """
    def __init__(self) -> None:
        """
        The defaults (a 0.4 m vehicle at 0.6 m/s cruise, 0.2 m/s slow).
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def critical_clearance_m(self) -> float:
        """
        passages narrower than this clearance (m) are critical; cruise speed from here on
        """
    @critical_clearance_m.setter
    def critical_clearance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def critical_grid_m(self) -> float:
        """
        spacing of the candidate grid (m)
        """
    @critical_grid_m.setter
    def critical_grid_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def critical_suppression_m(self) -> float:
        """
        suppression radius between critical waypoints (m; 0: critical_clearance_m)
        """
    @critical_suppression_m.setter
    def critical_suppression_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cruise_speed_mps(self) -> float:
        """
        nominal speed in open water (m/s)
        """
    @cruise_speed_mps.setter
    def cruise_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def find_critical(self) -> bool:
        """
        find critical waypoints in narrow passages
        """
    @find_critical.setter
    def find_critical(self, arg0: bool) -> None:
        ...
    @property
    def margin_m(self) -> float:
        """
        clearance required beyond the radius (m)
        """
    @margin_m.setter
    def margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_critical(self) -> int:
        """
        most automatic critical waypoints kept (0: no limit)
        """
    @max_critical.setter
    def max_critical(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_edge_length_m(self) -> float:
        """
        longest edge (m)
        """
    @max_edge_length_m.setter
    def max_edge_length_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def nav_correlation_length_m(self) -> float:
        """
        distance over which the navigation error stays correlated (m)
        """
    @nav_correlation_length_m.setter
    def nav_correlation_length_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def nav_sigma_m(self) -> float:
        """
        horizontal navigation error per axis (m)
        """
    @nav_sigma_m.setter
    def nav_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def nav_vertical_sigma_m(self) -> float:
        """
        vertical navigation error (m)
        """
    @nav_vertical_sigma_m.setter
    def nav_vertical_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_spacing_m(self) -> float:
        """
        sample spacing along edges (m; 0: half the map resolution)
        """
    @sample_spacing_m.setter
    def sample_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def slow_speed_mps(self) -> float:
        """
        nominal speed at the free-space limit (m/s)
        """
    @slow_speed_mps.setter
    def slow_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        threads for the edge checks (0: all cores)
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def unknown_hazard_length_m(self) -> float:
        """
        distance through doubtful space of risk 1 over which one hidden obstacle is met on average (m)
        """
    @unknown_hazard_length_m.setter
    def unknown_hazard_length_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def unknown_probability(self) -> float:
        """
        occupancy probability of unknown voxels under UnknownSpace.risk, [0, 1]
        """
    @unknown_probability.setter
    def unknown_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def unknown_space(self) -> UnknownSpace:
        """
        how never-observed voxels count (UnknownSpace)
        """
    @unknown_space.setter
    def unknown_space(self, arg0: UnknownSpace) -> None:
        ...
    @property
    def vehicle_radius_m(self) -> float:
        """
        radius of the sphere bounding the vehicle (m)
        """
    @vehicle_radius_m.setter
    def vehicle_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RoadmapWaypoint:
    """
    A waypoint of the roadmap.
    """
    def __repr__(self) -> str:
        ...
    @property
    def automatic(self) -> bool:
        """
        a critical waypoint found in the map
        """
    @property
    def clearance_m(self) -> float:
        """
        clearance at the position (m)
        """
    @property
    def inspection_time_s(self) -> float:
        """
        inspection: its duration (s)
        """
    @property
    def kind(self) -> WaypointKind:
        """
        its role (WaypointKind)
        """
    @property
    def name(self) -> str:
        """
        its name
        """
    @property
    def position(self) -> typing.Annotated[list[float], "FixedSize(3)"]:
        """
        [x, y, z] (m)
        """
    @property
    def required(self) -> bool:
        """
        inspection: the goal needs it
        """
class RoadmapEdge:
    """
    An undirected straight edge between waypoints a < b.
    """
    def __repr__(self) -> str:
        ...
    @property
    def a(self) -> int:
        """
        first waypoint index
        """
    @property
    def b(self) -> int:
        """
        second waypoint index (> a)
        """
    @property
    def collision_probability(self) -> float:
        """
        the combined collision model
        """
    @property
    def length_m(self) -> float:
        """
        length (m)
        """
    @property
    def map_probability(self) -> float:
        """
        the map (occupancy) term alone
        """
    @property
    def min_clearance_m(self) -> float:
        """
        smallest clearance over the samples (m)
        """
    @property
    def nav_probability(self) -> float:
        """
        the navigation term alone
        """
    @property
    def samples(self) -> int:
        """
        sample points checked
        """
    @property
    def travel_time_s(self) -> float:
        """
        travel time by the speed law (s)
        """
    @property
    def unknown_voxels(self) -> int:
        """
        never-observed voxels the vehicle sweeps
        """
class RoadmapStats:
    """
    Figures of a roadmap build.
    """
    def __repr__(self) -> str:
        ...
    @property
    def candidates(self) -> int:
        """
        grid points tested for critical waypoints
        """
    @property
    def clearance_s(self) -> float:
        """
        time of the distance field and occupancy grid (s)
        """
    @property
    def critical_s(self) -> float:
        """
        time of the critical waypoint search (s)
        """
    @property
    def edges_blocked(self) -> int:
        """
        pairs whose segment is not free
        """
    @property
    def edges_s(self) -> float:
        """
        time of the edge checks and probabilities (s)
        """
    @property
    def pairs_tested(self) -> int:
        """
        waypoint pairs within max_edge_length_m
        """
    @property
    def passage_points(self) -> int:
        """
        of those, in narrow passages (before suppression)
        """
    @property
    def resolution_m(self) -> float:
        """
        the map's resolution (m)
        """
    @property
    def warnings(self) -> list[str]:
        """
        e.g. optional targets dropped as unreachable
        """
class RoadmapAction:
    """
    A ground action of the generated model by name (roadmap.json's action table).
    """
    def __repr__(self) -> str:
        ...
    @property
    def edge(self) -> int | None:
        """
        index into Roadmap.edges (None for an inspection)
        """
    @property
    def from_(self) -> int | None:
        """
        waypoint index the move starts at (None for an inspection)
        """
    @property
    def kind(self) -> ActionKind:
        """
        move or inspect (ActionKind)
        """
    @property
    def name(self) -> str:
        """
        the PPDDL action name, as the domain writes it
        """
    @property
    def to(self) -> int | None:
        """
        waypoint index the move ends at (None for an inspection)
        """
    @property
    def waypoint(self) -> int | None:
        """
        the inspected target's waypoint index (None for a move)
        """
class Roadmap:
    """
    Waypoints and collision-free edges with clearance, travel time and collision probability.
    """
    @staticmethod
    def from_json(text: str, file: str = 'roadmap JSON') -> Roadmap:
        """
        Read roadmap.json's text.
        
        Parameters
        ----------
        text : str
            the JSON
        file : str
            its name in messages
        
        Returns
        -------
        Roadmap
        
        Raises
        ------
        ArtifactError
            A ValueError naming file and the key when it is not a roadmap.
        """
    @staticmethod
    def load(path: str) -> Roadmap:
        """
        Read roadmap.json.
        
        Parameters
        ----------
        path : str
            the file
        
        Returns
        -------
        Roadmap
        
        Raises
        ------
        ArtifactError
            A ValueError naming the file and the key when it is not a roadmap.
        FileError
            An OSError, when it cannot be read.
        """
    def __repr__(self) -> str:
        ...
    def find(self, name: str) -> int:
        """
        Find a waypoint.
        
        Parameters
        ----------
        name : str
            its name (case-insensitive)
        
        Returns
        -------
        int
            Its index into waypoints, or -1.
        """
    def find_action(self, name: str) -> int:
        """
        Find an action of the action table.
        
        Parameters
        ----------
        name : str
            its PPDDL name (case-insensitive)
        
        Returns
        -------
        int
            Its index into actions, or -1.
        """
    def save(self, path: str) -> None:
        """
        Write roadmap.json atomically.
        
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
        roadmap.json's text (docs/formats.md); ValueError for an inconsistent roadmap.
        """
    @property
    def actions(self) -> list[RoadmapAction]:
        """
        the generated model's action table (GeneratedModel.action_table()), saved in roadmap.json; a copy
        """
    @actions.setter
    def actions(self, arg0: collections.abc.Sequence[RoadmapAction]) -> None:
        ...
    @property
    def edges(self) -> list[RoadmapEdge]:
        """
        RoadmapEdge list (a copy)
        """
    @property
    def num_automatic(self) -> int:
        """
        critical waypoints found in the map
        """
    @property
    def num_critical(self) -> int:
        """
        critical waypoints (named and automatic)
        """
    @property
    def options(self) -> RoadmapOptions:
        """
        the RoadmapOptions it was built with
        """
    @property
    def stats(self) -> RoadmapStats:
        """
        figures of the build (RoadmapStats)
        """
    @property
    def waypoints(self) -> list[RoadmapWaypoint]:
        """
        RoadmapWaypoint list (a copy)
        """
class ModelOptions:
    """
    How a roadmap becomes PPDDL (costs in units of cost_unit_s seconds).
    """
    def __init__(self) -> None:
        """
        The defaults: recovery collisions, costs in minutes.
        """
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming a bad field.
        """
    @property
    def collision(self) -> CollisionOutcome:
        """
        what a collision does (CollisionOutcome)
        """
    @collision.setter
    def collision(self, arg0: CollisionOutcome) -> None:
        ...
    @property
    def cost_denominator(self) -> int:
        """
        costs are multiples of 1/this unit
        """
    @cost_denominator.setter
    def cost_denominator(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def cost_unit_s(self) -> float:
        """
        seconds per unit of total-cost (60: minutes)
        """
    @cost_unit_s.setter
    def cost_unit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def domain_name(self) -> str:
        """
        a PPDDL name
        """
    @domain_name.setter
    def domain_name(self, arg0: str) -> None:
        ...
    @property
    def inspection_success_probability(self) -> float:
        """
        per inspection attempt, (0, 1]
        """
    @inspection_success_probability.setter
    def inspection_success_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def optional_inspections(self) -> bool:
        """
        also give optional targets an inspect action
        """
    @optional_inspections.setter
    def optional_inspections(self, arg0: bool) -> None:
        ...
    @property
    def probability_denominator(self) -> int:
        """
        probabilities are multiples of 1/this
        """
    @probability_denominator.setter
    def probability_denominator(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def problem_name(self) -> str:
        """
        a PPDDL name
        """
    @problem_name.setter
    def problem_name(self, arg0: str) -> None:
        ...
    @property
    def recovery_cost_s(self) -> float:
        """
        extra time of a recovery (s)
        """
    @recovery_cost_s.setter
    def recovery_cost_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MoveAction:
    """
    One generated move action (numbers as exact rationals 'num/den').
    """
    def __repr__(self) -> str:
        ...
    @property
    def action(self) -> str:
        """
        PPDDL action name
        """
    @property
    def collision_probability(self) -> str:
        """
        the edge's collision probability, rounded
        """
    @property
    def cost(self) -> str:
        """
        travel cost (cost units)
        """
    @property
    def edge(self) -> int:
        """
        index into Roadmap.edges
        """
    @property
    def from_(self) -> int:
        """
        waypoint index it starts at
        """
    @property
    def to(self) -> int:
        """
        waypoint index it ends at
        """
class InspectAction:
    """
    One generated inspection action (numbers as exact rationals 'num/den').
    """
    def __repr__(self) -> str:
        ...
    @property
    def action(self) -> str:
        """
        PPDDL action name
        """
    @property
    def cost(self) -> str:
        """
        cost (cost units)
        """
    @property
    def required(self) -> bool:
        """
        the goal needs the inspection
        """
    @property
    def success_probability(self) -> str:
        """
        probability that one attempt succeeds
        """
    @property
    def waypoint(self) -> int:
        """
        index into Roadmap.waypoints
        """
class GeneratedModel:
    """
    A PPDDL domain and problem generated from a roadmap.
    """
    def __repr__(self) -> str:
        ...
    def action_table(self) -> list[RoadmapAction]:
        """
        Every ground action by name, in the domain's order (RoadmapAction list): what Roadmap.actions holds in the roadmap.json saved with this model.
        """
    def domain_text(self) -> str:
        """
        The domain as PPDDL text.
        """
    def problem_text(self) -> str:
        """
        The problem as PPDDL text.
        """
    def write(self, domain_path: str, problem_path: str) -> None:
        """
        Write the domain and problem files atomically.
        
        Parameters
        ----------
        domain_path, problem_path : str
            the files
        
        Raises
        ------
        FileError
            An OSError naming the file, on I/O errors.
        """
    @property
    def domain_name(self) -> str:
        """
        the domain's name
        """
    @property
    def inspections(self) -> list[InspectAction]:
        """
        InspectAction list
        """
    @property
    def moves(self) -> list[MoveAction]:
        """
        MoveAction list
        """
    @property
    def num_actions(self) -> int:
        """
        actions of the domain
        """
    @property
    def problem_name(self) -> str:
        """
        the problem's name
        """
def build_roadmap(map: OccupancyMap, mission: MissionSpec, options: RoadmapOptions = ...) -> Roadmap:
    """
    The roadmap of a mission on an occupancy map.
    
    Parameters
    ----------
    map : OccupancyMap
        The map.
    mission : MissionSpec
        Start, goal, targets and named critical waypoints.
    options : RoadmapOptions
        Vehicle, collision model, speed law and critical-waypoint search.
    
    Returns
    -------
    Roadmap
    
    Raises
    ------
    RoadmapError
        A ValueError naming (attribute waypoint) a fixed waypoint that is blocked, or the goal or a
        required target that cannot be reached.
    ValueError
        For bad options or mission.
    """
def collision_probability(clearance_m: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], spacing_m: typing.SupportsFloat | typing.SupportsIndex, two_sided: bool, unknown_q: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], options: RoadmapOptions) -> float:
    """
    The roadmap's collision model on a given clearance profile.
    
    Parameters
    ----------
    clearance_m : list of float
        Clearance c at each sample (m).
    spacing_m : float
        Distance between samples (m).
    two_sided : bool
        True: both sides of the horizontal cross-track axis at distance c (a passage); False: one (a wall).
    unknown_q : list of float
        The largest voxel risk q the vehicle's ball touches at each sample (0 for none).
    options : RoadmapOptions
        Vehicle radius, navigation error and its correlation length, hazard length.
    
    Returns
    -------
    float
        The collision probability.
    """
def generate_model(roadmap: Roadmap, options: ModelOptions = ...) -> GeneratedModel:
    """
    The PPDDL model of a roadmap: moves with collision outcomes, inspections, the goal.
    
    Parameters
    ----------
    roadmap : Roadmap
        The roadmap (with start and goal).
    options : ModelOptions
        Names, collision outcome, costs and rounding.
    
    Returns
    -------
    GeneratedModel
    
    Raises
    ------
    ValueError
        For bad options, a roadmap without start or goal, or waypoint names that collide once
        lower-cased.
    """
def map_quality(map: OccupancyMap, scene: Scene, scan: SonarScan, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> MapQuality:
    """
    Map quality against the true scene and the survey that built the map.
    
    Parameters
    ----------
    map : OccupancyMap
    scene : Scene
        The true scene.
    scan : SonarScan
        The survey (its noise-free returns sample the visible surface).
    threads : int
        Threads (0: all cores); results do not depend on it.
    
    Returns
    -------
    MapQuality
        precision, recall and the voxel counts behind them.
    """
def normal_cdf(x: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    The standard normal CDF.
    
    Parameters
    ----------
    x : float
        the argument
    
    Returns
    -------
    float
        Phi(x).
    """
def octomap_insert_baseline_s(scan: SonarScan, resolution_m: typing.SupportsFloat | typing.SupportsIndex, dropouts_as_free: bool = False) -> float:
    """
    Benchmark baseline: raw insertPointCloud calls on the clouds insert_scan builds.
    
    Parameters
    ----------
    scan : SonarScan
        the survey
    resolution_m : float
        voxel edge of the fresh octree (m)
    dropouts_as_free : bool
        as for insert_scan
    
    Returns
    -------
    float
        Seconds spent in the calls.
    """
def sonar_survey(scene: Scene, sonar: SonarModel, poses: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], seed: typing.SupportsInt | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> SonarScan:
    """
    Ping from each pose (Ctrl-C stops it within a few pings: KeyboardInterrupt).
    
    Parameters
    ----------
    scene : Scene
        The true scene.
    sonar : SonarModel
        The sonar.
    poses : (N, 5) array
        x, y, z, yaw, pitch (m, rad; positive pitch looks down).
    seed : int
        Noise and dropouts of ping i come from (seed, i) only.
    threads : int
        Threads (0: all cores); results do not depend on it.
    
    Returns
    -------
    SonarScan
    """
def survey_poses(path: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], speed_mps: typing.SupportsFloat | typing.SupportsIndex, ping_rate_hz: typing.SupportsFloat | typing.SupportsIndex, pitch_rad: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> numpy.typing.NDArray[numpy.float64]:
    """
    Poses every speed_mps / ping_rate_hz metres along a polyline, heading along the path.
    
    Parameters
    ----------
    path : (N, 3) array
        The polyline (m).
    speed_mps : float
        Survey speed (m/s).
    ping_rate_hz : float
        Pings per second (Hz).
    pitch_rad : float
        Pitch of every pose (rad; positive looks down).
    
    Returns
    -------
    (M, 5) array
        x, y, z, yaw, pitch.
    """
