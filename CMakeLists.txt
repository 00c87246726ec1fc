# Loom: onboard obstacle detection and avoidance for small drones.
# One target per layer, each depending only on the ones below it:
#   core <- algo, hal <- firmware <- host_sim (docs/architecture.md).
cmake_minimum_required(VERSION 3.22)
project(loom VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(LOOM_BUILD_TESTS "Build the doctest suite" ON)
option(LOOM_BUILD_HOST_SIM "Build the host simulation tools" ON)
option(LOOM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (with float-cast-overflow)" OFF)
# The libFuzzer targets alone (tests/fuzz/, docs/fuzzing.md): clang, each
# parser's sources compiled into its target; nothing else of the project.
option(LOOM_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang)" OFF)

# Only the three OpenCV modules the design card allows; nothing else is linked.
find_package(OpenCV 4 REQUIRED COMPONENTS core features2d video)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(LOOM_BUILD_TESTS)
  find_package(doctest REQUIRED)
endif()

include(cmake/warnings.cmake)
# The same arithmetic on x86-64 and aarch64: GCC fuses multiply-adds on
# aarch64 by default, which changes keypoint counts between host and target.
add_compile_options(-ffp-contract=off)
if(LOOM_SANITIZE)
  # float-cast-overflow: a double out of an integer's range converted to it
  # (GCC's -fsanitize=undefined leaves it out); the host tools' user numbers
  # are range-checked before any such conversion (README.md, loom_sim).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
  add_compile_definitions(LOOM_SANITIZED=1)
endif()

# Where the real development data lives (tests and benchmarks skip without it).
set(LOOM_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Real frames and textures (read-only)")
set(LOOM_SHARED_TOOLS_DIR "${CMAKE_SOURCE_DIR}/../shared/tools" CACHE PATH "Scoring tools (read-only)")

if(LOOM_FUZZ)
  add_subdirectory(core)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(core)
add_subdirectory(algo)
add_subdirectory(hal)
add_subdirectory(firmware)
if(LOOM_BUILD_HOST_SIM)
  add_subdirectory(host_sim)
endif()
if(LOOM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
