# User-facing command-line tools: one folder each.
# Testing is enabled here too so a tool folder can register end-to-end ctest checks.
if(WALK_BUILD_TESTS)
  enable_testing()
endif()
file(GLOB WALK_CLIENT_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${WALK_CLIENT_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Install every tool (executable) of the client folders.
foreach(dir ${WALK_CLIENT_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    get_property(dir_targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(t ${dir_targets})
      get_target_property(t_type ${t} TYPE)
      if(t_type STREQUAL "EXECUTABLE")
        install(TARGETS ${t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
      endif()
    endforeach()
  endif()
endforeach()
