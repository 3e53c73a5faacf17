# riskplan::motion: refinement of plan actions into trajectories on the occupancy map: OMPL paths
# checked by FCL against the octree, helical inspections, LIPB-style corner blends and a
# clearance-aware speed profile. FCL, OMPL and nlohmann-json (the trajectory JSON, through
# riskplan/mapping/json.hpp) stay private (no public header includes them).
riskplan_add_module(motion DEPENDS riskplan::mapping Eigen3::Eigen
                   PRIVATE_DEPENDS fcl riskplan_deps::ompl octomap nlohmann_json::nlohmann_json)
