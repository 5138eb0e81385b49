# The GPU tests once more with the Khronos synchronization validation on (issue 14): ctest test
# syncval.gpu_subset runs restir_gpu_tests with RESTIR_SYNC_VALIDATION=1, which makes every
# validated Vulkan context (the tests' and the `restir --validate` runs of the CLI tests) enable
# VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT; a SYNC-HAZARD is a validation
# error, and any validation error fails a GPU test. Labels gpu and syncval.
#
# The whole GPU suite twice would double its ~15 minutes, and under synchronization validation
# some tests take 70 times longer (the G-buffer tests 0.35 s -> 25 s on lavapipe), so this is a
# subset that still records every pass and barrier path: SyncValidation.* (each pipeline
# configuration over a moving camera and object, then the AOV readbacks; it enables
# synchronization validation itself, so it runs in the plain GPU run too), the default scene,
# the alpha-mask any-hit path, SVGF's temporal tests, accumulation with a moving quad and a
# camera cut, the resource limits, and the CLI's validated render and reference-mode runs.
# Measured on lavapipe (2 shared cores): ~1 minute; the 31-test list of G-buffer, motion-vector,
# direct-AOV, spatial-reuse and furnace tests took 9.6 minutes, with 0 hazards as well.
set(RESTIR_SYNC_VALIDATION_FILTER  # gtest filter
    "SyncValidation.*:DefaultScene.*:GBuffer.AlphaMaskCutoff:Denoise.Svgf*:Accumulation.NoGhost*:Accumulation.CameraCut*:ResourceLimits.*:Cli.RendersDefaultSceneToPngAndExr:CliIndirect.ReferenceModeIsDeterministicForASeed"
)
if(TARGET restir_gpu_tests AND NOT RESTIR_SANITIZE)
  add_test(NAME syncval.gpu_subset COMMAND restir_gpu_tests --gtest_filter=${RESTIR_SYNC_VALIDATION_FILTER})
  set_tests_properties(syncval.gpu_subset PROPERTIES LABELS "gpu;syncval" ENVIRONMENT RESTIR_SYNC_VALIDATION=1
                                                     TIMEOUT 900)
endif()
