// The PPDDL reader: a hand-written recursive-descent parser of PPDDL 1.0 (the dialect mdpsim
// accepts) from tokens into the AST, syntax only (checker.cpp checks the meaning).

#include <algorithm>
#include <cstdio>
#include <string>
#include <unordered_set>
#include <utility>

#include "parser_internal.hpp"

namespace riskplan::ppddl::detail {

namespace {

const std::vector<std::string>& known_requirements() {
  static const std::vector<std::string> known = {
      "strips", "typing", "negative-preconditions", "disjunctive-preconditions", "equality",
      "existential-preconditions", "universal-preconditions", "quantified-preconditions",
      "conditional-effects", "fluents", "adl", "probabilistic-effects", "rewards", "mdp",
      "action-costs", "numeric-fluents"};
  return known;
}

// ---------------------------------------------------------------------------------------------
// Syntax

class Reader {
 public:
  Reader(const Source& source, std::vector<Diagnostic>& warnings, Deadline& deadline)
      : file_(source.name), tokens_(tokenize(source.text)), warnings_(warnings), deadline_(deadline),
        stage_("reading '" + shorten(source.name) + "'") {
    // Names become Python strings and JSON text: bytes that are not UTF-8 are refused here, where
    // the file and line can be named, rather than failing to decode (or decoding two names to the
    // same replacement text) later. Comments may hold any bytes.
    for (const Token& t : tokens_) {
      if (t.kind != Token::Kind::Symbol) continue;
      const std::size_t bad = invalid_utf8(t.text);
      if (bad == std::string_view::npos) continue;
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(static_cast<unsigned char>(t.text[bad])));
      Token at = t;
      at.column += static_cast<int>(bad);
      fail(at, std::string("byte ") + hex + " in " + describe(t) +
                   " is not valid UTF-8: PPDDL names must be ASCII or UTF-8 text");
    }
  }

  void read(std::vector<Domain>& domains, std::vector<ReadProblem>& problems) {
    while (peek().kind != Token::Kind::End) {
      expect_lparen("'(' to start a definition");
      const Token define = next();
      if (define.kind != Token::Kind::Symbol || !iequals(define.text, "define")) {
        expected("'define'", define);
      }
      const SourceLocation location = loc(define);
      expect_lparen("'(' before 'domain' or 'problem'");
      const Token kind = next();
      if (kind.kind == Token::Kind::Symbol && iequals(kind.text, "domain")) {
        domains.push_back(read_domain(location));
      } else if (kind.kind == Token::Kind::Symbol && iequals(kind.text, "problem")) {
        problems.push_back(read_problem(location));
      } else {
        expected("'domain' or 'problem'", kind);
      }
    }
  }

 private:
  // --- token access ---------------------------------------------------------------------------
  const Token& peek() const { return tokens_[pos_]; }
  const Token& peek_at(std::size_t k) const {
    const std::size_t i = std::min(pos_ + k, tokens_.size() - 1);
    return tokens_[i];
  }
  const Token& next() {
    deadline_.check(stage_);
    const Token& t = tokens_[pos_];
    if (t.kind != Token::Kind::End) ++pos_;
    return t;
  }
  SourceLocation loc(const Token& t) const { return SourceLocation{file_, t.line, t.column}; }

  static std::string describe(const Token& t) {
    switch (t.kind) {
      case Token::Kind::End:
        return "end of file";
      case Token::Kind::LParen:
        return "'('";
      case Token::Kind::RParen:
        return "')'";
      case Token::Kind::Symbol:
        break;
    }
    std::string text(t.text.substr(0, 40));
    if (t.text.size() > 40) text += "...";
    // Keep messages printable whatever bytes the input held.
    for (char& c : text) {
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    }
    return "'" + text + "'";
  }

  [[noreturn]] void fail(const Token& t, const std::string& message) const { throw ParseError(loc(t), message); }
  [[noreturn]] void expected(const std::string& what, const Token& t) const {
    fail(t, "expected " + what + ", found " + describe(t));
  }
  void warn(const Token& t, std::string message) { warnings_.push_back(Diagnostic{loc(t), std::move(message)}); }

  void expect_lparen(const char* what) {
    const Token& t = next();
    if (t.kind != Token::Kind::LParen) expected(what, t);
  }
  void expect_rparen(const char* what) {
    const Token& t = next();
    if (t.kind != Token::Kind::RParen) expected(what, t);
  }
  bool at_rparen() const { return peek().kind == Token::Kind::RParen; }
  bool at_symbol(std::string_view keyword) const {
    return peek().kind == Token::Kind::Symbol && iequals(peek().text, keyword);
  }

  /// A name: text that is not a variable, keyword or number. A name may contain '-' but not
  /// start with it (as in mdpsim, whose names start with a letter).
  static bool is_name_text(std::string_view text) {
    if (text.empty()) return false;
    const char c = text[0];
    return c != '?' && c != ':' && c != '-' && !looks_numeric(text);
  }
  static bool is_name(const Token& t) { return t.kind == Token::Kind::Symbol && is_name_text(t.text); }
  std::string read_name(const char* what) {
    const Token& t = next();
    if (!is_name(t)) expected(what, t);
    return lower(t.text);
  }

  /// Guards the recursive productions against stack overflow on deeply nested input.
  class DepthGuard {
   public:
    DepthGuard(Reader& reader, const Token& t) : reader_(reader) {
      if (++reader_.depth_ > max_nesting_depth) {
        reader_.fail(t, "nesting deeper than " + std::to_string(max_nesting_depth) + " levels");
      }
    }
    ~DepthGuard() { --reader_.depth_; }
    DepthGuard(const DepthGuard&) = delete;
    DepthGuard& operator=(const DepthGuard&) = delete;

   private:
    Reader& reader_;
  };

  // --- shared pieces --------------------------------------------------------------------------
  void read_requirements(std::vector<std::string>& out) {
    while (!at_rparen()) {
      const Token& t = next();
      if (t.kind != Token::Kind::Symbol || t.text[0] != ':' || t.text.size() == 1) {
        expected("a requirement flag such as ':strips'", t);
      }
      std::string flag = lower(t.text.substr(1));
      const auto& known = known_requirements();
      if (std::find(known.begin(), known.end(), flag) == known.end()) {
        fail(t, "unknown requirement '" + lower(t.text) + "'");
      }
      if (std::find(out.begin(), out.end(), flag) != out.end()) {
        warn(t, "duplicate requirement ':" + flag + "' ignored");
        continue;
      }
      out.push_back(std::move(flag));
    }
    next();
  }

  /// A type after '-': a name or `(either t1 t2 ...)`.
  std::vector<std::string> read_type_spec() {
    const Token& t = peek();
    if (t.kind == Token::Kind::LParen) {
      next();
      const Token& either = next();
      if (either.kind != Token::Kind::Symbol || !iequals(either.text, "either")) expected("'either'", either);
      std::vector<std::string> types;
      while (!at_rparen()) types.push_back(read_name("a type name"));
      next();
      if (types.empty()) fail(either, "'either' needs at least one type");
      return types;
    }
    return {read_name("a type name after '-'")};
  }

  /// Reads `name... - type name... - type name...` up to and including the closing ')'.
  /// Accepts the sloppy `name- type` (a name glued to the dash) and `name -type` (the dash glued
  /// to the type; no name starts with '-', so mdpsim reads `?loc -zone` as `?loc - zone` too),
  /// each with a warning.
  std::vector<TypedName> read_typed_list(bool variables) {
    const char* what = variables ? "a variable such as '?x'" : "a name";
    std::vector<TypedName> out;
    std::size_t untyped_from = 0;
    auto assign = [&](const Token& dash, std::vector<std::string> types) {
      if (untyped_from == out.size()) fail(dash, std::string("expected ") + what + " before '-'");
      if (types.size() == 1 && types[0] == "object") types.clear();
      for (std::size_t i = untyped_from; i < out.size(); ++i) out[i].types = types;
      untyped_from = out.size();
    };
    while (true) {
      const Token& t = next();
      if (t.kind == Token::Kind::RParen) break;
      if (t.kind != Token::Kind::Symbol) expected(std::string(what) + ", '-' or ')'", t);
      if (t.text == "-") {
        assign(t, read_type_spec());
        continue;
      }
      if (t.text[0] == '-' && !looks_numeric(t.text)) {
        const std::string_view type = t.text.substr(1);
        if (!is_name_text(type)) expected("a type name after '-'", t);
        assign(t, {lower(type)});
        warn(t, "missing space after '-' in '" + std::string(t.text) + "'; read as '- " + std::string(type) + "'");
        continue;
      }
      std::string_view text = t.text;
      const bool glued = text.size() > 1 && text.back() == '-';
      if (glued) text.remove_suffix(1);
      const bool ok = variables ? (text.size() > 1 && text[0] == '?') : is_name_text(text);
      if (!ok) expected(what, t);
      out.push_back(TypedName{lower(text), {}, loc(t)});
      if (glued) {
        warn(t, "missing space before '-' in '" + std::string(t.text) + "'; read as '" + std::string(text) + " -'");
        assign(t, read_type_spec());
      }
    }
    return out;
  }

  Term read_term() {
    const Token& t = next();
    if (t.kind != Token::Kind::Symbol || t.text[0] == ':' || looks_numeric(t.text) || t.text[0] == '-' ||
        (t.text[0] == '?' && t.text.size() == 1)) {
      expected("a term (a variable or an object name)", t);
    }
    return Term{lower(t.text)};
  }

  /// After the predicate name: terms up to and including ')'.
  void read_atom_args(Atom& atom) {
    while (!at_rparen()) atom.args.push_back(read_term());
    next();
  }

  /// `(name term...)`, or a bare `name` for a 0-ary atom (with a warning naming `what`).
  Atom read_atom(const char* what) {
    const Token& t = peek();
    Atom atom;
    atom.location = loc(t);
    if (t.kind == Token::Kind::Symbol && is_name(t)) {
      next();
      atom.predicate = lower(t.text);
      warn(t, std::string(what) + " '" + std::string(t.text) + "' written without parentheses; read as '(" +
                  std::string(t.text) + ")'");
      return atom;
    }
    expect_lparen(what);
    atom.predicate = read_name("a name");
    read_atom_args(atom);
    return atom;
  }

  // --- conditions -----------------------------------------------------------------------------
  Condition read_condition() {
    const Token& first = peek();
    DepthGuard guard(*this, first);
    Condition c;
    c.location = loc(first);
    if (first.kind == Token::Kind::Symbol) {
      if (!is_name(first)) expected("a condition", first);
      c.kind = Condition::Kind::Atom;
      c.atom = read_atom("0-ary atom");
      return c;
    }
    if (first.kind != Token::Kind::LParen) expected("a condition", first);
    next();
    if (at_rparen()) {  // `()`: the empty conjunction
      next();
      c.kind = Condition::Kind::And;
      return c;
    }
    const Token& head = next();
    if (head.kind != Token::Kind::Symbol) expected("a connective or predicate name", head);
    if (iequals(head.text, "and") || iequals(head.text, "or")) {
      c.kind = iequals(head.text, "and") ? Condition::Kind::And : Condition::Kind::Or;
      while (!at_rparen()) c.children.push_back(read_condition());
      next();
    } else if (iequals(head.text, "not")) {
      c.kind = Condition::Kind::Not;
      c.children.push_back(read_condition());
      expect_rparen("')' after the formula of 'not'");
    } else if (iequals(head.text, "imply")) {
      c.kind = Condition::Kind::Imply;
      c.children.push_back(read_condition());
      c.children.push_back(read_condition());
      expect_rparen("')' after the two formulas of 'imply'");
    } else if (iequals(head.text, "exists") || iequals(head.text, "forall")) {
      c.kind = iequals(head.text, "exists") ? Condition::Kind::Exists : Condition::Kind::Forall;
      expect_lparen("'(' before the quantified variables");
      c.variables = read_typed_list(true);
      c.children.push_back(read_condition());
      expect_rparen("')' after the body of the quantifier");
    } else if (head.text == "=") {
      c.kind = Condition::Kind::Equal;
      c.terms.push_back(read_term());
      c.terms.push_back(read_term());
      expect_rparen("')' after the two terms of '='");
    } else {
      if (!is_name(head)) expected("a connective or predicate name", head);
      c.kind = Condition::Kind::Atom;
      c.atom.predicate = lower(head.text);
      c.atom.location = c.location;
      read_atom_args(c.atom);
    }
    return c;
  }

  // --- numeric expressions ------------------------------------------------------------------
  Rational read_number(const char* what) {
    const Token& t = next();
    Rational r;
    if (t.kind != Token::Kind::Symbol || !looks_numeric(t.text)) expected(what, t);
    if (!parse_rational(t.text, r)) fail(t, "invalid number '" + std::string(t.text.substr(0, 40)) + "'");
    return r;
  }

  /// `(f term...)`, or a bare `f` (with a warning) for a 0-ary fluent.
  Atom read_fluent() {
    const Token& t = peek();
    if (t.kind == Token::Kind::Symbol && is_name(t)) {
      Atom atom;
      atom.location = loc(t);
      atom.predicate = lower(t.text);
      next();
      warn(t, "fluent '" + std::string(t.text) + "' written without parentheses; read as '(" +
                  std::string(t.text) + ")'");
      return atom;
    }
    Atom atom;
    atom.location = loc(t);
    expect_lparen("a fluent such as '(reward)'");
    atom.predicate = read_name("a function name");
    read_atom_args(atom);
    return atom;
  }

  NumericExpr read_numeric() {
    const Token& first = peek();
    DepthGuard guard(*this, first);
    NumericExpr e;
    e.location = loc(first);
    if (first.kind == Token::Kind::Symbol && looks_numeric(first.text)) {
      e.kind = NumericExpr::Kind::Number;
      e.value = read_number("a number");
      return e;
    }
    if (first.kind == Token::Kind::LParen) {
      const Token& head = peek_at(1);
      if (head.kind == Token::Kind::Symbol &&
          (head.text == "+" || head.text == "-" || head.text == "*" || head.text == "/")) {
        next();
        next();
        while (!at_rparen()) e.children.push_back(read_numeric());
        next();
        const std::size_t n = e.children.size();
        if (head.text == "-" && n == 1) {
          e.kind = NumericExpr::Kind::Neg;
        } else {
          if (n < 2 || ((head.text == "-" || head.text == "/") && n != 2)) {
            fail(head, "wrong number of operands for '" + std::string(head.text) + "'");
          }
          e.kind = head.text == "+"   ? NumericExpr::Kind::Add
                   : head.text == "-" ? NumericExpr::Kind::Sub
                   : head.text == "*" ? NumericExpr::Kind::Mul
                                      : NumericExpr::Kind::Div;
        }
        return e;
      }
    } else if (!(first.kind == Token::Kind::Symbol && is_name(first))) {
      expected("a number or a numeric expression", first);
    }
    e.kind = NumericExpr::Kind::Fluent;
    e.fluent = read_fluent();
    return e;
  }

  // --- effects --------------------------------------------------------------------------------
  Effect read_effect() {
    const Token& first = peek();
    DepthGuard guard(*this, first);
    Effect e;
    e.location = loc(first);
    if (first.kind == Token::Kind::Symbol) {
      if (!is_name(first)) expected("an effect", first);
      e.kind = Effect::Kind::Add;
      e.atom = read_atom("0-ary atom");
      return e;
    }
    if (first.kind != Token::Kind::LParen) expected("an effect", first);
    next();
    if (at_rparen()) {  // `()`: no change
      next();
      e.kind = Effect::Kind::And;
      return e;
    }
    const Token& head = next();
    if (head.kind != Token::Kind::Symbol) expected("an effect keyword or predicate name", head);
    if (iequals(head.text, "and")) {
      e.kind = Effect::Kind::And;
      while (!at_rparen()) e.children.push_back(read_effect());
      next();
    } else if (iequals(head.text, "not")) {
      e.kind = Effect::Kind::Delete;
      e.atom = read_atom("0-ary atom");
      expect_rparen("')' after the atom of 'not'");
    } else if (iequals(head.text, "when")) {
      e.kind = Effect::Kind::When;
      e.condition = read_condition();
      e.children.push_back(read_effect());
      expect_rparen("')' after the effect of 'when'");
    } else if (iequals(head.text, "forall")) {
      e.kind = Effect::Kind::Forall;
      expect_lparen("'(' before the quantified variables");
      e.variables = read_typed_list(true);
      e.children.push_back(read_effect());
      expect_rparen("')' after the effect of 'forall'");
    } else if (iequals(head.text, "probabilistic")) {
      e.kind = Effect::Kind::Probabilistic;
      while (!at_rparen()) {
        e.probabilities.push_back(read_number("a probability"));
        e.children.push_back(read_effect());
      }
      next();
    } else if (iequals(head.text, "increase") || iequals(head.text, "decrease") || iequals(head.text, "assign")) {
      e.kind = iequals(head.text, "increase")   ? Effect::Kind::Increase
               : iequals(head.text, "decrease") ? Effect::Kind::Decrease
                                                : Effect::Kind::Assign;
      e.atom = read_fluent();
      e.amount = read_numeric();
      expect_rparen("')' after the amount");
    } else {
      if (!is_name(head)) expected("an effect keyword or predicate name", head);
      e.kind = Effect::Kind::Add;
      e.atom.predicate = lower(head.text);
      e.atom.location = e.location;
      read_atom_args(e.atom);
    }
    return e;
  }

  // --- domain ---------------------------------------------------------------------------------
  std::vector<Predicate> read_declarations(bool functions) {
    std::vector<Predicate> out;
    while (!at_rparen()) {
      const Token& open = peek();
      expect_lparen(functions ? "'(' to start a function declaration" : "'(' to start a predicate declaration");
      Predicate p;
      p.location = loc(open);
      p.name = read_name(functions ? "a function name" : "a predicate name");
      p.parameters = read_typed_list(true);
      if (functions && at_symbol("-")) {  // PDDL 3.1 `(f) - number`
        next();
        const Token& type = next();
        if (type.kind != Token::Kind::Symbol || !iequals(type.text, "number")) expected("'number'", type);
      }
      out.push_back(std::move(p));
    }
    next();
    return out;
  }

  Action read_action(const Token& keyword) {
    Action a;
    a.location = loc(keyword);
    a.name = read_name("an action name");
    a.precondition.kind = Condition::Kind::True;
    a.precondition.location = a.location;
    a.effect.kind = Effect::Kind::And;
    a.effect.location = a.location;
    bool have_parameters = false, have_precondition = false, have_effect = false;
    while (!at_rparen()) {
      const Token& key = next();
      if (key.kind != Token::Kind::Symbol) expected("':parameters', ':precondition' or ':effect'", key);
      auto once = [&](bool& seen) {
        if (seen) fail(key, "duplicate " + lower(key.text) + " in action '" + a.name + "'");
        seen = true;
      };
      if (iequals(key.text, ":parameters")) {
        once(have_parameters);
        expect_lparen("'(' before the parameters");
        a.parameters = read_typed_list(true);
      } else if (iequals(key.text, ":precondition")) {
        once(have_precondition);
        a.precondition = read_condition();
      } else if (iequals(key.text, ":effect")) {
        once(have_effect);
        a.effect = read_effect();
      } else {
        expected("':parameters', ':precondition' or ':effect'", key);
      }
    }
    next();
    return a;
  }

  Domain read_domain(const SourceLocation& location) {
    Domain d;
    d.location = location;
    d.name = read_name("a domain name");
    expect_rparen("')' after the domain name");
    while (true) {
      const Token& open = next();
      if (open.kind == Token::Kind::RParen) break;
      if (open.kind != Token::Kind::LParen) expected("'(' to start a domain section or ')' to end the domain", open);
      const Token& key = next();
      if (key.kind != Token::Kind::Symbol) expected("a domain section keyword such as ':action'", key);
      if (iequals(key.text, ":requirements")) {
        read_requirements(d.requirements);
      } else if (iequals(key.text, ":types")) {
        for (TypedName& t : read_typed_list(false)) {
          if (t.name != "object") d.types.push_back(std::move(t));
        }
      } else if (iequals(key.text, ":constants")) {
        for (TypedName& t : read_typed_list(false)) d.constants.push_back(std::move(t));
      } else if (iequals(key.text, ":predicates")) {
        for (Predicate& p : read_declarations(false)) d.predicates.push_back(std::move(p));
      } else if (iequals(key.text, ":functions")) {
        for (Predicate& p : read_declarations(true)) d.functions.push_back(std::move(p));
      } else if (iequals(key.text, ":action")) {
        d.actions.push_back(read_action(key));
      } else {
        fail(key, "unknown domain section " + describe(key) +
                      " (expected :requirements, :types, :constants, :predicates, :functions or :action)");
      }
    }
    return d;
  }

  // --- problem --------------------------------------------------------------------------------
  /// Hashes and compares atoms of p.init by index, so that duplicates are found without building
  /// a key string per atom.
  struct InitAtomHash {
    const std::vector<Atom>* atoms;
    std::size_t operator()(std::size_t i) const {
      const Atom& a = (*atoms)[i];
      std::size_t h = std::hash<std::string>()(a.predicate);
      for (const Term& t : a.args) h = h * 1000003u ^ std::hash<std::string>()(t.name);
      return h;
    }
  };
  struct InitAtomEqual {
    const std::vector<Atom>* atoms;
    bool operator()(std::size_t i, std::size_t j) const {
      const Atom& a = (*atoms)[i];
      const Atom& b = (*atoms)[j];
      return a.predicate == b.predicate && a.args == b.args;
    }
  };

  void read_init(Problem& p) {
    std::unordered_set<std::size_t, InitAtomHash, InitAtomEqual> seen(64, InitAtomHash{&p.init}, InitAtomEqual{&p.init});
    while (!at_rparen()) {
      const Token& first = peek();
      if (first.kind == Token::Kind::LParen && peek_at(1).kind == Token::Kind::Symbol && peek_at(1).text == "=") {
        next();
        next();
        FluentValue fv;
        fv.fluent = read_fluent();
        fv.value = read_number("a number");
        expect_rparen("')' after the fluent value");
        p.init_fluents.push_back(std::move(fv));
        continue;
      }
      if (first.kind == Token::Kind::LParen && peek_at(1).kind == Token::Kind::Symbol) {
        const std::string_view head = peek_at(1).text;
        if (iequals(head, "not") || iequals(head, "and") || iequals(head, "probabilistic") ||
            iequals(head, "forall") || iequals(head, "when") || iequals(head, "oneof")) {
          fail(peek_at(1), "'" + lower(head) + "' is not supported in :init (list the true atoms)");
        }
      }
      if (first.kind != Token::Kind::LParen && !(first.kind == Token::Kind::Symbol && is_name(first))) {
        expected("an atom or ')' to end :init", first);
      }
      p.init.push_back(read_atom("0-ary atom"));
      if (!seen.insert(p.init.size() - 1).second) {
        warn(first, "duplicate atom '" + atom_text(p.init.back()) + "' in :init ignored");
        p.init.pop_back();
      }
    }
    next();
  }

  void read_goal(Problem& p, const Token& keyword) {
    std::vector<Condition> formulas;
    while (!at_rparen()) formulas.push_back(read_condition());
    next();
    if (formulas.empty()) fail(keyword, "':goal' needs a formula");
    if (formulas.size() == 1) {
      p.goal = std::move(formulas[0]);
      return;
    }
    warn(keyword, "':goal' lists " + std::to_string(formulas.size()) +
                      " formulas without 'and'; read as their conjunction");
    p.goal.kind = Condition::Kind::And;
    p.goal.location = loc(keyword);
    p.goal.children = std::move(formulas);
  }

  /// Canonical text of tokens [from, to): lower case, single spaces, none inside parentheses.
  std::string canonical_text(std::size_t from, std::size_t to) const {
    std::string out;
    for (std::size_t i = from; i < to; ++i) {
      const Token& t = tokens_[i];
      if (!out.empty() && out.back() != '(' && t.kind != Token::Kind::RParen) out += ' ';
      out += t.kind == Token::Kind::Symbol ? lower(t.text) : std::string(t.text);
    }
    return out;
  }

  void read_metric(Problem& p, const Token& keyword) {
    p.metric.location = loc(keyword);
    const std::size_t start = pos_;
    const Token& direction = next();
    if (direction.kind != Token::Kind::Symbol ||
        !(iequals(direction.text, "minimize") || iequals(direction.text, "maximize"))) {
      expected("'minimize' or 'maximize'", direction);
    }
    const bool maximize = iequals(direction.text, "maximize");
    const NumericExpr e = read_numeric();
    const std::size_t end = pos_;
    expect_rparen("')' after the metric");
    const bool fluent0 = e.kind == NumericExpr::Kind::Fluent && e.fluent.args.empty();
    const std::string& f = e.fluent.predicate;
    if (fluent0 && maximize && f == "reward") {
      p.metric.kind = Metric::Kind::MaximizeReward;
    } else if (fluent0 && !maximize && f == "total-cost") {
      p.metric.kind = Metric::Kind::MinimizeTotalCost;
    } else if (fluent0 && maximize && f == "goal-achieved") {
      p.metric.kind = Metric::Kind::MaximizeGoalAchieved;
    } else {
      p.metric.kind = Metric::Kind::Other;
      p.metric.text = canonical_text(start, end);
    }
  }

  ReadProblem read_problem(const SourceLocation& location) {
    ReadProblem rp;
    Problem& p = rp.problem;
    p.location = location;
    p.name = read_name("a problem name");
    expect_rparen("')' after the problem name");
    bool have_domain = false, have_objects = false, have_init = false, have_goal = false, have_reward = false,
         have_metric = false;
    p.goal.kind = Condition::Kind::True;
    p.goal.location = location;
    while (true) {
      const Token& open = next();
      if (open.kind == Token::Kind::RParen) break;
      if (open.kind != Token::Kind::LParen) expected("'(' to start a problem section or ')' to end the problem", open);
      const Token& key = next();
      if (key.kind != Token::Kind::Symbol) expected("a problem section keyword such as ':init'", key);
      auto once = [&](bool& seen) {
        if (seen) fail(key, "duplicate " + lower(key.text) + " section");
        seen = true;
      };
      if (iequals(key.text, ":domain")) {
        once(have_domain);
        rp.domain_name_location = loc(peek());
        p.domain_name = read_name("a domain name");
        expect_rparen("')' after the domain name");
      } else if (iequals(key.text, ":requirements")) {
        read_requirements(p.requirements);
      } else if (iequals(key.text, ":objects")) {
        once(have_objects);
        p.objects = read_typed_list(false);
      } else if (iequals(key.text, ":init")) {
        once(have_init);
        read_init(p);
      } else if (iequals(key.text, ":goal")) {
        once(have_goal);
        read_goal(p, key);
      } else if (iequals(key.text, ":goal-reward")) {
        once(have_reward);
        p.goal_reward = read_number("a number");
        expect_rparen("')' after the goal reward");
      } else if (iequals(key.text, ":metric")) {
        once(have_metric);
        read_metric(p, key);
      } else {
        fail(key, "unknown problem section " + describe(key) +
                      " (expected :domain, :requirements, :objects, :init, :goal, :goal-reward or :metric)");
      }
    }
    if (!have_domain) throw ParseError(location, "problem '" + p.name + "' has no (:domain ...) section");
    return rp;
  }

  const std::string& file_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::vector<Diagnostic>& warnings_;
  Deadline& deadline_;
  std::string stage_;  // for ParseBudgetExceeded
};

}  // namespace

void read_source(const Source& source, std::vector<Diagnostic>& warnings, std::vector<Domain>& domains,
                 std::vector<ReadProblem>& problems, Deadline& deadline) {
  Reader(source, warnings, deadline).read(domains, problems);
}

}  // namespace riskplan::ppddl::detail
