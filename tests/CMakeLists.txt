find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers every test may use: the shared data folder, temporary directories, phantoms.
file(GLOB support_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(lucent_test_support STATIC ${support_sources})
target_include_directories(lucent_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lucent_test_support PUBLIC lucent::lucent GTest::gtest)
# ../shared/data beside the checkout; LUCENT_DATA_DIR in the environment overrides it.
target_compile_definitions(lucent_test_support PRIVATE
  LUCENT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  LUCENT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One test binary per module: tests/unit/<module>/*_test.cpp -> lucent_<module>_tests.
file(GLOB module_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/unit/*")
foreach(dir ${module_dirs})
  get_filename_component(module ${dir} NAME)
  file(GLOB test_sources CONFIGURE_DEPENDS "${dir}/*_test.cpp")
  if(NOT test_sources)
    continue()
  endif()
  add_executable(lucent_${module}_tests ${test_sources})
  target_link_libraries(lucent_${module}_tests PRIVATE lucent_test_support GTest::gtest_main lucent_warnings
    nlohmann_json::nlohmann_json)
  if(module IN_LIST LUCENT_CONVERSION_CLEAN)
    lucent_warn_conversions(lucent_${module}_tests)
  endif()
  if(module STREQUAL "io")
    target_link_libraries(lucent_io_tests PRIVATE GIF::GIF)  # decodes the GIF writer's output
  endif()
  if(module STREQUAL "render")
    # The SIMD conformance tests include the module's private kernels, with its SIMD flags.
    target_include_directories(lucent_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(lucent_render_tests PRIVATE lucent_simd)
  endif()
  if(module STREQUAL "cinematic")
    # The tracking and scattering tests check the module's private estimators directly.
    target_include_directories(lucent_cinematic_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
  if(module STREQUAL "io" OR module STREQUAL "cli")
    target_link_libraries(lucent_${module}_tests PRIVATE ZLIB::ZLIB)  # gzip fixtures
  endif()
  if(module STREQUAL "cli")
    # CLI tests run the real `lucent` binary and check exit codes and messages.
    if(NOT TARGET lucent)
      continue()
    endif()
    add_dependencies(lucent_cli_tests lucent)
    target_link_libraries(lucent_cli_tests PRIVATE lucent_cli_core)  # render_flags_test.cpp
    target_compile_definitions(lucent_cli_tests PRIVATE LUCENT_CLI_PATH="$<TARGET_FILE:lucent>")
  endif()
  gtest_discover_tests(lucent_${module}_tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS unit
    DISCOVERY_TIMEOUT 60)
endforeach()

add_subdirectory(fuzz)

# The installed package (cmake --install, find_package(Lucent), lucent.pc) and examples/ built
# against it, as an outside project would; needs the CLI as the oracle.
if(TARGET lucent)
  add_test(NAME install_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
  set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 900)
  # The .deb (cpack -G DEB) with its dependencies, unpacked and run.
  add_test(NAME install_deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install_deb PROPERTIES LABELS install TIMEOUT 900)
endif()
