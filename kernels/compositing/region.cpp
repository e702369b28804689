#include "compositing/region.hpp"

#include <stdexcept>
#include <utility>

namespace sortlast {

void split_block(const Region& r, int axis, Region& low, Region& high) {
  low = r;
  high = r;
  if (axis == 0) {
    const int mid = r.x0 + (r.width() + 1) / 2;
    low.x1 = mid;
    high.x0 = mid;
  } else if (axis == 1) {
    const int low_rows = (r.rows + 1) / 2;
    low.rows = low_rows;
    high.y_first = r.y_first + low_rows * r.y_step;
    high.rows = r.rows - low_rows;
  } else {
    throw std::invalid_argument("split_block: axis must be 0 (x) or 1 (y)");
  }
}

void split_interleaved(const Region& r, Region& even, Region& odd) {
  even = r;
  odd = r;
  even.y_step = odd.y_step = r.y_step * 2;
  even.rows = (r.rows + 1) / 2;
  odd.rows = r.rows / 2;
  odd.y_first = r.y_first + r.y_step;
}

Region split_block_piece(const Region& r, int axis, int k, int i) {
  if (k < 1 || i < 0 || i >= k)
    throw std::invalid_argument("split_block_piece: piece outside [0, k)");
  // piece i spans [ceil(e i / k), ceil(e (i + 1) / k)) of the extent e
  const auto cut = [k](long long e, int j) { return static_cast<int>((e * j + k - 1) / k); };
  Region p = r;
  if (axis == 0) {
    p.x0 = r.x0 + cut(r.width(), i);
    p.x1 = r.x0 + cut(r.width(), i + 1);
  } else if (axis == 1) {
    const int j0 = cut(r.rows, i), j1 = cut(r.rows, i + 1);
    p.y_first = r.y_first + j0 * r.y_step;
    p.rows = j1 - j0;
  } else {
    throw std::invalid_argument("split_block_piece: axis must be 0 (x) or 1 (y)");
  }
  return p;
}

namespace {
// x with a x = 1 (mod m), for gcd(a, m) = 1 (extended Euclid).
long long inverse_mod(long long a, long long m) {
  long long g = m, x = 0, x1 = 1, a1 = a % m;
  while (a1 != 0) {
    const long long q = g / a1;
    std::swap(g, a1);
    a1 -= q * g;
    std::swap(x, x1);
    x1 -= q * x;
  }
  return ((x % m) + m) % m;
}
long long gcd(long long a, long long b) {
  while (b != 0) {
    a %= b;
    std::swap(a, b);
  }
  return a;
}
} // namespace

Region intersect(const Region& a, const Region& b) {
  Region out;
  if (a.empty() || b.empty()) return out;
  out.x0 = std::max(a.x0, b.x0);
  out.x1 = std::min(a.x1, b.x1);
  if (out.x1 <= out.x0) return Region{};
  // rows y = a.y_first (mod a.y_step) and y = b.y_first (mod b.y_step): by the Chinese
  // remainder theorem a progression of step lcm, if the residues agree modulo the gcd
  const long long s = a.y_step, t = b.y_step, g = gcd(s, t);
  const long long d = static_cast<long long>(b.y_first) - a.y_first;
  if (((d % g) + g) % g != 0) return Region{};
  const long long step = s / g * t;
  const long long tg = t / g;
  const long long m = tg == 1 ? 0 : ((d / g) % tg + tg) % tg * inverse_mod((s / g) % tg, tg) % tg;
  long long y = a.y_first + s * m; // a solution; move it to the first one in both ranges
  const long long lo = std::max(a.y_first, b.y_first);
  const long long hi = std::min(static_cast<long long>(a.row_y(a.rows - 1)),
                                static_cast<long long>(b.row_y(b.rows - 1)));
  if (y < lo)
    y += (lo - y + step - 1) / step * step;
  else
    y -= (y - lo) / step * step;
  if (y > hi) return Region{};
  out.y_first = static_cast<int>(y);
  out.y_step = static_cast<int>(step);
  out.rows = static_cast<int>((hi - y) / step + 1);
  return out;
}

} // namespace sortlast
