#pragma once
// Procedural volumes, generated deterministically at any size. Values are 12-bit CT-like
// numbers (value = Hounsfield units + 1024: air 0, fat ~924, water 1024, soft tissue
// 1040-1090, contrast-enhanced blood ~1224, bone 1700-2000), value_max 4095; their value map
// is kCtStorageToHu (slope 1, intercept -1024), so HU transfer functions apply to them too.
//
// What each is meant to resemble, and what it cannot:
// - belly (512 x 512 x 730 at full size): an abdomen CT, z along the body axis: elliptic body
//   with skin, subcutaneous fat and a muscle wall, liver, kidneys, aorta, a stomach with a gas
//   bubble, bowel gas pockets, a segmented spine and iliac wings low down. It fills most of a
//   512 x 512 screen seen from the side, as the study's VD1 does. It cannot reproduce real
//   anatomy's texture and noise: its tissues are piecewise constant, so empty-space skipping
//   and early termination behave somewhat better than on real CT.
// - skull (512 x 512 x 448): a head: skin, a bone shell, brain with two ventricles, eye
//   sockets with globes, a nasal sinus cavity open to the outside, a neck with spine below.
//   A shell with cavities, like the study's VD2; no fine bone structure.
//   belly and skull are these piecewise-constant phantoms, unchanged since phantom version 2
//   (so old results stay reproducible); "belly-v2" and "skull-v2" name the same voxels.
// - belly-v3 (512 x 512 x 730) and skull-v3 (512 x 512 x 448): textured versions that look like
//   real CT to a compositor (phantoms_textured.cpp): seeded band-limited texture and scanner
//   noise in every tissue, partial-volume edges over about one voxel, gas in bowel loops, colon
//   and stomach, lung bases and the heart in the top slices, contrast vessels (aorta, inferior
//   vena cava, renal, celiac, mesenteric and iliac arteries, portal system, hepatic veins), bone
//   as a cortical shell over textured trabecular bone (vertebrae with arches and processes,
//   lower ribs, iliac wings, sacrum, femoral heads); skull-v3: scalp, skull with outer and inner
//   tables and diploe, skull base with petrous ridges and mastoid air cells, orbits, nasal
//   cavity with septum and turbinates, maxillary, frontal and ethmoid sinuses, mandible and
//   teeth, brain with sulci and ventricles, cervical spine, carotid, vertebral and cerebral
//   arteries, jugular veins and the sagittal sinus. Seen through a clinical preset
//   (transfer_function.hpp) their subimages have blank pixels inside their bounding
//   rectangles and row spans, as real CT does. Still no real anatomy: shapes are ellipsoids,
//   tubes and noise iso-surfaces, placed by hand.
// - cube (256 x 256 x 256): a hand-made solid cube of half the volume's side in the centre,
//   meant to be rendered at one voxel per pixel, so that it is small on a 512 x 512 screen
//   and leaves it sparse (the study's VD3).
// Synthetic scenes for tests and what-if studies:
// - blobs: seeded random ellipsoids; torus: a doughnut (defeats a single bounding rectangle);
//   slab: a thin tilted slab (diagonal on screen: MBR wins); dense: every voxel filled.
#include "scene/volume.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sortlast {

constexpr float kCtValueMax = 4095.0f;
// Bump whenever a phantom's voxels change for the same name, size and seed: it is part of the
// subimage cache key, so stale renders are never reused.
constexpr int kPhantomVersion = 4; // 3: belly-v3, skull-v3 added; 4: belly-v3 ribs curved

// Names accepted by make_phantom.
const std::vector<std::string>& phantom_names();
// Full-size dimensions of a named phantom (the study's sizes for belly, skull, cube).
std::array<int, 3> phantom_default_dims(const std::string& name);
// Throws std::invalid_argument for an unknown name (listing the valid ones).
Volume make_phantom(const std::string& name, std::array<int, 3> dims, std::uint64_t seed = 1,
                    int threads = 0);

} // namespace sortlast
