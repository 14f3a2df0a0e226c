cmake_minimum_required(VERSION 3.25)
project(lucent VERSION 0.1.0 LANGUAGES CXX)

set(LUCENT_MASTER_PROJECT OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(LUCENT_MASTER_PROJECT ON)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(lucent_options)
include(lucent_warnings)
include(lucent_sanitizers)
include(GNUInstallDirs)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The Python module links the static libraries into a shared object. No semantic
# interposition: -fPIC would otherwise stop GCC inlining a module's own exported functions.
if(LUCENT_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
endif()

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)
find_package(GIF REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(pugixml REQUIRED)
# OME-Zarr chunk codecs (Debian: libblosc-dev, libzstd-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BLOSC REQUIRED IMPORTED_TARGET blosc)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# Whole-buffer inflate, 2-3x zlib's speed, for streams of a known size (io/inflate.cpp).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
if(LUCENT_WITH_GDCM)
  find_package(GDCM REQUIRED)
endif()

# lucent_add_module(NAME DEPS...): a static library from src/NAME/*.cpp with public headers
# under include/lucent/NAME (installed) and headers shared only within this tree (file helpers,
# lookup tables) under internal/lucent/NAME (never installed). Dependencies follow core <-
# volume <- {io, transfer} <- {render, surface, mpr}; a module may only link what comes before
# it (surface writes meshes through io::AtomicFile).
function(lucent_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp")
  if(NOT sources)
    # A module whose sources have not landed yet: headers only.
    add_library(lucent_${name} INTERFACE)
    add_library(lucent::${name} ALIAS lucent_${name})
    set_target_properties(lucent_${name} PROPERTIES EXPORT_NAME ${name})
    target_include_directories(lucent_${name} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>
      $<INSTALL_INTERFACE:include>)
    target_link_libraries(lucent_${name} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(lucent_${name} STATIC ${sources})
  add_library(lucent::${name} ALIAS lucent_${name})
  # Installed as lucent::NAME (cmake/lucent_install.cmake); the file is liblucent_NAME.a.
  set_target_properties(lucent_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(lucent_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>
    $<INSTALL_INTERFACE:include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(lucent_${name} PUBLIC cxx_std_20)
  # The flag targets are build-only: an installed consumer gets none of the project's flags.
  target_link_libraries(lucent_${name} PUBLIC ${ARG_DEPS}
    PRIVATE $<BUILD_INTERFACE:lucent_warnings> $<BUILD_INTERFACE:lucent_simd> ${ARG_PRIVATE_DEPS})
endfunction()

lucent_add_module(core DEPS Threads::Threads PRIVATE_DEPS nlohmann_json::nlohmann_json)
# <lucent/core/version.h>: the project's version, for `lucent --version` and the viewer.
configure_file(cmake/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/lucent/core/version.h @ONLY)
target_include_directories(lucent_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
lucent_add_module(volume DEPS lucent::core)
set(LUCENT_IO_PRIVATE ZLIB::ZLIB PNG::PNG JPEG::JPEG TIFF::TIFF GIF::GIF nlohmann_json::nlohmann_json
  PkgConfig::BLOSC PkgConfig::ZSTD PkgConfig::LIBDEFLATE)
if(LUCENT_WITH_GDCM)
  list(APPEND LUCENT_IO_PRIVATE gdcmMSFF gdcmDSED gdcmCommon)
endif()
lucent_add_module(io DEPS lucent::volume PRIVATE_DEPS ${LUCENT_IO_PRIVATE})
if(LUCENT_WITH_GDCM)
  target_compile_definitions(lucent_io PRIVATE LUCENT_WITH_GDCM=1)
endif()
lucent_add_module(transfer DEPS lucent::volume PRIVATE_DEPS nlohmann_json::nlohmann_json)
lucent_add_module(render DEPS lucent::transfer lucent::volume lucent::overlay PRIVATE_DEPS nlohmann_json::nlohmann_json)
# The AVX2 kernels contract a * b + c into FMAs, as every unit did before the run-time dispatch:
# unfused, the scalar trilinear's chain of lerps made isosurfaces 5% slower (docs/PERFORMANCE.md).
set_source_files_properties(src/render/kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=fast)
lucent_add_module(surface DEPS lucent::volume lucent::io PRIVATE_DEPS meshoptimizer::meshoptimizer)
lucent_add_module(mpr DEPS lucent::transfer lucent::volume)
# Scene files: a study's input (io) and rendering (render) together, for the CLI and viewer.
# Cinematic rendering (issue 19): the path tracer beside the ray caster.
lucent_add_module(cinematic DEPS lucent::render lucent::transfer lucent::volume)
lucent_add_module(scene DEPS lucent::render lucent::cinematic lucent::io PRIVATE_DEPS lucent::endoscopy nlohmann_json::nlohmann_json)
lucent_add_module(endoscopy DEPS lucent::volume)
lucent_add_module(overlay DEPS lucent::volume lucent::mpr)
lucent_add_module(segment DEPS lucent::volume lucent::surface lucent::mpr PRIVATE_DEPS nlohmann_json::nlohmann_json)
# Freehand 3D ultrasound: tracked-frame sequences, PLUS configs, reconstruction.
lucent_add_module(ultrasound DEPS lucent::volume lucent::io PRIVATE_DEPS pugixml::pugixml)
# Modules (and their unit tests) built with -Wconversion (cmake/lucent_warnings.cmake).
set(LUCENT_CONVERSION_CLEAN core volume io transfer render surface mpr scene segment overlay endoscopy ultrasound cinematic)
foreach(module IN LISTS LUCENT_CONVERSION_CLEAN)
  lucent_warn_conversions(lucent_${module})
endforeach()

add_library(lucent_lucent INTERFACE)
add_library(lucent::lucent ALIAS lucent_lucent)
set_target_properties(lucent_lucent PROPERTIES EXPORT_NAME lucent)
target_link_libraries(lucent_lucent INTERFACE lucent::core lucent::volume lucent::io lucent::transfer lucent::render
  lucent::surface lucent::mpr lucent::scene lucent::segment lucent::overlay lucent::endoscopy lucent::ultrasound lucent::cinematic)

if(LUCENT_BUILD_APPS)
  add_subdirectory(apps/cli)
endif()

if(LUCENT_BUILD_VIEWER)
  find_package(Qt6 QUIET COMPONENTS Widgets Test)
  if(Qt6_FOUND)
    add_subdirectory(apps/viewer)
  else()
    message(STATUS "viewer: Qt 6 not found (apt-get install qt6-base-dev); lucent-view is not built")
  endif()
endif()

include(lucent_install)

if(LUCENT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(LUCENT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(LUCENT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
