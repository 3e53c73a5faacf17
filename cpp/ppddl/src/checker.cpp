// The semantic check of a PPDDL domain and problem read together: declarations, the type
// hierarchy, arities and argument types, variable scopes, probabilities.

#include <algorithm>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "parser_internal.hpp"

namespace riskplan::ppddl::detail {

namespace {

class Checker {
 public:
  Checker(const Domain& domain, const Problem& problem, std::vector<Diagnostic>& warnings, Deadline& deadline)
      : domain_(domain), problem_(problem), warnings_(warnings), deadline_(deadline) {}

  void run() {
    check_declarations();
    check_problem();
    check_actions();
  }

 private:
  [[noreturn]] static void fail(const SourceLocation& where, const std::string& message) {
    throw ParseError(where, message);
  }

  // --- types ----------------------------------------------------------------------------------
  bool type_declared(const std::string& t) const { return t == "object" || parents_.count(t) != 0; }

  void check_type_names(const std::vector<std::string>& types, const SourceLocation& where, const std::string& what) {
    for (const std::string& t : types) {
      if (!type_declared(t)) fail(where, "undeclared type '" + t + "' of " + what);
    }
  }

  const std::unordered_set<std::string>& ancestors(const std::string& type) {
    auto it = ancestors_.find(type);
    if (it != ancestors_.end()) return it->second;
    std::unordered_set<std::string> seen{type};
    std::vector<std::string> stack{type};
    while (!stack.empty()) {
      const std::string t = std::move(stack.back());
      stack.pop_back();
      auto p = parents_.find(t);
      if (p == parents_.end()) continue;
      for (const std::string& parent : p->second) {
        if (seen.insert(parent).second) stack.push_back(parent);
      }
    }
    return ancestors_.emplace(type, std::move(seen)).first->second;
  }

  /// Every type a term may have is a subtype of one of the wanted types.
  bool compatible(const std::vector<std::string>& have, const std::vector<std::string>& want) {
    if (want.empty()) return true;
    if (std::find(want.begin(), want.end(), "object") != want.end()) return true;
    if (have.empty()) return false;
    for (const std::string& h : have) {
      const auto& up = ancestors(h);
      bool ok = false;
      for (const std::string& w : want) {
        if (up.count(w)) {
          ok = true;
          break;
        }
      }
      if (!ok) return false;
    }
    return true;
  }

  // --- declarations ---------------------------------------------------------------------------
  void check_declarations() {
    // Parent types named only after '-' are declared by that use (as in most PDDL readers).
    for (const TypedName& t : domain_.types) {
      auto [it, inserted] = parents_.emplace(t.name, t.types);
      if (!inserted) {
        for (const std::string& p : t.types) {
          if (std::find(it->second.begin(), it->second.end(), p) == it->second.end()) it->second.push_back(p);
        }
      }
    }
    for (const TypedName& t : domain_.types) {
      for (const std::string& p : t.types) {
        if (p != "object") parents_.emplace(p, std::vector<std::string>{});
      }
    }
    check_type_cycles();
    for (const TypedName& c : domain_.constants) {
      check_type_names(c.types, c.location, "constant '" + c.name + "'");
      if (!constants_.emplace(c.name, &c).second) {
        fail(c.location, "constant '" + c.name + "' declared twice (first at " + constants_[c.name]->location.str() + ")");
      }
    }
    declare(domain_.predicates, predicates_, "predicate");
    declare(domain_.functions, functions_, "function");
    for (const Predicate& p : domain_.predicates) {
      if (functions_.count(p.name)) fail(p.location, "'" + p.name + "' is declared both as a predicate and a function");
    }
    for (const TypedName& o : problem_.objects) {
      deadline_.check(stage_);
      check_type_names(o.types, o.location, "object '" + o.name + "'");
      if (constants_.count(o.name)) fail(o.location, "object '" + o.name + "' repeats a domain constant");
      if (!objects_.emplace(o.name, &o).second) {
        fail(o.location, "object '" + o.name + "' declared twice (first at " + objects_[o.name]->location.str() + ")");
      }
    }
  }

  /// A type that is its own ancestor (`(:types a - b b - a)`, `a - a`) is an error at its first
  /// declaration on the cycle, naming the cycle.
  void check_type_cycles() {
    std::unordered_map<std::string, int> state;  // 1 on the current path, 2 done
    std::vector<std::string> path;
    std::unordered_map<std::string, const TypedName*> declared;
    for (const TypedName& t : domain_.types) declared.emplace(t.name, &t);
    // Iterative depth-first search (a hierarchy may be deep): frames of (type, next parent).
    for (const TypedName& root : domain_.types) {
      if (state[root.name] == 2) continue;
      std::vector<std::pair<std::string, std::size_t>> stack{{root.name, 0}};
      state[root.name] = 1;
      path.assign(1, root.name);
      while (!stack.empty()) {
        auto& [type, next] = stack.back();
        const auto it = parents_.find(type);
        if (it == parents_.end() || next >= it->second.size()) {
          state[type] = 2;
          stack.pop_back();
          path.pop_back();
          continue;
        }
        const std::string parent = it->second[next++];
        if (parent == "object") continue;
        if (state[parent] == 1) {
          std::string cycle;
          for (auto p = std::find(path.begin(), path.end(), parent); p != path.end(); ++p) cycle += *p + " - ";
          const auto d = declared.find(parent);
          fail(d != declared.end() ? d->second->location : root.location,
               "circular types: " + cycle + parent + " (a type cannot be its own subtype)");
        }
        if (state[parent] == 0) {
          state[parent] = 1;
          path.push_back(parent);
          stack.emplace_back(parent, 0);
        }
      }
    }
  }

  void declare(const std::vector<Predicate>& list, std::unordered_map<std::string, const Predicate*>& table,
               const char* what) {
    for (const Predicate& p : list) {
      if (p.name == "=") fail(p.location, "'=' cannot be declared as a " + std::string(what));
      if (!table.emplace(p.name, &p).second) {
        fail(p.location, std::string(what) + " '" + p.name + "' declared twice (first at " +
                             table[p.name]->location.str() + ")");
      }
      check_parameters(p.parameters, std::string(what) + " '" + p.name + "'");
    }
  }

  void check_parameters(const std::vector<TypedName>& params, const std::string& owner) {
    for (std::size_t i = 0; i < params.size(); ++i) {
      check_type_names(params[i].types, params[i].location, "variable '" + params[i].name + "'");
      for (std::size_t j = 0; j < i; ++j) {
        if (params[j].name == params[i].name) {
          fail(params[i].location, "variable '" + params[i].name + "' appears twice in " + owner);
        }
      }
    }
  }

  // --- terms and atoms ------------------------------------------------------------------------
  /// The types a term may have; errors on unbound variables and unknown names.
  const std::vector<std::string>& term_types(const Term& t, const Atom& where) {
    if (t.is_variable()) {
      for (auto it = scope_.rbegin(); it != scope_.rend(); ++it) {
        if ((*it)->name == t.name) return (*it)->types;
      }
      fail(where.location, "unbound variable '" + t.name + "' in " + atom_text(where));
    }
    auto c = constants_.find(t.name);
    if (c != constants_.end()) return c->second->types;
    auto o = objects_.find(t.name);
    if (o != objects_.end()) {
      if (in_domain_ && warned_constants_.insert(t.name).second) {
        warnings_.push_back(Diagnostic{where.location, "constant '" + t.name +
                                                           "' is not declared in the domain; using object '" +
                                                           t.name + "' of problem '" + problem_.name + "'"});
      }
      return o->second->types;
    }
    if (in_domain_) fail(where.location, "undeclared constant '" + t.name + "' in " + atom_text(where));
    fail(where.location, "undeclared object '" + t.name + "' in " + atom_text(where));
  }

  void check_args(const Atom& atom, const Predicate& decl, const char* what) {
    if (atom.args.size() != decl.parameters.size()) {
      fail(atom.location, std::string(what) + " '" + atom.predicate + "' takes " +
                              std::to_string(decl.parameters.size()) + " argument" +
                              (decl.parameters.size() == 1 ? "" : "s") + ", given " + std::to_string(atom.args.size()) +
                              " in " + atom_text(atom));
    }
    for (std::size_t i = 0; i < atom.args.size(); ++i) {
      const std::vector<std::string>& have = term_types(atom.args[i], atom);
      const std::vector<std::string>& want = decl.parameters[i].types;
      if (!compatible(have, want)) {
        fail(atom.location, "argument " + std::to_string(i + 1) + " of " + atom_text(atom) + ": '" + atom.args[i].name +
                                "' has type " + join_types(have) + ", expected " + join_types(want));
      }
    }
  }

  void check_atom(const Atom& atom) {
    auto p = predicates_.find(atom.predicate);
    if (p == predicates_.end()) {
      if (functions_.count(atom.predicate)) {
        fail(atom.location, "'" + atom.predicate + "' is a function, not a predicate");
      }
      fail(atom.location, "undeclared predicate '" + atom.predicate + "'");
    }
    check_args(atom, *p->second, "predicate");
  }

  void check_fluent(const Atom& atom) {
    auto f = functions_.find(atom.predicate);
    if (f == functions_.end()) {
      if ((atom.predicate == "reward" || atom.predicate == "total-cost") && atom.args.empty()) return;
      if (predicates_.count(atom.predicate)) fail(atom.location, "'" + atom.predicate + "' is a predicate, not a function");
      fail(atom.location, "undeclared function '" + atom.predicate + "'");
    }
    check_args(atom, *f->second, "function");
  }

  void check_numeric(const NumericExpr& e) {
    if (e.kind == NumericExpr::Kind::Fluent) check_fluent(e.fluent);
    for (const NumericExpr& c : e.children) check_numeric(c);
  }

  // --- formulas -------------------------------------------------------------------------------
  void push_scope(const std::vector<TypedName>& vars, const std::string& owner) {
    check_parameters(vars, owner);
    for (const TypedName& v : vars) scope_.push_back(&v);
  }
  void pop_scope(std::size_t n) { scope_.resize(scope_.size() - n); }

  void check_condition(const Condition& c) {
    switch (c.kind) {
      case Condition::Kind::True:
      case Condition::Kind::False:
        return;
      case Condition::Kind::Atom:
        check_atom(c.atom);
        return;
      case Condition::Kind::Equal: {
        Atom where;
        where.predicate = "=";
        where.args = c.terms;
        where.location = c.location;
        for (const Term& t : c.terms) term_types(t, where);
        return;
      }
      case Condition::Kind::Exists:
      case Condition::Kind::Forall:
        push_scope(c.variables, "a quantifier");
        for (const Condition& child : c.children) check_condition(child);
        pop_scope(c.variables.size());
        return;
      default:
        for (const Condition& child : c.children) check_condition(child);
        return;
    }
  }

  void check_probabilities(const Effect& e) {
    // Exact sum while the denominators fit; long double beyond that (only absurd input gets there).
    __int128 num = 0, den = 1;
    bool exact = true;
    long double approx = 0;
    for (const Rational& p : e.probabilities) {
      if (p.num < 0) fail(e.location, "negative probability " + p.str());
      approx += static_cast<long double>(p.num) / static_cast<long double>(p.den);
      if (exact) {
        num = num * p.den + static_cast<__int128>(p.num) * den;
        den = den * p.den;
        __int128 a = num, b = den;
        while (b != 0) {
          const __int128 r = a % b;
          a = b;
          b = r;
        }
        if (a > 1) {
          num /= a;
          den /= a;
        }
        if (den > INT64_MAX || num > INT64_MAX) exact = false;
      }
    }
    const bool above = exact ? num > den : approx > 1.0L + 1e-15L;
    if (above) {
      std::string sum = exact ? (den == 1 ? std::to_string(static_cast<std::int64_t>(num))
                                          : std::to_string(static_cast<std::int64_t>(num)) + "/" +
                                                std::to_string(static_cast<std::int64_t>(den)))
                              : std::to_string(static_cast<double>(approx));
      fail(e.location, "probabilities sum to " + sum + ", more than 1");
    }
  }

  void check_effect(const Effect& e) {
    switch (e.kind) {
      case Effect::Kind::Add:
      case Effect::Kind::Delete:
        check_atom(e.atom);
        return;
      case Effect::Kind::Increase:
      case Effect::Kind::Decrease:
      case Effect::Kind::Assign:
        check_fluent(e.atom);
        check_numeric(e.amount);
        return;
      case Effect::Kind::When:
        check_condition(e.condition);
        break;
      case Effect::Kind::Forall:
        push_scope(e.variables, "a forall effect");
        for (const Effect& child : e.children) check_effect(child);
        pop_scope(e.variables.size());
        return;
      case Effect::Kind::Probabilistic:
        check_probabilities(e);
        break;
      case Effect::Kind::And:
        break;
    }
    for (const Effect& child : e.children) check_effect(child);
  }

  // --- problem and actions --------------------------------------------------------------------
  void check_problem() {
    in_domain_ = false;
    for (const Atom& a : problem_.init) {
      deadline_.check(stage_);
      check_atom(a);
    }
    for (const FluentValue& fv : problem_.init_fluents) check_fluent(fv.fluent);
    check_condition(problem_.goal);
  }

  void check_actions() {
    in_domain_ = true;
    std::unordered_map<std::string, const Action*> seen;
    for (const Action& a : domain_.actions) {
      auto [it, inserted] = seen.emplace(a.name, &a);
      if (!inserted) {
        fail(a.location, "duplicate action '" + a.name + "' (first declared at " + it->second->location.str() + ")");
      }
      push_scope(a.parameters, "the parameters of action '" + a.name + "'");
      check_condition(a.precondition);
      check_effect(a.effect);
      pop_scope(a.parameters.size());
    }
  }

  const Domain& domain_;
  const Problem& problem_;
  std::vector<Diagnostic>& warnings_;
  Deadline& deadline_;
  const std::string stage_ = "checking the problem";
  std::unordered_map<std::string, std::vector<std::string>> parents_;
  std::unordered_map<std::string, std::unordered_set<std::string>> ancestors_;
  std::unordered_map<std::string, const TypedName*> constants_;
  std::unordered_map<std::string, const TypedName*> objects_;
  std::unordered_map<std::string, const Predicate*> predicates_;
  std::unordered_map<std::string, const Predicate*> functions_;
  std::vector<const TypedName*> scope_;
  std::unordered_set<std::string> warned_constants_;
  bool in_domain_ = true;
};

}  // namespace

void check_task(const Domain& domain, const Problem& problem, std::vector<Diagnostic>& warnings, Deadline& deadline) {
  Checker(domain, problem, warnings, deadline).run();
}

}  // namespace riskplan::ppddl::detail
