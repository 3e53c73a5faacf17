#pragma once
// Internal helpers shared by the mdp sources (not installed).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "riskplan/mdp/evaluate.hpp"

namespace riskplan::mdp::detail {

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
/// active(v): whether v takes part.
template <class EB, class EE, class ET, class Active>
Components tarjan(std::uint32_t n, EB eb, EE ee, ET et, Active active) {
  Components out;
  out.comp.assign(n, kNone);
  std::vector<std::uint32_t> index(n, kNone), low(n, 0);
  std::vector<std::uint32_t> stack;
  std::vector<std::uint8_t> on_stack(n, 0);
  struct Frame {
    std::uint32_t v;
    std::uint64_t e;
  };
  std::vector<Frame> call;
  std::uint32_t counter = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (index[root] != kNone || !active(root)) continue;
    index[root] = low[root] = counter++;
    stack.push_back(root);
    on_stack[root] = 1;
    call.push_back({root, eb(root)});
    while (!call.empty()) {
      const std::uint32_t v = call.back().v;
      const std::uint64_t end = ee(v);
      bool descended = false;
      while (call.back().e < end) {
        const std::int64_t w = et(call.back().e);
        ++call.back().e;
        if (w < 0) continue;
        const auto u = static_cast<std::uint32_t>(w);
        if (index[u] == kNone) {
          if (!active(u)) continue;
          index[u] = low[u] = counter++;
          stack.push_back(u);
          on_stack[u] = 1;
          call.push_back({u, eb(u)});
          descended = true;
          break;
        }
        if (on_stack[u]) low[v] = std::min(low[v], index[u]);
      }
      if (descended) continue;
      if (low[v] == index[v]) {
        const auto id = static_cast<std::uint32_t>(out.size());
        std::uint32_t u;
        do {
          u = stack.back();
          stack.pop_back();
          on_stack[u] = 0;
          out.comp[u] = id;
          out.nodes.push_back(u);
        } while (u != v);
        out.begin.push_back(static_cast<std::uint32_t>(out.nodes.size()));
      }
      call.pop_back();
      if (!call.empty()) {
        const std::uint32_t p = call.back().v;
        low[p] = std::min(low[p], low[v]);
      }
    }
  }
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
