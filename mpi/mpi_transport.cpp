#include "mpi/mpi_transport.hpp"

#include "compositing/wire.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <fmt/format.h>
#include <map>
#include <stdexcept>
#ifdef SORTLAST_SMPI
#include <smpi/smpi.h>
#endif

namespace sortlast::mpi {

namespace {
// Tags: two per round (headers, data), so no message of one phase matches another's receive.
int tag(int round, int phase) {
  return 2 * round + phase;
}

int count_of(std::uint64_t bytes) {
  if (bytes > static_cast<std::uint64_t>(INT_MAX))
    throw std::length_error(fmt::format("a message of {} bytes: MPI counts are int", bytes));
  return static_cast<int>(bytes);
}

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(fmt::format("{} failed (MPI error {})", what, rc));
}

// The largest header a receive can bring (wire.hpp): the fixed part plus the geometry, at most a
// span per row of the region for an MBR.
std::size_t header_capacity(const Region& region, RectMode mode) {
  constexpr std::size_t i32 = sizeof(std::int32_t);
  switch (mode) {
  case RectMode::None:
    return kMessageFixedHeaderBytes;
  case RectMode::Single:
    return kMessageFixedHeaderBytes + 4 * i32;
  case RectMode::Multiple:
    break;
  }
  return kMessageFixedHeaderBytes + 2 * i32 +
         static_cast<std::size_t>(std::max(0, region.rows)) * 2 * i32;
}
} // namespace

double clock_offset_to_rank0(MPI_Comm comm) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // the largest tag MPI guarantees (MPI_TAG_UB >= 32767); rounds use 2k and 2k + 1, far below
  constexpr int kTrips = 16, kTag = 32767;
  double offset = 0;
  for (int r = 1; r < size; ++r) {
    if (rank == 0) {
      double best_rtt = 1e300, best = 0;
      for (int i = 0; i < kTrips; ++i) {
        const double t0 = MPI_Wtime();
        double theirs = 0;
        MPI_Send(&t0, 1, MPI_DOUBLE, r, kTag, comm);
        MPI_Recv(&theirs, 1, MPI_DOUBLE, r, kTag, comm, MPI_STATUS_IGNORE);
        const double t1 = MPI_Wtime();
        if (t1 - t0 < best_rtt) {
          best_rtt = t1 - t0;
          best = 0.5 * (t0 + t1) - theirs; // rank 0's clock minus rank r's, mid-trip
        }
      }
      MPI_Send(&best, 1, MPI_DOUBLE, r, kTag, comm);
    } else if (rank == r) {
      for (int i = 0; i < kTrips; ++i) {
        double t0 = 0;
        MPI_Recv(&t0, 1, MPI_DOUBLE, 0, kTag, comm, MPI_STATUS_IGNORE);
        const double now = MPI_Wtime();
        MPI_Send(&now, 1, MPI_DOUBLE, 0, kTag, comm);
      }
      MPI_Recv(&offset, 1, MPI_DOUBLE, 0, kTag, comm, MPI_STATUS_IGNORE);
    }
  }
  return offset;
}

double MpiTransport::compute(double seconds) {
  if (flops_ <= 0 || seconds <= 0) return 0;
#ifdef SORTLAST_SMPI
  const double t0 = clock();
  smpi_execute_flops(seconds * flops_);
  return clock() - t0;
#else
  throw std::logic_error("compute is charged only in the SMPI build");
#endif
}

sim::PhaseTimes
MpiTransport::exchange_headers(int k, const Round& round, std::vector<sim::PackedStage>& sent,
                               std::vector<std::unique_ptr<sim::PackedStage>>& received) {
  if (rank_ < 0) MPI_Comm_rank(comm_, &rank_);
  if (sent.size() != round.sends.size())
    throw std::logic_error(fmt::format("rank {} round {}: {} messages for {} sends", rank_, k,
                                       sent.size(), round.sends.size()));
  outgoing_ = std::move(sent);
  sent.clear();
  out_headers_.assign(outgoing_.size(), {});
  for (std::size_t i = 0; i < outgoing_.size(); ++i)
    out_headers_[i] = encode_header(*outgoing_[i].message, round.sends[i].region, method_);
  std::vector<std::vector<std::uint8_t>> in(round.receives.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    in[i].resize(header_capacity(round.receives[i].region, method_.rect));

  sim::PhaseTimes p;
  p.begin = clock();
  std::vector<MPI_Request> requests;
  requests.reserve(in.size() + outgoing_.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    requests.emplace_back();
    check(MPI_Irecv(in[i].data(), count_of(in[i].size()), MPI_BYTE, round.receives[i].from,
                    tag(k, 0), comm_, &requests.back()),
          "MPI_Irecv");
  }
  for (std::size_t i = 0; i < outgoing_.size(); ++i) {
    requests.emplace_back();
    check(MPI_Isend(out_headers_[i].data(), count_of(out_headers_[i].size()), MPI_BYTE,
                    outgoing_[i].to, tag(k, 0), comm_, &requests.back()),
          "MPI_Isend");
    bytes_sent_ += out_headers_[i].size();
  }
  std::vector<MPI_Status> status(requests.size());
  check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), status.data()),
        "MPI_Waitall");
  p.start = p.begin;
  p.finish = clock();

  PhasePost post{k, 0, p.begin, {}};
  received.clear();
  incoming_.clear();
  for (std::size_t i = 0; i < in.size(); ++i) {
    int bytes = 0;
    MPI_Get_count(&status[i], MPI_BYTE, &bytes);
    const Receive& rc = round.receives[i];
    try {
      incoming_.push_back(std::make_unique<Message>(
          decode_header(in[i].data(), static_cast<std::size_t>(bytes), rc.region, method_)));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(
          fmt::format("rank {} round {}: from rank {}: {}", rank_, k, rc.from, e.what()));
    }
    auto s = std::make_unique<sim::PackedStage>();
    s->from = rc.from;
    s->to = rank_;
    s->header_bytes = incoming_.back()->header_bytes;
    s->payload_bytes = incoming_.back()->payload_bytes;
    received.push_back(std::move(s));
    post.partners.push_back(rc.from);
  }
  for (const Send& s : round.sends)
    post.partners.push_back(s.to);
  posts_.push_back(std::move(post));
  return p;
}

bool MpiTransport::exchange_payloads(int k, const sim::PayloadList& sent,
                                     std::vector<std::unique_ptr<sim::PackedStage>>& received,
                                     sim::PhaseTimes& p) {
  if (sent.size() != outgoing_.size() || received.size() != incoming_.size())
    throw std::logic_error(
        fmt::format("rank {} round {}: payloads do not match the headers", rank_, k));
  std::vector<std::vector<std::uint8_t>> scratch(outgoing_.size()), in(received.size());
  std::vector<MPI_Request> requests;
  PhasePost post{k, 1, 0, {}};
  p = sim::PhaseTimes{};
  p.begin = clock();
  post.posted = p.begin;
  std::vector<std::size_t> request_of(received.size(), SIZE_MAX); // receive i's request
  for (std::size_t i = 0; i < received.size(); ++i) {
    if (received[i]->payload_bytes == 0) continue;
    const int count = count_of(received[i]->payload_bytes); // before allocating what it says
    in[i].resize(static_cast<std::size_t>(count));
    request_of[i] = requests.size();
    requests.emplace_back();
    check(MPI_Irecv(in[i].data(), count, MPI_BYTE, received[i]->from, tag(k, 1), comm_,
                    &requests.back()),
          "MPI_Irecv");
    post.partners.push_back(received[i]->from);
  }
  for (std::size_t i = 0; i < outgoing_.size(); ++i) {
    if (sent[i].second == 0) continue;
    const PayloadView v = payload_bytes(*outgoing_[i].message, method_, scratch[i]);
    requests.emplace_back();
    check(MPI_Isend(v.bytes, count_of(v.size), MPI_BYTE, sent[i].first, tag(k, 1), comm_,
                    &requests.back()),
          "MPI_Isend");
    bytes_sent_ += v.size;
    post.partners.push_back(sent[i].first);
  }
  std::vector<MPI_Status> status(requests.size());
  if (!requests.empty())
    check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), status.data()),
          "MPI_Waitall");
  p.start = p.begin;
  p.finish = clock();
  // every received message is complete now (empty payloads too): hand them to the driver
  for (std::size_t i = 0; i < received.size(); ++i) {
    int got = 0; // what arrived, which a short message makes less than announced
    if (request_of[i] != SIZE_MAX) MPI_Get_count(&status[request_of[i]], MPI_BYTE, &got);
    try {
      decode_payload(in[i].data(), static_cast<std::size_t>(got), method_, *incoming_[i]);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(
          fmt::format("rank {} round {}: from rank {}: {}", rank_, k, received[i]->from, e.what()));
    }
    received[i]->message = std::move(incoming_[i]);
  }
  incoming_.clear();
  outgoing_.clear();
  if (requests.empty()) return false;
  posts_.push_back(std::move(post));
  return true;
}

void split_at_partner_posts(MPI_Comm comm, const std::vector<PhasePost>& mine,
                            sim::ActorTimeline& timeline, double origin) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  // every rank's (round, phase, posted) triples
  std::vector<double> flat;
  for (const PhasePost& p : mine)
    flat.insert(flat.end(), {double(p.round), double(p.phase), p.posted});
  int count = static_cast<int>(flat.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size));
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    displs[static_cast<std::size_t>(r)] = total;
    total += counts[static_cast<std::size_t>(r)];
  }
  std::vector<double> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(flat.data(), count, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, comm);
  std::map<std::tuple<int, int, int>, double> posted; // (rank, round, phase) -> time
  for (int r = 0; r < size; ++r)
    for (int i = displs[static_cast<std::size_t>(r)];
         i < displs[static_cast<std::size_t>(r)] + counts[static_cast<std::size_t>(r)]; i += 3)
      posted[{r, int(all[static_cast<std::size_t>(i)]),
              int(all[static_cast<std::size_t>(i) + 1])}] = all[static_cast<std::size_t>(i) + 2];

  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  for (const PhasePost& p : mine) {
    sim::StageTiming& t = timeline.stages.at(static_cast<std::size_t>(p.round - 1));
    // intervals: copy, (wait, transfer) of the headers, (wait, transfer) of the data, composite
    // (round 1 may open with a wait: the rank started after the common time zero)
    std::size_t copy = 0;
    while (copy < t.intervals.size() && t.intervals[copy].phase != sim::Phase::Copy)
      ++copy;
    const std::size_t w = copy + 1 + 2 * static_cast<std::size_t>(p.phase);
    if (w + 1 >= t.intervals.size() || t.intervals[w].phase != sim::Phase::Wait)
      throw std::logic_error(
          fmt::format("rank {} round {}: no phase {} in the timeline", rank, p.round, p.phase));
    double ready = p.posted;
    for (const int q : p.partners) {
      const auto it = posted.find({q, p.round, p.phase});
      if (it != posted.end()) ready = std::max(ready, it->second);
    }
    sim::Interval& wait = t.intervals[w];
    sim::Interval& transfer = t.intervals[w + 1];
    const double split = std::clamp(ready - origin, wait.begin, transfer.end);
    wait.end = split;
    transfer.begin = split;
  }
  // the parts from the intervals, so they stay >= 0 and tile each round exactly
  for (sim::StageTiming& t : timeline.stages) {
    t.syn = t.com = 0;
    for (const sim::Interval& i : t.intervals) {
      if (i.phase == sim::Phase::Wait) t.syn += i.end - i.begin;
      if (i.phase == sim::Phase::Transfer) t.com += i.end - i.begin;
    }
  }
}

} // namespace sortlast::mpi
