# doctest binaries, one per area, each registered with ctest.
#
# Labels choose what each build runs (tests/run_all.sh, toolchains/cross_test.sh):
#   qemu         also run under emulation by cross_test.sh: the unit, HAL,
#                memory and loom_flight tests and the integration shards
#                named in LOOM_QEMU_INTEGRATION_SHARDS. The rest of the
#                integration suite is the host builds' job: the same code,
#                10-30 times slower under qemu.
#   integration  the integration shards
#
# loom_test_options(test labels): the timeout, the labels and, cross-compiled,
# the emulation flag (under qemu wall-clock checks mean nothing: tests read
# it and skip them; emulated, the suites run 10-30 times slower).
function(loom_test_options test labels)
  set_tests_properties(${test} PROPERTIES TIMEOUT 900 LABELS "${labels}")
  if(CMAKE_CROSSCOMPILING)
    set_tests_properties(${test} PROPERTIES ENVIRONMENT LOOM_UNDER_EMULATION=1 TIMEOUT 1800)
  endif()
endfunction()
function(loom_register_test name)
  add_test(NAME ${name} COMMAND ${name})
  loom_test_options(${name} qemu)
endfunction()

# The integration binary is one ctest entry per source file (a shard), so
# that ctest -j spreads the suite over the cores; the long intruder file is
# two shards. A shard whose filter selects no test case fails (doctest then
# prints "test cases: 0"), so a renamed test cannot leave its shard empty.
# Under qemu: the recorded camera's file reads and refusals on the target's C
# library (replay, replay_io_errors) and the real sequences' scores on the
# target's arithmetic (dev_data, reduced), which must equal the host's.
set(LOOM_QEMU_INTEGRATION_SHARDS replay replay_io_errors dev_data)
function(loom_add_shard binary shard labels)
  add_test(NAME ${binary}_${shard} COMMAND ${binary} ${ARGN})
  loom_test_options(${binary}_${shard} "${labels}")
  set_tests_properties(${binary}_${shard} PROPERTIES FAIL_REGULAR_EXPRESSION "test cases: +0 [|]")
endfunction()
function(loom_register_integration_shards binary)
  foreach(source IN LISTS ARGN)
    get_filename_component(file ${source} NAME)
    string(REGEX REPLACE "^test_(.*)[.]cpp$" "\\1" shard ${file})
    set(labels integration)
    if(shard IN_LIST LOOM_QEMU_INTEGRATION_SHARDS)
      list(APPEND labels qemu)
    endif()
    if(shard STREQUAL "intruders")
      # The rendered-intruder set is most of this file's time: a shard of its own.
      set(rendered "the default motion detector and tracker find and keep*")
      loom_add_shard(${binary} intruders_rendered "${labels}" --source-file=*/${file} "--test-case=${rendered}")
      loom_add_shard(${binary} intruders_rest "${labels}" --source-file=*/${file} "--test-case-exclude=${rendered}")
    else()
      loom_add_shard(${binary} ${shard} "${labels}" --source-file=*/${file})
    endif()
  endforeach()
endfunction()

# A test binary on the host simulation. Data-dependent tests read
# ../shared/data and skip, saying so, when absent.
function(loom_test_binary name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE loom_host_sim loom_onboard doctest::doctest)
  target_compile_definitions(${name} PRIVATE
    LOOM_DEFAULT_DATA_DIR="${LOOM_SHARED_DATA_DIR}" "LOOM_DATA_DIR=loom_test_data_dir()"
    LOOM_TOOLS_DIR="${LOOM_SHARED_TOOLS_DIR}"
    LOOM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/support/data_dir.hpp)
  loom_project_warnings(${name})
endfunction()
function(loom_test name)
  loom_test_binary(${name} ${ARGN})
  loom_register_test(${name})
endfunction()

# Unit tests mirror the source tree: unit/core, unit/algo/<method>, unit/hal/sim, ...
file(GLOB_RECURSE LOOM_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
# The HAL ports' own tests are in loom_hal_tests (below), not here.
list(FILTER LOOM_UNIT_TEST_SOURCES EXCLUDE REGEX "unit/hal/(mavlink|posix|autopilot_mavlink)/")
loom_test(loom_unit_tests doctest_main.cpp ${LOOM_UNIT_TEST_SOURCES})
file(GLOB LOOM_INTEGRATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
loom_test_binary(loom_integration_tests doctest_main.cpp ${LOOM_INTEGRATION_TEST_SOURCES})
loom_register_integration_shards(loom_integration_tests ${LOOM_INTEGRATION_TEST_SOURCES})
# Counts heap calls by replacing operator new and malloc: a binary of its own.
loom_test(loom_memory_tests doctest_main.cpp memory/heap_counter.cpp memory/steady_state_test.cpp)
# The soak (one simulated hour through the firmware app, heap counted): a
# measurement tool run by hand or by tests/memory/run_soak.sh, not a ctest
# (about 15 minutes here); a one-minute soak is a ctest.
loom_test_binary(loom_soak memory/soak_main.cpp memory/heap_counter.cpp)
add_test(NAME loom_soak_one_minute COMMAND loom_soak --minutes 1)
loom_test_options(loom_soak_one_minute "")
set_tests_properties(loom_soak_one_minute PROPERTIES SKIP_RETURN_CODE 77)

# The layering rule on the sources (docs/architecture.md): no file under
# core/ or algo/ includes a higher layer, core/ no OpenCV; and the check's
# own proof that it catches a violation.
add_test(NAME layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.sh ${CMAKE_SOURCE_DIR})
add_test(NAME layering_self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.sh --self-test)
# One vocabulary (docs/architecture.md): a vehicle state, a camera model,
# the autopilot kind and pi are each defined once; the check's proof that
# it catches a second one.
add_test(NAME one_vocabulary COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_definitions.sh ${CMAKE_SOURCE_DIR})
add_test(NAME one_vocabulary_self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_definitions.sh --self-test)
add_test(NAME file_sizes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_file_sizes.sh ${CMAKE_SOURCE_DIR})
# Every reference to a document and a section in it resolves to a heading; the check's
# proof that it catches a missing one.
add_test(NAME doc_refs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_doc_refs.sh ${CMAKE_SOURCE_DIR})
add_test(NAME doc_refs_self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_doc_refs.sh --self-test)
add_test(NAME tree_listing COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_tree_listing.sh ${CMAKE_SOURCE_DIR})

# The HAL ports' tests (hal/posix, hal/mavlink, hal/autopilot_mavlink against
# a scripted autopilot): the hal libraries and
# doctest only (no OpenCV, no loom_host_sim), so the binary builds in
# seconds; the MAVLink stream checker and the hex tool for the
# node-mavlink peer (docs/mavlink.md).
file(GLOB_RECURSE LOOM_HAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/hal/mavlink/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/unit/hal/posix/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/unit/hal/autopilot_mavlink/*.cpp)
add_library(loom_mavlink_stream STATIC robustness/mavlink_stream_check.cpp)
target_link_libraries(loom_mavlink_stream PUBLIC loom_hal_mavlink)
loom_project_warnings(loom_mavlink_stream)
add_executable(loom_hal_tests hal_tests_main.cpp ${LOOM_HAL_TEST_SOURCES})
target_link_libraries(loom_hal_tests PRIVATE loom_hal_autopilot_mavlink loom_hal_posix loom_hal_mavlink loom_mavlink_stream doctest::doctest)
loom_project_warnings(loom_hal_tests)
loom_register_test(loom_hal_tests)
# Bad inputs against loom_sim and loom_flight as a user hands them over
# (damaged frames, FIFOs and devices for files, unwritable outputs and failed
# writes, two runs on one folder or socket, overflowing and hexadecimal
# numbers, repeated, conflicting and bad options) and mutated recordings,
# replayed by both; 0 hangs, crashes, silent or unclear answers. The full run
# is `tests/robustness/bad_inputs.py build/release/bin/loom_sim
# build/release/bin/loom_flight --mutations 300`.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME bad_inputs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robustness/bad_inputs.py
                                   $<TARGET_FILE:loom_sim> $<TARGET_FILE:loom_flight> --mutations 60 --timeout 120)
  set_tests_properties(bad_inputs PROPERTIES TIMEOUT 900)
endif()
add_executable(loom_mavlink_stream_check robustness/mavlink_stream_check_main.cpp)
target_link_libraries(loom_mavlink_stream_check PRIVATE loom_mavlink_stream)
loom_project_warnings(loom_mavlink_stream_check)
add_executable(loom_mavlink_hex interop/mavlink_hex.cpp)
target_link_libraries(loom_mavlink_hex PRIVATE loom_hal_mavlink)
loom_project_warnings(loom_mavlink_hex)
# Loom against node-mavlink, both ways; skipped (77) without node, npm or
# the registry. Cross builds leave it to the host build.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME mavlink_node_peer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_node_peer.sh $<TARGET_FILE:loom_mavlink_hex>
                   ${CMAKE_BINARY_DIR}/node_peer)
  set_tests_properties(mavlink_node_peer PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# loom_flight, the board's program (docs/onboard.md): its self-test, and a
# replay of a recording rendered at test time with its start-up refusals.
# Under a cross preset ctest runs the target through the emulator; the
# script is handed the emulator for the binaries it starts.
add_test(NAME loom_flight_self_test COMMAND loom_flight --self-test)
# Its exit status is 0 only when every check passed.
set_tests_properties(loom_flight_self_test PROPERTIES FAIL_REGULAR_EXPRESSION "self-test: failed" TIMEOUT 300)
add_test(NAME loom_flight_replay
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/onboard/flight_replay.sh ${CMAKE_CURRENT_BINARY_DIR}/flight_replay
          $<TARGET_FILE:loom_sim> $<TARGET_FILE:loom_flight> ${CMAKE_CROSSCOMPILING_EMULATOR})
set_tests_properties(loom_flight_replay PROPERTIES TIMEOUT 600)

# loom_flight flown end to end against `loom_sim sitl` (docs/sitl.md,
# "End-to-end flights"): the six scenario flights (a moving intruder among
# them, with the full decision), PX4's rules against the
# unmodified program, and link loss. Real time: each case is one flight of
# 6-19 s on its own UDP port. Cross builds (qemu) and sanitizer builds skip
# them (77), saying so.
set(LOOM_SITL_FLIGHTS px4_demo px4_hanging ardupilot_demo ardupilot_hanging px4_intruder ardupilot_intruder
    px4_no_prestream px4_stream_stop)
set(LOOM_SITL_PORT 14610)
foreach(flight IN LISTS LOOM_SITL_FLIGHTS)
  add_test(NAME loom_flight_sitl_${flight}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/onboard/sitl_flights.sh ${flight} ${CMAKE_CURRENT_BINARY_DIR}/sitl_flights
            $<TARGET_FILE:loom_sim> $<TARGET_FILE:loom_flight> ${CMAKE_SOURCE_DIR} ${LOOM_SITL_PORT} $<BOOL:${LOOM_SANITIZE}>)
  # Real time: loom_sim renders and loom_flight must keep its 30 Hz ticks, so
  # each flight runs alone (RUN_SERIAL), never beside another test binary
  # on the CI's two cores (side by side, most ticks came late and the
  # vehicle flew blind into the obstacle).
  set_tests_properties(loom_flight_sitl_${flight} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 RUN_SERIAL TRUE)
  if(CMAKE_CROSSCOMPILING)
    set_tests_properties(loom_flight_sitl_${flight} PROPERTIES ENVIRONMENT LOOM_UNDER_EMULATION=1)
  endif()
  math(EXPR LOOM_SITL_PORT "${LOOM_SITL_PORT} + 1")
endforeach()
# The safety flights at the autopilot, both autopilots (docs/sitl.md,
# "Safety flights"): link loss, a takeover in a heartbeat gap, one-way loss,
# positions stopped, disarmed on the ground, another component, a stray
# sender, signing, refusals, the enables. 24 short flights at 160x120 and
# 15 Hz, two at a time inside the script (ports 14630 on), alone in ctest.
add_test(NAME loom_flight_sitl_safety
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/onboard/sitl_safety.sh ${CMAKE_CURRENT_BINARY_DIR}/sitl_safety
          $<TARGET_FILE:loom_sim> $<TARGET_FILE:loom_flight> ${CMAKE_SOURCE_DIR} 14630 $<BOOL:${LOOM_SANITIZE}>)
set_tests_properties(loom_flight_sitl_safety PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
if(CMAKE_CROSSCOMPILING)
  set_tests_properties(loom_flight_sitl_safety PROPERTIES ENVIRONMENT LOOM_UNDER_EMULATION=1)
endif()

# loom_flight's record mode end to end (docs/onboard.md, "Record mode"): 10 s
# of the demo flown against `loom_sim sitl` with record_dir, then replayed
# by `loom_sim replay --recording`: the flight's detections and states, frame
# by frame. Real time, so alone (RUN_SERIAL) like the flights above; skipped
# (77) under qemu and the sanitizers.
add_test(NAME loom_flight_record_roundtrip
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/onboard/record_roundtrip.sh ${CMAKE_CURRENT_BINARY_DIR}/record_roundtrip
          $<TARGET_FILE:loom_sim> $<TARGET_FILE:loom_flight> ${CMAKE_SOURCE_DIR} 14620 $<BOOL:${LOOM_SANITIZE}>)
set_tests_properties(loom_flight_record_roundtrip PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)
if(CMAKE_CROSSCOMPILING)
  set_tests_properties(loom_flight_record_roundtrip PROPERTIES ENVIRONMENT LOOM_UNDER_EMULATION=1)
endif()

# ctest -j starts the costliest tests first; a fresh build has no timings
# yet (Testing/Temporary/CTestCostData.txt), so the long shards carry their
# idle host-release seconds, measured on the CI's kind of 2-core machine,
# and start first instead of last.
set_tests_properties(loom_integration_tests_intruders_rendered PROPERTIES COST 85)
set_tests_properties(loom_integration_tests_closed_loop PROPERTIES COST 50)
set_tests_properties(loom_integration_tests_intruders_rest PROPERTIES COST 42)
set_tests_properties(loom_integration_tests_encounters PROPERTIES COST 25)
