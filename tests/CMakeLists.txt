# One test program per module folder: tests/<module>/*_test.cpp -> test_<module>. Tests mirror the sources.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB ORTHOSET_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${ORTHOSET_TEST_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(module ${dir} NAME)
    file(GLOB module_sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
    if(module_sources)
      add_executable(test_${module} ${module_sources} ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp)
      target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      target_link_libraries(test_${module} PRIVATE orthoset_core GTest::gtest GTest::gtest_main)
      if(TARGET orthoset_render)
        target_link_libraries(test_${module} PRIVATE orthoset_render)
      endif()
      target_compile_definitions(test_${module} PRIVATE
        ORTHOSET_SHARED_DIR="${ORTHOSET_SHARED_DIR}"
        ORTHOSET_CLI_PATH="$<TARGET_FILE:orthoset>"
        ORTHOSET_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
      add_dependencies(test_${module} orthoset)
      orthoset_warnings(test_${module})
      # Test names carry their module (ctest -R "^collision\\." runs one module).
      gtest_discover_tests(test_${module} TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

# The collision tests compare with FCL (the reference implementation) directly.
if(TARGET test_collision)
  find_package(fcl REQUIRED)
  target_link_libraries(test_collision PRIVATE fcl)
endif()
