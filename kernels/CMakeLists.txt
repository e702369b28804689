# Pure pixel and image code: no SimGrid here, so every kernel is unit-testable in isolation.
# Two libraries: compositing (pixels, regions, rectangles, RLE, schedules, the per-processor
# protocol, the serial reference) reads without the scene part (volumes, phantoms, transfer
# functions, decomposition, ray casting), which builds on it.

# A schedule is one file in compositing/schedules/ plus one line in its schedule_list.def:
# the folder is globbed, so no list here needs a new entry.
file(GLOB schedule_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compositing/schedules/*.cpp)
add_library(sortlast_compositing STATIC
  compositing/bounding.cpp
  compositing/codec.cpp
  compositing/compositing_tree.cpp
  compositing/compositor.cpp
  compositing/footprint.cpp
  compositing/image.cpp
  compositing/inprocess.cpp
  compositing/memory_estimate.cpp
  compositing/method.cpp
  compositing/reference.cpp
  compositing/region.cpp
  compositing/rle.cpp
  compositing/schedule.cpp
  compositing/sparse_image.cpp
  compositing/synthetic.cpp
  compositing/wire.cpp
  ${schedule_sources}
)
target_include_directories(sortlast_compositing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/compositing)
# zlib and LZ4: the byte codecs on packed pixels (codec.hpp)
target_link_libraries(sortlast_compositing PUBLIC fmt::fmt PRIVATE ZLIB::ZLIB PkgConfig::LZ4)

add_library(sortlast_scene STATIC
  scene/camera.cpp
  scene/decomposition.cpp
  scene/inflate.cpp
  scene/metaimage_io.cpp
  scene/nrrd_io.cpp
  scene/phantoms.cpp
  scene/phantoms_textured.cpp
  scene/raycast.cpp
  scene/transfer_function.cpp
  scene/volume.cpp
  scene/volume_io.cpp
  scene/voxel_decode.cpp
)
target_include_directories(sortlast_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scene)
target_link_libraries(sortlast_scene PUBLIC sortlast_compositing fmt::fmt Threads::Threads
                      PRIVATE ZLIB::ZLIB)

# Both, for the simulator and the tools.
add_library(sortlast_kernels INTERFACE)
target_link_libraries(sortlast_kernels INTERFACE sortlast_compositing sortlast_scene)
