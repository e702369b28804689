#include "mpi/mpi_case.hpp"

#include "compositing/compositor.hpp"
#include "compositing/reference.hpp"
#include "mpi/mpi_transport.hpp"
#include "sim/model/round_driver.hpp"
#include "sim/model/work_source.hpp"
#include "tools/study/trace_io.hpp"

#include <chrono>
#include <climits>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <optional>
#include <stdexcept>

namespace sortlast::mpi {

namespace {
// Gathers every rank's bytes to rank 0 (empty elsewhere), one vector per rank.
std::vector<std::vector<std::uint8_t>> gather_bytes(MPI_Comm comm,
                                                    const std::vector<std::uint8_t>& mine) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (mine.size() > static_cast<std::size_t>(INT_MAX))
    throw std::length_error("gather: more than 2 GiB from one rank");
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size));
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::vector<std::uint8_t> all;
  if (rank == 0) {
    long long total = 0;
    for (int r = 0; r < size; ++r) {
      displs[static_cast<std::size_t>(r)] = static_cast<int>(total);
      total += counts[static_cast<std::size_t>(r)];
    }
    if (total > INT_MAX) throw std::length_error("gather: more than 2 GiB in all");
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), displs.data(), MPI_BYTE, 0,
              comm);
  std::vector<std::vector<std::uint8_t>> out;
  if (rank == 0)
    for (int r = 0; r < size; ++r)
      out.emplace_back(all.begin() + displs[static_cast<std::size_t>(r)],
                       all.begin() + displs[static_cast<std::size_t>(r)] +
                           counts[static_cast<std::size_t>(r)]);
  return out;
}

std::vector<std::uint8_t> as_bytes(const std::string& s) {
  return {s.begin(), s.end()};
}

// This rank's final region's pixels, row by row.
std::vector<std::uint8_t> owned_pixels(const ProcessorCompositor& c) {
  const Region& r = c.owned();
  std::vector<std::uint8_t> out;
  if (r.empty()) return out;
  out.resize(static_cast<std::size_t>(r.area()) * sizeof(Pixel));
  std::uint8_t* p = out.data();
  for (int j = 0; j < r.rows; ++j) {
    const std::size_t bytes = static_cast<std::size_t>(r.width()) * sizeof(Pixel);
    std::memcpy(p, c.image().row(r.row_y(j)) + r.x0, bytes);
    p += bytes;
  }
  return out;
}

// Where the gathered trace differs from the simulator's (empty: nowhere).
std::string trace_difference(const CaseTrace& mpi, const CaseTrace& sim) {
  if (mpi.processors.size() != sim.processors.size())
    return fmt::format("{} processors, the simulator's trace has {}", mpi.processors.size(),
                       sim.processors.size());
  for (std::size_t r = 0; r < mpi.processors.size(); ++r) {
    nlohmann::json a, b;
    to_json(a, mpi.processors[r]);
    to_json(b, sim.processors[r]);
    if (a != b) {
      const nlohmann::json patch = nlohmann::json::diff(b, a);
      return fmt::format("processor {}: {}", r, patch.dump().substr(0, 300));
    }
  }
  if (mpi.image_max_abs_error != sim.image_max_abs_error)
    return fmt::format("image error {} against the simulator's {}", mpi.image_max_abs_error,
                       sim.image_max_abs_error);
  if (mpi.nonblank_final != sim.nonblank_final)
    return fmt::format("{} non-blank final pixels against the simulator's {}", mpi.nonblank_final,
                       sim.nonblank_final);
  return {};
}
// Rank 0: every rank's gathered timeline ([end, then per round cpy, syn, com, cal, bytes]);
// `bytes` gets per round the bytes each rank sent.
std::vector<sim::ActorTimeline> unpack_timelines(const std::vector<double>& times,
                                                 std::size_t per_rank, int size, int rounds,
                                                 std::vector<std::vector<std::uint64_t>>& bytes) {
  std::vector<sim::ActorTimeline> timelines(static_cast<std::size_t>(size));
  bytes.assign(static_cast<std::size_t>(rounds), {});
  for (int r = 0; r < size; ++r) {
    const double* t = times.data() + static_cast<std::size_t>(r) * per_rank;
    sim::ActorTimeline& a = timelines[static_cast<std::size_t>(r)];
    a.end = t[0];
    for (int k = 0; k < rounds; ++k) {
      const double* s = t + 1 + 5 * static_cast<std::ptrdiff_t>(k);
      sim::StageTiming st;
      st.cpy = s[0], st.syn = s[1], st.com = s[2], st.cal = s[3];
      st.bytes_sent = static_cast<std::uint64_t>(s[4]);
      bytes[static_cast<std::size_t>(k)].push_back(st.bytes_sent);
      a.stages.push_back(st);
    }
  }
  return timelines;
}

// Rank 0: every rank's gathered work trace into `ct`, and the final image from the pixels of
// every rank's final region.
Image unpack_traces(const std::vector<std::vector<std::uint8_t>>& traces,
                    const std::vector<std::vector<std::uint8_t>>& pixels, const Schedule& schedule,
                    const Scenario& sc, CaseTrace& ct) {
  Image final_image(sc.scene.width, sc.scene.height);
  for (std::size_t r = 0; r < traces.size(); ++r) {
    const auto& text = traces[r];
    ct.processors.push_back(nlohmann::json::parse(text.begin(), text.end()).get<ProcessorTrace>());
    const Region& region = schedule.final_region(static_cast<int>(r));
    const auto& px = pixels[r];
    if (px.size() != static_cast<std::size_t>(region.area()) * sizeof(Pixel))
      throw std::logic_error(fmt::format("rank {} sent {} bytes of its final region of {} pixels",
                                         r, px.size(), region.area()));
    const std::uint8_t* p = px.data();
    for (int j = 0; j < region.rows; ++j) {
      const std::size_t row = static_cast<std::size_t>(region.width()) * sizeof(Pixel);
      std::memcpy(final_image.row(region.row_y(j)) + region.x0, p, row);
      p += row;
    }
  }
  return final_image;
}
} // namespace

std::optional<MpiCase> run_mpi_case(MPI_Comm comm, const Scenario& sc, SceneRenderer& renderer,
                                    const CaseSpec& spec, const MpiCaseOptions& o) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const auto wall0 = std::chrono::steady_clock::now();
  const Method method = method_by_name(spec.method);
  const auto schedule = app::case_schedule(sc, renderer, method, spec);
  const std::string key = app::trace_key(renderer, spec, schedule->tree());

  // rank 0 renders what the cache lacks, then every rank reads the cache (no two writers)
  std::optional<app::RenderedView> view;
  if (rank == 0) view = renderer.render(schedule->tree(), spec.view);
  MPI_Barrier(comm);
  if (rank != 0) view = renderer.render(schedule->tree(), spec.view);
  ProcessorCompositor compositor(method, *schedule, rank,
                                 view->subimages.at(static_cast<std::size_t>(rank)));
  ImageD reference;
  double p0 = 0;
  if (rank == 0) {
    reference = composite_reference_double(view->subimages, schedule->front_to_back());
    for (const SparseSubimage& s : view->subimages)
      p0 += double(s.nonblank());
    p0 /= double(view->subimages.size());
  }
  view.reset(); // only the compositor's copy of this rank's subimage stays

  // the screen resident before the clock starts, as a renderer's framebuffer is: compositing
  // into a lazy screen's blank pages took a page fault each (about 9 us on a VM), up to 10x
  // the over operator's time on the views whose halves barely overlap (docs/validation.md)
  compositor.make_resident();
  ProcessorTrace trace;
  trace.prepare = compositor.prepare(); // before the clock starts, as in the simulator
  trace.final_region = compositor.owned();
  sim::LiveWork work(compositor, trace);

  MPI_Barrier(comm);
  double origin = MPI_Wtime() + o.clock_offset; // rank 0's reading is everyone's time zero
  MPI_Bcast(&origin, 1, MPI_DOUBLE, 0, comm);
  MpiTransport transport(comm, method, o.clock_offset, origin, o.host_flops);
  sim::ActorTimeline timeline;
  sim::run_rounds(rank, *schedule, work, o.costs, transport, timeline);
  split_at_partner_posts(comm, transport.posts(), timeline, origin);

  // rank 0 gathers: timelines (sums per round), traces, final regions' pixels
  std::vector<double> mine{timeline.end};
  for (const sim::StageTiming& s : timeline.stages)
    mine.insert(mine.end(), {s.cpy, s.syn, s.com, s.cal, double(s.bytes_sent)});
  const int per_rank = static_cast<int>(mine.size());
  std::vector<double> times(rank == 0 ? mine.size() * static_cast<std::size_t>(size) : 0);
  MPI_Gather(mine.data(), per_rank, MPI_DOUBLE, times.data(), per_rank, MPI_DOUBLE, 0, comm);
  nlohmann::json tj;
  to_json(tj, trace);
  const auto traces = gather_bytes(comm, as_bytes(tj.dump()));
  const auto pixels = gather_bytes(comm, owned_pixels(compositor));
  unsigned long long wire = transport.bytes_sent(), wire_total = 0;
  MPI_Reduce(&wire, &wire_total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, comm);
  if (rank != 0) return std::nullopt;

  std::vector<std::vector<std::uint64_t>> bytes;
  const std::vector<sim::ActorTimeline> timelines =
      unpack_timelines(times, mine.size(), size, schedule->rounds(), bytes);
  CaseTrace ct;
  ct.key = key;
  const Image final_image = unpack_traces(traces, pixels, *schedule, sc, ct);
  ct.image_max_abs_error = max_abs_difference(final_image, reference);
  ct.nonblank_final = final_image.count_nonblank();
  ct.nonblank_p0_mean = p0;

  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  MpiCase c;
  c.doc = case_document(spec, {sim::breakdowns(timelines)}, bytes, ct, false, wall);
  c.platform = o.host_flops > 0 ? "smpi" : "mpi";
  c.wire_bytes_sent_total = wire_total;
  const std::string cached = app::trace_file_for(o.cache, key);
  if (o.cache.enabled && std::filesystem::exists(cached)) {
    const CaseTrace simulated = app::read_trace(cached);
    c.trace_mismatch = simulated.key == key ? trace_difference(ct, simulated)
                                            : "the cached trace is for another case";
    c.trace_matches_simulator = c.trace_mismatch.empty();
  }
  return c;
}

nlohmann::json to_json(const MpiCase& c) {
  nlohmann::json j = app::to_json(c.doc);
  j["platform"] = c.platform;
  j["wire_bytes_sent_total"] = c.wire_bytes_sent_total;
  j["trace_matches_simulator"] = nullptr;
  if (c.trace_matches_simulator) j["trace_matches_simulator"] = *c.trace_matches_simulator;
  if (!c.trace_mismatch.empty()) j["trace_mismatch"] = c.trace_mismatch;
  return j;
}

} // namespace sortlast::mpi
