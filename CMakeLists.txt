cmake_minimum_required(VERSION 3.25)
project(Orthoset VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Open-source digital orthodontic set-up")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(ORTHOSET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ORTHOSET_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ORTHOSET_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(ORTHOSET_BENCH_PEERS "Benchmarks also link the peer libraries (Assimp, Open3D, FCL)" OFF)
option(ORTHOSET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(OrthosetWarnings)

if(ORTHOSET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)

# Where the developers' shared data lives (tests skip cleanly when it is absent).
set(ORTHOSET_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Path to the shared data folder")

add_subdirectory(src/orthoset)   # orthoset_core: the library (no GL, no GUI)
add_subdirectory(src/render)     # orthoset_render: headless rendering, shared with the GUI later
add_subdirectory(src/cli)        # orthoset: the command-line program
# src/gui: the interactive GUI target comes in a later issue; it links orthoset_core and orthoset_render.

if(ORTHOSET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ORTHOSET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ORTHOSET_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# clang-format check and fix targets over every C++ source of the project.
file(GLOB_RECURSE ORTHOSET_FORMAT_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.[ch]pp ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.[ch]pp
     ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.[ch]pp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*.[ch]pp)
find_program(CLANG_FORMAT_EXE NAMES clang-format-14 clang-format)
if(CLANG_FORMAT_EXE)
  add_custom_target(format-check COMMAND ${CLANG_FORMAT_EXE} --dry-run --Werror ${ORTHOSET_FORMAT_FILES}
                    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} COMMENT "clang-format check")
  add_custom_target(format COMMAND ${CLANG_FORMAT_EXE} -i ${ORTHOSET_FORMAT_FILES}
                    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} COMMENT "clang-format fix")
endif()
