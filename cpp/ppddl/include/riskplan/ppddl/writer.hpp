#pragma once
/// @file
/// Printing the PPDDL AST back as text that parse_sources reads into a same() AST.

#include <string>

#include "riskplan/ppddl/ast.hpp"

namespace riskplan::ppddl {

/// The domain as indented PPDDL: a `(define (domain ...) ...)` form. Probabilities and numbers
/// are printed exactly (`n` or `n/d`); names as stored (lower case). Sections that are empty are
/// left out; an action's precondition is left out when it is Kind::True.
std::string write_domain(const Domain& domain);

/// The problem as indented PPDDL: a `(define (problem ...) ...)` form.
std::string write_problem(const Problem& problem);

/// `text` as PPDDL comment lines: each of its lines (split at '\n') prefixed with "; ", an empty
/// line as ";", every line ending in '\n'. Put before a `(define ...)` form, the result reads as
/// nothing (a header a reader of the file sees, that the parser skips).
std::string write_comment(const std::string& text);

}  // namespace riskplan::ppddl
