#pragma once
// A naive packer for binary swap, written from the documentation rather than from the kernels:
// which pixels are non-blank (a != 0) is all that the message sizes depend on, so it follows one
// boolean per pixel per processor through the stages, with per-pixel loops only.
//
//   * regions (region.hpp): the whole screen, halved at every stage; block splitting cuts x at
//     odd stages and y at even ones (the low half gets the extra column or row), interleaved
//     splitting gives the even-indexed rows to the low half and the odd ones to the high half;
//     processor r keeps the high half at stage k when bit k-1 of r is set;
//   * non-blank after compositing: over keeps a pixel non-blank when either side is;
//   * rectangles (bounding.hpp): the BR is the bounds of the non-blank pixels, kept as what is
//     left of it in the kept region's bounds joined with the bounds of each received footprint;
//     the MBR is one span per row, clipped to the kept columns and joined with what came;
//   * header bytes (wire.hpp): 16 fixed, plus none, four int32 (BR) or two int32 of row range
//     plus two int32 per row of that range (MBR);
//   * payload (message.hpp, rle.hpp): 16 bytes per footprint pixel raw; RLE has 8 bytes per run
//     and 16 per non-blank pixel, a run being blanks then non-blanks, runs separated by blanks.
#include "compositing/image.hpp"
#include "compositing/method.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace sortlast::naive {

struct PackedSizes {
  std::uint64_t header = 0, payload = 0, footprint_pixels = 0;
};

struct PackerResult {
  // [rank][stage - 1]: the one message of binary swap
  std::vector<std::vector<PackedSizes>> sent;
  std::vector<bool> final_nonblank; // y * w + x: non-blank in the final image
};

namespace detail {
// A region as its columns and its list of rows.
struct Rows {
  int x0 = 0, x1 = 0;
  std::vector<int> ys;
};
struct Box {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0; // [x0, x1) x [y0, y1), empty when x1 <= x0 or y1 <= y0
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool has(int x, int y) const { return !empty() && x >= x0 && x < x1 && y >= y0 && y < y1; }
};
inline Box join(const Box& a, const Box& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}
inline Box meet(const Box& a, const Box& b) {
  Box r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  return r.empty() ? Box{} : r;
}
inline Box bounds(const Rows& r) {
  if (r.ys.empty() || r.x1 <= r.x0) return {};
  return {r.x0, *std::min_element(r.ys.begin(), r.ys.end()), r.x1,
          *std::max_element(r.ys.begin(), r.ys.end()) + 1};
}
inline void halve(const Rows& r, bool block, int stage, Rows& low, Rows& high) {
  low = high = r;
  if (!block) {
    low.ys.clear();
    high.ys.clear();
    for (std::size_t j = 0; j < r.ys.size(); ++j)
      (j % 2 == 0 ? low : high).ys.push_back(r.ys[j]);
  } else if (stage % 2 == 1) { // x
    const int w = r.x1 - r.x0, lw = (w + 1) / 2;
    low.x1 = r.x0 + lw;
    high.x0 = r.x0 + lw;
  } else { // y
    const std::size_t lh = (r.ys.size() + 1) / 2;
    low.ys.assign(r.ys.begin(), r.ys.begin() + static_cast<std::ptrdiff_t>(lh));
    high.ys.assign(r.ys.begin() + static_cast<std::ptrdiff_t>(lh), r.ys.end());
  }
}
} // namespace detail

inline PackerResult pack_binary_swap(const Method& m, const std::vector<Image>& subimages) {
  using namespace detail;
  if (m.schedule != "bswap-block" && m.schedule != "bswap-interleaved")
    throw std::invalid_argument("naive packer: binary swap only");
  if (m.codec != Codec::None && m.codec != Codec::Rle)
    throw std::invalid_argument("naive packer: raw or RLE only");
  const int n = static_cast<int>(subimages.size());
  const int w = subimages.at(0).width(), h = subimages.at(0).height();
  int stages = 0;
  while ((1 << stages) < n)
    ++stages;
  const bool block = m.schedule == "bswap-block";
  auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };

  std::vector<std::vector<bool>> on(static_cast<std::size_t>(n));
  std::vector<Box> br(static_cast<std::size_t>(n));
  // MBR: per processor, per row, [x0, x1) (x1 <= x0: nothing)
  std::vector<std::vector<std::pair<int, int>>> spans(static_cast<std::size_t>(n));
  std::vector<Rows> owned(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    const Image& im = subimages[static_cast<std::size_t>(r)];
    auto& mask = on[static_cast<std::size_t>(r)];
    mask.assign(static_cast<std::size_t>(w) * h, false);
    auto& sp = spans[static_cast<std::size_t>(r)];
    sp.assign(static_cast<std::size_t>(h), {0, 0});
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (im.at(x, y).a != 0.0f) {
          mask[at(x, y)] = true;
          br[static_cast<std::size_t>(r)] =
              join(br[static_cast<std::size_t>(r)], {x, y, x + 1, y + 1});
          auto& s = sp[static_cast<std::size_t>(y)];
          s = s.second <= s.first ? std::make_pair(x, x + 1)
                                  : std::make_pair(std::min(s.first, x), std::max(s.second, x + 1));
        }
    owned[static_cast<std::size_t>(r)].x0 = 0;
    owned[static_cast<std::size_t>(r)].x1 = w;
    for (int y = 0; y < h; ++y)
      owned[static_cast<std::size_t>(r)].ys.push_back(y);
  }

  PackerResult out;
  out.sent.assign(static_cast<std::size_t>(n), {});
  for (int k = 1; k <= stages; ++k) {
    std::vector<Rows> kept(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
      Rows low, high;
      halve(owned[static_cast<std::size_t>(r)], block, k, low, high);
      kept[static_cast<std::size_t>(r)] = ((r >> (k - 1)) & 1) ? high : low;
    }
    // what each processor sends: its partner's kept region, through its rectangle mode
    struct Sent {
      std::vector<std::pair<int, int>> pixels; // (x, y) in walking order
      Box bounds;
      std::vector<std::pair<int, int>> row_spans; // per screen row: the footprint's segment
    };
    std::vector<Sent> sent(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
      const Rows& region = kept[static_cast<std::size_t>(r ^ (1 << (k - 1)))];
      Sent& s = sent[static_cast<std::size_t>(r)];
      s.row_spans.assign(static_cast<std::size_t>(h), {0, 0});
      int first_j = -1, last_j = -1;
      for (std::size_t j = 0; j < region.ys.size(); ++j) {
        const int y = region.ys[j];
        int row_first = -1, row_last = -1;
        for (int x = region.x0; x < region.x1; ++x) {
          bool in = true;
          if (m.rect == RectMode::Single) in = br[static_cast<std::size_t>(r)].has(x, y);
          if (m.rect == RectMode::Multiple) {
            const auto& sp = spans[static_cast<std::size_t>(r)][static_cast<std::size_t>(y)];
            in = x >= sp.first && x < sp.second;
          }
          if (!in) continue;
          s.pixels.emplace_back(x, y);
          s.bounds = join(s.bounds, {x, y, x + 1, y + 1});
          if (row_first < 0) row_first = x;
          row_last = x;
        }
        if (row_first >= 0) {
          s.row_spans[static_cast<std::size_t>(y)] = {row_first, row_last + 1};
          if (first_j < 0) first_j = static_cast<int>(j);
          last_j = static_cast<int>(j);
        }
      }
      PackedSizes sz;
      sz.footprint_pixels = s.pixels.size();
      sz.header = 16;
      if (m.rect == RectMode::Single) sz.header += 16;
      if (m.rect == RectMode::Multiple)
        sz.header += 8 + (first_j < 0 ? 0 : 8 * static_cast<std::uint64_t>(last_j - first_j + 1));
      if (m.codec == Codec::None) {
        sz.payload = 16 * s.pixels.size();
      } else {
        std::uint64_t runs = 0, nonblank = 0;
        bool previous_on = false;
        for (std::size_t i = 0; i < s.pixels.size(); ++i) {
          const bool p = on[static_cast<std::size_t>(r)][at(s.pixels[i].first, s.pixels[i].second)];
          if (p) {
            ++nonblank;
            if (i == 0 || !previous_on) ++runs; // a run's non-blank part begins
          }
          previous_on = p;
        }
        if (!s.pixels.empty() && !previous_on) ++runs; // trailing blanks: a run of its own
        sz.payload = 8 * runs + 16 * nonblank;
      }
      out.sent[static_cast<std::size_t>(r)].push_back(sz);
    }
    // receive: the partner's non-blank pixels join mine on what I keep
    std::vector<std::vector<bool>> next_on = on;
    for (int r = 0; r < n; ++r) {
      const int p = r ^ (1 << (k - 1));
      const Rows& K = kept[static_cast<std::size_t>(r)];
      auto& mine = next_on[static_cast<std::size_t>(r)];
      std::fill(mine.begin(), mine.end(), false);
      for (const int y : K.ys)
        for (int x = K.x0; x < K.x1; ++x)
          mine[at(x, y)] = on[static_cast<std::size_t>(r)][at(x, y)] ||
                           on[static_cast<std::size_t>(p)][at(x, y)];
      const Sent& got = sent[static_cast<std::size_t>(p)];
      if (m.rect == RectMode::Single)
        br[static_cast<std::size_t>(r)] =
            join(meet(br[static_cast<std::size_t>(r)], bounds(K)), got.bounds);
      if (m.rect == RectMode::Multiple) {
        auto& sp = spans[static_cast<std::size_t>(r)];
        std::vector<std::pair<int, int>> next(static_cast<std::size_t>(h), {0, 0});
        for (const int y : K.ys) {
          auto s = sp[static_cast<std::size_t>(y)];
          s = {std::max(s.first, K.x0), std::min(s.second, K.x1)};
          if (s.second <= s.first) s = {0, 0};
          const auto g = got.row_spans[static_cast<std::size_t>(y)];
          if (g.second > g.first)
            s = s.second <= s.first
                    ? g
                    : std::make_pair(std::min(s.first, g.first), std::max(s.second, g.second));
          next[static_cast<std::size_t>(y)] = s;
        }
        sp = next;
      }
    }
    on = next_on;
    owned = kept;
  }
  out.final_nonblank.assign(static_cast<std::size_t>(w) * h, false);
  for (int r = 0; r < n; ++r)
    for (const int y : owned[static_cast<std::size_t>(r)].ys)
      for (int x = owned[static_cast<std::size_t>(r)].x0; x < owned[static_cast<std::size_t>(r)].x1;
           ++x)
        out.final_nonblank[at(x, y)] = on[static_cast<std::size_t>(r)][at(x, y)];
  return out;
}

} // namespace sortlast::naive
