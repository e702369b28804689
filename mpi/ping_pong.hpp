#pragma once
// `sortlast-mpi --ping-pong FILE`: MPI point-to-point latency and bandwidth between ranks 0 and
// 1, measured (blocking ping-pong, half the round trip), fitted as the simulator charges a
// message, and written as a platform file that `sortlast run --platform FILE`
// models: the network a prediction of sortlast-mpi's run on these ranks charges, with nothing
// fitted to a compositing run (docs/validation.md).
#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sortlast::mpi {

struct PingPongPoint {
  std::uint64_t bytes = 0;
  double median_s = 0, min_s = 0, max_s = 0; // one way (half the round trip)
  int iterations = 0;
};

struct PingPongResult {
  std::vector<PingPongPoint> points;
  double latency_s = 0, bandwidth_Bps = 0, rms_relative_residual = 0;
};

// Collective over `comm` (at least 2 ranks; the rest wait). The result is rank 0's. The fit
// uses the sizes above `eager_threshold_bytes` (ping_pong.cpp says why).
// `cold_buffers`: every iteration on other memory (a 256 MiB pool) instead of one buffer.
PingPongResult ping_pong(MPI_Comm comm, std::uint64_t eager_threshold_bytes, bool cold_buffers);
// What the simulator charges one message of p's size with the fitted network.
double charged_s(const PingPongResult& r, const PingPongPoint& p,
                 std::uint64_t eager_threshold_bytes);

// The platform file (rank 0 only): [network] from the fit; [mpi] eager_threshold_bytes as given
// (the MPI library's, e.g. Open MPI's btl_vader_eager_limit), overhead_s 0 (the measured latency
// holds the per-message software time), `hosts` the processor names the ranks ran on.
void write_ping_pong_platform(const std::string& path, const PingPongResult& r,
                              std::uint64_t eager_threshold_bytes, const std::string& hosts,
                              const std::string& library, const std::string& command);

} // namespace sortlast::mpi
