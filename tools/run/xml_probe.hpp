#pragma once
// The program's XmlPlatformProbe (sim/model/platform.hpp): SimGrid's loader reads the XML file in
// a forked child, so that the parent, which must not make an engine, learns the hosts and
// properties and can refuse a bad file or too few hosts in one line before anything runs.
#include "sim/model/platform.hpp"

namespace sortlast::app {

sim::XmlPlatformFacts xml_platform_probe(const std::string& path);
// set_xml_platform_probe(xml_platform_probe): main() calls it once.
void install_xml_platform_probe();

} // namespace sortlast::app
