#include "tools/run/sweep_run.hpp"

#include "compositing/method.hpp"
#include "compositing/schedules/registry.hpp"
#include "sim/analytic/dag_model.hpp"
#include "tools/run/process_pool.hpp"
#include "tools/run/scenario_run.hpp"
#include "tools/store/atomic_file.hpp"
#include "tools/store/code_version.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <unistd.h>

namespace sortlast::app {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string shard_name(int k, int n) {
  return fmt::format("{}/{}", k, n);
}

nlohmann::json header(const SweepFile& sw, int shard, int shards) {
  return {{"sortlast_sweep", 1},
          {"sweep", sw.path},
          {"scenario", sw.scenario_files},
          {"fingerprint", sw.fingerprint},
          {"code_version", code_version()},
          {"keys", sw.keys},
          {"points", sw.points.size()},
          {"shard", shard_name(shard, shards)}};
}

// A sweep file read back: its header and its complete records by point (a last line cut short
// by a kill is dropped; any other unreadable line is an error naming the file and line).
// (clang-tidy 14 flags the implicit move members of a struct holding a json and a map as
// throwing; nothing here relies on them not throwing)
// NOLINTNEXTLINE(bugprone-exception-escape)
struct SweepRecords {
  nlohmann::json header;
  std::map<std::size_t, std::string> records; // point -> its line (without the newline)
};

SweepRecords read_records(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw std::runtime_error(fmt::format("{}: no such sweep results file", path));
  if (std::filesystem::is_directory(path))
    throw std::runtime_error(fmt::format("{}: is a directory, expected sweep results", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read the sweep results", path));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  SweepRecords r;
  std::size_t pos = 0, line = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    ++line;
    if (end == std::string::npos) break; // cut short: the point runs again
    const std::string l = text.substr(pos, end - pos);
    pos = end + 1;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(l);
    } catch (const nlohmann::json::parse_error&) {
      throw std::runtime_error(
          fmt::format("{}:{}: not a JSON record (the file is damaged: remove it)", path, line));
    }
    if (line == 1) {
      if (!j.is_object() || !j.contains("sortlast_sweep"))
        throw std::runtime_error(fmt::format("{}:1: not a sortlast sweep file", path));
      r.header = std::move(j);
      continue;
    }
    if (!j.is_object() || !j.contains("point") || !j["point"].is_number_unsigned())
      throw std::runtime_error(fmt::format("{}:{}: a record without \"point\"", path, line));
    const auto point = j["point"].get<std::size_t>();
    if (!r.records.emplace(point, l).second)
      throw std::runtime_error(fmt::format("{}:{}: point {} appears twice", path, line, point));
  }
  if (r.header.is_null()) throw std::runtime_error(fmt::format("{}: empty sweep file", path));
  return r;
}

void write_sorted(const std::string& out, const nlohmann::json& head,
                  const std::map<std::size_t, std::string>& records) {
  write_atomically(out, [&](std::ostream& os) {
    os << head.dump() << '\n';
    for (const auto& [point, line] : records)
      os << line << '\n';
  });
}

// Appends records to the results file, each flushed to the kernel as one write.
class RecordStream {
public:
  explicit RecordStream(const std::string& path) : file_(std::fopen(path.c_str(), "ab")) {
    if (!file_) throw std::runtime_error(fmt::format("{}: cannot append to it", path));
  }
  ~RecordStream() {
    if (file_) std::fclose(file_);
  }
  RecordStream(const RecordStream&) = delete;
  RecordStream& operator=(const RecordStream&) = delete;
  void append(const std::string& line) {
    const std::string l = line + '\n';
    if (std::fwrite(l.data(), 1, l.size(), file_) != l.size() || std::fflush(file_) != 0)
      throw std::runtime_error("cannot write a sweep record");
  }

private:
  std::FILE* file_;
};

// Progress: a rewritten line on a terminal, a plain line every 10 s otherwise.
class Progress {
public:
  Progress(std::size_t total, bool quiet)
      : total_(total), quiet_(quiet), tty_(::isatty(2) != 0), t0_(Clock::now()), last_(t0_) {}
  void update(std::size_t done, bool final = false) {
    if (quiet_ || total_ == 0) return;
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last_).count();
    if (!final && dt < (tty_ ? 0.5 : 10.0)) return;
    last_ = now;
    const double wall = since(t0_);
    const double rate = wall > 0 ? double(done) / wall : 0;
    const double eta = rate > 0 ? double(total_ - done) / rate : 0;
    const std::string s =
        fmt::format("points {}/{}, {:.1f}/s, ETA {}", done, total_, rate,
                    eta >= 60 ? fmt::format("{}m{:02d}s", int(eta) / 60, int(eta) % 60)
                              : fmt::format("{:.0f}s", eta));
    if (tty_)
      fmt::print(stderr, "\r{}{}", s, final ? "\n" : "   ");
    else
      fmt::print(stderr, "{}\n", s);
  }

private:
  std::size_t total_;
  bool quiet_, tty_;
  Clock::time_point t0_, last_;
};

// The scene of a point: its base scenario file, with the screen and view count a point may set.
std::string scene_signature(const Scenario& sc) {
  return fmt::format("{} {}x{} views={}", sc.path, sc.scene.width, sc.scene.height,
                     sc.scene.sweep.views);
}

// A dag-model case as the document a simulated case gives (case_runner.hpp's schema): the
// ladder's task graph over the recorded trace, in this process.
CaseDocument dag_case_document(const SweepPoint& p, const PreparedCase& c) {
  const auto t0 = Clock::now();
  if (!c.trace)
    throw std::runtime_error(fmt::format(
        "point {}: model \"dag\" reads the work traces from the cache (not with caching off)",
        p.index));
  const CaseTrace& trace = *c.trace;
  const sim::DagResult d =
      sim::dag_model(trace.processors, p.machine.platform, p.scenario.run.processors_per_node,
                     p.machine.calibration.costs);
  // the dag sends what the kernels counted: the trace's bytes
  std::vector<std::vector<std::uint64_t>> bytes(trace.processors.front().stages.size());
  for (std::size_t k = 0; k < bytes.size(); ++k)
    for (const ProcessorTrace& pt : trace.processors)
      bytes[k].push_back(pt.stages[k].bytes_sent());
  return case_document(c.spec, {d.per_processor}, bytes, trace, true, since(t0));
}

// One sweep run, in its phases; the state they share lives here.
class SweepRun {
public:
  SweepRun(const SweepFile& sw, const SweepOptions& o)
      : sw_(sw), o_(o), head_(header(sw, o.shard, o.shards)) {}

  // What is already done (--resume), checked to be this sweep's; the header and what survived
  // are written before anything runs. Then the points of this shard that remain.
  void resume() {
    if (o_.resume && std::filesystem::exists(o_.out)) {
      SweepRecords old = read_records(o_.out);
      for (const char* key : {"fingerprint", "code_version", "shard", "points"})
        if (old.header.value(key, nlohmann::json()) != head_[key])
          throw std::runtime_error(fmt::format(
              "{}: written by another {} ({} there, {} here): not resumed (remove it or choose "
              "another --out)",
              o_.out, std::string(key) == "fingerprint" ? "sweep or scenario file" : key,
              old.header.value(key, nlohmann::json()).dump(), head_[key].dump()));
      records_ = std::move(old.records);
      summary_.points_resumed = records_.size();
    }
    write_sorted(o_.out, head_, records_);
    for (const SweepPoint& p : sw_.points)
      if (static_cast<int>(p.index % static_cast<std::size_t>(o_.shards)) == o_.shard - 1 &&
          !records_.count(p.index))
        todo_.push_back(&p);
  }

  // 1. the cases' schedules and work traces, prepared once for every point that uses them
  void prepare_cases() {
    point_cases_.resize(todo_.size());
    for (std::size_t i = 0; i < todo_.size(); ++i) {
      const SweepPoint& p = *todo_[i];
      for (int n : p.scenario.run.n)
        for (const std::string& m : p.scenario.run.methods)
          for (int v = 0; v < p.scenario.scene.sweep.views; ++v) {
            const CaseSpec spec{m, n, v};
            const std::string key =
                fmt::format("{} {} {} {}", scene_signature(p.scenario), m, n, v);
            auto& slot = prepared_[key];
            if (!slot) {
              slot = std::make_unique<PreparedCase>(
                  prepare_case(p.scenario, renderer_for(p), spec, o_.cache));
              first_user_[key] = &p;
            }
            point_cases_[i].push_back({&p, slot.get()});
          }
    }
  }

  // 2. subimages: one scene per screen and view count, rendered here once, and only the views
  // that a case without a work trace needs (the others replay without a pixel). The volumes the
  // renders built are dropped after (camera and visibility come without them), so that the
  // children are forked from a small process.
  void render_scenes() {
    std::set<std::string> rendered;
    for (const auto& [key, c] : prepared_) {
      if (c->replays()) continue;
      const SweepPoint& p = *first_user_[key];
      const CompositingTree& tree = c->schedule->tree();
      if (!rendered
               .insert(
                   fmt::format("{} {} {}", scene_signature(p.scenario), tree.shape(), c->spec.view))
               .second)
        continue;
      const RenderedView rv = renderer_for(p).render(tree, c->spec.view);
      StopOnSignal::throw_if_received();
      if (!o_.quiet && !rv.cache_hit)
        fmt::print(stderr, "rendered view {}/{} of {} for n = {} in {:.1f} s\n", c->spec.view + 1,
                   p.scenario.scene.sweep.views, scene_signature(p.scenario), c->spec.n,
                   rv.volume_wall_s + rv.render_wall_s);
    }
    renderers_.clear();
  }

  // 3. work traces the cache lacks: recorded once (live, the kernels on the pixels), each on
  // the first point's machine that needs it (the trace does not depend on the machine)
  void record_missing_traces() {
    std::vector<std::string> missing;
    for (const auto& [key, c] : prepared_)
      if (!c->trace) missing.push_back(key);
    if (missing.empty()) return;
    if (!o_.quiet) fmt::print(stderr, "recording {} work traces\n", missing.size());
    ForkJobs live;
    live.count = missing.size();
    live.work = [&](std::size_t i) {
      const SweepPoint& p = *first_user_[missing[i]];
      MachineSpec machine = p.machine;
      if (p.dag) machine.model = p.scenario.run.model; // recorded in SimGrid, whatever replays
      simulate_prepared(p.scenario, machine, *prepared_[missing[i]], renderer_for(p), o_.cache);
      return std::string();
    };
    live.label = [&](std::size_t i) { return missing[i]; };
    live.on_done = [](std::size_t, std::string&&) {};
    run_forked(live, o_.jobs);
    for (const std::string& key : missing) {
      const SweepPoint& p = *first_user_[key];
      PreparedCase again =
          prepare_case(p.scenario, renderer_for(p), prepared_[key]->spec, o_.cache);
      if (!again.trace && o_.cache.enabled)
        throw std::runtime_error(fmt::format("case {}: its work trace was not recorded", key));
      *prepared_[key] = std::move(again);
    }
  }

  // 4. every point's cases: the dag points here, the others replayed in forked children; a
  // point's record is written as soon as its last case is in
  void replay() {
    const auto r0 = Clock::now();
    for (std::size_t i = 0; i < todo_.size(); ++i)
      if (!todo_[i]->dag) {
        std::vector<CaseSpec> specs;
        for (const CaseRef& c : point_cases_[i])
          specs.push_back(c.prepared->spec);
        for (std::vector<std::size_t>& g : case_groups(specs, todo_[i]->machine.model))
          jobs_.push_back({i, std::move(g)});
      }
    docs_.resize(todo_.size());
    missing_cases_.resize(todo_.size());
    for (std::size_t i = 0; i < todo_.size(); ++i) {
      docs_[i].resize(point_cases_[i].size());
      missing_cases_[i] = point_cases_[i].size();
    }
    stream_ = std::make_unique<RecordStream>(o_.out);
    progress_ = std::make_unique<Progress>(todo_.size(), o_.quiet);
    for (std::size_t i = 0; i < todo_.size(); ++i)
      if (todo_[i]->dag)
        for (std::size_t k = 0; k < point_cases_[i].size(); ++k) {
          StopOnSignal::throw_if_received();
          case_done(i, k, dag_case_document(*todo_[i], *point_cases_[i][k].prepared));
        }
    run_forked(replay_jobs(), o_.jobs);
    progress_->update(points_done_, true);
    summary_.replay_wall_s = since(r0);
    write_sorted(o_.out, head_, records_); // in point order: the file an uninterrupted run writes
  }

  SweepSummary summary() const { return summary_; }

private:
  struct CaseRef {
    const SweepPoint* point;
    const PreparedCase* prepared;
  };
  struct Job {
    std::size_t point;              // index into todo_
    std::vector<std::size_t> slots; // a group of the point's cases (case_groups), on one engine
  };

  SceneRenderer& renderer_for(const SweepPoint& p) {
    auto& r = renderers_[scene_signature(p.scenario)];
    if (!r) r = std::make_unique<SceneRenderer>(p.scenario.scene, o_.cache);
    return *r;
  }

  // The forked replay of jobs_: each child simulates one group of a point's cases on one engine
  // and hands back their documents.
  ForkJobs replay_jobs() {
    ForkJobs fj;
    fj.count = jobs_.size();
    fj.work = [this](std::size_t j) {
      const Job& job = jobs_[j];
      const SweepPoint& p = *todo_[job.point];
      std::vector<const PreparedCase*> members;
      for (std::size_t k : job.slots)
        members.push_back(point_cases_[job.point][k].prepared);
      return simulate_group_text(p.scenario, p.machine, members, renderer_for(p), o_.cache);
    };
    fj.label = [this](std::size_t j) {
      const Job& job = jobs_[j];
      const CaseSpec& first = point_cases_[job.point][job.slots.front()].prepared->spec;
      const CaseSpec& last = point_cases_[job.point][job.slots.back()].prepared->spec;
      return fmt::format("point {} {} n={} views {}-{}", todo_[job.point]->index, first.method,
                         first.n, first.view, last.view);
    };
    fj.on_done = [this, label = fj.label](std::size_t j, std::string&& text) {
      const Job& job = jobs_[j];
      std::vector<CaseDocument> docs = group_documents(text, job.slots.size(), label(j));
      for (std::size_t k = 0; k < docs.size(); ++k)
        case_done(job.point, job.slots[k], std::move(docs[k]));
    };
    return fj;
  }

  // A point's case is in: once they all are, the point's record is written.
  void case_done(std::size_t i, std::size_t slot, CaseDocument&& doc) {
    docs_[i][slot] = std::move(doc);
    ++summary_.cases_run;
    if (--missing_cases_[i] > 0) return;
    const SweepPoint& p = *todo_[i];
    std::map<std::pair<int, std::string>, std::vector<CaseDocument>> grouped;
    double wall = 0;
    for (std::size_t k = 0; k < point_cases_[i].size(); ++k) {
      const CaseSpec& spec = point_cases_[i][k].prepared->spec;
      wall += docs_[i][k].wall_s;
      grouped[{spec.n, spec.method}].push_back(std::move(docs_[i][k]));
    }
    docs_[i].clear();
    docs_[i].shrink_to_fit();
    nlohmann::json record{{"point", p.index}, {"values", p.values}};
    record["machine"] = {{"platform", p.machine.platform.name},
                         {"bandwidth_Bps", p.machine.platform.bandwidth_Bps},
                         {"bandwidth_source", p.machine.bandwidth_source},
                         {"latency_s", p.machine.platform.latency_s},
                         {"latency_source", p.machine.latency_source},
                         {"network_values", p.machine.network_values},
                         {"model", p.machine.model}};
    record["cases"] = nlohmann::json::array();
    for (int n : p.scenario.run.n)
      for (const std::string& m : p.scenario.run.methods)
        record["cases"].push_back(to_json(aggregate_case(p.scenario, p.machine, grouped[{n, m}])));
    record["wall_s"] = wall;
    std::string line = record.dump();
    stream_->append(line);
    records_.emplace(p.index, std::move(line));
    ++summary_.points_run;
    progress_->update(++points_done_);
  }

  const SweepFile& sw_;
  const SweepOptions& o_;
  const nlohmann::json head_;
  SweepSummary summary_;
  std::map<std::size_t, std::string> records_; // finished points' lines, by index
  std::vector<const SweepPoint*> todo_;
  std::map<std::string, std::unique_ptr<SceneRenderer>> renderers_;
  std::map<std::string, std::unique_ptr<PreparedCase>> prepared_;
  std::map<std::string, const SweepPoint*> first_user_;
  std::vector<std::vector<CaseRef>> point_cases_;
  std::vector<Job> jobs_; // the forked replays: every case of the points that are not dag
  std::vector<std::vector<CaseDocument>> docs_;
  std::vector<std::size_t> missing_cases_;
  std::unique_ptr<RecordStream> stream_;
  std::unique_ptr<Progress> progress_;
  std::size_t points_done_ = 0;
};

} // namespace

SweepSummary run_sweep(const SweepFile& sw, const SweepOptions& o) {
  const auto t0 = Clock::now();
  const StopOnSignal stop; // one for the whole run: a signal during any phase stops it
  if (o.shards < 1 || o.shard < 1 || o.shard > o.shards)
    throw std::invalid_argument(
        fmt::format("--shard {}: expected K/N with 1 <= K <= N", shard_name(o.shard, o.shards)));
  SweepRun run(sw, o);
  run.resume();
  run.prepare_cases();
  run.render_scenes();
  run.record_missing_traces();
  run.replay();
  SweepSummary summary = run.summary();
  summary.wall_s = since(t0);
  return summary;
}

void merge_sweeps(const std::vector<std::string>& files, const std::string& out) {
  if (files.empty()) throw std::invalid_argument("merge: no shard files given");
  nlohmann::json head;
  std::string first;
  std::map<std::size_t, std::string> records;
  std::set<std::string> shards;
  int of = 0;
  for (const std::string& f : files) {
    SweepRecords r = read_records(f);
    const std::string shard = r.header.value("shard", std::string());
    int k = 0, n = 0;
    if (std::sscanf(shard.c_str(), "%d/%d", &k, &n) != 2 || k < 1 || k > n)
      throw std::runtime_error(fmt::format("{}: header has no shard K/N", f));
    if (head.is_null()) {
      head = r.header;
      first = f;
      of = n;
    }
    for (const char* key : {"fingerprint", "code_version", "points"})
      if (r.header.value(key, nlohmann::json()) != head[key])
        throw std::runtime_error(
            fmt::format("{}: {} {} differs from {}'s {}: not shards of one sweep run", f, key,
                        r.header.value(key, nlohmann::json()).dump(), first, head[key].dump()));
    if (n != of)
      throw std::runtime_error(
          fmt::format("{}: shard {} of a split into {}, {} is of {}", f, shard, n, first, of));
    if (!shards.insert(shard).second)
      throw std::runtime_error(fmt::format("{}: shard {} given twice", f, shard));
    for (auto& [point, line] : r.records) {
      if (static_cast<int>(point % static_cast<std::size_t>(n)) != k - 1)
        throw std::runtime_error(
            fmt::format("{}: point {} does not belong to shard {}", f, point, shard));
      records.emplace(point, std::move(line));
    }
  }
  const auto total = head["points"].get<std::size_t>();
  if (records.size() != total)
    throw std::runtime_error(fmt::format(
        "merge: {} of {} points present ({} shards of {} given): run the missing shards, or "
        "finish them with --resume",
        records.size(), total, shards.size(), of));
  head["shard"] = shard_name(1, 1);
  write_sorted(out, head, records);
}

} // namespace sortlast::app
