#pragma once
// The pixels a message carries: the part of a region that survives the rectangle mode, as row
// segments in screen order. Packing, RLE and compositing all walk the same footprint, so the
// receiver places every pixel exactly where the sender took it from.
#include "compositing/bounding.hpp"
#include "compositing/method.hpp"
#include "compositing/region.hpp"

#include <cstdint>
#include <vector>

namespace sortlast {

struct RowSegment {
  int y = 0, x0 = 0, x1 = 0; // [x0, x1) on row y, never empty
  int width() const { return x1 - x0; }
};

struct Footprint {
  std::vector<RowSegment> segments;
  std::uint64_t pixels = 0;
  Rect bounds;             // hull of the segments
  int first_row_index = 0; // region row indices spanned by the segments (for wire size)
  int last_row_index = -1;
};

// None: every row of the region; Single: the region clipped to `br`; Multiple: each region row
// clipped to its span in `mbr`. O(rows of the region).
Footprint make_footprint(const Region& region, RectMode mode, const Rect& br, const RowSpans& mbr);

// Bytes the geometry adds to a message header: none for RectMode::None (the receiver knows the
// region from the schedule), four int32 for a BR, a row range plus two int32 per row for an MBR.
std::uint64_t geometry_bytes(RectMode mode, const Footprint& footprint);

} // namespace sortlast
