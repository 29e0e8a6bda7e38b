# SPDX-License-Identifier: Apache-2.0
# The library graph, written at configure time and checked by the "library layering" test against
# the graph that docs/architecture.md documents (cmake/check_layering.cmake).

# nbv_write_library_links(OUT DIR...): one line per project library of the folders DIR...,
# "nbv_x: nbv_a nbv_b", with its direct links (PUBLIC and PRIVATE) to other project libraries.
function(nbv_write_library_links out)
  set(lines "")
  foreach(dir ${ARGN})
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(target ${targets})
      get_target_property(type ${target} TYPE)
      if(NOT type STREQUAL "STATIC_LIBRARY" OR NOT target MATCHES "^nbv_")
        continue()
      endif()
      get_target_property(links ${target} LINK_LIBRARIES)
      set(deps "")
      foreach(link ${links})
        if(link MATCHES "^nbv_")
          list(APPEND deps ${link})
        endif()
      endforeach()
      list(SORT deps)
      list(JOIN deps " " deps)
      string(APPEND lines "${target}: ${deps}\n")
    endforeach()
  endforeach()
  file(WRITE ${out} "${lines}")
endfunction()
