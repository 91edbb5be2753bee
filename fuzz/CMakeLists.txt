# libFuzzer targets, one per reader: fuzz/<reader>_fuzz.cpp -> <reader>_fuzz (fuzz preset, clang 14).
# The io sources are compiled once more here with coverage instrumentation and sanitizers, so the
# fuzzers do not depend on the rest of orthoset_core. scripts/run-fuzzers.sh runs them (`make fuzz`).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzz targets need clang (libFuzzer); use the 'fuzz' preset")
endif()

file(GLOB ORTHOSET_FUZZ_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/orthoset/io/*.cpp)
# The other modules' readers need only these files besides io and mesh: the case (caseio), tooth poses,
# and the segmentation module's seeds, paint strokes, record and label sets.
set(ORTHOSET_FUZZ_READER_SOURCES ${PROJECT_SOURCE_DIR}/src/orthoset/caseio/case.cpp
                                 ${PROJECT_SOURCE_DIR}/src/orthoset/teeth/poses.cpp
                                 ${PROJECT_SOURCE_DIR}/src/orthoset/segmentation/segmentation_io.cpp
                                 ${PROJECT_SOURCE_DIR}/src/orthoset/segmentation/segmentation_metrics.cpp)
add_library(orthoset_io_fuzz STATIC ${ORTHOSET_FUZZ_IO_SOURCES} ${ORTHOSET_FUZZ_READER_SOURCES}
                                    ${PROJECT_SOURCE_DIR}/src/orthoset/mesh/mesh.cpp)
target_include_directories(orthoset_io_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(orthoset_io_fuzz PUBLIC ORTHOSET_VERSION="${PROJECT_VERSION}")
target_link_libraries(orthoset_io_fuzz PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt)
set(ORTHOSET_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
target_compile_options(orthoset_io_fuzz PUBLIC -fsanitize=fuzzer-no-link ${ORTHOSET_FUZZ_SANITIZERS})
orthoset_warnings(orthoset_io_fuzz)

file(GLOB ORTHOSET_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${ORTHOSET_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE orthoset_io_fuzz)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${ORTHOSET_FUZZ_SANITIZERS})
  orthoset_warnings(${name})
endforeach()

# `make fuzz` builds only these (not the rest of the project under clang).
add_custom_target(fuzzers)
foreach(src ${ORTHOSET_FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_dependencies(fuzzers ${name})
endforeach()
