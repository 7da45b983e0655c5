# app/: the only place that creates threads, reads files and wires the others together. One static
# library per room; the links state the direction config <- input <- runtime <- output <- front,
# with analysis (metrics) on runtime and sweep on analysis and output, both below front.
#
# The rooms are ranked, and each sees only itself and the rooms of lower rank (and the layers it
# stands on: control/ everywhere, physics/ from runtime up, ui/ in front only) through an include
# root of its own, so an upward include does not even resolve. The architecture test
# (Architecture.AppRoomsIncludeOnlyRoomsBelowThem) checks the same ranks on every #include.
set(FORCELAB_APP_RANK_config 0)
set(FORCELAB_APP_RANK_input 1)
set(FORCELAB_APP_RANK_runtime 2)
set(FORCELAB_APP_RANK_output 3)
set(FORCELAB_APP_RANK_analysis 3)
set(FORCELAB_APP_RANK_sweep 4)
set(FORCELAB_APP_RANK_front 5)

function(forcelab_app_library name)
  set(_rank ${FORCELAB_APP_RANK_${name}})
  # Every room sees control/ and physics/ (a scenario holds the plant's own specs, with no mirror
  # struct: physics/world.hpp includes no Bullet header) and the rooms ranked below it.
  set(_sees control physics app/${name})
  foreach(r config input runtime output analysis sweep front)
    if(FORCELAB_APP_RANK_${r} LESS _rank)
      list(APPEND _sees app/${r})
    endif()
  endforeach()
  if(name STREQUAL "front")
    list(APPEND _sees ui)
  endif()
  forcelab_include_root(app_${name} ${_sees})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_library(forcelab_app_${name} STATIC ${_src})
  target_include_directories(forcelab_app_${name} PUBLIC ${FORCELAB_INCLUDE_ROOT_app_${name}})
  target_link_libraries(forcelab_app_${name} ${ARGN})
endfunction()

forcelab_app_library(config PUBLIC forcelab_control forcelab_physics yaml-cpp
                     PRIVATE PkgConfig::URDFDOM)
forcelab_app_library(input PUBLIC forcelab_app_config PRIVATE SDL2::SDL2 yaml-cpp)
forcelab_app_library(runtime PUBLIC forcelab_app_input forcelab_app_config forcelab_physics
                     forcelab_control Threads::Threads)
set(_front_ui "")
if(TARGET forcelab_ui)
  set(_front_ui forcelab_ui)
endif()
forcelab_app_library(output PUBLIC forcelab_app_runtime forcelab_control
                     PRIVATE nlohmann_json::nlohmann_json)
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
# Only front/ draws (the desktop app, --screenshot, compare.png, map.png): the one room that links
# ui/ and sees FORCELAB_HAVE_UI. A sweep worker (sweep/, output/) links no ImGui.
if(TARGET forcelab_ui)
  target_compile_definitions(forcelab_app_front PUBLIC FORCELAB_HAVE_UI=1)
endif()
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
