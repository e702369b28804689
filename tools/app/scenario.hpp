#pragma once
// A scenario file (TOML), validated and with defaults filled in. Every problem is a
// ScenarioError whose message names the file, the line, the key and what was expected.
#include "camera.hpp"
#include "transfer_function.hpp"
#include "volume_io.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sortlast::app {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SceneSpec {
  std::string volume;                     // a phantom name, "raw" or "nrrd"
  std::array<int, 3> size{0, 0, 0};       // phantom size (default: the study's)
  std::uint64_t seed = 1;                 // phantom seed (blobs)
  RawSpec raw;                            // volume = "raw"
  std::string nrrd_file;                  // volume = "nrrd"
  float value_max = 0.0f;                 // raw/nrrd normalisation (0: the type's maximum)
  std::vector<TfPoint> transfer_function; // empty: the phantom's default
  int width = 512, height = 512;
  ViewSweep sweep;
  float pixel_size = 0.0f; // voxel units per pixel; 0 fits the volume
  float step = 1.0f;       // ray sampling step, voxel units
  std::array<float, 3> background{0, 0, 0};
};

struct Scenario {
  std::string path;
  SceneSpec scene;
  std::vector<int> n; // processor counts to run
};

Scenario load_scenario(const std::string& path);

} // namespace sortlast::app
