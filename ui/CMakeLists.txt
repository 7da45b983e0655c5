# ui/: draws snapshots and sends requests. Dear ImGui, SDL2, OpenGL (window) and OSMesa (offscreen).
# Sees control/'s types and ui/ itself, never physics/ or app/.
forcelab_include_root(ui control ui)
file(GLOB FORCELAB_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(forcelab_ui STATIC ${FORCELAB_UI_SOURCES})
target_include_directories(forcelab_ui PUBLIC ${FORCELAB_INCLUDE_ROOT_ui})
target_link_libraries(forcelab_ui PUBLIC forcelab_control PkgConfig::IMGUI SDL2::SDL2
                      PRIVATE PkgConfig::OSMESA PkgConfig::STB PkgConfig::X11 ${CMAKE_DL_LIBS})
