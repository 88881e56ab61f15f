# idem: image-based DEM and resolved CFD-iDEM for natural grains.
# Layers (lower never includes higher): core -> io -> image -> levelset -> dem;
# cfd stands on core and io; coupling joins dem and cfd (README.md, Layout).
cmake_minimum_required(VERSION 3.18)
project(idem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A portable baseline (SSE4.2/POPCNT); never -march=native in committed files, so that binaries
# and reference results are the same on every machine of the fleet.
set(IDEM_ARCH_FLAGS "-march=x86-64-v2" CACHE STRING "Target architecture flags")
set(IDEM_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
option(IDEM_WERROR "Treat warnings as errors" OFF)
option(IDEM_BUILD_TESTS "Build the test suite" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
add_compile_options(${IDEM_ARCH_FLAGS})
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor -Wno-missing-field-initializers)
if(IDEM_WERROR)
  add_compile_options(-Werror)
endif()
if(IDEM_SANITIZE)
  add_compile_options(-fsanitize=${IDEM_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${IDEM_SANITIZE})
endif()

include(cmake/IdemDependencies.cmake)
include(cmake/IdemHelpers.cmake)

# Version string baked into every tool's --version and every file's `creator` attribute.
find_package(Git QUIET)
set(IDEM_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=10
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE _idem_rev
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_idem_rev)
    set(IDEM_GIT_REVISION "${_idem_rev}")
  endif()
endif()

add_subdirectory(lib)
add_subdirectory(tools)
add_subdirectory(bench)

if(IDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
