# app/: the only place that creates threads, reads files and wires the others together. One static
# library per room; the links state the direction config <- input <- runtime <- output <- front,
# with analysis (metrics) on runtime and sweep on analysis and output, both below front.
forcelab_include_root(app control physics ui app)

function(forcelab_app_library name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(forcelab_app_${name} STATIC ${_src})
  target_include_directories(forcelab_app_${name} PUBLIC ${FORCELAB_INCLUDE_ROOT_app})
  target_link_libraries(forcelab_app_${name} ${ARGN})
endfunction()

forcelab_app_library(config PUBLIC forcelab_control yaml-cpp PRIVATE PkgConfig::URDFDOM SDL2::SDL2)
forcelab_app_library(input PUBLIC forcelab_app_config PRIVATE SDL2::SDL2 yaml-cpp)
forcelab_app_library(runtime PUBLIC forcelab_app_input forcelab_app_config forcelab_physics
                     forcelab_control Threads::Threads)
set(_front_ui "")
if(TARGET forcelab_ui)
  set(_front_ui forcelab_ui)
endif()
forcelab_app_library(output PUBLIC forcelab_app_runtime forcelab_control ${_front_ui}
                     PRIVATE nlohmann_json::nlohmann_json)
if(TARGET forcelab_ui)
  target_compile_definitions(forcelab_app_output PUBLIC FORCELAB_HAVE_UI=1)
endif()
# Metrics of a run (compare, the desktop app, sweeps).
forcelab_app_library(analysis PUBLIC forcelab_app_runtime forcelab_app_config forcelab_control
                     PRIVATE nlohmann_json::nlohmann_json)
# Sweeps: points, workers, results, shards (the map's figure is drawn by front/).
forcelab_app_library(sweep PUBLIC forcelab_app_analysis forcelab_app_output forcelab_app_runtime
                     forcelab_app_config PRIVATE nlohmann_json::nlohmann_json)
forcelab_app_library(front PUBLIC forcelab_app_sweep forcelab_app_analysis forcelab_app_runtime
                     forcelab_app_output forcelab_app_input forcelab_app_config ${_front_ui}
                     PRIVATE SDL2::SDL2 nlohmann_json::nlohmann_json)
target_compile_definitions(forcelab_app_front PRIVATE FORCELAB_VERSION="${PROJECT_VERSION}")
if(NOT TARGET forcelab_ui)
  # The Timing panel's window feeds ui/panels; without the UI there is no panel to feed.
  get_target_property(_front_src forcelab_app_front SOURCES)
  list(FILTER _front_src EXCLUDE REGEX "timing_window\\.cpp$")
  set_target_properties(forcelab_app_front PROPERTIES SOURCES "${_front_src}")
endif()

# Everything, for the program, the tests and the benchmarks.
add_library(forcelab_app_core INTERFACE)
target_link_libraries(forcelab_app_core INTERFACE forcelab_app_front forcelab_app_sweep
                      forcelab_app_analysis forcelab_app_output
                      forcelab_app_runtime forcelab_app_input forcelab_app_config)
target_compile_definitions(forcelab_app_core INTERFACE FORCELAB_ASSET_DIR="${FORCELAB_ASSET_DIR}")
target_compile_definitions(forcelab_app_front PRIVATE FORCELAB_ASSET_DIR="${FORCELAB_ASSET_DIR}")
target_compile_definitions(forcelab_app_output PRIVATE FORCELAB_ASSET_DIR="${FORCELAB_ASSET_DIR}")

add_executable(forcelab main.cpp)
target_link_libraries(forcelab PRIVATE forcelab_app_core)

# The Python module forcelab: another front end, beside front/ (app/python/CMakeLists.txt).
if(FORCELAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
