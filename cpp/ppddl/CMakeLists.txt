riskplan_add_module(ppddl DEPENDS riskplan::mdp Threads::Threads)
