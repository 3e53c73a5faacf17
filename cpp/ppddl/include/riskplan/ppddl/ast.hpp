#pragma once
/// @file
/// Abstract syntax of PPDDL 1.0 domains and problems (Younes & Littman 2004), as the reference
/// implementation mdpsim reads them. Names are stored lower-cased (PPDDL is case-insensitive);
/// variables keep their leading '?'. Every node carries its source location.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace riskplan::ppddl {

/// Where a node came from: file name, 1-based line and column (0 when synthesized).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  /// "file:line:column".
  std::string str() const;
};

/// An error in PPDDL text or in the model it describes. what() is
/// "file:line:column: error: message".
class ParseError : public std::runtime_error {
 public:
  ParseError(SourceLocation location, const std::string& message);
  const SourceLocation& location() const { return location_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }

 private:
  SourceLocation location_;
  std::string message_;
};

/// A non-fatal remark about sloppy input that was read anyway.
struct Diagnostic {
  SourceLocation location;
  std::string message;
  /// "file:line:column: warning: message".
  std::string str() const;
};

/// An exact rational number num/den with den > 0, in lowest terms.
struct Rational {
  std::int64_t num = 0;
  std::int64_t den = 1;
  double to_double() const { return static_cast<double>(num) / static_cast<double>(den); }
  /// "n" or "n/d".
  std::string str() const;
  friend bool operator==(const Rational& a, const Rational& b) { return a.num == b.num && a.den == b.den; }
  friend bool operator!=(const Rational& a, const Rational& b) { return !(a == b); }
};

/// A name with its declared type(s): one type, several for `(either t1 t2)`, none for `object`.
/// Used for parameters, quantified variables, objects, constants and type declarations (where
/// `types` holds the parent types).
struct TypedName {
  std::string name;
  std::vector<std::string> types;
  SourceLocation location;
};

/// A variable (`?x`) or a constant/object name.
struct Term {
  std::string name;
  bool is_variable() const { return !name.empty() && name[0] == '?'; }
  friend bool operator==(const Term& a, const Term& b) { return a.name == b.name; }
};

/// A predicate or function applied to terms.
struct Atom {
  std::string predicate;
  std::vector<Term> args;
  SourceLocation location;
};

/// A condition: preconditions and goals.
struct Condition {
  enum class Kind { True, False, Atom, Equal, Not, And, Or, Imply, Exists, Forall };
  Kind kind = Kind::True;
  Atom atom;                        ///< Kind::Atom
  std::vector<Term> terms;          ///< Kind::Equal: the two terms
  std::vector<Condition> children;  ///< Not: 1, And/Or: any, Imply: 2, Exists/Forall: 1 (body)
  std::vector<TypedName> variables; ///< Exists/Forall
  SourceLocation location;
};

/// A numeric expression in an update: a constant, a numeric fluent, or arithmetic on them.
struct NumericExpr {
  enum class Kind { Number, Fluent, Add, Sub, Mul, Div, Neg };
  Kind kind = Kind::Number;
  Rational value;                     ///< Kind::Number
  Atom fluent;                        ///< Kind::Fluent (e.g. `(distance ?a ?b)`)
  std::vector<NumericExpr> children;  ///< arithmetic operands
  SourceLocation location;
};

/// An effect.
struct Effect {
  enum class Kind { Add, Delete, And, When, Forall, Probabilistic, Increase, Decrease, Assign };
  Kind kind = Kind::And;
  Atom atom;                        ///< Add/Delete: the atom; Increase/Decrease/Assign: the fluent
  NumericExpr amount;               ///< Increase/Decrease/Assign
  std::vector<Effect> children;     ///< And: any; When/Forall: 1; Probabilistic: one per branch
  std::vector<Rational> probabilities;  ///< Probabilistic: one per branch (may sum to < 1)
  Condition condition;              ///< When
  std::vector<TypedName> variables; ///< Forall
  SourceLocation location;
};

/// A predicate or function declaration.
struct Predicate {
  std::string name;
  std::vector<TypedName> parameters;
  SourceLocation location;
};

struct Action {
  std::string name;
  std::vector<TypedName> parameters;
  Condition precondition;  ///< Kind::True when absent
  Effect effect;           ///< an empty And when absent
  SourceLocation location;
};

struct Domain {
  std::string name;
  std::vector<std::string> requirements;  ///< without the leading ':', in file order
  std::vector<TypedName> types;           ///< each type with its parent types
  std::vector<TypedName> constants;
  std::vector<Predicate> predicates;
  std::vector<Predicate> functions;
  std::vector<Action> actions;
  SourceLocation location;
};

/// The optimisation metric of a problem.
struct Metric {
  enum class Kind { None, MinimizeTotalCost, MaximizeReward, MaximizeGoalAchieved, Other };
  Kind kind = Kind::None;
  std::string text;  ///< the metric as written, for Kind::Other
  SourceLocation location;
};

/// An initial numeric fluent value `(= (f a b) v)`.
struct FluentValue {
  Atom fluent;
  Rational value;
};

struct Problem {
  std::string name;
  std::string domain_name;
  std::vector<std::string> requirements;
  std::vector<TypedName> objects;
  std::vector<Atom> init;
  std::vector<FluentValue> init_fluents;
  Condition goal;
  std::optional<Rational> goal_reward;
  Metric metric;
  SourceLocation location;
};

/// Structural equality, ignoring source locations (what a writer round trip must preserve).
bool same(const Condition& a, const Condition& b);
bool same(const Effect& a, const Effect& b);
bool same(const Domain& a, const Domain& b);
bool same(const Problem& a, const Problem& b);

}  // namespace riskplan::ppddl
