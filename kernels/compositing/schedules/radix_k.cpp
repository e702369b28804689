// Radix-k (Peterka, Goodell, Ross, Shen and Thakur, SC09). n = k1 x k2 x ... x km; round j
// groups the k_j processors whose mixed-radix digits differ in digit j alone, splits the
// region they share into k_j block pieces (alternating x and y, as binary swap's block
// splitting) and gives piece d_j to the member with digit d_j. k = 2 everywhere is
// bswap-block. The tree has one k_j-ary level per round, refined into binary levels when k_j is
// a power of two (so every power-of-two k-vector composites the binary tree's subimages).
#include "compositing/schedules/registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdexcept>
#include <string>

namespace sortlast {

namespace {
class RadixKSchedule final : public Schedule {
public:
  RadixKSchedule(std::string name, const std::vector<int>& ks, const CompositingTree& tree,
                 std::vector<int> group_levels, const ScheduleRequest& q)
      : Schedule(std::move(name), q.width, q.height, tree, q.order(tree), std::move(group_levels)) {
    std::vector<std::vector<Region>> owned(static_cast<std::size_t>(q.n));
    for (int r = 0; r < q.n; ++r) {
      auto& chain = owned[static_cast<std::size_t>(r)];
      chain.push_back(Region::whole(q.width, q.height));
      int rest = r;
      for (std::size_t j = 0; j < ks.size(); ++j) {
        chain.push_back(
            split_block_piece(chain.back(), static_cast<int>(j % 2), ks[j], rest % ks[j]));
        rest /= ks[j];
      }
    }
    set_owned(std::move(owned));
  }
};

std::vector<int> parse_ks(std::string_view name) {
  std::vector<int> ks;
  std::string_view rest = name.substr(6);
  if (rest.empty())
    throw std::invalid_argument(
        fmt::format("schedule {}: expected radixk<k1>x<k2>... (e.g. radixk8x8)", name));
  while (!rest.empty()) {
    const std::size_t x = rest.find('x');
    const std::string token(rest.substr(0, x));
    if (token.empty() || token.find_first_not_of("0123456789") != std::string::npos ||
        token.size() > 4 || std::stoi(token) < 2)
      throw std::invalid_argument(fmt::format(
          "schedule {}: expected radixk<k1>x<k2>... with every k >= 2 (e.g. radixk8x8)", name));
    ks.push_back(std::stoi(token));
    if (x == std::string_view::npos) break;
    rest = rest.substr(x + 1);
    if (rest.empty())
      throw std::invalid_argument(fmt::format("schedule {}: the k-vector ends in 'x'", name));
  }
  return ks;
}
} // namespace

std::unique_ptr<Schedule> make_radixk(std::string_view name, const ScheduleRequest& q) {
  if (name.substr(0, 6) != "radixk") return nullptr;
  const std::vector<int> ks = parse_ks(name);
  long long product = 1;
  for (int k : ks)
    product *= k;
  if (ks.empty() || product != q.n)
    throw std::invalid_argument(
        fmt::format("schedule {}: the k-vector's product is {}, n = {}", name, product, q.n));
  std::vector<int> arities, group_levels;
  for (int k : ks) {
    if (is_power_of_two(k))
      for (int m = k; m > 1; m /= 2)
        arities.push_back(2);
    else
      arities.push_back(k);
    group_levels.push_back(static_cast<int>(arities.size()));
  }
  return std::make_unique<RadixKSchedule>(std::string(name), ks, CompositingTree::uniform(arities),
                                          group_levels, q);
}

} // namespace sortlast
