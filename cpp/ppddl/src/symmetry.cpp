// Interchangeable objects: problem objects that any permutation among them maps the task onto
// itself, and the orbit keys of states they give (GroundModel::canonical_key).
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "ground_internal.hpp"
#include "symmetry.hpp"

namespace riskplan::ppddl::detail {

namespace {

void names_in(const Condition& c, std::set<std::string>& out) {
  for (const auto& t : c.atom.args)
    if (!t.is_variable()) out.insert(t.name);
  for (const auto& t : c.terms)
    if (!t.is_variable()) out.insert(t.name);
  for (const auto& k : c.children) names_in(k, out);
}

void names_in(const NumericExpr& e, std::set<std::string>& out) {
  for (const auto& t : e.fluent.args)
    if (!t.is_variable()) out.insert(t.name);
  for (const auto& k : e.children) names_in(k, out);
}

void names_in(const Effect& e, std::set<std::string>& out) {
  for (const auto& t : e.atom.args)
    if (!t.is_variable()) out.insert(t.name);
  names_in(e.amount, out);
  names_in(e.condition, out);
  for (const auto& k : e.children) names_in(k, out);
}

/// "pred a * c" for atom @p a with @p o written as "*" (arguments in order).
std::string pattern(const std::string& predicate, const std::vector<Term>& args, const std::string& o) {
  std::string s = predicate;
  for (const auto& t : args) s += " " + (t.name == o ? std::string("*") : t.name);
  return s;
}

}  // namespace

std::vector<std::vector<std::string>> interchangeable_objects(const Domain& domain, const Problem& problem) {
  // Names the domain or the goal refers to are fixed by the task, and so are objects of several
  // types (either) and names that are also domain constants.
  std::set<std::string> fixed;
  for (const auto& c : domain.constants) fixed.insert(c.name);
  for (const auto& a : domain.actions) {
    names_in(a.precondition, fixed);
    names_in(a.effect, fixed);
  }
  names_in(problem.goal, fixed);
  std::map<std::string, std::string> type_of;  // candidate -> its one type
  std::map<std::string, int> declared;
  for (const auto& o : problem.objects) ++declared[o.name];
  for (const auto& o : problem.objects)
    if (!fixed.count(o.name) && o.types.size() <= 1 && declared[o.name] == 1)
      type_of[o.name] = o.types.empty() ? std::string("object") : o.types[0];
  // A fact naming two candidates of one type is left out of the argument: those objects are
  // not taken (a permutation could map the fact onto one the problem does not have).
  auto facts = [&](auto&& visit) {
    for (const auto& a : problem.init) visit(a.predicate, a.args, std::string());
    for (const auto& f : problem.init_fluents) visit(f.fluent.predicate, f.fluent.args, "=" + f.value.str());
  };
  facts([&](const std::string&, const std::vector<Term>& args, const std::string&) {
    for (std::size_t i = 0; i < args.size(); ++i)
      for (std::size_t j = i + 1; j < args.size(); ++j) {
        auto a = type_of.find(args[i].name), b = type_of.find(args[j].name);
        if (a != type_of.end() && b != type_of.end() && a->second == b->second) {
          const std::string x = args[i].name, y = args[j].name;
          type_of.erase(x);
          type_of.erase(y);
        }
      }
  });
  // Signature: the initial facts naming the object, with it written "*" (other objects as
  // named); objects of one type with equal signatures are interchangeable.
  std::map<std::string, std::vector<std::string>> sig;
  facts([&](const std::string& pred, const std::vector<Term>& args, const std::string& value) {
    for (const auto& t : args)
      if (type_of.count(t.name)) sig[t.name].push_back(pattern(pred, args, t.name) + value);
  });
  std::map<std::pair<std::string, std::vector<std::string>>, std::vector<std::string>> groups;
  for (const auto& o : problem.objects) {
    auto it = type_of.find(o.name);
    if (it == type_of.end()) continue;
    auto s = sig[o.name];
    std::sort(s.begin(), s.end());
    groups[{it->second, s}].push_back(o.name);
  }
  std::vector<std::vector<std::string>> out;
  for (auto& [key, members] : groups)
    if (members.size() >= 2) out.push_back(std::move(members));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace riskplan::ppddl::detail

namespace riskplan::ppddl {

void GroundModel::Impl::build_symmetry() {
  symmetry_built = true;
  if (symmetry_classes.empty()) return;
  std::unordered_map<std::string, std::uint32_t> id_of;
  for (std::uint32_t o = 0; o < object_names.size(); ++o) id_of.emplace(object_names[o], o);
  const std::uint32_t none = ~std::uint32_t{0};
  object_class.assign(object_names.size(), none);
  for (std::uint32_t k = 0; k < symmetry_classes.size(); ++k)
    for (const auto& name : symmetry_classes[k]) {
      auto it = id_of.find(name);
      if (it != id_of.end()) object_class[it->second] = k;
    }
  // The state's atoms by the class objects they name; a class with an atom naming two of its
  // objects is dropped (the profiles below would not capture that atom).
  std::vector<char> dropped(symmetry_classes.size(), 0);
  std::vector<std::vector<std::pair<std::uint32_t, std::string>>> atoms_of(object_names.size());  // (bit, pattern)
  for (std::uint32_t b = 0; b < atom_names.size(); ++b) {
    const std::string& a = atom_names[b];  // "(pred x y)"
    std::vector<std::string> parts;
    std::string cur;
    for (std::size_t i = 1; i + 1 < a.size(); ++i) {
      if (a[i] == ' ') {
        if (!cur.empty()) parts.push_back(cur);
        cur.clear();
      } else {
        cur.push_back(a[i]);
      }
    }
    if (!cur.empty()) parts.push_back(cur);
    std::vector<std::uint32_t> seen_class;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      auto it = id_of.find(parts[i]);
      if (it == id_of.end() || object_class[it->second] == none) continue;
      const std::uint32_t k = object_class[it->second];
      // Two objects of one class, or objects of two classes, in one atom: the per-class
      // profiles would not capture it, so such classes take no part.
      if (!seen_class.empty()) {
        dropped[k] = 1;
        for (const std::uint32_t q : seen_class) dropped[q] = 1;
      }
      seen_class.push_back(k);
      std::string pat = parts[0];
      for (std::size_t j = 1; j < parts.size(); ++j) pat += " " + (j == i ? std::string("*") : parts[j]);
      atoms_of[it->second].push_back({b, pat});
    }
  }
  std::map<std::string, std::uint32_t> pattern_id;
  sym_atoms_begin.assign(object_names.size() + 1, 0);
  sym_atoms.clear();
  for (std::uint32_t o = 0; o < object_names.size(); ++o) {
    if (object_class[o] != none && dropped[object_class[o]]) object_class[o] = none;
    if (object_class[o] != none)
      for (const auto& [bit, pat] : atoms_of[o]) {
        const auto ins = pattern_id.emplace(pat, static_cast<std::uint32_t>(pattern_id.size()));
        sym_atoms.push_back({bit, ins.first->second});
      }
    sym_atoms_begin[o + 1] = static_cast<std::uint32_t>(sym_atoms.size());
  }
  class_objects_begin.assign(1, 0);
  class_objects.clear();
  // Objects that no state atom names (ippc2008 triangle-tireworld's unconnected locations)
  // cannot tell states apart: left out, and a class with fewer than two others with them.
  for (std::uint32_t k = 0; k < symmetry_classes.size(); ++k) {
    if (dropped[k]) continue;
    const std::size_t before = class_objects.size();
    for (std::uint32_t o = 0; o < object_names.size(); ++o)
      if (object_class[o] == k && sym_atoms_begin[o + 1] > sym_atoms_begin[o]) class_objects.push_back(o);
    if (class_objects.size() - before < 2) {
      class_objects.resize(before);
      continue;
    }
    class_objects_begin.push_back(static_cast<std::uint32_t>(class_objects.size()));
  }
  symmetry_active = !class_objects.empty();
}

bool GroundModel::Impl::canonical_key(mdp::StateId s, std::vector<std::uint64_t>& key) {
  if (!symmetry_built) build_symmetry();
  if (!symmetry_active) return false;
  const std::uint64_t* w = state(s);
  key.assign(w, w + W);
  for (const std::uint32_t o : class_objects)  // the class objects' atoms out (their profiles follow)
    for (auto j = sym_atoms_begin[o]; j < sym_atoms_begin[o + 1]; ++j)
      key[sym_atoms[j].bit >> 6] &= ~(std::uint64_t{1} << (sym_atoms[j].bit & 63));
  // Per class, the sorted profiles (pattern ids of the object's true atoms, sorted, then a
  // separator), appended after the fixed atoms.
  std::vector<std::vector<std::uint32_t>> profiles;
  const std::size_t nk = class_objects_begin.size() - 1;
  for (std::size_t k = 0; k < nk; ++k) {
    profiles.clear();
    for (auto i = class_objects_begin[k]; i < class_objects_begin[k + 1]; ++i) {
      const std::uint32_t o = class_objects[i];
      std::vector<std::uint32_t> p;
      for (auto j = sym_atoms_begin[o]; j < sym_atoms_begin[o + 1]; ++j) {
        const std::uint32_t b = sym_atoms[j].bit;
        if ((w[b >> 6] >> (b & 63)) & 1u) p.push_back(sym_atoms[j].pattern);
      }
      std::sort(p.begin(), p.end());
      profiles.push_back(std::move(p));
    }
    std::sort(profiles.begin(), profiles.end());
    key.push_back(~std::uint64_t{0} - k);  // class separator
    for (const auto& p : profiles) {
      for (const std::uint32_t x : p) key.push_back(x);
      key.push_back(~std::uint64_t{0} >> 1);  // object separator
    }
  }
  return true;
}

}  // namespace riskplan::ppddl

namespace riskplan::ppddl {
bool GroundModel::canonical_key(mdp::StateId s, std::vector<std::uint64_t>& key) {
  return impl_->canonical_key(s, key);
}
const std::vector<std::vector<std::string>>& GroundModel::interchangeable_objects() const {
  return impl_->symmetry_classes;
}
}  // namespace riskplan::ppddl
