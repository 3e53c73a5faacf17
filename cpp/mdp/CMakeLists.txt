riskplan_add_module(mdp DEPENDS Eigen3::Eigen)
