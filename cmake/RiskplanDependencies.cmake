# Third-party dependencies, found once and exposed as imported targets only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# OctoMap 1.9.7 (targets octomap, octomath) and its dynamicEDT3D (target dynamicedt3d), Debian
# liboctomap-dev libdynamicedt3d-dev; both export plain imported targets from their config files.
find_package(octomap 1.9 REQUIRED CONFIG)
find_package(dynamicEDT3D 1.9 REQUIRED CONFIG)
