#!/usr/bin/env python3
"""The pybullet baseline of the simulation benchmark (issue 15): the loop a researcher would
otherwise write.

    .venv/bin/python benchmarks/sim_pybullet.py TRAJECTORY.json [--scenario FILE] [--no-monitor] [--json]

One run of a refined trajectory (the JSON that ``riskplan refine`` writes) in pybullet (PyPI 3.2.7,
``pip install riskplan[bench]``), stepped from Python at a fixed step (0.01 s):

- the vehicle (BlueROV2 Heavy by default, data/tank-field/README.md) is one rigid box (its hull)
  with gravity off in Bullet; every force is applied from Python at every step: weight at the
  centre of gravity, buoyancy at the centre of buoyancy, linear + quadratic damping on the
  velocity relative to the water (a constant current), the added-mass terms below, and the
  controller's body wrench;
- added mass is folded into the rigid body as riskplan::sim does it (cpp/sim/.../simulator.hpp):
  Bullet's mass is m_b = m + mean(X_u', Y_v', Z_w') and its inertia I + diag(K_p', M_q', N_r')
  (Bullet's gyroscopic term gives w x ((I + I_A) w)); each body-axis component i of the applied
  force is scaled by m_b / (m + m_A,i), with M_A (w x v_r) - w x (M_A v_r) added to it, so that
  each axis accelerates as m + m_A,i predicts (Bullet has one scalar mass); the Munk moment
  (M_A v_r) x v_r is applied as a torque. No acceleration is estimated, so this is stable at any
  step, unlike an explicit added-mass force on a light vehicle;
- the controller is a PD tracker in the world frame with velocity and acceleration feed-forward
  (and feed-forward of the reference's damping and of the net buoyancy), a heading PD and roll /
  pitch stabilization, saturated per body axis at what the eight T200s can give;
- the scene's structures (riskplan.scenario.scene_spec: boxes, cylinders, spheres, capsules) are
  static pybullet bodies, one compound body per scene object, and the seafloor a plane;
- monitoring: ``getClosestPoints`` between the hull and every object at every step (no culling),
  giving the minimum clearance, near misses (below the warning distance) and contacts.

The run ends when the trajectory's end time has passed and the vehicle is within the goal
tolerance of its last point, or at the timeout (2 x duration + 60 s, as SimOptions' defaults).
"""

from __future__ import annotations

import argparse
import json
import math
import pathlib
import sys
import time
from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]


@dataclass
class Vehicle:
    """Rigid-body and hydrodynamic parameters (SI; body frame x forward, y left, z up)."""

    mass_kg: float = 13.5
    displaced_volume_m3: float = 0.0134
    center_of_buoyancy_m: Tuple[float, float, float] = (0.0, 0.0, 0.01)
    inertia_kgm2: Tuple[float, float, float] = (0.26, 0.23, 0.37)
    added_mass: Tuple[float, ...] = (6.36, 7.12, 18.68, 0.189, 0.135, 0.222)
    linear_damping: Tuple[float, ...] = (13.7, 0.0, 33.0, 0.0, 0.8, 0.0)
    quadratic_damping: Tuple[float, ...] = (141.0, 217.0, 190.0, 1.19, 0.47, 1.5)
    hull_size_m: Tuple[float, float, float] = (0.457, 0.575, 0.254)
    # Body wrench limits of the 8 T200s (about 30.4 N each): 4 vectored horizontal at 45 deg give
    # 4 x 30.4 x cos 45 = 86 N in surge and sway, the 4 vertical 4 x 30.4 = 122 N in heave; the
    # torques take the thrusters' lever arms (about 0.2 m horizontally, 0.22 m for roll / pitch).
    max_force_n: Tuple[float, float, float] = (86.0, 86.0, 122.0)
    max_torque_nm: Tuple[float, float, float] = (26.0, 26.0, 24.0)

    @classmethod
    def from_params(cls, vp) -> "Vehicle":
        """From an object with riskplan.sim.VehicleParams' field names (the C++ defaults)."""
        v = cls()
        for name in ("mass_kg", "displaced_volume_m3", "center_of_buoyancy_m", "inertia_kgm2", "added_mass",
                     "linear_damping", "quadratic_damping", "hull_size_m"):
            if hasattr(vp, name):
                val = getattr(vp, name)
                setattr(v, name, float(val) if np.ndim(val) == 0 else tuple(float(x) for x in np.ravel(val)))
        return v


@dataclass
class Gains:
    """PD gains of the baseline's tracker (world-frame position, heading, roll and pitch)."""

    position_kp: Tuple[float, float, float] = (40.0, 40.0, 60.0)  # N/m
    position_kd: Tuple[float, float, float] = (50.0, 50.0, 70.0)  # N s/m
    yaw_kp: float = 12.0  # N m/rad
    yaw_kd: float = 6.0  # N m s/rad
    tilt_kp: float = 15.0  # N m/rad (roll and pitch)
    tilt_kd: float = 4.0  # N m s/rad


@dataclass
class Reference:
    """A refined trajectory: samples at a fixed rate (t, position, velocity, heading), plus the
    acceleration and yaw rate derived from them by finite differences."""

    t: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    heading: np.ndarray
    plan_id: str = ""
    acceleration: np.ndarray = field(init=False)
    yaw_rate: np.ndarray = field(init=False)

    def __post_init__(self):
        self.t = np.asarray(self.t, float)
        self.position = np.asarray(self.position, float).reshape(-1, 3)
        self.velocity = np.asarray(self.velocity, float).reshape(-1, 3)
        self.heading = np.unwrap(np.asarray(self.heading, float))
        n = len(self.t)
        if n < 2 or any(len(a) != n for a in (self.position, self.velocity, self.heading)):
            raise ValueError(f"trajectory {self.plan_id!r}: expected at least 2 samples and equally long "
                             f"t/position/velocity/heading, got {n}/{len(self.position)}/{len(self.velocity)}/{len(self.heading)}")
        self.acceleration = np.gradient(self.velocity, self.t, axis=0)
        self.yaw_rate = np.gradient(self.heading, self.t)

    @classmethod
    def load(cls, path) -> "Reference":
        """From a trajectory JSON file (docs/formats.md, format riskplan.trajectory)."""
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        if doc.get("format") != "riskplan.trajectory":
            raise ValueError(f"{path}: format {doc.get('format')!r} is not 'riskplan.trajectory'")
        for key in ("t", "position", "velocity", "heading"):
            if key not in doc:
                raise ValueError(f"{path}: missing key {key!r}")
        return cls(doc["t"], doc["position"], doc["velocity"], doc["heading"], plan_id=str(doc.get("plan_id", "")))

    @classmethod
    def from_trajectory(cls, tr) -> "Reference":
        """From a riskplan.motion.Trajectory (the object ``refine`` returns)."""
        return cls(np.array(tr.t), np.array(tr.position), np.array(tr.velocity), np.array(tr.heading), plan_id=tr.plan_id)

    @property
    def duration_s(self) -> float:
        return float(self.t[-1])

    def sample(self, t: float):
        """Position, velocity, acceleration, heading and yaw rate at time t (linear interpolation,
        held at the ends)."""
        tt = self.t
        if t >= tt[-1]:
            i, w = len(tt) - 2, 1.0
        else:
            i = max(0, int(np.searchsorted(tt, t, side="right")) - 1)
            w = (t - tt[i]) / (tt[i + 1] - tt[i])
        lerp = lambda a: a[i] + w * (a[i + 1] - a[i])  # noqa: E731
        return lerp(self.position), lerp(self.velocity), lerp(self.acceleration), lerp(self.heading), lerp(self.yaw_rate)


def _quat_z_to(axis: Sequence[float]) -> Tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) turning +z onto the unit vector ``axis`` (pybullet's cylinders
    and capsules lie along their local z)."""
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    c = float(a[2])
    if c > 1.0 - 1e-12:
        return (0.0, 0.0, 0.0, 1.0)
    if c < -1.0 + 1e-12:
        return (1.0, 0.0, 0.0, 0.0)
    k = np.cross((0.0, 0.0, 1.0), a)
    k = k / np.linalg.norm(k)
    half = math.acos(c) / 2
    s = math.sin(half)
    return (float(k[0] * s), float(k[1] * s), float(k[2] * s), math.cos(half))


def _cross(a, b) -> np.ndarray:
    """a x b for 3-vectors (np.cross costs some 20 us a call, more than a Bullet step here)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _quat_yaw(yaw: float) -> Tuple[float, float, float, float]:
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def build_world(p, client: int, primitives, seafloor_z: Optional[float]) -> List[Tuple[str, int]]:
    """Static pybullet bodies for the scene: one compound body per scene object (at the origin,
    its primitives as children at their world poses) and the seafloor plane. Returns
    (object name, body id) pairs, the seafloor as "seafloor"."""
    groups: Dict[str, list] = {}
    for q in primitives:
        groups.setdefault(q.object, []).append(q)
    bodies = []
    for name, prims in groups.items():
        types, radii, halves, lengths, positions, orientations = [], [], [], [], [], []
        for q in prims:
            r, h, ln, orn = 0.0, (0.0, 0.0, 0.0), 0.0, _quat_yaw(q.yaw)
            if q.kind == "box":
                kind, h = p.GEOM_BOX, tuple(q.half_extents)
            elif q.kind == "cylinder":
                kind, r, ln, orn = p.GEOM_CYLINDER, q.radius, q.height, _quat_z_to(q.axis)
            elif q.kind == "sphere":
                kind, r = p.GEOM_SPHERE, q.radius
            elif q.kind == "capsule":
                kind, r, orn = p.GEOM_CAPSULE, q.radius, _quat_z_to(np.subtract(q.p1, q.p0))
                ln = float(np.linalg.norm(np.subtract(q.p1, q.p0)))
            else:
                raise ValueError(f"pybullet baseline: object {name!r} part {q.part!r}: primitive kind {q.kind!r} "
                                 "is not modelled (expected box, cylinder, sphere or capsule)")
            types.append(kind)
            radii.append(r)
            halves.append(h)
            lengths.append(ln)
            positions.append(tuple(q.center))
            orientations.append(orn)
        shape = p.createCollisionShapeArray(shapeTypes=types, radii=radii, halfExtents=halves, lengths=lengths,
                                            collisionFramePositions=positions,
                                            collisionFrameOrientations=orientations, physicsClientId=client)
        bodies.append((name, p.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=shape, physicsClientId=client)))
    if seafloor_z is not None:
        plane = p.createCollisionShape(p.GEOM_PLANE, planeNormal=(0.0, 0.0, 1.0), physicsClientId=client)
        bodies.append(("seafloor", p.createMultiBody(baseMass=0.0, baseCollisionShapeIndex=plane,
                                                     basePosition=(0.0, 0.0, seafloor_z), physicsClientId=client)))
    return bodies


@dataclass
class RunResult:
    plan_id: str
    outcome: str  # "completed" or "timeout"
    steps: int
    simulated_s: float
    wall_s: float
    exec_time_s: float
    min_clearance_m: float
    min_clearance_object: str
    near_misses: int
    contacts: int
    rms_tracking_error_m: float
    max_tracking_error_m: float
    monitored: bool
    final_position_m: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    final_velocity_mps: Tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def real_time_factor(self) -> float:
        return self.simulated_s / self.wall_s if self.wall_s > 0 else math.inf


def fly(ref: Reference, primitives, seafloor_z: Optional[float], *, monitor: bool = True, step_s: float = 0.01,
        vehicle: Optional[Vehicle] = None, gains: Optional[Gains] = None,
        current_mps: Sequence[float] = (0.0, 0.0, 0.0), warning_distance_m: float = 1.0,
        monitor_range_m: float = 1000.0, goal_tolerance_m: float = 0.5, timeout_factor: float = 2.0,
        timeout_margin_s: float = 60.0, water_density: float = 1025.0, gravity: float = 9.81,
        controlled: bool = True) -> RunResult:
    """Fly ``ref`` once in a fresh pybullet world (DIRECT mode); the wall time covers the stepping
    loop only (not building the world). ``monitor_range_m`` is getClosestPoints' search distance:
    every object within it reports its distance at every step. ``controlled`` false leaves the
    vehicle passive (no wrench: a check of the physics against closed forms)."""
    import pybullet as p

    veh = vehicle or Vehicle()
    g = gains or Gains()
    client = p.connect(p.DIRECT)
    try:
        p.setGravity(0.0, 0.0, 0.0, physicsClientId=client)
        p.setTimeStep(step_s, physicsClientId=client)
        bodies = build_world(p, client, primitives, seafloor_z)
        m = veh.mass_kg
        ma = np.asarray(veh.added_mass, float)
        m_rigid = m + float(np.mean(ma[:3]))
        force_scale = m_rigid / (m + ma[:3])
        hull = p.createCollisionShape(p.GEOM_BOX, halfExtents=[s / 2 for s in veh.hull_size_m], physicsClientId=client)
        p0, _, _, psi0, _ = ref.sample(0.0)
        auv = p.createMultiBody(baseMass=m_rigid, baseCollisionShapeIndex=hull, basePosition=p0.tolist(),
                                baseOrientation=_quat_yaw(psi0), physicsClientId=client)
        p.changeDynamics(auv, -1, localInertiaDiagonal=[veh.inertia_kgm2[i] + ma[3 + i] for i in range(3)],
                         linearDamping=0.0, angularDamping=0.0, physicsClientId=client)

        weight = m * gravity
        buoyancy = water_density * gravity * veh.displaced_volume_m3
        r_cb = np.asarray(veh.center_of_buoyancy_m, float)
        d_lin = np.asarray(veh.linear_damping, float)
        d_quad = np.asarray(veh.quadratic_damping, float)
        a_lin = ma[:3]
        m_eff = m + a_lin  # per body axis
        kp, kd = np.asarray(g.position_kp), np.asarray(g.position_kd)
        fmax, tmax = np.asarray(veh.max_force_n), np.asarray(veh.max_torque_nm)
        current = np.asarray(current_mps, float)
        up = np.array([0.0, 0.0, 1.0])
        goal = ref.position[-1]
        timeout = timeout_factor * ref.duration_s + timeout_margin_s

        min_clear, min_obj = math.inf, ""
        near = contacts = 0
        in_near = {name: False for name, _ in bodies}
        in_contact = {name: False for name, _ in bodies}
        err_sq_sum, err_max = 0.0, 0.0
        outcome, steps, t = "timeout", 0, 0.0

        wall0 = time.perf_counter()
        while t < timeout:
            pos, orn = p.getBasePositionAndOrientation(auv, physicsClientId=client)
            lin, ang = p.getBaseVelocity(auv, physicsClientId=client)
            pos, lin, ang = np.asarray(pos), np.asarray(lin), np.asarray(ang)
            R = np.asarray(p.getMatrixFromQuaternion(orn)).reshape(3, 3)  # body -> world
            roll, pitch, yaw = p.getEulerFromQuaternion(orn)

            pr, vr, ar, psir, rr = ref.sample(t)
            err = pr - pos
            e = float(np.linalg.norm(err))
            err_sq_sum += e * e
            err_max = max(err_max, e)
            if t >= ref.duration_s and float(np.linalg.norm(goal - pos)) <= goal_tolerance_m:
                outcome = "completed"
                break

            # Hydrodynamics in the body frame, on the velocity relative to the water.
            nu1 = R.T @ (lin - current)
            nu2 = R.T @ ang
            # Added Coriolis as the scaled force needs it (module doc); the Munk moment as a torque.
            f_hydro = (-(d_lin[:3] + d_quad[:3] * np.abs(nu1)) * nu1
                       + a_lin * _cross(nu2, nu1) - _cross(nu2, a_lin * nu1))
            t_hydro = -(d_lin[3:] + d_quad[3:] * np.abs(nu2)) * nu2 + _cross(a_lin * nu1, nu1)
            f_rest = R.T @ ((buoyancy - weight) * up)
            t_rest = _cross(r_cb, R.T @ (buoyancy * up))

            # Controller: world-frame PD with feed-forward, then into the body frame and saturated.
            vr_b = R.T @ (vr - current)
            ff = m_eff * (R.T @ ar) + (d_lin[:3] + d_quad[:3] * np.abs(vr_b)) * vr_b - f_rest
            f_cmd = np.clip(ff + R.T @ (kp * err + kd * (vr - lin)), -fmax, fmax)
            yaw_err = (psir - yaw + math.pi) % (2 * math.pi) - math.pi
            t_cmd = np.clip(np.array([-g.tilt_kp * roll - g.tilt_kd * nu2[0],
                                      -g.tilt_kp * pitch - g.tilt_kd * nu2[1],
                                      g.yaw_kp * yaw_err + g.yaw_kd * (rr - nu2[2])]), -tmax, tmax)

            if not controlled:
                f_cmd, t_cmd = 0.0, 0.0
            f_world = R @ ((f_hydro + f_rest + f_cmd) * force_scale)
            t_world = R @ (t_hydro + t_rest + t_cmd)
            p.applyExternalForce(auv, -1, f_world.tolist(), pos.tolist(), p.WORLD_FRAME, physicsClientId=client)
            p.applyExternalTorque(auv, -1, t_world.tolist(), p.WORLD_FRAME, physicsClientId=client)
            p.stepSimulation(physicsClientId=client)
            steps += 1
            t = steps * step_s

            if monitor:
                for name, body in bodies:
                    pts = p.getClosestPoints(auv, body, monitor_range_m, physicsClientId=client)
                    if not pts:
                        continue
                    d = min(c[8] for c in pts)
                    if d < min_clear:
                        min_clear, min_obj = d, name
                    # Episodes per object, as riskplan counts them: a contact lies inside a near miss.
                    hit, close = d <= 0.0, d < warning_distance_m
                    contacts += hit and not in_contact[name]
                    near += close and not in_near[name]
                    in_contact[name], in_near[name] = hit, close
        wall = time.perf_counter() - wall0
        pos, _ = p.getBasePositionAndOrientation(auv, physicsClientId=client)
        lin, _ = p.getBaseVelocity(auv, physicsClientId=client)
        return RunResult(ref.plan_id, outcome, steps, steps * step_s, wall, t, min_clear, min_obj, near, contacts,
                         math.sqrt(err_sq_sum / max(1, steps)), err_max, monitor, tuple(pos), tuple(lin))
    finally:
        p.disconnect(physicsClientId=client)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectory", help="a trajectory JSON (riskplan refine's trajectories/<id>.json)")
    ap.add_argument("--scenario", default=str(REPO / "scenarios" / "tank_field.yaml"),
                    help="the scenario whose scene is flown (default: scenarios/tank_field.yaml)")
    ap.add_argument("--no-monitor", action="store_true", help="no getClosestPoints queries")
    ap.add_argument("--step", type=float, default=0.01, help="fixed step (s)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    from riskplan import scenario

    s = scenario.load(a.scenario)
    ref = Reference.load(a.trajectory)
    r = fly(ref, scenario.scene_spec(s), s.scene.seafloor_z, monitor=not a.no_monitor, step_s=a.step)
    doc = {**r.__dict__, "real_time_factor": r.real_time_factor}
    if a.json:
        sys.stdout.write(json.dumps(doc) + "\n")
    else:
        print(f"{r.plan_id}: {r.outcome} after {r.exec_time_s:.1f} s ({r.steps} steps of {a.step} s) in {r.wall_s:.2f} s wall: "
              f"real-time factor {r.real_time_factor:.0f}x, monitoring {'on' if r.monitored else 'off'}")
        if r.monitored:
            print(f"  min clearance {r.min_clearance_m:.3f} m ({r.min_clearance_object}), near misses {r.near_misses}, "
                  f"contacts {r.contacts}")
        print(f"  tracking error RMS {r.rms_tracking_error_m:.3f} m, max {r.max_tracking_error_m:.3f} m")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
