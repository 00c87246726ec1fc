# Start-up, memory pools, the task table and the cooperative loop.
file(GLOB LOOM_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(loom_firmware STATIC ${LOOM_FIRMWARE_SOURCES})
target_link_libraries(loom_firmware PUBLIC loom_hal loom_algo)
loom_project_warnings(loom_firmware)
# A test build's deliberately slower detect task (firmware/deliberate_slowdown.hpp);
# 0, the default, is off. Set only in a separate build folder.
set(LOOM_DELIBERATE_SLOWDOWN_PERCENT 0 CACHE STRING "Extra detect work in percent, to show budget-check failing (0: off)")
if(NOT LOOM_DELIBERATE_SLOWDOWN_PERCENT MATCHES "^[0-9]+$" OR LOOM_DELIBERATE_SLOWDOWN_PERCENT GREATER 1000)
  message(FATAL_ERROR "LOOM_DELIBERATE_SLOWDOWN_PERCENT=${LOOM_DELIBERATE_SLOWDOWN_PERCENT}: takes a whole number of percent from 0 to 1000")
endif()
if(LOOM_DELIBERATE_SLOWDOWN_PERCENT GREATER 0)
  set_source_files_properties(deliberate_slowdown.cpp PROPERTIES
    COMPILE_DEFINITIONS LOOM_DELIBERATE_SLOWDOWN_PERCENT=${LOOM_DELIBERATE_SLOWDOWN_PERCENT})
endif()

# loom_flight, the program started on the board (docs/onboard.md): the
# firmware app with the ports it is built with, never host_sim.
add_subdirectory(onboard)
