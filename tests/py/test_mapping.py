"""The Python surface of riskplan::mapping: array shapes and dtypes, views, the GIL released
during surveys, save/load through tmp_path, and errors raised as Python exceptions. The
geometry and map semantics themselves are tested in C++ (tests/cpp/mapping)."""

import math
import threading

import numpy as np
import pytest

from riskplan import _core as core


@pytest.fixture()
def scene():
    s = core.mapping.Scene()
    for x in (-2.0, 2.0):
        for y in (-2.0, 2.0):
            s.add_cylinder((20 + x, y, -4), 1.0, 8.0, object="quad_tank")
    s.add_box((30, 15, -5), (4, 3, 3), yaw_rad=0.4, object="platform")
    s.add_sphere((10, -12, -6), 2.0)
    s.add_capsule((35, -10, -7), (45, -5, -7), 1.5, object="pipe")
    s.add_seafloor(-8)
    return s


@pytest.fixture()
def poses():
    path = np.array([[0.0, -12, -2], [40, -12, -2], [40, 12, -2]])
    return core.mapping.survey_poses(path, speed_mps=2.0, ping_rate_hz=2.0, pitch_rad=math.radians(15))


def test_scene_raycast_and_distance(scene):
    assert scene.object_names == ["quad_tank", "platform", "sphere_5", "pipe", "seafloor"]
    assert scene.num_primitives == 7
    o = np.array([[0.0, 2, -4], [0, 0, 0], [0, 0, 0]])
    d = np.array([[1.0, 0, 0], [0, 0, -2], [0, 0, 1]])  # directions are normalised
    r = scene.raycast(o, d, max_range=100.0)
    assert set(r) == {"distance", "point", "normal", "object", "primitive"}
    assert r["distance"].shape == (3,) and r["point"].shape == (3, 3) and r["normal"].shape == (3, 3)
    assert r["object"].dtype == np.int32
    np.testing.assert_allclose(r["distance"][:2], [17.0, 8.0])
    assert math.isinf(r["distance"][2]) and r["object"][2] == -1 and np.isnan(r["point"][2]).all()
    assert scene.object_names[r["object"][0]] == "quad_tank"
    assert r["primitive"][1] == -2  # the seafloor
    np.testing.assert_allclose(r["normal"][1], [0, 0, 1])
    np.testing.assert_allclose(scene.distance(np.array([[0.0, 0, 0], [20, 2, -4]])), [8.0, 1.0])
    lo, hi = scene.bounds
    assert lo.shape == (3,) and lo[2] == -8.5  # the pipe dips below the seafloor
    # Lists and other dtypes are accepted and converted.
    assert scene.distance([[0, 0, 0]]).shape == (1,)
    assert scene.distance(np.zeros((2, 3), dtype=np.float32)).shape == (2,)


def test_mesh_from_file(tmp_path):
    obj = tmp_path / "tri.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    s = core.mapping.Scene()
    s.add_mesh(str(obj), pose=(10, 0, 0, math.pi / 2), scale=2.0, object="panel")
    assert s.num_triangles == 1
    r = s.raycast([[9.5, 0.5, 5]], [[0, 0, -1]], 10.0)  # the yawed triangle spans x in [8, 10], y in [0, 2]
    assert r["distance"][0] == pytest.approx(5.0)
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0\n")
    with pytest.raises(core.mapping.MeshError) as e:
        s.add_mesh(str(bad))
    assert isinstance(e.value, ValueError)
    assert e.value.file == str(bad) and e.value.line == 2
    assert f"{bad}:2:" in str(e.value)


def test_sonar_model_fields_and_validation():
    s = core.mapping.SonarModel()
    assert (s.horizontal_fov_deg, s.vertical_fov_deg, s.beams) == (90.0, 20.0, 512)
    assert s.max_range_m == 60.0 and s.range_noise_sigma_m == pytest.approx(0.027)
    t = core.mapping.SonarModel(beams=64, max_range_m=30.0, elevation_ambiguity=True)
    assert t.beams == 64 and t.max_range_m == 30.0 and t.elevation_ambiguity
    assert t.rays_per_ping == 64 * t.elevation_rays
    with pytest.raises(TypeError):
        core.mapping.SonarModel(no_such_field=1)
    t.max_range_m = 0.5
    with pytest.raises(ValueError, match="SonarModel.max_range_m"):
        t.validate()


def test_survey_shapes_views_and_determinism(scene, poses):
    assert poses.shape == (65, 5)
    sonar = core.mapping.SonarModel(beams=128)
    scan = core.mapping.sonar_survey(scene, sonar, poses, seed=5, threads=1)
    assert (scan.num_pings, scan.num_beams) == (65, 128)
    assert scan.rays == 65 * 128 * sonar.elevation_rays
    assert scan.origins.shape == (65, 3)
    assert scan.endpoints.shape == (65, 128, 3) and scan.true_points.shape == (65, 128, 3)
    assert scan.hit.shape == (65, 128) and scan.hit.dtype == np.bool_
    assert scan.status.dtype == np.uint8
    assert 0.2 < scan.hit.mean() < 1.0
    np.testing.assert_array_equal(scan.hit, scan.status == int(core.mapping.BeamStatus.hit))
    assert not scan.endpoints.flags.writeable
    with pytest.raises(ValueError):
        scan.endpoints[0, 0, 0] = 1.0
    again = core.mapping.sonar_survey(scene, sonar, poses, seed=5, threads=2)
    np.testing.assert_array_equal(again.endpoints, scan.endpoints)
    other = core.mapping.sonar_survey(scene, sonar, poses, seed=6, threads=2)
    assert not np.array_equal(other.endpoints, scan.endpoints)
    with pytest.raises(ValueError, match=r"poses: expected an \(N, 5\) array"):
        core.mapping.sonar_survey(scene, sonar, poses[:, :3], seed=1)


def test_survey_releases_the_gil(scene):
    poses = np.zeros((800, 5))
    poses[:, 0] = np.linspace(0, 40, 800)
    poses[:, 1] = -12
    poses[:, 4] = 0.3
    done = threading.Event()
    result = {}

    def run():
        result["scan"] = core.mapping.sonar_survey(scene, core.mapping.SonarModel(), poses, seed=1, threads=1)
        done.set()

    worker = threading.Thread(target=run)
    worker.start()
    spins = 0
    while not done.is_set():
        spins += 1
    worker.join()
    assert result["scan"].num_pings == 800
    # With the GIL held for the whole survey this loop would hardly run at all.
    assert spins > 10_000


def test_occupancy_map_roundtrip_and_queries(scene, poses, tmp_path):
    scan = core.mapping.sonar_survey(scene, core.mapping.SonarModel(beams=128), poses, seed=2)
    m = core.mapping.OccupancyMap(resolution_m=0.5)
    assert m.resolution == 0.5 and m.num_occupied == 0
    m.insert_scan(scan)
    assert m.num_occupied > 100 and m.num_free > m.num_occupied
    centers, probs, sizes = m.occupied_voxels()
    assert centers.shape == (m.num_occupied, 3) and probs.shape == sizes.shape == (m.num_occupied,)
    assert (probs > 0.5).all() and (sizes >= 0.5).all()
    fc, fp, fs = m.free_voxels()
    assert fc.shape[0] == m.num_free and (fp <= 0.5).all()
    np.testing.assert_allclose(m.probability(centers[:5]), probs[:5])
    states = m.state(np.vstack([centers[:1], fc[:1], [[500.0, 500, 500]]]))
    assert states.tolist() == [int(core.mapping.VoxelState.occupied), int(core.mapping.VoxelState.free), int(core.mapping.VoxelState.unknown)]
    assert np.isnan(m.probability([[500.0, 500, 500]])[0])
    c = m.clearance(np.vstack([centers[:1], [[1000.0, 0, 0]]]), max_distance_m=4.0)
    assert c[0] == 0.0 and np.isnan(c[1])
    c = m.clearance([[10.0, -12, -2]], 4.0, bounds=((0, -20, -9), (45, 20, 0)))
    assert 0.0 < c[0] <= 4.0
    precision, recall = m.quality(scene, scan)
    assert precision > 0.9 and recall > 0.9
    q = core.mapping.map_quality(m, scene, scan)
    assert q.precision == precision and q.visible_voxels > 0
    for name in ("map.bt", "map.ot"):
        path = tmp_path / name
        m.save(str(path))
        back = core.mapping.OccupancyMap.load(str(path))
        assert back.num_occupied > 0
        np.testing.assert_array_equal(back.state(centers), m.state(centers))
    # The point-cloud entry point with OctoMap's max-range rule.
    p = core.mapping.OccupancyMap(0.5)
    p.insert_ping((0.25, 0.25, 0.25), np.array([[10.25, 0.25, 0.25], [0.25, 10.25, 0.25]]), max_range_m=5.0)
    assert p.num_occupied == 0 and p.num_free > 0


def test_map_errors(tmp_path):
    m = core.mapping.OccupancyMap()
    with pytest.raises(core.mapping.MapFileError) as e:
        core.mapping.OccupancyMap.load(str(tmp_path / "missing.bt"))
    assert isinstance(e.value, OSError) and e.value.path == str(tmp_path / "missing.bt")
    (tmp_path / "junk.ot").write_text("not a map\n")
    with pytest.raises(OSError, match="not an OctoMap .ot file"):
        core.mapping.OccupancyMap.load(str(tmp_path / "junk.ot"))
    with pytest.raises(ValueError, match="extension"):
        m.save(str(tmp_path / "map.png"))
    with pytest.raises(OSError):
        m.save(str(tmp_path / "no" / "dir" / "map.bt"))
    with pytest.raises(ValueError):
        core.mapping.OccupancyMap(resolution_m=0.0)
    with pytest.raises(ValueError, match=r"points: expected an \(N, 3\) array"):
        m.probability(np.zeros((4, 2)))
    with pytest.raises(ValueError):
        m.clearance([[0.0, 0, 0]], max_distance_m=-1.0)
