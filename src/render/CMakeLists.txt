# orthoset_render: headless rendering (filled in by the renderer issue). Kept outside orthoset_core.
file(GLOB ORTHOSET_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(ORTHOSET_RENDER_SOURCES)
  add_library(orthoset_render STATIC ${ORTHOSET_RENDER_SOURCES})
  target_include_directories(orthoset_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(orthoset_render PUBLIC orthoset_core)
  orthoset_warnings(orthoset_render)
endif()
