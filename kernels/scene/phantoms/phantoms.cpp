#include "scene/phantoms/phantoms.hpp"

#include "compositing/synthetic.hpp"
#include "scene/parallel.hpp"
#include "scene/phantoms/phantoms_textured.hpp"

#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <stdexcept>

namespace sortlast {

namespace {

// CT-like values (HU + 1024)
constexpr std::uint16_t kAir = 0, kFat = 924, kCsf = 1030, kSoft = 1040, kMuscle = 1064,
                        kLiver = 1084, kKidney = 1180, kContrast = 1224, kBone = 1800;

struct P3 {
  float x, y, z;
};

// Normalised ellipsoid radius: < 1 inside.
float ell(const P3& p, P3 c, P3 r) {
  const float dx = (p.x - c.x) / r.x, dy = (p.y - c.y) / r.y, dz = (p.z - c.z) / r.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
float circle(float x, float y, float cx, float cy, float r) {
  return std::hypot(x - cx, y - cy) / r;
}

std::uint16_t belly(const P3& p) {
  const float rx = 0.95f * (1.0f + 0.03f * std::sin(3.14159f * p.z)), ry = 0.75f;
  const float r = std::hypot(p.x / rx, p.y / ry);
  if (r > 1.0f) return kAir;
  if (r > 0.97f) return kMuscle; // skin
  if (r > 0.86f) return kFat;
  // spine: vertebral bodies separated by discs, posterior arch around the canal
  const float disc = p.z * 12.0f - std::floor(p.z * 12.0f);
  if (circle(p.x, p.y, 0.0f, 0.40f, 0.09f) < 1.0f) return disc < 0.15f ? kLiver : kBone;
  const float arch = circle(p.x, p.y, 0.0f, 0.54f, 0.075f);
  if (arch < 0.45f) return kCsf;
  if (arch < 1.0f) return kBone;
  if (r > 0.80f) return kMuscle;                                       // abdominal wall
  if (circle(p.x, p.y, -0.06f, 0.24f, 0.05f) < 1.0f) return kContrast; // aorta
  if (ell(p, {-0.45f, -0.05f, 0.45f}, {0.38f, 0.42f, 0.45f}) < 1.0f) return kLiver;
  if (ell(p, {0.33f, 0.28f, 0.10f}, {0.10f, 0.13f, 0.22f}) < 1.0f) return kKidney;
  if (ell(p, {-0.33f, 0.28f, 0.06f}, {0.10f, 0.13f, 0.22f}) < 1.0f) return kKidney;
  if (ell(p, {0.35f, -0.25f, 0.55f}, {0.25f, 0.20f, 0.20f}) < 1.0f)
    return p.y < -0.30f ? kAir : kCsf; // stomach: gas bubble above fluid
  // bowel gas pockets
  static const P3 gas[] = {{0.2f, -0.3f, -0.1f},
                           {-0.25f, -0.35f, -0.3f},
                           {0.1f, -0.1f, -0.45f},
                           {0.45f, -0.05f, -0.2f},
                           {-0.1f, -0.4f, 0.05f}};
  for (const P3& g : gas)
    if (ell(p, g, {0.08f, 0.06f, 0.07f}) < 1.0f) return kAir;
  // iliac wings in the lower abdomen
  if (p.z < -0.5f)
    for (float side : {-1.0f, 1.0f}) {
      const float e = ell(p, {side * 0.45f, 0.25f, -0.8f}, {0.32f, 0.22f, 0.3f});
      if (e < 1.0f && e > 0.85f) return kBone;
    }
  return kSoft;
}

std::uint16_t skull(const P3& p) {
  if (p.z < -0.55f) { // neck with the cervical spine
    const float r = std::hypot(p.x / 0.45f, (p.y - 0.1f) / 0.4f);
    if (r > 1.0f) return kAir;
    if (circle(p.x, p.y, 0.0f, 0.25f, 0.08f) < 1.0f) return kBone;
    return r > 0.95f ? kMuscle : kSoft;
  }
  const float r = ell(p, {0.0f, 0.0f, 0.05f}, {0.78f, 0.92f, 0.92f});
  if (r > 1.0f) return kAir;
  // nasal sinus: an air cavity that opens through the front of the shell
  if (ell(p, {0.0f, -0.75f, -0.3f}, {0.14f, 0.25f, 0.2f}) < 1.0f) return kAir;
  for (float side : {-1.0f, 1.0f}) { // eye sockets with globes
    const float e = ell(p, {side * 0.32f, -0.76f, -0.12f}, {0.17f, 0.17f, 0.15f});
    if (e < 0.7f) return kSoft;
    if (e < 1.0f) return kFat;
  }
  if (r > 0.985f) return kMuscle; // skin
  if (r > 0.93f) return kFat;
  if (r > 0.85f) return kBone; // the skull shell
  for (float side : {-1.0f, 1.0f})
    if (ell(p, {side * 0.12f, 0.05f, 0.15f}, {0.08f, 0.30f, 0.15f}) < 1.0f) return kCsf;
  return kLiver; // brain, a little denser than the CSF
}

std::uint16_t cube(const P3& p) {
  return (std::fabs(p.x) < 0.5f && std::fabs(p.y) < 0.5f && std::fabs(p.z) < 0.5f) ? kBone : kAir;
}

std::uint16_t torus(const P3& p) {
  const float ring = std::hypot(p.x, p.y) - 0.6f;
  return std::hypot(ring, p.z) < 0.18f ? kBone : kAir;
}

std::uint16_t slab(const P3& p) {
  const float nx = 0.3f, ny = 0.5f, nz = 0.81f, len = std::sqrt(nx * nx + ny * ny + nz * nz);
  return std::fabs((nx * p.x + ny * p.y + nz * p.z) / len) < 0.12f ? kBone : kAir;
}

struct Blob {
  P3 c, r;
  std::uint16_t value;
};

std::vector<Blob> make_blobs(std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::vector<Blob> blobs(12);
  for (Blob& b : blobs) {
    b.c = {rng.uniform(-0.7f, 0.7f), rng.uniform(-0.7f, 0.7f), rng.uniform(-0.7f, 0.7f)};
    b.r = {rng.uniform(0.05f, 0.25f), rng.uniform(0.05f, 0.25f), rng.uniform(0.05f, 0.25f)};
    b.value = static_cast<std::uint16_t>(1000 + rng.next() % 2000);
  }
  return blobs;
}

using Shape = std::function<std::uint16_t(const P3&)>;

Shape shape_of(const std::string& name, std::uint64_t seed) {
  if (name == "belly" || name == "belly-v2") return belly;
  if (name == "skull" || name == "skull-v2") return skull;
  if (name == "cube") return cube;
  if (name == "torus") return torus;
  if (name == "slab") return slab;
  if (name == "dense") return [](const P3&) { return kBone; };
  if (name == "blobs") {
    return [blobs = make_blobs(seed)](const P3& p) {
      for (const Blob& b : blobs)
        if (ell(p, b.c, b.r) < 1.0f) return b.value;
      return kAir;
    };
  }
  std::string valid;
  for (const std::string& n : phantom_names())
    valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument(fmt::format("unknown phantom '{}': expected one of {}", name, valid));
}

} // namespace

const std::vector<std::string>& phantom_names() {
  static const std::vector<std::string> names{"belly",    "skull",    "belly-v2", "skull-v2",
                                              "belly-v3", "skull-v3", "cube",     "blobs",
                                              "torus",    "slab",     "dense"};
  return names;
}

std::array<int, 3> phantom_default_dims(const std::string& name) {
  if (name == "belly" || name == "belly-v2" || name == "belly-v3") return {512, 512, 730};
  if (name == "skull" || name == "skull-v2" || name == "skull-v3") return {512, 512, 448};
  shape_of(name, 1); // validates the name
  return {256, 256, 256};
}

Volume make_phantom(const std::string& name, std::array<int, 3> dims, std::uint64_t seed,
                    int threads) {
  if (textured::is_textured(name)) {
    Volume v(dims[0], dims[1], dims[2], kCtValueMax, kCtStorageToHu);
    textured::fill(name, v, seed, threads);
    return v;
  }
  const Shape shape = shape_of(name, seed);
  Volume v(dims[0], dims[1], dims[2], kCtValueMax, kCtStorageToHu);
  parallel_for(dims[2], threads > 0 ? threads : default_threads(), [&](int k) {
    const float z = (k + 0.5f) / dims[2] * 2.0f - 1.0f;
    for (int j = 0; j < dims[1]; ++j) {
      const float y = (j + 0.5f) / dims[1] * 2.0f - 1.0f;
      for (int i = 0; i < dims[0]; ++i)
        v.at(i, j, k) = shape({(i + 0.5f) / dims[0] * 2.0f - 1.0f, y, z});
    }
  });
  return v;
}

} // namespace sortlast
