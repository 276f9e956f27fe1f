file(GLOB GDMR_CLI_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(gdmr ${GDMR_CLI_SOURCES})
target_link_libraries(gdmr PRIVATE gdmr_engine)
