# Pure pixel and image code: no SimGrid here, so every kernel is unit-testable in isolation.
# Two libraries, one folder each: compositing (pixels, regions, rectangles, the codecs, the
# schedules, the per-processor protocol, the serial reference) reads without scene (volumes and
# their readers, phantoms, transfer functions, decomposition, ray casting), which builds on it.
# Includes are rooted here: "compositing/region.hpp", "scene/io/volume_io.hpp".
# A schedule is one file in compositing/schedules/ plus one line in its schedule_list.def, and a
# byte codec one file in compositing/codecs/ plus one line in byte_codec_list.def: both folders
# are globbed, so no list here needs a new entry (docs/extending.md).
file(GLOB schedule_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compositing/schedules/*.cpp)
file(GLOB codec_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compositing/codecs/*.cpp)
add_library(sortlast_compositing STATIC
  compositing/bounding.cpp
  compositing/compositing_tree.cpp
  compositing/compositor.cpp
  compositing/footprint.cpp
  compositing/image.cpp
  compositing/inprocess.cpp
  compositing/memory_estimate.cpp
  compositing/method.cpp
  compositing/near_names.cpp
  compositing/reference.cpp
  compositing/region.cpp
  compositing/schedule.cpp
  compositing/sparse_image.cpp
  compositing/synthetic.cpp
  compositing/wire.cpp
  ${codec_sources}
  ${schedule_sources}
)
target_include_directories(sortlast_compositing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# zlib and LZ4: the byte codecs on packed pixels (compositing/codecs/)
target_link_libraries(sortlast_compositing PUBLIC fmt::fmt PRIVATE ZLIB::ZLIB PkgConfig::LZ4)

add_library(sortlast_scene STATIC
  scene/camera.cpp
  scene/decomposition.cpp
  scene/raycast.cpp
  scene/transfer_function.cpp
  scene/volume.cpp
  scene/io/dicom_io.cpp
  scene/io/inflate.cpp
  scene/io/metaimage_io.cpp
  scene/io/nifti_io.cpp
  scene/io/nrrd_io.cpp
  scene/io/volume_io.cpp
  scene/io/voxel_decode.cpp
  scene/phantoms/phantoms.cpp
  scene/phantoms/phantoms_textured.cpp
)
target_include_directories(sortlast_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# DCMTK reads DICOM series, libnifti2 NIfTI-1/2 (scene/io/dicom_io.cpp, nifti_io.cpp)
target_link_libraries(sortlast_scene PUBLIC sortlast_compositing fmt::fmt Threads::Threads
                      PRIVATE ZLIB::ZLIB sortlast_dcmtk sortlast_nifti2)

# Both, for the simulator and the tools.
add_library(sortlast_kernels INTERFACE)
target_link_libraries(sortlast_kernels INTERFACE sortlast_compositing sortlast_scene)
