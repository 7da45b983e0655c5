# The Python module's tests (pytest, python3-pytest), one ctest entry per file: Python.<file>.
# They run on the module this build made (PYTHONPATH=<build>/python) and compare it with this
# build's program. Under the sanitizers (CI's ASan stage) the interpreter is given the ASan
# runtime first (LD_PRELOAD: Python itself is not instrumented, and the runtime must come before
# any other library) and its own allocator is turned off (PYTHONMALLOC=malloc), so ASan sees the
# module's memory; README "From Python" says what is checked there.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_no_pytest)
  message(WARNING "python3-pytest is missing: the Python module's tests are not registered "
                  "(scripts/setup.sh installs it)")
  return()
endif()

# The arm model's values from C++ (test_model.py compares forcelab.Model with them).
add_executable(forcelab_model_values model_values.cpp)
target_link_libraries(forcelab_model_values PRIVATE forcelab_app_config forcelab_control)

set(_env PYTHONPATH=${FORCELAB_PYTHON_DIR} FORCELAB_BIN=$<TARGET_FILE:forcelab>
         FORCELAB_MODEL_VALUES=$<TARGET_FILE:forcelab_model_values>
         FORCELAB_SOURCE=${PROJECT_SOURCE_DIR} FORCELAB_BUILD=${CMAKE_BINARY_DIR}
         PYTHONDONTWRITEBYTECODE=1)
if(FORCELAB_SANITIZE MATCHES "address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-x86_64.so
                  OUTPUT_VARIABLE _asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT EXISTS "${_asan_rt}")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  # No leak check for the interpreter: Python does not free its own memory at exit (13 KiB in 6
  # blocks for `python3 -c 'print(1)'`); the C++ tests check forcelab's leaks.
  list(APPEND _env LD_PRELOAD=${_asan_rt} PYTHONMALLOC=malloc FORCELAB_SANITIZED=1
       ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
elseif(FORCELAB_SANITIZE)
  list(APPEND _env FORCELAB_SANITIZED=1)
endif()

file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
# The shipped example of a user's CI test (assets/scenarios), run as a user runs it.
list(APPEND _tests ${PROJECT_SOURCE_DIR}/assets/scenarios/test_press_controllers.py)
foreach(t ${_tests})
  get_filename_component(_name ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" _name ${_name})
  add_test(NAME Python.${_name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --rootdir=${CMAKE_CURRENT_SOURCE_DIR} -c /dev/null ${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.${_name} PROPERTIES ENVIRONMENT "${_env}" LABELS python)
endforeach()
# Wall-time comparisons (two threads against two runs in a row, Ctrl-C's latency): alone, so the
# other tests do not take the cores they measure.
foreach(_serial threads interrupt)
  if(TEST Python.${_serial})
    set_tests_properties(Python.${_serial} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()

# The package's annotations and stubs against what a user writes (mypy, Debian's package): a
# static check, so it needs no sanitizer runtime.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import mypy"
                RESULT_VARIABLE _no_mypy OUTPUT_QUIET ERROR_QUIET)
if(_no_mypy)
  message(WARNING "mypy is missing: Python.typing is not registered (scripts/setup.sh installs it)")
else()
  add_test(NAME Python.typing
           COMMAND ${Python3_EXECUTABLE} -m mypy --strict
                   --cache-dir ${CMAKE_CURRENT_BINARY_DIR}/mypy-cache
                   ${CMAKE_CURRENT_SOURCE_DIR}/typing_usage.py ${FORCELAB_PYTHON_DIR}/forcelab)
  set_tests_properties(Python.typing PROPERTIES ENVIRONMENT "MYPYPATH=${FORCELAB_PYTHON_DIR}"
                       LABELS python)
endif()
