# restir_fuzz_scene: the libFuzzer target (fuzz_scene.cpp), built only in the sanitizer build
# (cmake/sanitize.cmake), its seed corpus tests/data/gltf, tests/data/malformed and tests/data/hostile.
# README "Fuzzing" says how to run it for long; ctest's fuzz.scene_smoke_60s runs it a minute.
add_executable(restir_fuzz_scene fuzz_scene.cpp)
target_link_libraries(restir_fuzz_scene PRIVATE restir_core)
target_compile_options(restir_fuzz_scene PRIVATE -fsanitize=fuzzer)
target_link_options(restir_fuzz_scene PRIVATE -fsanitize=fuzzer)
target_compile_definitions(restir_fuzz_scene PRIVATE RESTIR_FUZZ_SANDBOX_DIR="${CMAKE_SOURCE_DIR}/tests/data/gltf")

# The same smoke run as the Release suite's, here for `scripts/test --sanitize`.
add_test(NAME fuzz.scene_smoke_60s
         COMMAND ${CMAKE_SOURCE_DIR}/fuzz/run_smoke.sh $<TARGET_FILE:restir_fuzz_scene> 60 ${CMAKE_BINARY_DIR}/fuzz-smoke)
set_tests_properties(fuzz.scene_smoke_60s PROPERTIES LABELS fuzz TIMEOUT 300)
