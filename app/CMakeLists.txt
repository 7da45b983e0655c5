# app/: the only place that creates threads, reads files and wires the others together.
file(GLOB FORCELAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FORCELAB_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(forcelab_app_core STATIC ${FORCELAB_APP_SOURCES})
target_include_directories(forcelab_app_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(forcelab_app_core PUBLIC FORCELAB_ASSET_DIR="${FORCELAB_ASSET_DIR}"
                           FORCELAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(forcelab_app_core PUBLIC forcelab_control forcelab_physics
                      PkgConfig::URDFDOM yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
if(TARGET forcelab_ui)
  target_link_libraries(forcelab_app_core PUBLIC forcelab_ui)
  target_compile_definitions(forcelab_app_core PUBLIC FORCELAB_HAVE_UI=1)
endif()
if(TARGET SDL2::SDL2)
  target_link_libraries(forcelab_app_core PUBLIC SDL2::SDL2)
endif()
add_executable(forcelab main.cpp)
target_link_libraries(forcelab PRIVATE forcelab_app_core)
