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
