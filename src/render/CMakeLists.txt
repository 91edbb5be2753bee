# orthoset_render: headless rendering (OpenGL 3.3 core through Mesa's EGL surfaceless platform, PNG
# through libpng). Kept outside orthoset_core so the GUI can link it without the core knowing about GL.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PNG REQUIRED)
file(GLOB ORTHOSET_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(ORTHOSET_RENDER_SOURCES)
  add_library(orthoset_render STATIC ${ORTHOSET_RENDER_SOURCES})
  target_include_directories(orthoset_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(orthoset_render PUBLIC orthoset_core PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG fmt::fmt)
  orthoset_warnings(orthoset_render)
endif()
