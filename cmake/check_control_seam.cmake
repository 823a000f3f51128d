# ctest control_links_no_bullet: the controller reaches the robot through hw/ only.
#   cmake -DCLOSURE=<build>/walk_control_link_closure.txt -DSOURCE_DIR=<repo> -P check_control_seam.cmake
# Fails when walk_control's link closure (written at configure time, engine/CMakeLists.txt) holds
# walk_sim or Bullet, or when a source or header of the control area includes a simulator or
# Bullet header.
file(READ ${CLOSURE} closure)
string(STRIP "${closure}" closure)
foreach(forbidden walk_sim BULLET Bullet)
  string(FIND "${closure}" "${forbidden}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "walk_control links ${forbidden}: ${closure}")
  endif()
endforeach()
file(GLOB_RECURSE files ${SOURCE_DIR}/engine/src/control/* ${SOURCE_DIR}/engine/include/walk/control/*)
set(checked 0)
foreach(f ${files})
  file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${includes})
    if(line MATCHES "walk/sim/|walk/can/|<bt|Bullet|LinearMath")
      message(FATAL_ERROR "${f}: ${line}: the controller includes the simulator or Bullet")
    endif()
  endforeach()
  math(EXPR checked "${checked} + 1")
endforeach()
if(checked LESS 6)
  message(FATAL_ERROR "control_links_no_bullet: only ${checked} control files found under ${SOURCE_DIR}")
endif()
list(LENGTH closure n)
message(STATUS "walk_control links ${closure}; ${checked} control files include no simulator or Bullet header")
