// build/sortlast-mpi: the study's methods on real MPI ranks (one rank per processor, n = the
// number of ranks). Each case is a (method, view) of the scenario; the results file has the
// schema of `sortlast run`'s, with "platform": "mpi".
//
//   mpirun -np 8 build/sortlast-mpi scenarios/ci-mpi.toml --out results/ci-mpi-8.json
//
// Exit codes as sortlast's: 0 done, 1 a bad file or a failed check, 2 misuse.
#include "mpi/mpi_case.hpp"
#include "mpi/mpi_transport.hpp"
#include "mpi/ping_pong.hpp"
#include "tools/store/atomic_file.hpp"
#include "tools/store/code_version.hpp"
#include "tools/study/case_setup.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <mpi.h>
#include <optional>
#include <set>
#if defined(__GLIBC__) && !defined(SORTLAST_SMPI)
#include <malloc.h>
#endif

using namespace sortlast;

namespace {
struct Options {
  std::string scenario, out, cache_dir = app::default_cache_directory();
  std::vector<std::string> methods; // empty: the scenario's
  int views = 0;                    // 0: the scenario's
  int warmup = 0;                   // untimed frames of each case before the measured one
  bool check_trace = false, quiet = false;
  std::string ping_pong;                // --ping-pong FILE: measure the network instead
  std::uint64_t eager_threshold = 4096; // written into that file's [mpi]
  bool cold_buffers = false;            // --ping-pong over a pool larger than the caches
};

nlohmann::json machine(MPI_Comm comm) {
  int rank = 0, size = 1, len = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  MPI_Get_processor_name(name, &len);
  std::vector<char> names(rank == 0 ? static_cast<std::size_t>(size) * MPI_MAX_PROCESSOR_NAME : 0);
  MPI_Gather(name, MPI_MAX_PROCESSOR_NAME, MPI_CHAR, names.data(), MPI_MAX_PROCESSOR_NAME, MPI_CHAR,
             0, comm);
  char library[MPI_MAX_LIBRARY_VERSION_STRING] = {};
  MPI_Get_library_version(library, &len);
  std::string lib(library, static_cast<std::size_t>(std::max(0, len)));
  while (!lib.empty() && (lib.back() == '\n' || lib.back() == '\0'))
    lib.pop_back();
  nlohmann::json hosts = nlohmann::json::array();
  for (int r = 0; r < size && rank == 0; ++r)
    hosts.push_back(
        std::string(names.data() + static_cast<std::size_t>(r) * MPI_MAX_PROCESSOR_NAME));
  return {
      {"platform", "mpi"},
      {"model", "measured"},
      {"ranks", size},
      {"hosts", hosts},
      {"mpi_library", lib},
      {"clock", fmt::format("MPI_Wtime (tick {:g} s), offsets to rank 0 estimated", MPI_Wtick())}};
}

// --check-trace: what MPI sent against what the kernels counted, T_all the same on every rank
// (their parts tile the frame), and the work trace against the simulator's; `mismatches` gets
// one line per failure, named by `where`.
void check_trace(const mpi::MpiCase& run, const std::string& where,
                 std::vector<std::string>& mismatches) {
  const app::CaseDocument& doc = run.doc;
  if (run.wire_bytes_sent_total != doc.bytes_counted_total)
    mismatches.push_back(fmt::format("{}: {} bytes went to MPI, {} counted", where,
                                     run.wire_bytes_sent_total, doc.bytes_counted_total));
  double lo = 1e300, hi = -1e300;
  for (const app::BreakdownMs& p : doc.per_proc) {
    lo = std::min(lo, p.all());
    hi = std::max(hi, p.all());
  }
  if (hi - lo > 1e-9 * std::max(1.0, hi))
    mismatches.push_back(fmt::format("{}: T_all from {} to {} ms across ranks", where, lo, hi));
  if (run.trace_matches_simulator != true)
    mismatches.push_back(fmt::format(
        "{}: {}", where,
        !run.trace_matches_simulator
            ? std::string("no simulator trace in the cache (run `sortlast run` on the scenario "
                          "first)")
        : run.trace_mismatch.empty() ? std::string("differs")
                                     : run.trace_mismatch));
}

// --ping-pong FILE: the network between ranks 0 and 1 as a platform file (ping_pong.hpp).
int run_ping_pong(const Options& o, int argc, char** argv) {
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const nlohmann::json m = machine(comm);
  const mpi::PingPongResult r = mpi::ping_pong(comm, o.eager_threshold, o.cold_buffers);
  if (rank != 0) return 0;
  std::string command = "sortlast-mpi";
  for (int i = 1; i < argc; ++i)
    command += std::string(" ") + argv[i];
  std::string hosts;
  for (const auto& h : m["hosts"])
    hosts += (hosts.empty() ? "" : ", ") + h.get<std::string>();
  mpi::write_ping_pong_platform(o.ping_pong, r, o.eager_threshold, hosts,
                                m["mpi_library"].get<std::string>(), command);
  if (!o.quiet) {
    for (const mpi::PingPongPoint& p : r.points)
      fmt::print("{:>8} B  {:9.2f} us one way (median of {}), charged {:9.2f} us\n", p.bytes,
                 1e6 * p.median_s, p.iterations, 1e6 * mpi::charged_s(r, p, o.eager_threshold));
    fmt::print("latency {:.2f} us, bandwidth {:.1f} MB/s (RMS relative residual {:.1f} %), "
               "platform in {}\n",
               1e6 * r.latency_s, 1e-6 * r.bandwidth_Bps, 100 * r.rms_relative_residual,
               o.ping_pong);
  }
  return 0;
}

int run(const Options& o) {
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const auto t0 = std::chrono::steady_clock::now();
  const app::Scenario sc = app::load_scenario(o.scenario);
  app::SceneRenderer renderer(sc.scene, app::CacheOptions{true, o.cache_dir});
  const std::vector<std::string>& methods = o.methods.empty() ? sc.run.methods : o.methods;
  const int views = o.views > 0 ? std::min(o.views, sc.scene.sweep.views) : sc.scene.sweep.views;
  mpi::MpiCaseOptions options;
  options.cache.directory = o.cache_dir;
  options.clock_offset = mpi::clock_offset_to_rank0(comm);
#ifdef SORTLAST_SMPI
  // simulated: the work is charged with the scenario machine's cost model, as the S4U
  // simulator charges it (smpirun's host benchmarking is off: tools/smpi-crosscheck.sh)
  const app::MachineSpec charged = app::resolve_machine(sc, {});
  options.costs = charged.calibration.costs;
  options.host_flops = charged.platform.host_speed_flops;
#endif

  nlohmann::json results;
  if (rank == 0) {
    results["scenario"] = std::filesystem::absolute(sc.path).lexically_normal().string();
    results["code_version"] = app::code_version();
  }
  const nlohmann::json m = machine(comm);
  if (rank == 0) results["machine"] = m;
  app::MachineSpec spec_machine; // what the aggregates name: this machine, measured
  spec_machine.platform.name = "mpi";
  spec_machine.model = "measured";
  std::vector<std::string> mismatches;
  results["cases"] = nlohmann::json::array();
  for (const std::string& name : methods) {
    std::vector<app::CaseDocument> docs;
    nlohmann::json per_view = nlohmann::json::array();
    for (int v = 0; v < views; ++v) {
      const app::CaseSpec spec{name, size, v};
      // untimed frames first: a process's first frames fault in fresh heap pages and MPI's
      // first large messages set up their single-copy path, which no later frame pays
      for (int w = 0; w < o.warmup; ++w)
        mpi::run_mpi_case(comm, sc, renderer, spec, options);
      std::optional<mpi::MpiCase> run = mpi::run_mpi_case(comm, sc, renderer, spec, options);
      if (!run) continue; // not rank 0
      if (o.check_trace)
        check_trace(*run, fmt::format("{} n = {} view {}", name, size, v), mismatches);
      per_view.push_back(mpi::to_json(*run));
      docs.push_back(std::move(run->doc)); // after its JSON form: not read again
    }
    if (rank != 0) continue;
    const app::CaseResult aggregate = app::aggregate_case(sc, spec_machine, docs);
    nlohmann::json c = app::to_json(aggregate);
    c["per_view"] = per_view;
    results["cases"].push_back(std::move(c));
    if (!o.quiet) {
      const app::BreakdownMs& b = aggregate.breakdown_ms;
      fmt::print(
          "{:<22} {:>4} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.2f}  error {:.2g}\n",
          name, size, b[0], b[1], b[2], b[3], b[4], b[5], aggregate.image_max_abs_error);
      std::fflush(stdout);
    }
  }
  if (rank != 0) return 0;
  results["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string out = !o.out.empty() ? o.out : sc.run.output;
  if (!out.empty())
    app::write_atomically(out, [&](std::ostream& os) { os << results.dump(2) << '\n'; });
  for (const std::string& s : mismatches)
    fmt::print(stderr, "sortlast-mpi: trace check failed: {}\n", s);
  if (!o.quiet)
    fmt::print("{} ranks, wall {:.1f} s{}\n", size, results["wall_s"].get<double>(),
               out.empty() ? "" : ", results in " + out);
  return mismatches.empty() ? 0 : 1;
}

// The command line and the run, on every rank; main catches what escapes (CLI11's setup).
int parse_and_run(int argc, char** argv) {
  // errors come back as codes (mpi_transport.cpp turns them into exceptions naming the call,
  // the rank and the round), instead of aborting with the library's own exit code
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  CLI::App app{"The study's compositing methods on real MPI ranks (n = the number of ranks)"};
  Options o;
  app.add_option("scenario", o.scenario, "scenario file (TOML)");
  app.add_option("--ping-pong", o.ping_pong,
                 "measure latency and bandwidth between ranks 0 and 1 and write them as a "
                 "platform file (no scenario is run)");
  app.add_option("--eager-threshold", o.eager_threshold,
                 "with --ping-pong: the MPI library's eager limit in bytes, for the file's [mpi] "
                 "(Open MPI: ompi_info --param btl vader --level 9; default 4096)");
  app.add_flag("--cold-buffers", o.cold_buffers,
               "with --ping-pong: each iteration on other memory (a 256 MiB pool), not one "
               "cache-hot buffer");
  app.add_option("--out", o.out, "results file (default: the scenario's [output] json)");
  app.add_option("--methods", o.methods, "comma-separated methods (default: the scenario's)")
      ->delimiter(',');
  app.add_option("--views", o.views, "the first N views only (default: all)")
      ->check(CLI::PositiveNumber);
  app.add_option("--cache-dir", o.cache_dir, "subimage and work-trace cache");
  app.add_option("--warmup", o.warmup,
                 "untimed frames of each case before the measured one (default 0): a steady "
                 "frame, as the simulator models, not a cold process's first")
      ->check(CLI::Range(0, 100));
  app.add_flag("--check-trace", o.check_trace,
               "fail unless every case's work trace and image error equal the simulator's "
               "cached trace, and the bytes sent equal the bytes counted");
  app.add_flag("--quiet", o.quiet, "print nothing but errors");
  int code = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      if (rank == 0) app.exit(e);
    } else {
      if (rank == 0)
        fmt::print(stderr, "sortlast-mpi: error: {} (see sortlast-mpi --help)\n", e.what());
      code = 2;
    }
    return code;
  }
  if (o.scenario.empty() == o.ping_pong.empty()) {
    if (rank == 0)
      fmt::print(stderr, "sortlast-mpi: error: give a scenario, or --ping-pong FILE (see "
                         "sortlast-mpi --help)\n");
    return 2;
  }
  try {
    code = o.ping_pong.empty() ? run(o) : run_ping_pong(o, argc, argv);
  } catch (const std::exception& e) {
    // a failure on one rank leaves the others waiting in a collective: stop them all
    fmt::print(stderr, "sortlast-mpi: error: rank {}: {}\n", rank, e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return code;
}
} // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__) && !defined(SORTLAST_SMPI)
  // Every round allocates its messages (std::vector: the packed pixels, the receive buffers,
  // MiBs each) and frees them when it is done. By default glibc serves such blocks from fresh
  // mappings and hands the heap's free top back to the kernel, so every round of every frame
  // touched new pages: a page fault per 4 KiB, which was most of T_all (docs/performance-icet.md:
  // a dense 512^2 frame on 2 ranks went from about 20 ms to about 1.2 ms). Freed memory stays in
  // the heap for the next round instead; the images keep their own mappings (pixel_buffer.hpp).
  // Under SMPI the process is smpirun's, not ours: left alone.
  mallopt(M_MMAP_MAX, 0);        // no mapping of its own per large block
  mallopt(M_TRIM_THRESHOLD, -1); // never give the heap's top back
#endif
  MPI_Init(&argc, &argv);
  int code = 1;
  try {
    code = parse_and_run(argc, argv);
  } catch (...) {
    std::fputs("sortlast-mpi: error: unexpected exception\n", stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}
