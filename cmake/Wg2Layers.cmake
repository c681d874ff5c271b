# The folder graph of README.md ("Architecture"), read from the README itself so that the build, the
# layering test (tests/layers) and the documentation cannot drift apart.
#
# Each row of the README's table
#   | `verify/` | `observer/` | ...
# names a top-level folder and the folders it may use (#include and link); "all" means every folder,
# "nothing" none. A folder may always use itself. Usable both from the configure step and in script
# mode (cmake -P), which is how tests/layers/check_includes.cmake runs.

# wg2_read_folder_graph(<readme> <prefix>): sets <prefix>_FOLDERS (every folder of the table, in order)
# and <prefix>_<folder> (the folders it may use, itself included) in the caller's scope.
function(wg2_read_folder_graph readme prefix)
  file(STRINGS ${readme} rows REGEX "^\\| `[a-z]+/` \\| ")
  if(NOT rows)
    message(FATAL_ERROR "${readme}: no folder graph (rows \"| `folder/` | uses |\" in \"Architecture\")")
  endif()
  set(folders "")
  foreach(row IN LISTS rows)
    string(REGEX MATCH "^\\| `([a-z]+)/` \\| ([^|]*)\\|" _ "${row}")
    list(APPEND folders ${CMAKE_MATCH_1})
    set(uses_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
  endforeach()
  foreach(folder IN LISTS folders)
    set(allowed ${folder})
    if(uses_${folder} MATCHES "^ *all *$")
      set(allowed ${folders})
    else()
      string(REGEX MATCHALL "`[a-z]+/`" used "${uses_${folder}}")
      foreach(entry IN LISTS used)
        string(REGEX REPLACE "`([a-z]+)/`" "\\1" name "${entry}")
        list(APPEND allowed ${name})
      endforeach()
    endif()
    list(REMOVE_DUPLICATES allowed)
    set(${prefix}_${folder} ${allowed} PARENT_SCOPE)
  endforeach()
  set(${prefix}_FOLDERS ${folders} PARENT_SCOPE)
endfunction()

# wg2_folder_of_path(<path> <out>): the top-level folder of a path relative to the source root (or "").
function(wg2_folder_of_path path out)
  string(REGEX MATCH "^([a-z]+)/" _ "${path}")
  set(${out} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

# wg2_check_target_links(): every project target (wg2_target_defaults records them) links only
# project targets of the folders its own folder may use. Called once, after all folders are added.
function(wg2_check_target_links)
  get_property(targets GLOBAL PROPERTY WG2_TARGETS)
  set(problems "")
  foreach(target IN LISTS targets)
    get_target_property(folder ${target} WG2_FOLDER)
    set(links "")
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(value ${target} ${property})
      if(value)
        list(APPEND links ${value})
      endif()
    endforeach()
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      if(NOT TARGET ${link})
        continue()
      endif()
      get_target_property(link_folder ${link} WG2_FOLDER)
      if(link_folder AND NOT link_folder IN_LIST WG2_LAYER_${folder})
        list(APPEND problems "${target} (${folder}/) links ${link} (${link_folder}/)")
      endif()
    endforeach()
  endforeach()
  if(problems)
    list(REMOVE_DUPLICATES problems)
    list(JOIN problems "\n  " text)
    message(FATAL_ERROR "Links that the folder graph of README.md (Architecture) forbids:\n  ${text}")
  endif()
endfunction()
