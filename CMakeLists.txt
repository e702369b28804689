cmake_minimum_required(VERSION 3.18)
project(sortlast VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the simulator and its benchmarks are meant to be fast out of the box.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SORTLAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SORTLAST_BUILD_BENCH "Build the Google Benchmark binary sortlast-bench" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# The dev preset (CMakePresets.json) turns warnings into errors, so a new warning fails fast.
option(SORTLAST_WERROR "Treat compiler warnings as errors" OFF)
if(SORTLAST_WERROR)
  add_compile_options(-Werror)
endif()
# The SMPI cross-check loads the MPI program as a shared module, once per simulated rank
# (mpi/CMakeLists.txt): the static libraries it links must be position-independent, and
# statics defined in headers must not be merged across the ranks' copies (GCC's unique symbols).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-gnu-unique)
endif()
# libFuzzer targets (tests/fuzz/): clang only; they need the sanitizers, and every library built
# with coverage instrumentation (fuzzer-no-link) so the fuzzer sees the readers' branches.
option(SORTLAST_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; implies SORTLAST_SANITIZE)" OFF)
if(SORTLAST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SORTLAST_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(SORTLAST_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SORTLAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # The sanitizer pass checks memory and UB, not speed: -O1 (what ASan's documentation suggests)
  # with assertions on compiles in a fraction of -O3's time.
  set(CMAKE_CXX_FLAGS_RELEASE "-O1")
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false -Wmaybe-uninitialized in libstdc++ (std::regex, used by CLI11) under ASan
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMGRID REQUIRED IMPORTED_TARGET simgrid>=3.32)
find_package(fmt REQUIRED)
find_package(Boost REQUIRED)            # Boost.Graph is header-only
find_package(Catch2 2 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)            # gzip NRRD, compressed MetaImage, the zlib codec
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4) # the LZ4 codec
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE) # calibration: least squares, SVD
# DCMTK: DICOM series (kernels/scene/io/dicom_io.cpp). Debian's DCMTKConfig.cmake sets
# DCMTK_FOUND false without the optional tool packages, and its dcmtk.pc requires sndfile and
# libtiff's development files; the five libraries the reader uses are found directly.
add_library(sortlast_dcmtk INTERFACE)
foreach(lib dcmjpls dcmjpeg dcmimgle dcmdata oflog ofstd)
  find_library(DCMTK_${lib}_LIBRARY ${lib} REQUIRED)
  target_link_libraries(sortlast_dcmtk INTERFACE ${DCMTK_${lib}_LIBRARY})
endforeach()
find_path(DCMTK_INCLUDE_DIR dcmtk/dcmdata/dcfilefo.h REQUIRED)
find_package(GDCM REQUIRED)             # the tests' DICOM slices (tests/support/volume_writers.cpp)
# NIfTI-1/2 volumes (kernels/scene/io/nifti_io.cpp). Debian's NIFTIConfig.cmake names
# /usr/lib/libznz.so, which the package installs under the multiarch folder, so the library is
# found directly.
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_path(NIFTI2_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
add_library(sortlast_nifti2 INTERFACE)
target_link_libraries(sortlast_nifti2 INTERFACE ${NIFTI2_LIBRARY})
target_include_directories(sortlast_nifti2 SYSTEM INTERFACE ${NIFTI2_INCLUDE_DIR})

add_subdirectory(kernels)
add_subdirectory(sim)
add_subdirectory(tools)

# The MPI backend: build/sortlast-mpi when an MPI is installed (tools/setup.sh installs Open
# MPI), and build/sortlast-smpi, the same program for SimGrid's SMPI (smpirun).
option(SORTLAST_MPI "Build the MPI backend (and its SMPI build)" ON)
if(SORTLAST_MPI)
  find_package(MPI COMPONENTS CXX)
  add_subdirectory(mpi)
endif()

if(SORTLAST_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
