#include "compositing/schedules/registry.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

namespace {
using Factory = std::unique_ptr<Schedule> (*)(std::string_view, const ScheduleRequest&);
struct Entry {
  Factory factory;
  ScheduleInfo info;
};
const std::vector<Entry>& entries() {
  static const std::vector<Entry> list{
#define SORTLAST_SCHEDULE(factory, pattern, summary) {&(factory), {(pattern), (summary)}},
#include "compositing/schedules/schedule_list.def"
#undef SORTLAST_SCHEDULE
  };
  return list;
}
} // namespace

const std::vector<ScheduleInfo>& schedule_list() {
  static const std::vector<ScheduleInfo> list = [] {
    std::vector<ScheduleInfo> v;
    for (const Entry& e : entries())
      v.push_back(e.info);
    return v;
  }();
  return list;
}

std::unique_ptr<Schedule> make_schedule(std::string_view name, const ScheduleRequest& request) {
  if (request.n < 1)
    throw std::invalid_argument(fmt::format("schedule {}: n = {} < 1", name, request.n));
  for (const Entry& e : entries())
    if (auto s = e.factory(name, request)) return s;
  std::string valid;
  for (const Entry& e : entries())
    valid += (valid.empty() ? "" : ", ") + std::string(e.info.pattern);
  throw std::invalid_argument(
      fmt::format("unknown schedule '{}': expected one of {}", name, valid));
}

std::vector<std::string> schedules_for_n(int n) {
  // radix-k over n's prime factors, grouped greedily into rounds of at most 8 (48: 4x4x3)
  std::vector<int> primes;
  for (int m = n, p = 2; m > 1; p += 1)
    while (m % p == 0) {
      primes.push_back(p);
      m /= p;
    }
  std::vector<int> rounds;
  for (int p : primes)
    if (!rounds.empty() && rounds.back() * p <= 8)
      rounds.back() *= p;
    else
      rounds.push_back(p);
  std::vector<std::string> candidates{"bswap-interleaved", "23swap", "directsend", "tree"};
  if (!rounds.empty()) candidates.push_back(fmt::format("radixk{}", fmt::join(rounds, "x")));
  std::vector<std::string> accepted;
  for (const std::string& name : candidates)
    try {
      make_schedule(name, {64, 64, n, rank_order()});
      accepted.push_back(name);
    } catch (const std::invalid_argument&) {
    }
  return accepted;
}

CompositingTree schedule_tree(std::string_view name, int n) {
  return make_schedule(name, {1, 1, n, rank_order()})->tree();
}

} // namespace sortlast
