// GroundModel: state interning, applicable actions, exact successor distributions.

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <stdexcept>
#include <string>

#include "ground_internal.hpp"
#include "riskplan/ppddl/ground.hpp"

namespace riskplan::ppddl {

using detail::Q;

namespace {
constexpr std::uint32_t kEmpty = ~std::uint32_t{0};
constexpr std::uint64_t kNotComputed = ~std::uint64_t{0};

std::uint64_t hash_words(const std::uint64_t* w, std::size_t n) {
  std::uint64_t h = 0x9E3779B97F4A7C15ull ^ n;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t x = w[i] + 0x9E3779B97F4A7C15ull * (i + 1);
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBull;
    x ^= x >> 31;
    h = (h ^ x) * 0x100000001B3ull;
  }
  h ^= h >> 29;
  return h;
}

/// A word whose unsigned order is the order memcmp gives the word's bytes.
inline std::uint64_t byte_order_key(std::uint64_t w) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  return __builtin_bswap64(w);
#else
  return w;
#endif
}
}  // namespace

bool GroundModel::Impl::eval_formula(std::uint32_t node, const std::uint64_t* s) const {
  const detail::FNode& n = fnodes[node];
  switch (n.kind) {
    case detail::FNode::True: return true;
    case detail::FNode::False: return false;
    case detail::FNode::Atom: return (s[n.atom / 64] >> (n.atom % 64)) & 1u;
    case detail::FNode::Not: return !eval_formula(fchildren[n.begin], s);
    case detail::FNode::And:
      for (std::uint32_t i = 0; i < n.count; ++i)
        if (!eval_formula(fchildren[n.begin + i], s)) return false;
      return true;
    case detail::FNode::Or:
      for (std::uint32_t i = 0; i < n.count; ++i)
        if (eval_formula(fchildren[n.begin + i], s)) return true;
      return false;
  }
  return false;
}

bool GroundModel::Impl::eval(const detail::Cond& c, const std::uint64_t* s) const {
  if (c.always_false) return false;
  const std::uint64_t* pos = masks.data() + c.mask_off;
  const std::uint64_t* neg = pos + W;
  for (std::size_t w = 0; w < W; ++w)
    if ((s[w] & pos[w]) != pos[w] || (s[w] & neg[w]) != 0) return false;
  return c.formula < 0 || eval_formula(static_cast<std::uint32_t>(c.formula), s);
}

mdp::StateId GroundModel::Impl::intern(const std::uint64_t* words) {
  constexpr std::uint64_t kFree = ~std::uint64_t{0};
  const std::size_t n = goal_flag.size();
  if (table.empty() || (n + 1) * 2 > table.size()) {
    const std::size_t cap = table.empty() ? 1024 : table.size() * 2;
    std::vector<std::uint64_t> old(cap, kFree);
    old.swap(table);
    for (const std::uint64_t slot : old) {
      if (slot == kFree) continue;
      std::size_t h = static_cast<std::size_t>(slot >> 32) & (cap - 1);
      while (table[h] != kFree) h = (h + 1) & (cap - 1);
      table[h] = slot;
    }
  }
  const std::size_t mask = table.size() - 1;
  const auto hash32 = static_cast<std::uint32_t>(hash_words(words, W));
  std::size_t h = hash32 & mask;
  while (table[h] != kFree) {
    const std::uint64_t slot = table[h];
    if (static_cast<std::uint32_t>(slot >> 32) == hash32) {
      const auto id = static_cast<std::uint32_t>(slot);
      const std::uint64_t* x = states.data() + std::size_t(id) * W;
      std::size_t w = 0;
      while (w < W && x[w] == words[w]) ++w;
      if (w == W) return id;
    }
    h = (h + 1) & mask;
  }
  if (n >= kEmpty - 1) throw std::length_error("GroundModel: more than 2^32-2 states");
  table[h] = (std::uint64_t{hash32} << 32) | n;
  states.insert(states.end(), words, words + W);
  goal_flag.push_back(eval(conds[goal], words) ? 1 : 0);
  app_off.push_back(kNotComputed);
  app_count.push_back(0);
  return static_cast<mdp::StateId>(n);
}

void GroundModel::Impl::ensure_initialized() {
  if (initialized) return;
  initialized = true;
  intern(initial_words.data());
}

void GroundModel::Impl::build_app_index() {
  app_index_built = true;
  const std::size_t n = atom_names.size();
  std::vector<std::uint32_t> uses(n, 0);
  auto for_each_required = [&](const detail::Cond& c, auto&& f) {
    for (std::size_t w = 0; w < W; ++w)
      for (std::uint64_t x = masks[c.mask_off + w]; x != 0; x &= x - 1)
        f(static_cast<std::uint32_t>(64 * w + static_cast<std::size_t>(__builtin_ctzll(x))));
  };
  for (const auto& act : actions) for_each_required(conds[act.pre], [&](std::uint32_t b) { ++uses[b]; });
  std::vector<std::uint32_t> key(actions.size(), ~std::uint32_t{0});
  key_begin.assign(n + 1, 0);
  for (std::uint32_t a = 0; a < actions.size(); ++a) {
    for_each_required(conds[actions[a].pre], [&](std::uint32_t b) {
      if (key[a] == ~std::uint32_t{0} || uses[b] < uses[key[a]]) key[a] = b;
    });
    if (key[a] == ~std::uint32_t{0}) {
      unkeyed_actions.push_back(a);
      // no literal and no formula: applicable in every non-goal state (no evaluation needed)
      const detail::Cond& c = conds[actions[a].pre];
      bool trivial = !c.always_false && c.formula < 0;
      for (std::size_t w = 0; trivial && w < 2 * W; ++w) trivial = masks[c.mask_off + w] == 0;
      unkeyed_trivial.push_back(trivial ? 1 : 0);
    }
    else ++key_begin[key[a] + 1];
  }
  for (std::size_t b = 0; b < n; ++b) key_begin[b + 1] += key_begin[b];
  key_actions.assign(key_begin[n], 0);
  std::vector<std::uint32_t> fill(key_begin.begin(), key_begin.end() - 1);
  for (std::uint32_t a = 0; a < actions.size(); ++a)
    if (key[a] != ~std::uint32_t{0}) key_actions[fill[key[a]]++] = a;
}

void GroundModel::Impl::compute_applicable(mdp::StateId s) {
  if (app_off[s] != kNotComputed) return;
  if (!app_index_built) build_app_index();
  app_off[s] = app.size();
  std::uint32_t count = 0;
  if (!goal_flag[s]) {
    const std::uint64_t* w = state(s);
    // candidates: the unkeyed actions and those keyed on a true atom; applicable ones are
    // listed in increasing action order (the order of the model's actions)
    app_scratch.clear();
    for (std::size_t i = 0; i < unkeyed_actions.size(); ++i) {
      const std::uint32_t a = unkeyed_actions[i];
      if (unkeyed_trivial[i] || eval(conds[actions[a].pre], w)) app_scratch.push_back(a);
    }
    for (std::size_t wi = 0; wi < W; ++wi)
      for (std::uint64_t x = w[wi]; x != 0; x &= x - 1) {
        const std::size_t b = 64 * wi + static_cast<std::size_t>(__builtin_ctzll(x));
        for (std::uint32_t k = key_begin[b]; k < key_begin[b + 1]; ++k) {
          const std::uint32_t a = key_actions[k];
          if (eval(conds[actions[a].pre], w)) app_scratch.push_back(a);
        }
      }
    if (!std::is_sorted(app_scratch.begin(), app_scratch.end())) std::sort(app_scratch.begin(), app_scratch.end());
    app.insert(app.end(), app_scratch.begin(), app_scratch.end());
    count = static_cast<std::uint32_t>(app_scratch.size());
  }
  app_count[s] = count;
}

void GroundModel::Impl::push_entry(const Q& p, double cost, const std::uint64_t* add, const std::uint64_t* del) {
  dp.push_back(p);
  dc.push_back(cost);
  std::size_t off = dm.size();
  dm.resize(off + 2 * W, 0);
  if (add) std::memcpy(dm.data() + off, add, W * sizeof(std::uint64_t));
  if (del) std::memcpy(dm.data() + off + W, del, W * sizeof(std::uint64_t));
}

// Merges equal (add, delete, cost) entries in [base, end).
void GroundModel::Impl::merge_entries(std::size_t base, const std::string& action) {
  const std::size_t end = dp.size();
  if (end - base < 2) return;
  const std::size_t stride = 2 * W;
  // Sorted by the masks in the order of memcmp on their bytes (the order numbers the new
  // successors), then by cost; equal neighbours merge. One word of each mask (W == 1, the
  // common case) sorts as plain keys.
  idx.clear();
  if (stride == 2) {
    keys2.clear();
    for (std::size_t i = base; i < end; ++i)
      keys2.push_back(Key2{byte_order_key(dm[2 * i]), byte_order_key(dm[2 * i + 1]), dc[i], static_cast<std::uint32_t>(i)});
    std::sort(keys2.begin(), keys2.end(), [](const Key2& x, const Key2& y) {
      if (x.add != y.add) return x.add < y.add;
      if (x.del != y.del) return x.del < y.del;
      return x.cost < y.cost;
    });
    for (const Key2& k : keys2) idx.push_back(k.entry);
  } else {
    for (std::size_t i = base; i < end; ++i) idx.push_back(static_cast<std::uint32_t>(i));
    auto less = [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t* x = dm.data() + a * stride;
      const std::uint64_t* y = dm.data() + b * stride;
      for (std::size_t w = 0; w < stride; ++w)
        if (x[w] != y[w]) return byte_order_key(x[w]) < byte_order_key(y[w]);
      return dc[a] < dc[b];
    };
    std::sort(idx.begin(), idx.end(), less);
  }
  mp.clear();
  mc.clear();
  mm.resize(idx.size() * stride);  // room for every entry; the merged ones take less
  std::size_t merged = 0;
  for (const std::uint32_t i : idx) {
    const std::uint64_t* x = dm.data() + std::size_t{i} * stride;
    bool same = merged > 0 && dc[i] == mc.back();
    if (same) {
      const std::uint64_t* y = mm.data() + (merged - 1) * stride;
      for (std::size_t w = 0; w < stride && same; ++w) same = x[w] == y[w];
    }
    if (same) {
      mp.back() = detail::q_add(mp.back(), dp[i], action);
    } else {
      mp.push_back(dp[i]);
      mc.push_back(dc[i]);
      std::copy(x, x + stride, mm.data() + merged * stride);
      ++merged;
    }
  }
  dp.resize(base + merged);
  dc.resize(base + merged);
  dm.resize((base + merged) * stride);
  std::copy(mp.begin(), mp.end(), dp.begin() + static_cast<std::ptrdiff_t>(base));
  std::copy(mc.begin(), mc.end(), dc.begin() + static_cast<std::ptrdiff_t>(base));
  std::copy(mm.begin(), mm.begin() + static_cast<std::ptrdiff_t>(merged * stride),
            dm.begin() + static_cast<std::ptrdiff_t>(base * stride));
}

void GroundModel::Impl::eval_effect(std::uint32_t node, const std::uint64_t* s, const std::string& action) {
  const detail::ENode& n = enodes[node];
  const std::size_t stride = 2 * W;
  switch (n.kind) {
    case detail::ENode::Leaf: {
      const std::uint64_t* m = masks.data() + n.mask_off;
      push_entry(Q{1, 1}, n.cost, m, m + W);
      return;
    }
    case detail::ENode::When:
      if (eval(conds[n.cond], s)) eval_effect(echildren[n.begin], s, action);
      else push_entry(Q{1, 1}, 0.0, nullptr, nullptr);
      return;
    case detail::ENode::Prob: {
      const std::size_t base = dp.size();
      for (std::uint32_t i = 0; i < n.count; ++i) {
        const std::size_t b0 = dp.size();
        eval_effect(echildren[n.begin + i], s, action);
        const Q& p = eprobs[n.begin + i];
        for (std::size_t j = b0; j < dp.size(); ++j) dp[j] = detail::q_mul(dp[j], p, action);
      }
      if (const Q& rem = remainders[n.cond]; !detail::q_is_zero(rem)) push_entry(rem, 0.0, nullptr, nullptr);
      merge_entries(base, action);
      return;
    }
    case detail::ENode::And: {
      const std::size_t base = dp.size();
      push_entry(Q{1, 1}, 0.0, nullptr, nullptr);
      for (std::uint32_t c = 0; c < n.count; ++c) {
        const std::size_t c0 = dp.size();
        eval_effect(echildren[n.begin + c], s, action);
        const std::size_t c1 = dp.size();
        if (c1 - c0 == 1) {
          // single entry: combine in place
          for (std::size_t i = base; i < c0; ++i) {
            dc[i] += dc[c0];
            for (std::size_t w = 0; w < stride; ++w) dm[i * stride + w] |= dm[c0 * stride + w];
            if (dp[c0].n != dp[c0].d) dp[i] = detail::q_mul(dp[i], dp[c0], action);
          }
          dp.resize(c0);
          dc.resize(c0);
          dm.resize(c0 * stride);
          continue;
        }
        // the products, after the child's entries (room made once: no reallocation inside)
        const std::size_t products = (c0 - base) * (c1 - c0);
        dp.reserve(c1 + products);
        dc.reserve(c1 + products);
        std::size_t off = dm.size();
        dm.resize(off + products * stride);
        for (std::size_t i = base; i < c0; ++i) {
          for (std::size_t j = c0; j < c1; ++j) {
            dp.push_back(detail::q_mul(dp[i], dp[j], action));
            dc.push_back(dc[i] + dc[j]);
            for (std::size_t w = 0; w < stride; ++w) dm[off + w] = dm[i * stride + w] | dm[j * stride + w];
            off += stride;
          }
        }
        const std::size_t c2 = dp.size();
        // move [c1, c2) to base
        const std::size_t cnt = c2 - c1;
        for (std::size_t k = 0; k < cnt; ++k) {
          dp[base + k] = dp[c1 + k];
          dc[base + k] = dc[c1 + k];
          std::memmove(dm.data() + (base + k) * stride, dm.data() + (c1 + k) * stride,
                       stride * sizeof(std::uint64_t));
        }
        dp.resize(base + cnt);
        dc.resize(base + cnt);
        dm.resize((base + cnt) * stride);
        merge_entries(base, action);
      }
      return;
    }
  }
}

bool GroundModel::Impl::has_prob(std::uint32_t node) const {
  const detail::ENode& n = enodes[node];
  if (n.kind == detail::ENode::Prob) return true;
  if (n.kind == detail::ENode::Leaf) return false;
  for (std::uint32_t i = 0; i < n.count; ++i)
    if (has_prob(echildren[n.begin + i])) return true;
  return false;
}

bool GroundModel::Impl::has_when(std::uint32_t node) const {
  const detail::ENode& n = enodes[node];
  if (n.kind == detail::ENode::When) return true;
  if (n.kind == detail::ENode::Leaf) return false;
  for (std::uint32_t i = 0; i < n.count; ++i)
    if (has_when(echildren[n.begin + i])) return true;
  return false;
}

double GroundModel::Impl::eval_deterministic(std::uint32_t node, const std::uint64_t* s, std::uint64_t* add,
                                             std::uint64_t* del) const {
  const detail::ENode& n = enodes[node];
  switch (n.kind) {
    case detail::ENode::Leaf: {
      const std::uint64_t* m = masks.data() + n.mask_off;
      for (std::size_t w = 0; w < W; ++w) {
        add[w] |= m[w];
        del[w] |= m[W + w];
      }
      return n.cost;
    }
    case detail::ENode::When:
      return eval(conds[n.cond], s) ? eval_deterministic(echildren[n.begin], s, add, del) : 0.0;
    case detail::ENode::And: {
      double c = 0.0;  // eval_effect: an entry of cost 0, plus each child's in turn
      for (std::uint32_t i = 0; i < n.count; ++i) c += eval_deterministic(echildren[n.begin + i], s, add, del);
      return c;
    }
    case detail::ENode::Prob: break;
  }
  throw std::logic_error("GroundModel: eval_deterministic on a probabilistic effect");
}

GroundModel::GroundModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GroundModel::~GroundModel() = default;

mdp::StateId GroundModel::initial_state() {
  impl_->ensure_initialized();
  return 0;
}

bool GroundModel::is_goal(mdp::StateId s) {
  impl_->ensure_initialized();
  if (s >= impl_->goal_flag.size()) throw std::out_of_range("GroundModel::is_goal: unknown state");
  return impl_->goal_flag[s] != 0;
}

std::size_t GroundModel::num_actions(mdp::StateId s) {
  impl_->ensure_initialized();
  if (s >= impl_->goal_flag.size()) throw std::out_of_range("GroundModel::num_actions: unknown state");
  impl_->compute_applicable(s);
  return impl_->app_count[s];
}

std::size_t GroundModel::action_index(mdp::StateId s, std::size_t a) {
  if (s < impl_->app_off.size() && impl_->app_off[s] != kNotComputed && a < impl_->app_count[s])
    return impl_->app[impl_->app_off[s] + a];  // the common case: applicable actions known
  if (a >= num_actions(s)) throw std::out_of_range("GroundModel: action index out of range");
  return impl_->app[impl_->app_off[s] + a];
}

std::string GroundModel::Impl::action_label(std::size_t a) const {
  const detail::CAction& act = actions[a];
  const std::string& name = schema_names[act.schema];
  const std::uint32_t* args = action_args.data() + act.args;
  const std::uint32_t n = schema_arity[act.schema];
  std::size_t len = name.size() + 2;
  for (std::uint32_t i = 0; i < n; ++i) len += object_names[args[i]].size() + 1;
  std::string out;
  out.reserve(len);
  out += '(';
  out += name;
  for (std::uint32_t i = 0; i < n; ++i) {
    out += ' ';
    out += object_names[args[i]];
  }
  out += ')';
  return out;
}

namespace {
void outcomes_of(GroundModel::Impl& m, mdp::StateId s, std::size_t ai, std::vector<mdp::Outcome>& out);
}  // namespace

void GroundModel::outcomes(mdp::StateId s, std::size_t a, std::vector<mdp::Outcome>& out) {
  const std::size_t ai = action_index(s, a);
  try {
    outcomes_of(*impl_, s, ai, out);
  } catch (const std::overflow_error&) {
    // the exact arithmetic names no action (labels are made on demand, only here)
    throw std::overflow_error("exact probability arithmetic overflows 128 bits in " + impl_->action_label(ai));
  }
}

namespace {
/// outcomes() of action @p ai (model-wide index) in @p s.
void outcomes_of(GroundModel::Impl& m, mdp::StateId s, std::size_t ai, std::vector<mdp::Outcome>& out) {
  using Impl = GroundModel::Impl;
  const detail::CAction& act = m.actions[ai];
  static const std::string kAction = "an action";  // context of the exact arithmetic (see outcomes())
  const std::size_t W = m.W;
  if (m.tmp_state.size() != W) {
    m.tmp_state.resize(W);
    m.succ.resize(W);
    m.det_masks.resize(2 * W);
  }
  std::memcpy(m.tmp_state.data(), m.state(s), W * sizeof(std::uint64_t));  // interning may move the state store
  out.clear();
  if (act.simple) {
    const detail::ENode& n = m.enodes[act.effect];
    const std::uint64_t* add = m.masks.data() + n.mask_off;
    const std::uint64_t* del = add + W;
    for (std::size_t w = 0; w < W; ++w) m.succ[w] = (m.tmp_state[w] & ~del[w]) | add[w];
    out.push_back(mdp::Outcome{m.intern(m.succ.data()), 1.0, m.base_cost + n.cost});
    return;
  }
  if (act.deterministic) {
    // One outcome of probability 1: masks and cost straight from the effect tree (no rationals).
    std::fill(m.det_masks.begin(), m.det_masks.end(), 0);
    const double c = m.eval_deterministic(act.effect, m.tmp_state.data(), m.det_masks.data(), m.det_masks.data() + W);
    for (std::size_t w = 0; w < W; ++w) m.succ[w] = (m.tmp_state[w] & ~m.det_masks[W + w]) | m.det_masks[w];
    out.push_back(mdp::Outcome{m.intern(m.succ.data()), 1.0, m.base_cost + c});
    return;
  }
  if (const detail::ENode& root = m.enodes[act.effect]; root.kind == detail::ENode::When && !m.eval(m.conds[root.cond], m.tmp_state.data())) {
    // a conditional effect whose condition is false: the state stays, at the base cost
    out.push_back(mdp::Outcome{m.intern(m.tmp_state.data()), 1.0, m.base_cost + 0.0});
    return;
  }
  auto sort_succs = [&] {
    std::sort(m.succs.begin(), m.succs.end(), [](const Impl::Succ& x, const Impl::Succ& y) {
      return x.target != y.target ? x.target < y.target : x.cost < y.cost;
    });
  };
  auto check_total = [&](const Q& total) {
    if (total.n != total.d)
      throw std::logic_error("GroundModel: outcome probabilities of " + m.action_label(ai) + " sum to " +
                             detail::q_str(total));
  };
  m.succs.clear();
  if (act.independent >= 0) {
    // The distribution of the effect (of its root `when`'s body) is the same in every state:
    // its entries are computed once, checked to sum to 1, and applied to each state.
    if (m.ecache_off.empty()) {
      m.ecache_off.assign(m.actions.size(), Impl::kNoCache);
      m.ecache_count.assign(m.actions.size(), 0);
    }
    if (m.ecache_off[ai] == Impl::kNoCache) {
      m.dp.clear();
      m.dc.clear();
      m.dm.clear();
      m.eval_effect(static_cast<std::uint32_t>(act.independent), m.tmp_state.data(), kAction);
      Q total;
      for (const Q& p : m.dp) total = detail::q_add(total, p, kAction);
      check_total(total);
      m.ecache_off[ai] = static_cast<std::uint32_t>(m.ecache_c.size());
      m.ecache_count[ai] = static_cast<std::uint32_t>(m.dp.size());
      for (std::size_t j = 0; j < m.dp.size(); ++j) {
        m.ecache_p.push_back(m.dp[j]);
        m.ecache_pd.push_back(detail::q_to_double(m.dp[j]));
        m.ecache_c.push_back(m.dc[j]);
      }
      m.ecache_m.insert(m.ecache_m.end(), m.dm.begin(), m.dm.end());
    }
    const std::size_t off = m.ecache_off[ai], cnt = m.ecache_count[ai];
    for (std::size_t j = off; j < off + cnt; ++j) {
      const std::uint64_t* add = m.ecache_m.data() + j * 2 * W;
      const std::uint64_t* del = add + W;
      for (std::size_t w = 0; w < W; ++w) m.succ[w] = (m.tmp_state[w] & ~del[w]) | add[w];
      m.succs.push_back(Impl::Succ{m.intern(m.succ.data()), m.base_cost + m.ecache_c[j], m.ecache_p[j], m.ecache_pd[j]});
    }
    sort_succs();
    Q cur;
    for (const Impl::Succ& x : m.succs) {
      if (!out.empty() && out.back().target == x.target && out.back().cost == x.cost) {
        cur = detail::q_add(cur, x.p, kAction);
        out.back().probability = detail::q_to_double(cur);
      } else {
        cur = x.p;
        out.push_back(mdp::Outcome{x.target, x.pd, x.cost});
      }
    }
    return;
  }
  m.dp.clear();
  m.dc.clear();
  m.dm.clear();
  m.eval_effect(act.effect, m.tmp_state.data(), kAction);
  for (std::size_t j = 0; j < m.dp.size(); ++j) {
    const std::uint64_t* add = m.dm.data() + j * 2 * W;
    const std::uint64_t* del = add + W;
    for (std::size_t w = 0; w < W; ++w) m.succ[w] = (m.tmp_state[w] & ~del[w]) | add[w];
    m.succs.push_back(Impl::Succ{m.intern(m.succ.data()), m.base_cost + m.dc[j], m.dp[j]});
  }
  sort_succs();
  Q total, cur;
  for (const Impl::Succ& x : m.succs) {
    total = detail::q_add(total, x.p, kAction);
    if (!out.empty() && out.back().target == x.target && out.back().cost == x.cost) {
      cur = detail::q_add(cur, x.p, kAction);
      out.back().probability = detail::q_to_double(cur);
    } else {
      cur = x.p;
      out.push_back(mdp::Outcome{x.target, detail::q_to_double(x.p), x.cost});
    }
  }
  check_total(total);
}
}  // namespace

std::string GroundModel::action_label(mdp::StateId s, std::size_t a) {
  return impl_->action_label(action_index(s, a));
}

std::string GroundModel::known_action_label(mdp::StateId s, std::size_t a) const {
  if (!(s < impl_->app_off.size() && impl_->app_off[s] != kNotComputed && a < impl_->app_count[s]))
    throw std::logic_error("GroundModel::known_action_label: the applicable actions of state " + std::to_string(s) +
                           " are not known (or it has no action " + std::to_string(a) + ")");
  return impl_->action_label(impl_->app[impl_->app_off[s] + a]);
}

std::vector<std::string> GroundModel::true_atoms(mdp::StateId s) {
  impl_->ensure_initialized();
  if (s >= impl_->goal_flag.size()) throw std::out_of_range("GroundModel::true_atoms: unknown state");
  std::vector<std::string> out;
  const std::uint64_t* w = impl_->state(s);
  for (std::size_t i = 0; i < impl_->atom_names.size(); ++i)
    if ((w[i / 64] >> (i % 64)) & 1u) out.push_back(impl_->atom_names[i]);
  return out;
}

bool GroundModel::holds(mdp::StateId s, std::size_t atom) const {
  if (s >= impl_->goal_flag.size() || atom >= impl_->atom_names.size())
    throw std::out_of_range("GroundModel::holds: unknown state or atom");
  return (impl_->state(s)[atom / 64] >> (atom % 64)) & 1u;
}

std::string GroundModel::state_label(mdp::StateId s) {
  impl_->ensure_initialized();
  if (s >= impl_->goal_flag.size()) throw std::out_of_range("GroundModel::true_atoms: unknown state");
  std::string out;
  const std::uint64_t* w = impl_->state(s);
  for (std::size_t wi = 0; wi < impl_->W; ++wi)
    for (std::uint64_t x = w[wi]; x != 0; x &= x - 1) {
      const std::size_t i = 64 * wi + static_cast<std::size_t>(__builtin_ctzll(x));
      if (!out.empty()) out += ' ';
      out += impl_->atom_names[i];
    }
  return out;
}

std::size_t GroundModel::num_states() const { return impl_->goal_flag.size(); }
const GroundStats& GroundModel::stats() const { return impl_->stats; }
double GroundModel::min_transition_cost() {
  Impl& m = *impl_;
  if (std::isnan(m.min_action_cost)) {
    double c = std::numeric_limits<double>::infinity();
    for (const auto& a : m.actions) c = std::min(c, a.min_cost);
    m.min_action_cost = m.actions.empty() ? 0.0 : c;
  }
  return m.min_action_cost;
}
const GroundOptions& GroundModel::options() const { return impl_->options; }
std::vector<std::string> GroundModel::constant_true_atoms() const { return impl_->constant_true; }
const std::vector<std::string>& GroundModel::atom_names() const { return impl_->atom_names; }
std::vector<std::string> GroundModel::action_names() const {
  std::vector<std::string> out;
  out.reserve(impl_->actions.size());
  for (std::size_t a = 0; a < impl_->actions.size(); ++a) out.push_back(impl_->action_label(a));
  return out;
}

}  // namespace riskplan::ppddl
