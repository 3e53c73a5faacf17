#include "riskplan/ppddl/writer.hpp"

#include <cstddef>
#include <utility>

namespace riskplan::ppddl {

namespace {

/// An S-expression to lay out: a leaf, a parenthesised list, or a pair printed without
/// parentheses (a probability and its outcome).
struct Node {
  enum class Kind { Leaf, List, Pair };
  Kind kind = Kind::Leaf;
  std::string text;
  std::vector<Node> items;
  bool multiline = false;  ///< always one item per line (several probabilistic outcomes)
};

Node leaf(std::string text) { return Node{Node::Kind::Leaf, std::move(text), {}, false}; }
Node list(std::vector<Node> items) { return Node{Node::Kind::List, {}, std::move(items), false}; }
Node list_of(std::string head) { return list({leaf(std::move(head))}); }

constexpr std::size_t line_width = 100;

std::size_t flat_length(const Node& n, std::size_t limit) {
  if (n.kind == Node::Kind::Leaf) return n.text.size();
  std::size_t len = n.kind == Node::Kind::List ? 2 : 0;
  for (std::size_t i = 0; i < n.items.size() && len <= limit; ++i) {
    len += flat_length(n.items[i], limit - std::min(len, limit)) + (i ? 1 : 0);
  }
  return len;
}

void write_flat(const Node& n, std::string& out) {
  if (n.kind == Node::Kind::Leaf) {
    out += n.text;
    return;
  }
  if (n.kind == Node::Kind::List) out += '(';
  for (std::size_t i = 0; i < n.items.size(); ++i) {
    if (i) out += ' ';
    write_flat(n.items[i], out);
  }
  if (n.kind == Node::Kind::List) out += ')';
}

/// Writes n starting at the current column `indent`: on one line when it fits, otherwise the
/// head and its leading leaves on the first line and every further item on its own line.
void write_node(const Node& n, std::size_t indent, std::string& out) {
  if (n.kind == Node::Kind::Leaf || (!n.multiline && indent + flat_length(n, line_width) <= line_width)) {
    write_flat(n, out);
    return;
  }
  if (n.kind == Node::Kind::Pair) {
    std::size_t column = indent;
    for (std::size_t i = 0; i < n.items.size(); ++i) {
      if (i) {
        out += ' ';
        ++column;
      }
      const std::size_t before = out.size();
      write_node(n.items[i], column, out);
      column += out.size() - before;
    }
    return;
  }
  out += '(';
  std::size_t i = 0;
  std::size_t column = indent + 1;
  while (i < n.items.size() && n.items[i].kind == Node::Kind::Leaf) {
    if (i) {
      out += ' ';
      ++column;
    }
    out += n.items[i].text;
    column += n.items[i].text.size();
    ++i;
  }
  const std::size_t child_indent = indent + 2;
  for (; i < n.items.size(); ++i) {
    out += '\n';
    out.append(child_indent, ' ');
    write_node(n.items[i], child_indent, out);
  }
  out += ')';
}

std::string types_text(const std::vector<std::string>& types) {
  if (types.empty()) return "object";
  if (types.size() == 1) return types[0];
  std::string out = "(either";
  for (const std::string& t : types) {
    out += ' ';
    out += t;
  }
  return out + ")";
}

/// Typed names grouped as `a b - t c - u`; an untyped name is written `- object` so that it does
/// not take the type of a following group.
std::vector<Node> typed_items(const std::vector<TypedName>& names) {
  std::vector<Node> items;
  for (std::size_t i = 0; i < names.size();) {
    std::size_t j = i;
    while (j < names.size() && names[j].types == names[i].types) items.push_back(leaf(names[j++].name));
    items.push_back(leaf("-"));
    items.push_back(leaf(types_text(names[i].types)));
    i = j;
  }
  return items;
}

/// Typed names as separate lines of a section: one group `a b - t` per entry.
std::vector<std::string> typed_lines(const std::vector<TypedName>& names) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < names.size();) {
    std::string line;
    std::size_t j = i;
    while (j < names.size() && names[j].types == names[i].types) {
      if (line.size() > line_width - 20) break;
      line += names[j++].name;
      line += ' ';
    }
    line += "- " + types_text(names[i].types);
    lines.push_back(std::move(line));
    i = j;
  }
  return lines;
}

Node atom_node(const Atom& a) {
  Node n = list_of(a.predicate);
  for (const Term& t : a.args) n.items.push_back(leaf(t.name));
  return n;
}

Node condition_node(const Condition& c) {
  switch (c.kind) {
    case Condition::Kind::True:
      return list_of("and");
    case Condition::Kind::False:
      return list_of("or");
    case Condition::Kind::Atom:
      return atom_node(c.atom);
    case Condition::Kind::Equal: {
      Node n = list_of("=");
      for (const Term& t : c.terms) n.items.push_back(leaf(t.name));
      return n;
    }
    case Condition::Kind::Not:
    case Condition::Kind::And:
    case Condition::Kind::Or:
    case Condition::Kind::Imply: {
      const char* head = c.kind == Condition::Kind::Not   ? "not"
                         : c.kind == Condition::Kind::And ? "and"
                         : c.kind == Condition::Kind::Or  ? "or"
                                                          : "imply";
      Node n = list_of(head);
      for (const Condition& child : c.children) n.items.push_back(condition_node(child));
      return n;
    }
    case Condition::Kind::Exists:
    case Condition::Kind::Forall: {
      Node n = list_of(c.kind == Condition::Kind::Exists ? "exists" : "forall");
      n.items.push_back(list(typed_items(c.variables)));
      for (const Condition& child : c.children) n.items.push_back(condition_node(child));
      return n;
    }
  }
  return list_of("and");
}

Node numeric_node(const NumericExpr& e) {
  switch (e.kind) {
    case NumericExpr::Kind::Number:
      return leaf(e.value.str());
    case NumericExpr::Kind::Fluent:
      return atom_node(e.fluent);
    default:
      break;
  }
  const char* head = e.kind == NumericExpr::Kind::Add   ? "+"
                     : e.kind == NumericExpr::Kind::Mul ? "*"
                     : e.kind == NumericExpr::Kind::Div ? "/"
                                                        : "-";  // Sub and Neg
  Node n = list_of(head);
  for (const NumericExpr& child : e.children) n.items.push_back(numeric_node(child));
  return n;
}

Node effect_node(const Effect& e) {
  switch (e.kind) {
    case Effect::Kind::Add:
      return atom_node(e.atom);
    case Effect::Kind::Delete:
      return list({leaf("not"), atom_node(e.atom)});
    case Effect::Kind::And: {
      Node n = list_of("and");
      for (const Effect& child : e.children) n.items.push_back(effect_node(child));
      return n;
    }
    case Effect::Kind::When: {
      Node n = list({leaf("when"), condition_node(e.condition)});
      for (const Effect& child : e.children) n.items.push_back(effect_node(child));
      return n;
    }
    case Effect::Kind::Forall: {
      Node n = list({leaf("forall"), list(typed_items(e.variables))});
      for (const Effect& child : e.children) n.items.push_back(effect_node(child));
      return n;
    }
    case Effect::Kind::Probabilistic: {
      Node n = list_of("probabilistic");
      for (std::size_t i = 0; i < e.children.size(); ++i) {
        const Rational p = i < e.probabilities.size() ? e.probabilities[i] : Rational{0, 1};
        n.items.push_back(Node{Node::Kind::Pair, {}, {leaf(p.str()), effect_node(e.children[i])}, false});
      }
      n.multiline = e.children.size() > 1;
      return n;
    }
    case Effect::Kind::Increase:
    case Effect::Kind::Decrease:
    case Effect::Kind::Assign: {
      const char* head = e.kind == Effect::Kind::Increase   ? "increase"
                         : e.kind == Effect::Kind::Decrease ? "decrease"
                                                            : "assign";
      return list({leaf(head), atom_node(e.atom), numeric_node(e.amount)});
    }
  }
  return list_of("and");
}

void write_formula(const Node& n, std::size_t indent, std::string& out) {
  out.append(indent, ' ');
  write_node(n, indent, out);
}

void write_section(const char* keyword, const std::vector<std::string>& lines, std::string& out) {
  out += "  (";
  out += keyword;
  for (const std::string& line : lines) {
    out += "\n    ";
    out += line;
  }
  out += ")\n";
}

void write_requirements(const std::vector<std::string>& requirements, std::string& out) {
  if (requirements.empty()) return;
  out += "  (:requirements";
  for (const std::string& r : requirements) {
    out += " :";
    out += r;
  }
  out += ")\n";
}

std::vector<std::string> declaration_lines(const std::vector<Predicate>& decls) {
  std::vector<std::string> lines;
  for (const Predicate& p : decls) {
    Node n = list_of(p.name);
    for (Node& item : typed_items(p.parameters)) n.items.push_back(std::move(item));
    std::string line;
    write_flat(n, line);
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace

std::string write_domain(const Domain& d) {
  std::string out;
  out.reserve(4096);
  out += "(define (domain " + d.name + ")\n";
  write_requirements(d.requirements, out);
  if (!d.types.empty()) write_section(":types", typed_lines(d.types), out);
  if (!d.constants.empty()) write_section(":constants", typed_lines(d.constants), out);
  if (!d.predicates.empty()) write_section(":predicates", declaration_lines(d.predicates), out);
  if (!d.functions.empty()) write_section(":functions", declaration_lines(d.functions), out);
  for (const Action& a : d.actions) {
    out += "\n  (:action " + a.name + "\n";
    out += "    :parameters ";
    write_flat(list(typed_items(a.parameters)), out);
    out += '\n';
    if (a.precondition.kind != Condition::Kind::True) {
      out += "    :precondition\n";
      write_formula(condition_node(a.precondition), 6, out);
      out += '\n';
    }
    out += "    :effect\n";
    write_formula(effect_node(a.effect), 6, out);
    out += ")\n";
  }
  out += ")\n";
  return out;
}

std::string write_problem(const Problem& p) {
  std::string out;
  out.reserve(4096);
  out += "(define (problem " + p.name + ")\n";
  out += "  (:domain " + p.domain_name + ")\n";
  write_requirements(p.requirements, out);
  if (!p.objects.empty()) write_section(":objects", typed_lines(p.objects), out);
  std::vector<std::string> init;
  init.reserve(p.init.size() + p.init_fluents.size());
  for (const Atom& a : p.init) {
    std::string line;
    write_flat(atom_node(a), line);
    init.push_back(std::move(line));
  }
  for (const FluentValue& fv : p.init_fluents) {
    std::string line;
    write_flat(list({leaf("="), atom_node(fv.fluent), leaf(fv.value.str())}), line);
    init.push_back(std::move(line));
  }
  write_section(":init", init, out);
  if (p.goal.kind != Condition::Kind::True) {
    out += "  (:goal\n";
    write_formula(condition_node(p.goal), 4, out);
    out += ")\n";
  }
  if (p.goal_reward) out += "  (:goal-reward " + p.goal_reward->str() + ")\n";
  switch (p.metric.kind) {
    case Metric::Kind::None:
      break;
    case Metric::Kind::MinimizeTotalCost:
      out += "  (:metric minimize (total-cost))\n";
      break;
    case Metric::Kind::MaximizeReward:
      out += "  (:metric maximize (reward))\n";
      break;
    case Metric::Kind::MaximizeGoalAchieved:
      out += "  (:metric maximize (goal-achieved))\n";
      break;
    case Metric::Kind::Other:
      out += "  (:metric " + p.metric.text + ")\n";
      break;
  }
  out += ")\n";
  return out;
}

std::string write_comment(const std::string& text) {
  std::string out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out += line.empty() ? ";\n" : "; " + line + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace riskplan::ppddl
