cmake_minimum_required(VERSION 3.22)
project(forcelab VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Programs land in <build>/bin as the contract says.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(FORCELAB_SANITIZE "" CACHE STRING "Sanitizers to build with: address;undefined or thread (empty: none)")
option(FORCELAB_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(FORCELAB_BUILD_UI "Build the SDL2/ImGui/OSMesa front end" ON)
option(FORCELAB_BUILD_BENCH "Build forcelab_bench" ON)
option(FORCELAB_BUILD_PYTHON "Build the Python module forcelab (pybind11, Debian's python3)" ON)
option(FORCELAB_LONG_TESTS "Build the long physics suites (tests/CMakeLists.txt: FORCELAB_LONG_TEST_FILES)" ON)

# -Wno-missing-field-initializers: the gains tables use C++20 designated initializers and leave
# the fields with default member initializers out on purpose (GCC 12 warns about those anyway).
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                    -Wno-missing-field-initializers)
# GCC 12 reports -Wmaybe-uninitialized for the inactive alternatives of a std::variant copied
# into a queue slot (the typed requests); a known false positive (GCC bug 107138 and kin).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(FORCELAB_SANITIZE)
  string(REPLACE ";" "," _san "${FORCELAB_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
endif()

if(FORCELAB_BUILD_PYTHON)
  # The Python module (app/python) links the program's own static libraries into a shared object:
  # they are compiled as position-independent code for it. GCC: without semantic interposition, so
  # a library's calls to its own functions inline as they do without -fPIC.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(SDL2 REQUIRED)   # gamepad input (app/) needs it even without the UI
if(FORCELAB_BUILD_UI)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
  # Xlib: the window absorbs the X errors of a window destroyed under it (ui/window.cpp).
  pkg_check_modules(X11 REQUIRED IMPORTED_TARGET x11)
endif()

# Include roots: a folder of symbolic links per layer, holding only the source folders that layer
# may include from ("control/...", "physics/..."). A header of another layer does not resolve, so
# the build enforces the dependency direction (control/ sees no physics/, ui/ or app/ header, and
# links neither Bullet nor SDL).
function(forcelab_include_root layer)
  set(_root ${CMAKE_BINARY_DIR}/include-roots/${layer})
  file(MAKE_DIRECTORY ${_root})
  foreach(d ${ARGN})
    if(NOT EXISTS ${_root}/${d})
      get_filename_component(_up ${_root}/${d} DIRECTORY)  # "app/config": the root's app/ first
      file(MAKE_DIRECTORY ${_up})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${d} ${_root}/${d} SYMBOLIC)
    endif()
  endforeach()
  set(FORCELAB_INCLUDE_ROOT_${layer} ${_root} PARENT_SCOPE)
endfunction()

# Where the program finds its assets when a scenario path is not next to the scenario.
set(FORCELAB_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")

# The fuzzers' coverage instrumentation (libFuzzer's fuzzer-no-link) goes into the program's own
# libraries, which the fuzzers reach, and not into the test programs, which no fuzzer runs: it
# costs their compilation about 8 % and every sanitized test's run its counters.
if(FORCELAB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
add_subdirectory(control)
add_subdirectory(physics)
if(FORCELAB_BUILD_UI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
if(FORCELAB_FUZZ)
  get_directory_property(_opts COMPILE_OPTIONS)
  list(REMOVE_ITEM _opts -fsanitize=fuzzer-no-link)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${_opts}")
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
