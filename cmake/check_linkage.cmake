# Linkage check (docs/architecture.md, "Two ways to link"):
#   - the headers alone (HEADER_ONLY_OBJECT, every header compiled without a macro) define no
#     strong symbol of primer: everything they define is inline, so two translation units can
#     include them;
#   - libprimer_compiled (LIBRARY) defines each entry point the README's example uses, and not
#     modelPath, whose PRIMER_MODEL_DIR is the user's (an installed library would otherwise look
#     for the models in the build tree).
#   cmake -DNM=<nm> -DHEADER_ONLY_OBJECT=<obj> -DLIBRARY=<lib> -P cmake/check_linkage.cmake
cmake_policy(SET CMP0007 NEW)  # nm's lines are list elements, empty ones included
foreach(v NM HEADER_ONLY_OBJECT LIBRARY)
  if(NOT ${v})
    message(FATAL_ERROR "check_linkage.cmake: pass -D${v}=...")
  endif()
endforeach()

function(defined_symbols file out)
  execute_process(COMMAND "${NM}" -C --defined-only "${file}" RESULT_VARIABLE rc OUTPUT_VARIABLE text
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_linkage.cmake: ${NM} ${file} failed: ${err}")
  endif()
  string(REPLACE "\n" ";" lines "${text}")
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()

# Strong (T, D, B, R: text, data, bss, read-only) symbols in namespace primer.
defined_symbols("${HEADER_ONLY_OBJECT}" header_only)
set(strong "")
foreach(line IN LISTS header_only)
  if(line MATCHES "^[0-9a-f]+ [TDBR] (primer::.*)$")
    string(APPEND strong "  ${CMAKE_MATCH_1}\n")
  endif()
endforeach()
if(strong)
  message(FATAL_ERROR "Defined in a header without PRIMER_INLINE (or inline), so two translation units that "
                      "include it collide:\n${strong}")
endif()

defined_symbols("${LIBRARY}" library)
set(missing "")
foreach(name "primer::buildController(" "primer::controlTick(" "primer::loadGait(" "primer::loadModel("
             "primer::PrimedControllerData::PrimedControllerData(" "primer::stateOnManifold(")
  set(found OFF)
  foreach(line IN LISTS library)
    string(FIND "${line}" " T ${name}" at)
    if(NOT at EQUAL -1)
      set(found ON)
      break()
    endif()
  endforeach()
  if(NOT found)
    string(APPEND missing "  ${name}...)\n")
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "libprimer_compiled does not define:\n${missing}")
endif()
foreach(line IN LISTS library)
  if(line MATCHES " [TW] (primer::modelPath\\(.*)$")
    message(FATAL_ERROR "libprimer_compiled defines ${CMAKE_MATCH_1}: it must stay inline in the user's code, "
                        "which defines PRIMER_MODEL_DIR")
  endif()
endforeach()
message(STATUS "check_linkage: the headers define no strong symbol; libprimer_compiled defines the entry points")
