# The AddressSanitizer + UndefinedBehaviorSanitizer build (issue 14): configure a separate
# folder with clang and RESTIR_SANITIZE=ON (scripts/test does, as build-sanitize/):
#   cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#         -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DRESTIR_SANITIZE=ON
# and build only the CPU targets there: restir_unit_tests and the libFuzzer target
# restir_fuzz_scene (fuzz/). Every object carries -fsanitize=address,undefined (errors abort:
# -fno-sanitize-recover=all) and libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link),
# so the fuzzer sees into the loader, tinygltf and stb; only the fuzz executable links libFuzzer.
option(RESTIR_SANITIZE "Build with ASan + UBSan (clang) and add the libFuzzer target (fuzz/)" OFF)

if(RESTIR_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RESTIR_SANITIZE needs clang (-DCMAKE_CXX_COMPILER=clang++-14; Debian: clang-14, libclang-rt-14-dev)")
  endif()
  set(RESTIR_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${RESTIR_SANITIZER_FLAGS} -fsanitize=fuzzer-no-link)
  add_link_options(${RESTIR_SANITIZER_FLAGS})
  # clang warns where g++ does not (and the reverse); -Werror stays the g++ build's job.
  list(REMOVE_ITEM RESTIR_WARNINGS -Werror)
endif()

# Called after the test targets exist (tests/CMakeLists.txt).
function(restir_add_sanitizer_and_fuzz_tests)
  if(RESTIR_SANITIZE)
    add_subdirectory(${CMAKE_SOURCE_DIR}/fuzz ${CMAKE_BINARY_DIR}/fuzz)
    return()
  endif()
  # The Release build's ctest runs the sanitizer build's binaries (scripts/test builds them
  # first; without them these tests are skipped, exit code 77, and say so).
  set(RESTIR_SANITIZE_DIR "${CMAKE_SOURCE_DIR}/build-sanitize" CACHE PATH
      "The ASan/UBSan build folder whose binaries the sanitize and fuzz tests run")
  # The loader, file and image tests (hostile input), under ASan + UBSan.
  add_test(NAME sanitize.loader_and_files
           COMMAND ${CMAKE_SOURCE_DIR}/fuzz/run_if_built.sh ${RESTIR_SANITIZE_DIR}/tests/restir_unit_tests
                   --gtest_filter=${RESTIR_SANITIZE_CI_FILTER})
  set_tests_properties(sanitize.loader_and_files PROPERTIES LABELS sanitize SKIP_RETURN_CODE 77 TIMEOUT 900)
  add_test(NAME fuzz.scene_smoke_60s
           COMMAND ${CMAKE_SOURCE_DIR}/fuzz/run_smoke.sh ${RESTIR_SANITIZE_DIR}/fuzz/restir_fuzz_scene 60
                   ${CMAKE_BINARY_DIR}/fuzz-smoke)
  set_tests_properties(fuzz.scene_smoke_60s PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77 TIMEOUT 300)
endfunction()

# What CI runs under the sanitizers: everything that reads files or decodes (scripts/test
# --sanitize runs the whole CPU suite instead).
set(RESTIR_SANITIZE_CI_FILTER "Scene*:Core*:CameraPath*")  # gtest filter
