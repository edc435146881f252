// Throughput optimizer, step 4: the Pareto front of the evaluated designs, wear (lower is
// better) against zero-miss rate (higher is better) (docs/optimizer.md, "Pareto front").
#include <algorithm>
#include <numeric>

#include "pickline/sim/throughput_optimizer.hpp"

namespace pickline::sim {

std::vector<std::size_t> pareto_front(const std::vector<std::pair<double, double>>& wear_rate) {
  // Sort by wear ascending, then rate descending, then index; sweep keeping strictly rising rates.
  std::vector<std::size_t> order(wear_rate.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (wear_rate[a].first != wear_rate[b].first) return wear_rate[a].first < wear_rate[b].first;
    return wear_rate[a].second > wear_rate[b].second;
  });
  std::vector<std::size_t> front;
  for (const std::size_t i : order) {
    if (front.empty() || wear_rate[i].second > wear_rate[front.back()].second) front.push_back(i);
  }
  return front;
}

}  // namespace pickline::sim
