#pragma once
// A parametric cluster platform: N dual-CPU nodes, each with one full-duplex NIC into a switch
// (a FATPIPE backbone models a full-bisection crossbar/Clos, SHARED a hub-like bottleneck),
// and a loopback for traffic between the two processors of one node. Parameters come from a
// data file (platforms/*.toml); see load_platform. An optional [topology] replaces the star by
// one of SimGrid's cluster zones (fat tree, torus, dragonfly); see TopologySpec (topology.hpp).
#include "sim/model/system_model.hpp"
#include "sim/model/topology.hpp"

#include <optional>
#include <string>
#include <toml++/toml.h>
#include <utility>
#include <vector>

namespace sortlast::sim {

struct PlatformSpec {
  std::string name;
  std::string file;
  int max_nodes = 64; // for a [topology] other than the star: the hosts it defines
  int cores_per_node = 2;
  double host_speed_flops = 1e9; // compute is charged as seconds x speed, so only a scale
  double bandwidth_Bps = 0;      // MPI-level bandwidth of a NIC link, per direction
  double latency_s = 0;          // MPI-level one-way latency, split over the two NIC links
  std::string backbone = "FATPIPE";
  double backbone_bandwidth_Bps = 0; // 0: same as bandwidth_Bps
  double loopback_bandwidth_Bps = 0;
  double loopback_latency_s = 0;
  // [network] bandwidth_range_Bps / latency_range_s: the published range within which
  // `calibrate --network` may fit the MPI-level values (absent: any positive value);
  // bounds_source says where the ranges come from (recorded in the calibration file)
  std::optional<std::pair<double, double>> bandwidth_range_Bps, latency_range_s;
  std::string network_bounds_source;
  std::string smpi_bw_factor; // for the SMPI network model (SimGrid syntax), may be empty
  std::string smpi_lat_factor;
  std::string calibration; // default compute-cost file, relative to the platform file
  NoiseSpec noise;         // [noise]: applied only when a scenario turns noise on
  ProtocolSpec mpi;        // [mpi]: absent means the ideal protocol
  TopologySpec topology;   // [topology]: absent means the star (backbone as above)
  // A SimGrid XML platform (run.platform = "FILE.xml"): loaded by SimGrid's own loader, its
  // hosts in natural name order (xml_hosts), topology.kind "simgrid-xml"; its network is the
  // file's, so bandwidth_Bps and latency_s stay 0 and the rungs that need them refuse it.
  std::string simgrid_xml;
  std::vector<std::string> xml_hosts;      // the hosts processors go on: all, or [run.hosts]
  std::vector<std::string> xml_file_hosts; // every host of the file, natural name order
  // zone property sortlast.calibration_host_speed_flops: the speed of the host the calibration's
  // seconds were measured on (0: not given)
  double xml_reference_speed_flops = 0;
  // > 0 (run.compute = "host-speed"): a compute of c seconds is c x this many flops, run at its
  // host's own speed, so a host twice as fast takes half; 0: c seconds on any host
  double charged_speed_flops = 0;
};

// [run.hosts]: which hosts of a SimGrid XML platform the processors go on, in order: `names`
// as listed, or the hosts whose whole name matches the ECMAScript regex `match`, in natural
// name order. Empty: every host, in natural name order.
struct HostSelection {
  std::vector<std::string> names;
  std::string match;
  bool empty() const { return names.empty() && match.empty(); }
};
// Narrows spec.xml_hosts (and max_nodes) to the selection. Throws std::runtime_error naming the
// platform file for a name it lacks, a name given twice, a bad regex or an empty selection.
void select_xml_hosts(PlatformSpec& spec, const HostSelection& selection);

// What a SimGrid XML platform holds for sortlast, as SimGrid's loader reads it (in a process
// of its own: sim/simgrid/xml_platform.hpp): its hosts in natural name order (c-2 before c-10),
// the fewest cores of a host, and the properties of its zones whose names start "sortlast.".
struct XmlPlatformFacts {
  std::vector<std::string> hosts;
  int cores = 1;
  std::vector<std::pair<std::string, std::string>> properties;
};
// How a process reads an XML platform: set once by the program (it loads the file in a child,
// since SimGrid has one engine a process); load_platform calls it for a .xml file.
using XmlPlatformProbe = XmlPlatformFacts (*)(const std::string& path);
void set_xml_platform_probe(XmlPlatformProbe probe);
XmlPlatformFacts probe_xml_platform(const std::string& path); // with the probe set
// The spec of an XML platform from its facts: hosts, cores, and the sortlast.* properties
// (sortlast.calibration, relative to the file; sortlast.mpi.overhead_s,
// sortlast.mpi.eager_threshold_bytes, sortlast.mpi.control_bytes: the MPI protocol, ideal
// without them). Throws std::runtime_error naming the file and the property.
PlatformSpec xml_platform_spec(const std::string& path, const XmlPlatformFacts& facts);

// `name_or_path`: a name under `platform_dir` (myrinet2000 -> platform_dir/myrinet2000.toml) or
// a path to a .toml file. Throws std::runtime_error naming the file, line and key.
// `patch` (a sweep point's values, e.g. {network = {bandwidth_Bps = 1e9}}) replaces keys of the
// file's tables before they are read, so patched values are validated like the file's own.
PlatformSpec load_platform(const std::string& name_or_path, const std::string& platform_dir,
                           const toml::table* patch = nullptr);

// Replaces, key by key and table by table, what `patch` holds in `root` (arrays and values are
// replaced whole).
void merge_toml(toml::table& root, const toml::table& patch);

// The network models a scenario may ask for (network_model_list.def), in the list's order.
struct NetworkModelInfo {
  std::string name, rung, summary;
  bool may_abort = false;
};
const std::vector<NetworkModelInfo>& network_models();
std::vector<std::string> network_model_names();
// `model` if it is one of them; throws std::invalid_argument naming them otherwise.
const std::string& check_network_model(const std::string& model);

// The same platform as a SimGrid XML <cluster> (for the ns-3 model, which accepts nothing else;
// it has no loopback, so one processor per node only), with its calibration and MPI protocol as
// sortlast.* properties, so that sortlast reads it back as the same machine. The star only:
// throws std::invalid_argument for another topology.
std::string cluster_xml(const PlatformSpec& spec, int nodes);

// Builds the platform in the current SimGrid engine: hosts "node-0" ... "node-(nodes-1)". A
// topology other than the star is built whole (SimGrid's zones need every leaf), hosts
// "node-0" ... "node-(hosts-1)"; a run on fewer nodes uses the first `nodes` of them.
void build_platform(const PlatformSpec& spec, int nodes);

} // namespace sortlast::sim
