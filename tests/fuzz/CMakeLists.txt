# libFuzzer harnesses (clang): the scene parser and validator, and the request router with
# the real routes, store and authentication. Built only in a build folder configured with
# -DMITRALSPH_FUZZ=ON and clang (tests/fuzz/run.sh makes one); every crash fails the run.
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE mitralsph_solver)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)

if(TARGET mitralsph_server_core)
  add_executable(fuzz_router fuzz_router.cpp)
  target_link_libraries(fuzz_router PRIVATE mitralsph_server_core)
  target_link_options(fuzz_router PRIVATE -fsanitize=fuzzer)
endif()
