# ui/: draws snapshots and sends requests. Dear ImGui, SDL2, OpenGL (window) and OSMesa (offscreen).
file(GLOB FORCELAB_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FORCELAB_UI_SOURCES)
  add_library(forcelab_ui STATIC ${FORCELAB_UI_SOURCES})
  target_include_directories(forcelab_ui PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(forcelab_ui PUBLIC forcelab_control PkgConfig::IMGUI PkgConfig::OSMESA
                        PkgConfig::STB SDL2::SDL2 ${CMAKE_DL_LIBS})
endif()
