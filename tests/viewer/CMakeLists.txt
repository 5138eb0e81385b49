# Viewer tests: run `restir view` under a private Xvfb display (skipped when Xvfb is absent) and
# compare its screenshots with `restir render`; plus the headless binary and no-display errors.
add_executable(restir_viewer_tests test_viewer.cpp)
target_link_libraries(restir_viewer_tests PRIVATE restir_core GTest::gtest GTest::gtest_main)
target_compile_options(restir_viewer_tests PRIVATE ${RESTIR_WARNINGS})
target_include_directories(restir_viewer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(restir_viewer_tests PRIVATE
  RESTIR_BINARY="$<TARGET_FILE:restir>"
  RESTIR_HEADLESS_BINARY="$<TARGET_FILE:restir-headless>")
add_dependencies(restir_viewer_tests restir restir-headless)
gtest_discover_tests(restir_viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS viewer TIMEOUT 600)
