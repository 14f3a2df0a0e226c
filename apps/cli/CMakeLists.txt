find_package(CLI11 REQUIRED)
# Everything but main() is the lucent_cli_core library, so that tests/fuzz/fuzz_cli_args.cpp
# can run the subcommands' option handling in-process.
file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM cli_sources "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
add_library(lucent_cli_core STATIC ${cli_sources})
target_include_directories(lucent_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lucent_cli_core PUBLIC lucent::lucent CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json lucent_warnings)
add_executable(lucent main.cpp)
target_link_libraries(lucent PRIVATE lucent_cli_core lucent_warnings)
set_target_properties(lucent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS lucent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
lucent_warn_conversions(lucent_cli_core lucent)
