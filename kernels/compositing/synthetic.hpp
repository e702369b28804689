#pragma once
// Seeded synthetic subimages for tests, benchmarks and the kernel demo. Deterministic across
// platforms: a SplitMix64 generator and explicit float conversion (no std:: distributions,
// whose output is implementation-defined).
#include "compositing/image.hpp"
#include "compositing/sparse_image.hpp"

#include <cstdint>
#include <vector>

namespace sortlast {

class SplitMix64 {
public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1) with 24 random bits: exactly representable as float.
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }

private:
  std::uint64_t state_;
};

// A premultiplied pixel with opacity a and random colour in [0, a].
Pixel random_pixel(SplitMix64& rng, float a);

// Each pixel non-blank with probability `density`, alpha uniform in [alpha_lo, alpha_hi].
Image random_sparse(int width, int height, double density, std::uint64_t seed,
                    float alpha_lo = 0.01f, float alpha_hi = 0.99f);

// n subimages of a sort-last scene: each holds a few random elliptical blobs, placed so they
// overlap across subimages (as sub-volumes of one object do on screen).
std::vector<Image> random_blob_scene(int width, int height, int n, std::uint64_t seed);
// The same scene kept sparse (memory in proportion to its blobs, not n screens): made one
// dense subimage at a time.
std::vector<SparseSubimage> random_blob_sparse_scene(int width, int height, int n,
                                                     std::uint64_t seed);

} // namespace sortlast
