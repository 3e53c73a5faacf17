# The paper's gas-infrastructure tank field (Kashani et al., "Risk-Averse Planning and Plan
# Assessment for Marine Robots"), the default scenario of riskplan.
#
# Object poses are the Gazebo world's (data/tank-field/gas_infrastructure.world in the repository and its
# README table): [x, y, z, yaw] in metres and radians, world frame, z up, seafloor at z = -20.
# The tank meshes are not public, so every structure is built from primitives; the sizes are
# chosen here, consistent with the paper's inspection helices, and stated in each object's note.
# Keys, units and defaults: scenarios/README.md. Lengths in metres, angles in radians unless a
# key's suffix says otherwise.
# yaml-language-server: $schema=scenario.schema.json
schema_version: 2
name: tank_field
description: >-
  Gas-infrastructure field of the paper: large vertical tank, platform, horizontal tank pair,
  quad tank with a 2.5 m passage between its tanks, large tank clone, small vertical tank and
  clutter. BlueROV2 Heavy starts at (20, 0, -13), inspects the large tank and the small tank
  with helices (required) and may visit four optional inspection stations on the way.

scene:
  seafloor_z: -20.0
  objects:
    - name: large_vertical_tank
      kind: composite
      pose: [20.0, 7.0, -19.0, 3.14]
      inspectable: true
      note: >-
        Body r 2.5 m, h 12 m (z -20 to -8) on a plinth r 2.8 m, h 1 m; inlet pipe r 0.3 m,
        2 m long on the east side at z -18. The helix (r 4 m) clears the body by 1.5 m.
      parts:
        - {name: plinth, kind: cylinder, pose: [0.0, 0.0, -0.5, 0.0], dimensions: {radius: 2.8, height: 1.0}}
        - {name: body, kind: cylinder, pose: [0.0, 0.0, 5.0, 0.0], dimensions: {radius: 2.5, height: 12.0}}
        - {name: inlet, kind: cylinder, pose: [-3.5, 0.0, 1.0, 0.0], dimensions: {radius: 0.3, height: 2.0, axis: x}}

    - name: platform
      kind: composite
      pose: [0.0, -20.0, -19.0, 0.0]
      inspectable: true
      note: >-
        Four legs r 0.4 m, 8 m tall at (+-4, +-4) (z -20 to -12) under a 10 x 10 x 1 m deck
        (z -12 to -11) with a 4 x 3 x 2.5 m module on top; 7.2 m clear between the legs and
        8 m under the deck, so a vehicle can inspect it from inside.
      parts:
        - {name: leg_ne, kind: cylinder, pose: [4.0, 4.0, 3.0, 0.0], dimensions: {radius: 0.4, height: 8.0}}
        - {name: leg_nw, kind: cylinder, pose: [-4.0, 4.0, 3.0, 0.0], dimensions: {radius: 0.4, height: 8.0}}
        - {name: leg_sw, kind: cylinder, pose: [-4.0, -4.0, 3.0, 0.0], dimensions: {radius: 0.4, height: 8.0}}
        - {name: leg_se, kind: cylinder, pose: [4.0, -4.0, 3.0, 0.0], dimensions: {radius: 0.4, height: 8.0}}
        - {name: deck, kind: box, pose: [0.0, 0.0, 7.5, 0.0], dimensions: {size: [10.0, 10.0, 1.0]}}
        - {name: module, kind: box, pose: [1.0, 1.0, 9.25, 0.0], dimensions: {size: [4.0, 3.0, 2.5]}}

    - name: horizontal_tank_pair
      kind: composite
      pose: [0.0, 20.0, -20.0, -1.57]
      inspectable: true
      note: >-
        Two horizontal tanks (capsules r 1.5 m, 10 m long overall) side by side 1 m apart,
        axes 2 m above the seafloor, on two 0.6 x 7 x 0.5 m saddles. With the yaw they run
        north-south at x = +-2, from y = 15 to y = 25.
      parts:
        - {name: tank_a, kind: capsule, pose: [0.0, 2.0, 2.0, 0.0], dimensions: {radius: 1.5, length: 7.0, axis: x}}
        - {name: tank_b, kind: capsule, pose: [0.0, -2.0, 2.0, 0.0], dimensions: {radius: 1.5, length: 7.0, axis: x}}
        - {name: saddle_1, kind: box, pose: [3.0, 0.0, 0.25, 0.0], dimensions: {size: [0.6, 7.0, 0.5]}}
        - {name: saddle_2, kind: box, pose: [-3.0, 0.0, 0.25, 0.0], dimensions: {size: [0.6, 7.0, 0.5]}}

    - name: vertical_tank_quad
      kind: composite
      pose: [-20.0, 0.0, -20.0, 1.57]
      inspectable: true
      note: >-
        Four vertical tanks r 1.5 m, 8 m tall (z -20 to -12), centres 5.5 m apart, under an
        8.5 x 8.5 x 0.5 m top deck (z -12 to -11.5). The passages between them (along x and y
        through the centre) are 2.5 m wide and 8 m high: for the 0.575 m wide BlueROV2 Heavy
        that leaves about 0.96 m each side, the paper's risky shortcut.
      parts:
        - {name: tank_ne, kind: cylinder, pose: [2.75, 2.75, 4.0, 0.0], dimensions: {radius: 1.5, height: 8.0}}
        - {name: tank_nw, kind: cylinder, pose: [-2.75, 2.75, 4.0, 0.0], dimensions: {radius: 1.5, height: 8.0}}
        - {name: tank_sw, kind: cylinder, pose: [-2.75, -2.75, 4.0, 0.0], dimensions: {radius: 1.5, height: 8.0}}
        - {name: tank_se, kind: cylinder, pose: [2.75, -2.75, 4.0, 0.0], dimensions: {radius: 1.5, height: 8.0}}
        - {name: top_deck, kind: box, pose: [0.0, 0.0, 8.25, 0.0], dimensions: {size: [8.5, 8.5, 0.5]}}

    - name: large_vertical_tank_clone
      kind: composite
      pose: [-30.0, -10.5, -19.0, 3.14]
      inspectable: true
      note: Same model as large_vertical_tank.
      parts:
        - {name: plinth, kind: cylinder, pose: [0.0, 0.0, -0.5, 0.0], dimensions: {radius: 2.8, height: 1.0}}
        - {name: body, kind: cylinder, pose: [0.0, 0.0, 5.0, 0.0], dimensions: {radius: 2.5, height: 12.0}}
        - {name: inlet, kind: cylinder, pose: [-3.5, 0.0, 1.0, 0.0], dimensions: {radius: 0.3, height: 2.0, axis: x}}

    - name: small_vertical_tank
      kind: composite
      pose: [-30.0, 0.0, -20.0, 0.0]
      inspectable: true
      note: >-
        Body r 1.0 m, h 7 m (z -20 to -13) on a base r 1.2 m, h 0.5 m. The helix (r 2 m,
        z -17 to -14) clears it by 1 m; the paper displaces it per run (r 0.5 m, h 1 m).
      parts:
        - {name: base, kind: cylinder, pose: [0.0, 0.0, 0.25, 0.0], dimensions: {radius: 1.2, height: 0.5}}
        - {name: body, kind: cylinder, pose: [0.0, 0.0, 3.5, 0.0], dimensions: {radius: 1.0, height: 7.0}}

    # Clutter from the world file. Poses are yaw-only: the world file's roll and pitch of the
    # container and the drum population are not modelled; each rests on the seafloor.
    - name: shipping_container
      kind: composite
      pose: [-15.55, 9.77, -19.9, -0.7]
      note: A 20 ft container, 6.06 x 2.44 x 2.59 m, lying on the seafloor (z -20 to -17.41).
      parts:
        - {name: hull, kind: box, pose: [0.0, 0.0, 1.195, 0.0], dimensions: {size: [6.06, 2.44, 2.59]}}

    - name: rust_pipe
      kind: composite
      pose: [15.55, 9.77, -18.0, 3.14]
      note: A pipe r 0.3 m, 6 m long running north-south at z -18 on two 0.4 x 0.4 x 1.7 m posts.
      parts:
        - {name: pipe, kind: cylinder, pose: [0.0, 0.0, 0.0, 0.0], dimensions: {radius: 0.3, height: 6.0, axis: y}}
        - {name: post_1, kind: box, pose: [0.0, 2.5, -1.15, 0.0], dimensions: {size: [0.4, 0.4, 1.7]}}
        - {name: post_2, kind: box, pose: [0.0, -2.5, -1.15, 0.0], dimensions: {size: [0.4, 0.4, 1.7]}}

    - name: industrial_pipes
      kind: composite
      pose: [14.55, 9.77, -18.0, 3.14]
      note: Two pipes r 0.2 m, 6 m long, 0.7 m apart at z -18, on two 1.2 x 0.3 x 1.8 m supports.
      parts:
        - {name: pipe_1, kind: cylinder, pose: [0.35, 0.0, 0.0, 0.0], dimensions: {radius: 0.2, height: 6.0, axis: y}}
        - {name: pipe_2, kind: cylinder, pose: [-0.35, 0.0, 0.0, 0.0], dimensions: {radius: 0.2, height: 6.0, axis: y}}
        - {name: support_1, kind: box, pose: [0.0, 2.5, -1.1, 0.0], dimensions: {size: [1.2, 0.3, 1.8]}}
        - {name: support_2, kind: box, pose: [0.0, -2.5, -1.1, 0.0], dimensions: {size: [1.2, 0.3, 1.8]}}

    - name: oil_drum
      kind: composite
      pose: [-10.55, 9.77, -19.9, 0.0]
      note: One 55-gallon drum (the population's single model), r 0.29 m, h 0.88 m, standing.
      parts:
        - {name: drum, kind: cylinder, pose: [0.0, 0.0, 0.34, 0.0], dimensions: {radius: 0.29, height: 0.88}}

mission:
  # Facing the large tank.
  start: [20.0, 0.0, -13.0, 1.5708]
  # In front of (east of) the small vertical tank, at the height where its helix ends.
  goal: [-26.0, 0.0, -14.0]
  # The paper's six inspection points. The two helices are the paper's (the large tank's speed
  # lowered from 0.9 m/s to 0.6 m/s, within what the BlueROV2 Heavy can hold, ~0.73 m/s) and are
  # the mission's goal, as in the paper's plans (every plan inspects both). The four stations
  # are optional inspections that the paper's routes P2-P5 visit.
  targets:
    - name: lg_tank
      object: large_vertical_tank
      pattern: {kind: helix, center: [20.0, 7.0, -13.0], radius_m: 4.0, turns: 4.0, dz_m: -3.0, points: 50,
                speed_mps: 0.6, start_angle_rad: -1.5708}
    - name: platform
      object: platform
      required: false
      # Inside the platform: under the deck, between the legs.
      pattern: {kind: station, position: [0.0, -20.0, -16.0], dwell_s: 10.0}
    - name: tank_pairs
      object: horizontal_tank_pair
      required: false
      # In front of the tank pair (its south end).
      pattern: {kind: station, position: [0.0, 12.0, -17.0], dwell_s: 10.0}
    - name: quad_tank
      object: vertical_tank_quad
      required: false
      # In front of the quad tank (east side), where the paper's safe and risky routes part.
      pattern: {kind: station, position: [-11.0, 0.0, -17.0], dwell_s: 10.0}
    - name: lg_tank_clone
      object: large_vertical_tank_clone
      required: false
      # Next to the clone, on its east side.
      pattern: {kind: station, position: [-24.0, -10.5, -15.0], dwell_s: 10.0}
    - name: sm_tank
      object: small_vertical_tank
      pattern: {kind: helix, center: [-30.0, 0.0, -17.0], radius_m: 2.0, turns: 3.0, dz_m: 3.0, points: 50,
                speed_mps: 0.5, start_angle_rad: 0.0}

# The paper's five hand-made routes (P1-P5 of data/tank-field/README.md, Table I), from its UUV
# Simulator waypoint files (data/tank-field/waypoints_bluerov_*.yaml), copied here: the scenario
# never reads data/. Each route starts at mission.start, inspects the large tank with the mission's
# helix, flies the files' waypoints, inspects the small tank and ends at mission.goal, as the
# paper's runs did. Speeds: each file's max_forward_speed capped at vehicle.max_speed_mps
# (min(file, 0.7 m/s); the files ask for up to 1.5 m/s, the BlueROV2 Heavy holds ~0.73 m/s); the
# refiner's speed law (cruise 0.6 m/s in open water, slower near structures) applies on top, as for
# the candidates. A waypoint with no speed is not from a file (see the route's note).
# Which file is which route (the matching is from the geometry and the README's lengths):
# - dangerous_path runs along y = 0 from (0, 0) through the quad tank's narrow passage (its tanks
#   at y = +-2.75 m, r 1.5 m, leave 1.25 m each side) to (-25, 0): P1; the polyline through its 9
#   waypoints is 25.2 m long, the README's transit of P1.
# - safest_path leaves the same line at (-11, 0), passes 3.75 m south of the quad's tanks (y = -8)
#   and ends at (-25, -6) between the quad and the large tank clone: P4; its polyline is 34.1 m
#   long, the README's transit of P4, and it is the file with 1.5 m/s in open water.
# - other1_path heads north to (0, 12), in front of the tank pair (battery_path and battery_path1
#   are the same without the last point), and back_init_path comes back south-east to (6, 5):
#   the "tank pair" leg of P2 and P3. Their first point (0, 5) makes a 6 m back-and-forth before
#   (6, 6); back_init_path reversed starts at (6, 5), so (0, 5) may be a slip, kept as the file has it.
# - platform_path goes from (0, 0) 6 m south towards the platform: the start of P3's and P5's
#   platform leg. other2_path is empty.
# P2, P3 and P5 are reconstructions with less confidence: no file holds their legs after the tank
# pair or the platform, so they join the files at (0, 0, -18) (where dangerous, safest and
# platform paths all begin; read as P2's "start"), pass through the platform's and the clone's
# inspection stations (mission.targets, no speed; P5 leaves the platform by its west side) and go
# round the quad by safest_path's waypoints (P2, P5; the README does not say whether they took the
# passage: their low variance in Table I suggests not).
routes:
  - id: H1
    name: paper P1 - large tank, through the quad tank's narrow passage, small tank
    note: waypoints_bluerov_dangerous_path.yaml (all 9 waypoints)
    legs:
      - {inspect: lg_tank}
      - {point: [0.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-5.0, 0.0, -18.0], speed_mps: 0.7}
      - {point: [-9.0, 0.0, -18.0], speed_mps: 0.7}
      - {point: [-11.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-15.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-17.0, 0.0, -17.0], speed_mps: 0.5}
      - {point: [-20.0, 0.0, -17.0], speed_mps: 0.5}
      - {point: [-23.0, 0.0, -17.0], speed_mps: 0.2}
      - {point: [-25.0, 0.0, -17.0], speed_mps: 0.2}
      - {inspect: sm_tank}
  - id: H2
    name: paper P2 - large tank, tank pair, start, quad tank (around it), small tank
    note: >-
      waypoints_bluerov_other1_path.yaml (to the tank pair), waypoints_bluerov_back_init_path.yaml
      (back), then waypoints_bluerov_safest_path.yaml from (0, 0, -18) (round the quad); the
      composition is a reconstruction
    legs:
      - {inspect: lg_tank}
      - {point: [0.0, 5.0, -18.0], speed_mps: 0.5}
      - {point: [6.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [3.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, 6.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 10.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 12.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 10.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 6.0, -18.0], speed_mps: 0.7}
      - {point: [3.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [6.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [6.0, 5.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-5.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-9.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-11.0, 0.0, -18.0], speed_mps: 0.7}
      - {point: [-11.0, -2.0, -18.0], speed_mps: 0.7}
      - {point: [-11.0, -4.0, -18.0], speed_mps: 0.7}
      - {point: [-13.0, -4.0, -18.0], speed_mps: 0.7}
      - {point: [-13.0, -6.0, -18.0], speed_mps: 0.7}
      - {point: [-13.0, -8.0, -18.0], speed_mps: 0.7}
      - {point: [-15.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-17.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-20.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-23.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-25.0, -6.0, -17.0], speed_mps: 0.5}
      - {inspect: sm_tank}
  - id: H3
    name: paper P3 - large tank, tank pair, platform, large tank clone, small tank
    note: >-
      waypoints_bluerov_other1_path.yaml, waypoints_bluerov_back_init_path.yaml,
      waypoints_bluerov_platform_path.yaml, then the platform's and the clone's inspection stations
      (mission.targets platform, lg_tank_clone) as waypoints; the composition is a reconstruction
    legs:
      - {inspect: lg_tank}
      - {point: [0.0, 5.0, -18.0], speed_mps: 0.5}
      - {point: [6.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [3.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, 6.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 10.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 12.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 10.0, -18.0], speed_mps: 0.7}
      - {point: [0.0, 6.0, -18.0], speed_mps: 0.7}
      - {point: [3.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [6.0, 6.0, -18.0], speed_mps: 0.5}
      - {point: [6.0, 5.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, -3.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, -6.0, -18.0], speed_mps: 0.3}
      - {point: [0.0, -20.0, -16.0]}
      - {point: [-24.0, -10.5, -15.0]}
      - {inspect: sm_tank}
  - id: H4
    name: paper P4 - large tank, quad tank (around it), large tank clone, small tank
    note: waypoints_bluerov_safest_path.yaml (all 14 waypoints); the paper's pick
    legs:
      - {inspect: lg_tank}
      - {point: [0.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-5.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-9.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [-11.0, 0.0, -18.0], speed_mps: 0.7}
      - {point: [-11.0, -2.0, -18.0], speed_mps: 0.7}
      - {point: [-11.0, -4.0, -18.0], speed_mps: 0.7}
      - {point: [-13.0, -4.0, -18.0], speed_mps: 0.7}
      - {point: [-13.0, -6.0, -18.0], speed_mps: 0.7}
      - {point: [-13.0, -8.0, -18.0], speed_mps: 0.7}
      - {point: [-15.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-17.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-20.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-23.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-25.0, -6.0, -17.0], speed_mps: 0.5}
      - {inspect: sm_tank}
  - id: H5
    name: paper P5 - large tank, platform, quad tank (around it), small tank
    note: >-
      waypoints_bluerov_platform_path.yaml, the platform's inspection station (mission.targets
      platform) as a waypoint, out of the platform's west side (-8, -20, -16) between its legs, then
      waypoints_bluerov_safest_path.yaml from (-13, -8, -18); the composition is a reconstruction
    legs:
      - {inspect: lg_tank}
      - {point: [0.0, 0.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, -3.0, -18.0], speed_mps: 0.5}
      - {point: [0.0, -6.0, -18.0], speed_mps: 0.3}
      - {point: [0.0, -20.0, -16.0]}
      # Out between the west legs: straight from the station to (-13, -8) would pass 0.23 m from the
      # north-west leg's axis (r 0.4 m), which the survey from above does not see under the deck.
      - {point: [-8.0, -20.0, -16.0]}
      - {point: [-13.0, -8.0, -18.0], speed_mps: 0.7}
      - {point: [-15.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-17.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-20.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-23.0, -8.0, -17.0], speed_mps: 0.7}
      - {point: [-25.0, -6.0, -17.0], speed_mps: 0.5}
      - {inspect: sm_tank}

sonar:
  model: p900-90
  horizontal_fov_deg: 90.0
  vertical_fov_deg: 20.0
  beams: 512
  elevation_rays: 8
  min_range_m: 1.0
  max_range_m: 60.0
  range_noise_sigma_m: 0.027
  dropout_normal: 0.02
  dropout_grazing: 0.95
  dropout_exponent: 4.0
  # 1 Hz along the survey is enough for a 0.5 m map (the sonar itself pings up to ~15 Hz).
  ping_rate_hz: 1.0
  elevation_ambiguity: false
  mount: {offset: [0.2, 0.0, 0.0], pitch_deg: 25.0}
  # Above every structure (the tallest reach z = -8), sonar tilted 25 deg down: 6 legs of
  # 80 m, 550 m at 0.6 m/s, about 920 pings (the paper's map used about 1000).
  survey: {kind: lawnmower, bounds: [-45.0, -35.0, 35.0, 35.0], spacing: 14.0, depths: [-6.0], speed_mps: 0.6}
  seed: 1

map:
  resolution_m: 0.5
  unknown_space: risk
  unknown_probability: 0.5
  bounds: [-45.0, -35.0, -20.5, 35.0, 35.0, 0.0]
  prob_hit: 0.7
  prob_miss: 0.4
  clamp_min: 0.1192
  clamp_max: 0.971
  occupancy_threshold: 0.5

roadmap:
  critical_clearance_m: 3.0
  # The paper's four critical waypoints. Left and right are as seen by the vehicle heading west
  # towards the small tank; "the largest tank" is read as the large tank clone, the large tank
  # next to the quad.
  critical_waypoints:
    - {name: sm_tank_right, position: [-30.0, 3.0, -17.0]}   # right of the small tank
    - {name: quad_passage, position: [-15.0, 0.0, -17.0]}    # in front of the quad's narrow passage
    - {name: quad_clone_gap, position: [-25.0, -6.0, -17.0]} # between the quad and the large tank clone
    - {name: sm_tank_left, position: [-30.0, -3.0, -17.0]}   # left of the small tank
  vehicle_radius_m: 0.4
  # The navigation error the planner assumes: 0.25 m per horizontal axis, 0.05 m in depth,
  # correlated over 6 m (30 s at the slow speed near structures, where the error matters).
  nav_sigma_m: 0.25
  nav_vertical_sigma_m: 0.05
  nav_correlation_length_m: 6.0
  max_edge_length_m: 40.0
  # Mean distance between hidden obstacles in water the map knows nothing about.
  unknown_hazard_length_m: 100.0

model:
  collision: recovery
  recovery_cost_s: 60.0
  inspection_success_probability: 0.95
  # Costs in minutes.
  cost_unit_s: 60.0

vehicle:
  name: bluerov2_heavy
  # The BlueROV2 Heavy's thrust-limited steady surge is about 0.73 m/s (4 x 30.4 N x cos 45 deg
  # against 13.7 u + 141 u^2): plans stay at or below 0.7 m/s.
  max_speed_mps: 0.7
  cruise_speed_mps: 0.6
  slow_speed_mps: 0.2
  max_accel_mps2: 0.3
  # Its physics for the simulation (von Benzon et al. 2022; data/tank-field/README.md), body frame
  # x forward, y left, z up. The thrusters (8 T200: layout, curve, lag, power) keep their defaults.
  mass_kg: 13.5
  displaced_volume_m3: 0.0134
  center_of_buoyancy_m: [0.0, 0.0, 0.01]
  inertia_kgm2: [0.26, 0.23, 0.37]
  added_mass: [6.36, 7.12, 18.68, 0.189, 0.135, 0.222]
  linear_damping: [13.7, 0.0, 33.0, 0.0, 0.8, 0.0]
  quadratic_damping: [141.0, 217.0, 190.0, 1.19, 0.47, 1.5]
  hull_size_m: [0.457, 0.575, 0.254]

sweep:
  gamma_range: [0.4, 1.0]
  samples: 100
  seed: 1
  dead_ends: penalty
  dead_end_penalty: 1000.0

# Refinement of the candidate plans (riskplan refine): OMPL only where a straight move is blocked.
motion:
  planner: rrt_connect
  time_limit_s: 1.0
  max_iterations: 2000
  margin_m: 0.1
  # The survey leaves gaps between its rays, and the low water around the quad tank unseen: as
  # obstacles (the default) they would block most waypoints. 'map' follows map.unknown_space
  # ('risk'): passable, as in the roadmap, whose collision model already charges for it.
  unknown_space: map
  corner_radius_m: 10.0
  sample_rate_hz: 10.0
  max_clearance_m: 5.0
  # The small tank's helix (r 2 m, 1 m from the tank) is not free in the 0.5 m map for the 0.4 m
  # sphere + margin: voxels make the tank look up to ~0.7 m fatter; it is flown at r 2.25 m.
  helix_max_expansion_m: 1.0
  seed: 1

# What the simulation (riskplan simulate, riskplan calibrate) flies the trajectories in.
environment:
  water_density_kgpm3: 1025.0
  # The paper's Gazebo had no current. A mild one is kept so that the plans are judged with some
  # disturbance a real field has: 0.05 m/s towards the north-east (7 % of the cruise speed),
  # varying by 0.05 m/s per axis over a minute. With the reference governor's lag threshold at 0
  # (simulation.controller), the gusts slow the vehicle and spread its execution time: on the
  # default candidates a standard deviation of about 2 s (variance ~4 s^2, inside the paper's
  # 0.2-13.8 s^2); at 0.02 m/s and a 0.1 m threshold completed runs took the nominal time to
  # within 0.05 s, and the time metrics could not tell plans apart.
  current: {mean_mps: [0.035, 0.035, 0.0], sigma_mps: 0.05, vertical_sigma_mps: 0.0, correlation_time_s: 60.0}
  # Dead reckoning from DVL and INS without GPS, the library's defaults (about 0.5 % of the
  # distance travelled), with a position fix at the end of each inspection (the structure seen).
  navigation:
    heading_bias_sigma_rad: 0.004
    scale_factor_sigma: 0.003
    random_walk_m_per_sqrt_m: 0.01
    depth_sigma_m: 0.01
    velocity_sigma_mps: 0.005
    fix_sigma_m: 0.1
    fixes_at_inspections: true
  # The paper's perturbation: the small tank displaced per run within a cylinder r 0.5 m, h 1 m.
  perturbations:
    - {object: small_vertical_tank, radius_m: 0.5, height_m: 1.0}

simulation:
  step_s: 0.01
  warning_distance_m: 1.0
  contact_ends_mission: true
  timeout_factor: 2.0
  timeout_margin_s: 60.0
  goal_tolerance_m: 0.5
  runs: 200
  seed: 1
  workers: 0
  controller:
    # The reference time waits for the vehicle from the first centimetre of along-track lag, so a
    # head current lengthens the mission instead of leaving the vehicle behind its reference.
    governor_lag_start_m: 0.0
