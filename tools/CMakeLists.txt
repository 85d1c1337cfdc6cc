find_package(CLI11 REQUIRED)
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/polyfab/*.cpp)
add_executable(polyfab_cli ${cli_sources})
set_target_properties(polyfab_cli PROPERTIES OUTPUT_NAME polyfab)
target_link_libraries(polyfab_cli PRIVATE polyfab::polyfab CLI11::CLI11 nlohmann_json::nlohmann_json
  polyfab_warnings)
target_compile_definitions(polyfab_cli PRIVATE POLYFAB_VERSION="${PROJECT_VERSION}")
install(TARGETS polyfab_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
