# `sortlast demo --n 8 --width W --height H`: the seven methods' rows, in the study's order, each
# within the printed error bound of the serial reference, composited what it copied, and sent
# what its pixels weigh (16 bytes a raw pixel plus the headers; RLE no less than its pixels).
execute_process(COMMAND ${PROGRAM} demo --n 8 --width ${WIDTH} --height ${HEIGHT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "demo: exit code ${rc}\n${out}${err}")
endif()
if(NOT out MATCHES "error bound for 8 layers[^:]*: ([0-9.e+-]+)")
  message(FATAL_ERROR "demo: no error bound line\n${out}")
endif()
set(bound ${CMAKE_MATCH_1})
string(REPLACE "\n" ";" lines "${out}")
set(names "")
foreach(line IN LISTS lines)
  if(line MATCHES "^(BS[A-Z]*) +[a-z-]+ +[A-Za-z]+\\+[A-Za-z]+ +([0-9.]+) +([0-9.]+) +([0-9]+) +([0-9]+) +max \\|err\\| ([0-9.e+-]+)$")
    set(name ${CMAKE_MATCH_1})
    set(kb ${CMAKE_MATCH_2})
    set(copied ${CMAKE_MATCH_4})
    set(composited ${CMAKE_MATCH_5})
    list(APPEND names ${name})
    set(err_${name} ${CMAKE_MATCH_6})
    if(CMAKE_MATCH_6 GREATER bound)
      message(FATAL_ERROR "demo: ${name}: error ${CMAKE_MATCH_6} above the bound ${bound}\n${out}")
    endif()
    # every pixel sent is composited once by its receiver
    if(NOT copied EQUAL composited)
      message(FATAL_ERROR "demo: ${name} copies ${copied} pixels per processor but composites ${composited}\n${out}")
    endif()
    # KB sent against the copied pixels: raw sends 16 bytes a pixel, RLE at least that; a BR
    # header is 16 fixed bytes and four int32, once per stage (3 stages). The columns are
    # rounded (KB to 0.1, pixels to 1): compare in tenths of a KB, integer arithmetic.
    string(REPLACE "." "" tenths "${kb}")
    math(EXPR sent "${tenths} * 1024")                     # 10 x bytes, within +-512
    math(EXPR least "10 * (16 * ${copied} - 8) - 512") # 16 bytes a pixel, at least
    if(line MATCHES " BR\\+raw ")
      math(EXPR low "10 * (16 * ${copied} - 8 + 3 * 32) - 512")
      math(EXPR high "10 * (16 * ${copied} + 8 + 3 * 32) + 512")
      if(sent LESS low OR sent GREATER high)
        message(FATAL_ERROR "demo: ${name} sends ${kb} KB per processor for ${copied} pixels: expected 16 bytes a pixel and 32 a header\n${out}")
      endif()
    elseif(sent LESS least)
      message(FATAL_ERROR "demo: ${name} sends ${kb} KB per processor, less than 16 bytes for each of its ${copied} pixels\n${out}")
    endif()
  endif()
endforeach()
if(NOT names STREQUAL "BS;BSBRC;BSLC;BSLBR;BSLBRC;BSLMBR;BSLMBRC")
  message(FATAL_ERROR "demo: rows ${names}, expected the study's seven in its order\n${out}")
endif()
