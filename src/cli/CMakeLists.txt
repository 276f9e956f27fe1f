file(GLOB GDMR_CLI_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(gdmr ${GDMR_CLI_SOURCES})
# gdmr_api brings the engine and the GPU backends that were built (api/backend_select.cpp creates them).
target_link_libraries(gdmr PRIVATE gdmr_api)
install(TARGETS gdmr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
