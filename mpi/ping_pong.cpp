#include "mpi/ping_pong.hpp"

#include "tools/store/atomic_file.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast::mpi {

namespace {
// Sizes from one cache line to 16 MiB (half a 1024^2 frame of 16-byte pixels is 8 MiB).
const std::vector<std::uint64_t> kSizes = {8,     64,     512,     4096,    16384,
                                           65536, 262144, 1048576, 4194304, 16777216};
// With cold buffers, each iteration sends from and receives into the next slot of a pool larger
// than the last-level cache; otherwise every iteration reuses one buffer, as OSU's osu_latency
// and osu_bw do (docs/validation.md compares the two).
constexpr std::uint64_t kPoolBytes = 256ull << 20;

constexpr std::uint64_t kControlBytes = 64; // the platform file's [mpi] control_bytes

int iterations_for(std::uint64_t bytes) {
  return bytes <= 65536 ? 400 : bytes <= 1048576 ? 100 : 20;
}
} // namespace

double charged_s(const PingPongResult& r, const PingPongPoint& p,
                 std::uint64_t eager_threshold_bytes) {
  if (p.bytes <= eager_threshold_bytes) return r.latency_s + double(p.bytes) / r.bandwidth_Bps;
  return 2 * r.latency_s + double(p.bytes + kControlBytes) / r.bandwidth_Bps;
}

PingPongResult ping_pong(MPI_Comm comm, std::uint64_t eager_threshold_bytes, bool cold_buffers) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (size < 2) throw std::runtime_error("--ping-pong needs at least 2 ranks (mpirun -np 2)");
  PingPongResult result;
  // every page written once, before any timing
  std::vector<char> pool(cold_buffers ? kPoolBytes : kSizes.back(), 1);
  for (std::uint64_t bytes : kSizes) {
    const int iters = iterations_for(bytes);
    const int count = static_cast<int>(bytes);
    const std::uint64_t slots = cold_buffers ? kPoolBytes / bytes : 1;
    std::vector<double> one_way;
    MPI_Barrier(comm);
    for (int i = -10; i < iters; ++i) { // ten warm-up round trips, not recorded
      char* buffer_data = pool.data() + (std::uint64_t(i + 10) % slots) * bytes;
      const double t0 = MPI_Wtime();
      if (rank == 0) {
        MPI_Send(buffer_data, count, MPI_CHAR, 1, 7, comm);
        MPI_Recv(buffer_data, count, MPI_CHAR, 1, 7, comm, MPI_STATUS_IGNORE);
      } else if (rank == 1) {
        MPI_Recv(buffer_data, count, MPI_CHAR, 0, 7, comm, MPI_STATUS_IGNORE);
        MPI_Send(buffer_data, count, MPI_CHAR, 0, 7, comm);
      }
      if (i >= 0 && rank == 0) one_way.push_back(0.5 * (MPI_Wtime() - t0));
    }
    if (rank != 0) continue;
    std::sort(one_way.begin(), one_way.end());
    result.points.push_back(
        {bytes, one_way[one_way.size() / 2], one_way.front(), one_way.back(), iters});
  }
  if (rank != 0) return result;
  // The simulator's charge for a message above the eager threshold (sim/model/system_model:
  // a clear-to-send of control_bytes back, then the data): t = 2 L + (s + control) / B. Fitted
  // on the sizes above the threshold only (the pixel messages; the headers below it are eager
  // and then charged L + s / B with this L), each row relative (divided by its time).
  std::vector<const PingPongPoint*> large;
  for (const PingPongPoint& p : result.points)
    if (p.bytes > eager_threshold_bytes) large.push_back(&p);
  if (large.size() < 2)
    throw std::runtime_error(
        fmt::format("ping-pong: fewer than two sizes above the eager threshold of {} bytes",
                    eager_threshold_bytes));
  Eigen::MatrixXd A(Eigen::Index(large.size()), 2);
  Eigen::VectorXd b(Eigen::Index(large.size()));
  for (std::size_t i = 0; i < large.size(); ++i) {
    A(Eigen::Index(i), 0) = 2.0 / large[i]->median_s;
    A(Eigen::Index(i), 1) = double(large[i]->bytes + kControlBytes) / large[i]->median_s;
    b(Eigen::Index(i)) = 1.0;
  }
  const Eigen::Vector2d x = A.colPivHouseholderQr().solve(b);
  if (!(x(0) > 0) || !(x(1) > 0))
    throw std::runtime_error(fmt::format(
        "ping-pong: the fit t = 2 L + s / B gave L = {:g} s, 1/B = {:g} s/B: not a network", x(0),
        x(1)));
  result.latency_s = x(0);
  result.bandwidth_Bps = 1.0 / x(1);
  double sum = 0;
  for (const PingPongPoint* p : large)
    sum += std::pow(charged_s(result, *p, eager_threshold_bytes) / p->median_s - 1.0, 2);
  result.rms_relative_residual = std::sqrt(sum / double(large.size()));
  return result;
}

void write_ping_pong_platform(const std::string& path, const PingPongResult& r,
                              std::uint64_t eager_threshold_bytes, const std::string& hosts,
                              const std::string& library, const std::string& command) {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  app::write_atomically(path, [&](std::ostream& os) {
    os << fmt::format(
        "# MEASURED by `{}` on {}\n# ranks on: {}\n# MPI: {}\n#\n"
        "# Blocking ping-pong between ranks 0 and 1, one way = half the round trip, median of the\n"
        "# iterations per size (ten warm-up round trips first). Fitted on the sizes above the "
        "eager\n"
        "# threshold (relative least squares) as the simulator charges them, with a clear-to-send\n"
        "# of control_bytes first: t = 2 latency + (s + 64) / bandwidth; RMS relative residual\n"
        "# {:.1f} %. Below the threshold it charges latency + s / bandwidth (eager): compare the\n"
        "# small sizes' \"charged\" with their measurement to see what that costs a header.\n",
        command, date, hosts, library, 100 * r.rms_relative_residual);
    for (const PingPongPoint& p : r.points)
      os << fmt::format("#   {:>8} B: {:9.2f} us median ({:.2f} - {:.2f}), charged {:9.2f} us, {} "
                        "iterations\n",
                        p.bytes, 1e6 * p.median_s, 1e6 * p.min_s, 1e6 * p.max_s,
                        1e6 * charged_s(r, p, eager_threshold_bytes), p.iterations);
    os << fmt::format(
        "# [mpi] overhead_s is 0: the measured latency already holds the per-message software\n"
        "# time; eager_threshold_bytes is the MPI library's (given to --eager-threshold).\n"
        "# Compute costs are not here: `sortlast run --costs` a `calibrate-host` file.\n\n"
        "[platform]\nname = \"mpi-measured\"\nmax_nodes = 4096\ncores_per_node = 1\n"
        "host_speed_flops = 1e9\n\n"
        "[network]\nbandwidth_Bps = {:.6e}\nlatency_s = {:.6e}\nbackbone = \"FATPIPE\"\n"
        "backbone_bandwidth_Bps = {:.6e}\nloopback_bandwidth_Bps = {:.6e}\n"
        "loopback_latency_s = {:.6e}\n\n"
        "[mpi]\noverhead_s = 0.0\neager_threshold_bytes = {}\ncontrol_bytes = 64\n",
        r.bandwidth_Bps, r.latency_s, r.bandwidth_Bps, r.bandwidth_Bps, r.latency_s,
        eager_threshold_bytes, kControlBytes);
  });
}

} // namespace sortlast::mpi
