#include "compositing/sparse_image.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include <istream>
#include <ostream>
#include <stdexcept>

namespace sortlast {

SparseSubimage SparseSubimage::from_rect(int width, int height, const Rect& rect,
                                         const Pixel* rect_pixels) {
  SparseSubimage s;
  s.width_ = width;
  s.height_ = height;
  if (rect.empty()) return s;
  const int rw = rect.x1 - rect.x0;
  // find the spans and the bounding rectangle inside the rendered rectangle
  std::vector<Span> spans(static_cast<std::size_t>(rect.y1 - rect.y0));
  WorkCounters unused;
  Rect br = Rect::empty_rect();
  for (int y = rect.y0; y < rect.y1; ++y) {
    const Pixel* row = rect_pixels + static_cast<std::size_t>(y - rect.y0) * rw;
    Span local = scan_row(row, 0, rw, unused);
    if (!local.empty()) {
      local = {local.x0 + rect.x0, local.x1 + rect.x0};
      br = unite(br, Rect{local.x0, y, local.x1, y + 1});
    }
    spans[static_cast<std::size_t>(y - rect.y0)] = local;
  }
  s.br_ = br;
  if (br.empty()) return s;
  for (int y = br.y0; y < br.y1; ++y) {
    const Span sp = spans[static_cast<std::size_t>(y - rect.y0)];
    s.spans_.push_back(sp);
    s.offsets_.push_back(s.pixels_.size());
    const Pixel* row = rect_pixels + static_cast<std::size_t>(y - rect.y0) * rw;
    if (!sp.empty())
      s.pixels_.insert(s.pixels_.end(), row + (sp.x0 - rect.x0), row + (sp.x1 - rect.x0));
  }
  return s;
}

SparseSubimage SparseSubimage::from_image(const Image& image) {
  return from_rect(image.width(), image.height(), Rect{0, 0, image.width(), image.height()},
                   image.pixels().data());
}

Span SparseSubimage::span(int y) const {
  if (br_.empty() || y < br_.y0 || y >= br_.y1) return {};
  return spans_[static_cast<std::size_t>(y - br_.y0)];
}

const Pixel* SparseSubimage::span_pixels(int y) const {
  if (span(y).empty()) return nullptr;
  return pixels_.data() + offsets_[static_cast<std::size_t>(y - br_.y0)];
}

std::uint64_t SparseSubimage::nonblank() const {
  std::uint64_t n = 0;
  for (const Pixel& p : pixels_)
    n += !is_blank(p);
  return n;
}

void SparseSubimage::validate(const std::string& what) const {
  for (int y = br_.y0; y < br_.y1 && !br_.empty(); ++y) {
    const Span sp = span(y);
    const Pixel* px = span_pixels(y);
    for (int x = sp.x0; x < sp.x1; ++x, ++px)
      if (const char* problem = pixel_problem(*px))
        throw std::invalid_argument(fmt::format("{}: pixel ({}, {}) = ({}, {}, {}, {}): {}", what,
                                                x, y, px->r, px->g, px->b, px->a, problem));
  }
}

RowSpans SparseSubimage::scan_mbr(WorkCounters& counters) const {
  RowSpans mbr(height_);
  for (int y = 0; y < height_; ++y) {
    const Span sp = span(y);
    const Pixel* px = span_pixels(y);
    int first = sp.x0, last = sp.x1 - 1;
    while (first < sp.x1 && is_blank(px[first - sp.x0]))
      ++first;
    while (last > first && is_blank(px[last - sp.x0]))
      --last;
    if (sp.empty() || first == sp.x1) { // scan_row found nothing: it looked at the whole row
      counters.scanned += static_cast<std::uint64_t>(width_);
      continue;
    }
    // scan_row: the blanks before `first` and the pixel there, then from the right end down to
    // `last` (that pixel only once when first == last)
    counters.scanned += static_cast<std::uint64_t>(first + 1 + (width_ - last)) - (last == first);
    mbr[y] = {first, last + 1};
  }
  return mbr;
}

Image SparseSubimage::to_dense() const {
  Image im(width_, height_);
  for (int y = br_.y0; y < br_.y1 && !br_.empty(); ++y) {
    const std::size_t j = static_cast<std::size_t>(y - br_.y0);
    const Span sp = spans_[j];
    if (!sp.empty())
      std::copy_n(pixels_.begin() + static_cast<long>(offsets_[j]), sp.width(), im.row(y) + sp.x0);
  }
  return im;
}

namespace {
template <class T> void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T> T get(std::istream& in) {
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v))
    throw std::runtime_error("sparse subimage: truncated stream");
  return v;
}
} // namespace

void SparseSubimage::write(std::ostream& out) const {
  put<std::int32_t>(out, width_);
  put<std::int32_t>(out, height_);
  for (int v : {br_.x0, br_.y0, br_.x1, br_.y1})
    put<std::int32_t>(out, v);
  put<std::uint64_t>(out, spans_.size());
  for (const Span& s : spans_) {
    put<std::int32_t>(out, s.x0);
    put<std::int32_t>(out, s.x1);
  }
  put<std::uint64_t>(out, pixels_.size());
  out.write(reinterpret_cast<const char*>(pixels_.data()),
            static_cast<std::streamsize>(pixels_.size() * sizeof(Pixel)));
}

SparseSubimage SparseSubimage::read(std::istream& in) {
  SparseSubimage s;
  s.width_ = get<std::int32_t>(in);
  s.height_ = get<std::int32_t>(in);
  if (s.width_ < 1 || s.width_ > kMaxImageSide || s.height_ < 1 || s.height_ > kMaxImageSide)
    throw std::runtime_error("sparse subimage: bad screen size");
  s.br_.x0 = get<std::int32_t>(in);
  s.br_.y0 = get<std::int32_t>(in);
  s.br_.x1 = get<std::int32_t>(in);
  s.br_.y1 = get<std::int32_t>(in);
  const auto rows = get<std::uint64_t>(in);
  const bool br_ok = s.br_.empty()
                         ? rows == 0
                         : (s.br_.x0 >= 0 && s.br_.y0 >= 0 && s.br_.x1 <= s.width_ &&
                            s.br_.y1 <= s.height_ && rows == std::uint64_t(s.br_.y1 - s.br_.y0));
  if (!br_ok) throw std::runtime_error("sparse subimage: rectangle and rows disagree");
  if (s.br_.empty()) s.br_ = Rect::empty_rect();
  std::uint64_t total = 0;
  for (std::uint64_t j = 0; j < rows; ++j) {
    Span sp{get<std::int32_t>(in), 0};
    sp.x1 = get<std::int32_t>(in);
    if (!sp.empty() && (sp.x0 < s.br_.x0 || sp.x1 > s.br_.x1))
      throw std::runtime_error("sparse subimage: span outside the rectangle");
    if (sp.empty()) sp = {};
    s.spans_.push_back(sp);
    s.offsets_.push_back(total);
    total += static_cast<std::uint64_t>(sp.width());
  }
  if (get<std::uint64_t>(in) != total)
    throw std::runtime_error("sparse subimage: pixel count disagrees with spans");
  // a seekable stream must hold the pixels before they are allocated (a hostile header may
  // announce gigabytes in a few bytes)
  const std::streampos here = in.tellg();
  if (here != std::streampos(-1)) {
    in.seekg(0, std::ios::end);
    const std::streampos end = in.tellg();
    in.seekg(here);
    if (end != std::streampos(-1) && std::uint64_t(end - here) < total * sizeof(Pixel))
      throw std::runtime_error("sparse subimage: fewer bytes left than its pixels need");
  }
  s.pixels_.resize(total);
  if (!in.read(reinterpret_cast<char*>(s.pixels_.data()),
               static_cast<std::streamsize>(total * sizeof(Pixel))))
    throw std::runtime_error("sparse subimage: truncated pixels");
  return s;
}

} // namespace sortlast
