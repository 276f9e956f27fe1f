# gdmr_vulkan: the Vulkan compute backend — device context, buffers reached through device addresses, pipelines
# without descriptor sets — plus every shaders/*.comp compiled to SPIR-V and embedded (cmake/Shaders.cmake).
find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
include(${PROJECT_SOURCE_DIR}/cmake/Shaders.cmake)

file(GLOB GDMR_VULKAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gdmr_vulkan STATIC ${GDMR_VULKAN_SOURCES})
target_link_libraries(gdmr_vulkan PUBLIC gdmr_engine Vulkan::Vulkan)
# `VkFooCreateInfo info{VK_STRUCTURE_TYPE_...};` (value-initialising the rest) is the idiom here.
target_compile_options(gdmr_vulkan PRIVATE -Wno-missing-field-initializers)
# The spirv_val test is registered here, before the top level's enable_testing() has run: enable it for this
# directory already, or CTest would never see the test.
if(GDMR_BUILD_TESTS)
  enable_testing()
endif()
gdmr_add_shaders(gdmr_vulkan
  SHADER_DIR ${PROJECT_SOURCE_DIR}/shaders
  INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/shaders ${PROJECT_SOURCE_DIR}/src/engine/core)
