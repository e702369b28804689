// Textured CT-like phantoms: belly-v3 and skull-v3.
//
// Every voxel is composed in Hounsfield units by painting tissues in order over a background
// ("over" of coverages): each structure has a signed distance (negative inside, in reference
// voxels: the full-size phantom's voxel, about 0.7 mm), and its coverage of a voxel of size h
// is clamp(0.5 - d / h, 0, 1), a linear ramp over one voxel, i.e. the partial-volume value of a
// box-filtered plane. Texture is band-limited value noise: trilinear (smoothstep-weighted)
// interpolation of periodic random lattices, one lattice per octave with different prime
// periods so nothing visibly repeats, seeded through SplitMix64 (no std:: distributions).
// Octaves finer than 1.5 voxels are dropped, so a reduced-size phantom is band-limited at its
// own resolution; "scanner noise" is one octave at 1.6 voxels of the volume being built.
//
// HU used (typical portal-venous-phase abdominal CT and unenhanced head CT): air -1000, lung
// -860, fat -100, CSF 5-15, brain 30-40, muscle 50, liver 95, spleen 115, kidney cortex 190,
// portal and hepatic veins 180-190, inferior vena cava 160, aorta and arteries 260-300,
// trabecular bone 150-450 (textured), cortical bone 1150-1500, teeth 2500.
#include "scene/phantoms/phantoms_textured.hpp"

#include "compositing/synthetic.hpp"
#include "scene/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sortlast::textured {

namespace {

struct V3 {
  float x, y, z;
};
V3 operator-(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
float dot(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
float len(V3 a) {
  return std::sqrt(dot(a, a));
}
float clamp01(float v) {
  return v < 0.0f ? 0.0f : (v > 1.0f ? 1.0f : v);
}
float lerp(float a, float b, float t) {
  return a + t * (b - a);
}

// A periodic lattice (64^3) of uniform values in [-1, 1], interpolated trilinearly with
// smoothstep weights. One period spans 64 wavelengths: at the coarsest octaves more than the
// volume, at the scanner-noise octave about 100 voxels, too far apart to be seen.
class Lattice {
public:
  static constexpr int kPeriod = 64;
  explicit Lattice(std::uint64_t seed) : v_(std::size_t(kPeriod) * kPeriod * kPeriod) {
    SplitMix64 rng(seed);
    for (float& x : v_)
      x = rng.uniform() * 2.0f - 1.0f;
  }
  float at(float x, float y, float z) const {
    const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    const float tx = x - fx, ty = y - fy, tz = z - fz;
    const float ux = tx * tx * (3 - 2 * tx), uy = ty * ty * (3 - 2 * ty),
                uz = tz * tz * (3 - 2 * tz);
    constexpr int m = kPeriod - 1;
    const int x0 = int(fx) & m, y0 = int(fy) & m, z0 = int(fz) & m; // two's complement wrap
    const int x1 = (x0 + 1) & m, y1 = (y0 + 1) & m, z1 = (z0 + 1) & m;
    auto g = [&](int i, int j, int k) { return v_[(std::size_t(k) * kPeriod + j) * kPeriod + i]; };
    const float a =
        lerp(lerp(g(x0, y0, z0), g(x1, y0, z0), ux), lerp(g(x0, y1, z0), g(x1, y1, z0), ux), uy);
    const float b =
        lerp(lerp(g(x0, y0, z1), g(x1, y0, z1), ux), lerp(g(x0, y1, z1), g(x1, y1, z1), ux), uy);
    return lerp(a, b, uz);
  }

private:
  std::vector<float> v_;
};

// Value-noise channels: each channel is an independent field; fbm sums octaves of halving
// wavelength (in reference voxels), dropping those finer than 1.5 voxels of size h. Each
// channel's lattice is shifted by its own random offset, so channels never align.
class Noise {
public:
  static constexpr int kChannels = 12;
  Noise(std::uint64_t seed, float h) : h_(h) {
    SplitMix64 seeds(seed ^ 0x5EED0FC7A5E5ull);
    for (int c = 0; c < kChannels; ++c) {
      lattices_.emplace_back(seeds.next());
      offsets_[c] = {seeds.uniform(0, 64), seeds.uniform(0, 64), seeds.uniform(0, 64)};
    }
  }
  float h() const { return h_; }
  // One octave of channel c at wavelength w; 0 when w is below the band limit.
  float octave(int c, V3 q, float w) const {
    if (w < 1.5f * h_) return 0.0f;
    const float s = 1.0f / w;
    const V3& o = offsets_[c];
    return lattices_[std::size_t(c)].at(q.x * s + o.x, q.y * s + o.y, q.z * s + o.z);
  }
  // Octaves w, w/2, ... (count of them), amplitudes 1, 1/2, ...; in about [-1, 1].
  float fbm(int c, V3 q, float w, int count) const {
    float sum = 0, amp = 1, norm = 0;
    for (int o = 0; o < count; ++o, w *= 0.5f, amp *= 0.5f) {
      sum += amp * octave((c + o) % kChannels, q, w);
      norm += amp;
    }
    return sum / norm;
  }
  // Scanner noise: band-limited at the volume's own voxel (1.6 voxels).
  float grain(V3 q) const {
    const float s = 1.0f / (1.6f * h_);
    return lattices_[kChannels - 1].at(q.x * s, q.y * s, q.z * s);
  }

private:
  float h_;
  std::vector<Lattice> lattices_;
  V3 offsets_[kChannels]{};
};

// The voxel being composed: value (HU) and texture amplitude, painted structure by structure.
struct Paint {
  float hu = -1000.0f, tex = 0.0f;
  float h = 1.0f;
  float cov(float d) const { return clamp01(0.5f - d / h); }
  // Cover with coverage c by a tissue of value `v` and texture amplitude `t`.
  void over(float c, float v, float t = 0.0f) {
    hu += c * (v - hu);
    tex += c * (t - tex);
  }
  void tissue(float d, float v, float t = 0.0f) {
    const float c = cov(d);
    if (c > 0.0f) over(c, v, t);
  }
  // Bone: a cortical shell `cortex` thick (HU `cortical`) around textured trabecular bone
  // (`trab`, HU), the shell blended into the interior over a voxel.
  void bone(float d, float cortex, float trab, float cortical = 1150.0f) {
    const float c = cov(d);
    if (c <= 0.0f) return;
    const float inner = clamp01(0.5f - (d + cortex) / h);
    over(c, lerp(cortical, trab, inner), 0.0f);
  }
  template <class F> void bone_lazy(float d, float cortex, const F& trab) {
    if (cov(d) > 0.0f) bone(d, cortex, trab());
  }
};

// Trabecular bone (150-450 HU, textured), evaluated only where bone is painted.
struct Trabecular {
  const Noise& n;
  V3 q;
  mutable float v = -1e30f;
  float operator()() const {
    if (v < -1e29f) v = 290.0f + 150.0f * n.fbm(4, q, 9.0f, 3);
    return v;
  }
};

// Approximate signed distance to an axis-aligned ellipsoid: (e - 1) / |grad e|.
float ellipsoid(V3 q, V3 c, V3 r) {
  const float dx = (q.x - c.x) / r.x, dy = (q.y - c.y) / r.y, dz = (q.z - c.z) / r.z;
  const float e = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (e < 1e-6f) return -std::min({r.x, r.y, r.z});
  const float gx = dx / r.x, gy = dy / r.y, gz = dz / r.z;
  return (e - 1.0f) * e / std::sqrt(gx * gx + gy * gy + gz * gz);
}
// The same, or a large positive distance when q is outside the ellipsoid's box padded by pad
// (most voxels are far from most organs: this skips the arithmetic and their noise).
constexpr float kFar = 1e9f;
float ellipsoid_near(V3 q, V3 c, V3 r, float pad) {
  if (std::fabs(q.x - c.x) > r.x + pad || std::fabs(q.y - c.y) > r.y + pad ||
      std::fabs(q.z - c.z) > r.z + pad)
    return kFar;
  return ellipsoid(q, c, r);
}
// Same in the xy plane (an elliptic cylinder along z).
float ellipse(float x, float y, float cx, float cy, float rx, float ry) {
  const float dx = (x - cx) / rx, dy = (y - cy) / ry;
  const float e = std::sqrt(dx * dx + dy * dy);
  if (e < 1e-6f) return -std::min(rx, ry);
  const float gx = dx / rx, gy = dy / ry;
  return (e - 1.0f) * e / std::sqrt(gx * gx + gy * gy);
}
// Signed distance to a box of half sizes b centred at c.
float box(V3 q, V3 c, V3 b) {
  const float dx = std::fabs(q.x - c.x) - b.x, dy = std::fabs(q.y - c.y) - b.y,
              dz = std::fabs(q.z - c.z) - b.z;
  const float ox = std::max(dx, 0.0f), oy = std::max(dy, 0.0f), oz = std::max(dz, 0.0f);
  return std::sqrt(ox * ox + oy * oy + oz * oz) + std::min(std::max({dx, dy, dz}), 0.0f);
}

// A tapered tube between two points (vessels, bowel, ribs as segments).
struct Segment {
  V3 a, b;
  float ra, rb;
  float hu;
  float zlo = 0, zhi = 0, xlo = 0, xhi = 0, ylo = 0, yhi = 0; // bounds, padded
  float distance(V3 q) const {
    const V3 ab = b - a, aq = q - a;
    const float t = clamp01(dot(aq, ab) / std::max(dot(ab, ab), 1e-6f));
    const V3 p{a.x + t * ab.x, a.y + t * ab.y, a.z + t * ab.z};
    return len(q - p) - lerp(ra, rb, t);
  }
  bool near(V3 q) const {
    return q.x >= xlo && q.x <= xhi && q.y >= ylo && q.y <= yhi && q.z >= zlo && q.z <= zhi;
  }
};

// A vessel tree as a list of segments, with bounds padded by `pad`.
class Tubes {
public:
  void add(V3 a, V3 b, float ra, float rb, float hu) { segments_.push_back({a, b, ra, rb, hu}); }
  // Polyline through points with radius tapering from r0 to r1.
  void path(const std::vector<V3>& pts, float r0, float r1, float hu) {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const float t0 = float(i) / float(pts.size() - 1), t1 = float(i + 1) / float(pts.size() - 1);
      add(pts[i], pts[i + 1], lerp(r0, r1, t0), lerp(r0, r1, t1), hu);
    }
  }
  void finish(float pad) {
    for (Segment& s : segments_) {
      const float r = std::max(s.ra, s.rb) + pad;
      s.xlo = std::min(s.a.x, s.b.x) - r;
      s.xhi = std::max(s.a.x, s.b.x) + r;
      s.ylo = std::min(s.a.y, s.b.y) - r;
      s.yhi = std::max(s.a.y, s.b.y) + r;
      s.zlo = std::min(s.a.z, s.b.z) - r;
      s.zhi = std::max(s.a.z, s.b.z) + r;
    }
  }
  // The segments whose bounds meet the slice at z.
  std::vector<const Segment*> at_slice(float z) const {
    std::vector<const Segment*> out;
    for (const Segment& s : segments_)
      if (z >= s.zlo && z <= s.zhi) out.push_back(&s);
    return out;
  }

private:
  std::vector<Segment> segments_;
};

// Paints the tubes of a slice list that are near q: the lowest distance wins its own value.
void paint_tubes(Paint& m, const std::vector<const Segment*>& list, V3 q) {
  float best = 1e30f, hu = 0;
  for (const Segment* s : list) {
    if (!s->near(q)) continue;
    const float d = s->distance(q);
    if (d < best) {
      best = d;
      hu = s->hu;
    }
  }
  if (best < 1e29f) m.tissue(best, hu);
}

// Worm-like tubes from two noise fields: |(n1, n2)| < r is a tube along the intersection of
// their zero sets (bowel loops, liver vessels, lung vessels, sulci). Returns an approximate
// distance in reference voxels (gradient of a value-noise octave ~ 2 / wavelength).
float noise_tube(const Noise& n, int c, V3 q, float w, float r) {
  const float a = n.octave(c, q, w), b = n.octave(c + 1, q, w);
  return (std::sqrt(a * a + b * b) - r) * w * 0.5f;
}

// ---------------------------------------------------------------------------------------------
// belly-v3: an abdomen from the lung bases (top slices) to the hip joints, z up (superior), y
// posterior, x the patient's left. Reference frame: 512 x 512 x 730 voxels centred at 0.
class Belly {
public:
  Belly(std::uint64_t seed, float h) : n_(seed, h), h_(h) {
    // aorta with its branches (~280 HU), veins (~160-190 HU); radii in reference voxels
    const float ax = 18, ay = 62;
    arteries_.path({{ax, ay, 380}, {ax, ay, 200}, {ax + 2, ay - 4, 0}, {ax, ay - 6, -160}}, 15, 12,
                   285);
    for (float s : {-1.0f, 1.0f}) {
      arteries_.path({{ax, ay - 6, -160},
                      {ax + s * 60, ay - 8, -260},
                      {s * 105, 35, -330},
                      {s * 125, 10, -380}},
                     8.5f, 6.5f, 280); // common and external iliac
      arteries_.path({{ax + s * 60, ay - 8, -260}, {s * 70, 95, -320}, {s * 60, 110, -370}}, 5,
                     3.5f, 275); // internal iliac
      arteries_.path({{ax, ay, 122}, {s * 50, ay + 10, 122}, {s * 88, 78, 118}}, 4.2f, 3.5f,
                     280); // renal arteries
      veins_.path({{-28, 70, 126}, {s * 50, 64, 126}, {s * 86, 74, 122}}, 6, 5, 175); // renal
      veins_.path(
          {{-28, 64, -170}, {-28 + s * 55, 50, -265}, {s * 100, 25, -335}, {s * 122, 5, -380}}, 9,
          7, 155); // iliac veins
    }
    veins_.path({{-28, 72, 380}, {-30, 70, 200}, {-28, 66, 0}, {-28, 64, -170}}, 15, 13,
                160); // inferior vena cava
    // celiac trunk, hepatic and splenic arteries
    arteries_.path({{ax, ay - 14, 200}, {ax, 20, 205}}, 4, 3.5f, 280);
    arteries_.path({{ax, 20, 205}, {-40, 5, 210}, {-90, 0, 220}}, 3.5f, 2.5f, 275);
    arteries_.path({{ax, 20, 205}, {60, 30, 215}, {105, 55, 215}}, 3.5f, 3, 275);
    // superior mesenteric artery and its jejunal, ileal, ileocolic and middle colic branches
    arteries_.path(
        {{ax, ay - 14, 165}, {ax, 25, 140}, {10, -20, 60}, {0, -45, -40}, {-25, -65, -140}}, 4.5f,
        2.5f, 280);
    arteries_.path({{10, -20, 60}, {60, -60, 50}, {110, -70, 20}}, 3, 2, 270);
    arteries_.path({{5, -35, 10}, {70, -90, -30}, {120, -80, -70}}, 2.8f, 2, 270);
    arteries_.path({{0, -45, -40}, {50, -100, -110}, {90, -100, -160}}, 2.6f, 2, 270);
    arteries_.path({{0, -45, -40}, {-80, -70, -90}, {-140, -50, -120}}, 2.8f, 2, 270);
    arteries_.path({{12, 0, 110}, {-20, -70, 130}, {-60, -120, 120}}, 2.6f, 2, 270);
    // inferior mesenteric artery
    arteries_.path({{ax, ay - 12, -70}, {55, 25, -150}, {75, 5, -230}, {40, -10, -300}}, 3, 2, 270);
    // portal vein with the superior mesenteric and splenic veins (~190 HU)
    veins_.path({{-10, 5, 140}, {-50, 10, 170}, {-95, 10, 200}}, 8, 7, 190);
    veins_.path({{-10, 5, 140}, {-12, -25, 60}, {-20, -50, -40}, {-40, -70, -140}}, 6, 3.5f, 180);
    veins_.path({{-10, 5, 140}, {50, 40, 160}, {110, 60, 190}}, 5.5f, 5, 180);
    arteries_.finish(2.0f * h);
    veins_.finish(2.0f * h);
    // colon: ascending (patient's right), transverse, descending, sigmoid; gas and faeces
    colon_.path({{-150, -20, -220},
                 {-160, 0, -100},
                 {-155, -20, 60},
                 {-130, -60, 130},
                 {-40, -130, 120},
                 {60, -120, 130},
                 {140, -50, 150},
                 {165, 10, 80},
                 {165, 20, -80},
                 {150, 0, -200},
                 {80, -40, -270},
                 {10, -30, -300}},
                28, 22, 0);
    colon_.finish(8.0f + 2.0f * h);
    // ribs 8-12 on both sides: arcs around the body wall, sloping down anteriorly
    for (int i = 0; i < 5; ++i)
      rib_z_[i] = 360.0f - 48.0f * i;
    for (int i = 0; i <= 4 * 365; ++i) { // half-voxel steps of the reference frame
      const float zr = (i * 0.5f - 365.0f) / 365.0f;
      rx_.push_back(232.0f * (1.0f + 0.04f * std::sin(3.14159f * zr) - 0.05f * zr * zr));
      yc_.push_back(112.0f + 10.0f * std::sin(3.14159f * (zr + 0.2f))); // lordosis
    }
  }

  float hu(V3 q, const std::vector<const Segment*>& art, const std::vector<const Segment*>& ven,
           const std::vector<const Segment*>& col) const {
    Paint m;
    m.h = h_;
    // body outline: an ellipse flattened at the back, wider at the hips
    // (deep inside, the outline's and the fat's noise cannot reach: skip them)
    const float ybody = std::min(q.y, 120.0f + 0.6f * (q.y - 120.0f));
    const float rx0 = rx_of(q.z);
    float rx = rx0, cavity = ellipse(q.x, ybody, 0, -8, rx0, 178.0f) + 70.0f;
    if (cavity > -12.0f - 2.0f * h_) {
      rx = rx0 + 6.0f * n_.octave(0, q, 90.0f);
      const float ry = 178.0f + 6.0f * n_.octave(1, q, 90.0f);
      const float body = ellipse(q.x, ybody, 0, -8, rx, ry);
      if (body > 2.0f * h_) return -1000.0f + 8.0f * n_.grain(q);
      m.tissue(body, 40.0f, 8.0f); // skin
      const float fat_thickness = 26.0f + 10.0f * n_.octave(2, q, 70.0f);
      m.tissue(body + 3.0f, -100.0f, 12.0f); // subcutaneous fat
      const float wall = body + 3.0f + fat_thickness;
      m.tissue(wall, 52.0f, 10.0f); // abdominal wall muscle
      cavity = wall + 13.0f;        // peritoneal cavity: visceral fat
    }
    m.tissue(cavity, -95.0f, 15.0f);
    const float yc = spine_y(q.z);
    // posterior muscles: erector spinae and psoas
    for (float s : {-1.0f, 1.0f}) {
      if (std::fabs(q.x - s * 48.0f) < 50.0f && std::fabs(q.y - yc - 78.0f) < 44.0f)
        m.tissue(ellipse(q.x, q.y, s * 48.0f, yc + 78.0f, 40.0f, 34.0f), 50.0f, 10.0f);
      if (q.z < 130.0f && std::fabs(q.x - s * 70.0f) < 50.0f && std::fabs(q.y - yc) < 45.0f) {
        const float pr = 12.0f + 20.0f * clamp01((130.0f - q.z) / 300.0f);
        m.tissue(ellipse(q.x, q.y, s * (40.0f + pr), yc - 5.0f, pr, pr * 0.9f), 50.0f, 10.0f);
      }
    }
    // small bowel: worm-like loops (wall ~45 HU, fluid, gas) in the lower two thirds
    const float bowel_region =
        ellipsoid_near(q, {0, -50, -60}, {175, 120, 230}, 0.0f); // anterior-central abdomen
    if (bowel_region < 0.0f && cavity < 0.0f) {
      // two families of loops; contents fluid or gas
      const float d =
          std::min(noise_tube(n_, 3, q, 60.0f, 0.42f), noise_tube(n_, 8, q, 50.0f, 0.42f));
      if (d < 2.0f * h_) {
        m.tissue(d, 45.0f, 10.0f);
        const float lumen = d + 3.5f;
        if (lumen < 2.0f * h_) {
          const float gas = n_.octave(5, q, 40.0f);
          m.tissue(lumen, gas > 0.15f ? -1000.0f : 15.0f, 8.0f);
        }
      }
    }
    // colon with mottled faeces and gas pockets
    if (!col.empty()) {
      float best = 1e30f;
      for (const Segment* s : col)
        if (s->near(q)) best = std::min(best, s->distance(q));
      if (best < 2.0f * h_) {
        m.tissue(best, 45.0f, 10.0f);
        const float mottle = n_.fbm(6, q, 14.0f, 2);
        const float gas_side = clamp01((-20.0f - q.y) / 40.0f); // gas rises anteriorly
        m.tissue(best + 3.5f, mottle + gas_side > 0.45f ? -1000.0f : -250.0f + 350.0f * mottle,
                 30.0f);
      }
    }
    // solid organs
    const float pad = 12.0f + 2.0f * h_; // more than any noise displacement of a surface
    float liver = ellipsoid_near(q, {-105, -5, 215}, {135, 140, 165}, pad);
    if (liver < kFar) liver += 6.0f * n_.octave(2, q, 60.0f);
    if (liver < 2.0f * h_) {
      m.tissue(liver, 95.0f, 8.0f);
      if (liver < -6.0f) m.tissue(noise_tube(n_, 7, q, 55.0f, 0.07f), 185.0f); // hepatic veins
    }
    m.tissue(ellipsoid_near(q, {-85, -65, 120}, {22, 26, 36}, pad), 12.0f, 4.0f); // gallbladder
    if (const float spleen = ellipsoid_near(q, {118, 75, 205}, {42, 55, 75}, pad); spleen < kFar)
      m.tissue(spleen + 4.0f * n_.octave(4, q, 50.0f), 115.0f, 8.0f);
    const float stomach = ellipsoid_near(q, {85, -55, 220}, {68, 52, 60}, pad);
    if (stomach < 2.0f * h_) {
      m.tissue(stomach, 60.0f, 8.0f);
      m.tissue(stomach + 6.0f, q.y < -70.0f + 4.0f * n_.octave(9, q, 30.0f) ? -1000.0f : 15.0f,
               6.0f); // gas above the fluid level (anterior, patient supine)
    }
    if (q.z > 120.0f && q.z < 200.0f && q.y > -10.0f && q.y < 75.0f) {
      const V3 a{-40, 20, 150}, b{110, 45, 170}; // pancreas
      const V3 ab = b - a;
      const float t = clamp01(dot(q - a, ab) / dot(ab, ab));
      const float d = len(q - V3{a.x + t * ab.x, a.y + t * ab.y, a.z + t * ab.z}) -
                      (16.0f - 6.0f * t) + 3.0f * n_.octave(8, q, 20.0f);
      m.tissue(d, 100.0f, 15.0f);
    }
    for (float s : {-1.0f, 1.0f}) { // kidneys: cortex, medulla, sinus fat, pelvis
      const V3 c{s * 95.0f, 82.0f, s > 0 ? 118.0f : 108.0f};
      const float k = ellipsoid_near(q, c, {30, 40, 62}, pad);
      if (k < 2.0f * h_) {
        m.tissue(k, 190.0f, 10.0f);
        m.tissue(k + 9.0f, 120.0f, 15.0f);
        m.tissue(ellipsoid(q, {c.x - s * 12.0f, c.y - 4.0f, c.z}, {12, 20, 30}), -60.0f, 10.0f);
        m.tissue(ellipsoid(q, {c.x - s * 14.0f, c.y - 4.0f, c.z}, {6, 10, 18}), 10.0f, 3.0f);
      }
    }
    m.tissue(ellipsoid_near(q, {0, -55, -345}, {62, 52, 48}, pad), 10.0f, 3.0f); // bladder
    // vessels
    paint_tubes(m, ven, q);
    paint_tubes(m, art, q);
    // lung bases (posterior costophrenic recesses) and the heart above the diaphragm
    if (q.z > 200.0f) {
      for (float s : {-1.0f, 1.0f}) {
        float lung = ellipsoid_near(q, {s * 112.0f, 35.0f, 440.0f}, {100, 135, 210}, pad);
        if (lung < kFar) lung += 5.0f * n_.octave(3, q, 80.0f);
        if (lung < 2.0f * h_) {
          m.tissue(lung, -860.0f, 40.0f);
          if (lung < -3.0f) m.tissue(noise_tube(n_, 10, q, 35.0f, 0.06f), 40.0f, 10.0f);
        }
      }
      const float heart = ellipsoid_near(q, {30, -55, 470}, {115, 90, 120}, pad);
      if (heart < 2.0f * h_) {
        m.tissue(heart, 100.0f, 8.0f);                                       // myocardium
        m.tissue(ellipsoid(q, {40, -60, 480}, {80, 60, 90}), 270.0f, 10.0f); // blood pool
      }
    }
    // bone: trabecular texture (150-450 HU) inside a cortical shell
    const Trabecular trab{n_, q};
    spine(m, q, yc, trab);
    ribs(m, q, rx, 178.0f, trab);
    pelvis(m, q, yc, trab);
    return m.hu + m.tex * n_.fbm(0, q, 24.0f, 2) + 12.0f * n_.grain(q);
  }

private:
  // Body half-width and the spine's centre, per slice height (precomputed: sin is slow).
  float rx_of(float z) const { return rx_[slice_index(z)]; }
  float spine_y(float z) const { return yc_[slice_index(z)]; }
  std::size_t slice_index(float z) const {
    const float t = (z + 365.0f) * 2.0f;
    return std::size_t(std::clamp(t, 0.0f, float(rx_.size() - 1)));
  }
  void spine(Paint& m, V3 q, float yc, const Trabecular& trab) const {
    if (std::fabs(q.x) > 85.0f || q.y < yc - 40.0f || q.y > yc + 120.0f) return;
    const float period = 56.0f;
    const float level = std::floor((q.z + 1000.0f) / period);
    const float zc = level * period - 1000.0f + 0.5f * period; // level centre
    const float dz = std::fabs(q.z - zc);
    // disc between bodies (~90 HU), then the body: an elliptic cylinder cut by the end plates
    m.tissue(std::max(ellipse(q.x, q.y, 0, yc, 34, 28), dz - period * 0.5f), 90.0f, 10.0f);
    const float body = std::max(ellipse(q.x, q.y, 0, yc, 33, 27), dz - 21.0f);
    m.bone_lazy(body, 3.0f, trab);
    // neural arch around the canal, spinous and transverse processes (upper part of a level)
    const float zz = q.z - zc - 6.0f;
    const float arch_z = std::fabs(zz) - 14.0f;
    if (arch_z > 2.0f * h_) return;
    const float canal = std::hypot(q.x, q.y - (yc + 44.0f));
    float arch = std::max(std::fabs(canal - 19.0f) - 6.0f, arch_z);
    arch = std::max(arch, (yc + 25.0f) - q.y); // behind the body only
    arch = std::min(arch, box(q, {0, yc + 85.0f, zc - 4.0f}, {5.5f, 22.0f, 12.0f}));
    for (float s : {-1.0f, 1.0f}) // transverse processes
      arch = std::min(arch, box(q, {s * 46.0f, yc + 40.0f, zc + 6.0f}, {17.0f, 5.5f, 8.0f}));
    m.bone_lazy(arch, 2.0f, trab);
  }
  void ribs(Paint& m, V3 q, float rx, float ry, const Trabecular& trab) const {
    if (q.z < 0.0f) return;
    const float x = q.x, y = q.y + 8.0f;
    const float e = std::sqrt((x / rx) * (x / rx) + (y / ry) * (y / ry));
    const float radial = (e - 0.86f) * std::min(rx, ry);
    if (std::fabs(radial) > 12.0f + 2.0f * h_) return;
    // angle around the body: sin 1 at the back, 0 at the side, < 0 in front
    const float sin_t = (y / ry) / e, cos_t = (std::fabs(x) / rx) / e;
    if (sin_t < -0.56f || sin_t > 0.96f) return; // none anteriorly, none behind the spine
    // each rib descends from the spine, most steeply at the side (a curved arc seen from the
    // side), and is a flat band about 15 x 11 reference voxels in section
    const float drop = 55.0f * (1.0f - sin_t) + 40.0f * cos_t;
    for (float z0 : rib_z_) {
      const float dz = q.z - (z0 - drop);
      if (std::fabs(dz) > 10.0f + 2.0f * h_) continue;
      const float d = std::sqrt(radial * radial + 0.5f * dz * dz) - 5.5f;
      m.bone_lazy(d, 2.0f, trab);
    }
  }
  void pelvis(Paint& m, V3 q, float yc, const Trabecular& trab) const {
    if (q.z > -150.0f) return;
    for (float s : {-1.0f, 1.0f}) { // iliac wings: curved plates, open anteriorly
      const V3 c{s * 118.0f, 65.0f, -300.0f};
      const float pad = 2.0f * h_ + 1.0f;
      if (const float outer = ellipsoid_near(q, c, {88, 60, 140}, pad); outer < kFar) {
        const float inner = ellipsoid(q, c, {70, 44, 124});
        float wing = std::max(outer, -inner);
        wing = std::max(wing, -30.0f - (q.y - 20.0f) * 0.8f - (s * q.x - 60.0f) * 0.3f);
        m.bone_lazy(wing, 3.0f, trab);
      }
      m.bone_lazy(ellipsoid_near(q, {s * 150.0f, 20.0f, -372.0f}, {30, 30, 30}, pad), 3.0f,
                  trab); // femoral heads
    }
    // sacrum: a wedge behind the pelvis, below the last lumbar level
    if (q.z < -230.0f)
      m.bone_lazy(box(q, {0, yc + 10.0f + 0.2f * (-230.0f - q.z), -300.0f}, {52.0f, 22.0f, 75.0f}) -
                      4.0f,
                  3.0f, trab);
  }

  Noise n_;
  float h_;
  Tubes arteries_, veins_;

  Tubes colon_;
  float rib_z_[5]{};
  std::vector<float> rx_, yc_;

public:
  const Tubes& arteries() const { return arteries_; }
  const Tubes& veins() const { return veins_; }
  const Tubes& colon() const { return colon_; }
};

// ---------------------------------------------------------------------------------------------
// skull-v3: a head and upper neck, z up, y posterior (the face at -y). Reference frame: 512 x
// 512 x 448 voxels centred at 0.
class Skull {
public:
  Skull(std::uint64_t seed, float h) : n_(seed, h), h_(h) {
    for (float s : {-1.0f, 1.0f}) {
      // internal carotid and vertebral arteries, middle cerebral arteries (~280 HU)
      arteries_.path(
          {{s * 70, -20, -230}, {s * 62, -10, -120}, {s * 40, -30, -50}, {s * 25, -45, -25}}, 6,
          4.5f, 280);
      arteries_.path(
          {{s * 25, -45, -25}, {s * 80, -40, -10}, {s * 125, -20, 30}, {s * 140, 20, 70}}, 3.5f, 2,
          270);
      arteries_.path({{s * 25, -45, -25}, {s * 8, -110, 10}, {s * 5, -80, 90}, {s * 8, 30, 140}},
                     2.5f, 1.8f, 270); // anterior cerebral
      arteries_.path({{s * 30, 55, -230}, {s * 25, 60, -110}, {s * 5, 30, -70}}, 3.5f, 3, 275);
      veins_.path({{s * 95, 10, -230}, {s * 90, 20, -120}, {s * 70, 55, -70}}, 7, 6,
                  200); // jugular
    }
    arteries_.path({{0, 30, -70}, {0, -10, -45}, {0, 60, 0}, {0, 100, 20}}, 3, 2, 270); // basilar
    veins_.path({{0, -150, 160}, {0, -60, 205}, {0, 60, 190}, {0, 150, 90}, {0, 175, -40}}, 4, 6,
                190); // superior sagittal sinus
    arteries_.finish(2.0f * h);
    veins_.finish(2.0f * h);
  }
  const Tubes& arteries() const { return arteries_; }
  const Tubes& veins() const { return veins_; }

  float hu(V3 q, const std::vector<const Segment*>& art,
           const std::vector<const Segment*>& ven) const {
    Paint m;
    m.h = h_;
    const float lowfreq = 4.0f * n_.octave(0, q, 80.0f);
    // the neck below the skull base, joined to the head
    const float neck = std::max(ellipse(q.x, q.y, 0, 25, 125, 115) + lowfreq, q.z + 60.0f);
    const float cranium = ellipsoid(q, {0, 0, 10}, {195, 232, 205}) + lowfreq;
    const float face = ellipsoid(q, {0, -95, -110}, {135, 140, 120}) + lowfreq;
    const float head = std::min({cranium, face, neck});
    if (head > 2.0f * h_) return -1000.0f + 8.0f * n_.grain(q);
    m.tissue(head, 40.0f, 8.0f);          // skin
    m.tissue(head + 3.0f, -90.0f, 12.0f); // scalp fat
    m.tissue(head + 9.0f, 45.0f, 10.0f);  // muscle and galea
    // skull: outer table, diploe, inner table; thickness varies (thin at the temples)
    const float thick = 17.0f + 6.0f * n_.octave(2, q, 120.0f) -
                        6.0f * clamp01(1.0f - std::fabs(q.z - 10.0f) / 70.0f) *
                            clamp01((std::fabs(q.x) - 120.0f) / 50.0f);
    const float outer = ellipsoid(q, {0, 0, 10}, {183, 220, 193}) + lowfreq;
    const float inner_table = outer + thick;
    // diploe (150-510 HU, textured): evaluated only where a skull bone is painted
    float diploe_v = -1e30f;
    auto diploe = [&] {
      if (diploe_v < -1e29f) diploe_v = 330.0f + 180.0f * n_.fbm(4, q, 8.0f, 3);
      return diploe_v;
    };
    const float above_base = (-40.0f - 0.25f * q.y) - q.z; // < 0 above the skull base
    {
      const float c = m.cov(std::max(outer, above_base - 25.0f));
      if (c > 0.0f) {
        float v = 1450.0f; // outer table
        v = lerp(v, diploe(), m.cov(outer + 4.0f));
        v = lerp(v, 1350.0f, m.cov(inner_table - 3.5f)); // inner table
        m.over(c, v);
      }
    }
    // intracranial: CSF rim, brain with sulci and ventricles
    const float brain_d = std::max(inner_table, above_base);
    if (brain_d < 2.0f * h_) {
      m.tissue(brain_d, 10.0f, 4.0f);         // CSF
      m.tissue(brain_d + 3.0f, 38.0f, 5.0f);  // grey matter
      m.tissue(brain_d + 14.0f, 30.0f, 4.0f); // white matter
      if (brain_d > -22.0f)                   // sulci: CSF clefts in the cortex
        m.tissue(noise_tube(n_, 5, q, 30.0f, 0.12f), 10.0f, 4.0f);
      for (float s : {-1.0f, 1.0f}) // lateral ventricles
        if (const float v = ellipsoid_near(q, {s * 28.0f, 10.0f, 60.0f}, {18, 75, 28}, 10.0f);
            v < kFar)
          m.tissue(v + 3.0f * n_.octave(7, q, 25.0f), 8.0f, 3.0f);
    }
    const float pad = 8.0f + 2.0f * h_;
    // skull base: a bony floor with the petrous ridges and mastoid air cells
    {
      const float floor =
          std::max(std::fabs(q.z + 40.0f + 0.25f * q.y) - 5.0f, ellipse(q.x, q.y, 0, 10, 170, 170));
      const float petrous = box(q, {0, 55, -45}, {150, 14, 16});
      float base = std::min(floor, petrous);
      if (base < 6.0f + 2.0f * h_) {
        base += 2.0f * n_.octave(6, q, 25.0f);
        m.bone_lazy(base, 3.0f, diploe);
      }
      for (float s : {-1.0f, 1.0f}) { // mastoids: bone with air cells
        const float mast = ellipsoid_near(q, {s * 150.0f, 70.0f, -60.0f}, {30, 35, 40}, pad);
        if (mast < 2.0f * h_) {
          m.bone(mast, 2.0f, 600.0f);
          if (mast < -2.5f) {
            const float cells = n_.fbm(8, q, 7.0f, 2);
            m.tissue((0.1f - cells) * 6.0f, -950.0f, 20.0f); // cell where cells > 0.1
          }
        }
      }
    }
    // face: orbits with globes, nasal cavity with turbinates, maxillary and frontal sinuses,
    // ethmoid cells, the mandible and teeth
    for (float s : {-1.0f, 1.0f}) {
      const V3 orbit{s * 62.0f, -170.0f, -20.0f};
      const float walls = ellipsoid_near(q, orbit, {48, 52, 44}, pad);
      if (walls < kFar) {
        m.bone(walls, 3.0f, 500.0f);                                // orbital walls
        m.tissue(ellipsoid(q, orbit, {44, 48, 40}), -80.0f, 10.0f); // orbital fat
        m.tissue(ellipsoid(q, {orbit.x, orbit.y - 10.0f, orbit.z}, {24, 24, 24}), 12.0f, 3.0f);
      }
      const V3 maxillary{s * 58.0f, -150.0f, -95.0f};
      const float sinus = ellipsoid_near(q, maxillary, {40, 45, 38}, pad);
      if (sinus < kFar) {
        m.bone(sinus, 2.5f, 500.0f);
        m.tissue(ellipsoid(q, maxillary, {37, 42, 35}) + 2.0f * n_.octave(9, q, 20.0f), -1000.0f,
                 0.0f);
      }
    }
    if (const float frontal = ellipsoid_near(q, {0, -190, 55}, {50, 25, 30}, pad); frontal < kFar) {
      m.bone(frontal, 3.0f, 500.0f); // frontal sinus walls
      m.tissue(ellipsoid(q, {0, -192, 55}, {45, 20, 26}) + 3.0f * n_.octave(9, q, 25.0f), -1000.0f);
    }
    {
      const float nasal = box(q, {0, -175, -80}, {16, 55, 45}) - 2.0f;
      if (nasal < 2.0f * h_) {
        m.tissue(nasal, -1000.0f);
        for (float s : {-1.0f, 0.0f, 1.0f}) // turbinates and septum
          m.tissue(s == 0.0f ? box(q, {0, -175, -80}, {1.5f, 50, 42})
                             : ellipse(q.x, q.z, s * 12.0f, -80.0f + 25.0f * s, 5, 6),
                   s == 0.0f ? 400.0f : 50.0f, 10.0f);
      }
      const float ethmoid = box(q, {0, -150, -25}, {22, 40, 25});
      if (ethmoid < 2.0f * h_) // ethmoid air cells
        m.tissue(std::max(ethmoid, (0.05f - n_.fbm(10, q, 10.0f, 2)) * 8.0f), -900.0f, 20.0f);
    }
    { // mandible: a U-shaped arch with teeth along its top
      const float ring = std::hypot(q.x / 1.1f, q.y + 110.0f);
      const float arch =
          std::max({std::fabs(ring - 95.0f) - 9.0f, std::fabs(q.z + 175.0f) - 22.0f, q.y + 70.0f});
      m.bone(arch, 3.0f, 380.0f);
      const float teeth =
          std::max({std::fabs(ring - 95.0f) - 7.0f, std::fabs(q.z + 145.0f) - 10.0f, q.y + 90.0f});
      m.tissue(teeth, 2500.0f);
    }
    // cervical spine below the skull base
    if (q.z < -50.0f) {
      const float period = 40.0f;
      const float level = std::floor((q.z + 1000.0f) / period);
      const float zc = level * period - 1000.0f + 0.5f * period;
      m.tissue(std::max(ellipse(q.x, q.y, 0, 40, 22, 18), std::fabs(q.z - zc) - 20.0f), 85.0f,
               10.0f);
      m.bone(std::max(ellipse(q.x, q.y, 0, 40, 21, 17), std::fabs(q.z - zc) - 15.0f), 2.5f,
             300.0f + 120.0f * n_.fbm(4, q, 8.0f, 2));
      const float canal = std::hypot(q.x, q.y - 75.0f);
      m.bone(std::max({std::fabs(canal - 16.0f) - 5.0f, 58.0f - q.y, std::fabs(q.z - zc) - 10.0f}),
             2.0f, 350.0f);
    }
    paint_tubes(m, ven, q);
    paint_tubes(m, art, q);
    return m.hu + m.tex * n_.fbm(0, q, 20.0f, 3) + 10.0f * n_.grain(q);
  }

private:
  Noise n_;
  float h_;
  Tubes arteries_, veins_;
};

std::uint16_t to_stored(float hu) {
  const float s = std::round(hu + 1024.0f);
  return static_cast<std::uint16_t>(s < 0.0f ? 0.0f : (s > 4095.0f ? 4095.0f : s));
}

} // namespace

bool is_textured(const std::string& name) {
  return name == "belly-v3" || name == "skull-v3";
}

void fill(const std::string& name, Volume& v, std::uint64_t seed, int threads) {
  const bool belly = name == "belly-v3";
  const std::array<float, 3> ref =
      belly ? std::array<float, 3>{512, 512, 730} : std::array<float, 3>{512, 512, 448};
  const auto& d = v.dims();
  const float h = (ref[0] / d[0] + ref[1] / d[1] + ref[2] / d[2]) / 3.0f;
  const Belly b(seed, h);
  const Skull s(seed, h);
  parallel_for(d[2], threads > 0 ? threads : default_threads(), [&](int k) {
    const float z = ((k + 0.5f) / d[2] - 0.5f) * ref[2];
    const auto art = belly ? b.arteries().at_slice(z) : s.arteries().at_slice(z);
    const auto ven = belly ? b.veins().at_slice(z) : s.veins().at_slice(z);
    const auto col = belly ? b.colon().at_slice(z) : std::vector<const Segment*>{};
    for (int j = 0; j < d[1]; ++j) {
      const float y = ((j + 0.5f) / d[1] - 0.5f) * ref[1];
      for (int i = 0; i < d[0]; ++i) {
        const V3 q{((i + 0.5f) / d[0] - 0.5f) * ref[0], y, z};
        v.at(i, j, k) = to_stored(belly ? b.hu(q, art, ven, col) : s.hu(q, art, ven));
      }
    }
  });
}

} // namespace sortlast::textured
