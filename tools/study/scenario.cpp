#include "tools/study/scenario.hpp"

#include "compositing/image.hpp"
#include "compositing/memory_estimate.hpp"
#include "compositing/method.hpp"
#include "compositing/near_names.hpp"
#include "compositing/schedules/registry.hpp"
#include "scene/io/volume_io.hpp"
#include "scene/phantoms/phantoms.hpp"
#include "sim/model/platform.hpp"
#include "sim/model/toml_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

namespace sortlast::app {

// "; at n = 48 these schedules run: 23swap, ..." for a message refusing n ("" when none does)
std::string schedules_that_run(int n) {
  const std::vector<std::string> names = schedules_for_n(n);
  return names.empty() ? std::string()
                       : fmt::format("; at n = {} these schedules run: {} (a method is "
                                     "SCHEDULE-RECT-CODEC, e.g. {}-MBR-RLE)",
                                     n, fmt::join(names, ", "), names.front());
}

namespace {

[[noreturn]] void raise_scenario_error(const std::string& message) {
  throw ScenarioError(message);
}

// The project's TOML reader (sim/model/toml_file.hpp), failing with a ScenarioError.
class Reader : public sim::TomlReader {
public:
  Reader(std::string file, const toml::table& table, std::string section)
      : TomlReader(std::move(file), table, std::move(section), raise_scenario_error) {}
};

// Platform names are looked up in platforms/ beside the scenario's directory (the repository
// layout), else in the source tree this program was built from.
std::string default_platform_dir(const std::string& scenario_file) {
  const auto beside = std::filesystem::path(scenario_file).parent_path() / ".." / "platforms";
  if (std::filesystem::is_directory(beside)) return beside.lexically_normal().string();
  return std::string(SORTLAST_SOURCE_DIR) + "/platforms";
}

void require(Reader& r, const std::string& key, bool ok, const std::string& what) {
  if (!ok) r.fail(r.node(key), key, what);
}

std::vector<TfPoint> read_transfer_function(Reader& scene, const toml::table& t, TfUnits& units) {
  Reader r(scene.file(), t, "scene.transfer_function");
  const toml::node* n = r.node("points");
  if (auto u = r.get<std::string>("units", "\"normalised\" or \"hu\"")) {
    if (*u == "hu")
      units = TfUnits::Value;
    else if (*u == "normalised")
      units = TfUnits::Normalised;
    else
      r.fail(r.node("units"), "units",
             fmt::format("'{}': expected \"normalised\" (values in [0, 1]) or \"hu\"", *u));
  }
  r.reject_unknown();
  const toml::array* arr = n ? n->as_array() : nullptr;
  if (!arr || arr->size() < 2)
    r.fail(n, "points", "expected a list of at least 2 [value, r, g, b, alpha] points");
  std::vector<TfPoint> pts;
  for (const toml::node& e : *arr) {
    const toml::array* p = e.as_array();
    if (!p || p->size() != 5) r.fail(&e, "points", "expected [value, r, g, b, alpha]");
    float f[5];
    for (std::size_t i = 0; i < 5; ++i) {
      if (!(*p)[i].is_number() || !std::isfinite(*(*p)[i].value<double>()))
        r.fail(&e, "points", "expected finite numbers in [value, r, g, b, alpha]");
      f[i] = static_cast<float>(*(*p)[i].value<double>());
    }
    pts.push_back({f[0], f[1], f[2], f[3], f[4]});
  }
  try {
    TransferFunction check(pts, units);
  } catch (const std::invalid_argument& e) {
    r.fail(n, "points", e.what());
  }
  return pts;
}

// [scene] volume, and for phantoms their size and seed. Returns whether it is a phantom.
bool read_volume(Reader& r, SceneSpec& s) {
  const auto volume = r.get<std::string>("volume", "a string");
  if (!volume)
    r.fail(nullptr, "volume",
           "missing (a phantom name, \"raw\", \"nrrd\", \"metaimage\", \"nifti\" or \"dicom\")");
  s.volume = *volume;
  const auto& names = phantom_names();
  const bool phantom = std::find(names.begin(), names.end(), s.volume) != names.end();
  if (!phantom && s.volume != "raw" && !volume_file_kind(s.volume)) {
    std::string valid;
    std::vector<std::string> known = names;
    for (const auto& n : names)
      valid += n + ", ";
    for (const VolumeFileKind& kind : kVolumeFileKinds)
      known.emplace_back(kind.name);
    known.emplace_back("raw");
    const std::string nearest = nearest_name(s.volume, known);
    r.fail(r.node("volume"), "volume",
           fmt::format("'{}' is not {}raw, nrrd, metaimage, nifti or dicom{}", s.volume, valid,
                       nearest.empty() ? "" : fmt::format(": did you mean {}?", nearest)));
  }
  if (phantom) s.size = phantom_default_dims(s.volume);
  if (auto size = r.get_list<int>("size", "[nx, ny, nz] of positive integers", 3); !size.empty()) {
    require(r, "size", size.size() == 3 && size[0] > 0 && size[1] > 0 && size[2] > 0 && phantom,
            phantom ? "expected [nx, ny, nz] of positive integers"
                    : "only phantoms take a size (volumes from files have their own)");
    s.size = {size[0], size[1], size[2]};
    // before the phantom is generated: a size the machine cannot hold is refused with its
    // estimate (the stored uint16 voxels)
    const std::string refusal = memory_refusal(
        volume_bytes(std::uint64_t(size[0]), std::uint64_t(size[1]), std::uint64_t(size[2]), 0));
    if (!refusal.empty())
      r.fail(r.node("size"), "size",
             fmt::format("a {} x {} x {} phantom {}", size[0], size[1], size[2], refusal));
  }
  if (auto seed = r.get<std::int64_t>("seed", "an integer"))
    s.seed = static_cast<std::uint64_t>(*seed);
  return phantom;
}

// [scene] screen and the view sweep (orbit or elevation path, tilt).
void read_views(Reader& r, SceneSpec& s) {
  if (auto screen = r.get_list<int>("screen", "[width, height]", 2); !screen.empty()) {
    require(r, "screen",
            screen.size() == 2 && screen[0] >= 1 && screen[1] >= 1 && screen[0] <= kMaxImageSide &&
                screen[1] <= kMaxImageSide,
            fmt::format("expected [width, height], each in [1, {}]", kMaxImageSide));
    s.width = screen[0];
    s.height = screen[1];
  }
  if (auto views = r.get<int>("views", "a positive integer")) {
    require(r, "views", *views >= 1, fmt::format("expected a positive integer, got {}", *views));
    s.sweep.views = *views;
  }
  if (auto e = r.get<float>("elevation_deg", "a number")) {
    require(r, "elevation_deg", *e > -90.0f && *e < 90.0f, "expected a number in (-90, 90)");
    s.sweep.elevation_deg = *e;
  }
  if (auto a = r.get<float>("azimuth_offset_deg", "a number")) {
    require(r, "azimuth_offset_deg", std::isfinite(*a), "expected a finite number of degrees");
    s.sweep.azimuth_offset_deg = *a;
  }
  if (auto path = r.get<std::string>("view_path", "\"orbit\" or \"elevation\"")) {
    require(r, "view_path", *path == "orbit" || *path == "elevation",
            fmt::format("'{}': expected \"orbit\" (azimuth sweep) or \"elevation\"", *path));
    s.sweep.path = *path == "orbit" ? ViewPath::Orbit : ViewPath::Elevation;
  }
  if (auto e = r.get<float>("elevation_to_deg", "a number")) {
    require(r, "elevation_to_deg", s.sweep.path == ViewPath::Elevation,
            "only with view_path = \"elevation\" (the last view's elevation)");
    require(r, "elevation_to_deg", *e > -90.0f && *e < 90.0f, "expected a number in (-90, 90)");
    s.sweep.elevation_to_deg = *e;
  } else if (s.sweep.path == ViewPath::Elevation) {
    r.fail(nullptr, "elevation_to_deg", "missing (the last view's elevation, in (-90, 90))");
  }
  if (auto t = r.get<float>("tilt_deg", "a number")) {
    require(r, "tilt_deg", std::isfinite(*t) && std::fabs(*t) <= 180.0f,
            "expected a camera roll in [-180, 180] degrees");
    s.sweep.tilt_deg = *t;
  }
}

// [scene] framing and sampling: pixel_size or zoom, step, background.
void read_framing(Reader& r, SceneSpec& s) {
  s.pixel_size = s.volume == "cube" ? 1.0f : 0.0f; // the study's cube is small on screen
  if (auto ps = r.get<float>("pixel_size", "a number (0 fits the volume)")) {
    require(r, "pixel_size", std::isfinite(*ps) && *ps >= 0.0f,
            "expected a finite number >= 0 (0 fits the volume)");
    s.pixel_size = *ps;
  }
  if (auto z = r.get<float>("zoom", "a number")) {
    // relative to the fitted framing, so it means the same for any volume: the fit keeps the
    // whole volume box on screen over the sweep, a zoom > 1 crops it (the study's screens were
    // filled by the body, docs/scene-identification.md)
    require(r, "zoom", std::isfinite(*z) && *z >= 0.25f && *z <= 16.0f,
            "expected a magnification of the fitted framing in [0.25, 16]");
    require(r, "zoom", s.pixel_size == 0.0f,
            "expected no zoom beside a pixel_size (zoom scales the fitted framing)");
    s.zoom = *z;
  }
  if (auto st = r.get<float>("step", "a number")) {
    require(r, "step", *st > 0.0f && *st <= 16.0f,
            "expected a sampling step in (0, 16] (voxels, or mm with spacing)");
    s.step = *st;
  }
  if (auto bg = r.get_list<float>("background", "[r, g, b] in [0, 1]", 3); !bg.empty()) {
    require(r, "background",
            bg.size() == 3 &&
                std::all_of(bg.begin(), bg.end(), [](float v) { return v >= 0 && v <= 1; }),
            "expected [r, g, b] in [0, 1]");
    s.background = {bg[0], bg[1], bg[2]};
  }
}

// [scene] value_max and rescale (files only).
void read_values(Reader& r, SceneSpec& s, bool phantom) {
  if (auto vm = r.get<float>("value_max", "a positive number")) {
    require(r, "value_max", std::isfinite(*vm) && *vm > 0.0f, "expected a finite positive number");
    s.value_max = *vm;
  }
  if (auto rs = r.get_list<double>("rescale", "[slope, intercept]", 2); !rs.empty()) {
    require(r, "rescale",
            rs.size() == 2 && std::isfinite(rs[0]) && rs[0] != 0.0 && std::isfinite(rs[1]),
            "expected [slope, intercept] (HU = slope * file value + intercept), slope non-zero");
    require(r, "rescale", !phantom, "only for volumes from files (phantoms are in HU already)");
    s.rescale = ValueMap{rs[0], rs[1]};
  }
}

// [scene.raw], [scene.nrrd], [scene.metaimage], [scene.nifti], [scene.dicom]: the volume's file
// (or directory), relative to the scenario.
void read_volume_files(Reader& r, const std::string& file, SceneSpec& s) {
  const auto dir = std::filesystem::path(file).parent_path();
  auto resolve = [&](const std::string& f) { return (dir / f).lexically_normal().string(); };
  if (const toml::table* raw = r.subtable("raw")) {
    Reader rr(file, *raw, "scene.raw");
    if (s.volume != "raw") r.fail(r.node("raw"), "raw", "only for volume = \"raw\"");
    const auto f = rr.get<std::string>("file", "a path");
    if (!f)
      rr.fail(nullptr, "file", "missing (path of the raw voxel file, relative to the scenario)");
    s.raw.file = resolve(*f);
    const auto dims = rr.get_list<int>("dims", "[nx, ny, nz]", 3);
    if (dims.size() != 3 || dims[0] < 1 || dims[1] < 1 || dims[2] < 1)
      rr.fail(rr.node("dims"), "dims", "expected [nx, ny, nz] of positive integers");
    s.raw.dims = {dims[0], dims[1], dims[2]};
    try {
      s.raw.type = parse_voxel_type(
          rr.get<std::string>("type", "\"uint8\", \"uint16\", \"int16\" or \"float32\"")
              .value_or("uint8"));
    } catch (const std::invalid_argument& e) {
      rr.fail(rr.node("type"), "type", e.what());
    }
    try {
      s.raw.endian =
          parse_endian(rr.get<std::string>("endian", "\"little\" or \"big\"").value_or("little"));
    } catch (const std::invalid_argument& e) {
      rr.fail(rr.node("endian"), "endian", e.what());
    }
    if (auto sp = rr.get_list<float>("spacing", "[sx, sy, sz] of positive numbers", 3);
        !sp.empty()) {
      if (sp.size() != 3 ||
          !std::all_of(sp.begin(), sp.end(), [](float v) { return std::isfinite(v) && v > 0; }))
        rr.fail(rr.node("spacing"), "spacing",
                "expected [sx, sy, sz] of positive numbers (voxel size, e.g. mm)");
      s.raw.spacing = {sp[0], sp[1], sp[2]};
    }
    rr.reject_unknown();
  } else if (s.volume == "raw") {
    r.fail(nullptr, "raw", "missing table [scene.raw] with file, dims, type, endian, spacing");
  }
  // [scene.nrrd], [scene.metaimage], [scene.nifti]: a header file; [scene.dicom]: the
  // series' directory; relative to the scenario (a misplaced table is named before a missing one)
  for (const VolumeFileKind& kind : kVolumeFileKinds)
    if (r.subtable(kind.name) && s.volume != kind.name)
      r.fail(r.node(kind.name), kind.name, fmt::format("only for volume = \"{}\"", kind.name));
  for (const VolumeFileKind& kind : kVolumeFileKinds) {
    const std::string k = kind.name;
    if (const toml::table* ft = r.subtable(k)) {
      Reader fr(file, *ft, "scene." + k);
      const auto f = fr.get<std::string>(kind.key, "a path");
      if (!f)
        fr.fail(nullptr, kind.key,
                fmt::format("missing (path of the {}, relative to the scenario)", kind.what));
      s.volume_file = resolve(*f);
      fr.reject_unknown();
    } else if (s.volume == k) {
      r.fail(nullptr, k, fmt::format("missing table [scene.{}] with {}", k, kind.key));
    }
  }
}

// transfer_function = "PRESET" (a named HU preset) or a [scene.transfer_function] table.
void read_scene_transfer_function(Reader& r, SceneSpec& s) {
  if (const toml::node* tfn = r.node("transfer_function"); tfn && tfn->is_string()) {
    try {
      apply_transfer_function_preset(s, *tfn->value<std::string>());
    } catch (const std::invalid_argument& e) {
      r.fail(tfn, "transfer_function", e.what());
    }
  } else if (tfn && !tfn->is_table()) {
    r.fail(tfn, "transfer_function",
           "expected a preset name (\"ct-bone\", \"ct-vessels-bone\", \"ct-soft-tissue\", "
           "\"ct-abdomen\") or a "
           "table with points");
  } else if (const toml::table* tf = r.subtable("transfer_function")) {
    s.transfer_function = read_transfer_function(r, *tf, s.tf_units);
  }
}

SceneSpec read_scene(const std::string& file, const toml::table& t) {
  Reader r(file, t, "scene");
  SceneSpec s;
  const bool phantom = read_volume(r, s);
  read_views(r, s);
  read_framing(r, s);
  read_values(r, s, phantom);
  read_volume_files(r, file, s);
  s.raw.value_max = s.value_max;
  read_scene_transfer_function(r, s);
  r.reject_unknown();
  return s;
}

// [run] methods: every name known, and every one's schedule allowing every n.
void read_methods(Reader& r, RunSpec& run) {
  if (const toml::node* m = r.node("methods")) {
    const toml::array* arr = m->as_array();
    if (!arr || arr->empty()) r.fail(m, "methods", "expected a list of method names");
    for (const toml::node& e : *arr) {
      if (!e.is_string()) r.fail(&e, "methods", "expected a list of method names");
      try {
        method_by_name(*e.value<std::string>());
      } catch (const std::invalid_argument& err) {
        r.fail(&e, "methods", err.what());
      }
      // the schedule must allow every n (binary swap: powers of two; radix-k: the product)
      for (int v : run.n)
        try {
          make_schedule(method_by_name(*e.value<std::string>()).schedule,
                        {64, 64, v, rank_order()});
        } catch (const std::invalid_argument& err) {
          r.fail(&e, "methods", fmt::format("n = {}: {}{}", v, err.what(), schedules_that_run(v)));
        }
      // the canonical spelling ("bslmbrc" is BSLMBRC): results and cache keys name it alike
      run.methods.push_back(method_by_name(*e.value<std::string>()).name);
    }
  }
}

// [run] the machine: network model, platform, reference, costs, processors per node,
// crosstraffic, noise, seeds and SimGrid's precisions.
void read_machine(Reader& r, const std::filesystem::path& dir, RunSpec& run) {
  if (auto model = r.get<std::string>("model", "a network model name")) {
    try {
      run.model = sim::check_network_model(*model);
    } catch (const std::invalid_argument& err) {
      r.fail(r.node("model"), "model", err.what());
    }
  }
  if (auto p = r.get<std::string>("platform", "a platform name or path")) run.platform = *p;
  if (auto ref = r.get<std::string>("reference", "a reference table path"))
    run.reference = (dir / *ref).lexically_normal().string();
  if (auto c = r.get<std::string>("costs", "a calibration file path"))
    run.costs = (dir / *c).lexically_normal().string();
  if (auto ppn = r.get<int>("processors_per_node", "1 or 2")) {
    require(r, "processors_per_node", *ppn == 1 || *ppn == 2, "expected 1 or 2");
    run.processors_per_node = *ppn;
  }
  if (auto c = r.get<std::string>("compute", "\"calibration\" or \"host-speed\"")) {
    require(r, "compute", *c == "calibration" || *c == "host-speed",
            "expected \"calibration\" (the calibration's seconds on any host) or \"host-speed\" "
            "(scaled by each SimGrid XML host's speed)");
    run.compute = *c;
  }
  if (auto v = r.get<std::string>("network_values", "\"auto\", \"fitted\" or \"datasheet\"")) {
    require(r, "network_values", *v == "auto" || *v == "fitted" || *v == "datasheet",
            "expected \"auto\" (fitted on the scenario's own platform, datasheet under "
            "--platform), \"fitted\" (the calibration's fitted network where it has one) or "
            "\"datasheet\" (the platform file's values)");
    run.network_values = *v;
  }
  if (const toml::table* hosts = r.subtable("hosts")) {
    Reader hr(r.file(), *hosts, "run.hosts");
    if (const toml::node* names = hr.node("names")) {
      const toml::array* arr = names->as_array();
      if (!arr || arr->empty()) hr.fail(names, "names", "expected a list of host names");
      for (const toml::node& e : *arr) {
        if (!e.is_string()) hr.fail(&e, "names", "expected a list of host names");
        run.hosts.names.push_back(*e.value<std::string>());
      }
    }
    if (auto m = hr.get<std::string>("match", "a regular expression")) run.hosts.match = *m;
    if (run.hosts.names.empty() == run.hosts.match.empty())
      hr.fail(nullptr, run.hosts.names.empty() ? "names" : "match",
              "expected either names = [\"host\", ...] or match = \"regex\", not both");
    hr.reject_unknown();
  }
  if (const toml::node* ct = r.node("crosstraffic")) {
    if (!ct->is_boolean()) r.fail(ct, "crosstraffic", "expected true or false");
    run.crosstraffic = *ct->value<bool>();
  }
  if (auto nz = r.get<std::string>("noise", "\"on\" or \"off\"")) {
    require(r, "noise", *nz == "on" || *nz == "off", "expected \"on\" or \"off\"");
    run.noise = *nz == "on";
  }
  if (auto sd = r.get<int>("seeds", "an integer in [1, 1000]")) {
    require(r, "seeds", *sd >= 1 && *sd <= 1000, "expected an integer in [1, 1000]");
    run.seeds = *sd;
  }
  if (auto p = r.get<double>("surf_precision_s", "a number of seconds")) {
    require(r, "surf_precision_s", *p > 0 && *p <= 1e-6,
            "expected SimGrid's clock precision in (0, 1e-6] seconds (default 1e-15)");
    run.precision.clock_s = *p;
  }
  if (auto p = r.get<double>("maxmin_precision", "a number")) {
    require(r, "maxmin_precision", *p > 0 && *p <= 1,
            "expected SimGrid's sharing precision in (0, 1] (default 1e-5)");
    run.precision.sharing = *p;
  }
}

// Before anything is simulated or rendered: the platform exists and has the nodes every n
// needs, and the machine can hold every frame (refused with its estimate).
void check_run_fits(Reader& r, const std::filesystem::path& dir, const SceneSpec& scene,
                    const toml::table* platform_patch, RunSpec& run) {
  try {
    // a path, or a SimGrid XML file (never a name under platforms/): beside the scenario
    const bool beside = run.platform.find('/') != std::string::npos ||
                        std::filesystem::path(run.platform).extension() == ".xml";
    const std::string path_like =
        beside ? (dir / run.platform).lexically_normal().string() : run.platform;
    sim::PlatformSpec spec = sim::load_platform(path_like, run.platform_dir, platform_patch);
    run.platform = path_like;
    if (!run.hosts.empty()) {
      if (spec.simgrid_xml.empty())
        r.fail(r.node("hosts"), "hosts",
               fmt::format("only for a SimGrid XML platform (run.platform = \"FILE.xml\"), not {}",
                           spec.name));
      try {
        sim::select_xml_hosts(spec, run.hosts);
      } catch (const std::runtime_error& e) {
        r.fail(r.node("hosts"), "hosts", e.what());
      }
    }
    if (run.compute == "host-speed" && !(spec.xml_reference_speed_flops > 0))
      r.fail(r.node("compute"), "compute",
             fmt::format("\"host-speed\" needs a SimGrid XML platform whose root zone has the "
                         "property sortlast.calibration_host_speed_flops ({} has none)",
                         spec.file));
    for (int n : run.n) {
      const int nodes = (n + run.processors_per_node - 1) / run.processors_per_node;
      if (nodes > spec.max_nodes)
        r.fail(r.node("n"), "n",
               fmt::format("n = {} needs {} nodes, platform {} has {}", n, nodes, spec.name,
                           spec.max_nodes));
    }
  } catch (const std::runtime_error& err) {
    if (dynamic_cast<const ScenarioError*>(&err)) throw;
    r.fail(r.node("platform"), "platform", err.what());
  }
  for (int n : run.n)
    if (const std::string refusal = frame_refusal(scene, n); !refusal.empty())
      r.fail(r.node("n"), "n", refusal);
}

RunSpec read_run(const std::string& file, const toml::table& t, const SceneSpec& scene,
                 const toml::table* platform_patch) {
  Reader r(file, t, "run");
  RunSpec run;
  const auto dir = std::filesystem::path(file).parent_path();
  run.platform_dir = default_platform_dir(file);
  if (auto n = r.get_list<int>("n", "a list of processor counts", 1); !n.empty()) run.n = n;
  for (int v : run.n)
    if (v < 1 || v > 4096) r.fail(r.node("n"), "n", fmt::format("{} is not in [1, 4096]", v));
  read_methods(r, run);
  if (run.methods.empty()) // the study's seven, all binary swap
    for (int v : run.n)
      if (!is_power_of_two(v))
        r.fail(r.node("n"), "n",
               fmt::format("{} is not a power of two (the default methods are binary swap; name "
                           "methods such as 23swap-MBR-RLE for other n){}",
                           v, schedules_that_run(v)));
  read_machine(r, dir, run);
  r.reject_unknown();
  check_run_fits(r, dir, scene, platform_patch, run);
  return run;
}

std::string read_output(const std::string& file, const toml::table& t) {
  Reader r(file, t, "output");
  std::string out;
  if (auto f = r.get<std::string>("json", "a results file path")) out = *f;
  r.reject_unknown();
  return out;
}

} // namespace

std::string frame_refusal(const SceneSpec& scene, int n) {
  const std::string refusal = memory_refusal(
      frame_bytes(std::uint64_t(scene.width), std::uint64_t(scene.height), std::uint64_t(n)),
      " of subimages and compositing buffers");
  if (refusal.empty()) return {};
  return fmt::format("screen {} x {} at n = {} {}", scene.width, scene.height, n, refusal);
}

void apply_transfer_function_preset(SceneSpec& scene, const std::string& name) {
  const TransferFunction preset = transfer_function_preset(name);
  scene.tf_preset = name;
  scene.transfer_function = preset.points();
  scene.tf_units = preset.units();
}

void apply_scene_overrides(Scenario& sc, const SceneOverrides& o) {
  SceneSpec& s = sc.scene;
  if (!o.volume.empty()) {
    const auto& phantoms = phantom_names();
    const std::filesystem::path p(o.volume);
    // a phantom by name, else a file or a series by the loaders' own extension rule
    const std::string kind = std::find(phantoms.begin(), phantoms.end(), o.volume) != phantoms.end()
                                 ? o.volume
                                 : volume_file_format(o.volume);
    if (kind.empty()) {
      const std::string nearest = nearest_name(o.volume, phantoms);
      throw std::invalid_argument(fmt::format(
          "--volume {}: expected a phantom ({}), a .nrrd/.nhdr, .mha/.mhd or .nii/.nii.gz/.hdr "
          "file, "
          "or a DICOM series' directory (a raw volume needs a scenario's [scene.raw]){}",
          o.volume, fmt::join(phantoms, ", "),
          nearest.empty() ? "" : fmt::format(": did you mean {}?", nearest)));
    }
    const bool phantom = volume_file_kind(kind) == nullptr;
    if (!phantom && !std::filesystem::exists(p))
      throw std::invalid_argument(fmt::format("--volume {}: no such file", o.volume));
    s.volume = kind;
    s.size = phantom ? phantom_default_dims(kind) : std::array<int, 3>{0, 0, 0};
    s.volume_file =
        phantom ? std::string() : std::filesystem::absolute(p).lexically_normal().string();
    s.raw = RawSpec{};
    s.rescale.reset(); // the scenario's was for its own file
    s.value_max = 0.0f;
  }
  if (!o.transfer_function.empty()) {
    try {
      apply_transfer_function_preset(s, o.transfer_function);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          fmt::format("--transfer-function {}: {}", o.transfer_function, e.what()));
    }
  }
}

std::string source_tree_path(const std::string& relative) {
  return (std::filesystem::path(SORTLAST_SOURCE_DIR) / relative).lexically_normal().string();
}

Scenario load_scenario(const std::string& path, const toml::table* patch,
                       const toml::table* platform_patch) {
  toml::table root;
  try {
    root = sim::parse_toml_file(path, "scenario file");
  } catch (const std::runtime_error& e) {
    throw ScenarioError(e.what());
  }
  if (patch) sim::merge_toml(root, *patch);
  Scenario sc;
  sc.path = path;
  Reader top(path, root, "");
  const toml::table* scene = top.subtable("scene");
  const toml::table* run = top.subtable("run");
  const toml::table* output = top.subtable("output");
  top.node("expect");   // [[expect]], read last: it names methods and cases of the run
  top.reject_unknown(); // first, so a misplaced key is named before anything else
  if (!scene) top.fail(nullptr, "scene", "missing table [scene]");
  sc.scene = read_scene(path, *scene);
  if (run) {
    sc.run = read_run(path, *run, sc.scene, platform_patch);
  } else {
    sc.run.platform_dir = default_platform_dir(path);
  }
  if (sc.run.methods.empty())
    for (const Method& m : all_methods())
      sc.run.methods.emplace_back(m.name);
  if (output) sc.run.output = read_output(path, *output);
  try {
    sc.expectations = read_expectations(path, root);
  } catch (const std::runtime_error& e) {
    throw ScenarioError(e.what());
  }
  return sc;
}

} // namespace sortlast::app
