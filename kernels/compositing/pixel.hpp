#pragma once
// A pixel as the reference study accounts for it: RGB colour and opacity, four float32 values,
// 16 bytes. Colour is premultiplied (associated) by opacity, so "over" needs no division.

namespace sortlast {

struct Pixel {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 0.0f;
};
static_assert(sizeof(Pixel) == 16, "the study's accounting needs 16-byte pixels");

constexpr int kPixelBytes = static_cast<int>(sizeof(Pixel));

// A blank pixel has opacity 0. Validated images are premultiplied, so their colour is 0 too,
// and "blank over x" and "x over blank" both return x exactly: skipping blanks is lossless.
inline bool is_blank(const Pixel& p) {
  return p.a == 0.0f;
}

inline bool operator==(const Pixel& x, const Pixel& y) {
  return x.r == y.r && x.g == y.g && x.b == y.b && x.a == y.a;
}
inline bool operator!=(const Pixel& x, const Pixel& y) {
  return !(x == y);
}

} // namespace sortlast
