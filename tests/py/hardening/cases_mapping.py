"""Bad inputs and faults of the map, model, refine and simulate stages (issue 18), one dict each:
what was tried, how, the exit code (None for a library call), a substring of the message, and the
test that checks it (tests/py/hardening/test_hardening_mapping.py runs the CLI cases from this
list)."""

_T = "tests/py/hardening/test_hardening_mapping.py"

CASES = [
    dict(id="map-resolution-centimetre", input="`map.resolution_m: 0.01` (an octree of billions of voxels)",
         how="riskplan map SCENARIO --out m.ot", exit=5, message="more than map.max_memory_gib 4",
         test=f"{_T}::test_map_refuses_up_front[map-resolution-centimetre]"),
    dict(id="map-ray-steps", input="`sonar.ping_rate_hz: 1000` with `map.resolution_m: 0.05` (tens of billions of "
                                   "voxel steps)",
         how="riskplan map SCENARIO --out m.ot", exit=5, message="more than map.max_ray_steps",
         test=f"{_T}::test_map_refuses_up_front[map-ray-steps]"),
    dict(id="map-millions-of-rays", input="`sonar.beams: 1000000` with `sonar.elevation_rays: 10000`",
         how="riskplan map SCENARIO --out m.ot", exit=5, message="more than sonar.max_rays",
         test=f"{_T}::test_map_refuses_up_front[map-millions-of-rays]"),
    dict(id="map-ping-rate-1e5", input="`sonar.ping_rate_hz: 100000.0`",
         how="riskplan map SCENARIO --out m.ot", exit=4, message="sonar.ping_rate_hz: expected a number in (0, 1000]",
         test=f"{_T}::test_map_refuses_up_front[map-ping-rate-1e5]"),
    dict(id="map-resolution-1e9", input="`map.resolution_m: 1.0e+9`",
         how="riskplan map SCENARIO --out m.ot", exit=4, message="map.resolution_m: expected a number in (0, 10]",
         test=f"{_T}::test_map_refuses_up_front[map-resolution-1e9]"),
    dict(id="map-resolution-1e-4", input="`map.resolution_m: 1.0e-4` (OctoMap's 16-bit keys reach 3.3 m)",
         how="riskplan map SCENARIO --out m.ot", exit=4, message="an octree of this resolution reaches",
         test=f"{_T}::test_map_refuses_up_front[map-resolution-1e-4]"),
    dict(id="map-bounds-exclude-mission", input="`map.bounds` that leave out the mission's start",
         how="riskplan map SCENARIO --out m.ot", exit=4, message="leave out mission.start",
         test=f"{_T}::test_map_refuses_up_front[map-bounds-exclude-mission]"),
    dict(id="map-empty", input="a survey whose sonar sees nothing inside `map.bounds`",
         how="riskplan map SCENARIO --out m.ot", exit=4, message="the survey observed nothing inside the mapped volume",
         test=f"{_T}::test_map_refuses_up_front[map-empty]"),
    dict(id="map-sigint-in-insertion", input="Ctrl-C (SIGINT) while `riskplan map` inserts a long survey",
         how="riskplan map SCENARIO --out m.ot, then SIGINT", exit=130, message="riskplan: interrupted",
         test=f"{_T}::test_ctrl_c_stops_the_map_within_a_second"),
]
