#pragma once
// The tests run every simulation in a forked child (tools/run/fork_child.hpp).
#include "tools/run/fork_child.hpp"

namespace sortlast::testing {
using app::in_child;
} // namespace sortlast::testing
