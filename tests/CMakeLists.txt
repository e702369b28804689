include(Catch)

add_executable(sortlast-tests
  main.cpp
  test_over.cpp
  test_region.cpp
  test_bounding.cpp
  test_rle.cpp
  test_schedule.cpp
  test_methods.cpp
  test_numerics.cpp
  test_bad_input.cpp
  test_render.cpp
)
target_link_libraries(sortlast-tests PRIVATE sortlast_kernels Catch2::Catch2)
# One CTest test per test case, so `ctest -j2` spreads them over both cores.
catch_discover_tests(sortlast-tests PROPERTIES LABELS unit)

# The command line's contract: --version and --help succeed, misuse exits with code 2.
add_test(NAME cli.version COMMAND sortlast --version)
set_tests_properties(cli.version PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "^sortlast [0-9]")
add_test(NAME cli.help COMMAND sortlast --help)
set_tests_properties(cli.help PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "demo")
foreach(bad "--no-such-flag" "no-such-subcommand" "demo;--n;6" "demo;--bogus")
  string(REPLACE ";" "_" name "${bad}")
  add_test(NAME cli.misuse${name}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast> "-DARGS=${bad}" -DEXPECT=2
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(cli.misuse${name} PROPERTIES LABELS unit)
endforeach()
add_test(NAME cli.demo COMMAND sortlast demo --n 8 --width 64 --height 48)
set_tests_properties(cli.demo PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "BSLMBRC")
