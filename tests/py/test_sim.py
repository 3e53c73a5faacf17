"""riskplan.sim from Python: a run and a Monte Carlo experiment on a small scene, NumPy columns
that match the runs, results independent of the thread count, histories as read-only arrays,
progress reports, a callback's exception stopping the pool, and configuration errors naming the
field."""

import json

import numpy as np
import pytest

import riskplan.mapping as mapping
import riskplan.sim as sim
from riskplan.motion import Trajectory


def straight(length=6.0, speed=0.5, z=-10.0, rate=10.0):
    """A constant-speed line along x (no acceleration phase), as the trajectory JSON gives it."""
    n = int(round(length / speed * rate)) + 1
    t = [i / rate for i in range(n)]
    doc = {"format": "riskplan.trajectory", "version": 1, "plan_id": "L", "sample_rate_hz": rate, "length_m": length,
           "duration_s": t[-1], "min_clearance_m": None, "actions": ["move-a-b"], "t": t,
           "position": [[speed * x, 0.0, z] for x in t], "velocity": [[speed, 0.0, 0.0]] * n, "heading": [0.0] * n,
           "action": [0] * n}
    return Trajectory.from_json(json.dumps(doc))


@pytest.fixture(scope="module")
def field():
    scene = mapping.Scene()
    scene.add_cylinder((3.0, 0.9, -10.0), 0.3, 4.0, object="post")
    scene.add_seafloor(-20.0)
    config = sim.SimConfig()
    config.perturbations = [sim.Perturbation(object="post", radius_m=0.6, height_m=0.5)]
    config.current.sigma_mps = 0.03
    return sim.Simulator(scene, config)


def test_monte_carlo_columns_match_the_runs_and_do_not_depend_on_threads(field):
    tr = straight()
    one = field.monte_carlo(tr, runs=6, seed=3, threads=1, history_runs=[2])
    two = field.monte_carlo(tr, runs=6, seed=3, threads=2, history_runs=[2])
    assert len(one) == len(two) == 6 and two.threads == 2
    for name in ("exec_time_s", "min_clearance_m", "energy_j", "distance_m", "rms_tracking_error_m",
                 "max_tracking_error_m", "final_nav_error_m", "contacts", "near_misses"):
        a, b = getattr(one, name), getattr(two, name)
        assert a.shape == (6,) and np.array_equal(a, b), name
        assert np.array_equal(a, [getattr(r, name) for r in one.runs]), name
    assert list(one.outcome) == [r.outcome for r in one.runs]
    assert set(one.outcome) <= {"completed", "collision"}
    assert np.array_equal(one.collided, one.contacts > 0)
    assert any(r.near_misses for r in one.runs)  # the post is within the warning distance
    assert one.simulated_s == pytest.approx(one.exec_time_s.sum())
    assert repr(one).startswith("<MonteCarloResult runs=6 completed=")
    single = field.run(tr, seed=3, run_index=4)
    assert single.exec_time_s == one.runs[4].exec_time_s and single.min_clearance_m == one.runs[4].min_clearance_m
    h = one.histories[0]
    assert h.run == 2 and len(h) == h.position_m.shape[0] == h.thrust_n.shape[0] and h.thrust_n.shape[1] == 8
    assert not h.position_m.flags.writeable
    assert np.array_equal(h.position_m, two.histories[0].position_m)
    assert h.t_s[-1] == one.runs[2].exec_time_s


def test_run_with_history_and_the_monitor_distance(field):
    r, h = field.run_with_history(straight(), seed=1, run_index=0)
    assert r.outcome in ("completed", "collision") and repr(r).startswith(f"<RunResult run=0 outcome={r.outcome} ")
    i = int(np.argmin(h.clearance_m))
    d = field.distances(tuple(h.position_m[i]), tuple(h.attitude_rad[i]), r.offsets)
    assert min(d) == pytest.approx(h.clearance_m[i], abs=1e-9)
    assert field.object_names == ["post", "seafloor"]


def test_progress_and_a_raising_callback():
    scene = mapping.Scene()
    simulator = sim.Simulator(scene)
    seen = []
    result = simulator.monte_carlo(straight(), runs=3, seed=1, threads=2, progress=lambda d, t: seen.append((d, t)))
    assert seen and seen[-1] == (3, 3) and len(result) == 3

    def interrupt(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        simulator.monte_carlo(straight(length=30.0), runs=40, seed=1, threads=1, progress=interrupt)


def test_thruster_model_allocates_within_saturation():
    t = sim.ThrusterModel()
    f, scale = t.allocate((20.0, 5.0, -10.0, 0.0, 0.5, 1.0))
    assert scale == 1.0 and np.allclose(t.wrench(list(f)), (20.0, 5.0, -10.0, 0.0, 0.5, 1.0))
    f, scale = t.allocate((500.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    assert scale < 1.0 and np.abs(f).max() == pytest.approx(t.max_thrust_n)
    assert t.command(t.thrust(0.5)) == pytest.approx(0.5)


def test_configuration_errors_name_the_field():
    scene = mapping.Scene()
    scene.add_sphere((0.0, 0.0, 0.0), 1.0, object="rock")
    config = sim.SimConfig()
    config.perturbations = [sim.Perturbation(object="tank")]
    with pytest.raises(ValueError, match=r"SimConfig.perturbations\[0\].object: no object 'tank'.*rock"):
        sim.Simulator(scene, config)
    config = sim.SimConfig()
    config.options.step_s = -1.0
    with pytest.raises(ValueError, match=r"SimConfig.options: SimOptions.step_s"):
        sim.Simulator(scene, config)
    with pytest.raises(TypeError, match="unexpected keyword argument 'mass'"):
        sim.VehicleParams(mass=3.0)
