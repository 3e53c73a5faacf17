# Third-party dependencies, found once and exposed as imported targets only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
