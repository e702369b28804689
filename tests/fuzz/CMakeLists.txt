# libFuzzer targets (configure with clang and -DSORTLAST_FUZZ=ON; tools/test.sh does). Each
# reads hostile bytes through one of the program's readers; seeds under corpus/<target>/.
# CTest label `fuzz`: every target for a fixed budget of runs over its seeds (a few seconds each:
# the in-memory targets run 10x SORTLAST_FUZZ_RUNS, the file readers SORTLAST_FUZZ_RUNS), new
# inputs kept in the build tree, never in the sources. Long runs: tools/fuzz.sh (README.md here).
set(SORTLAST_FUZZ_RUNS 2000 CACHE STRING "libFuzzer runs per file-reading target in the fuzz label")

function(sortlast_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}) # "tests/fuzz/fuzz_input.hpp"
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

sortlast_fuzz_target(fuzz_wire fuzz_wire.cpp)
target_link_libraries(fuzz_wire PRIVATE sortlast_kernels)
sortlast_fuzz_target(fuzz_volume fuzz_volume.cpp)
target_link_libraries(fuzz_volume PRIVATE sortlast_kernels)
set(readers scenario platform calibration sweep trace case_result results reference subimages)
set(k 1)
foreach(reader ${readers})
  sortlast_fuzz_target(fuzz_${reader} fuzz_text_readers.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE FUZZ_READER=${k}
                             SORTLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_${reader} PRIVATE sortlast_app)
  math(EXPR k "${k} + 1")
endforeach()

add_executable(make-wire-seeds make_wire_seeds.cpp)
target_link_libraries(make-wire-seeds PRIVATE sortlast_kernels)

# the readers take paths: each input is a file, written to memory where the system has a tmpfs
set(fuzz_env "ASAN_OPTIONS=detect_leaks=1;UBSAN_OPTIONS=print_stacktrace=1")
if(IS_DIRECTORY /dev/shm)
  list(APPEND fuzz_env "TMPDIR=/dev/shm")
endif()
foreach(target wire volume ${readers})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${target})
  set(runs ${SORTLAST_FUZZ_RUNS})
  if(target STREQUAL "wire" OR target STREQUAL "subimages")
    math(EXPR runs "${runs} * 10")
  endif()
  add_test(NAME fuzz.${target}
           COMMAND sh -c "rm -rf '${work}' && mkdir -p '${work}' && exec \"$0\" -runs=${runs} -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 -print_final_stats=1 '${work}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}'"
                   $<TARGET_FILE:fuzz_${target}>)
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz TIMEOUT 600
                       ENVIRONMENT "${fuzz_env}")
endforeach()
