#include "block_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace riskplan::mdp::solver {

BlockBuilder::BlockBuilder(const ExplicitMdp& model, Mode md, const std::vector<std::uint8_t>* allowed_choices,
                           const double* ln_p)
    : m(model), mode(md), allowed(allowed_choices), lnp(ln_p), loc(model.num_states(), kNone) {}

bool BlockBuilder::has_zero_cost() const {
  if (zero_cost < 0) zero_cost = std::find(m.cost.begin(), m.cost.end(), 0.0) != m.cost.end();
  return zero_cost != 0;
}

bool BlockBuilder::collapsible(std::uint64_t k) const {
  for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) {
    if (loc[m.target[t]] == kNone) return false;
    if (mode != Mode::Prob && m.cost[t] != 0.0) return false;
  }
  return true;
}

/// The structure of the block of @p members (sets loc for them; release() clears it).
/// @p b is overwritten (its storage is reused: the unprepared solve builds one block after
/// another into the same scratch block).
void BlockBuilder::build(const std::vector<StateId>& members, Block& b) {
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
  if (mode == Mode::Prob || has_zero_cost()) ncomp = end_components(members);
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

std::uint32_t BlockBuilder::end_components(const std::vector<StateId>& members) {
  const auto nm = static_cast<std::uint32_t>(members.size());
  Gathered& g = gathered;
  std::vector<std::uint64_t>& cand = g.cand;
  std::vector<std::uint32_t>& comp = g.comp;
  std::vector<std::uint8_t>& mec_comp = g.mec_comp;
  std::uint32_t ncomp = 0;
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
  return ncomp;
}

bool BlockBuilder::internal_to(const Block& b, std::uint64_t k, std::uint32_t u) const {
  if (!collapsible(k)) return false;
  for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t)
    if (b.super_of[loc[m.target[t]]] != u) return false;
  return true;
}

void BlockBuilder::place(const Block& b) {
  for (std::uint32_t i = 0; i < b.members.size(); ++i) loc[b.members[i]] = i;
}

void BlockBuilder::release(const Block& b) {
  for (StateId s : b.members) loc[s] = kNone;
}

}  // namespace riskplan::mdp::solver
