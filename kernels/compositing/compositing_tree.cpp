#include "compositing/compositing_tree.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stdexcept>

namespace sortlast {

CompositingTree::CompositingTree(int leaves, std::vector<std::vector<int>> levels)
    : leaves_(leaves) {
  if (leaves < 1) throw std::invalid_argument(fmt::format("compositing tree: n = {} < 1", leaves));
  std::vector<int> below(static_cast<std::size_t>(leaves) + 1);
  for (int r = 0; r <= leaves; ++r)
    below[static_cast<std::size_t>(r)] = r;
  starts_.push_back(below);
  for (std::size_t l = 0; l < levels.size(); ++l) {
    std::vector<int> starts{0};
    std::size_t used = 0;
    for (int count : levels[l]) {
      if (count < 1 || used + static_cast<std::size_t>(count) > below.size() - 1)
        throw std::invalid_argument(fmt::format(
            "compositing tree: level {} groups more nodes than level {} has", l + 1, l));
      used += static_cast<std::size_t>(count);
      starts.push_back(below[used]);
    }
    if (used != below.size() - 1)
      throw std::invalid_argument(
          fmt::format("compositing tree: level {} groups {} of the {} nodes below", l + 1, used,
                      below.size() - 1));
    starts_.push_back(starts);
    below = starts;
  }
  if (starts_.back().size() != 2)
    throw std::invalid_argument("compositing tree: the top level is not a single root");
  node_of_.assign(starts_.size(), std::vector<int>(static_cast<std::size_t>(leaves)));
  for (std::size_t l = 0; l < starts_.size(); ++l)
    for (std::size_t i = 0; i + 1 < starts_[l].size(); ++i)
      for (int r = starts_[l][i]; r < starts_[l][i + 1]; ++r)
        node_of_[l][static_cast<std::size_t>(r)] = static_cast<int>(i);
}

CompositingTree CompositingTree::binary(int n) {
  if (n < 1 || (n & (n - 1)) != 0)
    throw std::invalid_argument(
        fmt::format("binary swap needs n = 2^s processors (s >= 0), got n = {}", n));
  std::vector<int> arities;
  for (int m = n; m > 1; m /= 2)
    arities.push_back(2);
  return uniform(arities);
}

CompositingTree CompositingTree::uniform(const std::vector<int>& arities) {
  long long n = 1;
  for (int k : arities) {
    if (k < 2) throw std::invalid_argument(fmt::format("compositing tree: arity {} < 2", k));
    n *= k;
    if (n > (1 << 20)) throw std::invalid_argument("compositing tree: too many leaves");
  }
  std::vector<std::vector<int>> levels;
  long long nodes = n;
  for (int k : arities) {
    nodes /= k;
    levels.emplace_back(static_cast<std::size_t>(nodes), k);
  }
  return CompositingTree(static_cast<int>(n), levels);
}

CompositingTree CompositingTree::two_three(int n) {
  if (n < 1) throw std::invalid_argument(fmt::format("2-3 tree: n = {} < 1", n));
  std::vector<std::vector<int>> levels;
  for (int nodes = n; nodes > 1;) {
    // pairs, and the last group a triple when the count is odd
    std::vector<int> groups(static_cast<std::size_t>(nodes / 2), 2);
    if (nodes % 2 == 1) groups.back() = 3;
    nodes = static_cast<int>(groups.size());
    levels.push_back(std::move(groups));
  }
  return CompositingTree(n, levels);
}

int CompositingTree::node_index(int rank, int level) const {
  return node_of_.at(static_cast<std::size_t>(level)).at(static_cast<std::size_t>(rank));
}
const std::vector<int>& CompositingTree::starts(int level) const {
  return starts_.at(static_cast<std::size_t>(level));
}
int CompositingTree::node_first(int rank, int level) const {
  return starts(level)[static_cast<std::size_t>(node_index(rank, level))];
}
int CompositingTree::node_last(int rank, int level) const {
  return starts(level)[static_cast<std::size_t>(node_index(rank, level)) + 1];
}

std::vector<int> CompositingTree::child_counts(int level) const {
  const std::vector<int>& s = starts(level);
  const std::vector<int>& b = starts(level - 1);
  std::vector<int> counts;
  std::size_t j = 0;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    int count = 0;
    for (; j + 1 < b.size() && b[j] < s[i + 1]; ++j)
      ++count;
    counts.push_back(count);
  }
  return counts;
}

bool CompositingTree::is_binary() const {
  for (int l = 1; l <= depth(); ++l)
    for (int c : child_counts(l))
      if (c != 2) return false;
  return true;
}

std::string CompositingTree::shape() const {
  std::string out;
  for (int l = 1; l <= depth(); ++l)
    out += fmt::format("{}{}", l > 1 ? "|" : "", fmt::join(child_counts(l), ","));
  return out;
}

} // namespace sortlast
