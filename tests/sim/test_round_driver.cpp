// The round driver on a transport that is not a simulator: a scripted clock that moves on every
// reading (as a real machine's does between phases) and starts a little before the common time
// zero (as a rank's clock, aligned to rank 0's within an estimate's error, may). Whatever the
// clock does, a processor's intervals must tile [0, end] and its parts sum to its end.
#include "compositing/inprocess.hpp"
#include "compositing/schedules/registry.hpp"
#include "compositing/synthetic.hpp"
#include "sim/model/round_driver.hpp"

#include <catch2/catch.hpp>

using namespace sortlast;
using namespace sortlast::sim;

namespace {
class ScriptedTransport final : public Transport {
public:
  ScriptedTransport(double start, double origin, double step)
      : now_(start), origin_(origin), step_(step) {}
  double clock() const override { return now_ += step_; }
  double origin() const override { return origin_; }
  double compute(double seconds) override {
    now_ += seconds;
    return seconds;
  }
  PhaseTimes exchange_headers(int, const Round& round, std::vector<PackedStage>& sent,
                              std::vector<std::unique_ptr<PackedStage>>& received) override {
    PhaseTimes p;
    p.begin = clock();
    sent.clear();
    received.clear();
    for (const Receive& rc : round.receives) {
      auto s = std::make_unique<PackedStage>();
      s->from = rc.from;
      s->payload_bytes = 100; // a data phase in every round that receives
      received.push_back(std::move(s));
    }
    p.start = clock();
    p.finish = clock();
    p.overhead = 0.25 * step_;
    return p;
  }
  bool exchange_payloads(int, const PayloadList&,
                         std::vector<std::unique_ptr<PackedStage>>& received,
                         PhaseTimes& p) override {
    if (received.empty()) return false;
    p.begin = clock();
    p.start = clock();
    p.finish = clock();
    return true;
  }

private:
  mutable double now_;
  double origin_, step_;
};
} // namespace

TEST_CASE(
    "round driver: intervals tile each processor's frame on a clock that moves between phases",
    "[driver]") {
  const Method method = method_by_name("BSLMBRC");
  const auto schedule = make_schedule(method.schedule, {40, 24, 8, rank_order(true)});
  const InProcessResult trace = run_schedule(method, *schedule, random_blob_scene(40, 24, 8, 5));
  CostModel costs;
  costs.copy_per_pixel = 1e-6;
  costs.over_per_pixel = 2e-6;
  for (const double start : {-3e-4, 0.0, 2e-3}) { // clock before, at, after the time zero
    CAPTURE(start);
    for (int r = 0; r < 8; ++r) {
      ReplayWork work(trace.processors[static_cast<std::size_t>(r)], r);
      ScriptedTransport tr(10.0 + start, 10.0, 1e-5 * (r + 1));
      ActorTimeline tl;
      run_rounds(r, *schedule, work, costs, tr, tl);
      REQUIRE(tl.stages.size() == static_cast<std::size_t>(schedule->rounds()));
      double at = 0, parts = 0;
      for (const StageTiming& s : tl.stages) {
        for (const Interval& i : s.intervals) {
          CHECK(i.begin == Approx(at).margin(1e-12));
          CHECK(i.end >= i.begin);
          at = i.end;
        }
        CHECK(s.cpy >= 0);
        CHECK(s.syn >= 0);
        CHECK(s.com >= 0);
        CHECK(s.cal >= 0);
        parts += s.cpy + s.syn + s.com + s.cal;
      }
      CHECK(at == Approx(tl.end).margin(1e-12));
      CHECK(parts == Approx(tl.end).epsilon(1e-12));
      CHECK(tl.stages.front().intervals.front().begin == 0.0);
    }
  }
}
