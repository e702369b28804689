#pragma once
// Names a user may mistype (methods here, platforms in sim/model): matching without regard to
// case, and the nearest known name for a "did you mean" line.
#include <string>
#include <string_view>
#include <vector>

namespace sortlast {

bool equal_ignoring_case(std::string_view a, std::string_view b);
// The optimal-string-alignment distance, ignoring case: the fewest one-character insertions,
// deletions, substitutions and swaps of two neighbours from a to b (BSLMRBC is one from BSLMBRC).
std::size_t edit_distance(std::string_view a, std::string_view b);
// The candidate within two edits of `name`, the nearest; "" when none is, or two are equally near.
std::string nearest_name(std::string_view name, const std::vector<std::string>& candidates);

} // namespace sortlast
