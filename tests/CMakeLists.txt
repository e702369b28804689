include(Catch)
# The test sources mirror the code: kernels/, sim/, tools/ (one test_*.cpp per subject), with the
# shared helpers (a naive oracle, temporary folders, forking a simulation) in support/.
# A CTest entry whose name matches no Catch2 case would otherwise pass without running anything.
set(no_case_ran "No test cases matched|No tests ran")

add_executable(sortlast-tests
  support/main.cpp
  kernels/test_bad_input.cpp
  kernels/test_bounding.cpp
  kernels/test_codecs.cpp
  kernels/test_memory_estimate.cpp
  kernels/test_methods.cpp
  kernels/test_naive_packer.cpp
  kernels/test_numerics.cpp
  kernels/test_over.cpp
  kernels/test_pixel_buffer.cpp
  kernels/test_phantoms_textured.cpp
  kernels/test_region.cpp
  kernels/test_render.cpp
  kernels/test_rle.cpp
  kernels/test_schedule.cpp
  kernels/test_schedules.cpp
  kernels/test_volume_io.cpp
  kernels/test_volume_libraries.cpp
  kernels/test_wire.cpp
  support/volume_writers.cpp
  sim/test_platform_files.cpp
  sim/test_round_driver.cpp
  sim/test_system_model.cpp
  tools/test_expectations.cpp
  tools/test_least_squares.cpp
  tools/test_presets.cpp
  tools/test_realdata.cpp
  tools/test_scenario.cpp
  tools/test_scene.cpp
  tools/test_sweep_summary.cpp
  tools/test_atomic_file.cpp
)
# zlib: test inputs; zlib and LZ4: the codec tests' sizes, from the libraries directly
# GDCM and libnifti2: the volume readers' test inputs, written by each format's own library
target_link_libraries(sortlast-tests PRIVATE sortlast_app Catch2::Catch2 ZLIB::ZLIB PkgConfig::LZ4
                      gdcmMSFF sortlast_nifti2)
target_compile_definitions(sortlast-tests PRIVATE SORTLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SORTLAST_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
# Simulating tests fork a child per simulation (SimGrid: one engine per process).
add_executable(sortlast-sim-tests
  support/main.cpp
  sim/test_activity_replay.cpp
  sim/test_sim.cpp
  sim/test_sim_precision.cpp
  sim/test_sim_schedules.cpp
  sim/test_sim_system_model.cpp
  sim/test_topology.cpp
  tools/test_cache_safety.cpp
  tools/test_calibration.cpp
  tools/test_cli_small_runs.cpp
  tools/test_fork_pool.cpp
  tools/test_render_png.cpp
  tools/test_results_json.cpp
  tools/test_scenario_run.cpp
  tools/test_sweep.cpp
  tools/test_xml_platform.cpp
)
target_link_libraries(sortlast-sim-tests PRIVATE sortlast_app Catch2::Catch2 PNG::PNG) # PNG: decoding render's output
target_compile_definitions(sortlast-sim-tests PRIVATE SORTLAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SORTLAST_PROGRAM="$<TARGET_FILE:sortlast>" SORTLAST_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
add_dependencies(sortlast-sim-tests sortlast)
catch_discover_tests(sortlast-sim-tests TEST_SPEC "~[scenario]~[heavy]~[pool-helper]" PROPERTIES FAIL_REGULAR_EXPRESSION "${no_case_ran}" LABELS unit)
# Heavier numerical sweeps (n up to 1024 over four link rates): label `heavy`.
catch_discover_tests(sortlast-sim-tests TEST_SPEC "[heavy]" TEST_PREFIX "heavy: "
                     PROPERTIES FAIL_REGULAR_EXPRESSION "${no_case_ran}" LABELS heavy TIMEOUT 900)
# Heavier end-to-end scenario runs: label `scenario` (ctest -L unit skips them).
catch_discover_tests(sortlast-sim-tests TEST_SPEC "[scenario]" TEST_PREFIX "scenario: "
                     PROPERTIES FAIL_REGULAR_EXPRESSION "${no_case_ran}" LABELS scenario TIMEOUT 900)

# One CTest test per test case, so `ctest -j2` spreads them over both cores.
catch_discover_tests(sortlast-tests TEST_SPEC "~[realdata]~[heavy]~[pydicom]" PROPERTIES FAIL_REGULAR_EXPRESSION "${no_case_ran}" LABELS unit)
# A real CT series from a Debian package (python3-pydicom's test files): skipped, not passed,
# where the package is missing.
catch_discover_tests(sortlast-tests TEST_SPEC "[pydicom]" PROPERTIES FAIL_REGULAR_EXPRESSION "${no_case_ran}"
                     SKIP_REGULAR_EXPRESSION "SKIPPED: " LABELS unit)
# Heavier numerical cases (a 4096 x 4096 screen at n = 64, every method, in four cases): label
# `heavy`. Each peaks at 6.2-6.3 GiB and checks its own peak against an 8 GiB budget
# (kHeavyBudgetGiB in kernels/test_numerics.cpp), so two at once under CTest -j2 hold at most
# 16 GiB of the 24 GiB machine. (A lock that ran them one at a time made their 340 s chain the
# Release pass's wall time.)
catch_discover_tests(sortlast-tests TEST_SPEC "[heavy]" TEST_PREFIX "heavy: "
                     PROPERTIES FAIL_REGULAR_EXPRESSION "${no_case_ran}" LABELS heavy TIMEOUT 900
                                COST 10000)
# (COST: CTest starts the four first, so the rest of the suite fills the cores after them,
# instead of the four running alone at the end of a fresh build's first run)
# Real CT volumes from ../shared/data (not part of the project): where absent, a case warns
# "SKIPPED: <file> not found" and CTest reports it as skipped, not passed.
catch_discover_tests(sortlast-tests TEST_SPEC "[realdata]" TEST_PREFIX "realdata: "
                     PROPERTIES FAIL_REGULAR_EXPRESSION "${no_case_ran}"
                                SKIP_REGULAR_EXPRESSION "SKIPPED: " LABELS realdata TIMEOUT 600)

# The command line's contract: --version and --help succeed, misuse exits with code 2.
add_test(NAME cli.version COMMAND sortlast --version)
set_tests_properties(cli.version PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "^sortlast [0-9]")
add_test(NAME cli.help COMMAND sortlast --help)
set_tests_properties(cli.help PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "demo.*render.*sparsity")
foreach(bad "--no-such-flag" "no-such-subcommand" "demo;--n;6" "demo;--bogus")
  string(REPLACE ";" "_" name "${bad}")
  add_test(NAME cli.misuse${name}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast> "-DARGS=${bad}" -DEXPECT=2
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_exit.cmake)
  set_tests_properties(cli.misuse${name} PROPERTIES LABELS unit)
endforeach()
# A missing file or a directory is a bad file: exit code 1 and one line naming it (README).
function(expect_bad_file name text) # the program's arguments follow
  add_test(NAME cli.bad_file.${name}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast> "-DARGS=${ARGN}" -DEXPECT=1
                   "-DEXPECT_TEXT=${text}" -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_exit.cmake)
  set_tests_properties(cli.bad_file.${name} PROPERTIES LABELS unit)
endfunction()
expect_bad_file(run "/no/such.toml: no such scenario file" run /no/such.toml)
expect_bad_file(render "/no/such.toml: no such scenario file" render /no/such.toml)
expect_bad_file(sparsity "/no/such.toml: no such scenario file" sparsity /no/such.toml)
expect_bad_file(table2 "/no/such.toml: no such reference file" table2 --reference /no/such.toml)
expect_bad_file(calibrate "/no/such.toml: no such reference file" calibrate /no/such.toml --rows BS)
expect_bad_file(trace "/no/such.trace: cannot open work trace" trace /no/such.trace)
expect_bad_file(trace_not_binary "CMakeLists.txt: not a work trace this program reads"
                trace ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
expect_bad_file(directory "data: is a directory, expected a scenario file"
                run ${CMAKE_CURRENT_SOURCE_DIR}/data)
# The bad-input corpus (tests/bad/README.md): one test per malformed input or bad flag.
add_subdirectory(bad)
# `sortlast list` names every kind it knows (methods, schedules, codecs, platforms, topologies,
# models, volumes, presets), each read from its registry or folder
add_test(NAME cli.list COMMAND sortlast list)
set_tests_properties(cli.list PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION
  "BSLMBR-LZ4 +bswap-interleaved-MBR-LZ4.*23swap.*codecs: raw RLE zlib LZ4.*fat-tree-1024-4to1 .*infiniband-hdr .*torus.*dag.*skull-v3.*ct-soft-tissue.*topology.KEY")
add_test(NAME cli.demo
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast> -DWIDTH=64 -DHEIGHT=48
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_demo.cmake)
set_tests_properties(cli.demo PROPERTIES LABELS unit)

# A truncated volume file: exit code 1, one line on stderr, nothing rendered.
add_test(NAME cli.bad_volume
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast>
                 "-DARGS=render;${CMAKE_CURRENT_SOURCE_DIR}/data/bad_volume.toml;--no-cache;--png;${CMAKE_CURRENT_BINARY_DIR}/bad_volume.png"
                 -DEXPECT=1 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_exit.cmake)
set_tests_properties(cli.bad_volume PROPERTIES LABELS unit)

# `sortlast render` end to end on a reduced flagship scene.
add_test(NAME cli.render
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast>
                 -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/small_belly.toml
                 -DBAD=${CMAKE_CURRENT_SOURCE_DIR}/data/bad_views.toml
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli-render
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_render_json.cmake)
set_tests_properties(cli.render PROPERTIES LABELS unit)

# One volume as NRRD, NIfTI and a DICOM series renders to one image.
add_executable(write-volume-formats support/write_volume_formats.cpp support/volume_writers.cpp)
target_include_directories(write-volume-formats PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(write-volume-formats PRIVATE sortlast_kernels gdcmMSFF sortlast_nifti2)
add_test(NAME cli.volume_formats
         COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast>
                 -DWRITER=$<TARGET_FILE:write-volume-formats>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/volume-formats
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_volume_formats.cmake)
set_tests_properties(cli.volume_formats PROPERTIES LABELS unit)

# `sortlast check`: the reduced Table 2 held to its ten-plus expectations (label scenario, the
# project's own use of it), and a deliberate regression that must fail exactly the expected ones
# with a well-formed JUnit file (tests/support/check_sortlast_check.py).
add_test(NAME scenario.check_table2_reduced
         COMMAND sortlast check ${PROJECT_SOURCE_DIR}/scenarios/ci-check-table2.toml
                 --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/check-cache
                 --junit ${CMAKE_CURRENT_BINARY_DIR}/check-table2.xml)
set_tests_properties(scenario.check_table2_reduced PROPERTIES LABELS scenario)
add_test(NAME scenario.check_schedules
         COMMAND sortlast check ${PROJECT_SOURCE_DIR}/scenarios/ci-check-schedules.toml
                 --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/check-cache)
set_tests_properties(scenario.check_schedules PROPERTIES LABELS scenario)

# `sortlast timeline --chrome-trace` against the Trace Event Format's schema and the timeline it
# draws (skipped without python3-jsonschema).
# progress lines on a terminal only (script(1) gives the test one)
add_test(NAME cli.progress_tty
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/support/check_progress_tty.sh $<TARGET_FILE:sortlast>
                 ${PROJECT_SOURCE_DIR}/scenarios/ci-check-table2.toml ${CMAKE_CURRENT_BINARY_DIR}/progress-tty)
set_tests_properties(cli.progress_tty PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
# Debian's python3 first: tools/setup.sh installs the modules these checks import there
# (python3-jsonschema, python3-pydicom), not into a python that comes earlier on PATH.
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli.chrome_trace
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_chrome_trace.py
                   $<TARGET_FILE:sortlast> ${CMAKE_CURRENT_SOURCE_DIR}/support/trace_event_format.schema.json
                   ${CMAKE_CURRENT_BINARY_DIR}/chrome-trace)
  set_tests_properties(cli.chrome_trace PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  add_test(NAME cli.check_regression
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/check-cache
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_sortlast_check.py
                   $<TARGET_FILE:sortlast> ${PROJECT_SOURCE_DIR}/scenarios/ci-check-table2.toml
                   ${PROJECT_SOURCE_DIR}/platforms/piii-1ghz.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/check-regression)
  set_tests_properties(cli.check_regression PROPERTIES LABELS unit)
  # The machine line of every run and the network values rule (fitted, datasheet, what-if).
  add_test(NAME cli.machine_lines
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/machine-cache
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_machine_lines.py
                   $<TARGET_FILE:sortlast> ${PROJECT_SOURCE_DIR}/scenarios/ci-check-table2.toml
                   ${PROJECT_SOURCE_DIR}/platforms ${CMAKE_CURRENT_BINARY_DIR}/machine-lines)
  set_tests_properties(cli.machine_lines PROPERTIES LABELS unit)
  # --volume and --transfer-function against scenarios that name the same volume and preset
  add_test(NAME cli.scene_overrides
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/overrides-cache
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_scene_overrides.py
                   $<TARGET_FILE:sortlast> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/scene-overrides)
  set_tests_properties(cli.scene_overrides PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  # sortlast plot crossover on one- and two-axis sweeps, its refusals, and summarize's CSV
  add_test(NAME cli.plot_crossover
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/plot-cache
                   ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_plot_crossover.py
                   $<TARGET_FILE:sortlast> ${PROJECT_SOURCE_DIR}/scenarios/ci-check-table2.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/plot-crossover)
  set_tests_properties(cli.plot_crossover PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
  # A real CT series (python3-pydicom's test files) read by pydicom as the oracle.
  add_test(NAME cli.dicom_real_series
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/check_dicom_real_series.py
                   $<TARGET_FILE:sortlast> ${CMAKE_CURRENT_BINARY_DIR}/dicom-real-series)
  set_tests_properties(cli.dicom_real_series PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()

# Every Catch2 test case is exactly one CTest entry (a ';' in a name would split it into two
# that run nothing and pass).
add_test(NAME ctest.every_case_runs
         COMMAND ${CMAKE_COMMAND} "-DBINARIES=$<TARGET_FILE:sortlast-tests>;$<TARGET_FILE:sortlast-sim-tests>"
                 -DBUILD_DIR=${PROJECT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_ctest_count.cmake)
set_tests_properties(ctest.every_case_runs PROPERTIES LABELS unit)

# The MPI backend on this machine (label `mpi`): the simulator records the work traces of
# scenarios/ci-mpi*.toml, then build/sortlast-mpi runs the same cases on 2, 4 and 8 real ranks
# and must reproduce every trace, image error and byte count exactly (--check-trace). The ranks
# oversubscribe the cores: timings are meaningless here, correctness is not.
if(TARGET sortlast-mpi)
  find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  set(mpi_cache ${CMAKE_CURRENT_BINARY_DIR}/mpi-cache)
  add_test(NAME mpi.record_traces
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${mpi_cache} sh -c
                   "$<TARGET_FILE:sortlast> run ${PROJECT_SOURCE_DIR}/scenarios/ci-mpi.toml --out ${CMAKE_CURRENT_BINARY_DIR}/mpi-sim.json && $<TARGET_FILE:sortlast> run ${PROJECT_SOURCE_DIR}/scenarios/ci-mpi-radixk.toml --out ${CMAKE_CURRENT_BINARY_DIR}/mpi-sim-radixk.json && $<TARGET_FILE:sortlast> run ${PROJECT_SOURCE_DIR}/scenarios/ci-mpi-tiny.toml --out ${CMAKE_CURRENT_BINARY_DIR}/mpi-sim-tiny.json")
  set_tests_properties(mpi.record_traces PROPERTIES FIXTURES_SETUP mpi_traces LABELS mpi)
  # one sortlast-mpi run of a scenario on `np` ranks, checked against the recorded traces
  function(mpi_case_test name np scenario out)
    add_test(NAME ${name}
             COMMAND ${MPIEXEC_PROGRAM} --allow-run-as-root --oversubscribe -np ${np}
                     $<TARGET_FILE:sortlast-mpi> ${PROJECT_SOURCE_DIR}/scenarios/${scenario}
                     --cache-dir ${mpi_cache} --check-trace --quiet
                     --out ${CMAKE_CURRENT_BINARY_DIR}/${out})
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED mpi_traces LABELS mpi
                         RESOURCE_LOCK mpi TIMEOUT 300)
  endfunction()
  foreach(np 2 4 8)
    mpi_case_test(mpi.np${np} ${np} ci-mpi.toml mpi-${np}.json)
  endforeach()
  mpi_case_test(mpi.np8.radixk 8 ci-mpi-radixk.toml mpi-8-radixk.json)
  mpi_case_test(mpi.np8.tiny_screen 8 ci-mpi-tiny.toml mpi-8-tiny.json)
  set_tests_properties(mpi.np4 PROPERTIES FIXTURES_SETUP mpi_results_4)
endif()
if(TARGET sortlast-mpi)
  # calibrate from a real run: the 4-rank results recorded above, fitted on four methods, the
  # others predicted (held out) and reported; the written file must load as a calibration
  add_test(NAME mpi.calibrate_from
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${mpi_cache} sh -c
                   "set -e; $<TARGET_FILE:sortlast> calibrate --from ${CMAKE_CURRENT_BINARY_DIR}/mpi-4.json --rows BS,BSLMBRC,23swap-BR-raw,directsend-none-raw --network --bootstrap 5 --out ${CMAKE_CURRENT_BINARY_DIR}/mpi-calibration.toml > ${CMAKE_CURRENT_BINARY_DIR}/mpi-calibrate.log; cat ${CMAKE_CURRENT_BINARY_DIR}/mpi-calibrate.log; grep -q 'held-out mean |T_all error| [0-9]* %' ${CMAKE_CURRENT_BINARY_DIR}/mpi-calibrate.log; $<TARGET_FILE:sortlast> run ${PROJECT_SOURCE_DIR}/scenarios/ci-mpi.toml --costs ${CMAKE_CURRENT_BINARY_DIR}/mpi-calibration.toml --out ${CMAKE_CURRENT_BINARY_DIR}/mpi-predicted.json")
  set_tests_properties(mpi.calibrate_from PROPERTIES FIXTURES_REQUIRED "mpi_traces;mpi_results_4"
                       LABELS mpi)
endif()

if(TARGET sortlast-mpi)
  # against a real Slurm: a throw-away one-node cluster on this machine (as root, free ports, a
  # temporary folder), a 4-shard sweep array and its merge (also with one task cancelled
  # mid-run and resubmitted), and sortlast-mpi at 2 ranks under srun --mpi=pmix; skipped (77)
  # where the daemons cannot start (tests/support/check_slurm.sh)
  add_test(NAME slurm.array_and_mpi
           COMMAND ${PROJECT_SOURCE_DIR}/tests/support/check_slurm.sh $<TARGET_FILE:sortlast>
                   $<TARGET_FILE:sortlast-mpi> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm)
  set_tests_properties(slurm.array_and_mpi PROPERTIES LABELS slurm SKIP_RETURN_CODE 77
                       TIMEOUT 300)
endif()

if(TARGET sortlast-mpi)
  # a prediction checked against a real run, end to end at 2 ranks on the CI scenario: the host
  # calibration, both ping-pongs, the prediction, one measured run and the table
  # (tools/validate-mpi.sh, docs/validation.md)
  add_test(NAME mpi.validate_np2
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${mpi_cache}
                   BUILD=${PROJECT_BINARY_DIR} OUT=${CMAKE_CURRENT_BINARY_DIR}/validation
                   SCENARIOS=scenarios/ci-mpi.toml REPS=1
                   MPIRUN_ARGS=--oversubscribe
                   ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/tools/validate-mpi.sh
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validation
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_validation.cmake)
  set_tests_properties(mpi.validate_np2 PROPERTIES LABELS mpi RESOURCE_LOCK mpi TIMEOUT 600)
endif()

# SMPI: the same MPI program under smpirun beside the S4U simulator, on radix-k at n = 8; the
# bytes per round, T_cpy and T_cal must agree (same counters, same cost model)
if(TARGET sortlast-smpi)
  add_test(NAME mpi.smpi_crosscheck
           COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mpi-cache
                   BUILD=${PROJECT_BINARY_DIR} OUT=${CMAKE_CURRENT_BINARY_DIR}/smpi CHECK=1
                   ${PROJECT_SOURCE_DIR}/tools/smpi-crosscheck.sh
                   ${PROJECT_SOURCE_DIR}/scenarios/ci-mpi-radixk.toml)
  set_tests_properties(mpi.smpi_crosscheck PROPERTIES LABELS mpi RESOURCE_LOCK mpi TIMEOUT 600)
endif()

# libFuzzer targets (clang, -DSORTLAST_FUZZ=ON): label `fuzz`
if(SORTLAST_FUZZ)
  add_subdirectory(fuzz)
endif()
