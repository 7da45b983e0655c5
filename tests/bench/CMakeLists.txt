find_package(benchmark REQUIRED)
# The peers of bench_peers.cpp: Orocos KDL (liborocos-kdl-dev, found by tests/CMakeLists.txt) and
# MuJoCo (libmujoco-dev). Debian's mujocoConfig.cmake names an include folder the package does not
# ship (/usr/include/libqhull_r), which CMake refuses: the library and header are found directly.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TARGET forcelab_ui)  # the UI frame benchmark needs the UI (FORCELAB_BUILD_UI=OFF)
  list(FILTER _src EXCLUDE REGEX "bench_ui\\.cpp$")
endif()
add_executable(forcelab_bench ${_src})
target_link_libraries(forcelab_bench PRIVATE forcelab_app_core benchmark::benchmark PkgConfig::KDL
                      PkgConfig::URDFDOM ${MUJOCO_LIBRARY})
target_include_directories(forcelab_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(forcelab_bench SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(forcelab_bench PRIVATE FORCELAB_ASSET_DIR="${FORCELAB_ASSET_DIR}")
