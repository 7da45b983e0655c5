# The Python module `forcelab` (README, "From Python"): the package app/python/forcelab/ and its
# C++ part forcelab._forcelab (pybind11), built for Debian's /usr/bin/python3. In the build tree
# it is <build>/python/forcelab (PYTHONPATH=<build>/python); `cmake --install` puts the package,
# with a copy of the assets, where that python3 finds it.

# Debian's interpreter, whatever python3 comes first on PATH (pyenv's, a venv's): the module is
# built against one interpreter's headers and ABI and imports only there. Another with
# -DPython3_EXECUTABLE=...
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "The Python module needs python3-dev and pybind11-dev (scripts/setup.sh "
                      "installs them); or configure with -DFORCELAB_BUILD_PYTHON=OFF")
endif()

set(FORCELAB_PYTHON_DIR ${CMAKE_BINARY_DIR}/python CACHE INTERNAL "Where the package is built")
set(_pkg ${FORCELAB_PYTHON_DIR}/forcelab)
file(MAKE_DIRECTORY ${_pkg})
# The package's Python files, linked into the build tree (an edit needs no rebuild).
set(_py_files __init__.py _forcelab.pyi py.typed)
foreach(f ${_py_files})
  if(NOT EXISTS ${_pkg}/${f})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/forcelab/${f} ${_pkg}/${f} SYMBOLIC)
  endif()
endforeach()

# The parts the benchmark shares (model_calls.hpp is header-only) stay free of pybind11; the
# module is everything else here.
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_forcelab MODULE NO_EXTRAS ${_src})
# The module's own include root: app/'s rooms, all ranked below it (front < python), as
# Architecture.AppRoomsIncludeOnlyRoomsBelowThem checks.
forcelab_include_root(app_python control physics app/python app/config app/input app/runtime
                      app/output app/analysis app/sweep app/front)
target_include_directories(_forcelab PRIVATE ${FORCELAB_INCLUDE_ROOT_app_python})
target_link_libraries(_forcelab PRIVATE forcelab_app_front forcelab_app_sweep forcelab_app_analysis
                      forcelab_app_output forcelab_app_runtime forcelab_app_config)
target_compile_definitions(_forcelab PRIVATE FORCELAB_ASSET_DIR="${FORCELAB_ASSET_DIR}"
                           FORCELAB_VERSION="${PROJECT_VERSION}")
set_target_properties(_forcelab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_pkg})
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT FORCELAB_SANITIZE)
  target_link_options(_forcelab PRIVATE -s)  # a Release module without its symbol tables
endif()

# cmake --install: the package into Debian's python3's search path, lib/python3.X/dist-packages
# under the prefix (/usr/local, the default, and /usr are both on Debian's sys.path), with the
# assets inside it, so the installed module finds the shipped scenarios and arms without the
# source tree.
set(FORCELAB_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Where cmake --install puts the package forcelab (relative: under the install prefix)")
install(TARGETS _forcelab LIBRARY DESTINATION ${FORCELAB_PYTHON_INSTALL_DIR}/forcelab
        COMPONENT python)
install(FILES forcelab/__init__.py forcelab/_forcelab.pyi forcelab/py.typed
        DESTINATION ${FORCELAB_PYTHON_INSTALL_DIR}/forcelab COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION
        ${FORCELAB_PYTHON_INSTALL_DIR}/forcelab/assets COMPONENT python)
