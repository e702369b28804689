#pragma once
// SimGrid's numerical precision: expert settings of a run (scenario keys surf_precision_s and
// maxmin_precision under [run]), set by the engine owner before the platform is built.
namespace sortlast::sim {

// SimGrid's default surf/precision (1e-9 s) merges events that lie within 1 ns of each other:
// with per-pixel costs of tens of ns and fast links that is ~1e-6 relative error on
// sub-millisecond breakdowns, and the contention-free dag model came out above CM02. 1e-15 s
// removes it (docs/numerics.md has the table). README "Numerical precision" explains both.
struct EnginePrecision {
  double clock_s = 1e-15; // surf/precision: an action ending within this many seconds is done
                          // (the ns-3 model gets at least 1e-9 s: its clock counts nanoseconds)
  double sharing = 1e-5;  // maxmin/precision: sharing tolerance (bytes/s or flops/s); SimGrid's
};

} // namespace sortlast::sim
