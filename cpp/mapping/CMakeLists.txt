# riskplan::mapping: scene geometry and ray casting, the multibeam sonar model, the OctoMap
# occupancy map (with dynamicEDT3D distance queries) and map quality against the true scene.
# OctoMap is public (OccupancyMap::octree() hands the OcTree to FCL users); dynamicEDT3D is private.
riskplan_add_module(mapping DEPENDS riskplan::ppddl Eigen3::Eigen octomap Threads::Threads PRIVATE_DEPENDS dynamicedt3d)
