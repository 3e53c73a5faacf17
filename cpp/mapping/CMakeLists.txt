# riskplan::mapping: scene geometry and ray casting, the multibeam sonar model, the OctoMap
# occupancy map (with dynamicEDT3D distance queries) and map quality against the true scene.
# OctoMap is public (OccupancyMap::octree() hands the OcTree to FCL users); dynamicEDT3D and
# nlohmann-json are private (only riskplan/mapping/json.hpp, which no other header includes, needs it).
riskplan_add_module(mapping DEPENDS riskplan::ppddl Eigen3::Eigen octomap Threads::Threads
                    PRIVATE_DEPENDS dynamicedt3d nlohmann_json::nlohmann_json)
