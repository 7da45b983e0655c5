# libFuzzer target on the scenario parser (clang only).
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_scenario PRIVATE forcelab_app_core)

# One target per other parser (issue 21): the URDF loader, the gamepad mapping, the virtual pad
# script, the sweep spec, --set, the log reader and shard.json. scripts/test.sh runs each on its
# corpus from the shipped files.
foreach(_t urdf mapping virtual_pad sweep_spec set log shard)
  add_executable(fuzz_${_t} fuzz_${_t}.cpp)
  target_compile_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${_t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${_t} PRIVATE forcelab_app_core)
  target_include_directories(fuzz_${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
