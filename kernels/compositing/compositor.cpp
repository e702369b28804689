#include "compositing/compositor.hpp"

#include "compositing/codecs/codec.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace sortlast {

ProcessorCompositor::ProcessorCompositor(const Method& method, const Schedule& schedule, int rank,
                                         Image subimage)
    : ProcessorCompositor(method, schedule, rank, std::move(subimage), Validated{}) {
  validate_image(image_, fmt::format("subimage {}", rank));
}

ProcessorCompositor::ProcessorCompositor(const Method& method, const Schedule& schedule, int rank,
                                         const SparseSubimage& subimage)
    : ProcessorCompositor(
          method, schedule, rank,
          (subimage.validate(fmt::format("subimage {}", rank)), subimage.to_dense()), Validated{}) {
  // to_dense wrote the rows of the subimage's BR only
  std::fill(written_rows_.begin(), written_rows_.end(), std::uint8_t{0});
  for (int y = std::max(0, subimage.br().y0); y < std::min(image_.height(), subimage.br().y1); ++y)
    written_rows_[static_cast<std::size_t>(y)] = 1;
  if (method.rect != RectMode::None) {
    prescan_mbr_ = subimage.scan_mbr(prescan_counters_);
    prescanned_ = true;
  }
}

ProcessorCompositor::ProcessorCompositor(const Method& method, const Schedule& schedule, int rank,
                                         Image subimage, Validated)
    : method_(method), schedule_(schedule), rank_(rank), image_(std::move(subimage)),
      written_rows_(static_cast<std::size_t>(image_.height()), 1),
      owned_(Region::whole(schedule.width(), schedule.height())), br_(owned_.bounds()), mbr_(0) {
  if (image_.width() != schedule.width() || image_.height() != schedule.height())
    throw std::invalid_argument(fmt::format("subimage {}: size {} x {}, the screen is {} x {}",
                                            rank, image_.width(), image_.height(), schedule.width(),
                                            schedule.height()));
  if (rank < 0 || rank >= schedule.processors())
    throw std::invalid_argument(
        fmt::format("rank {} outside [0, {})", rank, schedule.processors()));
}

const Round& ProcessorCompositor::round(int k) {
  if (round_k_ != k) {
    round_ = schedule_.round(rank_, k);
    round_k_ = k;
  }
  return round_;
}

WorkCounters ProcessorCompositor::prepare() {
  WorkCounters c;
  if (prescanned_ && owned_ == Region::whole(schedule_.width(), schedule_.height())) {
    // the whole screen's scan, done on the sparse subimage: same spans, same counters
    c = prescan_counters_;
    if (method_.rect == RectMode::Single)
      br_ = hull(prescan_mbr_, owned_);
    else {
      mbr_ = std::move(prescan_mbr_);
      br_ = hull(mbr_, owned_);
    }
    prescanned_ = false;
    return c;
  }
  if (method_.rect == RectMode::Single) {
    br_ = compute_br(image_, owned_, c);
  } else if (method_.rect == RectMode::Multiple) {
    mbr_ = compute_mbr(image_, owned_, c);
    br_ = hull(mbr_, owned_);
  }
  return c;
}

Message ProcessorCompositor::pack_one(const Region& region, WorkCounters& counters) const {
  Message m;
  m.footprint = make_footprint(region, method_.rect, br_, mbr_);
  if (method_.codec == Codec::Rle) {
    m.rle = rle_encode(image_, m.footprint, counters, &written_rows_);
    m.payload_bytes = m.rle.bytes();
  } else {
    // raw, and the byte codecs' input: the footprint's pixels packed as they are
    m.raw.reserve(static_cast<std::size_t>(m.footprint.pixels));
    for (const RowSegment& s : m.footprint.segments) {
      if (written_rows_[static_cast<std::size_t>(s.y)] == 0) { // blank: not read (rle_encode)
        m.raw.resize(m.raw.size() + static_cast<std::size_t>(s.x1 - s.x0));
        continue;
      }
      const Pixel* row = image_.row(s.y);
      m.raw.insert(m.raw.end(), row + s.x0, row + s.x1);
    }
    m.payload_bytes = m.footprint.pixels * static_cast<std::uint64_t>(kPixelBytes);
    counters.copied += m.footprint.pixels;
    if (is_byte_codec(method_.codec) && m.footprint.pixels > 0) {
      const std::uint64_t in = m.payload_bytes;
      compress_bytes(method_.codec, m.raw.data(), static_cast<std::size_t>(in), m.compressed);
      std::vector<Pixel>().swap(m.raw); // the receiver gets only the compressed block
      m.payload_bytes = m.compressed.size();
      counters.compressed(method_.codec) += in;
    }
    counters.bytes_produced += m.payload_bytes;
  }
  m.header_bytes = kMessageFixedHeaderBytes + geometry_bytes(method_.rect, m.footprint);
  counters.bytes_produced += m.header_bytes;
  return m;
}

std::vector<Message> ProcessorCompositor::pack(int k, WorkCounters& counters) {
  std::vector<Message> out;
  for (const Send& s : round(k).sends)
    out.push_back(pack_one(s.region, counters));
  return out;
}

void ProcessorCompositor::absorb(int k, const std::vector<const Message*>& received,
                                 WorkCounters& counters) {
  const Round& rd = round(k);
  if (received.size() != rd.receives.size())
    throw std::invalid_argument(fmt::format("processor {} round {}: {} messages for {} receives",
                                            rank_, k, received.size(), rd.receives.size()));
  for (std::size_t i = 0; i < received.size(); ++i) {
    const Receive& rc = rd.receives[i];
    const Message& message = *received[i];
    for (const RowSegment& s : message.footprint.segments) {
      if (!rc.region.contains_row(s.y) || s.x0 < rc.region.x0 || s.x1 > rc.region.x1)
        throw std::invalid_argument(fmt::format(
            "processor {} stage {}: received segment row {} [{}, {}) lies outside the kept region",
            rank_, k, s.y, s.x0, s.x1));
    }
    if (rc.replaces) // pixels this processor never owned: its own there are stale
      for (int j = 0; j < rc.region.rows; ++j) {
        std::fill(image_.row(rc.region.row_y(j)) + rc.region.x0,
                  image_.row(rc.region.row_y(j)) + rc.region.x1, Pixel{});
        written_rows_[static_cast<std::size_t>(rc.region.row_y(j))] = 1;
      }
    for (const RowSegment& s : message.footprint.segments) // where the message is composited
      written_rows_[static_cast<std::size_t>(s.y)] = 1;
    if (method_.codec == Codec::Rle) {
      rle_decode_composite(message.rle, message.footprint, image_, rc.depth, counters);
    } else {
      std::vector<Pixel> decompressed;
      const std::vector<Pixel>* raw = &message.raw;
      if (is_byte_codec(method_.codec) && message.footprint.pixels > 0) {
        // decompress the whole block first: a corrupt one leaves the image untouched
        decompressed.resize(static_cast<std::size_t>(message.footprint.pixels));
        const std::uint64_t out =
            message.footprint.pixels * static_cast<std::uint64_t>(kPixelBytes);
        try {
          decompress_bytes(method_.codec, message.compressed.data(), message.compressed.size(),
                           decompressed.data(), static_cast<std::size_t>(out));
        } catch (const std::runtime_error& e) {
          throw std::invalid_argument(fmt::format("processor {} stage {}: {}", rank_, k, e.what()));
        }
        counters.decompressed(method_.codec) += out;
        raw = &decompressed;
      }
      if (raw->size() != message.footprint.pixels)
        throw std::invalid_argument(
            fmt::format("processor {} stage {}: message carries {} pixels, its footprint {}", rank_,
                        k, raw->size(), message.footprint.pixels));
      const Pixel* next = raw->data();
      for (const RowSegment& s : message.footprint.segments) {
        const auto w = static_cast<std::size_t>(s.width());
        composite_span(image_.row(s.y) + s.x0, next, w, rc.depth);
        next += w;
      }
      counters.composited += message.footprint.pixels;
    }
  }
  // a processor that receives nothing this round only gives its pixels away (tree reduction):
  // its rectangles are clipped to what it keeps, work a real code would not do, so not charged
  WorkCounters rectangles;
  update_rectangles(rd.kept, received, rectangles);
  if (!received.empty()) counters += rectangles;
  // what I gave away is never read again: its memory goes back (whole pages only)
  if (!(rd.kept == owned_)) image_.discard_outside(rd.kept, written_rows_);
  owned_ = rd.kept;
}

void ProcessorCompositor::update_rectangles(const Region& kept,
                                            const std::vector<const Message*>& received,
                                            WorkCounters& counters) {
  const Region still_mine = intersect(kept, owned_);
  if (method_.rect == RectMode::Single) {
    // O(1) per message: what I keep of my rectangle, joined with the received ones (clipped
    // when sent).
    br_ = intersect(br_, still_mine.bounds());
    for (const Message* m : received)
      br_ = unite(br_, m->footprint.bounds);
    counters.rows_updated += 1;
  } else if (method_.rect == RectMode::Multiple) {
    // O(rows): clip my spans to what I keep, clear rows I gave away, join the received ones.
    std::uint64_t segments = 0;
    for (int j = 0; j < owned_.rows; ++j) {
      const int y = owned_.row_y(j);
      mbr_[y] =
          still_mine.contains_row(y) ? intersect(mbr_[y], still_mine.x0, still_mine.x1) : Span{};
    }
    for (const Message* m : received) {
      for (const RowSegment& s : m->footprint.segments)
        mbr_[s.y] = unite(mbr_[s.y], Span{s.x0, s.x1});
      segments += m->footprint.segments.size();
    }
    br_ = hull(mbr_, kept);
    counters.rows_updated += static_cast<std::uint64_t>(owned_.rows) + segments;
  }
}

} // namespace sortlast
