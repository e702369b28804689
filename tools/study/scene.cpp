#include "tools/study/scene.hpp"

#include "tools/study/progress_line.hpp"

#include "scene/io/volume_io.hpp"
#include "scene/phantoms/phantoms.hpp"
#include "tools/store/checked_file.hpp"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>

namespace sortlast::app {

std::string default_cache_directory() {
  auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v && *v ? std::string(v) : std::string();
  };
  if (std::string d = env("SORTLAST_CACHE_DIR"); !d.empty()) return d;
  if (std::string d = env("XDG_CACHE_HOME"); !d.empty())
    return (std::filesystem::path(d) / "sortlast").string();
  if (std::string d = env("HOME"); !d.empty())
    return (std::filesystem::path(d) / ".cache" / "sortlast").string();
  return ".cache/sortlast";
}

namespace {
// 2: the body carries its size and CRC-32 (checked_file.hpp)
constexpr const char* kCacheMagic = "SORTLAST-SUBIMAGES 2";
const RenderSettings kSettings{}; // defaults; step comes from the scene

// A volume file that is not there, and how to get a real one.
std::runtime_error missing_volume(const std::string& file) {
  return std::runtime_error(
      fmt::format("{}: cannot open volume file (no such file): tools/get-ct.sh makes a real head "
                  "CT, data/cranium-ct.nrrd, and --volume FILE runs any scenario on it",
                  file));
}

std::string file_content_hash(const std::string& file) {
  if (!std::filesystem::exists(file)) throw missing_volume(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) // worded as the volume readers word it (voxel_decode.hpp)
    throw std::runtime_error(
        fmt::format("{}: cannot open volume file ({})", file,
                    std::filesystem::exists(file) ? std::strerror(errno) : "no such file"));
  std::vector<char> buf(1 << 20);
  std::uint64_t h = 1469598103934665603ull;
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    h = fnv1a64(buf.data(), static_cast<std::size_t>(in.gcount()), h);
  }
  return fmt::format("{:016x}", h);
}
} // namespace

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i)
    h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

SceneRenderer::SceneRenderer(SceneSpec scene, CacheOptions cache)
    : scene_(std::move(scene)), cache_(std::move(cache)) {}
SceneRenderer::~SceneRenderer() = default;

TransferFunction SceneRenderer::transfer_function() const {
  if (!scene_.transfer_function.empty())
    return TransferFunction(scene_.transfer_function, scene_.tf_units);
  return default_transfer_function(scene_.volume);
}

RenderSettings SceneRenderer::render_settings() const {
  RenderSettings settings = kSettings;
  settings.step = scene_.step;
  return settings;
}

KdDecomposition SceneRenderer::decomposition(const CompositingTree& tree) {
  return KdDecomposition(bounds(), tree);
}

bool SceneRenderer::from_file() const {
  return scene_.volume == "raw" || volume_file_kind(scene_.volume) != nullptr;
}

const Volume& SceneRenderer::volume() {
  if (!volume_) {
    // a shipped scenario whose data is not here: say how to get it (the readers' message first)
    const std::string& file = scene_.volume == "raw" ? scene_.raw.file : scene_.volume_file;
    if (from_file() && !std::filesystem::exists(file)) throw missing_volume(file);
    const ProgressLine line(from_file()
                                ? fmt::format("reading volume {}", file)
                                : fmt::format("building phantom {} ({} x {} x {})", scene_.volume,
                                              scene_.size[0], scene_.size[1], scene_.size[2]));
    if (scene_.volume == "raw")
      volume_ = std::make_unique<Volume>(load_raw(scene_.raw));
    else if (scene_.volume == "nrrd")
      volume_ = std::make_unique<Volume>(load_nrrd(scene_.volume_file, scene_.value_max));
    else if (scene_.volume == "metaimage")
      volume_ = std::make_unique<Volume>(load_metaimage(scene_.volume_file, scene_.value_max));
    else if (scene_.volume == "nifti")
      volume_ = std::make_unique<Volume>(load_nifti(scene_.volume_file, scene_.value_max));
    else if (scene_.volume == "dicom")
      volume_ = std::make_unique<Volume>(load_dicom_series(scene_.volume_file, scene_.value_max));
    else
      volume_ = std::make_unique<Volume>(make_phantom(scene_.volume, scene_.size, scene_.seed));
    // the scene's rescale maps the file's values to HU, after the loader's storage map
    if (scene_.rescale) volume_->set_to_value(volume_->to_value().then(*scene_.rescale));
  }
  return *volume_;
}

std::string SceneRenderer::volume_identity() {
  if (!identity_) {
    nlohmann::json v;
    v["kind"] = scene_.volume;
    if (scene_.volume == "raw") {
      v["content"] = file_content_hash(scene_.raw.file);
      v["dims"] = scene_.raw.dims;
      v["type"] = voxel_type_name(scene_.raw.type);
      v["endian"] = scene_.raw.endian == Endian::Little ? "little" : "big";
      v["value_max"] = scene_.value_max;
    } else if (volume_file_kind(scene_.volume)) {
      // the header (type, sizes, spacing, encoding) and the voxels as loaded, so that a change
      // to a detached data file re-renders too; a DICOM series' headers are many files, and
      // what of them reaches the render is the voxels, spacing and value map below
      if (scene_.volume != "dicom") v["header"] = file_content_hash(scene_.volume_file);
      const Volume& vol = volume();
      v["voxels"] = fmt::format(
          "{:016x}", fnv1a64(vol.data().data(), vol.data().size() * sizeof(std::uint16_t)));
      v["dims"] = vol.dims();
      v["value_max"] = vol.value_max();
    } else {
      v["size"] = scene_.size;
      v["seed"] = scene_.seed;
      v["phantom_version"] = kPhantomVersion;
    }
    if (from_file()) { // spacing and value map as rendered (phantoms: always 1 and HU + 1024)
      v["spacing"] = spacing();
      if (scene_.rescale) v["rescale"] = {scene_.rescale->slope, scene_.rescale->intercept};
      if (scene_.volume != "raw") {
        const ValueMap& m = volume().to_value();
        v["to_value"] = {m.slope, m.intercept};
      }
    }
    identity_ = v.dump();
  }
  return *identity_;
}

Camera SceneRenderer::camera(int view) {
  Camera c = orbit_camera(bounds(), scene_.sweep, view, scene_.width, scene_.height,
                          scene_.pixel_size, spacing());
  if (scene_.pixel_size == 0.0f) c.pixel_size /= scene_.zoom; // the fitted framing, magnified
  return c;
}

Spacing SceneRenderer::spacing() {
  if (scene_.volume == "raw") return scene_.raw.spacing;
  if (from_file()) return volume().spacing(); // from the header
  return {1.0f, 1.0f, 1.0f};
}

std::string SceneRenderer::cache_key(const CompositingTree& tree, int view) {
  const int n = tree.leaves();
  nlohmann::json k;
  k["renderer"] = kRendererVersion;
  k["volume"] = nlohmann::json::parse(volume_identity());
  nlohmann::json tf = nlohmann::json::array();
  const TransferFunction tfn = transfer_function();
  for (const TfPoint& p : tfn.points())
    tf.push_back({p.value, p.r, p.g, p.b, p.alpha});
  k["transfer_function"] = tf;
  if (tfn.units() != TfUnits::Normalised) k["transfer_function_units"] = "hu";
  if (!scene_.tf_preset.empty()) k["transfer_function_preset"] = scene_.tf_preset;
  k["screen"] = {scene_.width, scene_.height};
  k["views"] = scene_.sweep.views;
  k["view"] = view;
  k["elevation_deg"] = scene_.sweep.elevation_deg;
  k["azimuth_offset_deg"] = scene_.sweep.azimuth_offset_deg;
  if (scene_.sweep.path == ViewPath::Elevation) { // (absent for orbits: old keys stay valid)
    k["view_path"] = "elevation";
    k["elevation_to_deg"] = scene_.sweep.elevation_to_deg;
  }
  if (scene_.sweep.tilt_deg != 0.0f) k["tilt_deg"] = scene_.sweep.tilt_deg;
  k["pixel_size"] = scene_.pixel_size;
  if (scene_.zoom != 1.0f) k["zoom"] = scene_.zoom; // (absent at 1: old keys stay valid)
  k["step"] = scene_.step;
  k["brick"] = kSettings.brick;
  k["termination"] = kSettings.termination;
  k["n"] = n;
  // (absent for the binary tree: the keys of binary-swap subimages stay valid)
  if (!tree.is_binary()) k["tree"] = tree.shape();
  return k.dump();
}

Box3 SceneRenderer::bounds() {
  if (scene_.volume == "raw") return {{0, 0, 0}, scene_.raw.dims};
  if (from_file()) return volume().bounds(); // its extent comes from the header
  return {{0, 0, 0}, scene_.size};
}

VisibilityOrder SceneRenderer::visibility(const CompositingTree& tree, int view) {
  return decomposition(tree).visibility(camera(view).direction);
}

RenderedView SceneRenderer::render(const CompositingTree& tree, int view) {
  const int n = tree.leaves();
  RenderedView out;
  out.camera = camera(view);
  const KdDecomposition kd = decomposition(tree);
  out.order = kd.visibility(out.camera.direction);

  const std::string key = cache_key(tree, view);
  const std::string hash = fmt::format("{:016x}", fnv1a64(key.data(), key.size()));
  out.cache_file = (std::filesystem::path(cache_.directory) / (hash + ".subimages")).string();
  if (cache_.enabled) {
    CheckedEntry entry = open_checked(out.cache_file, kCacheMagic, key);
    if (entry.state == CheckedEntry::State::Intact) {
      try {
        for (int r = 0; r < n; ++r)
          out.subimages.push_back(SparseSubimage::read(entry.body));
        if (entry.body.peek() != std::char_traits<char>::eof())
          throw std::runtime_error("bytes after the last subimage");
        out.cache_hit = true;
        return out;
      } catch (const std::exception& e) {
        entry.problem = e.what();
        entry.state = CheckedEntry::State::Damaged;
      }
    }
    if (entry.state != CheckedEntry::State::Missing)
      fmt::print(stderr, "sortlast: warning: {}: {} cache entry ({}), rendering again\n",
                 out.cache_file, entry.state == CheckedEntry::State::Stale ? "stale" : "damaged",
                 entry.problem);
    out.subimages.clear();
  }

  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  if (!caster_)
    caster_ =
        std::make_unique<SegmentedRayCaster>(volume(), transfer_function(), render_settings());
  const auto t1 = clock::now();
  {
    const ProgressLine line(fmt::format("rendering view {} at n = {}", view, n));
    out.subimages = caster_->render(out.camera, kd, &out.stats);
  }
  out.volume_wall_s = std::chrono::duration<double>(t1 - t0).count();
  out.render_wall_s = std::chrono::duration<double>(clock::now() - t1).count();
  if (cache_.enabled)
    write_checked(out.cache_file, kCacheMagic, key, [&](std::ostream& os) {
      for (const SparseSubimage& s : out.subimages)
        s.write(os);
    });
  return out;
}

} // namespace sortlast::app
