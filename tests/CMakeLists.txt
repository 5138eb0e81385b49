find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared glTF scenes live; tests that need them skip when it is absent.
set(RESTIR_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Folder holding scenes/ (tests only)")

# CPU-only tests: no Vulkan device needed.
file(GLOB RESTIR_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(restir_unit_tests ${RESTIR_UNIT_TESTS})
target_link_libraries(restir_unit_tests PRIVATE restir_core GTest::gtest GTest::gtest_main)
target_compile_options(restir_unit_tests PRIVATE ${RESTIR_WARNINGS})
target_include_directories(restir_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(restir_unit_tests PRIVATE
  RESTIR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RESTIR_DEFAULT_SHARED_DIR="${RESTIR_SHARED_DIR}")
gtest_discover_tests(restir_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# GPU tests: run on whatever Vulkan ray-tracing device is present (lavapipe in CI), with the
# Khronos validation layer on.
file(GLOB RESTIR_GPU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp)
add_executable(restir_gpu_tests ${RESTIR_GPU_TESTS})
# restir_viewer: the settings test reaches the command line and the viewer script (no window).
target_link_libraries(restir_gpu_tests PRIVATE restir_viewer GTest::gtest GTest::gtest_main)
target_compile_options(restir_gpu_tests PRIVATE ${RESTIR_WARNINGS})
target_include_directories(restir_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(restir_gpu_tests PRIVATE
  RESTIR_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RESTIR_DEFAULT_SHARED_DIR="${RESTIR_SHARED_DIR}"
  RESTIR_BINARY="$<TARGET_FILE:restir>")
add_dependencies(restir_gpu_tests restir)
gtest_discover_tests(restir_gpu_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gpu TIMEOUT 600)

# The viewer (restir view) under Xvfb; label viewer.
add_subdirectory(viewer)

# The sanitizer and fuzz tests (cmake/sanitize.cmake) and the GPU tests under synchronization
# validation (cmake/sync_validation.cmake).
restir_add_sanitizer_and_fuzz_tests()
include(${CMAKE_SOURCE_DIR}/cmake/sync_validation.cmake)
