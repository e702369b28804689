# Pure pixel and image code: no SimGrid here, so every kernel is unit-testable in isolation.
add_library(sortlast_kernels STATIC
  bounding.cpp
  camera.cpp
  decomposition.cpp
  phantoms.cpp
  phantoms_textured.cpp
  raycast.cpp
  sparse_image.cpp
  transfer_function.cpp
  volume.cpp
  volume_io.cpp
  voxel_decode.cpp
  inflate.cpp
  nrrd_io.cpp
  metaimage_io.cpp
  compositor.cpp
  footprint.cpp
  image.cpp
  inprocess.cpp
  method.cpp
  reference.cpp
  region.cpp
  rle.cpp
  schedule.cpp
  compositing_tree.cpp
  schedules/registry.cpp
  schedules/binary_swap.cpp
  schedules/radix_k.cpp
  schedules/two_three_swap.cpp
  schedules/direct_send.cpp
  schedules/binary_tree.cpp
  synthetic.cpp
)
target_include_directories(sortlast_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sortlast_kernels PUBLIC fmt::fmt Threads::Threads PRIVATE ZLIB::ZLIB)
