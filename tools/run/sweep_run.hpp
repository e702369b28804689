#pragma once
// Runs a sweep's points and streams one JSON Lines record per finished point, flushed, so an
// interrupted sweep (Ctrl-C, kill -9) loses no finished point and `resume` continues it. At the
// end the file holds the header and the records in point order: the same file as an
// uninterrupted run, wall-time fields aside. Shards (K of N: the points whose index is K - 1
// mod N) let a job array spread a sweep; merge_sweeps joins their files.
//
// File format (one JSON object per line):
//   {"sortlast_sweep": 1, "sweep", "scenario", "fingerprint", "code_version", "keys", "points",
//    "shard": "K/N"}
//   {"point": i, "values": {key: value}, "cases": [results cases, as `sortlast run` writes them],
//    "wall_s"}
#include "tools/run/sweep_file.hpp"
#include "tools/study/scene.hpp"

#include <string>
#include <vector>

namespace sortlast::app {

struct SweepOptions {
  std::string out; // the JSON Lines file
  bool resume = false;
  int shard = 1, shards = 1; // run the shard-th of `shards` disjoint parts
  int jobs = 2;
  CacheOptions cache;
  bool quiet = false;
};

struct SweepSummary {
  std::size_t points_run = 0, points_resumed = 0, cases_run = 0;
  double wall_s = 0, replay_wall_s = 0; // all, and the replay phase alone
};

SweepSummary run_sweep(const SweepFile& sweep, const SweepOptions& options);

// Joins shard files of one sweep into `out` (the file an unsharded run writes). Refuses files
// of different sweeps or code versions, overlapping or incomplete shards, naming the file.
void merge_sweeps(const std::vector<std::string>& shards, const std::string& out);

} // namespace sortlast::app
