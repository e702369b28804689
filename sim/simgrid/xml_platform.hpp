#pragma once
// SimGrid XML platforms, read by SimGrid's own loader (clusters, zones, routes, sharing
// policies: whatever SimGrid supports). Needs an engine: the simulation's, or one made for the
// purpose in a process of its own (probe_xml_platform_here).
#include "sim/model/platform.hpp"

#include <string>

namespace sortlast::sim {

// Loads `path` into the current engine and returns its hosts in natural name order, their
// fewest cores and the zones' sortlast.* properties. Throws std::runtime_error naming the file
// and SimGrid's reason when SimGrid refuses it.
XmlPlatformFacts load_xml_platform(const std::string& path);

// Makes this process's engine, loads the file and returns its facts: the XmlPlatformProbe to run
// in a forked child (tools/run/process_pool.hpp, xml_platform_probe).
XmlPlatformFacts probe_xml_platform_here(const std::string& path);

} // namespace sortlast::sim
