# One test program per module folder: tests/<module>/*_test.cpp -> test_<module>. Tests mirror the sources.
# A no_allocation_test.cpp replaces the global operator new/delete, so it gets its own program,
# test_<module>_noalloc (the other tests, and FCL, must not run under the replaced operators: ASan
# reports alloc-dealloc-mismatch there).
find_package(GTest REQUIRED)
include(GoogleTest)
function(orthoset_test_program target module)
  add_executable(${target} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE orthoset_core GTest::gtest GTest::gtest_main)
  if(TARGET orthoset_render)
    target_link_libraries(${target} PRIVATE orthoset_render)
  endif()
  target_compile_definitions(${target} PRIVATE
    ORTHOSET_SHARED_DIR="${ORTHOSET_SHARED_DIR}"
    ORTHOSET_CLI_PATH="$<TARGET_FILE:orthoset>"
    ORTHOSET_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_dependencies(${target} orthoset)
  orthoset_warnings(${target})
  # Test names carry their module (ctest -R "^collision\\." runs one module).
  gtest_discover_tests(${target} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
file(GLOB ORTHOSET_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${ORTHOSET_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB module_sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    set(noalloc_sources ${module_sources})
    list(FILTER noalloc_sources INCLUDE REGEX "/no_allocation_test\\.cpp$")
    list(FILTER module_sources EXCLUDE REGEX "/no_allocation_test\\.cpp$")
    if(module_sources)
      orthoset_test_program(test_${module} ${module} ${module_sources})
    endif()
    if(noalloc_sources)
      orthoset_test_program(test_${module}_noalloc ${module} ${noalloc_sources})
    endif()
  endif()
endforeach()

# The collision tests compare with FCL (the reference implementation) directly.
if(TARGET test_collision)
  find_package(fcl REQUIRED)
  target_link_libraries(test_collision PRIVATE fcl)
endif()
