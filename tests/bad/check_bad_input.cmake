# One bad-input case (tests/bad/cases.cmake): runs PROGRAM with ARGS ('|'-separated; @OUT@,
# @WORK@ and @BAD@ stand for the fresh out folder, the case's work folder and tests/bad) with
# SORTLAST_CACHE_DIR in a fresh empty folder, and fails unless
#   - the exit code is EXPECT (1: a bad file, 2: misuse of the command line),
#   - stderr is exactly one non-empty line and contains EXPECT_TEXT ('@OUT@' etc. substituted),
#   - the out and cache folders hold exactly what SEED_OUT put there, unchanged (no result file,
#     no .tmp.* leftover, no cache entry), and the working directory @WORK@ nothing else.
# SETUP = unreadable: writes @WORK@/unreadable.toml and makes it unreadable (chmod 000); as root
# that does not stop reading, so the case prints SKIP and exits (CTest SKIP_REGULAR_EXPRESSION).
cmake_minimum_required(VERSION 3.16) # CMP0053: "@OUT@" is text here, not a variable
foreach(var PROGRAM ARGS EXPECT EXPECT_TEXT WORK BAD)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_bad_input.cmake: ${var} not given")
  endif()
endforeach()
set(out ${WORK}/out)
set(cache ${WORK}/cache)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${out} ${cache})

macro(substitute var)
  string(REPLACE "@OUT@" "${out}" ${var} "${${var}}")
  string(REPLACE "@WORK@" "${WORK}" ${var} "${${var}}")
  string(REPLACE "@BAD@" "${BAD}" ${var} "${${var}}")
endmacro()

if(SETUP STREQUAL "unreadable")
  execute_process(COMMAND id -u OUTPUT_VARIABLE uid OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(uid STREQUAL "0")
    message("SKIP: running as root, where chmod 000 does not make a file unreadable")
    return()
  endif()
  file(WRITE ${WORK}/unreadable.toml "[scene]\nvolume = \"cube\"\n")
  execute_process(COMMAND chmod 000 ${WORK}/unreadable.toml) # file(CHMOD) needs one permission
elseif(DEFINED SETUP AND NOT SETUP STREQUAL "")
  message(FATAL_ERROR "check_bad_input.cmake: unknown SETUP '${SETUP}'")
endif()

# files the program finds in the out folder before it runs (e.g. a sweep to --resume)
set(seeded "")
if(DEFINED SEED_OUT AND NOT SEED_OUT STREQUAL "")
  string(REPLACE "|" ";" SEED_OUT "${SEED_OUT}")
  foreach(f IN LISTS SEED_OUT)
    substitute(f)
    file(COPY ${f} DESTINATION ${out})
    get_filename_component(name ${f} NAME)
    file(SHA256 ${out}/${name} sum)
    list(APPEND seeded "${name}=${sum}")
  endforeach()
endif()

string(REPLACE "|" ";" args "${ARGS}")
substitute(args)
substitute(EXPECT_TEXT)
# a fixed memory limit: the refusals of oversized requests must not depend on this machine
execute_process(COMMAND ${CMAKE_COMMAND} -E env SORTLAST_CACHE_DIR=${cache} SORTLAST_MEMORY_LIMIT=16G ${PROGRAM} ${args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr
                WORKING_DIRECTORY ${WORK} TIMEOUT 20)
if(SETUP STREQUAL "unreadable")
  execute_process(COMMAND chmod 600 ${WORK}/unreadable.toml)
endif()
set(what "sortlast ${args}")
set(problems "")
if(NOT rc STREQUAL "${EXPECT}")
  string(APPEND problems "exit code ${rc}, expected ${EXPECT}\n")
endif()
string(REGEX REPLACE "\n$" "" err "${stderr}")
string(FIND "${err}" "\n" newline)
if(err STREQUAL "" OR NOT newline EQUAL -1 OR NOT stderr MATCHES "\n$")
  string(APPEND problems "stderr is not exactly one line\n")
endif()
string(FIND "${err}" "${EXPECT_TEXT}" found)
if(found EQUAL -1)
  string(APPEND problems "stderr does not contain '${EXPECT_TEXT}'\n")
endif()
# what is left in the out and cache folders must be exactly what was seeded
foreach(dir out cache)
  file(GLOB_RECURSE left LIST_DIRECTORIES true RELATIVE ${${dir}} ${${dir}}/* ${${dir}}/.*)
  foreach(f IN LISTS left)
    set(ok FALSE)
    if(dir STREQUAL "out" AND NOT IS_DIRECTORY ${out}/${f})
      file(SHA256 ${out}/${f} sum)
      list(FIND seeded "${f}=${sum}" i)
      if(NOT i EQUAL -1)
        set(ok TRUE)
      endif()
    endif()
    if(NOT ok)
      string(APPEND problems "left behind in the ${dir} folder (or changed): ${f}\n")
    endif()
  endforeach()
endforeach()
# nor anywhere else in the working directory (e.g. a cache relative to it)
file(GLOB stray LIST_DIRECTORIES true RELATIVE ${WORK} ${WORK}/* ${WORK}/.*)
list(REMOVE_ITEM stray out cache unreadable.toml)
foreach(f IN LISTS stray)
  string(APPEND problems "left behind in the working directory: ${f}\n")
endforeach()
if(NOT problems STREQUAL "")
  message(FATAL_ERROR "${what}\n${problems}--- stderr:\n${stderr}--- stdout:\n${stdout}")
endif()
message("exit ${rc}, stderr: ${err}") # in the test's log (ctest -V): what the user sees
