#include "riskplan/mdp/drn.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "riskplan/mdp/graph.hpp"

namespace riskplan::mdp {

namespace {
std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
}  // namespace

void write_drn(const ExplicitMdp& m, std::ostream& os, const DrnOptions& opt) {
  m.validate();
  if (!std::isfinite(opt.dead_end_penalty))
    throw std::invalid_argument("DrnOptions.dead_end_penalty must be finite");
  const std::size_t n = m.num_states();
  const auto dead = prob0_max(m);
  std::size_t goal_state = n;
  for (std::size_t s = 0; s < n; ++s)
    if (m.is_goal(static_cast<StateId>(s))) { goal_state = s; break; }
  bool any_dead = false;
  for (auto d : dead) any_dead = any_dead || d;
  const bool redirect = opt.dead_ends_to_goal_with_penalty && any_dead;
  const bool extra_goal = redirect && goal_state == n;
  const std::size_t total = n + (extra_goal ? 1 : 0);
  std::size_t choices = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const auto st = static_cast<StateId>(s);
    if (m.is_goal(st) || (dead[s] && redirect) || m.num_choices(st) == 0) choices += 1;
    else choices += m.num_choices(st);
  }
  if (extra_goal) choices += 1;
  os << "// riskplan explicit MDP (costs as the reward model \"cost\")\n";
  os << "@type: MDP\n@parameters\n\n@reward_models\ncost\n";
  os << "@nr_states\n" << total << "\n@nr_choices\n" << choices << "\n@model\n";
  for (std::size_t s = 0; s < n; ++s) {
    const auto st = static_cast<StateId>(s);
    os << "state " << s << " [0]";
    if (st == m.initial) os << " init";
    if (m.is_goal(st)) os << " goal";
    if (dead[s]) os << " deadend";
    os << "\n";
    if (m.is_goal(st)) {
      os << "\taction 0 [0]\n\t\t" << s << " : 1\n";
    } else if (dead[s] && redirect) {
      os << "\taction 0 [" << num(opt.dead_end_penalty) << "]\n\t\t" << goal_state << " : 1\n";
    } else if (m.num_choices(st) == 0) {
      os << "\taction 0 [0]\n\t\t" << s << " : 1\n";
    } else {
      for (auto k = m.state_begin[s]; k < m.state_begin[s + 1]; ++k) {
        double c = 0;
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) c += m.probability[t] * m.cost[t];
        os << "\taction " << (k - m.state_begin[s]) << " [" << num(c) << "]\n";
        // One entry per distinct successor (transitions differing only in cost are merged).
        std::vector<std::pair<StateId, double>> row;
        for (auto t = m.choice_begin[k]; t < m.choice_begin[k + 1]; ++t) row.emplace_back(m.target[t], m.probability[t]);
        std::sort(row.begin(), row.end());
        for (std::size_t i = 0; i < row.size(); ++i) {
          double p = row[i].second;
          while (i + 1 < row.size() && row[i + 1].first == row[i].first) p += row[++i].second;
          os << "\t\t" << row[i].first << " : " << num(p) << "\n";
        }
      }
    }
  }
  if (extra_goal) os << "state " << n << " [0] goal\n\taction 0 [0]\n\t\t" << n << " : 1\n";
}

}  // namespace riskplan::mdp
