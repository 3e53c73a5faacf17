#pragma once
// Internal helpers shared by the mdp sources (not installed).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/graph.hpp"

namespace riskplan::mdp::detail {

/// strongly_connected_components(m) and prob0_max(m) (into @p p0) in one pass: each component's
/// goal reachability is decided as Tarjan completes it, while its rows are still in cache.
SccDecomposition scc_and_prob0(const ExplicitMdp& m, std::vector<std::uint8_t>& p0);

/// Per state s (and one past the last), the index of its first transition:
/// choice_begin[state_begin[s]].
std::vector<std::uint64_t> state_transition_begin(const ExplicitMdp& m);

/// evaluate_policy() with a precomputed prob0_max(m) (nullptr: computed here).
PolicyEvaluation evaluate_policy_p0(const ExplicitMdp& m, const Policy& policy, double gamma,
                                    const SolveOptions& opt, const std::vector<std::uint8_t>* p0);

constexpr std::uint32_t kNone = 0xffffffffu;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Components in reverse topological order (successors first).
struct Components {
  std::vector<std::uint32_t> comp;     // per node, kNone if inactive
  std::vector<std::uint32_t> begin{0};
  std::vector<std::uint32_t> nodes;
  std::size_t size() const { return begin.size() - 1; }
};

/// Iterative Tarjan. eb(v)/ee(v): edge index range of v; et(e): target (negative = skip edge);
/// active(v): whether v takes part. The work stacks are arrays sized once (each node is on each
/// at most once), and each frame keeps its edge range, so the edge loop reads no bounds again.
/// One array per node decides an edge: index[u] is kNone before u is visited, its DFS number
/// while u is on the stack and kDone (above every DFS number) once u's component is complete,
/// so that low[v] = min(low[v], index[u]) is right for both visited cases without reading u's
/// component (one random read per edge instead of two).
/// @p on_component(id, first, last, comp), optional: called as each component is completed, with
/// its nodes [first, last) and the component array so far (their entries set, and those of every
/// component they lead to, all completed before).
struct NoComponentHook {
  void operator()(std::uint32_t, const std::uint32_t*, const std::uint32_t*, const std::uint32_t*) const {}
};
template <class EB, class EE, class ET, class Active, class OnComponent = NoComponentHook>
Components tarjan(std::uint32_t n, EB eb, EE ee, ET et, Active active, OnComponent on_component = OnComponent{}) {
  constexpr std::uint32_t kDone = kNone - 1;
  Components out;
  out.comp.assign(n, kNone);
  out.nodes.resize(n);
  std::size_t nn = 0;
  std::vector<std::uint32_t> index(n, kNone), low(n), stack(n);
  std::size_t sp = 0;
  struct Frame {
    std::uint64_t e, end;
    std::uint32_t v;
  };
  std::vector<Frame> call(n);
  std::size_t cp = 0;
  std::uint32_t* comp = out.comp.data();
  std::uint32_t* idx = index.data();
  std::uint32_t counter = 0;
  auto open = [&](std::uint32_t v) {
    idx[v] = low[v] = counter++;
    stack[sp++] = v;
    call[cp++] = Frame{eb(v), ee(v), v};
  };
  for (std::uint32_t root = 0; root < n; ++root) {
    if (idx[root] != kNone || !active(root)) continue;
    open(root);
    while (cp > 0) {
      Frame& f = call[cp - 1];
      const std::uint32_t v = f.v;
      bool descended = false;
      std::uint32_t lv = low[v];
      while (f.e < f.end) {
        const std::int64_t w = et(f.e);
        ++f.e;
        if (w < 0) continue;
        const auto u = static_cast<std::uint32_t>(w);
        const std::uint32_t iu = idx[u];
        if (iu == kNone) {
          if (!active(u)) continue;
          low[v] = lv;
          open(u);
          descended = true;
          break;
        }
        lv = std::min(lv, iu);  // kDone for a completed component: no change
      }
      if (descended) continue;
      low[v] = lv;
      if (lv == idx[v]) {
        const auto id = static_cast<std::uint32_t>(out.size());
        std::uint32_t u;
        const std::size_t first = nn;
        do {
          u = stack[--sp];
          comp[u] = id;
          idx[u] = kDone;
          out.nodes[nn++] = u;
        } while (u != v);
        out.begin.push_back(static_cast<std::uint32_t>(nn));
        on_component(id, out.nodes.data() + first, out.nodes.data() + nn, comp);
      }
      --cp;
      if (cp > 0) {
        const std::uint32_t p = call[cp - 1].v;
        low[p] = std::min(low[p], low[v]);
      }
    }
  }
  out.nodes.resize(nn);
  return out;
}

/// log(exp(a) + exp(b)) without overflow.
inline double log_add(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -kInf) return a;
  if (a == kInf) return kInf;
  return a + std::log1p(std::exp(b - a));
}

}  // namespace riskplan::mdp::detail
