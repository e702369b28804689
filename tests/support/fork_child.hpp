#pragma once
// The tests run every simulation in a forked child (tools/run/process_pool.hpp).
#include "tools/run/process_pool.hpp"

namespace sortlast::testing {
using app::in_child;
} // namespace sortlast::testing
