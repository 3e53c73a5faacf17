#include "riskplan/ppddl/ast.hpp"

#include <algorithm>
#include <cstddef>
#include <string_view>

#include "parser_internal.hpp"

namespace riskplan::ppddl {

std::string SourceLocation::str() const {
  std::string out = file;
  out += ':';
  out += std::to_string(line);
  out += ':';
  out += std::to_string(column);
  return out;
}

namespace {

/// @p message with every '...' span longer than 200 bytes shortened (names and paths that the
/// messages quote: a 50 MB name must not be echoed whole).
std::string shorten_quoted(const std::string& message) {
  if (message.size() <= 200) return message;
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    const std::size_t open = message.find('\'', i);
    const std::size_t close = open == std::string::npos ? open : message.find('\'', open + 1);
    if (close == std::string::npos) break;
    out.append(message, i, open + 1 - i);
    out += detail::shorten(std::string_view(message).substr(open + 1, close - open - 1));
    out += '\'';
    i = close + 1;
  }
  out.append(message, std::min(i, message.size()), std::string::npos);
  return out;
}

}  // namespace

ParseError::ParseError(SourceLocation location, const std::string& message)
    : std::runtime_error(location.str() + ": error: " + shorten_quoted(message)),
      location_(std::move(location)),
      message_(shorten_quoted(message)) {}

std::string Diagnostic::str() const { return location.str() + ": warning: " + shorten_quoted(message); }

std::string Rational::str() const {
  if (den == 1) return std::to_string(num);
  return std::to_string(num) + "/" + std::to_string(den);
}

namespace {

bool same_typed(const TypedName& a, const TypedName& b) { return a.name == b.name && a.types == b.types; }

bool same_typed_list(const std::vector<TypedName>& a, const std::vector<TypedName>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_typed(a[i], b[i])) return false;
  }
  return true;
}

bool same_atom(const Atom& a, const Atom& b) { return a.predicate == b.predicate && a.args == b.args; }

bool same_numeric(const NumericExpr& a, const NumericExpr& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case NumericExpr::Kind::Number:
      return a.value == b.value;
    case NumericExpr::Kind::Fluent:
      return same_atom(a.fluent, b.fluent);
    default:
      break;
  }
  if (a.children.size() != b.children.size()) return false;
  for (std::size_t i = 0; i < a.children.size(); ++i) {
    if (!same_numeric(a.children[i], b.children[i])) return false;
  }
  return true;
}

bool same_predicates(const std::vector<Predicate>& a, const std::vector<Predicate>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].name != b[i].name || !same_typed_list(a[i].parameters, b[i].parameters)) return false;
  }
  return true;
}

/// `(and)` is the true formula and `(or)` the false one, whichever way they were built.
Condition::Kind normalized_kind(const Condition& c) {
  if (c.kind == Condition::Kind::And && c.children.empty()) return Condition::Kind::True;
  if (c.kind == Condition::Kind::Or && c.children.empty()) return Condition::Kind::False;
  return c.kind;
}

}  // namespace

bool same(const Condition& a, const Condition& b) {
  const Condition::Kind kind = normalized_kind(a);
  if (kind != normalized_kind(b)) return false;
  switch (kind) {
    case Condition::Kind::True:
    case Condition::Kind::False:
      return true;
    case Condition::Kind::Atom:
      return same_atom(a.atom, b.atom);
    case Condition::Kind::Equal:
      return a.terms == b.terms;
    default:
      break;
  }
  if (!same_typed_list(a.variables, b.variables)) return false;
  if (a.children.size() != b.children.size()) return false;
  for (std::size_t i = 0; i < a.children.size(); ++i) {
    if (!same(a.children[i], b.children[i])) return false;
  }
  return true;
}

bool same(const Effect& a, const Effect& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case Effect::Kind::Add:
    case Effect::Kind::Delete:
      return same_atom(a.atom, b.atom);
    case Effect::Kind::Increase:
    case Effect::Kind::Decrease:
    case Effect::Kind::Assign:
      return same_atom(a.atom, b.atom) && same_numeric(a.amount, b.amount);
    case Effect::Kind::When:
      if (!same(a.condition, b.condition)) return false;
      break;
    case Effect::Kind::Forall:
      if (!same_typed_list(a.variables, b.variables)) return false;
      break;
    case Effect::Kind::Probabilistic:
      if (a.probabilities != b.probabilities) return false;
      break;
    case Effect::Kind::And:
      break;
  }
  if (a.children.size() != b.children.size()) return false;
  for (std::size_t i = 0; i < a.children.size(); ++i) {
    if (!same(a.children[i], b.children[i])) return false;
  }
  return true;
}

bool same(const Domain& a, const Domain& b) {
  if (a.name != b.name || a.requirements != b.requirements) return false;
  if (!same_typed_list(a.types, b.types) || !same_typed_list(a.constants, b.constants)) return false;
  if (!same_predicates(a.predicates, b.predicates) || !same_predicates(a.functions, b.functions)) return false;
  if (a.actions.size() != b.actions.size()) return false;
  for (std::size_t i = 0; i < a.actions.size(); ++i) {
    const Action& x = a.actions[i];
    const Action& y = b.actions[i];
    if (x.name != y.name || !same_typed_list(x.parameters, y.parameters)) return false;
    if (!same(x.precondition, y.precondition) || !same(x.effect, y.effect)) return false;
  }
  return true;
}

bool same(const Problem& a, const Problem& b) {
  if (a.name != b.name || a.domain_name != b.domain_name || a.requirements != b.requirements) return false;
  if (!same_typed_list(a.objects, b.objects)) return false;
  if (a.init.size() != b.init.size() || a.init_fluents.size() != b.init_fluents.size()) return false;
  for (std::size_t i = 0; i < a.init.size(); ++i) {
    if (!same_atom(a.init[i], b.init[i])) return false;
  }
  for (std::size_t i = 0; i < a.init_fluents.size(); ++i) {
    if (!same_atom(a.init_fluents[i].fluent, b.init_fluents[i].fluent)) return false;
    if (a.init_fluents[i].value != b.init_fluents[i].value) return false;
  }
  if (!same(a.goal, b.goal) || a.goal_reward != b.goal_reward) return false;
  if (a.metric.kind != b.metric.kind) return false;
  if (a.metric.kind == Metric::Kind::Other && a.metric.text != b.metric.text) return false;
  return true;
}

}  // namespace riskplan::ppddl
