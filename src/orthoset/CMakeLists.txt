# orthoset_core: every .cpp under src/orthoset/<module>/ (no OpenGL, no GUI, no threads it does not own).
file(GLOB_RECURSE ORTHOSET_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(orthoset_core STATIC ${ORTHOSET_CORE_SOURCES})
target_include_directories(orthoset_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(orthoset_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE CGAL::CGAL TBB::tbb Threads::Threads)
target_compile_definitions(orthoset_core PUBLIC ORTHOSET_VERSION="${PROJECT_VERSION}")
orthoset_warnings(orthoset_core)
# OpenVDB (level-set meshing in synth/): Debian ships its FindOpenVDB.cmake under lib/<arch>/cmake/OpenVDB.
file(GLOB ORTHOSET_OPENVDB_MODULE_DIRS /usr/lib/*/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB)
list(APPEND CMAKE_MODULE_PATH ${ORTHOSET_OPENVDB_MODULE_DIRS})
find_package(OpenVDB REQUIRED)
target_link_libraries(orthoset_core PRIVATE OpenVDB::openvdb)
