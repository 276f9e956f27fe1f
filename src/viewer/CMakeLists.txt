# gdmr-viewer: a GLFW window with a Vulkan swapchain and Dear ImGui on the same VkDevice that runs the compute
# passes; the mesh is drawn straight from the engine's device buffers. app.h describes how the pieces fit.
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glfw3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's Dear ImGui 1.86 has no CMake config; its .pc file brings libimgui.a (with the GLFW and Vulkan backends
# inside), libstb and -lvulkan.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)  # stb_image_write (screenshots), stb_image (the test)

# --- drawing shaders -----------------------------------------------------------------------------------------
# Every src/viewer/shaders/*.{vert,frag,comp} becomes SPIR-V embedded as a C array gdmr_viewer_<name>_<stage>
# (glslangValidator --vn) in <name>_<stage>.spv.h. They are the viewer's own: cmake/Shaders.cmake's registry is
# for the compute passes (*.comp only, one global shader_spirv()), so reusing it here would clash with the
# engine's. Includes resolve against the shader folder and src/engine/core (layout.h).
set(viewer_shader_dir "${CMAKE_CURRENT_SOURCE_DIR}/shaders")
set(viewer_shader_out "${CMAKE_CURRENT_BINARY_DIR}/shaders")
file(MAKE_DIRECTORY "${viewer_shader_out}")
file(GLOB viewer_shader_sources CONFIGURE_DEPENDS
  "${viewer_shader_dir}/*.vert" "${viewer_shader_dir}/*.frag" "${viewer_shader_dir}/*.comp")
set(viewer_shader_headers "")
foreach(src IN LISTS viewer_shader_sources)
  get_filename_component(name "${src}" NAME_WE)
  get_filename_component(ext "${src}" LAST_EXT)
  string(SUBSTRING "${ext}" 1 -1 stage)
  set(hdr "${viewer_shader_out}/${name}_${stage}.spv.h")
  add_custom_command(OUTPUT "${hdr}"
    COMMAND Vulkan::glslangValidator -V --target-env vulkan1.2
            -I${viewer_shader_dir} -I${PROJECT_SOURCE_DIR}/src/engine/core
            --depfile "${hdr}.d" --vn "gdmr_viewer_${name}_${stage}" -o "${hdr}" "${src}"
    DEPENDS "${src}"
    DEPFILE "${hdr}.d"
    COMMENT "glslang viewer ${name}.${stage}"
    VERBATIM)
  list(APPEND viewer_shader_headers "${hdr}")
endforeach()
add_custom_target(gdmr_viewer_shaders DEPENDS ${viewer_shader_headers})

# --- the program ---------------------------------------------------------------------------------------------
file(GLOB GDMR_VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The viewer accepts every switch the CLI does, parsed by the CLI's own parser (one definition of the syntax),
# whose switch letters are the API's (api/triangle_switches.cpp).
add_executable(gdmr-viewer ${GDMR_VIEWER_SOURCES} ${PROJECT_SOURCE_DIR}/src/cli/cli_options.cpp
                           ${PROJECT_SOURCE_DIR}/src/engine/api/triangle_switches.cpp)
add_dependencies(gdmr-viewer gdmr_viewer_shaders)
target_include_directories(gdmr-viewer PRIVATE ${viewer_shader_out} ${PROJECT_SOURCE_DIR}/src/cli)
target_link_libraries(gdmr-viewer PRIVATE gdmr_vulkan gdmr_engine glfw PkgConfig::IMGUI PkgConfig::STB)
target_compile_definitions(gdmr-viewer PRIVATE GDMR_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
                                               GDMR_VERSION="${PROJECT_VERSION}")
target_compile_options(gdmr-viewer PRIVATE -Wno-missing-field-initializers)

# --- test: a real window under Xvfb, checked pixel by pixel --------------------------------------------------
add_executable(gdmr_viewer_png_check test/png_check.cpp)
target_link_libraries(gdmr_viewer_png_check PRIVATE gdmr_engine PkgConfig::STB)

if(GDMR_BUILD_TESTS)
  # Registered here, before the top level's enable_testing() runs: enable it for this directory too.
  enable_testing()
  add_test(NAME viewer_screenshot
    COMMAND ${PROJECT_SOURCE_DIR}/tests/test_viewer.sh $<TARGET_FILE:gdmr-viewer>
            $<TARGET_FILE:gdmr_viewer_png_check> ${PROJECT_SOURCE_DIR}/assets ${CMAKE_CURRENT_BINARY_DIR}/test_out)
  set_tests_properties(viewer_screenshot PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
