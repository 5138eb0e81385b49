cmake_minimum_required(VERSION 3.25)
project(restir LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(RESTIR_BUILD_TESTS "Build the test suite" ON)
option(RESTIR_BUILD_BENCH "Build the benchmarks" ON)

find_package(Vulkan REQUIRED)
set(ZLIB_USE_STATIC_LIBS ON)
find_package(ZLIB REQUIRED)
# libjpeg-turbo (JPEG textures, core/image_decode.cpp), static like zlib.
find_library(RESTIR_JPEG_LIBRARY NAMES libjpeg.a jpeg REQUIRED)
find_path(RESTIR_JPEG_INCLUDE_DIR jpeglib.h REQUIRED)
find_program(GLSLC glslc REQUIRED)

# Third-party headers (Debian packages) are system includes so their warnings stay theirs.
set(RESTIR_THIRD_PARTY_INCLUDES /usr/include/stb)

set(RESTIR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers -Werror)

# RESTIR_SANITIZE=ON: the clang ASan + UBSan build with the fuzz target (cmake/sanitize.cmake).
include(cmake/sanitize.cmake)

# ---- Shaders: compiled by glslc at build time, embedded as uint32_t arrays --------------------
file(GLOB_RECURSE RESTIR_SHADER_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/passes/*.rgen ${CMAKE_SOURCE_DIR}/src/passes/*.rchit
  ${CMAKE_SOURCE_DIR}/src/passes/*.rmiss ${CMAKE_SOURCE_DIR}/src/passes/*.rahit
  ${CMAKE_SOURCE_DIR}/src/passes/*.comp)
file(GLOB_RECURSE RESTIR_SHADER_HEADERS CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/shaders/*.h ${CMAKE_SOURCE_DIR}/shaders/*.glsl ${CMAKE_SOURCE_DIR}/src/passes/*.h
  ${CMAKE_SOURCE_DIR}/src/passes/*.glsl ${CMAKE_SOURCE_DIR}/src/app/*.h)
set(RESTIR_SPV_DIR ${CMAKE_BINARY_DIR}/spv)
set(RESTIR_SPV_INCLUDES)
foreach(src ${RESTIR_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  string(REPLACE "." "_" ident ${name})
  set(out ${RESTIR_SPV_DIR}/${ident}.inc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RESTIR_SPV_DIR}
    COMMAND ${GLSLC} --target-env=vulkan1.2 --target-spv=spv1.5 -O -Werror
            -I ${CMAKE_SOURCE_DIR}/shaders -I ${CMAKE_SOURCE_DIR}/src
            -mfmt=c -o ${out} ${src}
    DEPENDS ${src} ${RESTIR_SHADER_HEADERS}
    COMMENT "glslc ${name}" VERBATIM)
  list(APPEND RESTIR_SPV_INCLUDES ${out})
endforeach()
add_custom_target(restir_shaders DEPENDS ${RESTIR_SPV_INCLUDES})

# ---- Libraries ----------------------------------------------------------------------------------
# Implementations of the header-only Debian packages (tinygltf, stb, tinyexr): built without
# the project's warnings, since the code is not ours. Carries zlib and libjpeg for restir_core.
add_library(restir_third_party STATIC src/core/third_party_impl.cpp)
target_include_directories(restir_third_party SYSTEM PUBLIC ${RESTIR_THIRD_PARTY_INCLUDES})
target_include_directories(restir_third_party SYSTEM PUBLIC ${RESTIR_JPEG_INCLUDE_DIR})
target_link_libraries(restir_third_party PUBLIC ZLIB::ZLIB ${RESTIR_JPEG_LIBRARY})
target_compile_definitions(restir_third_party PUBLIC FMT_HEADER_ONLY)

# restir_core: core/ and scene/, CPU only, no Vulkan (the unit tests link only this).
file(GLOB_RECURSE RESTIR_CORE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/core/*.cpp ${CMAKE_SOURCE_DIR}/src/scene/*.cpp)
list(FILTER RESTIR_CORE_SOURCES EXCLUDE REGEX ".*/third_party_impl\\.cpp$")
add_library(restir_core STATIC ${RESTIR_CORE_SOURCES})
target_include_directories(restir_core PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/shaders)
target_compile_options(restir_core PRIVATE ${RESTIR_WARNINGS})
target_compile_definitions(restir_core PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS)
target_link_libraries(restir_core PUBLIC restir_third_party)

# restir_lib: the Vulkan renderer (vk/, render/, passes/, frame/) with its embedded SPIR-V.
file(GLOB_RECURSE RESTIR_GPU_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/vk/*.cpp ${CMAKE_SOURCE_DIR}/src/render/*.cpp
  ${CMAKE_SOURCE_DIR}/src/passes/*.cpp ${CMAKE_SOURCE_DIR}/src/frame/*.cpp)
add_library(restir_lib STATIC ${RESTIR_GPU_SOURCES})
add_dependencies(restir_lib restir_shaders)
target_include_directories(restir_lib PUBLIC ${RESTIR_SPV_DIR})
target_compile_options(restir_lib PRIVATE ${RESTIR_WARNINGS})
target_link_libraries(restir_lib PUBLIC restir_core Vulkan::Vulkan)

# restir_app: the front ends' shared code (command line from the settings declarations, scene
# setup, render/bench/compare commands); the tests link it to check the command line.
file(GLOB RESTIR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/*.cpp)
list(REMOVE_ITEM RESTIR_APP_SOURCES ${CMAKE_SOURCE_DIR}/src/app/main.cpp)
add_library(restir_app STATIC ${RESTIR_APP_SOURCES})
target_compile_options(restir_app PRIVATE ${RESTIR_WARNINGS})
target_link_libraries(restir_app PUBLIC restir_lib)
# The commit the binaries are built from (`restir --version`, bench JSON meta.commit), stamped
# at every build (cmake/version.cmake): src/app/version.cpp is the one file that includes it.
set(RESTIR_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/restir_version.h)
add_custom_target(restir_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${RESTIR_VERSION_HEADER} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${RESTIR_VERSION_HEADER} VERBATIM)
add_dependencies(restir_app restir_version)
target_include_directories(restir_app PRIVATE ${CMAKE_BINARY_DIR}/generated)

# Static libstdc++/libgcc and static zlib: the binary needs only libc and libvulkan at run time,
# so it can be carried to a machine without Debian's packages (the device machine).
add_executable(restir src/app/main.cpp)
target_compile_options(restir PRIVATE ${RESTIR_WARNINGS})
target_link_libraries(restir PRIVATE restir_app)
target_link_options(restir PRIVATE -static-libstdc++ -static-libgcc)

# ---- Viewer (`restir view`): GLFW + Dear ImGui on a Vulkan swapchain -----------------------------
# restir links the viewer and so needs libglfw (and X11) at run time; restir-headless is the same
# program without it, for machines that have only libc and libvulkan.
find_package(glfw3 3.3 REQUIRED)
find_path(RESTIR_IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(RESTIR_IMGUI_LIBRARY NAMES libimgui.a imgui REQUIRED)
find_library(RESTIR_STB_LIBRARY NAMES libstb.a REQUIRED)  # stb_truetype/stb_rect_pack for ImGui's fonts
find_path(RESTIR_IMGUI_BACKENDS_DIR imgui_impl_vulkan.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)
# Debian ships the GLFW and Vulkan backends as source: built without the project's warnings.
add_library(restir_imgui_backends STATIC
  ${RESTIR_IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp ${RESTIR_IMGUI_BACKENDS_DIR}/imgui_impl_vulkan.cpp)
target_include_directories(restir_imgui_backends SYSTEM PUBLIC
  ${RESTIR_IMGUI_INCLUDE_DIR} ${RESTIR_IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(restir_imgui_backends PUBLIC ${RESTIR_IMGUI_LIBRARY} ${RESTIR_STB_LIBRARY} glfw Vulkan::Vulkan)

file(GLOB RESTIR_VIEWER_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/viewer/*.comp)
file(GLOB RESTIR_VIEWER_HEADERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/viewer/*.h)
set(RESTIR_VIEWER_SPV_INCLUDES)
foreach(src ${RESTIR_VIEWER_SHADER_SOURCES})
  get_filename_component(name ${src} NAME)
  string(REPLACE "." "_" ident ${name})
  set(out ${RESTIR_SPV_DIR}/${ident}.inc)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${RESTIR_SPV_DIR}
    COMMAND ${GLSLC} --target-env=vulkan1.2 --target-spv=spv1.5 -O -Werror
            -I ${CMAKE_SOURCE_DIR}/shaders -I ${CMAKE_SOURCE_DIR}/src
            -mfmt=c -o ${out} ${src}
    DEPENDS ${src} ${RESTIR_SHADER_HEADERS} ${RESTIR_VIEWER_HEADERS}
    COMMENT "glslc ${name}" VERBATIM)
  list(APPEND RESTIR_VIEWER_SPV_INCLUDES ${out})
endforeach()
add_custom_target(restir_viewer_shaders DEPENDS ${RESTIR_VIEWER_SPV_INCLUDES})

file(GLOB RESTIR_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/app/viewer/*.cpp)
add_library(restir_viewer STATIC ${RESTIR_VIEWER_SOURCES})
add_dependencies(restir_viewer restir_viewer_shaders)
target_compile_options(restir_viewer PRIVATE ${RESTIR_WARNINGS})
target_link_libraries(restir_viewer PUBLIC restir_app restir_imgui_backends)
target_link_libraries(restir PRIVATE restir_viewer)
target_compile_definitions(restir PRIVATE RESTIR_HAVE_VIEWER=1)

add_executable(restir-headless src/app/main.cpp)
target_compile_options(restir-headless PRIVATE ${RESTIR_WARNINGS})
target_compile_definitions(restir-headless PRIVATE RESTIR_HAVE_VIEWER=0)
target_link_libraries(restir-headless PRIVATE restir_app)
target_link_options(restir-headless PRIVATE -static-libstdc++ -static-libgcc)

if(RESTIR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RESTIR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
