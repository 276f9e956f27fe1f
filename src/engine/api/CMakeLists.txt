# gdmr_api (exported as gdmr::gdmr): the library's front door — input from arrays or files, options, a Mesher that
# steps or runs the refinement, the mesh back as flat arrays — plus backend selection, shared with the CLI.
# Added by the top level after the GPU backends, so it can link whichever of them were built.
file(GLOB GDMR_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gdmr_api STATIC ${GDMR_API_SOURCES})
add_library(gdmr::gdmr ALIAS gdmr_api)
set_target_properties(gdmr_api PROPERTIES EXPORT_NAME gdmr)
target_link_libraries(gdmr_api PUBLIC gdmr_engine)
# version_text() (cli_options.cpp), which the CLI prints.
target_compile_definitions(gdmr_api PRIVATE GDMR_VERSION="${PROJECT_VERSION}")
# backend_select.cpp creates the GPU backends that exist in this build; nothing in the API headers depends on them.
if(TARGET gdmr_vulkan)
  target_link_libraries(gdmr_api PRIVATE gdmr_vulkan)
  target_compile_definitions(gdmr_api PRIVATE GDMR_HAVE_VULKAN=1)
endif()
if(TARGET gdmr_cuda)
  target_link_libraries(gdmr_api PRIVATE gdmr_cuda)
  target_compile_definitions(gdmr_api PRIVATE GDMR_HAVE_CUDA=1)
endif()
