#include "riskplan/mdp/graph.hpp"

#include <stdexcept>

#include "detail.hpp"

namespace riskplan::mdp {

std::vector<std::uint8_t> reachable_states(const ExplicitMdp& m, StateId from) {
  const std::size_t n = m.num_states();
  std::vector<std::uint8_t> seen(n, 0);
  if (from >= n) throw std::invalid_argument("reachable_states: state " + std::to_string(from) + " out of range");
  std::vector<StateId> queue{from};
  seen[from] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const StateId s = queue[head];
    for (auto t = m.choice_begin[m.state_begin[s]]; t < m.choice_begin[m.state_begin[s + 1]]; ++t) {
      const StateId u = m.target[t];
      if (!seen[u]) {
        seen[u] = 1;
        queue.push_back(u);
      }
    }
  }
  return seen;
}

SccDecomposition strongly_connected_components(const ExplicitMdp& m, const std::vector<std::uint8_t>* choice_enabled,
                                               const std::vector<std::uint8_t>* no_successors) {
  const auto n = static_cast<std::uint32_t>(m.num_states());
  if (choice_enabled && choice_enabled->size() != m.num_choices())
    throw std::invalid_argument("strongly_connected_components: choice_enabled must have one flag per choice");
  if (no_successors && no_successors->size() != n)
    throw std::invalid_argument("strongly_connected_components: no_successors must have one flag per state");
  // Edges of state s are its choices' transitions; with a choice mask, map transition -> choice.
  std::vector<std::uint8_t> tmask;
  if (choice_enabled) {
    tmask.assign(m.num_transitions(), 0);
    for (std::size_t k = 0; k < m.num_choices(); ++k)
      if ((*choice_enabled)[k])
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) tmask[t] = 1;
  }
  const std::vector<std::uint64_t> tb = detail::state_transition_begin(m);
  auto eb = [&](std::uint32_t v) -> std::uint64_t { return tb[v]; };
  auto ee = [&](std::uint32_t v) -> std::uint64_t {
    if (no_successors && (*no_successors)[v]) return tb[v];
    return tb[v + 1];
  };
  auto et = [&](std::uint64_t t) -> std::int64_t {
    if (!tmask.empty() && !tmask[t]) return -1;
    return m.target[t];
  };
  auto c = detail::tarjan(n, eb, ee, et, [](std::uint32_t) { return true; });
  SccDecomposition out;
  out.component = std::move(c.comp);
  out.begin = std::move(c.begin);
  out.states.assign(c.nodes.begin(), c.nodes.end());
  return out;
}

namespace {
/// Whether the component @p id with members [first, last) reaches the goal: it holds a goal state
/// or a transition into an earlier component that does (components come successors first, and
/// the members of one reach each other). @p comp: component per state; @p reach: per earlier component.
/// @p tb: per state, where its transitions begin (detail::state_transition_begin).
template <class It>
std::uint8_t component_reaches_goal(const ExplicitMdp& m, const std::uint64_t* tb, std::uint32_t id, It first, It last,
                                    const std::uint32_t* comp, const std::vector<std::uint8_t>& reach) {
  for (It it = first; it != last; ++it) {
    const StateId s = *it;
    if (m.is_goal(s)) return 1;
    const auto t1 = tb[s + 1];
    for (auto t = tb[s]; t < t1; ++t) {
      const std::uint32_t cx = comp[m.target[t]];
      if (cx < id && reach[cx]) return 1;
    }
  }
  return 0;
}
}  // namespace

namespace detail {
std::vector<std::uint64_t> state_transition_begin(const ExplicitMdp& m) {
  const std::size_t n = m.num_states();
  std::vector<std::uint64_t> tb(n + 1);
  const auto* sb = m.state_begin.data();
  const auto* cb = m.choice_begin.data();
  for (std::size_t s = 0; s <= n; ++s) tb[s] = cb[sb[s]];  // sb increases: a forward gather
  return tb;
}

SccDecomposition scc_and_prob0(const ExplicitMdp& m, std::vector<std::uint8_t>& p0) {
  const auto n = static_cast<std::uint32_t>(m.num_states());
  std::vector<std::uint8_t> reach;  // per component: reaches the goal
  reach.reserve(n);
  // One read per state for its transition range instead of two dependent ones (state_begin,
  // then choice_begin): Tarjan opens the states in graph order, so both would be cache misses.
  const std::vector<std::uint64_t> tbv = state_transition_begin(m);
  const std::uint64_t* tb = tbv.data();
  const StateId* target = m.target.data();
  auto eb = [&](std::uint32_t v) -> std::uint64_t { return tb[v]; };
  auto ee = [&](std::uint32_t v) -> std::uint64_t { return tb[v + 1]; };
  auto et = [&](std::uint64_t t) -> std::int64_t { return target[t]; };
  auto on_component = [&](std::uint32_t id, const std::uint32_t* first, const std::uint32_t* last,
                          const std::uint32_t* comp) { reach.push_back(component_reaches_goal(m, tb, id, first, last, comp, reach)); };
  auto c = tarjan(n, eb, ee, et, [](std::uint32_t) { return true; }, on_component);
  p0.resize(n);
  for (std::uint32_t s = 0; s < n; ++s) p0[s] = !reach[c.comp[s]];
  SccDecomposition out;
  out.component = std::move(c.comp);
  out.begin = std::move(c.begin);
  out.states.assign(c.nodes.begin(), c.nodes.end());
  return out;
}
}  // namespace detail

namespace {
// Reverse graph: for each state, the transitions entering it (by transition index) and the
// owner state of each transition.
struct Reverse {
  std::vector<std::uint64_t> begin;
  std::vector<std::uint64_t> trans;
  std::vector<StateId> owner;        // per transition: source state
  std::vector<std::uint32_t> choice; // per transition: global choice
};
Reverse reverse_graph(const ExplicitMdp& m) {
  Reverse r;
  const std::size_t n = m.num_states(), nt = m.num_transitions();
  r.begin.assign(n + 1, 0);
  r.owner.resize(nt);
  r.choice.resize(nt);
  for (std::size_t s = 0; s < n; ++s)
    for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k)
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        r.owner[t] = static_cast<StateId>(s);
        r.choice[t] = static_cast<std::uint32_t>(k);
        ++r.begin[m.target[t] + 1];
      }
  for (std::size_t s = 0; s < n; ++s) r.begin[s + 1] += r.begin[s];
  r.trans.resize(nt);
  std::vector<std::uint64_t> fill(r.begin.begin(), r.begin.end() - 1);
  for (std::size_t t = 0; t < nt; ++t) r.trans[fill[m.target[t]]++] = t;
  return r;
}
}  // namespace

std::vector<std::uint8_t> prob0_max(const ExplicitMdp& m) {
  const std::size_t n = m.num_states();
  const Reverse r = reverse_graph(m);
  std::vector<std::uint8_t> reach(n, 0);
  std::vector<StateId> queue;
  for (std::size_t s = 0; s < n; ++s)
    if (m.is_goal(static_cast<StateId>(s))) {
      reach[s] = 1;
      queue.push_back(static_cast<StateId>(s));
    }
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (auto i = r.begin[queue[h]]; i < r.begin[queue[h] + 1]; ++i) {
      const StateId p = r.owner[r.trans[i]];
      if (!reach[p]) {
        reach[p] = 1;
        queue.push_back(p);
      }
    }
  for (auto& x : reach) x = !x;
  return reach;
}

std::vector<std::uint8_t> prob0_max(const ExplicitMdp& m, const SccDecomposition& scc) {
  const std::size_t n = m.num_states();
  if (scc.component.size() != n || scc.states.size() != n)
    throw std::invalid_argument("prob0_max: the SCC decomposition must cover all " + std::to_string(n) +
                                " states of the model (got " + std::to_string(scc.states.size()) + ")");
  const std::size_t nc = scc.num_components();
  std::vector<std::uint8_t> reach;
  reach.reserve(nc);
  const std::vector<std::uint64_t> tb = detail::state_transition_begin(m);
  for (std::size_t c = 0; c < nc; ++c)
    reach.push_back(component_reaches_goal(m, tb.data(), static_cast<std::uint32_t>(c), scc.states.begin() + scc.begin[c],
                                           scc.states.begin() + scc.begin[c + 1], scc.component.data(), reach));
  std::vector<std::uint8_t> p0(n);
  for (std::size_t s = 0; s < n; ++s) p0[s] = !reach[scc.component[s]];
  return p0;
}

std::vector<std::uint8_t> prob1_max(const ExplicitMdp& m) {
  // Greatest fixpoint over U of: states that reach the goal with positive probability using
  // only choices whose successors all stay in U.
  const std::size_t n = m.num_states();
  const Reverse r = reverse_graph(m);
  std::vector<std::uint8_t> u(n, 1);
  for (;;) {
    std::vector<std::uint8_t> good(m.num_choices(), 0);
    for (std::size_t s = 0; s < n; ++s) {
      if (!u[s]) continue;
      for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
        bool stays = true;
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1] && stays; ++t) stays = u[m.target[t]];
        good[k] = stays;
      }
    }
    std::vector<std::uint8_t> v(n, 0);
    std::vector<StateId> queue;
    for (std::size_t s = 0; s < n; ++s)
      if (m.is_goal(static_cast<StateId>(s)) && u[s]) {
        v[s] = 1;
        queue.push_back(static_cast<StateId>(s));
      }
    for (std::size_t h = 0; h < queue.size(); ++h)
      for (auto i = r.begin[queue[h]]; i < r.begin[queue[h] + 1]; ++i) {
        const auto t = r.trans[i];
        const StateId p = r.owner[t];
        if (!v[p] && u[p] && good[r.choice[t]]) {
          v[p] = 1;
          queue.push_back(p);
        }
      }
    if (v == u) return u;
    u = std::move(v);
  }
}

std::vector<std::uint8_t> prob1_min(const ExplicitMdp& m) {
  // A policy avoids the goal with positive probability from s iff s can reach, through non-goal
  // states, the set E of states with a policy that avoids the goal forever (greatest fixpoint of
  // non-goal states that are dead ends or have a choice staying in E). Prob1A is the complement.
  const std::size_t n = m.num_states();
  // E: greatest fixpoint of non-goal states with a choice staying in E, or no choice at all.
  std::vector<std::uint8_t> e(n, 0);
  for (std::size_t s = 0; s < n; ++s) e[s] = !m.is_goal(static_cast<StateId>(s));
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t s = 0; s < n; ++s) {
      if (!e[s] || m.num_choices(static_cast<StateId>(s)) == 0) continue;
      bool any = false;
      for (auto k = m.state_begin[s]; k < m.state_begin[s + 1] && !any; ++k) {
        bool stays = true;
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1] && stays; ++t) stays = e[m.target[t]];
        any = stays;
      }
      if (!any) {
        e[s] = 0;
        changed = true;
      }
    }
  }
  // States that can reach E with positive probability through non-goal states.
  const Reverse r = reverse_graph(m);
  std::vector<std::uint8_t> bad = e;
  std::vector<StateId> queue;
  for (std::size_t s = 0; s < n; ++s)
    if (bad[s]) queue.push_back(static_cast<StateId>(s));
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (auto i = r.begin[queue[h]]; i < r.begin[queue[h] + 1]; ++i) {
      const StateId p = r.owner[r.trans[i]];
      if (!bad[p] && !m.is_goal(p)) {
        bad[p] = 1;
        queue.push_back(p);
      }
    }
  for (auto& x : bad) x = !x;
  return bad;
}

}  // namespace riskplan::mdp
