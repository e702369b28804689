#include "sim/simgrid/activity_replay.hpp"

#include "sim/model/round_driver.hpp"
#include "sim/model/system_model.hpp"

#include <algorithm>
#include <deque>
#include <fmt/format.h>
#include <simgrid/s4u.hpp>
#include <stdexcept>
#include <unordered_map>

namespace sortlast::sim {

namespace sg4 = simgrid::s4u;

namespace {

class Replay;
struct Proc;
struct Link;

// What an activity's completion wakes: a processor whose CPU step ended, or a message.
struct Wake {
  Replay* replay = nullptr;
  Proc* proc = nullptr;
  Link* link = nullptr;
};

enum class Kind { Head, Data, Cts };

// One message on the network. It flows once `waits` posts have been made (the sender's; without
// a protocol the receiver's too).
struct Link {
  Kind kind = Kind::Head;
  int round = 0, from = 0, to = 0;
  std::uint64_t bytes = 0;
  std::uint64_t payload_bytes = 0;      // a header: the size of the payload it announces
  std::unique_ptr<PackedStage> message; // a header: the message it carries to its receiver
  int waits = 1;
  bool done = false;
  double start = 0, finish = 0;
  sg4::CommPtr comm;
  Wake wake;
};

// What a processor's CPU does when its current step ends.
enum class Then { Pack, HeadPost, HeadTrail, DataPost, CtsAnswer, DataTrail, Absorb };
enum class Stage { Idle, Head, Data, Other };

struct Proc {
  int rank = 0;
  sg4::Host* host = nullptr;
  HostNoise noise;
  WorkSource* work = nullptr;
  PackedRound mine; // this round's messages (sizes only once they are posted)
  ActorTimeline timeline;
  double mark = 0; // where the last round ended (engine clock)

  int k = 0;
  Round round;
  RoundReadings r;
  Stage stage = Stage::Idle;
  std::vector<Link*> phase_links; // the comms this processor waits for in the phase
  std::size_t outstanding = 0;    // of those, not done yet
  std::vector<Link*> posts;       // the phase's posts, in order
  std::size_t next_post = 0;
  bool posting = false; // the posts are not all made yet
  // clear-to-sends: how many are expected, answered, and those arrived (date, sender)
  std::size_t cts_expected = 0, cts_answered = 0;
  std::vector<std::pair<double, int>> cts_arrived;
  bool cpu_busy = false;
  Then then = Then::Pack;
  double step_began = 0; // when the CPU step in flight began
  sg4::ExecPtr exec;
  Wake wake;
  PhaseTimes* phase() { return stage == Stage::Head ? &r.head : &r.data_phase; }
};

class Replay {
public:
  Replay(const SimulationConfig& config, const Schedule& schedule,
         std::vector<std::unique_ptr<WorkSource>>& sources, std::uint64_t seed)
      : config_(config), schedule_(schedule), protocol_(config.platform.mpi),
        origin_(sg4::Engine::get_clock()), procs_(sources.size()) {
    for (std::size_t i = 0; i < procs_.size(); ++i) {
      Proc& p = procs_[i];
      p.rank = static_cast<int>(i);
      const int node = p.rank / config.processors_per_node;
      // by_name: get_all_hosts() sorts names as text, which would scramble ranks
      p.host = sg4::Host::by_name(node_host_name(config.platform, node));
      if (config.noise) p.noise = HostNoise(config.platform.noise, seed, node, p.rank);
      p.work = sources[i].get();
      p.wake = {this, &p, nullptr};
    }
  }

  void start() {
    for (Proc& p : procs_) {
      p.mark = std::max(clock(), origin_);
      begin_round(p);
    }
  }

  std::vector<ActorTimeline> timelines() {
    for (const Proc& p : procs_)
      if (p.stage != Stage::Idle || p.k <= schedule_.rounds())
        throw std::logic_error(
            fmt::format("activity replay: processor {} stopped in round {} (a message never came)",
                        p.rank, p.k));
    std::vector<ActorTimeline> out;
    for (Proc& p : procs_)
      out.push_back(std::move(p.timeline));
    return out;
  }

  static void completed(const sg4::Activity& a) {
    const Wake* w = a.get_data<Wake>();
    if (w == nullptr) return; // an actor's activity
    Replay& r = *w->replay;
    // the activities that completed before this one: the engine is done with them now (it still
    // is with this one until the callback returns), so they go, and their memory serves the
    // next ones instead of fresh pages (a page fault costs about 9 us on this VM)
    r.finished_.clear();
    if (w->link != nullptr) {
      r.finished_.push_back(w->link->comm);
      r.link_done(*w->link);
    } else {
      r.finished_.push_back(std::move(w->proc->exec));
      r.cpu_done(*w->proc);
    }
  }

private:
  static double clock() { return sg4::Engine::get_clock(); }
  bool rendezvous(std::uint64_t bytes) const { return !protocol_.ideal && !protocol_.eager(bytes); }

  Link& link(Kind kind, int k, int from, int to) {
    const auto n = static_cast<std::uint64_t>(procs_.size());
    const std::uint64_t key =
        ((static_cast<std::uint64_t>(k) * n + static_cast<std::uint64_t>(from)) * n +
         static_cast<std::uint64_t>(to)) *
            3 +
        static_cast<std::uint64_t>(kind);
    auto [it, fresh] = index_.try_emplace(key, nullptr);
    if (fresh) {
      Link& l = links_.emplace_back();
      l.kind = kind;
      l.round = k;
      l.from = from;
      l.to = to;
      // a clear-to-send, like every message once a protocol delivers eagerly, needs only its
      // sender's post; without a protocol a message also waits for its receiver's
      l.waits = (protocol_.ideal && kind != Kind::Cts) ? 2 : 1;
      l.wake = {this, nullptr, &l};
      it->second = &l;
    }
    return *it->second;
  }

  // One of the posts a message waits for has been made.
  void post(Link& l) {
    if (l.waits <= 0)
      throw std::logic_error(fmt::format(
          "activity engine: message {} -> {} of round {} posted twice", l.from, l.to, l.round));
    if (--l.waits > 0) return;
    l.comm = sg4::Comm::sendto_init(procs_[static_cast<std::size_t>(l.from)].host,
                                    procs_[static_cast<std::size_t>(l.to)].host);
    l.comm->set_payload_size(l.bytes);
    l.comm->set_data(&l.wake);
    l.comm->start();
  }

  // A CPU step of `seconds` (already stretched by the noise): an Exec on the processor's host,
  // or, when it takes no time, straight on (the actor does not execute either).
  void cpu(Proc& p, double seconds, Then then) {
    p.then = then;
    if (seconds > 0) {
      p.cpu_busy = true;
      p.exec = sg4::Exec::init();
      // the host's own speed: a cost's seconds are charged as they are (an XML platform's
      // hosts may differ; the calibration's costs already are this machine's)
      p.exec->set_flops_amount(seconds * charged_speed(config_.platform, p.host));
      p.exec->set_host(p.host);
      p.exec->set_data(&p.wake);
      p.exec->start();
      return;
    }
    cpu_done(p);
  }
  // compute(seconds) of the actor: the span a computation starting now takes.
  double span(Proc& p, double seconds, double at) {
    return seconds > 0 ? p.noise.compute_span(at - origin_, seconds) : 0.0;
  }
  // post_overhead() of the actor: the message jitter (waiting), then the CPU overhead (counted
  // in the phase's overhead); returns the whole duration.
  double post_duration(Proc& p, double at) {
    const double delay = p.noise.message_delay();
    const double o = span(p, protocol_.overhead_s, at + delay);
    p.phase()->overhead += o;
    return delay + o;
  }

  void begin_round(Proc& p) {
    ++p.k;
    if (p.k > schedule_.rounds()) {
      p.timeline.end = p.mark - origin_;
      p.stage = Stage::Idle;
      return;
    }
    p.round = schedule_.round(p.rank, p.k);
    p.r = RoundReadings{};
    p.r.begin = p.mark;
    p.stage = Stage::Other;
    p.cts_arrived.clear(); // (a round's come only once its headers have gone)
    // the work, then its modelled cost (the kernels take no simulated time)
    p.mine = p.work->pack(p.k);
    check_sends(p.rank, p.k, p.round, p.mine);
    cpu(p, span(p, config_.costs.pack_seconds(p.mine.counters), clock()), Then::Pack);
  }

  void begin_phase(Proc& p, Stage s) {
    p.stage = s;
    p.phase()->begin = clock();
    p.outstanding = 0;
    for (const Link* l : p.phase_links)
      p.outstanding += l->done ? 0 : 1;
    p.next_post = 0;
    p.posting = true;
    next_post(p);
  }

  void begin_head(Proc& p) {
    p.phase_links.clear();
    p.posts.clear();
    for (PackedStage& s : p.mine.messages) {
      p.r.bytes_sent += s.header_bytes + s.payload_bytes;
      Link& l = link(Kind::Head, p.k, p.rank, s.to);
      if (l.message)
        throw std::logic_error(
            fmt::format("processor {} round {}: two messages to {}", p.rank, p.k, s.to));
      l.bytes = s.header_bytes;
      l.payload_bytes = s.payload_bytes;
      // each message travels with its header and belongs to the receiver from then on
      l.message = std::make_unique<PackedStage>(std::move(s));
      p.posts.push_back(&l);
      p.phase_links.push_back(&l);
    }
    for (const Receive& rc : p.round.receives)
      p.phase_links.push_back(&link(Kind::Head, p.k, rc.from, p.rank));
    begin_phase(p, Stage::Head);
  }

  // The received headers, in the schedule's receive order (as the round driver orders them).
  std::vector<Link*> headers_in(Proc& p) {
    std::vector<Link*> in;
    in.reserve(p.round.receives.size());
    for (const Receive& rc : p.round.receives)
      in.push_back(&link(Kind::Head, p.k, rc.from, p.rank));
    return in;
  }

  void begin_data(Proc& p) {
    p.phase_links.clear();
    p.posts.clear();
    p.cts_expected = p.cts_answered = 0;  // (clear-to-sends may have arrived already)
    for (const Send& s : p.round.sends) { // the round's send order, as packed
      const std::uint64_t payload = link(Kind::Head, p.k, p.rank, s.to).payload_bytes;
      if (payload == 0) continue;
      Link& l = link(Kind::Data, p.k, p.rank, s.to);
      l.bytes = payload;
      p.phase_links.push_back(&l);
      if (rendezvous(payload))
        ++p.cts_expected; // leaves once its clear-to-send is answered
      else
        p.posts.push_back(&l);
    }
    for (const Link* h : headers_in(p)) {
      if (h->payload_bytes == 0) continue;
      if (rendezvous(h->payload_bytes)) {
        Link& cts = link(Kind::Cts, p.k, p.rank, h->from);
        cts.bytes = protocol_.control_bytes;
        p.posts.push_back(&cts);
        p.phase_links.push_back(&cts);
      }
      p.phase_links.push_back(&link(Kind::Data, p.k, h->from, p.rank));
    }
    if (p.phase_links.empty()) { // nothing to exchange: no data phase
      absorb(p);
      return;
    }
    p.r.data = true;
    begin_phase(p, Stage::Data);
  }

  // The next post of the phase, or, when all are made, the receives (without a protocol a
  // message waits for them) and what follows.
  void next_post(Proc& p) {
    if (p.next_post < p.posts.size()) {
      cpu(p, post_duration(p, clock()), p.stage == Stage::Head ? Then::HeadPost : Then::DataPost);
      return;
    }
    p.posting = false;
    if (protocol_.ideal)
      for (Link* l : p.phase_links)
        if (l->to == p.rank && l->kind != Kind::Cts) post(*l);
    if (p.stage == Stage::Data) answer_cts(p);
    phase_check(p);
  }

  // Answers the earliest clear-to-send that has arrived (ties: the lowest sender), as the actor
  // does when its wait_any returns: the CPU receives it, then posts the data.
  void answer_cts(Proc& p) {
    // before the data phase's posts are made, they wait (the actor is not in its loop yet)
    if (p.stage != Stage::Data || p.cpu_busy || p.posting || p.cts_arrived.empty() ||
        p.cts_answered == p.cts_expected)
      return;
    const double now = clock();
    p.step_began = now;
    const double receive = span(p, protocol_.overhead_s, now);
    p.r.data_phase.overhead += receive;
    cpu(p, receive + post_duration(p, now + receive), Then::CtsAnswer);
  }

  void cts_answered(Proc& p) {
    auto best = p.cts_arrived.end();
    for (auto it = p.cts_arrived.begin(); it != p.cts_arrived.end(); ++it)
      if (it->first <= p.step_began && (best == p.cts_arrived.end() || *it < *best)) best = it;
    if (best == p.cts_arrived.end())
      throw std::logic_error("activity replay: a clear-to-send answered before it arrived");
    const int peer = best->second;
    p.cts_arrived.erase(best);
    ++p.cts_answered;
    post(link(Kind::Data, p.k, p.rank, peer));
    answer_cts(p);
  }

  // The phase ends when its posts are made, its clear-to-sends answered and its comms done: then
  // the CPU receives what came (the protocol's overhead per message).
  void phase_check(Proc& p) {
    if (p.stage != Stage::Head && p.stage != Stage::Data) return;
    if (p.posting || p.cpu_busy || p.outstanding > 0) return;
    if (p.stage == Stage::Data && p.cts_answered < p.cts_expected) return;
    PhaseTimes& t = *p.phase();
    t.start = t.finish = t.begin;
    for (const Link* l : p.phase_links) {
      t.start = std::max(t.start, l->start);
      t.finish = std::max(t.finish, l->finish);
    }
    const bool head = p.stage == Stage::Head;
    std::size_t received = 0;
    if (head)
      received = p.round.receives.size();
    else
      for (const Link* l : p.phase_links)
        received += (l->kind == Kind::Data && l->to == p.rank) ? 1 : 0;
    const double o = span(p, protocol_.overhead_s * double(received), clock());
    t.overhead += o;
    p.stage = Stage::Other;
    cpu(p, o, head ? Then::HeadTrail : Then::DataTrail);
  }

  // The composite, in the schedule's receive order; the messages are done with after it.
  void absorb(Proc& p) {
    p.stage = Stage::Other;
    const std::vector<Link*> in = headers_in(p);
    std::vector<const PackedStage*> ordered;
    ordered.reserve(in.size());
    for (const Link* l : in)
      ordered.push_back(l->message.get());
    const WorkCounters done = p.work->absorb(p.k, ordered);
    for (Link* l : in)
      l->message.reset();
    cpu(p, span(p, config_.costs.absorb_seconds(done), clock()), Then::Absorb);
  }

  void cpu_done(Proc& p) {
    p.cpu_busy = false;
    switch (p.then) {
    case Then::Pack:
      p.r.after_pack = clock();
      begin_head(p);
      return;
    case Then::HeadPost:
    case Then::DataPost:
      post(*p.posts[p.next_post++]);
      next_post(p);
      return;
    case Then::CtsAnswer:
      cts_answered(p);
      phase_check(p);
      return;
    case Then::HeadTrail:
      p.r.after_head = clock();
      begin_data(p);
      return;
    case Then::DataTrail:
      p.r.after_data = clock();
      absorb(p);
      return;
    case Then::Absorb:
      p.r.after_absorb = clock();
      p.timeline.stages.push_back(round_timing(p.r, origin_, p.k == 1, p.mark));
      begin_round(p);
      return;
    }
  }

  void link_done(Link& l) {
    l.done = true;
    l.start = l.comm->get_start_time();
    l.finish = l.comm->get_finish_time();
    l.comm = nullptr; // (held in finished_ until the engine is done with it)
    // the processors whose phase waits for it
    for (const int who : {l.from, l.to}) {
      Proc& p = procs_[static_cast<std::size_t>(who)];
      if (l.kind == Kind::Cts && who == l.to) { // the data's sender: a clear-to-send arrived
        p.cts_arrived.emplace_back(clock(), l.from);
        answer_cts(p);
        continue;
      }
      const Stage s = l.kind == Kind::Head ? Stage::Head : Stage::Data;
      if (p.k != l.round || p.stage != s) continue; // counted when that phase begins
      --p.outstanding;
      phase_check(p);
    }
  }

  const SimulationConfig& config_;
  const Schedule& schedule_;
  const ProtocolSpec& protocol_;
  double origin_;
  std::vector<Proc> procs_;
  std::deque<Link> links_; // stable addresses: activities point at their wakes
  std::unordered_map<std::uint64_t, Link*> index_;
  // activities that have completed, held until the next completion: the last reference must
  // not go while the engine is still completing it (from inside its own callback)
  std::vector<sg4::ActivityPtr> finished_;
};

} // namespace

std::vector<ActorTimeline> run_activities(const SimulationConfig& config, const Schedule& schedule,
                                          std::vector<std::unique_ptr<WorkSource>>& sources,
                                          std::uint64_t seed) {
  static const bool connected = [] {
    sg4::Activity::on_completion_cb(&Replay::completed);
    return true;
  }();
  (void)connected;
  Replay replay(config, schedule, sources, seed);
  replay.start();
  sg4::Engine::get_instance()->run();
  return replay.timelines();
}

} // namespace sortlast::sim
