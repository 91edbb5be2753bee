# orthoset_core: every .cpp under src/orthoset/<module>/ (no OpenGL, no GUI, no threads it does not own).
file(GLOB_RECURSE ORTHOSET_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(orthoset_core STATIC ${ORTHOSET_CORE_SOURCES})
target_include_directories(orthoset_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(orthoset_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE CGAL::CGAL TBB::tbb Threads::Threads)
target_compile_definitions(orthoset_core PUBLIC ORTHOSET_VERSION="${PROJECT_VERSION}")
orthoset_warnings(orthoset_core)
# SuiteSparse CHOLMOD (Debian libsuitesparse-dev, no CMake config in 5.x): supernodal Cholesky for the
# gum module's (bi)harmonic morph; Eigen's SimplicialLLT is the fallback when it is absent.
find_library(ORTHOSET_CHOLMOD_LIB cholmod)
find_path(ORTHOSET_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse)
if(ORTHOSET_CHOLMOD_LIB AND ORTHOSET_CHOLMOD_INCLUDE)
  target_include_directories(orthoset_core PRIVATE ${ORTHOSET_CHOLMOD_INCLUDE})
  target_link_libraries(orthoset_core PRIVATE ${ORTHOSET_CHOLMOD_LIB})
  target_compile_definitions(orthoset_core PRIVATE ORTHOSET_HAVE_CHOLMOD=1)
endif()
# OpenVDB (level-set meshing in synth/). Debian's FindOpenVDB.cmake also demands boost_iostreams's CMake
# package, which libopenvdb-dev does not pull in; the library and headers are all we need.
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
target_include_directories(orthoset_core SYSTEM PRIVATE ${OPENVDB_INCLUDE_DIR})
find_library(OPENVDB_IMATH_LIBRARY NAMES Imath Imath-3_1 Half REQUIRED)  # OpenVDB's half-float type
target_link_libraries(orthoset_core PRIVATE ${OPENVDB_LIBRARY} ${OPENVDB_IMATH_LIBRARY})
