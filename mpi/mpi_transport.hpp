#pragma once
// The round driver's transport on a real machine: one MPI rank per processor, nonblocking
// point-to-point messages (MPI_Isend / MPI_Irecv / MPI_Waitall), time read with MPI_Wtime. The
// messages are the wire format's bytes (wire.hpp): exactly the header and payload sizes the
// simulator charges. Compute is not charged: the kernels take their real time.
//
// The study's T_syn is "waiting for the partner to be ready": a phase's transfers cannot start
// before every partner has posted. Each rank records when it posted each phase; after the frame
// (outside the timed region) the ranks share those times and every phase is split at the
// latest partner post (split_at_partner_posts). During the frame a phase counts as transfer.
#include "compositing/method.hpp"
#include "sim/model/timeline.hpp"
#include "sim/model/transport.hpp"

#include <mpi.h>
#include <vector>

namespace sortlast::mpi {

// Offset to add to this rank's MPI_Wtime to read rank 0's clock (Cristian's algorithm: the
// best of several round trips). Collective over `comm`.
double clock_offset_to_rank0(MPI_Comm comm);

// When a rank posted one exchange phase, and with whom it exchanged.
struct PhasePost {
  int round = 0;
  int phase = 0;     // 0: headers, 1: data
  double posted = 0; // on the common clock
  std::vector<int> partners;
};

class MpiTransport final : public sim::Transport {
public:
  // `flops_per_s` > 0: compute is charged to the MPI runtime as that many flops per modelled
  // second (SMPI, where MPI_Wtime is simulated time); 0: a real machine, the work has taken its
  // real time and nothing is charged.
  MpiTransport(MPI_Comm comm, const Method& method, double offset, double origin,
               double flops_per_s = 0)
      : comm_(comm), method_(method), offset_(offset), origin_(origin), flops_(flops_per_s) {}

  double clock() const override { return MPI_Wtime() + offset_; }
  double origin() const override { return origin_; }
  double compute(double seconds) override;
  sim::PhaseTimes
  exchange_headers(int k, const Round& round, std::vector<sim::PackedStage>& sent,
                   std::vector<std::unique_ptr<sim::PackedStage>>& received) override;
  bool exchange_payloads(int k, const sim::PayloadList& sent,
                         std::vector<std::unique_ptr<sim::PackedStage>>& received,
                         sim::PhaseTimes& times) override;

  const std::vector<PhasePost>& posts() const { return posts_; }
  // Bytes this rank handed to MPI_Isend (headers and payloads): must equal the counted bytes.
  std::uint64_t bytes_sent() const { return bytes_sent_; }

private:
  MPI_Comm comm_;
  Method method_;
  double offset_, origin_, flops_;
  int rank_ = -1;
  // the round in flight: what this rank sent (kept until its payloads have gone) and the
  // headers it received, decoded, waiting for their payloads
  std::vector<sim::PackedStage> outgoing_;
  std::vector<std::vector<std::uint8_t>> out_headers_;
  std::vector<std::unique_ptr<Message>> incoming_;
  std::vector<PhasePost> posts_;
  std::uint64_t bytes_sent_ = 0;
};

// After the frame: shares every rank's phase posts (collective) and splits each phase of
// `timeline` into waiting (until the latest partner had posted) and transfer.
void split_at_partner_posts(MPI_Comm comm, const std::vector<PhasePost>& mine,
                            sim::ActorTimeline& timeline, double origin);

} // namespace sortlast::mpi
