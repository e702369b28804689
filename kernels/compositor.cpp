#include "compositor.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

ProcessorCompositor::ProcessorCompositor(const Method& method, const BinarySwapSchedule& schedule,
                                         int rank, Image subimage)
    : method_(method), schedule_(schedule), rank_(rank), image_(std::move(subimage)),
      owned_(Region::whole(schedule.width(), schedule.height())), br_(owned_.bounds()), mbr_(0) {
  if (image_.width() != schedule.width() || image_.height() != schedule.height())
    throw std::invalid_argument(fmt::format("subimage {}: size {} x {}, the screen is {} x {}",
                                            rank, image_.width(), image_.height(), schedule.width(),
                                            schedule.height()));
  if (rank < 0 || rank >= schedule.processors())
    throw std::invalid_argument(
        fmt::format("rank {} outside [0, {})", rank, schedule.processors()));
  validate_image(image_, fmt::format("subimage {}", rank));
}

WorkCounters ProcessorCompositor::prepare() {
  WorkCounters c;
  if (method_.rect == RectMode::Single) {
    br_ = compute_br(image_, owned_, c);
  } else if (method_.rect == RectMode::Multiple) {
    mbr_ = compute_mbr(image_, owned_, c);
    br_ = hull(mbr_, owned_);
  }
  return c;
}

Message ProcessorCompositor::pack(int stage, WorkCounters& counters) const {
  const StageStep st = schedule_.step(rank_, stage);
  Message m;
  m.footprint = make_footprint(st.sent, method_.rect, br_, mbr_);
  if (method_.codec == Codec::Rle) {
    m.rle = rle_encode(image_, m.footprint, counters);
    m.payload_bytes = m.rle.bytes();
  } else {
    m.raw.reserve(static_cast<std::size_t>(m.footprint.pixels));
    for (const RowSegment& s : m.footprint.segments) {
      const Pixel* row = image_.row(s.y);
      m.raw.insert(m.raw.end(), row + s.x0, row + s.x1);
    }
    m.payload_bytes = m.footprint.pixels * static_cast<std::uint64_t>(kPixelBytes);
    counters.copied += m.footprint.pixels;
    counters.bytes_produced += m.payload_bytes;
  }
  m.header_bytes = kMessageFixedHeaderBytes + geometry_bytes(method_.rect, m.footprint);
  counters.bytes_produced += m.header_bytes;
  return m;
}

void ProcessorCompositor::absorb(int stage, const Message& message, WorkCounters& counters) {
  const StageStep st = schedule_.step(rank_, stage);
  for (const RowSegment& s : message.footprint.segments) {
    if (!st.kept.contains_row(s.y) || s.x0 < st.kept.x0 || s.x1 > st.kept.x1)
      throw std::invalid_argument(fmt::format(
          "processor {} stage {}: received segment row {} [{}, {}) lies outside the kept region",
          rank_, stage, s.y, s.x0, s.x1));
  }
  if (method_.codec == Codec::Rle) {
    rle_decode_composite(message.rle, message.footprint, image_, st.partner_depth, counters);
  } else {
    if (message.raw.size() != message.footprint.pixels)
      throw std::invalid_argument(
          fmt::format("processor {} stage {}: message carries {} pixels, its footprint {}", rank_,
                      stage, message.raw.size(), message.footprint.pixels));
    const Pixel* next = message.raw.data();
    for (const RowSegment& s : message.footprint.segments) {
      const auto w = static_cast<std::size_t>(s.width());
      composite_span(image_.row(s.y) + s.x0, next, w, st.partner_depth);
      next += w;
    }
    counters.composited += message.footprint.pixels;
  }
  update_rectangles(st.kept, message.footprint, counters);
  owned_ = st.kept;
}

void ProcessorCompositor::update_rectangles(const Region& kept, const Footprint& received,
                                            WorkCounters& counters) {
  if (method_.rect == RectMode::Single) {
    // O(1): what I keep of my rectangle, joined with the partner's (clipped when sent).
    br_ = unite(intersect(br_, kept.bounds()), received.bounds);
    counters.rows_updated += 1;
  } else if (method_.rect == RectMode::Multiple) {
    // O(rows): clip my spans to the kept region, clear rows I gave away, join the partner's.
    for (int j = 0; j < owned_.rows; ++j) {
      const int y = owned_.row_y(j);
      mbr_[y] = kept.contains_row(y) ? intersect(mbr_[y], kept.x0, kept.x1) : Span{};
    }
    for (const RowSegment& s : received.segments)
      mbr_[s.y] = unite(mbr_[s.y], Span{s.x0, s.x1});
    br_ = hull(mbr_, kept);
    counters.rows_updated += static_cast<std::uint64_t>(owned_.rows) + received.segments.size();
  }
}

} // namespace sortlast
