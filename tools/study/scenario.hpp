#pragma once
// A scenario file (TOML), validated and with defaults filled in. Every problem is a
// ScenarioError whose message names the file, the line, the key and what was expected.
#include "scene/camera.hpp"
#include "scene/io/volume_io.hpp"
#include "scene/transfer_function.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/precision.hpp"
#include "tools/study/expectations.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <toml++/toml.h>
#include <vector>

namespace sortlast::app {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The volumes read from one file (or a DICOM series' directory) named by [scene.NAME] KEY.
struct VolumeFileKind {
  const char* name; // scene.volume and the table's name
  const char* key;  // the table's path key
  const char* what; // for messages
};
inline constexpr VolumeFileKind kVolumeFileKinds[] = {
    {"nrrd", "file", ".nrrd/.nhdr file"},
    {"metaimage", "file", ".mha/.mhd file"},
    {"nifti", "file", ".nii/.nii.gz file"},
    {"dicom", "directory", "DICOM series' directory"},
};
inline const VolumeFileKind* volume_file_kind(const std::string& volume) {
  for (const VolumeFileKind& k : kVolumeFileKinds)
    if (volume == k.name) return &k;
  return nullptr;
}

struct SceneSpec {
  std::string volume;                     // a phantom name, "raw" or a kVolumeFileKinds name
  std::array<int, 3> size{0, 0, 0};       // phantom size (default: the study's)
  std::uint64_t seed = 1;                 // phantom seed (blobs)
  RawSpec raw;                            // volume = "raw" (with its spacing)
  std::string volume_file;                // a kVolumeFileKinds volume: its file or directory
  float value_max = 0.0f;                 // files' normalisation (0: the type's)
  std::optional<ValueMap> rescale;        // file values -> HU (slope, intercept), files only
  std::vector<TfPoint> transfer_function; // empty: the phantom's default
  TfUnits tf_units = TfUnits::Normalised; // the points' value axis: [0, 1] or HU
  std::string tf_preset; // transfer_function = "NAME": its points fill the two fields above
  int width = 512, height = 512;
  ViewSweep sweep;
  float zoom = 1.0f; // with pixel_size 0: the fitted framing magnified (pixel size fitted / zoom)
  float pixel_size = 0.0f; // physical units (voxels, or mm with spacing) per pixel; 0 fits
  float step = 1.0f;       // ray sampling step, physical units
  std::array<float, 3> background{0, 0, 0};
};

// What to simulate on the scene: methods, processor counts and the machine.
struct RunSpec {
  std::vector<int> n{1};                // processor counts
  std::vector<std::string> methods;     // default: all seven
  std::string platform = "myrinet2000"; // a name under platforms/ or a path
  std::string platform_dir;             // where platform names are looked up
  std::string model = "CM02";           // SimGrid network model: CM02 | LV08 | SMPI
  std::string costs;                    // calibration file (default: the platform's)
  int processors_per_node = 1;
  sim::HostSelection hosts; // [run.hosts]: a SimGrid XML platform's hosts to use
  // "calibration": compute takes the calibration's seconds on any host; "host-speed": scaled by
  // the XML host's speed against the zone property sortlast.calibration_host_speed_flops
  std::string compute = "calibration";
  // Where the network's latency and bandwidth come from: "auto" (the calibration's fitted
  // network on the scenario's own platform, the platform file's datasheet values when
  // --platform or a sweep's platform axis makes the run a what-if), "fitted" or "datasheet".
  std::string network_values = "auto";
  bool crosstraffic = true;
  bool noise = false;             // the platform's [noise]: "on" | "off" (default until calibrated)
  int seeds = 1;                  // noise draws per case: results give their mean and spread
  sim::EnginePrecision precision; // SimGrid's surf/precision and maxmin/precision (expert)
  std::string output;             // results file (default: none; --out overrides)
  std::string reference;          // published values to compare with (e.g. the study's Table 2)
};

struct Scenario {
  std::string path;
  SceneSpec scene;
  RunSpec run;
  std::vector<Expectation> expectations; // [[expect]]: what `sortlast check` holds the run to
};

// Empty when a frame of the scene's screen at n processors fits in memory, else "screen W x H
// at n = N needs about X of subimages and compositing buffers, more than this machine's Y"
// (memory_estimate.hpp): checked for the file's n as it is read, and for an --n that overrides.
std::string frame_refusal(const SceneSpec& scene, int n);

// "; at n = 48 these schedules run: 23swap, directsend, tree, radixk8x6 (...)": what a message
// refusing n adds ("" when no schedule runs n).
std::string schedules_that_run(int n);

// Sets the scene's transfer function to a named HU preset (its name, points and units);
// throws std::invalid_argument for an unknown name.
void apply_transfer_function_preset(SceneSpec& scene, const std::string& name);

// --volume and --transfer-function: the scenario's scene on another volume or preset.
struct SceneOverrides {
  std::string volume;            // a phantom name, a .nrrd/.nhdr, .mha/.mhd, .nii/.nii.gz file
                                 // or a DICOM series' directory (empty: the scenario's)
  std::string transfer_function; // a preset name (empty: the scenario's)
};
// Throws std::invalid_argument "--volume FILE: what was expected" (or --transfer-function's).
void apply_scene_overrides(Scenario& scenario, const SceneOverrides& overrides);

// `patch` replaces keys of the file before it is read (a sweep point's values, e.g.
// {run = {n = [64]}}); `platform_patch` is applied to the platform file when the platform is
// checked (sim::load_platform). Patched values are validated like the file's own.
Scenario load_scenario(const std::string& path, const toml::table* patch = nullptr,
                       const toml::table* platform_patch = nullptr);

// `relative` inside the source tree this program was built from (for defaults such as the
// study's reference table, so that commands work from any directory).
std::string source_tree_path(const std::string& relative);

} // namespace sortlast::app
