# The GPU tests once more with the Khronos synchronization validation on (issue 14): ctest test
# syncval.gpu_subset runs restir_gpu_tests with RESTIR_SYNC_VALIDATION=1, which makes every
# validated Vulkan context (the tests' and the `restir --validate` runs of the CLI tests) enable
# VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT; a SYNC-HAZARD is a validation
# error, and any validation error fails a GPU test. Labels gpu and syncval.
#
# The whole GPU suite twice would double its ~15 minutes, so this is a subset that still records
# every pass and every barrier path: SyncValidation.* (each pipeline configuration, a moving
# camera and object; it enables synchronization validation itself, so it runs in the plain GPU
# run too), G-buffer, motion vectors,
# direct-lighting AOVs and spatial reuse, the indirect furnace, accumulation with camera cuts,
# SVGF's temporal tests, the resource limits, and the CLI's validated render and reference modes.
set(RESTIR_SYNC_VALIDATION_FILTER
    "SyncValidation.*:DefaultScene.*:GBuffer.*:MotionVectors.*:DirectAov.*:DirectSpatialReuse.*:IndirectFurnace.ThreeBounces*:IndirectFurnace.ManyBounces*:Accumulation.NoGhost*:Accumulation.CameraCut*:Denoise.Svgf*:ResourceLimits.*:Cli.RendersDefaultSceneToPngAndExr:CliIndirect.ReferenceModeIsDeterministicForASeed"
    CACHE STRING "gtest filter of the GPU tests run again under synchronization validation")
if(TARGET restir_gpu_tests AND NOT RESTIR_SANITIZE)
  add_test(NAME syncval.gpu_subset COMMAND restir_gpu_tests --gtest_filter=${RESTIR_SYNC_VALIDATION_FILTER})
  set_tests_properties(syncval.gpu_subset PROPERTIES LABELS "gpu;syncval" ENVIRONMENT RESTIR_SYNC_VALIDATION=1
                                                     TIMEOUT 1800)
endif()
