riskplan_add_module(mdp DEPENDS Eigen3::Eigen)
# Boost.Math (the Student's t quantile of the rollout estimates) is header-only and included by
# the sources only: the build needs it, the installed package and its consumers do not.
target_link_libraries(riskplan_mdp PRIVATE $<BUILD_INTERFACE:Boost::headers>)
