# The bad-input corpus: one CTest entry per case of cases.cmake, named bad.<kind>.<case>, run by
# check_bad_input.cmake (exit code, one stderr line naming the file, nothing left behind).
set(bad_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(bad_work ${CMAKE_CURRENT_BINARY_DIR}/work)

# bad_case(KIND.CASE EXIT <1|2> TEXT <stderr must contain> [SETUP unreadable]
#          [SEED_OUT files...] ARGS <program arguments...>)
function(bad_case name)
  cmake_parse_arguments(PARSE_ARGV 1 c "" "EXIT;TEXT;SETUP" "SEED_OUT;ARGS")
  if(NOT DEFINED c_EXIT OR NOT DEFINED c_TEXT OR NOT DEFINED c_ARGS)
    message(FATAL_ERROR "bad_case(${name}): EXIT, TEXT and ARGS are required")
  endif()
  if(name IN_LIST bad_names)
    message(FATAL_ERROR "bad_case(${name}): a second case of that name")
  endif()
  set(bad_names ${bad_names} ${name} PARENT_SCOPE)
  string(REPLACE ";" "|" args "${c_ARGS}")
  string(REPLACE ";" "|" seed "${c_SEED_OUT}")
  add_test(NAME bad.${name}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sortlast> "-DARGS=${args}"
                   -DEXPECT=${c_EXIT} "-DEXPECT_TEXT=${c_TEXT}" "-DSETUP=${c_SETUP}"
                   "-DSEED_OUT=${seed}" -DWORK=${bad_work}/${name} -DBAD=${bad_dir}
                   -P ${bad_dir}/check_bad_input.cmake)
  set_tests_properties(bad.${name} PROPERTIES LABELS unit TIMEOUT 30
                       SKIP_REGULAR_EXPRESSION "SKIP: ")
endfunction()

set(bad_names "")
include(cases.cmake)
