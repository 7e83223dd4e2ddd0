# SPDX-License-Identifier: BSD-3-Clause
# The libraries each mpcal library links, transitively, as the build resolves them:
# the link sets, which the includes alone cannot show (a library may link one whose
# headers it never includes, and pull in everything below it). Included by
# tests/CMakeLists.txt after every library is defined; writes them for
# tests/link_sets_test.cmake to check.

# Appends to `out` the mpcal libraries `target` links, directly or not.
function(mpcal_link_closure target out)
  set(seen ${${out}})
  get_target_property(direct ${target} LINK_LIBRARIES)
  get_target_property(interface ${target} INTERFACE_LINK_LIBRARIES)
  foreach(item IN LISTS direct interface)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
    if(NOT TARGET "${item}")
      continue()
    endif()
    get_target_property(aliased "${item}" ALIASED_TARGET)
    if(aliased)
      set(item ${aliased})
    endif()
    if(NOT item MATCHES "^mpcal_" OR item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${item})
    mpcal_link_closure(${item} seen)
  endforeach()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# Writes `file`: one line "set(links_<library> <closure>)" per library.
function(mpcal_write_link_sets file)
  set(text "")
  foreach(library IN LISTS ARGN)
    set(closure "")
    mpcal_link_closure(${library} closure)
    list(SORT closure)
    string(APPEND text "set(links_${library} \"${closure}\")\n")
  endforeach()
  file(WRITE "${file}" "${text}")
endfunction()
