#pragma once
// Turns a scenario's scene into subimages: builds the volume only when needed, renders one view
// for n processors, and caches the subimages on disk keyed by a hash of everything that
// determines them (volume and its parameters or file content, transfer function, camera, view,
// n, screen, sampling, renderer version).
#include "scene/raycast.hpp"
#include "tools/study/scenario.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sortlast::app {

// Bump when the renderer's output changes for the same inputs: it invalidates every cache entry.
constexpr int kRendererVersion = 1;

// Where subimages and work traces are cached unless --cache-dir says otherwise:
// $SORTLAST_CACHE_DIR, else $XDG_CACHE_HOME/sortlast, else $HOME/.cache/sortlast (the same folder
// from any working directory, so a run elsewhere reuses what was rendered).
std::string default_cache_directory();

struct CacheOptions {
  bool enabled = true;
  std::string directory = default_cache_directory();
};

struct RenderedView {
  std::vector<SparseSubimage> subimages;
  Camera camera;
  VisibilityOrder order;
  bool cache_hit = false;
  RenderStats stats;        // zero on a cache hit
  double volume_wall_s = 0; // building or loading the volume and its brick table (0 on a hit)
  double render_wall_s = 0; // ray casting (0 on a cache hit)
  std::string cache_file;
};

class SceneRenderer {
public:
  SceneRenderer(SceneSpec scene, CacheOptions cache);
  ~SceneRenderer();

  // Subimages for the decomposition that follows `tree` (a schedule's: schedule_tree()); the
  // int forms use the standard tree of n (the binary tree for n = 2^s).
  RenderedView render(const CompositingTree& tree, int view);
  RenderedView render(int n, int view) { return render(CompositingTree::standard(n), view); }
  // The canonical description hashed into the cache key (JSON text).
  std::string cache_key(const CompositingTree& tree, int view);
  std::string cache_key(int n, int view) { return cache_key(CompositingTree::standard(n), view); }
  Camera camera(int view); // (may load a NRRD or MetaImage volume for its extent and spacing)
  // Front/back flags of the k-d decomposition for n processors at a view (no rendering).
  VisibilityOrder visibility(const CompositingTree& tree, int view);
  const Volume& volume(); // built or loaded on first use
  // What render() casts with, for code that times the ray caster itself (bench/render_bench):
  // the scene's transfer function, the settings (the renderer's defaults with the scene's step)
  // and the k-d decomposition that follows `tree`.
  TransferFunction transfer_function() const;
  RenderSettings render_settings() const;
  KdDecomposition decomposition(const CompositingTree& tree);

private:
  std::string volume_identity(); // phantom parameters, or the data's content hash, plus spacing,
                                 // voxel type and value map for volumes from files
  Box3 bounds();                 // the volume's extent (loads a NRRD/MetaImage volume)
  Spacing spacing();             // the voxel size (1 for phantoms)
  bool from_file() const;        // raw, NRRD or MetaImage

  SceneSpec scene_;
  CacheOptions cache_;
  std::unique_ptr<Volume> volume_;
  std::unique_ptr<SegmentedRayCaster> caster_;
  std::optional<std::string> identity_;
};

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h = 1469598103934665603ull);

} // namespace sortlast::app
