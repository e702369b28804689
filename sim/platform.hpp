#pragma once
// A parametric cluster platform: N dual-CPU nodes, each with one full-duplex NIC into a switch
// (a FATPIPE backbone models a full-bisection crossbar/Clos, SHARED a hub-like bottleneck),
// and a loopback for traffic between the two processors of one node. Parameters come from a
// data file (platforms/*.toml); see load_platform.
#include "system_model.hpp"

#include <string>
#include <toml++/toml.h>

namespace sortlast::sim {

struct PlatformSpec {
  std::string name;
  std::string file;
  int max_nodes = 64;
  int cores_per_node = 2;
  double host_speed_flops = 1e9; // compute is charged as seconds x speed, so only a scale
  double bandwidth_Bps = 0;      // MPI-level bandwidth of a NIC link, per direction
  double latency_s = 0;          // MPI-level one-way latency, split over the two NIC links
  std::string backbone = "FATPIPE";
  double backbone_bandwidth_Bps = 0; // 0: same as bandwidth_Bps
  double loopback_bandwidth_Bps = 0;
  double loopback_latency_s = 0;
  std::string smpi_bw_factor; // for the SMPI network model (SimGrid syntax), may be empty
  std::string smpi_lat_factor;
  std::string calibration; // default compute-cost file, relative to the platform file
  NoiseSpec noise;         // [noise]: applied only when a scenario turns noise on
  ProtocolSpec mpi;        // [mpi]: absent means the ideal protocol
};

// `name_or_path`: a name under `platform_dir` (myrinet2000 -> platform_dir/myrinet2000.toml) or
// a path to a .toml file. Throws std::runtime_error naming the file, line and key.
// `patch` (a sweep point's values, e.g. {network = {bandwidth_Bps = 1e9}}) replaces keys of the
// file's tables before they are read, so patched values are validated like the file's own.
PlatformSpec load_platform(const std::string& name_or_path, const std::string& platform_dir,
                           const toml::table* patch = nullptr);

// Replaces, key by key and table by table, what `patch` holds in `root` (arrays and values are
// replaced whole).
void merge_toml(toml::table& root, const toml::table& patch);

// The network models a scenario may ask for; throws std::invalid_argument for others.
const std::string& check_network_model(const std::string& model);

// The same platform as a SimGrid XML <cluster> (for the ns-3 model, which accepts nothing else;
// it has no loopback, so one processor per node only).
std::string cluster_xml(const PlatformSpec& spec, int nodes);

// Builds the platform in the current SimGrid engine: hosts "node-0" ... "node-(nodes-1)".
void build_platform(const PlatformSpec& spec, int nodes);

} // namespace sortlast::sim
