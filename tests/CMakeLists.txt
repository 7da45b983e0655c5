find_package(GTest REQUIRED)
include(GoogleTest)
# Orocos KDL (liborocos-kdl-dev): the independent implementation the model is cross-checked
# against (tests/app/test_kdl_crosscheck.cpp), with urdfdom parsing the same files. Tests only.
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl)

# One test program per module folder: tests/<module>/*.cpp -> forcelab_tests_<module>. threads/
# holds the tests of the app's threads (exchanges, the real-time loop, the live session, the sweep
# runner): ThreadSanitizer builds only that program.
# The long physics suites: files that hold nothing but runs of seconds to minutes of simulated
# time (the paper's findings, the slice, the free-axis law over 5 850 poses, the stops' holds, the
# rate ladder) or, for ReadmeCommands, scratch CMake configures. The sanitizer stage of scripts/test.sh
# builds without them (FORCELAB_LONG_TESTS=OFF): under the sanitizers they would only repeat the
# Release run's physics at several times its cost. Suites of this kind inside mixed files are
# left out of that stage by its ctest -E list instead.
set(FORCELAB_LONG_TEST_FILES
    control/test_free_axis.cpp app/test_findings.cpp app/test_findings_actuator.cpp
    app/test_findings_panda.cpp app/test_press_findings.cpp app/test_readme_commands.cpp
    app/test_rate_ladder.cpp app/test_stop_hold.cpp)
foreach(module control physics app input threads ui)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT FORCELAB_LONG_TESTS)
    foreach(_f ${FORCELAB_LONG_TEST_FILES})
      list(REMOVE_ITEM _src ${CMAKE_CURRENT_SOURCE_DIR}/${_f})
    endforeach()
  endif()
  if(NOT _src)
    continue()
  endif()
  if(module STREQUAL "ui" AND NOT TARGET forcelab_ui)
    continue()
  endif()
  set(_t forcelab_tests_${module})
  add_executable(${_t} ${_src})
  target_include_directories(${_t} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_t} PRIVATE forcelab_app_core GTest::gtest GTest::gtest_main Threads::Threads
                        SDL2::SDL2)
  if(TARGET forcelab_ui)
    # PkgConfig::STB: pixel tests decode the PNGs the program writes (tests/common/png.hpp).
    target_link_libraries(${_t} PRIVATE forcelab_ui PkgConfig::STB)
  endif()
  if(module STREQUAL "app")
    target_link_libraries(${_t} PRIVATE PkgConfig::KDL PkgConfig::URDFDOM)
  endif()
  add_dependencies(${_t} forcelab)
  # Tests that run the real program find it, and the assets, through these.
  target_compile_definitions(${_t} PRIVATE FORCELAB_TEST_BIN="$<TARGET_FILE:forcelab>"
                             FORCELAB_TEST_SOURCE="${PROJECT_SOURCE_DIR}")
  # The window and app tests drive a real app in real time: run them alone, so their timing does
  # not depend on what else the machine runs.
  set(_serial FALSE)
  if(module STREQUAL "ui")
    set(_serial TRUE)
  endif()
  gtest_discover_tests(${_t} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module} RUN_SERIAL ${_serial})
endforeach()

if(FORCELAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FORCELAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(FORCELAB_FUZZ)
  add_subdirectory(fuzz)
endif()
