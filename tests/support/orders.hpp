#pragma once
// Visibility orders the tests share.
#include "compositing/schedule.hpp"

#include <vector>

namespace sortlast::testing {

// Low side in front on levels 0, 2, 3, 5, 6, ...: both depths appear at every depth of tree.
inline OrderForTree mixed_order() {
  return [](const CompositingTree& t) {
    std::vector<bool> f(static_cast<std::size_t>(t.depth()));
    for (std::size_t l = 0; l < f.size(); ++l)
      f[l] = (l % 3) != 1;
    return VisibilityOrder(f);
  };
}

} // namespace sortlast::testing
