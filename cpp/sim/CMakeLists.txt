# riskplan::sim: Monte Carlo simulation of a refined trajectory in the true scene: a double-precision
# Bullet rigid body with Fossen hydrodynamics, thrusters, a cascaded controller on the estimated
# state, an Ornstein-Uhlenbeck current, dead-reckoning error and FCL collision monitoring. Bullet
# and FCL stay private (no public header includes them).
riskplan_add_module(sim DEPENDS riskplan::motion riskplan::mapping Eigen3::Eigen Threads::Threads
                   PRIVATE_DEPENDS fcl riskplan_deps::bullet)
# Boost.Random (the ziggurat normal draws) is header-only and included by the sources only.
target_link_libraries(riskplan_sim PRIVATE $<BUILD_INTERFACE:Boost::headers>)
