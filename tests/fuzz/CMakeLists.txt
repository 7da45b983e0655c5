# libFuzzer target on the scenario parser (clang only).
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_scenario PRIVATE forcelab_app_core)
