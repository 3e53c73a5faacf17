#include "riskplan/mdp/solve.hpp"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <Eigen/LU>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>

#include "detail.hpp"
#include "riskplan/mdp/evaluate.hpp"
#include "riskplan/mdp/graph.hpp"

namespace riskplan::mdp {

void SolveOptions::validate() const {
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw std::invalid_argument("SolveOptions.gamma must be in (0, 1], got " + std::to_string(gamma));
  if (!(dead_end_penalty >= 0.0) || !std::isfinite(dead_end_penalty))
    throw std::invalid_argument("SolveOptions.dead_end_penalty must be finite and >= 0, got " +
                                std::to_string(dead_end_penalty));
  if (!(epsilon > 0.0) || !std::isfinite(epsilon))
    throw std::invalid_argument("SolveOptions.epsilon must be finite and > 0, got " + std::to_string(epsilon));
  if (max_sweeps == 0) throw std::invalid_argument("SolveOptions.max_sweeps must be > 0");
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s))
    throw std::invalid_argument("SolveOptions.time_limit_s must be finite and >= 0 (0: no limit), got " +
                                std::to_string(time_limit_s));
}

namespace {

using detail::kInf;
using detail::kNone;

enum class Mode { Cost, Log, Prob };

std::string choice_name(const ExplicitMdp& m, StateId s, std::uint64_t k) {
  std::string out = "state " + std::to_string(s);
  if (!m.state_labels.empty() && !m.state_labels[s].empty()) out += " (" + m.state_labels[s] + ")";
  out += ", choice " + std::to_string(k - m.state_begin[s]);
  if (!m.choice_labels.empty() && !m.choice_labels[k].empty()) out += " (" + m.choice_labels[k] + ")";
  return out;
}

/// A block of states solved together (an SCC), with zero-cost end components collapsed into
/// super states. Exits (transitions leaving the block) are folded into per-choice constants.
struct Block {
  std::vector<StateId> members;
  std::vector<std::uint32_t> super_of;   // per member
  std::vector<std::uint32_t> super_begin, super_members;  // members of each super state
  std::vector<std::uint8_t> is_mec;      // per super state
  std::uint32_t ns = 0;
  std::vector<std::uint32_t> sbeg{0}, cbeg{0};
  std::vector<std::uint64_t> gch;        // per local choice: global choice
  std::vector<std::uint32_t> owner;      // per local choice: member index owning it
  std::vector<std::uint8_t> has_exit;    // per local choice
  std::vector<std::uint32_t> tg;         // internal transitions: super target
  std::vector<double> tp, tc, tlnp;      //   their probability, cost, ln probability
  std::vector<double> kint;              // per local choice: sum of p c over its internal transitions
  std::vector<std::uint32_t> ebeg{0};    // per local choice: its exits (transitions leaving the block)
  std::vector<StateId> ex;               //   exit target
  std::vector<double> ep, ec, elnp;      //   exit probability, cost, ln probability
  bool nonneg = true;                    // no internal transition with negative cost
  bool self_loops = true;                // some internal transition leads back to its super state

  /// Sizes the per-choice arrays for @p nk local choices, the internal-transition arrays for @p ni
  /// and the exit arrays for @p ne (the ln p arrays too when @p ln).
  void resize_local(std::size_t nk, std::size_t ni, std::size_t ne, bool ln) {
    gch.resize(nk);
    owner.resize(nk);
    has_exit.resize(nk);
    kint.resize(nk);
    cbeg.resize(nk + 1);
    ebeg.resize(nk + 1);
    for (auto* v : {&tp, &tc}) v->resize(ni);
    tg.resize(ni);
    ex.resize(ne);
    for (auto* v : {&ep, &ec}) v->resize(ne);
    if (ln) {
      tlnp.resize(ni);
      elnp.resize(ne);
    }
  }
  std::uint64_t global_transitions = 0;
};

/// Blocks larger than this get optimistic (iterative, sound) upper bounds instead of a sparse LU.
constexpr std::uint32_t kExactEvaluationLimit = 2000;
/// Blocks from this size start their value iteration from the determinization bound.
constexpr std::uint32_t kDeterministicStartMin = 64;
/// Blocks up to this size are evaluated by a dense LU.
constexpr std::uint32_t kDenseLimit = 96;
/// Relative rounding allowance of the divergence certificate's check (log space, nats): a
/// spectral radius within rounding of 1 counts as divergent, as a retry loop of mass
/// >= 1 - 1e-15 does in the sweeps.
constexpr double kSpectralTolerance = 1e-14;

/// Gamma-independent analyses of one dead-end mode of a prepared model.
/// Solves run on a copy of the model renumbered in solve order (the SCCs' reverse topological
/// order): the states of a component are contiguous and successors were solved just before, so
/// the values the Bellman updates read are mostly in cache. Results are mapped back.
struct PreparedMode {
  std::once_flag once;
  std::vector<std::uint8_t> allowed;      // MaxProb: the P*-preserving choices (renumbered model)
  std::vector<std::uint8_t> fixed;        // goal and prob0 states (original numbering)
  SccDecomposition scc;                   // of the renumbered model (component c = ids begin[c]..)
  std::vector<std::uint32_t> block_of;    // per component: its cached block (non-singletons)
  std::vector<Block> blocks;              // structure only (Cost/Log), renumbered ids
  ExplicitMdp rm;                         // the renumbered model (no labels)
  std::vector<StateId> old_of, new_of;    // renumbered id -> original id and back
  std::vector<double> rlnp;               // ln p per transition of rm
  std::vector<std::uint8_t> rp0;          // prob0 per renumbered state
};

struct Solver {
  const ExplicitMdp& m;
  Mode mode;
  double lambda = 0;
  double eps_int = 1e-9;   // target gap, internal units
  std::size_t max_sweeps = 10'000'000;
  /// SolveOptions.time_limit_s as a deadline (none when has_deadline is false); checked every
  /// 8th sweep of a block.
  bool has_deadline = false;
  std::chrono::steady_clock::time_point deadline;
  bool time_limit_hit = false;
  bool feasibility_only = false;
  const std::vector<std::uint8_t>* allowed = nullptr;  // per choice
  std::vector<std::uint8_t> fixed;
  std::vector<double> lo, hi;
  Policy policy;
  std::vector<std::uint32_t> loc;
  std::size_t sweeps = 0;
  std::uint64_t updates = 0;
  std::uint64_t sweep_updates = 0;  // of updates: those of value-iteration sweeps
  double sweep_seconds = 0;         // time in those sweeps
  bool sweep_limit_hit = false;
  bool pi_infeasible = false;
  /// Some block ended with its bracket wider than its target because its lower iterates stopped
  /// moving (see solve_block): the floating-point resolution of its values, not a limit.
  bool resolution_hit = false;
  /// Warm start (Cost/Log): a sound lower bound per state in internal units, or empty.
  std::vector<double> warm;
  const double* lnp = nullptr;  // ln probability per transition (prepared models), or null
  Block scratch;                // the structure of an uncached block (storage reused)
  const ExplicitMdp* names = nullptr;  // renumbered solves: the original model (for messages)
  const StateId* old_of = nullptr;     //   and the original id of each state
  /// Numeric part of the block being solved (refilled per block from the exit values):
  struct Numbers {
    std::vector<double> w;       // Log: ln p + lambda c per internal transition
    std::vector<double> k_lo, k_hi;  // per local choice: exit constant (lo / hi exits)
    double start = kInf;         // lower start (Cost/Log): min over exits
    double exit_gap = 0;         // max over exits of hi - lo
  } num;
  const double* W = nullptr;     // weight per internal transition: p (Cost, Prob) or num.w (Log)
  /// Log mode, linear-space sweeps (sweep_log): weights p e^(lambda c) per internal transition,
  /// the reference R, e^(K_lo - R) per local choice, the largest finite K_lo, and U = e^(W - R).
  struct Linear {
    std::vector<double> e, k, u;
    double ref = 0, kmax = 0;
  };
  mutable Linear lin;
  mutable std::vector<double> qbuf;   // per local choice: Q values (greedy)
  mutable std::vector<double> dense;  // evaluate(): the dense system of a small block

  /// ln p of transition t: the prepared model's, else a small cache keyed by the value (models
  /// repeat a few probabilities: ippc2006 tireworld p05 has 1.5 M logs of a handful of values).
  double log_p(std::uint64_t t) const {
    if (lnp) return lnp[t];
    const double p = m.probability[t];
    std::uint64_t bits;
    std::memcpy(&bits, &p, sizeof bits);
    const std::size_t slot = static_cast<std::size_t>((bits ^ (bits >> 31)) & (kLogCache - 1));
    if (log_key[slot] != p) {
      log_key[slot] = p;
      log_val[slot] = std::log(p);
    }
    return log_val[slot];
  }
  static constexpr std::size_t kLogCache = 64;
  mutable double log_key[kLogCache] = {}, log_val[kLogCache] = {};  // key 0: empty (p > 0)

  Solver(const ExplicitMdp& model, Mode md) : m(model), mode(md) {
    const std::size_t n = m.num_states();
    fixed.assign(n, 0);
    lo.assign(n, 0.0);
    hi.assign(n, 0.0);
    policy.assign(n, -1);
    loc.assign(n, kNone);
  }

  bool ok(std::uint64_t k) const { return !allowed || (*allowed)[k]; }

  /// Goal states fixed at 0, states with goal probability 0 (@p p0) at @p dead_value (cost
  /// units), and, with a warm start, its lower bounds (cost units) as starting lower bounds in
  /// internal units (W = lambda * CE): a state infinite at a larger gamma is infinite here too,
  /// fixed (no successors, value +inf) as after a certificate.
  void fix_terminals(const std::vector<std::uint8_t>& p0, double dead_value, const std::vector<double>* warm_lower) {
    const std::size_t n = m.num_states();
    const double unit = mode == Mode::Log ? lambda : 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (m.is_goal(static_cast<StateId>(i))) {
        fixed[i] = 1;
      } else if (p0[i]) {
        fixed[i] = 1;
        lo[i] = hi[i] = unit * dead_value;
      }
    }
    if (!warm_lower) return;
    warm.assign(n, -kInf);
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed[i]) continue;
      const double w = (*warm_lower)[i];
      if (w == kInf) {
        fixed[i] = 1;
        lo[i] = hi[i] = kInf;
        for (auto k = m.state_begin[i]; k < m.state_begin[i + 1]; ++k)
          if (ok(k)) { policy[i] = static_cast<std::int32_t>(k - m.state_begin[i]); break; }
      } else if (w > -kInf) {
        warm[i] = unit * w;
      }
    }
  }

  void set_time_limit(double seconds) {
    has_deadline = seconds > 0;
    if (has_deadline)
      deadline = std::chrono::steady_clock::now() +
                 std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  }

  /// Whether any transition of the model costs 0 (only then can a Cost/Log block hold a zero-cost
  /// end component to collapse; without one, block construction skips that search).
  mutable std::int8_t zero_cost = -1;
  bool has_zero_cost() const {
    if (zero_cost < 0) zero_cost = std::find(m.cost.begin(), m.cost.end(), 0.0) != m.cost.end();
    return zero_cost != 0;
  }
  bool maximize() const { return mode == Mode::Prob; }

  // ---------------------------------------------------------------- singleton SCCs (exact)
  void solve_singleton(StateId s) {
    double best_lo = maximize() ? -kInf : kInf, best_hi = best_lo;
    std::int32_t best = -1, first = -1;
    for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
      if (!ok(k)) continue;
      if (first < 0) first = static_cast<std::int32_t>(k - m.state_begin[s]);
      const auto tb = m.choice_begin[k], te = m.choice_begin[k + 1];
      updates += te - tb;
      double qlo, qhi;
      if (mode == Mode::Log && te == tb + 1 && m.target[tb] != s) {
        // One outcome (a deterministic action): no exp/log; bitwise the general formula's value.
        const double base = log_p(tb) + lambda * m.cost[tb];
        qlo = base + lo[m.target[tb]];
        qhi = base + hi[m.target[tb]];
      } else if (mode == Mode::Log) {
        // Max-shifted sums: one exp per term (two where the lower and upper exit values differ).
        double mlo = -kInf, mhi = -kInf, mself = -kInf;
        bool exits = false, same = true;
        for (auto t = tb; t < te; ++t) {
          const StateId x = m.target[t];
          const double base = log_p(t) + lambda * m.cost[t];
          if (x == s) {
            mself = std::max(mself, base);
          } else {
            exits = true;
            mlo = std::max(mlo, base + lo[x]);
            mhi = std::max(mhi, base + hi[x]);
            same = same && lo[x] == hi[x];
          }
        }
        double slo = 0, shi = 0, sself = 0;
        const bool flo = mlo < kInf, fhi = mhi < kInf && !same;
        for (auto t = tb; t < te; ++t) {
          const StateId x = m.target[t];
          const double base = log_p(t) + lambda * m.cost[t];
          if (x == s) {
            sself += std::exp(base - mself);
          } else {
            if (flo) slo += std::exp(base + lo[x] - mlo);
            if (fhi) shi += std::exp(base + hi[x] - mhi);
          }
        }
        const double self = mself == -kInf ? -kInf : mself + std::log(sself);
        const double elo = !flo || mlo == -kInf ? mlo : mlo + std::log(slo);
        const double ehi = same ? elo : (!(mhi < kInf) || mhi == -kInf ? mhi : mhi + std::log(shi));
        if (!exits) {
          if (self < 0) throw_unbounded(s, k);
          continue;  // a closed loop that never terminates: not proper
        }
        if (self >= 0) {
          qlo = qhi = kInf;  // p e^(lambda c) >= 1: the retry loop diverges
        } else {
          const double shrink = -std::log1p(-std::exp(self));
          qlo = elo + shrink;
          qhi = ehi + shrink;
        }
      } else {
        double elo = 0, ehi = 0, exit_mass = 0, self_cost = 0;
        for (auto t = tb; t < te; ++t) {
          const double p = m.probability[t];
          if (m.target[t] == s) {
            self_cost += p * m.cost[t];
          } else {
            exit_mass += p;
            if (mode == Mode::Prob) {
              elo += p * lo[m.target[t]];
              ehi += p * hi[m.target[t]];
            } else {
              elo += p * (m.cost[t] + lo[m.target[t]]);
              ehi += p * (m.cost[t] + hi[m.target[t]]);
            }
          }
        }
        if (exit_mass <= 0) {
          if (mode == Mode::Cost && self_cost < 0) throw_unbounded(s, k);
          continue;
        }
        if (mode == Mode::Prob) {
          qlo = elo / exit_mass;
          qhi = ehi / exit_mass;
        } else {
          qlo = (elo + self_cost) / exit_mass;
          qhi = (ehi + self_cost) / exit_mass;
        }
      }
      const auto idx = static_cast<std::int32_t>(k - m.state_begin[s]);
      if (maximize()) {
        // The policy maximizes the lower value, which is then a sound value of the policy.
        if (qlo > best_lo || best < 0) { best_lo = qlo; best = idx; }
        best_hi = std::max(best_hi, qhi);
      } else {
        best_lo = std::min(best_lo, qlo);
        if (qhi < best_hi || best < 0) { best_hi = qhi; best = idx; }
      }
    }
    if (best < 0) {  // no proper choice
      lo[s] = hi[s] = maximize() ? 0.0 : kInf;
      policy[s] = first;
      return;
    }
    lo[s] = std::min(best_lo, best_hi);
    hi[s] = std::max(best_hi, lo[s]);
    if (!warm.empty()) lo[s] = std::min(std::max(lo[s], warm[s]), hi[s]);
    policy[s] = best;
  }

  [[noreturn]] void throw_unbounded(StateId s, std::uint64_t k) const {
    if (names) {  // renumbered model: name the original state and choice
      const StateId o = old_of[s];
      k = names->state_begin[o] + (k - m.state_begin[s]);
      s = o;
    }
    throw std::invalid_argument(
        "solve: the optimum is unbounded below: a reward-gaining cycle through " + choice_name(names ? *names : m, s, k) +
        " can be repeated forever (negative expected cost per round" +
        std::string(mode == Mode::Log ? ", transformed spectral radius below 1" : "") + ")");
  }

  // ---------------------------------------------------------------- block construction
  bool collapsible(std::uint64_t k) const {
    for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
      if (loc[m.target[t]] == kNone) return false;
      if (mode != Mode::Prob && m.cost[t] != 0.0) return false;
    }
    return true;
  }

  /// The structure of the block of @p members (sets loc for them; release() clears it).
  /// @p b is overwritten (its storage is reused: the unprepared solve builds one block after
  /// another into the same scratch block).
  void build_block(const std::vector<StateId>& members, Block& b) {
    b.members = members;
    b.super_members.clear();
    b.is_mec.clear();
    b.ns = 0;
    b.sbeg.assign(1, 0);
    b.nonneg = true;
    b.self_loops = false;
    b.global_transitions = 0;
    // The per-choice and per-transition arrays are not cleared: resize_local() below sizes them
    // (storage reused, no zero fill of what is kept) and every element is written.
    const bool need_ln = lnp != nullptr || mode == Mode::Log;  // ln p only where Log solves read it
    if (!need_ln) {
      b.tlnp.clear();
      b.elnp.clear();
    }
    const auto nm = static_cast<std::uint32_t>(members.size());
    for (std::uint32_t i = 0; i < nm; ++i) loc[members[i]] = i;
    // Candidate choices for end components: all targets inside, zero cost (Cost/Log). Only
    // searched where such a choice can exist (Prob mode, or a model with a zero-cost transition).
    Gathered& g = gathered;
    std::vector<std::uint64_t>& cand = g.cand;  // global choice ids
    std::vector<std::uint32_t>& comp = g.comp;
    std::vector<std::uint8_t>& mec_comp = g.mec_comp;
    cand.clear();
    std::uint32_t ncomp = 0;
    if (mode == Mode::Prob || has_zero_cost()) {
      std::vector<std::uint64_t> cand_begin(nm + 1, 0);
      for (std::uint32_t i = 0; i < nm; ++i) {
        const StateId s = members[i];
        for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k)
          if (ok(k) && collapsible(k)) cand.push_back(k);
        cand_begin[i + 1] = cand.size();
      }
      std::vector<std::uint8_t> alive(cand.size(), 1);
      comp.assign(nm, 0);
      while (!cand.empty()) {
        // Edge list of candidate choices still alive.
        std::vector<std::uint64_t> eb(nm + 1, 0);
        std::vector<std::uint32_t> adj;
        for (std::uint32_t i = 0; i < nm; ++i) {
          for (auto c = cand_begin[i]; c < cand_begin[i + 1]; ++c)
            if (alive[c])
              for (auto t = m.choice_begin[cand[c]]; t < m.choice_begin[cand[c] + 1]; ++t) adj.push_back(loc[m.target[t]]);
          eb[i + 1] = adj.size();
        }
        auto comps = detail::tarjan(
            nm, [&](std::uint32_t v) { return eb[v]; }, [&](std::uint32_t v) { return eb[v + 1]; },
            [&](std::uint64_t e) { return static_cast<std::int64_t>(adj[e]); }, [](std::uint32_t) { return true; });
        bool changed = false;
        for (std::uint32_t i = 0; i < nm; ++i)
          for (auto c = cand_begin[i]; c < cand_begin[i + 1]; ++c) {
            if (!alive[c]) continue;
            for (auto t = m.choice_begin[cand[c]]; t < m.choice_begin[cand[c] + 1]; ++t)
              if (comps.comp[loc[m.target[t]]] != comps.comp[i]) {
                alive[c] = 0;
                changed = true;
                break;
              }
          }
        if (!changed) {
          comp = comps.comp;
          ncomp = static_cast<std::uint32_t>(comps.size());
          break;
        }
      }
      mec_comp.assign(ncomp, 0);
      for (std::uint32_t i = 0; i < nm && !cand.empty(); ++i)
        for (auto c = cand_begin[i]; c < cand_begin[i + 1]; ++c)
          if (alive[c]) mec_comp[comp[i]] = 1;
    }
    // Super states: one per end component, one per other member, numbered in breadth-first
    // order backwards from the members with an exit (then the rest in member order). The sweeps
    // run in this order, so a Gauss-Seidel sweep carries the exit values along whole chains of
    // the block at once instead of one step per sweep.
    // One gather over the model: each member's allowed choices and their transitions (target's
    // member index or kNone), so the ordering and the local arrays below read contiguous copies.
    // Written by index into arrays that only grow (scratch reused from block to block).
    std::size_t gk_max = 0, gt_max = 0;
    for (std::uint32_t i = 0; i < nm; ++i) {
      const StateId s = members[i];
      gk_max += m.state_begin[s + 1] - m.state_begin[s];
      gt_max += m.choice_begin[m.state_begin[s + 1]] - m.choice_begin[m.state_begin[s]];
    }
    auto grow = [](auto& v, std::size_t n) {
      if (v.size() < n) v.resize(n);
    };
    grow(g.k, gk_max);
    grow(g.tb, gk_max + 1);
    grow(g.tx, gt_max);
    grow(g.tl, gt_max);
    g.mb.resize(nm + 1);
    g.mb[0] = 0;
    g.tb[0] = 0;
    std::uint32_t gk = 0, gt = 0, ninternal = 0;
    {
      std::uint64_t* gkp = g.k.data();
      std::uint64_t* gtx = g.tx.data();
      std::uint32_t* gtl = g.tl.data();
      std::uint32_t* gtb = g.tb.data();
      const StateId* target = m.target.data();
      for (std::uint32_t i = 0; i < nm; ++i) {
        const StateId s = members[i];
        for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
          if (!ok(k)) continue;
          gkp[gk++] = k;
          const auto t0 = m.choice_begin[k], t1 = m.choice_begin[k + 1];
          for (auto t = t0; t < t1; ++t) {
            const std::uint32_t x = loc[target[t]];
            gtx[gt] = t;
            gtl[gt++] = x;
            ninternal += x != kNone;
          }
          gtb[gk] = gt;
        }
        g.mb[i + 1] = gk;
      }
    }
    std::vector<std::uint32_t>& order = g.order;
    order.clear();
    {
      std::vector<std::uint32_t>& rb = g.rb;
      std::vector<std::uint32_t>& radj = g.radj;
      std::vector<std::uint8_t>& seen = g.seen;
      rb.assign(nm + 1, 0);
      seen.assign(nm, 0);
      for (std::uint32_t i = 0; i < nm; ++i)
        for (auto t = g.tb[g.mb[i]]; t < g.tb[g.mb[i + 1]]; ++t) {
          const std::uint32_t j = g.tl[t];
          if (j == kNone) {
            if (!seen[i]) {
              seen[i] = 1;
              order.push_back(i);
            }
          } else {
            ++rb[j + 1];
          }
        }
      for (std::uint32_t i = 0; i < nm; ++i) rb[i + 1] += rb[i];
      radj.resize(rb[nm]);
      g.fill.assign(rb.begin(), rb.end() - 1);
      for (std::uint32_t i = 0; i < nm; ++i)
        for (auto t = g.tb[g.mb[i]]; t < g.tb[g.mb[i + 1]]; ++t)
          if (g.tl[t] != kNone) radj[g.fill[g.tl[t]]++] = i;
      for (std::size_t h = 0; h < order.size(); ++h)
        for (auto e = rb[order[h]]; e < rb[order[h] + 1]; ++e)
          if (!seen[radj[e]]) {
            seen[radj[e]] = 1;
            order.push_back(radj[e]);
          }
      for (std::uint32_t i = 0; i < nm; ++i)
        if (!seen[i]) order.push_back(i);
    }
    b.super_of.assign(nm, kNone);
    std::vector<std::uint32_t> super_of_comp(ncomp, kNone);
    for (const std::uint32_t i : order) {
      if (!cand.empty() && mec_comp[comp[i]]) {
        if (super_of_comp[comp[i]] == kNone) {
          super_of_comp[comp[i]] = b.ns++;
          b.is_mec.push_back(1);
        }
        b.super_of[i] = super_of_comp[comp[i]];
      } else {
        b.super_of[i] = b.ns++;
        b.is_mec.push_back(0);
      }
    }
    b.super_begin.assign(b.ns + 1, 0);
    for (std::uint32_t i = 0; i < nm; ++i) ++b.super_begin[b.super_of[i] + 1];
    for (std::uint32_t u = 0; u < b.ns; ++u) b.super_begin[u + 1] += b.super_begin[u];
    b.super_members.resize(nm);
    {
      std::vector<std::uint32_t> fill(b.super_begin.begin(), b.super_begin.end() - 1);
      for (std::uint32_t i = 0; i < nm; ++i) b.super_members[fill[b.super_of[i]]++] = i;
    }
    // Local choices, written by index into arrays sized once: exact sizes, or upper bounds where
    // choices inside a collapsed end component are dropped (then trimmed).
    b.resize_local(gk, ninternal, gt - ninternal, need_ln);
    b.sbeg.resize(b.ns + 1);
    std::size_t nk = 0, ni = 0, ne = 0;
    b.cbeg[0] = b.ebeg[0] = b.sbeg[0] = 0;
    const double* prob = m.probability.data();
    const double* cost = m.cost.data();
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) {
        const std::uint32_t i = b.super_members[j];
        for (auto c = g.mb[i]; c < g.mb[i + 1]; ++c) {
          const std::uint64_t k = g.k[c];
          if (b.is_mec[u] && internal_to(b, k, u)) continue;
          bool exit = false;
          double kint = 0;
          for (auto e = g.tb[c]; e < g.tb[c + 1]; ++e) {
            const std::uint64_t t = g.tx[e];
            const std::uint32_t x = g.tl[e];
            if (x != kNone) {
              b.tg[ni] = b.super_of[x];
              if (b.tg[ni] == u) b.self_loops = true;
              b.tp[ni] = prob[t];
              b.tc[ni] = cost[t];
              if (need_ln) b.tlnp[ni] = log_p(t);
              if (cost[t] < 0) b.nonneg = false;
              kint += prob[t] * cost[t];
              ++ni;
            } else {
              exit = true;
              b.ex[ne] = m.target[t];
              b.ep[ne] = prob[t];
              b.ec[ne] = cost[t];
              if (need_ln) b.elnp[ne] = log_p(t);
              ++ne;
            }
          }
          b.global_transitions += g.tb[c + 1] - g.tb[c];
          b.has_exit[nk] = exit ? 1 : 0;
          b.gch[nk] = k;
          b.owner[nk] = i;
          b.kint[nk] = kint;
          ++nk;
          b.cbeg[nk] = static_cast<std::uint32_t>(ni);
          b.ebeg[nk] = static_cast<std::uint32_t>(ne);
        }
      }
      b.sbeg[u + 1] = static_cast<std::uint32_t>(nk);
    }
    if (nk != gk || ni != ninternal || ne != gt - ninternal) b.resize_local(nk, ni, ne, need_ln);
  }

  /// build_block()'s gathered copy of a block's choices and transitions, and its work arrays
  /// (reused from block to block).
  struct Gathered {
    std::vector<std::uint32_t> mb, tb, tl, order, rb, radj, fill, comp;
    std::vector<std::uint64_t> k, tx, cand;
    std::vector<std::uint8_t> seen, mec_comp;
  };
  Gathered gathered;

  /// Fills the numeric part (num, W) of @p b from the current exit values. Reads only the
  /// block's contiguous arrays (no gathers from the model).
  void fill_block(const Block& b) {
    const std::size_t nt = b.tg.size(), nk = b.gch.size();
    num.k_lo.resize(nk);
    num.k_hi.resize(nk);
    num.start = kInf;
    num.exit_gap = 0;
    const bool lg = mode == Mode::Log;
    if (lg) {
      num.w.resize(nt);
      for (std::size_t i = 0; i < nt; ++i) num.w[i] = b.tlnp[i] + lambda * b.tc[i];
      W = num.w.data();
    } else {
      W = b.tp.data();  // Cost, Prob: the weight is the probability
    }
    const StateId* ex = b.ex.data();
    const double *ep = b.ep.data(), *ec = b.ec.data(), *elnp = b.elnp.data();
    for (std::size_t k = 0; k < nk; ++k) {
      double klo, khi;
      const auto e0 = b.ebeg[k], e1 = b.ebeg[k + 1];
      if (lg) {
        // ln sum over exits of p e^(lambda c + W(x)), one exp per term.
        double mlo = -kInf, mhi = -kInf;
        bool same = true;  // exits known exactly (lo = hi): one sum serves both constants
        for (auto e = e0; e < e1; ++e) {
          const StateId x = ex[e];
          const double base = elnp[e] + lambda * ec[e];
          mlo = std::max(mlo, base + lo[x]);
          mhi = std::max(mhi, base + hi[x]);
          same = same && lo[x] == hi[x];
          num.exit_gap = std::max(num.exit_gap, hi[x] - lo[x]);
          num.start = std::min(num.start, lambda * ec[e] + lo[x]);
        }
        if (e1 - e0 <= 1) {  // one exit (or none): the sum is its term
          klo = mlo;
          khi = mhi;
        } else {
          klo = log_sum_exits(b, k, mlo, true);
          khi = same ? klo : log_sum_exits(b, k, mhi, false);
        }
      } else {
        klo = khi = mode == Mode::Cost ? b.kint[k] : 0.0;
        for (auto e = e0; e < e1; ++e) {
          const StateId x = ex[e];
          const double p = ep[e], c = ec[e];
          num.exit_gap = std::max(num.exit_gap, hi[x] - lo[x]);
          if (mode == Mode::Cost) {
            klo += p * (c + lo[x]);
            khi += p * (c + hi[x]);
            num.start = std::min(num.start, c + lo[x]);
          } else {
            klo += p * lo[x];
            khi += p * hi[x];
          }
        }
      }
      num.k_lo[k] = klo;
      num.k_hi[k] = khi;
    }
    if (!std::isfinite(num.exit_gap)) num.exit_gap = 0;  // infinite exits: both bounds agree (inf)
    if (lg) {
      // The weights of the linear-space sweep (sweep_log): p e^(lambda c), one exp per distinct
      // cost in a row (unit costs: one per block).
      lin.e.resize(nt);
      double last_c = std::numeric_limits<double>::quiet_NaN(), last_e = 0;
      for (std::size_t i = 0; i < nt; ++i) {
        if (!(b.tc[i] == last_c)) {
          last_c = b.tc[i];
          last_e = std::exp(lambda * last_c);
        }
        lin.e[i] = b.tp[i] * last_e;
      }
      lin.ref = std::numeric_limits<double>::quiet_NaN();
      lin.kmax = -kInf;
      for (std::size_t k = 0; k < nk; ++k)
        if (std::isfinite(num.k_lo[k])) lin.kmax = std::max(lin.kmax, num.k_lo[k]);
    }
    updates += b.global_transitions;
  }

  double log_sum_exits(const Block& b, std::size_t k, double mx, bool low) const {
    if (mx == -kInf) return -kInf;
    if (mx == kInf) return kInf;
    double sum = 0;
    for (auto e = b.ebeg[k]; e < b.ebeg[k + 1]; ++e) {
      const StateId x = b.ex[e];
      sum += std::exp(b.elnp[e] + lambda * b.ec[e] + (low ? lo[x] : hi[x]) - mx);
    }
    return mx + std::log(sum);
  }

  bool internal_to(const Block& b, std::uint64_t k, std::uint32_t u) const {
    if (!collapsible(k)) return false;
    for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
      if (b.super_of[loc[m.target[t]]] != u) return false;
    return true;
  }

  void release(const Block& b) {
    for (StateId s : b.members) loc[s] = kNone;
  }

  // ---------------------------------------------------------------- sweeps
  /// One Gauss-Seidel sweep over v; returns the largest change. Cost/Prob.
  /// Cost: transitions back to the updated super state itself (self-loops, mass s) are solved
  /// exactly, v(u) = (k + sum_{t != u} p v(t)) / (1 - s): the fixpoint of the state's own update,
  /// which keeps the iterates below the optimum (T is monotone and the optimum is a fixpoint).
  double sweep_linear(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
    // Instantiated per direction and per whether the block has self-loops at all (most blocks of
    // IPPC models have none): the inner loop then has no branch but the loop's own.
    if (maximize()) return b.self_loops ? sweep_linear_t<true, true>(b, kc, v) : sweep_linear_t<true, false>(b, kc, v);
    return b.self_loops ? sweep_linear_t<false, true>(b, kc, v) : sweep_linear_t<false, false>(b, kc, v);
  }
  template <bool Max, bool Self>
  double sweep_linear_t(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
    double delta = 0;
    const bool self_exact = Self && mode == Mode::Cost;
    const std::uint32_t* tg = b.tg.data();
    const std::uint32_t* sbeg = b.sbeg.data();
    const std::uint32_t* cbeg = b.cbeg.data();
    const double* w = W;
    const double* kp = kc.data();
    double* vp = v.data();
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      double best = Max ? -kInf : kInf;
      const std::uint32_t k0 = sbeg[u], k1 = sbeg[u + 1];
      std::uint32_t t = cbeg[k0];
      for (auto k = k0; k < k1; ++k) {
        double q = kp[k], self = 0;
        const std::uint32_t t1 = cbeg[k + 1];
        for (; t < t1; ++t) {
          if (self_exact && tg[t] == u) self += w[t];
          else q += w[t] * vp[tg[t]];
        }
        if (self_exact && self > 0) q = self < 1.0 - 1e-15 ? q / (1.0 - self) : kInf;
        best = Max ? std::max(best, q) : std::min(best, q);
      }
      if (k0 == k1) best = Max ? 0.0 : kInf;
      const double d = std::abs(best - vp[u]);
      if (d > delta || std::isnan(d)) delta = std::isnan(d) ? 0.0 : d;
      vp[u] = best;
    }
    return delta;
  }

  /// Log-space Q value of local choice k.
  /// Choices with at most one term (common: deterministic actions) take no exp/log; the result is
  /// bitwise the general formula's (mx + ln(e^0) = mx).
  double q_log(const Block& b, std::uint32_t k, double kc, const std::vector<double>& v) const {
    const auto t0 = b.cbeg[k], t1 = b.cbeg[k + 1];
    if (t0 == t1) return kc;
    if (t1 == t0 + 1 && kc == -kInf) return W[t0] + v[b.tg[t0]];
    double mx = kc;
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) mx = std::max(mx, W[t] + v[b.tg[t]]);
    if (!(mx < kInf)) return kInf;
    if (mx == -kInf) return -kInf;
    double sum = kc == -kInf ? 0.0 : std::exp(kc - mx);
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) sum += std::exp(W[t] + v[b.tg[t]] - mx);
    return mx + std::log(sum);
  }

  /// Log-space Gauss-Seidel sweep; self-loops solved exactly as in sweep_linear: with self mass
  /// S = sum_self p e^(lambda c), W(u) = ln(K + sum_{t != u} e^(w + W(t))) - ln(1 - S), +inf if S >= 1.
  /// Log-space Gauss-Seidel sweep, run in linear space where the block's values allow: with a
  /// reference R, U = e^(W - R) satisfies the linear equations of sweep_linear with weights
  /// p e^(lambda c) (computed once per block) and constants e^(K - R) (once per reference), so
  /// a sweep costs one exp and one log per state instead of one exp per transition and a log per
  /// choice. Why it is exact: e^x is monotone, so the minimum over choices and the self-loop
  /// formula are the same in both spaces; only the rounding differs (relative 1e-16 in U, the
  /// same order as the log-space sums). The reference moves when the values drift more than
  /// 300 nats from it; blocks whose values or constants span more than 600 nats (where U would
  /// under- or overflow) keep the log-space sweep.
  double sweep_log(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
    if (linear_ready(b, kc, v)) return sweep_log_linear(b, v);
    return sweep_log_direct(b, kc, v);
  }

  /// Whether the Log-mode operators can run in linear space, U = e^(W - ref) (lin.e, lin.k): the
  /// lower exit constants @p kc and values @p v within 600 nats of a reference (moved, and lin.k
  /// recomputed, when the values drift 300 nats from it).
  bool linear_ready(const Block& b, const std::vector<double>& kc, const std::vector<double>& v) const {
    const bool low = &kc == &num.k_lo;  // the constants cached in lin.k are the lower ones
    if (!low || lin.e.size() != b.tg.size()) return false;
    double vmax = -kInf, vmin = kInf;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (std::isfinite(v[u])) {
        vmax = std::max(vmax, v[u]);
        vmin = std::min(vmin, v[u]);
      }
    if (!(vmax > -kInf)) return false;
    if (!(std::abs(vmax - lin.ref) <= 300.0 && lin.ref - vmin <= 300.0)) {
      lin.ref = vmax;
      lin.k.resize(b.gch.size());
      for (std::size_t k = 0; k < lin.k.size(); ++k) lin.k[k] = std::exp(kc[k] - lin.ref);
    }
    return lin.ref - vmin <= 600.0 && lin.kmax - lin.ref <= 600.0;
  }

  /// Q of choice k in linear space (see sweep_log_linear), from lin.u = e^(v - ref).
  double q_linear(const Block& b, std::uint32_t u, std::uint32_t k) const {
    const std::uint32_t* tg = b.tg.data();
    const double* e = lin.e.data();
    const double* x = lin.u.data();
    double q = lin.k[k], self = 0;
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
      if (tg[t] == u) self += e[t];
      else q += e[t] * x[tg[t]];
    }
    if (self > 0) q = self < 1.0 - 1e-15 ? q / (1.0 - self) : kInf;
    return q;
  }

  double sweep_log_linear(const Block& b, std::vector<double>& v) const {
    const double ref = lin.ref;
    lin.u.resize(b.ns);
    for (std::uint32_t u = 0; u < b.ns; ++u) lin.u[u] = std::exp(v[u] - ref);
    double delta = 0;
    const std::uint32_t* tg = b.tg.data();
    const double* e = lin.e.data();
    double* x = lin.u.data();
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      double best = kInf;
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        double q = lin.k[k], self = 0;
        for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
          if (tg[t] == u) self += e[t];
          else q += e[t] * x[tg[t]];
        }
        if (self > 0) q = self < 1.0 - 1e-15 ? q / (1.0 - self) : kInf;
        best = q < best ? q : best;
      }
      x[u] = best;
      const double w = best == kInf ? kInf : ref + std::log(best);
      const double d = w - v[u];
      if (std::isfinite(d) && std::abs(d) > delta) delta = std::abs(d);
      v[u] = w;
    }
    return delta;
  }

  /// The log-space sweep itself (max-shifted sums).
  double sweep_log_direct(const Block& b, const std::vector<double>& kc, std::vector<double>& v) const {
    double delta = 0;
    const std::uint32_t* tg = b.tg.data();
    const double* w = W;
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      double best = kInf;
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        const auto t0 = b.cbeg[k], t1 = b.cbeg[k + 1];
        if (t0 == t1 || (t1 == t0 + 1 && kc[k] == -kInf && tg[t0] != u)) {  // one term: no exp/log
          const double q = t0 == t1 ? kc[k] : w[t0] + v[tg[t0]];
          best = q < best ? q : best;
          continue;
        }
        double mx = kc[k];
        bool has_self = false;
        for (auto t = t0; t < t1; ++t) {
          if (tg[t] == u) {
            has_self = true;
            continue;
          }
          const double x = w[t] + v[tg[t]];
          mx = x > mx ? x : mx;
        }
        double q;
        if (!(mx < kInf)) {
          q = kInf;
        } else {
          double sum = kc[k] == -kInf || mx == -kInf ? 0.0 : std::exp(kc[k] - mx), self = 0;
          for (auto t = t0; t < t1; ++t) {
            if (tg[t] == u) self += std::exp(w[t]);
            else sum += std::exp(w[t] + v[tg[t]] - mx);
          }
          if (has_self && !(self < 1.0 - 1e-15)) q = kInf;  // the retry loop alone diverges
          else if (mx == -kInf) q = -kInf;  // only self-loops with mass < 1 (rewards): unbounded
          else q = mx + std::log(sum) - (has_self ? std::log1p(-self) : 0.0);
        }
        best = q < best ? q : best;
      }
      const double d = best - v[u];
      if (std::isfinite(d) && std::abs(d) > delta) delta = std::abs(d);
      v[u] = best;
    }
    return delta;
  }

  /// q_value() with a bound @p err on its rounding error, for the certificates' checks.
  double q_with_error(const Block& b, std::uint32_t k, double kc, const std::vector<double>& v, double& err) const {
    constexpr double ulp = 1.2e-16;
    const auto t0 = b.cbeg[k], t1 = b.cbeg[k + 1];
    const double nterms = static_cast<double>(t1 - t0 + 2);
    if (mode == Mode::Log) {
      const double q = q_log(b, k, kc, v);
      err = 16.0 * nterms * ulp * (std::abs(q) + 1.0);
      return q;
    }
    double q = kc, mag = std::abs(q);
    for (auto t = t0; t < t1; ++t) {
      q += W[t] * v[b.tg[t]];
      mag += std::abs(W[t] * v[b.tg[t]]);
    }
    err = 4.0 * nterms * ulp * (mag + 1.0);
    return q;
  }

  /// Q value of choice k: constant kc plus its transitions against @p v (log-sum-exp in Log mode).
  double q_value(const Block& b, std::uint32_t k, double kc, const std::vector<double>& v) const {
    if (mode == Mode::Log) return q_log(b, k, kc, v);
    double q = kc;
    for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += W[t] * v[b.tg[t]];
    return q;
  }

  /// Policy improvement (minimization) against @p v: pol[u] switches to its best choice only on a
  /// clear improvement, more than rel_tol relative to the current choice's Q. Returns whether any
  /// state switched.
  bool improve_policy(const Block& b, const std::vector<double>& kc, const std::vector<double>& v,
                      std::vector<std::uint32_t>& pol, double rel_tol) const {
    bool changed = false;
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      double cur = 0, best = kInf;
      std::uint32_t arg = pol[u];
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        const double q = q_value(b, k, kc[k], v);
        if (k == pol[u]) cur = q;
        if (q < best) {
          best = q;
          arg = k;
        }
      }
      if (arg != pol[u] && best < cur - rel_tol * std::max(1.0, std::abs(cur))) {
        pol[u] = arg;
        changed = true;
      }
    }
    return changed;
  }

  /// Greedy local policy w.r.t. @p v. With @p tie_tol > 0 (only where the policy is then evaluated
  /// exactly, so its values stay sound), a choice within tie_tol of the best Q is replaced by the
  /// lowest-indexed such choice: equal Q values then give the same policy whatever rounding noise
  /// or convergence order (e.g. exact self-loop updates) separates them. Why it matters: the
  /// heuristic search verifies its envelope with this solver and expands the tips the returned
  /// policy reaches; on problems with many tied optimal plans (the paper's 40states), breaking
  /// ties by noise made it wander across equivalent branches (97 -> 3946 expansions).
  std::vector<std::uint32_t> greedy(const Block& b, const std::vector<double>& kc, const std::vector<double>& v,
                                    double tie_tol = 0.0) const {
    std::vector<std::uint32_t> pol(b.ns, kNone);
    qbuf.resize(b.gch.size());
    if (mode == Mode::Log && linear_ready(b, kc, v)) {
      // In linear space (U = e^(W - ref), as the sweeps): no exp per transition nor log per
      // choice (ippc2006 tireworld p05 at gamma 0.9: greedy was 14% of the solve's instructions).
      // ln is monotone, so the argmin is the same; a tie within tie_tol nats is a ratio e^tie_tol.
      lin.u.resize(b.ns);
      for (std::uint32_t u = 0; u < b.ns; ++u) lin.u[u] = std::exp(v[u] - lin.ref);
      const double tie_ratio = std::exp(tie_tol);
      for (std::uint32_t u = 0; u < b.ns; ++u) {
        double best = kInf;
        for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
          const double q = q_linear(b, u, k);
          qbuf[k] = q;
          if (pol[u] == kNone || q < best) {
            best = q;
            pol[u] = k;
          }
        }
        if (tie_tol > 0 && best < kInf)
          for (auto k = b.sbeg[u]; k < pol[u]; ++k)
            if (qbuf[k] <= best * tie_ratio) {
              pol[u] = k;
              break;
            }
      }
      return pol;
    }
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      double best = maximize() ? -kInf : kInf;
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        const double q = q_value(b, k, kc[k], v);
        qbuf[k] = q;
        if (pol[u] == kNone || (maximize() ? q > best : q < best)) {
          best = q;
          pol[u] = k;
        }
      }
      if (tie_tol > 0 && !maximize() && std::isfinite(best))
        for (auto k = b.sbeg[u]; k < pol[u]; ++k)
          if (qbuf[k] <= best + tie_tol) {
            pol[u] = k;
            break;
          }
    }
    return pol;
  }

  /// Ties for greedy(): far below the bracket's target (a tied choice costs at most this much more,
  /// so the bracket can still close) and far above the rounding of a Q value.
  static double tie_tolerance(double target) { return 1e-3 * target; }

  /// Super states that reach an exit with positive probability under pol (1) or not (0).
  std::vector<std::uint8_t> reaches_exit(const Block& b, const std::vector<std::uint32_t>& pol) const {
    std::vector<std::uint32_t> rb(b.ns + 1, 0), radj;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (pol[u] != kNone)
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) ++rb[b.tg[t] + 1];
    for (std::uint32_t u = 0; u < b.ns; ++u) rb[u + 1] += rb[u];
    radj.resize(rb[b.ns]);
    std::vector<std::uint32_t> fill(rb.begin(), rb.end() - 1);
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (pol[u] != kNone)
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) radj[fill[b.tg[t]]++] = u;
    std::vector<std::uint8_t> good(b.ns, 0);
    std::vector<std::uint32_t> queue;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (pol[u] != kNone && b.has_exit[pol[u]]) {
        good[u] = 1;
        queue.push_back(u);
      }
    for (std::size_t h = 0; h < queue.size(); ++h)
      for (auto i = rb[queue[h]]; i < rb[queue[h] + 1]; ++i)
        if (!good[radj[i]]) {
          good[radj[i]] = 1;
          queue.push_back(radj[i]);
        }
    return good;
  }

  /// Solves dense * x = x (and dense * y = y) in place: Gaussian elimination with partial pivoting
  /// on the n x n row-major matrix in `dense` (overwritten). False on a zero pivot.
  bool dense_solve(std::uint32_t n, Eigen::VectorXd& x, Eigen::VectorXd* y) const {
    double* a = dense.data();
    for (std::uint32_t c = 0; c < n; ++c) {
      std::uint32_t piv = c;
      double best = std::abs(a[static_cast<std::size_t>(c) * n + c]);
      for (std::uint32_t r = c + 1; r < n; ++r) {
        const double v = std::abs(a[static_cast<std::size_t>(r) * n + c]);
        if (v > best) {
          best = v;
          piv = r;
        }
      }
      if (!(best > 0)) return false;
      if (piv != c) {
        std::swap_ranges(a + static_cast<std::size_t>(c) * n, a + static_cast<std::size_t>(c + 1) * n,
                         a + static_cast<std::size_t>(piv) * n);
        std::swap(x[c], x[piv]);
        if (y) std::swap((*y)[c], (*y)[piv]);
      }
      const double* rc = a + static_cast<std::size_t>(c) * n;
      const double inv = 1.0 / rc[c];
      for (std::uint32_t r = c + 1; r < n; ++r) {
        double* rr = a + static_cast<std::size_t>(r) * n;
        if (rr[c] == 0.0) continue;
        const double f = rr[c] * inv;
        rr[c] = 0.0;
        for (std::uint32_t j = c + 1; j < n; ++j) rr[j] -= f * rc[j];
        x[r] -= f * x[c];
        if (y) (*y)[r] -= f * (*y)[c];
      }
    }
    for (std::uint32_t c = n; c-- > 0;) {
      const double* rc = a + static_cast<std::size_t>(c) * n;
      double sx = x[c], sy = y ? (*y)[c] : 0.0;
      for (std::uint32_t j = c + 1; j < n; ++j) {
        sx -= rc[j] * x[j];
        if (y) sy -= rc[j] * (*y)[j];
      }
      x[c] = sx / rc[c];
      if (y) (*y)[c] = sy / rc[c];
    }
    return true;
  }

  /// Exact values of the local policy pol with the hi exit constants. For Log, @p scale is a
  /// finite estimate used to scale the system (values are exact regardless). False when the policy
  /// is improper or (Log) its utility is infinite.
  /// BiCGSTAB with iterative refinement (residual recomputed, correction solved) until the
  /// residual is at the rounding level of the system. False if the solver makes no progress.
  template <class SpMat, class It>
  static bool refined_solve(const SpMat& a, It& it, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                            Eigen::VectorXd& x) {
    // Restarted in chunks of iterations while the residual keeps falling (a policy with
    // infinite utility gives an indefinite system on which BiCGSTAB does not converge).
    x = guess;
    double prev = kInf;
    bool converged = false;
    for (int chunk = 0; chunk < 40 && !converged; ++chunk) {
      Eigen::VectorXd next = it.solveWithGuess(rhs, x);
      if (!next.allFinite()) return false;
      const double err = it.error();
      if (!(err < prev)) return false;
      x = std::move(next);
      converged = it.info() == Eigen::Success;
      if (!converged && chunk >= 2 && !(err < 0.7 * prev)) return false;
      prev = err;
    }
    if (!converged) return false;
    for (int round = 0; round < 6; ++round) {
      const Eigen::VectorXd r = rhs - a * x;
      const double scale = rhs.lpNorm<Eigen::Infinity>() + x.lpNorm<Eigen::Infinity>();
      if (r.lpNorm<Eigen::Infinity>() <= 1e-15 * scale) break;
      const Eigen::VectorXd dx = it.solve(r);
      if (!dx.allFinite() || (it.info() != Eigen::Success && !(it.error() < 1e-3))) break;
      x += dx;
    }
    return true;
  }

  /// The SCCs of a local policy's graph, successors first (as detail::tarjan), in buffers reused
  /// across calls: the policy checks run several times per block, and allocating the generic
  /// Tarjan's work arrays each time cost more than the traversal on small blocks.
  struct PolicyComponents {
    std::vector<std::uint32_t> comp, begin, nodes;
    std::vector<std::uint32_t> index, low, stack, call_v, call_t;
    std::size_t size() const { return begin.size() - 1; }
  };
  mutable PolicyComponents pc;

  const PolicyComponents& policy_components(const Block& b, const std::vector<std::uint32_t>& pol) const {
    // Iterative Tarjan on the policy's graph (one choice per node) in arrays sized once per call
    // (each node is at most once on each stack): no push_back in the loop.
    const std::uint32_t n = b.ns;
    PolicyComponents& c = pc;
    c.comp.assign(n, kNone);
    c.index.assign(n, kNone);
    c.low.resize(n);
    c.begin.resize(n + 1);
    c.nodes.resize(n);
    c.stack.resize(n);
    c.call_v.resize(n);
    c.call_t.resize(n);
    std::uint32_t* comp = c.comp.data();
    std::uint32_t* index = c.index.data();
    std::uint32_t* low = c.low.data();
    std::uint32_t* stack = c.stack.data();
    std::uint32_t* call_v = c.call_v.data();
    std::uint32_t* call_t = c.call_t.data();
    std::uint32_t sp = 0, cp = 0, nn = 0, nc = 0, counter = 0;
    c.begin[0] = 0;
    const std::uint32_t* tg = b.tg.data();
    const std::uint32_t* cbeg = b.cbeg.data();
    const std::uint32_t* pl = pol.data();
    for (std::uint32_t root = 0; root < n; ++root) {
      if (index[root] != kNone) continue;
      index[root] = low[root] = counter++;
      stack[sp++] = root;
      call_v[cp] = root;
      call_t[cp++] = cbeg[pl[root]];
      while (cp > 0) {
        const std::uint32_t v = call_v[cp - 1];
        const std::uint32_t end = cbeg[pl[v] + 1];
        std::uint32_t t = call_t[cp - 1];
        bool descended = false;
        while (t < end) {
          const std::uint32_t w = tg[t++];
          if (index[w] == kNone) {
            call_t[cp - 1] = t;
            index[w] = low[w] = counter++;
            stack[sp++] = w;
            call_v[cp] = w;
            call_t[cp++] = cbeg[pl[w]];
            descended = true;
            break;
          }
          if (comp[w] == kNone) low[v] = std::min(low[v], index[w]);  // on the stack
        }
        if (descended) continue;
        if (low[v] == index[v]) {
          std::uint32_t u;
          do {
            u = stack[--sp];
            comp[u] = nc;
            c.nodes[nn++] = u;
          } while (u != v);
          c.begin[++nc] = nn;
        }
        --cp;
        if (cp > 0) {
          const std::uint32_t p = call_v[cp - 1];
          low[p] = std::min(low[p], low[v]);
        }
      }
    }
    c.begin.resize(nc + 1);
    return c;
  }

  /// Solves (I - M) x = rhs (and (I - M) y = 1) for the policy's matrix M component by component:
  /// the SCCs of the policy graph in reverse topological order, each with the values of the
  /// components it leads to already known. Singletons take the exact self-loop formula, small
  /// components a dense LU, larger ones a sparse LU. Why: under a fixed policy most blocks fall
  /// apart into far smaller components (often chains of singletons), so this is linear time where
  /// a factorization of the whole block (what it replaced) dominated the solve on IPPC models.
  /// False when the policy is improper (a component without an exit, directly or through the
  /// components after it) or its Log-mode retry loop diverges (self mass >= 1).
  template <class Coef>
  bool solve_by_components(const Block& b, const std::vector<std::uint32_t>& pol, const Eigen::VectorXd& rhs,
                           const Coef& coef, Eigen::VectorXd& x, Eigen::VectorXd* y) const {
    const std::uint32_t n = b.ns;
    const PolicyComponents& comps = pc;  // policy_components(b, pol), computed by the caller
    std::vector<std::uint32_t> local;  // per super state of the current component: its local index
    for (std::size_t c = 0; c < comps.size(); ++c) {
      const std::uint32_t c0 = comps.begin[c], c1 = comps.begin[c + 1], sz = c1 - c0;
      bool proper = false;
      for (auto i = c0; i < c1 && !proper; ++i) {
        const std::uint32_t u = comps.nodes[i];
        if (b.has_exit[pol[u]]) proper = true;
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1] && !proper; ++t) proper = comps.comp[b.tg[t]] != c;
      }
      if (!proper) return false;
      if (sz == 1) {
        const std::uint32_t u = comps.nodes[c0];
        double self = 0, ax = rhs[u], ay = 1.0;
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) {
          const double a = coef(u, t);
          if (b.tg[t] == u) {
            self += a;
          } else {
            ax += a * x[b.tg[t]];
            if (y) ay += a * (*y)[b.tg[t]];
          }
        }
        if (!(self < 1.0)) return false;
        x[u] = ax / (1.0 - self);
        if (y) (*y)[u] = ay / (1.0 - self);
        continue;
      }
      if (local.empty()) local.assign(n, kNone);
      for (auto i = c0; i < c1; ++i) local[comps.nodes[i]] = i - c0;
      Eigen::VectorXd cx(sz), cy;
      if (y) cy.resize(sz);
      for (auto i = c0; i < c1; ++i) {
        const std::uint32_t u = comps.nodes[i];
        double ax = rhs[u], ay = 1.0;
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t)
          if (comps.comp[b.tg[t]] != c) {
            const double a = coef(u, t);
            ax += a * x[b.tg[t]];
            if (y) ay += a * (*y)[b.tg[t]];
          }
        cx[i - c0] = ax;
        if (y) cy[i - c0] = ay;
      }
      if (sz <= kDenseLimit) {
        dense.assign(static_cast<std::size_t>(sz) * sz, 0.0);
        for (auto i = c0; i < c1; ++i) {
          const std::uint32_t u = comps.nodes[i];
          double* row = dense.data() + static_cast<std::size_t>(i - c0) * sz;
          row[i - c0] += 1.0;
          for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t)
            if (comps.comp[b.tg[t]] == c) row[local[b.tg[t]]] -= coef(u, t);
        }
        if (!dense_solve(sz, cx, y ? &cy : nullptr)) return false;
      } else {
        using SpMat = Eigen::SparseMatrix<double>;
        std::vector<Eigen::Triplet<double>> trip;
        for (auto i = c0; i < c1; ++i) {
          const std::uint32_t u = comps.nodes[i];
          trip.emplace_back(i - c0, i - c0, 1.0);
          for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t)
            if (comps.comp[b.tg[t]] == c) trip.emplace_back(i - c0, local[b.tg[t]], -coef(u, t));
        }
        SpMat a(sz, sz);
        a.setFromTriplets(trip.begin(), trip.end());
        Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
        lu.compute(a);
        if (lu.info() != Eigen::Success) return false;
        cx = lu.solve(Eigen::VectorXd(cx));
        if (lu.info() != Eigen::Success) return false;
        if (y) cy = lu.solve(Eigen::VectorXd(cy));
      }
      for (auto i = c0; i < c1; ++i) {
        x[comps.nodes[i]] = cx[i - c0];
        if (y) (*y)[comps.nodes[i]] = cy[i - c0];
      }
    }
    return true;
  }

  /// @p iterative: BiCGSTAB instead of a sparse LU (large blocks); the values are then approximate
  /// and only used through certificates that check them (large_block_pi).
  bool evaluate(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& scale,
                std::vector<double>& out, std::vector<double>* steps = nullptr, bool iterative = false) const {
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (pol[u] == kNone) return false;
    if (iterative) {
      const auto good = reaches_exit(b, pol);
      for (auto g : good)
        if (!g) return false;
    }
    const std::uint32_t n = b.ns;
    // System (I - M) x = rhs; for Log, M_ut = P e^(lambda c + scale_t - scale_u) and W = scale + ln x.
    // @p steps (optional): a positive d with d - M d > 0 (the solution of (I - M) y = 1, mapped back
    // to unscaled units), used for the lower-bound certificate.
    Eigen::VectorXd rhs(n), x, y;
    for (std::uint32_t u = 0; u < n; ++u) {
      const auto k = pol[u];
      if (mode == Mode::Log) {
        if (!std::isfinite(scale[u]) || num.k_hi[k] == kInf) return false;
        rhs[u] = num.k_hi[k] == -kInf ? 0.0 : std::exp(num.k_hi[k] - scale[u]);
      } else {
        rhs[u] = num.k_hi[k];
      }
    }
    auto coef = [&](std::uint32_t u, std::uint32_t t) {
      return mode == Mode::Log ? std::exp(W[t] + scale[b.tg[t]] - scale[u]) : W[t];
    };
    bool by_components = !iterative;
    if (iterative) {
      // Large blocks: exact by components too when the policy's graph falls apart into
      // components small enough for a sparse LU (ippc2006 blocksworld p01: one 103k-state block,
      // whose BiCGSTAB evaluations took half the solve).
      policy_components(b, pol);
      std::uint32_t largest = 0;
      for (std::size_t c = 0; c < pc.size(); ++c) largest = std::max(largest, pc.begin[c + 1] - pc.begin[c]);
      by_components = largest <= kExactEvaluationLimit;
    } else {
      policy_components(b, pol);
    }
    if (by_components) {
      x.resize(n);
      if (steps) y.resize(n);
      if (!solve_by_components(b, pol, rhs, coef, x, steps ? &y : nullptr)) return false;
    } else if (n <= kDenseLimit) {
      // Dense Gaussian elimination with partial pivoting in a reused row-major buffer: far cheaper
      // than a sparse factorization (or a heap-allocating dense one) for the many small blocks.
      const std::size_t nn = static_cast<std::size_t>(n) * n;
      dense.assign(nn, 0.0);
      for (std::uint32_t u = 0; u < n; ++u) {
        double* row = dense.data() + static_cast<std::size_t>(u) * n;
        row[u] = 1.0;
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) row[b.tg[t]] -= coef(u, t);
      }
      x = rhs;
      if (steps) y = Eigen::VectorXd::Ones(n);
      if (!dense_solve(n, x, steps ? &y : nullptr)) return false;
    } else {
      using SpMat = Eigen::SparseMatrix<double>;
      std::vector<Eigen::Triplet<double>> trip;
      for (std::uint32_t u = 0; u < n; ++u) {
        trip.emplace_back(u, u, 1.0);
        for (auto t = b.cbeg[pol[u]]; t < b.cbeg[pol[u] + 1]; ++t) trip.emplace_back(u, b.tg[t], -coef(u, t));
      }
      SpMat a(n, n);
      a.setFromTriplets(trip.begin(), trip.end());
      if (iterative) {
        Eigen::BiCGSTAB<SpMat> it;
        it.setTolerance(1e-10);
        it.setMaxIterations(100);
        it.compute(a);
        if (it.info() != Eigen::Success) return false;
        Eigen::VectorXd guess(n);
        for (std::uint32_t u = 0; u < n; ++u) guess[u] = mode == Mode::Log ? 1.0 : (std::isfinite(scale[u]) ? scale[u] : 0.0);
        if (!refined_solve(a, it, rhs, guess, x)) return false;
        if (steps && !refined_solve(a, it, Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n), y)) return false;
            } else {
        Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
        lu.compute(a);
        if (lu.info() != Eigen::Success) return false;
        x = lu.solve(rhs);
        if (lu.info() != Eigen::Success) return false;
        if (steps) y = lu.solve(Eigen::VectorXd::Ones(n));
      }
    }
    out.resize(n);
    for (std::uint32_t u = 0; u < n; ++u) {
      if (!std::isfinite(x[u])) return false;
      if (mode == Mode::Log) {
        if (!(x[u] > 0)) return false;
        out[u] = scale[u] + std::log(x[u]);
      } else {
        out[u] = x[u];
      }
    }
    if (steps) {
      steps->assign(n, 0.0);
      for (std::uint32_t u = 0; u < n; ++u) {
        // Log: with S = diag(e^(scale - W)), M' = S^-1 M S, so d = S y has d - M d = S 1 > 0.
        const double d = mode == Mode::Log ? y[u] * std::exp(scale[u] - out[u]) : y[u];
        if (!(d > 0) || !std::isfinite(d)) {
          steps->clear();
          break;
        }
        (*steps)[u] = d;
      }
    }
    return true;
  }

  /// Lower-bound certificate: l = value - exit_gap - tau d (d from evaluate) is a sound lower bound
  /// if T l >= l at every super state (T with the lower exit constants), checked with a margin
  /// covering the rounding of the check itself. Why: for an optimal proper policy pi* (finite
  /// utility) l <= T l <= T_pi* l implies l <= T_pi*^n l -> v*_lo <= v* (T_pi* is an affine map
  /// with spectral radius < 1 in U = e^W resp. in expected cost); if the optimum is infinite the
  /// claim is trivial. Requires internal costs >= 0 and collapsed zero-cost end components.
  /// lower_certificate()'s check T l >= l in linear space (Log mode, linear_ready): with
  /// U = e^(l - ref), T_k U = e^(K_lo - ref) + sum p e^(lambda c) U(t) over all internal transitions
  /// (self-loops included: the plain operator), one exp per state instead of one per transition
  /// and a log per choice (ippc2006 tireworld p05 at gamma 0.9: the log-space check was 17% of the
  /// solve). Rounding: every factor (U, the weights lin.e, the constants lin.k) comes from an exp
  /// whose argument was rounded by at most ulp * A nats (A bounds |ref|, |l|, |K_lo| and lambda |c|),
  /// so has relative error <= E = 8 ulp (A + 2); a sum of n + 1 positive products then has relative
  /// error <= (n + 3) E, and the check accepts only Q >= U(u) (1 + (n + 4) 2E), which implies the exact
  /// inequality.
  bool lower_certificate_linear(const Block& b, const std::vector<double>& l) const {
    constexpr double ulp = 1.2e-16;
    const std::uint32_t n = b.ns;
    double a = std::abs(lin.ref);
    for (std::uint32_t u = 0; u < n; ++u) {
      if (!std::isfinite(l[u])) return false;
      a = std::max(a, std::abs(l[u]));
    }
    for (const double kc : num.k_lo)
      if (std::isfinite(kc)) a = std::max(a, std::abs(kc));
    for (const double c : b.tc) a = std::max(a, lambda * std::abs(c));
    const double e_rel = 8.0 * ulp * (a + 2.0);
    lin.u.resize(n);
    for (std::uint32_t u = 0; u < n; ++u) lin.u[u] = std::exp(l[u] - lin.ref);
    const std::uint32_t* tg = b.tg.data();
    const double* e = lin.e.data();
    const double* x = lin.u.data();
    for (std::uint32_t u = 0; u < n; ++u) {
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        if (num.k_lo[k] == kInf) continue;  // T_k l = +inf >= l(u)
        double q = lin.k[k];
        for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += e[t] * x[tg[t]];
        const double nterms = static_cast<double>(b.cbeg[k + 1] - b.cbeg[k] + 4);
        if (!(q >= x[u] * (1.0 + 2.0 * nterms * e_rel))) return false;
      }
    }
    return true;
  }

  bool lower_certificate(const Block& b, const std::vector<double>& value, const std::vector<double>& d,
                         double tau, std::vector<double>& l) const {
    const std::uint32_t n = b.ns;
    l.resize(n);
    for (std::uint32_t u = 0; u < n; ++u) l[u] = value[u] - num.exit_gap - tau * d[u];
    constexpr double ulp = 1.2e-16;
    if (mode == Mode::Log && linear_ready(b, num.k_lo, l)) return lower_certificate_linear(b, l);
    for (std::uint32_t u = 0; u < n; ++u) {
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
        double err;
        const double q = q_with_error(b, k, num.k_lo[k], l, err);
        if (!(q >= l[u] + err + 4.0 * ulp * std::abs(l[u]))) return false;
      }
    }
    return true;
  }

  /// Upper certificate for policy @p pol (proper): u = value + tau d with T_pol u <= u at every
  /// super state (hi exit constants), checked with a rounding margin. Why: T_pol is monotone and
  /// affine (in U = e^W for Log) with T_pol u <= u; properness (every state reaches an exit with
  /// positive probability) makes T_pol^n u - u strictly decreasing along every path, so the
  /// spectral radius of its linear part is < 1 and v_pol = lim T_pol^n u <= u.
  bool upper_certificate(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& value,
                         const std::vector<double>& d, double tau, std::vector<double>& u) const {
    const std::uint32_t n = b.ns;
    u.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) u[i] = value[i] + tau * d[i];
    constexpr double ulp = 1.2e-16;
    for (std::uint32_t i = 0; i < n; ++i) {
      const auto k = pol[i];
      double err;
      const double q = q_with_error(b, k, num.k_hi[k], u, err);
      if (!(q + err <= u[i] - 4.0 * ulp * std::abs(u[i]))) return false;
    }
    return true;
  }

  /// Large blocks (no sparse LU): policy iteration from the greedy policy of @p vlo, each policy
  /// evaluated by BiCGSTAB; at every policy both certificates are tried (upper: u = v + tau_u d
  /// with T_pol u <= u; lower: l = v - exit_gap - tau_l d with T l >= l). On success @p vlo is
  /// raised to l, @p vhi is u and @p pol the policy (upper - lower <= target). False when the
  /// policies stop improving before both certificates hold (the caller keeps iterating values).
  /// @p tau_min > 0 (stalled iterates, see solve_block): the certificates' step at least this, so
  /// that they can hold where the room the target leaves is below the rounding of the checks.
  bool large_block_pi(const Block& b, std::vector<double>& vlo, double target, std::vector<double>& vhi,
                      std::vector<std::uint32_t>& pol, double tau_min = 0.0) {
    if (target <= num.exit_gap && !(tau_min > 0)) return false;
    auto g = greedy(b, num.k_lo, vlo, tie_tolerance(target));
    {
      // Make it proper: states that do not reach an exit under g take the attractor's choice
      // (which moves closer to an exit or to a state that reaches one).
      const auto good = reaches_exit(b, g);
      std::vector<std::uint32_t> att;
      for (std::uint32_t i = 0; i < b.ns; ++i)
        if (!good[i]) {
          if (att.empty()) att = attractor(b);
          g[i] = att[i];
        }
    }
    std::vector<double> val, d, u, l, scale = vlo;
    for (int iter = 0; iter < 60; ++iter) {
      if (!evaluate(b, g, scale, val, &d, true) || d.empty()) {
        if (iter > 0) return false;
        g = attractor(b);
        if (!evaluate(b, g, scale, val, &d, true) || d.empty()) return false;
      }
      ++sweeps;
      updates += b.tg.size();
      // Residual of the approximate solution, in units of d: T_g v - v <= r d.
      double r = 0, dmax = 0;
      for (std::uint32_t i = 0; i < b.ns; ++i) {
        const auto k = g[i];
        double q;
        if (mode == Mode::Log) {
          q = q_log(b, k, num.k_hi[k], val);
        } else {
          q = num.k_hi[k];
          for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += W[t] * val[b.tg[t]];
        }
        r = std::max(r, std::abs(q - val[i]) / d[i]);  // |T_g v - v| <= r d
        dmax = std::max(dmax, d[i]);
      }
      updates += b.tg.size();
      // Both certificates get 0.45 of the room (upper - lower = (tau_u + tau_l) d + exit_gap <=
      // target); they hold when the residual |T_g v - v| is below tau d minus the rounding margin.
      const double room = std::max(0.0, target - num.exit_gap) / dmax;
      const double tau = std::max(0.45 * room, tau_min);
      if (r * dmax < tau && upper_certificate(b, g, val, d, tau, u)) {
        updates += b.tg.size();
        if (lower_certificate(b, val, d, tau, l)) {
          updates += b.tg.size();
          for (std::uint32_t i = 0; i < b.ns; ++i) vlo[i] = std::max(vlo[i], std::min(l[i], u[i]));
          vhi = u;
          pol = g;
          return true;
        }
        updates += b.tg.size();
      }
      // Policy improvement on the hi constants (switch only on a clear improvement).
      const bool changed = improve_policy(b, num.k_hi, val, g, 1e-13);
      updates += b.tg.size();
      if (!changed) return false;
      scale = val;
    }
    return false;
  }

  /// Optimistic upper bound for large blocks (no sparse factorization): u = vlo + tau, then a few
  /// Jacobi steps u <- T u; once T u <= u everywhere, the greedy policy w.r.t. u is proper (zero-cost
  /// end components are collapsed and internal costs are >= 0) and its value is <= T u <= u, so
  /// T u is a sound upper bound. Returns false if the check fails.
  bool optimistic_upper(const Block& b, const std::vector<double>& vlo, double tau, std::vector<double>& out,
                        std::vector<std::uint32_t>& pol) {
    std::vector<double> u(b.ns), tu(b.ns);
    for (std::uint32_t i = 0; i < b.ns; ++i) u[i] = vlo[i] + tau;
    for (int round = 0; round < 4; ++round) {
      bool ok_all = true;
      for (std::uint32_t i = 0; i < b.ns; ++i) {
        double best = kInf;
        for (auto k = b.sbeg[i]; k < b.sbeg[i + 1]; ++k) {
          double q;
          if (mode == Mode::Log) {
            q = q_log(b, k, num.k_hi[k], u);
          } else {
            q = num.k_hi[k];
            for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += W[t] * u[b.tg[t]];
          }
          best = std::min(best, q);
        }
        tu[i] = best;
        if (!(best <= u[i])) ok_all = false;
      }
      updates += b.tg.size();
      if (ok_all) {
        pol = greedy(b, num.k_hi, u);
        out = tu;
        return true;
      }
      u.swap(tu);
    }
    return false;
  }

  /// Collatz-Wielandt certificate (Log): the largest set S of super states such that every choice
  /// of every state in S satisfies sum_{t in S} P e^(lambda c) e^v(t) >= e^v(s), up to rounding
  /// (kSpectralTolerance). Then every policy's transformed matrix on S has spectral radius >= 1,
  /// so no policy has finite utility from any state of S. Ties are the rule, not the exception:
  /// at the boundary gamma of a retry probability (ippc2006 blocksworld at gamma = 0.9,
  /// pick-tower retries with 9/10 e^lambda = 1) the optimal policy's radius is exactly 1, the
  /// iterates grow only linearly in U, and a strict margin (1e-12, the rule before) certified
  /// nothing: value iteration ran for minutes.
  std::vector<std::uint8_t> divergence_certificate(const Block& b, const std::vector<double>& v0) const {
    // Candidate vector: x = ln sum_{j<L} e^(v_j) over L Jacobi iterates v_j = T^j v0. As T is
    // monotone and superadditive in U = e^W (a minimum of linear maps), T e^x >= e^x + e^(v_L) - e^(v_0),
    // so wherever the iterates keep growing, x satisfies the certificate; it is then checked directly.
    const std::size_t len = std::min<std::size_t>(2 * static_cast<std::size_t>(b.ns) + 2, 258);
    {
      // The same iterates in linear space (U = e^(v - R), as sweep_log), where the span allows:
      // a Jacobi step is then a sparse product instead of an exp per transition (ippc2006
      // blocksworld p01 at gamma 0.9: these iterates were most of a many-second solve).
      double vmax = -kInf, vmin = kInf;
      for (std::uint32_t u = 0; u < b.ns; ++u)
        if (std::isfinite(v0[u])) {
          vmax = std::max(vmax, v0[u]);
          vmin = std::min(vmin, v0[u]);
        }
      if (lin.e.size() == b.tg.size() && vmax > -kInf && vmax - vmin <= 600.0 && lin.kmax - vmax <= 600.0) {
        double ref = vmax;
        std::vector<double> kk(b.gch.size()), u(b.ns), next(b.ns), acc(b.ns);
        for (std::size_t k = 0; k < kk.size(); ++k) kk[k] = std::exp(num.k_lo[k] - ref);
        for (std::uint32_t i = 0; i < b.ns; ++i) acc[i] = u[i] = std::exp(v0[i] - ref);
        for (std::size_t j = 1; j < len; ++j) {
          double top = 0;
          for (std::uint32_t i = 0; i < b.ns; ++i) {
            double best = kInf;
            for (auto k = b.sbeg[i]; k < b.sbeg[i + 1]; ++k) {
              double q = kk[k];
              for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += lin.e[t] * u[b.tg[t]];
              best = q < best ? q : best;
            }
            next[i] = std::max(best, u[i]);
            if (std::isfinite(next[i])) top = std::max(top, next[i]);
          }
          u.swap(next);
          for (std::uint32_t i = 0; i < b.ns; ++i) acc[i] += u[i];
          if (top > 1e250) {  // rescale: R grows by ln 1e250
            constexpr double f = 1e-250;
            for (auto& z : kk) z *= f;
            for (std::uint32_t i = 0; i < b.ns; ++i) {
              u[i] *= f;
              acc[i] *= f;
            }
            ref -= std::log(f);
          }
        }
        std::vector<double> x(b.ns);
        for (std::uint32_t i = 0; i < b.ns; ++i) x[i] = acc[i] == kInf ? kInf : ref + std::log(acc[i]);
        return or_perron(b, certificate_on(b, x, v0), v0);
      }
    }
    std::vector<double> v = v0, next(b.ns), x = v0;
    for (std::size_t j = 1; j < len; ++j) {
      for (std::uint32_t u = 0; u < b.ns; ++u) {
        double best = kInf;
        for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) best = std::min(best, q_log(b, k, num.k_lo[k], v));
        next[u] = std::max(best, v[u]);
      }
      v.swap(next);
      for (std::uint32_t u = 0; u < b.ns; ++u) x[u] = detail::log_add(x[u], v[u]);
    }
    return or_perron(b, certificate_on(b, x, v0), v0);
  }

  /// When @p cert proves no state infinite beyond those already known (v0 = +inf), retries with
  /// the Perron candidate. The candidate above sums affine iterates (exit constants included): it
  /// satisfies the certificate only where the iterates grow by more than their exit constants,
  /// which fails where the radius is exactly 1 and U grows linearly by exactly those constants
  /// (a two-state cycle of weight 9/10 e^lambda = 1 at gamma = 0.9 ran to max_sweeps).
  std::vector<std::uint8_t> or_perron(const Block& b, std::vector<std::uint8_t> cert,
                                      const std::vector<double>& v0) const {
    bool proved = false;
    for (std::uint32_t u = 0; u < b.ns && !proved; ++u) proved = cert[u] && v0[u] != kInf;
    if (proved) return cert;
    const auto more = certificate_on(b, perron_candidate(b, v0), v0);
    for (std::uint32_t u = 0; u < b.ns; ++u) cert[u] |= more[u];
    return cert;
  }

  /// Candidate of the homogeneous operator (M y)(s) = min over choices of sum_{t in block}
  /// P e^(lambda c) y(t), exits left out: lazy power iterates y <- (y + M y) / 2, normalized to
  /// max 1, from y = e^(v0 - max v0). They approach M's nonlinear Perron vector (the lazy form
  /// converges on periodic cycles too), on which every sustaining choice holds with equality.
  /// Choices entering proven-infinite states, or with a proven-infinite exit, count as +inf.
  std::vector<double> perron_candidate(const Block& b, const std::vector<double>& v0) const {
    double vmax = -kInf;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (std::isfinite(v0[u])) vmax = std::max(vmax, v0[u]);
    std::vector<double> y(b.ns), next(b.ns), e(b.tg.size());
    for (std::size_t t = 0; t < e.size(); ++t) e[t] = std::exp(W[t]);
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      // Far below the top the start is 0 (underflow); the iterates fill such states in.
      y[u] = v0[u] == kInf ? kInf : std::isfinite(vmax) ? std::exp(std::max(v0[u] - vmax, -700.0)) : 1.0;
    }
    const std::size_t len = std::min<std::size_t>(4 * static_cast<std::size_t>(b.ns) + 4, 512);
    for (std::size_t j = 0; j < len; ++j) {
      double top = 0, change = 0;
      for (std::uint32_t u = 0; u < b.ns; ++u) {
        if (y[u] == kInf) {
          next[u] = kInf;
          continue;
        }
        double best = kInf;
        for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) {
          if (num.k_lo[k] == kInf) continue;
          double q = 0;
          for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) q += e[t] * y[b.tg[t]];
          best = q < best ? q : best;
        }
        next[u] = best == kInf ? y[u] : 0.5 * (y[u] + best);
        if (next[u] < kInf) top = std::max(top, next[u]);
      }
      if (!(top > 0)) break;
      for (std::uint32_t u = 0; u < b.ns; ++u)
        if (next[u] < kInf) {
          next[u] /= top;
          change = std::max(change, std::abs(next[u] - y[u]));
        }
      y.swap(next);
      if (change <= 1e-16) break;
    }
    std::vector<double> x(b.ns);
    for (std::uint32_t u = 0; u < b.ns; ++u) x[u] = y[u] > 0 ? std::log(y[u]) : -kInf;
    return x;
  }

  /// The largest set S of the certificate for candidate @p v (log space). States with v0 = +inf
  /// (proven infinite) belong to S and sustain every choice entering them. A worklist: a state
  /// leaves S when one of its choices' internal mass falls short, and only the choices entering
  /// it are checked again (a pass over every state per removal round cost seconds on ippc2006
  /// blocksworld p01, whose removals cascade through about 50k states).
  std::vector<std::uint8_t> certificate_on(const Block& b, const std::vector<double>& v,
                                           const std::vector<double>& v0) const {
    const std::uint32_t nc = static_cast<std::uint32_t>(b.gch.size());
    std::vector<std::uint8_t> in(b.ns, 1);
    std::vector<std::uint32_t> state_of(nc);
    for (std::uint32_t u = 0; u < b.ns; ++u)
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) state_of[k] = u;
    // Does choice k of state u keep its mass inside S? Linear space relative to e^v(u): the mass
    // sum_{t in S} e^(W + v(t) - v(u)) against e^(-tolerance), one exp per transition.
    auto sustains = [&](std::uint32_t u, std::uint32_t k) {
      // A choice exiting to a state already proven infinite (lower exit constant +inf, e.g.
      // removed by an earlier certificate or inherited from a warm start) has infinite utility.
      if (num.k_lo[k] == kInf) return true;
      double mass = 0;
      for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
        const auto g = b.tg[t];
        if (!in[g]) continue;
        if (v[g] == kInf) return true;
        mass += std::exp(W[t] + v[g] - v[u]);
      }
      return mass >= std::exp(-kSpectralTolerance * (1.0 + std::abs(v[u])));
    };
    std::vector<std::uint32_t> queue;
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      if (v0[u] == kInf) continue;  // proven infinite: stays
      bool keep = b.sbeg[u] < b.sbeg[u + 1] && std::isfinite(v[u]);
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1] && keep; ++k) keep = sustains(u, k);
      if (!keep) {
        in[u] = 0;
        queue.push_back(u);
      }
    }
    if (queue.empty()) return in;
    // Reverse edges: target super state -> the local choices with a transition into it.
    std::vector<std::uint32_t> rb(b.ns + 1, 0), rc(b.tg.size());
    for (auto g : b.tg) ++rb[g + 1];
    for (std::uint32_t u = 0; u < b.ns; ++u) rb[u + 1] += rb[u];
    {
      std::vector<std::uint32_t> fill(rb.begin(), rb.end() - 1);
      for (std::uint32_t k = 0; k < nc; ++k)
        for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) rc[fill[b.tg[t]]++] = k;
    }
    for (std::size_t h = 0; h < queue.size(); ++h)
      for (auto i = rb[queue[h]]; i < rb[queue[h] + 1]; ++i) {
        const auto k = rc[i];
        const auto u = state_of[k];
        if (in[u] && v0[u] != kInf && !sustains(u, k)) {
          in[u] = 0;
          queue.push_back(u);
        }
      }
    return in;
  }

  /// Attractor policy towards the exits (every super state that can reach an exit).
  std::vector<std::uint32_t> attractor(const Block& b) const {
    std::vector<std::uint32_t> pol(b.ns, kNone);
    // reverse edges: target super -> local choice
    std::vector<std::uint32_t> rb(b.ns + 1, 0), rc;
    for (std::uint32_t k = 0; k < b.gch.size(); ++k)
      for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) ++rb[b.tg[t] + 1];
    for (std::uint32_t u = 0; u < b.ns; ++u) rb[u + 1] += rb[u];
    rc.resize(rb[b.ns]);
    std::vector<std::uint32_t> fill(rb.begin(), rb.end() - 1), state_of(b.gch.size());
    for (std::uint32_t u = 0; u < b.ns; ++u)
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) state_of[k] = u;
    for (std::uint32_t k = 0; k < b.gch.size(); ++k)
      for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) rc[fill[b.tg[t]]++] = k;
    std::vector<std::uint32_t> queue;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k)
        if (b.has_exit[k] && pol[u] == kNone && (mode != Mode::Log || num.k_hi[k] < kInf)) {
          pol[u] = k;
          queue.push_back(u);
        }
    for (std::size_t h = 0; h < queue.size(); ++h)
      for (auto i = rb[queue[h]]; i < rb[queue[h] + 1]; ++i) {
        const auto k = rc[i];
        const auto u = state_of[k];
        if (pol[u] == kNone) {
          pol[u] = k;
          queue.push_back(u);
        }
      }
    return pol;
  }

  /// Raises @p vlo to the bound of the all-outcome determinization: d(u) = the least, over u's
  /// choices and their outcomes, of the outcome's cost (internal units) plus d of the outcome
  /// (exits at their lower values), by Dijkstra backwards from the exits. Why it is a lower bound
  /// on the optimum: a choice's Q value is an expectation (Log: a log-mean-exp, which is at least
  /// the mean) of its outcomes' cost-plus-value, so at least their minimum; a self-loop of cost
  /// >= 0 only raises it. Why: value iteration from the flat start needs one sweep per step of
  /// the longest chain before its greedy policy is even proper (ippc2006 elevators: 3 failed
  /// policy checks per block); from this start the first check usually closes the bracket.
  /// Requires internal costs >= 0 (the caller's branch).
  void deterministic_lower(const Block& b, std::vector<double>& vlo) {
    const double unit = mode == Mode::Log ? lambda : 1.0;
    const std::uint32_t ns = b.ns;
    const std::size_t nk = b.gch.size(), nt = b.tg.size();
    dl_owner.resize(nk);
    for (std::uint32_t u = 0; u < ns; ++u)
      for (auto k = b.sbeg[u]; k < b.sbeg[u + 1]; ++k) dl_owner[k] = u;
    dl_rb.assign(ns + 1, 0);
    for (std::size_t t = 0; t < nt; ++t) ++dl_rb[b.tg[t] + 1];
    for (std::uint32_t u = 0; u < ns; ++u) dl_rb[u + 1] += dl_rb[u];
    // The reverse lists hold each edge's source and cost themselves, so that the search below
    // reads them in order (by index into the choices and transitions, each edge cost two
    // scattered loads: blocksworld p01's 1.3 M-transition block spent most of its search there).
    dl_rw.resize(nt);
    dl_rc.resize(nt);
    dl_fill.assign(dl_rb.begin(), dl_rb.end() - 1);
    for (std::uint32_t k = 0; k < nk; ++k) {
      const std::uint32_t w = dl_owner[k];
      for (auto t = b.cbeg[k]; t < b.cbeg[k + 1]; ++t) {
        const auto at = dl_fill[b.tg[t]]++;
        dl_rw[at] = w;
        dl_rc[at] = unit * b.tc[t];
      }
    }
    dl_d.assign(ns, kInf);
    for (std::uint32_t k = 0; k < nk; ++k)
      for (auto e = b.ebeg[k]; e < b.ebeg[k + 1]; ++e) {
        const double v = unit * b.ec[e] + lo[b.ex[e]];
        if (v < dl_d[dl_owner[k]]) dl_d[dl_owner[k]] = v;
      }
    using Item = std::pair<double, std::uint32_t>;
    dl_heap.clear();
    for (std::uint32_t u = 0; u < ns; ++u)
      if (dl_d[u] < kInf) dl_heap.emplace_back(dl_d[u], u);
    const auto cmp = [](const Item& a, const Item& c) { return a.first > c.first; };
    std::make_heap(dl_heap.begin(), dl_heap.end(), cmp);
    while (!dl_heap.empty()) {
      std::pop_heap(dl_heap.begin(), dl_heap.end(), cmp);
      const auto [du, u] = dl_heap.back();
      dl_heap.pop_back();
      if (du > dl_d[u]) continue;  // stale entry
      for (auto i = dl_rb[u]; i < dl_rb[u + 1]; ++i) {
        const std::uint32_t w = dl_rw[i];
        const double c = du + dl_rc[i];
        if (w != u && c < dl_d[w]) {
          dl_d[w] = c;
          dl_heap.emplace_back(c, w);
          std::push_heap(dl_heap.begin(), dl_heap.end(), cmp);
        }
      }
    }
    for (std::uint32_t u = 0; u < ns; ++u)
      if (dl_d[u] < kInf && dl_d[u] > vlo[u]) vlo[u] = dl_d[u];
  }
  std::vector<std::uint32_t> dl_owner, dl_rb, dl_rw, dl_fill;
  std::vector<double> dl_d, dl_rc;
  std::vector<std::pair<double, std::uint32_t>> dl_heap;

  /// The largest finite |v| over the block's super states.
  static double magnitude(const Block& b, const std::vector<double>& v) {
    double a = 0;
    for (std::uint32_t u = 0; u < b.ns; ++u)
      if (std::isfinite(v[u])) a = std::max(a, std::abs(v[u]));
    return a;
  }

  /// Whether a sweep that changed no value by more than @p delta left the lower iterates @p v
  /// where rounding alone moves them (a fixpoint of the sweep in floating point, or changes of a
  /// few ulps): more sweeps cannot narrow the bracket.
  static bool stalled(const Block& b, const std::vector<double>& v, double delta) {
    constexpr double ulp = 1.2e-16;
    return delta <= 16.0 * ulp * (1.0 + magnitude(b, v));
  }

  /// A step tau for the certificates (l = v - tau d, u = v + tau d) well above the rounding
  /// margins of their checks (q_with_error, lower_certificate_linear: a few ulps per term of
  /// the largest magnitude involved), so that they hold at the iterates' fixpoint.
  double rounding_step(const Block& b, const std::vector<double>& v) const {
    constexpr double ulp = 1.2e-16;
    double a = magnitude(b, v);
    for (std::size_t k = 0; k < b.gch.size(); ++k) {
      if (std::isfinite(num.k_lo[k])) a = std::max(a, std::abs(num.k_lo[k]));
      if (std::isfinite(num.k_hi[k])) a = std::max(a, std::abs(num.k_hi[k]));
    }
    std::uint32_t terms = 0;
    for (std::size_t k = 0; k < b.gch.size(); ++k) terms = std::max(terms, b.cbeg[k + 1] - b.cbeg[k]);
    if (mode == Mode::Log)
      for (const double c : b.tc) a = std::max(a, lambda * std::abs(c));
    return 32.0 * (terms + 4.0) * ulp * (a + 2.0);
  }

  // ---------------------------------------------------------------- block solve
  /// Returns the super states proven infinite (Log) to be removed, or empty when solved.
  std::vector<StateId> solve_block(const Block& b) {
    std::vector<double> vlo(b.ns), vhi(b.ns, maximize() ? 1.0 : kInf);
    std::vector<std::uint32_t> pol;
    const double target = std::max(0.5 * eps_int, num.exit_gap + 0.01 * eps_int);
    if (mode != Mode::Prob && !b.nonneg) {
      pol = policy_iteration(b, vhi);
      for (std::uint32_t u = 0; u < b.ns; ++u) vlo[u] = vhi[u] - num.exit_gap;
    } else {
      if (mode == Mode::Prob) {
        std::fill(vlo.begin(), vlo.end(), 0.0);
        std::fill(vhi.begin(), vhi.end(), 1.0);
      } else {
        const double st = std::isfinite(num.start) ? num.start : (num.start == kInf ? kInf : 0.0);
        std::fill(vlo.begin(), vlo.end(), st);
        if (!warm.empty() && st < kInf) {
          // Both are lower bounds; in a collapsed end component every member has the same value.
          for (std::uint32_t u = 0; u < b.ns; ++u)
            for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j)
              vlo[u] = std::max(vlo[u], warm[b.members[b.super_members[j]]]);
        }
        if (st < kInf && b.ns >= kDeterministicStartMin) deterministic_lower(b, vlo);
        if (st == kInf) {  // every exit is infinite
          std::fill(vhi.begin(), vhi.end(), kInf);
          pol = greedy(b, num.k_hi, vhi);
          updates += b.tg.size();
          commit(b, pol, vlo, vhi);
          return {};
        }
      }
      // The first policy check after 1 sweep, or after 4 in blocks started from the
      // determinization bound (their greedy policy after 1-2 sweeps was usually still improper
      // among tied choices: ippc2006 elevators p06, 74 wasted checks in 63 blocks; 14% fewer
      // instructions per solve). (Measured and reverted: after 6 in blocks up to 2000 states gave
      // 7% fewer instructions on elevators p06 but 15% more time on p10 at gamma 0.9, whose
      // divergence certificates, tried at a check from the 64th sweep, then came at 96 and 192.)
      std::size_t local = 0, next_check = b.ns >= kDeterministicStartMin ? 4 : 1;

      bool small_used = false;
      double previous_check_delta = kInf;
      const double tol = 1e-3 * target;
      std::vector<double> cand, steps, lcert;
      for (;;) {
        double delta;
        const auto sweep_start = std::chrono::steady_clock::now();
        if (mode == Mode::Log) {
          delta = sweep_log(b, num.k_lo, vlo);
        } else {
          delta = sweep_linear(b, num.k_lo, vlo);
          if (mode == Mode::Prob) sweep_linear(b, num.k_hi, vhi);
        }
        sweep_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - sweep_start).count();
        ++local;
        ++sweeps;
        updates += b.tg.size() * (mode == Mode::Prob ? 2 : 1);
        sweep_updates += b.tg.size() * (mode == Mode::Prob ? 2 : 1);
        bool check = local >= next_check;
        if (!check && delta <= tol && !small_used) {
          check = true;
          small_used = true;
        }
        if (check) {
          if (local >= next_check) {
            next_check = 2 * local;
            small_used = false;
          }
          const double last_check_delta = previous_check_delta;
          previous_check_delta = delta;
          if (mode == Mode::Prob) {
            double gap = 0;
            for (std::uint32_t u = 0; u < b.ns; ++u) gap = std::max(gap, vhi[u] - vlo[u]);
            if (gap <= target) {
              pol = greedy(b, num.k_lo, vlo);
              updates += b.tg.size();
              break;
            }
          } else {
            std::vector<std::uint32_t> g;
            bool have = false;
            // The lower iterates stopped moving: the certificates get a step above their rounding
            // margins (the room target - exit_gap can be below what the checks resolve at the
            // values' magnitude: 1e-11 at values of 650 in mdp-lib's exploding blocksworld p03),
            // and a block whose bracket then still does not close ends here instead of sweeping on.
            const bool stuck = delta == 0.0 || (stalled(b, vlo, delta) && stalled(b, vlo, last_check_delta));
            if (b.ns > kExactEvaluationLimit) {
              have = optimistic_upper(b, vlo, 0.5 * target, cand, g);
              if (!have && (local >= 8 || stuck)) {
                bool done = large_block_pi(b, vlo, target, cand, g);
                if (!done && stuck && large_block_pi(b, vlo, target, cand, g, rounding_step(b, vlo))) {
                  done = true;
                  for (std::uint32_t u = 0; u < b.ns && !resolution_hit; ++u) resolution_hit = cand[u] - vlo[u] > target;
                }
                if (done) {
                  pol = g;
                  vhi = cand;
                  break;
                }
              }
            } else {
              g = greedy(b, num.k_lo, vlo, tie_tolerance(target));
              updates += b.tg.size();  // policy improvement: one backup of every internal transition
              have = evaluate(b, g, vlo, cand, &steps);
            }
            if (have) {
              double gap = 0;
              for (std::uint32_t u = 0; u < b.ns; ++u) {
                cand[u] = std::max(cand[u], vlo[u]);
                gap = std::max(gap, cand[u] - vlo[u]);
              }
              if (gap > target && !feasibility_only && !steps.empty() && target > num.exit_gap) {
                // Try to close the bracket from the policy's exact value (policy-iteration style).
                double dmax = 0;
                for (double d : steps) dmax = std::max(dmax, d);
                const double tau = 0.9 * (target - num.exit_gap) / dmax;
                bool certified = tau > 0 && lower_certificate(b, cand, steps, tau, lcert);
                if (!certified && stuck) {
                  const double step = std::max(tau, rounding_step(b, cand));
                  certified = lower_certificate(b, cand, steps, step, lcert);
                  updates += b.tg.size();
                }
                if (certified) {
                  updates += b.tg.size();  // the check backed up every internal transition
                  gap = 0;
                  for (std::uint32_t u = 0; u < b.ns; ++u) {
                    vlo[u] = std::max(vlo[u], std::min(lcert[u], cand[u]));
                    gap = std::max(gap, cand[u] - vlo[u]);
                  }
                }
              }
              if (gap <= target || feasibility_only || stuck) {
                if (gap > target && !feasibility_only) resolution_hit = true;
                pol = g;
                vhi = cand;
                break;
              }
            } else if (mode == Mode::Log && local >= 64 && !(delta < 0.25 * last_check_delta)) {
              // The iterates are not contracting: look for a divergence certificate.
              auto cert = divergence_certificate(b, vlo);
              std::vector<StateId> gone;
              for (std::uint32_t u = 0; u < b.ns; ++u)
                if (cert[u] || vlo[u] == kInf)
                  for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) gone.push_back(b.members[b.super_members[j]]);
              if (!gone.empty()) return gone;
            } else if (stuck && b.ns > kExactEvaluationLimit) {
              // No certificate closed at the iterates' fixpoint: the greedy policy's exact value
              // bounds the block from above (as at a limit), the iterates from below.
              g = greedy(b, num.k_lo, vlo);
              updates += b.tg.size();
              if (evaluate(b, g, vlo, cand)) {
                for (std::uint32_t u = 0; u < b.ns; ++u) cand[u] = std::max(cand[u], vlo[u]);
                resolution_hit = true;
                pol = g;
                vhi = cand;
                break;
              }
            }
          }
        }
        const bool out_of_time = has_deadline && (local & 7) == 0 && std::chrono::steady_clock::now() > deadline;
        if (sweeps >= max_sweeps || out_of_time) {
          (out_of_time ? time_limit_hit : sweep_limit_hit) = true;
          pol = greedy(b, num.k_lo, vlo);
          updates += b.tg.size();
          if (mode != Mode::Prob && !evaluate(b, pol, vlo, vhi)) std::fill(vhi.begin(), vhi.end(), kInf);
          break;
        }
      }
    }
    commit(b, pol, vlo, vhi);
    return {};
  }

  /// Policy iteration from a proper policy (SCCs with negative internal costs).
  std::vector<std::uint32_t> policy_iteration(const Block& b, std::vector<double>& v) {
    auto pol = attractor(b);
    std::vector<double> scale(b.ns, 0.0), val;
    if (mode == Mode::Log) {
      // A finite scale estimate: a few sweeps of the policy's own log-space operator.
      for (std::uint32_t u = 0; u < b.ns; ++u) scale[u] = std::isfinite(num.start) ? num.start : 0.0;
      for (int it = 0; it < 50; ++it)
        for (std::uint32_t u = 0; u < b.ns; ++u)
          if (pol[u] != kNone) {
            const double q = q_log(b, pol[u], num.k_hi[pol[u]], scale);
            if (std::isfinite(q)) scale[u] = q;
          }
    }
    for (std::size_t iter = 0;; ++iter) {
      if (!evaluate(b, pol, scale, val)) {
        // Proper (attractor) start, but infinite utility (Log), or no proper policy at all.
        pi_infeasible = true;
        std::fill(v.begin(), v.end(), kInf);
        return pol;
      }
      ++sweeps;
      updates += b.tg.size();
      const bool changed = improve_policy(b, num.k_hi, val, pol, 1e-12);
      if (!changed || iter > 100000) {
        v = val;
        return pol;
      }
      const auto good = reaches_exit(b, pol);
      for (std::uint32_t u = 0; u < b.ns; ++u)
        if (!good[u]) {
          const auto k = pol[u];
          throw_unbounded(b.members[b.owner[k]], b.gch[k]);
        }
      scale = val;
    }
  }

  /// Writes block values and the global policy (attractors inside collapsed end components).
  void commit(const Block& b, const std::vector<std::uint32_t>& pol, const std::vector<double>& vlo,
              const std::vector<double>& vhi) {
    for (std::uint32_t u = 0; u < b.ns; ++u) {
      for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) {
        const StateId s = b.members[b.super_members[j]];
        lo[s] = std::min(vlo[u], vhi[u]);
        hi[s] = vhi[u];
        if (maximize()) {
          lo[s] = vlo[u];
          hi[s] = std::max(vlo[u], vhi[u]);
        }
        policy[s] = -1;
      }
      if (pol.empty() || pol[u] == kNone) {
        for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) {
          const StateId s = b.members[b.super_members[j]];
          for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k)
            if (ok(k)) { policy[s] = static_cast<std::int32_t>(k - m.state_begin[s]); break; }
        }
        continue;
      }
      const auto k = pol[u];
      const StateId owner = b.members[b.owner[k]];
      policy[owner] = static_cast<std::int32_t>(b.gch[k] - m.state_begin[owner]);
      if (!b.is_mec[u]) continue;
      // Inside the end component: move towards the owner through internal zero-cost choices
      // (backward layering; O(members * choices) per layer).
      std::vector<std::uint8_t> assigned(b.members.size(), 0);
      assigned[b.owner[k]] = 1;
      for (bool progress = true; progress;) {
        progress = false;
        for (auto j = b.super_begin[u]; j < b.super_begin[u + 1]; ++j) {
          const std::uint32_t i = b.super_members[j];
          if (assigned[i]) continue;
          const StateId s = b.members[i];
          for (auto kk = m.state_begin[s]; kk < m.state_begin[s + 1]; ++kk) {
            if (!ok(kk) || !internal_to(b, kk, u)) continue;
            bool hits = false;
            for (auto t = m.choice_begin[kk]; t < m.choice_begin[kk + 1] && !hits; ++t) hits = assigned[loc[m.target[t]]];
            if (hits) {
              policy[s] = static_cast<std::int32_t>(kk - m.state_begin[s]);
              assigned[i] = 1;
              progress = true;
              break;
            }
          }
        }
      }
    }
  }

  // ---------------------------------------------------------------- driver
  /// Solves one block of @p members (non-fixed, successors outside already solved), removing
  /// states proven infinite and re-solving the rest. @p tmpl: the cached structure of exactly
  /// these members, or null.
  void solve_members(std::vector<StateId>& members, const Block* tmpl) {
    while (!members.empty()) {
      if (members.size() == 1 && !tmpl) {
        solve_singleton(members[0]);
        return;
      }
      // The cached structure is used in place (read-only; the numbers live in num).
      if (tmpl) {
        for (std::uint32_t i = 0; i < tmpl->members.size(); ++i) loc[tmpl->members[i]] = i;
      } else {
        build_block(members, scratch);
      }
      const Block& b = tmpl ? *tmpl : scratch;
      tmpl = nullptr;
      std::vector<StateId> gone;
      try {
        fill_block(b);
        gone = solve_block(b);
      } catch (...) {
        release(b);
        throw;
      }
      release(b);
      if (gone.empty()) return;
      for (StateId s : gone) {
        lo[s] = hi[s] = kInf;
        fixed[s] = 1;
        for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k)
          if (ok(k)) { policy[s] = static_cast<std::int32_t>(k - m.state_begin[s]); break; }
      }
      std::vector<StateId> rest;
      for (StateId s : members)
        if (!fixed[s]) rest.push_back(s);
      members.swap(rest);
    }
  }

  /// @p given: SCCs of the model to solve by instead of those of the graph without the fixed
  /// states' edges (valid when every fixed state is a goal or reaches only fixed states: prob0).
  void run(const PreparedMode* pm = nullptr, const SccDecomposition* given = nullptr) {
    SccDecomposition own;
    if (!pm && !given) own = strongly_connected_components(m, allowed, &fixed);
    const SccDecomposition& scc = pm ? pm->scc : given ? *given : own;
    std::vector<StateId> members;
    // Software prefetch along the solve order (unprepared models, whose ids are not in that
    // order): the model's rows of the states a few components ahead, in stages, since each load
    // depends on the one before (state_begin -> choice_begin -> target, probability, cost -> the
    // successors' values). Why: ippc2006 tireworld p05 spends most of its solve waiting for these
    // scattered rows, not computing.
    const StateId* order = scc.states.data();
    const std::size_t npos = scc.states.size();
    std::size_t prefetched = 0;  // positions whose four stages have all been issued
    auto prefetch_ahead = [&](std::size_t pos) {
      if (pm) return;  // the renumbered model is in solve order already
      constexpr std::size_t kA = 48, kB = 32, kC = 16, kD = 8;
      for (std::size_t q = std::max(prefetched, pos > 64 ? pos - 64 : 0); q < pos; ++q) {
        if (q + kA < npos) __builtin_prefetch(&m.state_begin[order[q + kA]]);
        if (q + kB < npos) __builtin_prefetch(&m.choice_begin[m.state_begin[order[q + kB]]]);
        if (q + kC < npos) {
          const auto t0 = m.choice_begin[m.state_begin[order[q + kC]]];
          __builtin_prefetch(&m.target[t0]);
          __builtin_prefetch(&m.probability[t0]);
          __builtin_prefetch(&m.cost[t0]);
        }
        if (q + kD < npos) {
          const StateId x = order[q + kD];
          const auto t1 = m.choice_begin[m.state_begin[x + 1]];
          for (auto t = m.choice_begin[m.state_begin[x]]; t < t1; ++t) {
            __builtin_prefetch(&lo[m.target[t]]);
            __builtin_prefetch(&hi[m.target[t]]);
          }
        }
      }
      prefetched = std::max(prefetched, pos);
    };
    for (std::size_t c = 0; c < scc.num_components(); ++c) {
      const auto b0 = scc.begin[c], b1 = scc.begin[c + 1];
      prefetch_ahead(b1);
      if (b1 - b0 == 1) {
        if (!fixed[scc.states[b0]]) solve_singleton(scc.states[b0]);
        continue;
      }
      members.clear();
      for (auto i = b0; i < b1; ++i)
        if (!fixed[scc.states[i]]) members.push_back(scc.states[i]);
      if (members.empty()) continue;
      // The cached structure applies when no member is fixed (e.g. inherited infinite by a warm start).
      const Block* tmpl = pm && members.size() == b1 - b0 ? &pm->blocks[pm->block_of[c]] : nullptr;
      solve_members(members, tmpl);
    }
  }
};

struct Internal {
  std::vector<double> lo, hi;
  Policy policy;
  std::size_t sweeps = 0;
  std::uint64_t updates = 0, sweep_updates = 0;
  double sweep_seconds = 0;
  bool sweep_limit_hit = false, pi_infeasible = false, time_limit_hit = false, resolution_hit = false;
  std::vector<std::uint8_t> p0;  // prob0_max of the model (solve_internal only)
};

Internal prob_max_internal(const ExplicitMdp& m, double epsilon) {
  Solver s(m, Mode::Prob);
  s.eps_int = epsilon;
  const auto p0 = prob0_max(m);
  for (std::size_t i = 0; i < m.num_states(); ++i) {
    if (m.is_goal(static_cast<StateId>(i))) {
      s.fixed[i] = 1;
      s.lo[i] = s.hi[i] = 1.0;
    } else if (p0[i]) {
      s.fixed[i] = 1;
      s.lo[i] = s.hi[i] = 0.0;
    }
  }
  s.run();
  Internal out;
  out.lo = std::move(s.lo);
  out.hi = std::move(s.hi);
  out.policy = std::move(s.policy);
  for (std::size_t i = 0; i < m.num_states(); ++i)
    if (s.fixed[i]) out.policy[i] = -1;
  out.sweeps = s.sweeps;
  out.updates = s.updates;
  out.sweep_updates = s.sweep_updates;
  out.sweep_seconds = s.sweep_seconds;
  out.sweep_limit_hit = s.sweep_limit_hit;
  out.time_limit_hit = s.time_limit_hit;
  return out;
}

}  // namespace

struct PreparedMdp::Impl {
  const ExplicitMdp* m = nullptr;
  std::uint64_t fp = 0;
  std::vector<std::uint8_t> p0;
  std::vector<double> lnp;
  /// certify_policy's checks, per state: its one-outcome choices (their transition) and its
  /// other choices, both without the self-loop-only choices no proper policy uses. Built on
  /// first use: a tight loop over these instead of every choice's CSR range (about 5x fewer
  /// instructions per checked choice; the 20states sweep checks about 50k choices per gamma).
  struct CheckLists {
    std::once_flag once;
    std::vector<std::uint64_t> single_begin, single_t, multi_begin, multi_k;
  };
  mutable CheckLists checks;
  const CheckLists& check_lists() const {
    std::call_once(checks.once, [&] {
      const std::size_t n = m->num_states();
      auto& c = checks;
      c.single_begin.assign(n + 1, 0);
      c.multi_begin.assign(n + 1, 0);
      for (std::size_t st = 0; st < n; ++st) {
        for (auto k = m->state_begin[st]; k < m->state_begin[st + 1]; ++k) {
          const auto t0 = m->choice_begin[k], t1 = m->choice_begin[k + 1];
          bool self_only = true;
          for (auto t = t0; t < t1 && self_only; ++t) self_only = m->target[t] == st;
          if (self_only) continue;  // never used by a proper policy
          if (t1 == t0 + 1) c.single_t.push_back(t0);
          else c.multi_k.push_back(k);
        }
        c.single_begin[st + 1] = c.single_t.size();
        c.multi_begin[st + 1] = c.multi_k.size();
      }
    });
    return checks;
  }
  mutable PreparedMode penalty, maxprob;  // built on first use
  /// The SCCs of the whole model, from the constructor's prob0 pass (detail::scc_and_prob0);
  /// the penalty mode's solve order (moved there when it is built).
  mutable SccDecomposition whole;

  const PreparedMode& mode(DeadEndMode d) const {
    PreparedMode& pm = d == DeadEndMode::MaxProb ? maxprob : penalty;
    std::call_once(pm.once, [&] { build(pm, d); });
    return pm;
  }
  void build(PreparedMode& pm, DeadEndMode d) const;
};

namespace {

/// The P*-preserving choices (MaxProb mode): sum_s' P(s'|s,a) P*(s') >= P*(s) - 1e-9.
std::vector<std::uint8_t> preserving_choices(const ExplicitMdp& m, const std::vector<double>& pstar) {
  std::vector<std::uint8_t> allowed(m.num_choices(), 0);
  for (std::size_t st = 0; st < m.num_states(); ++st)
    for (auto k = m.state_begin[st]; k < m.state_begin[st + 1]; ++k) {
      double q = 0;
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) q += m.probability[t] * pstar[m.target[t]];
      allowed[k] = q >= pstar[st] - 1e-9;
    }
  return allowed;
}

/// solve_internal on the renumbered model of @p pm (ids of pm.rm; @p warm_lower renumbered).
/// Error messages name the original states and choices of @p m.
Internal solve_renumbered(const ExplicitMdp& m, const PreparedMode& pm, const SolveOptions& opt, bool feasibility_only,
                          const std::vector<double>* warm_lower) {
  const ExplicitMdp& rm = pm.rm;
  const bool log_mode = opt.gamma < 1.0;
  Solver s(rm, log_mode ? Mode::Log : Mode::Cost);
  s.names = &m;
  s.old_of = pm.old_of.data();
  s.lambda = log_mode ? -std::log(opt.gamma) : 0.0;
  s.eps_int = log_mode ? s.lambda * opt.epsilon : opt.epsilon;
  s.max_sweeps = opt.max_sweeps;
  s.set_time_limit(opt.time_limit_s);
  s.feasibility_only = feasibility_only;
  s.lnp = pm.rlnp.data();
  double dead_value = opt.dead_end_penalty;
  if (opt.dead_ends == DeadEndMode::MaxProb) {
    dead_value = 0.0;
    s.allowed = &pm.allowed;
  }
  const std::size_t n = rm.num_states();
  s.fix_terminals(pm.rp0, dead_value, warm_lower);
  s.run(&pm);
  Internal out;
  out.lo = std::move(s.lo);
  out.hi = std::move(s.hi);
  out.policy = std::move(s.policy);
  for (std::size_t i = 0; i < n; ++i)
    if (rm.is_goal(static_cast<StateId>(i)) || pm.rp0[i]) out.policy[i] = -1;
  if (log_mode)
    for (std::size_t i = 0; i < n; ++i) {
      out.lo[i] /= s.lambda;
      out.hi[i] /= s.lambda;
    }
  out.sweeps = s.sweeps;
  out.updates = s.updates;
  out.sweep_updates = s.sweep_updates;
  out.sweep_seconds = s.sweep_seconds;
  out.sweep_limit_hit = s.sweep_limit_hit;
  out.time_limit_hit = s.time_limit_hit;
  out.pi_infeasible = s.pi_infeasible;
  out.resolution_hit = s.resolution_hit;
  return out;
}

Internal solve_internal(const ExplicitMdp& m, const SolveOptions& opt, bool feasibility_only,
                        std::vector<std::uint8_t>* allowed_out = nullptr,
                        const std::vector<double>* warm_lower = nullptr,
                        const PreparedMdp::Impl* prep = nullptr) {
  const bool log_mode = opt.gamma < 1.0;
  const PreparedMode* pmode = prep ? &prep->mode(opt.dead_ends) : nullptr;
  if (pmode) {
    // Solve on the renumbered model, then map the results back to the original ids.
    std::vector<double> rwarm;
    if (warm_lower) {
      rwarm.resize(m.num_states());
      for (std::size_t i = 0; i < m.num_states(); ++i) rwarm[i] = (*warm_lower)[pmode->old_of[i]];
    }
    Internal r = solve_renumbered(m, *pmode, opt, feasibility_only, warm_lower ? &rwarm : nullptr);
    Internal out;
    const std::size_t n = m.num_states();
    out.lo.resize(n);
    out.hi.resize(n);
    out.policy.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const StateId o = pmode->old_of[i];
      out.lo[o] = r.lo[i];
      out.hi[o] = r.hi[i];
      out.policy[o] = r.policy[i];
    }
    out.sweeps = r.sweeps;
    out.updates = r.updates;
    out.sweep_updates = r.sweep_updates;
    out.sweep_seconds = r.sweep_seconds;
    out.sweep_limit_hit = r.sweep_limit_hit;
    out.time_limit_hit = r.time_limit_hit;
    out.pi_infeasible = r.pi_infeasible;
    out.resolution_hit = r.resolution_hit;
    if (allowed_out) {  // original numbering
      allowed_out->assign(m.num_choices(), 1);
      if (!pmode->allowed.empty())
        for (std::size_t i = 0; i < n; ++i) {
          const StateId o = pmode->old_of[i];
          for (std::uint64_t j = 0; j < m.num_choices(o); ++j)
            (*allowed_out)[m.state_begin[o] + j] = pmode->allowed[pmode->rm.state_begin[i] + j];
        }
    }
    return out;
  }
  Solver s(m, log_mode ? Mode::Log : Mode::Cost);
  s.lambda = log_mode ? -std::log(opt.gamma) : 0.0;
  s.eps_int = log_mode ? s.lambda * opt.epsilon : opt.epsilon;
  s.max_sweeps = opt.max_sweeps;
  s.set_time_limit(opt.time_limit_s);
  s.feasibility_only = feasibility_only;
  std::vector<std::uint8_t> allowed, p0_own;
  // Penalty mode, no warm start: one SCC decomposition of the whole model serves prob0 and the
  // solve order (the prob0 states reach only prob0 states, so cutting their edges, as run()
  // otherwise does, changes no other component).
  SccDecomposition whole;
  const bool share_scc = !prep && opt.dead_ends != DeadEndMode::MaxProb && !warm_lower;
  if (share_scc) {
    whole = detail::scc_and_prob0(m, p0_own);
  } else if (!prep) {
    p0_own = prob0_max(m);
  }
  const std::vector<std::uint8_t>& p0 = prep ? prep->p0 : p0_own;
  if (prep) s.lnp = prep->lnp.data();
  double dead_value = opt.dead_end_penalty;
  Internal pre;
  if (opt.dead_ends == DeadEndMode::MaxProb) {
    dead_value = 0.0;
    if (pmode) {
      s.allowed = &pmode->allowed;
    } else {
      pre = prob_max_internal(m, 1e-12);
      allowed = preserving_choices(m, pre.lo);
      s.allowed = &allowed;
    }
  }
  s.fix_terminals(p0, dead_value, warm_lower);
  s.run(pmode, share_scc ? &whole : nullptr);
  Internal out;
  out.lo = std::move(s.lo);
  out.hi = std::move(s.hi);
  out.policy = std::move(s.policy);
  for (std::size_t i = 0; i < m.num_states(); ++i)
    if (m.is_goal(static_cast<StateId>(i)) || p0[i]) out.policy[i] = -1;
  if (log_mode)
    for (std::size_t i = 0; i < m.num_states(); ++i) {
      out.lo[i] /= s.lambda;
      out.hi[i] /= s.lambda;
    }
  out.sweeps = s.sweeps + pre.sweeps;
  out.updates = s.updates + pre.updates;
  out.sweep_updates = s.sweep_updates + pre.sweep_updates;
  out.sweep_seconds = s.sweep_seconds + pre.sweep_seconds;
  out.sweep_limit_hit = s.sweep_limit_hit;
  out.time_limit_hit = s.time_limit_hit;
  out.pi_infeasible = s.pi_infeasible;
  out.resolution_hit = s.resolution_hit;
  out.p0 = std::move(p0_own);
  if (allowed_out) *allowed_out = pmode ? pmode->allowed : std::move(allowed);
  return out;
}

void fill_policy_figures(const ExplicitMdp& m, const SolveOptions& opt, SolveResult& r,
                         const std::vector<std::uint8_t>* p0 = nullptr) {
  const auto ev = detail::evaluate_policy_p0(m, r.policy, opt.gamma, opt, p0);
  r.goal_probability = ev.goal_probability;
  r.expected_cost = ev.expected_cost;
  r.cost_variance = ev.cost_variance;
  r.certainty_equivalent = ev.certainty_equivalent;
}

/// Sizes and up to ~4096 evenly spaced transitions, states and choices (FNV-1a over their bits).
std::uint64_t fingerprint(const ExplicitMdp& m) {
  // One multiply-xorshift step per 64-bit word (a byte-wise FNV-1a took 24 multiplies per
  // transition: 7.6% of a 100-gamma search sweep of the paper's 50states problem, whose every
  // envelope solve fingerprints its model).
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t x) {
    h = (h ^ x) * 0xbf58476d1ce4e5b9ull;
    h ^= h >> 31;
  };
  auto bits = [](double d) {
    std::uint64_t x;
    std::memcpy(&x, &d, sizeof x);
    return x;
  };
  mix(m.num_states());
  mix(m.num_choices());
  mix(m.num_transitions());
  const std::size_t nt = m.num_transitions(), ns = m.num_states(), nc = m.num_choices();
  for (std::size_t t = 0, step = std::max<std::size_t>(1, nt / 4096); t < nt; t += step) {
    mix(m.target[t]);
    mix(bits(m.probability[t]));
    mix(bits(m.cost[t]));
  }
  for (std::size_t i = 0, step = std::max<std::size_t>(1, ns / 4096); i < ns; i += step) {
    mix(m.state_begin[i]);
    mix(m.goal[i]);
  }
  for (std::size_t k = 0, step = std::max<std::size_t>(1, nc / 4096); k < nc; k += step) mix(m.choice_begin[k]);
  return h;
}

void check_warm(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult& w, std::uint64_t fp) {
  if (!(w.solved_gamma > 0.0))
    throw std::invalid_argument("solve: the warm start is not a result of solve() (solved_gamma is unset)");
  if (w.lower_value.size() != m.num_states() || w.policy.size() != m.num_states() || w.model_fingerprint != fp)
    throw std::invalid_argument("solve: the warm start comes from a different model (" +
                                std::to_string(w.lower_value.size()) + " states, this model has " +
                                std::to_string(m.num_states()) + ")");
  if (w.solved_dead_ends != opt.dead_ends ||
      (opt.dead_ends == DeadEndMode::Penalty && w.solved_dead_end_penalty != opt.dead_end_penalty))
    throw std::invalid_argument("solve: the warm start was solved with different dead-end options");
  if (w.solved_gamma < opt.gamma)
    throw std::invalid_argument("solve: the warm start was solved at gamma = " + std::to_string(w.solved_gamma) +
                                " < " + std::to_string(opt.gamma) +
                                "; warm starts are only sound for a decreasing gamma (sweep downwards)");
}

}  // namespace

void PreparedMdp::Impl::build(PreparedMode& pm, DeadEndMode d) const {
  const ExplicitMdp& mm = *m;
  const std::size_t n = mm.num_states();
  if (d == DeadEndMode::MaxProb) pm.allowed = preserving_choices(mm, prob_max_internal(mm, 1e-12).lo);
  pm.fixed.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) pm.fixed[i] = mm.is_goal(static_cast<StateId>(i)) || p0[i];
  // Penalty mode: the whole model's SCCs (the prob0 states reach only prob0 states, so cutting
  // the fixed states' edges would change no other component; the plain solve does the same).
  // MaxProb: the SCCs of the P*-preserving choices.
  const SccDecomposition orig = d == DeadEndMode::Penalty
                                    ? std::move(whole)
                                    : strongly_connected_components(mm, &pm.allowed, &pm.fixed);
  if (orig.states.size() != n) throw std::logic_error("PreparedMdp: the SCC decomposition misses states");
  // The renumbered model: new id i is orig.states[i]; choices keep their order within a state.
  pm.old_of = orig.states;
  pm.new_of.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) pm.new_of[pm.old_of[i]] = static_cast<StateId>(i);
  ExplicitMdp& rm = pm.rm;
  rm.state_begin.assign(1, 0);
  rm.choice_begin.assign(1, 0);
  rm.goal.resize(n);
  rm.target.reserve(mm.num_transitions());
  rm.probability.reserve(mm.num_transitions());
  rm.cost.reserve(mm.num_transitions());
  pm.rlnp.reserve(mm.num_transitions());
  pm.rp0.resize(n);
  std::vector<std::uint8_t> rallowed;
  for (std::size_t i = 0; i < n; ++i) {
    const StateId o = pm.old_of[i];
    rm.goal[i] = mm.goal[o];
    pm.rp0[i] = p0[o];
    for (auto k = mm.state_begin[o]; k < mm.state_begin[o + 1]; ++k) {
      for (auto t = mm.choice_begin[k]; t < mm.choice_begin[k + 1]; ++t) {
        rm.target.push_back(pm.new_of[mm.target[t]]);
        rm.probability.push_back(mm.probability[t]);
        rm.cost.push_back(mm.cost[t]);
        pm.rlnp.push_back(lnp[t]);
      }
      rm.choice_begin.push_back(rm.target.size());
      if (!pm.allowed.empty()) rallowed.push_back(pm.allowed[k]);
    }
    rm.state_begin.push_back(rm.choice_begin.size() - 1);
  }
  rm.initial = pm.new_of[mm.initial];
  if (!pm.allowed.empty()) pm.allowed.swap(rallowed);
  pm.scc.begin = orig.begin;
  pm.scc.states.resize(n);
  pm.scc.component.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pm.scc.states[i] = static_cast<StateId>(i);
    pm.scc.component[i] = orig.component[pm.old_of[i]];
  }
  pm.block_of.assign(pm.scc.num_components(), kNone);
  Solver tmp(rm, Mode::Cost);  // block structure is the same for Cost and Log
  tmp.lnp = pm.rlnp.data();
  if (!pm.allowed.empty()) tmp.allowed = &pm.allowed;
  std::vector<StateId> members;
  for (std::size_t c = 0; c < pm.scc.num_components(); ++c) {
    // Singletons, and components of fixed states (a prob0 component is prob0 throughout), need no block.
    if (pm.scc.begin[c + 1] - pm.scc.begin[c] < 2 || pm.fixed[pm.old_of[pm.scc.begin[c]]]) continue;
    members.assign(pm.scc.states.begin() + pm.scc.begin[c], pm.scc.states.begin() + pm.scc.begin[c + 1]);
    pm.block_of[c] = static_cast<std::uint32_t>(pm.blocks.size());
    pm.blocks.emplace_back();
    tmp.build_block(members, pm.blocks.back());
    tmp.release(pm.blocks.back());
  }
}

static std::uint64_t fingerprint_of(const ExplicitMdp& m) { return fingerprint(m); }

PreparedMdp::PreparedMdp(const ExplicitMdp& m) : impl_(std::make_unique<Impl>()) {
  m.validate();
  if (m.num_states() == 0) throw std::invalid_argument("PreparedMdp: the MDP has no states");
  impl_->m = &m;
  impl_->fp = ::riskplan::mdp::fingerprint_of(m);
  impl_->whole = detail::scc_and_prob0(m, impl_->p0);
  impl_->lnp.resize(m.num_transitions());
  double last_p = 0, last_lnp = 0;  // runs of equal probabilities are common
  for (std::size_t t = 0; t < m.num_transitions(); ++t) {
    if (m.probability[t] != last_p) {
      last_p = m.probability[t];
      last_lnp = std::log(last_p);
    }
    impl_->lnp[t] = last_lnp;
  }
}
PreparedMdp::~PreparedMdp() = default;
PreparedMdp::PreparedMdp(PreparedMdp&&) noexcept = default;
PreparedMdp& PreparedMdp::operator=(PreparedMdp&&) noexcept = default;
const ExplicitMdp& PreparedMdp::model() const { return *impl_->m; }
std::uint64_t PreparedMdp::fingerprint() const { return impl_->fp; }

namespace {

SolveResult solve_impl(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult* warm,
                       const PreparedMdp::Impl* prep) {
  opt.validate();
  const auto started = std::chrono::steady_clock::now();
  if (!prep) {
    m.validate();
    if (m.num_states() == 0) throw std::invalid_argument("solve: the MDP has no states");
  }
  const std::uint64_t fp = prep ? prep->fp : fingerprint(m);
  if (warm) check_warm(m, opt, *warm, fp);
  Internal in = solve_internal(m, opt, false, nullptr, warm ? &warm->lower_value : nullptr, prep);
  const std::vector<std::uint8_t>* p0 = prep ? &prep->p0 : &in.p0;
  SolveResult r;
  r.solved_gamma = opt.gamma;
  r.solved_dead_ends = opt.dead_ends;
  r.solved_dead_end_penalty = opt.dead_end_penalty;
  r.model_fingerprint = fp;
  r.policy = std::move(in.policy);
  r.value_at_initial = in.hi[m.initial];
  r.lower_bound = in.lo[m.initial];
  r.upper_bound = in.hi[m.initial];
  r.value = std::move(in.hi);
  r.lower_value = std::move(in.lo);
  r.sweeps = in.sweeps;
  r.transition_updates = in.updates;
  r.sweep_updates = in.sweep_updates;
  r.sweep_seconds = in.sweep_seconds;
  // No finite-utility policy (found): the returned policy's goal probability, expected cost and
  // variance (gamma = 1 figures), and an infinite certainty equivalent.
  auto infinite_utility_figures = [&]() {
    const auto ev = detail::evaluate_policy_p0(m, r.policy, 1.0, opt, p0);
    r.goal_probability = ev.goal_probability;
    r.expected_cost = ev.expected_cost;
    r.cost_variance = ev.cost_variance;
    r.certainty_equivalent = detail::kInf;
  };
  if (!std::isfinite(r.upper_bound) && (in.sweep_limit_hit || in.time_limit_hit)) {
    // Stopped before any finite-utility policy was found: undecided, not proven infeasible.
    r.feasible = false;
    r.stopped_by = in.time_limit_hit ? StopReason::TimeLimit : StopReason::SweepLimit;
    r.message = std::string(in.time_limit_hit ? "time_limit_s" : "max_sweeps") +
                " reached before a finite-utility policy was found from the initial state at gamma = " +
                std::to_string(opt.gamma) + ": undecided (the lower bound is still sound)";
    infinite_utility_figures();
    return r;
  }
  if (!std::isfinite(r.upper_bound)) {
    r.feasible = false;
    r.message = "infeasible: no policy has finite exponential utility from the initial state at gamma = " +
                std::to_string(opt.gamma) +
                " (every policy either reaches a loop whose transformed spectral radius P*e^(lambda*c) is >= 1"
                " or cannot terminate)";
    if (opt.find_min_gamma && opt.gamma < 1.0) {
      // Bisection on gamma between the infeasible opt.gamma and the feasible 1, with a shortcut:
      // once a probe finds a finite-utility policy, that policy's own threshold (bisected on its
      // chain by exact evaluation, no solve) is where the next probe goes, just below it. A probe
      // there is either infeasible (done) or finds a policy with a lower threshold. ippc2006
      // elevators p10 at gamma 0.9: 3 probes instead of 18 (each a feasibility solve of about
      // 1,100-2,500 sweeps).
      constexpr double kPrecision = 5e-7;
      double bad = opt.gamma, good = 1.0;
      Policy found;  // finite at `good` (empty: none yet)
      while (good - bad > kPrecision) {
        if (!found.empty()) {
          double lo = bad, hi = good;
          while (hi - lo > kPrecision) {
            const double g = 0.5 * (lo + hi);
            const bool finite = std::isfinite(detail::evaluate_policy_p0(m, found, g, opt, p0).certainty_equivalent);
            (finite ? hi : lo) = g;
          }
          good = hi;
          found.clear();
          if (good - bad <= kPrecision) break;
        }
        const double mid = std::max(0.5 * (good + bad), good - kPrecision);
        SolveOptions o = opt;
        o.gamma = mid;
        o.find_min_gamma = false;
        o.max_sweeps = std::min<std::size_t>(opt.max_sweeps, 20'000);  // undecided probes count as infeasible
        if (opt.time_limit_s > 0) {  // the probes share what is left of the solve's time limit
          o.time_limit_s = opt.time_limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
          if (o.time_limit_s <= 0) break;
        }
        const Internal probe = solve_internal(m, o, true, nullptr, nullptr, prep);
        r.sweeps += probe.sweeps;
        r.transition_updates += probe.updates;
        r.sweep_updates += probe.sweep_updates;
        r.sweep_seconds += probe.sweep_seconds;
        const bool feasible = std::isfinite(probe.hi[m.initial]) && !probe.sweep_limit_hit && !probe.time_limit_hit;
        (feasible ? good : bad) = mid;
        if (feasible) found = probe.policy;
      }
      r.min_feasible_gamma = good;
      r.message += "; smallest feasible gamma found: " + std::to_string(good);
    }
    infinite_utility_figures();
    return r;
  }
  // Closed: the bracket at the initial state is within epsilon (absolute, see solve.hpp), whether
  // or not a limit stopped value iteration in some block on the way.
  const bool closed = r.upper_bound - r.lower_bound <= opt.epsilon;
  if (!closed && in.sweep_limit_hit) {
    r.stopped_by = StopReason::SweepLimit;
    r.message = "max_sweeps reached before the bracket closed to epsilon; the bracket [lower_bound, upper_bound] is still sound";
  } else if (!closed && in.time_limit_hit) {
    r.stopped_by = StopReason::TimeLimit;
    r.message = "time_limit_s reached before the bracket closed to epsilon; the bracket [lower_bound, upper_bound] is still sound";
  } else if (!closed && in.resolution_hit) {
    r.message = "the bracket [lower_bound, upper_bound] is sound but wider than epsilon: value iteration reached the "
                "floating-point resolution of the values (gap " + std::to_string(r.upper_bound - r.lower_bound) + ")";
  }
  if (in.pi_infeasible) r.message += (r.message.empty() ? "" : "; ") + std::string("policy iteration found no finite-utility policy in an SCC with negative costs");
  fill_policy_figures(m, opt, r, p0);
  return r;
}

}  // namespace

SolveResult solve(const ExplicitMdp& m, const SolveOptions& opt) { return solve_impl(m, opt, nullptr, nullptr); }

SolveResult solve(const ExplicitMdp& m, const SolveOptions& opt, const SolveResult* warm) {
  return solve_impl(m, opt, warm, nullptr);
}

SolveResult solve(const PreparedMdp& pm, const SolveOptions& opt, const SolveResult* warm) {
  return solve_impl(pm.model(), opt, warm, &pm.impl());
}

SolveResult max_goal_probability(const ExplicitMdp& m, double epsilon) {
  if (!(epsilon > 0.0)) throw std::invalid_argument("max_goal_probability: epsilon must be > 0");
  m.validate();
  if (m.num_states() == 0) throw std::invalid_argument("max_goal_probability: the MDP has no states");
  Internal in = prob_max_internal(m, epsilon);
  SolveResult r;
  r.policy = std::move(in.policy);
  r.value = in.lo;
  r.lower_value = in.lo;
  r.value_at_initial = in.lo[m.initial];
  r.lower_bound = in.lo[m.initial];
  r.upper_bound = in.hi[m.initial];
  r.sweeps = in.sweeps;
  r.transition_updates = in.updates;
  r.sweep_updates = in.sweep_updates;
  r.sweep_seconds = in.sweep_seconds;
  SolveOptions o;
  o.dead_ends = DeadEndMode::MaxProb;
  fill_policy_figures(m, o, r);
  return r;
}

}  // namespace riskplan::mdp

namespace riskplan::mdp {

namespace {

/// Solves (I - A) x = r in place for a small dense row-major A (n x n, overwritten with I - A by
/// the caller). Gaussian elimination with partial pivoting; false on a zero pivot or non-finite x.
bool small_dense_solve(std::size_t n, std::vector<double>& a, std::vector<double>& r1, std::vector<double>& r2) {
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(a[r * n + c]) > std::abs(a[piv * n + c])) piv = r;
    if (!(std::abs(a[piv * n + c]) > 0)) return false;
    if (piv != c) {
      for (std::size_t j = 0; j < n; ++j) std::swap(a[c * n + j], a[piv * n + j]);
      std::swap(r1[c], r1[piv]);
      std::swap(r2[c], r2[piv]);
    }
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = a[r * n + c] / a[c * n + c];
      if (f == 0.0) continue;
      for (std::size_t j = c; j < n; ++j) a[r * n + j] -= f * a[c * n + j];
      r1[r] -= f * r1[c];
      r2[r] -= f * r2[c];
    }
  }
  for (std::size_t c = n; c-- > 0;) {
    for (std::size_t j = c + 1; j < n; ++j) {
      r1[c] -= a[c * n + j] * r1[j];
      r2[c] -= a[c * n + j] * r2[j];
    }
    r1[c] /= a[c * n + c];
    r2[c] /= a[c * n + c];
    if (!std::isfinite(r1[c]) || !std::isfinite(r2[c])) return false;
  }
  return true;
}

}  // namespace

bool certify_policy(const PreparedMdp& pm, const SolveOptions& opt, const SolveResult& warm, SolveResult& out) {
  opt.validate();
  const ExplicitMdp& m = pm.model();
  const auto& prep = pm.impl();
  check_warm(m, opt, warm, prep.fp);
  if (opt.dead_ends != DeadEndMode::Penalty || !warm.feasible) return false;
  const bool lg = opt.gamma < 1.0;
  const double lambda = lg ? -std::log(opt.gamma) : 1.0;  // internal units: lambda * CE (Log), E (Cost)
  const double eps_int = lg ? lambda * opt.epsilon : opt.epsilon;
  const double dead = lg ? lambda * opt.dead_end_penalty : opt.dead_end_penalty;
  const std::size_t n = m.num_states();
  const StateId s0 = m.initial;
  auto is_fixed = [&](StateId s) { return m.is_goal(s) || prep.p0[s]; };
  auto fixed_value = [&](StateId s) { return m.is_goal(s) ? 0.0 : dead; };
  auto chosen = [&](StateId s) -> std::uint64_t {
    return m.state_begin[s] + static_cast<std::uint64_t>(warm.policy[s]);
  };
  // R: the non-fixed states the policy reaches from the initial state (local numbering).
  std::vector<std::uint32_t> local(n, kNone);
  std::vector<StateId> reach;
  auto visit = [&](StateId s) {
    if (local[s] != kNone || is_fixed(s)) return true;
    if (warm.policy[s] < 0 || static_cast<std::size_t>(warm.policy[s]) >= m.num_choices(s)) return false;
    local[s] = static_cast<std::uint32_t>(reach.size());
    reach.push_back(s);
    return true;
  };
  if (!visit(s0) || reach.empty()) return false;
  // R starts as the policy's closure from the initial state and grows where a check fails, in
  // rounds. Seeds: when the warm start was itself a certificate (finite values on its R, +inf
  // elsewhere), its R, so that a chain of certified gammas does not grow R afresh each time
  // (the 20states sweep: 5 rounds, R 15 -> 825 states, for every gamma without them). Not after
  // a full solve, whose values are finite everywhere: R would be every non-fixed state (2,578
  // there instead of 825; 8-34% more instructions per sweep on the seed problems).
  constexpr std::size_t kMaxReach = 4096;
  if (warm.value.size() == n) {
    std::size_t known = 0, free = 0;
    for (std::size_t st = 0; st < n; ++st)
      if (!is_fixed(static_cast<StateId>(st))) {
        ++free;
        known += std::isfinite(warm.value[st]);
      }
    if (known < free && known <= kMaxReach)
      for (std::size_t st = 0; st < n; ++st)
        if (std::isfinite(warm.value[st]) && !visit(static_cast<StateId>(st))) return false;
  }
  std::size_t closed = 0;  // reach[0, closed) have their policy successors in R
  auto close = [&]() {
    for (; closed < reach.size(); ++closed) {
      const auto k = chosen(reach[closed]);
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
        if (!visit(m.target[t])) return false;
    }
    return true;
  };
  // R grows where the check fails on a choice into states outside R (there only the warm lower
  // bounds, stale by the change of gamma, are known; tied alternative branches need R's values).
  constexpr int kMaxRounds = 12;
  std::uint64_t updates = 0;
  std::vector<double> val, d, l, low;
  std::uint32_t nr = 0;
  for (int round = 0;; ++round) {
  if (!close() || reach.size() > kMaxReach) return false;
  nr = static_cast<std::uint32_t>(reach.size());
  // Exact values V of the policy on R (SCCs of its chain, successors first) and d > 0, the
  // expected number of steps to leave R in the chain with the risk-weighted probabilities
  // rho = p e^(lambda c + W(t) - W(s)) (p for gamma = 1): the direction of the lower certificate.
  val.assign(nr, 0.0);
  d.assign(nr, 0.0);
  auto value_of = [&](StateId t) { return local[t] != kNone ? val[local[t]] : fixed_value(t); };
  const double* lnp = prep.lnp.data();
  auto weight = [&](std::uint64_t t) { return lg ? lnp[t] + lambda * m.cost[t] : 0.0; };
  const auto comps = detail::tarjan(
      nr, [&](std::uint32_t v) { return m.choice_begin[chosen(reach[v])]; },
      [&](std::uint32_t v) { return m.choice_begin[chosen(reach[v]) + 1]; },
      [&](std::uint64_t t) -> std::int64_t {
        const std::uint32_t x = local[m.target[t]];
        return x == kNone ? std::int64_t{-1} : static_cast<std::int64_t>(x);
      },
      [](std::uint32_t) { return true; });
  std::vector<double> a, r1, r2;
  std::vector<std::uint32_t> pos(nr, kNone);
  for (std::size_t c = 0; c < comps.size(); ++c) {
    const std::size_t b0 = comps.begin[c], b1 = comps.begin[c + 1], sz = b1 - b0;
    if (sz > 96) return false;  // large cycles: leave it to the solver
    for (std::size_t i = b0; i < b1; ++i) pos[comps.nodes[i]] = static_cast<std::uint32_t>(i - b0);
    // Values. Cost: (I - P_CC) V = sum_t p c + sum_{t outside C} p V(t). Log, in U = e^(W - sigma):
    // (I - M_CC) x = sum_{t outside C} p e^(lambda c + W(t) - sigma), M = p e^(lambda c).
    double sigma = -kInf;
    if (lg)
      for (std::size_t i = b0; i < b1; ++i) {
        const auto k = chosen(reach[comps.nodes[i]]);
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
          const StateId x = m.target[t];
          if (local[x] == kNone || comps.comp[local[x]] != c) sigma = std::max(sigma, weight(t) + value_of(x));
        }
      }
    if (lg && !std::isfinite(sigma)) return false;  // no way out of C (or an infinite successor)
    a.assign(sz * sz, 0.0);
    r1.assign(sz, 0.0);
    r2.assign(sz, 0.0);
    for (std::size_t i = 0; i < sz; ++i) {
      a[i * sz + i] = 1.0;
      const StateId s = reach[comps.nodes[b0 + i]];
      const auto k = chosen(s);
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId x = m.target[t];
        const bool inside = local[x] != kNone && comps.comp[local[x]] == c;
        ++updates;
        if (lg) {
          if (inside) a[i * sz + pos[local[x]]] -= std::exp(weight(t));
          else r1[i] += std::exp(weight(t) + value_of(x) - sigma);
        } else {
          r1[i] += m.probability[t] * m.cost[t];
          if (inside) a[i * sz + pos[local[x]]] -= m.probability[t];
          else r1[i] += m.probability[t] * value_of(x);
        }
      }
    }
    if (sz == 1) {
      if (!(a[0] > 0)) return false;
      r1[0] /= a[0];
    } else if (!small_dense_solve(sz, a, r1, r2)) {
      return false;
    }
    for (std::size_t i = 0; i < sz; ++i) {
      const double x = r1[i];
      if (lg ? !(x > 0) || !std::isfinite(x) : !std::isfinite(x)) return false;
      val[comps.nodes[b0 + i]] = lg ? sigma + std::log(x) : x;
    }
    // Steps d in the (risk-weighted) chain: (I - rho_CC) d = 1 + sum_{t in R outside C} rho d(t).
    a.assign(sz * sz, 0.0);
    r1.assign(sz, 1.0);
    r2.assign(sz, 0.0);
    for (std::size_t i = 0; i < sz; ++i) {
      a[i * sz + i] = 1.0;
      const std::uint32_t li = comps.nodes[b0 + i];
      const auto k = chosen(reach[li]);
      for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
        const StateId x = m.target[t];
        if (local[x] == kNone) continue;
        const double rho = lg ? std::exp(weight(t) + val[local[x]] - val[li]) : m.probability[t];
        if (comps.comp[local[x]] == c) a[i * sz + pos[local[x]]] -= rho;
        else r1[i] += rho * d[local[x]];
      }
    }
    if (sz == 1) {
      if (!(a[0] > 0)) return false;
      r1[0] /= a[0];
    } else if (!small_dense_solve(sz, a, r1, r2)) {
      return false;
    }
    for (std::size_t i = 0; i < sz; ++i) {
      if (!(r1[i] > 0) || !std::isfinite(r1[i])) return false;
      d[comps.nodes[b0 + i]] = r1[i];
    }
  }
  // Lower certificate on R: l = V - tau d on R, the warm lower bounds outside (sound at this
  // gamma: the certainty equivalent does not decrease as gamma does), exact values at fixed
  // states. If T l >= l on R (every choice, checked with a rounding margin), then l <= v*: for
  // an optimal proper policy pi*, l <= T l <= T_pi* l on R, and iterating T_pi* with the values
  // outside R held at their lower bounds converges to at most v*. The upper bound is V itself.
  double dmax = 0;
  for (double x : d) dmax = std::max(dmax, x);
  const double tau = 0.45 * eps_int / dmax;
  l.resize(nr);
  for (std::uint32_t i = 0; i < nr; ++i) l[i] = val[i] - tau * d[i];
  // Lower bounds of every state, dense (one pass over the states costs less than a branchy
  // lookup per checked transition: the 20states sweep checks about 49k choices per call).
  // States added to R during this check keep their warm lower bounds until the next round.
  low.resize(n);
  {
    const double sc = lg ? lambda : 1.0;
    const double* wl = warm.lower_value.data();
    for (std::size_t st = 0; st < n; ++st) low[st] = sc * wl[st];
    for (std::size_t st = 0; st < n; ++st)
      if (is_fixed(static_cast<StateId>(st))) low[st] = fixed_value(static_cast<StateId>(st));
    for (std::uint32_t i = 0; i < nr; ++i) low[reach[i]] = l[i];
  }
  const double* lw = low.data();
  const double* cost = m.cost.data();
  const StateId* target = m.target.data();
  const auto& lists = prep.check_lists();
  const double* prob = m.probability.data();
  constexpr double ulp = 1.2e-16;
  bool failed = false;
  const std::size_t before = reach.size();
  for (std::uint32_t i = 0; i < nr; ++i) {
    const StateId s = reach[i];
    const double li = l[i], base = li + 4.0 * ulp * std::abs(li);
    // One-outcome choices (3 terms in the rounding bound): no exp/log.
    const double e1 = (lg ? 16.0 : 4.0) * 3.0 * ulp;
    const auto j0 = lists.single_begin[s], j1 = lists.single_begin[s + 1];
    updates += j1 - j0;
    for (auto j = j0; j < j1; ++j) {
      const auto t = lists.single_t[j];
      const double q = lg ? lnp[t] + lambda * cost[t] + lw[target[t]] : prob[t] * (cost[t] + lw[target[t]]);
      if (!(q >= base + e1 * (std::abs(q) + 1.0))) {  // (q = +inf holds)
        failed = true;
        if (!visit(target[t])) return false;
      }
    }
    for (auto j = lists.multi_begin[s]; j < lists.multi_begin[s + 1]; ++j) {
      const auto k = lists.multi_k[j];
      const auto t0 = m.choice_begin[k], t1 = m.choice_begin[k + 1];
      updates += t1 - t0;
      const double nterms = static_cast<double>(t1 - t0 + 2);
      double q, err;
      if (lg) {
        double mx = -kInf;
        for (auto t = t0; t < t1; ++t) mx = std::max(mx, lnp[t] + lambda * cost[t] + lw[target[t]]);
        if (!(mx < kInf)) continue;  // an infinite lower bound: the check holds
        if (mx == -kInf) return false;
        double sum = 0;
        for (auto t = t0; t < t1; ++t) sum += std::exp(lnp[t] + lambda * cost[t] + lw[target[t]] - mx);
        q = mx + std::log(sum);
        err = 16.0 * nterms * ulp * (std::abs(q) + 1.0);
      } else {
        q = 0;
        double mag = 0;
        for (auto t = t0; t < t1; ++t) {
          const double x = prob[t] * (cost[t] + lw[target[t]]);
          q += x;
          mag += std::abs(x);
        }
        err = 4.0 * nterms * ulp * (mag + 1.0);
      }
      if (!(q >= base + err)) {
        failed = true;
        for (auto t = t0; t < t1; ++t)
          if (!visit(target[t])) return false;
      }
    }
  }
  if (!failed) break;
  if (reach.size() == before || round + 1 >= kMaxRounds) return false;  // a genuinely better choice
  }
  // Certified: the result (bracket valid on R; elsewhere the policy's warm values and bounds).
  SolveResult r;
  r.solved_gamma = opt.gamma;
  r.solved_dead_ends = opt.dead_ends;
  r.solved_dead_end_penalty = opt.dead_end_penalty;
  r.model_fingerprint = prep.fp;
  r.policy = warm.policy;
  r.lower_value = warm.lower_value;
  r.value.assign(n, kInf);
  for (std::size_t s = 0; s < n; ++s)
    if (is_fixed(static_cast<StateId>(s))) r.value[s] = r.lower_value[s] = fixed_value(static_cast<StateId>(s)) / (lg ? lambda : 1.0);
  for (std::uint32_t i = 0; i < nr; ++i) {
    const double sc = lg ? lambda : 1.0;
    r.value[reach[i]] = val[i] / sc;
    r.lower_value[reach[i]] = std::min(val[i], std::max(l[i], lg ? lambda * warm.lower_value[reach[i]] : warm.lower_value[reach[i]])) / sc;
  }
  r.value_at_initial = r.upper_bound = r.value[s0];
  r.lower_bound = r.lower_value[s0];
  r.transition_updates = updates;
  fill_policy_figures(m, opt, r, &prep.p0);
  out = std::move(r);
  return true;
}

}  // namespace riskplan::mdp
