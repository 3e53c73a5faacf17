#include "riskplan/ppddl/ast.hpp"
