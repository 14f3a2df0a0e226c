# Benchmarks. The side-by-side VTK programs (bench/vtk_*.cpp) are built only when Debian's
# libvtk9-dev is installed; nothing in the tests or CI depends on them.
# Debian's VTK config references MPI::MPI_C (and C), so find those first.
if(EXISTS /usr/lib/x86_64-linux-gnu/cmake/vtk-9.1 OR VTK_DIR)
  enable_language(C)
  find_package(MPI QUIET COMPONENTS C)
endif()
find_package(VTK 9 QUIET COMPONENTS
  CommonCore CommonDataModel IOImage IOLegacy ImagingCore FiltersCore
  IOGeometry IOPLY RenderingCore RenderingVolume RenderingVolumeOpenGL2 RenderingOpenGL2 InteractionStyle)
if(NOT VTK_FOUND)
  message(STATUS "bench: VTK 9 not found; the VTK comparison programs are skipped")
  return()
endif()
message(STATUS "bench: building the VTK ${VTK_VERSION} comparison programs")
file(GLOB vtk_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/vtk_*.cpp")
foreach(src ${vtk_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${VTK_LIBRARIES} nlohmann_json::nlohmann_json)
  # VTK 9.1 headers (vtkSMPTools.h) do not compile as C++20.
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  vtk_module_autoinit(TARGETS ${name} MODULES ${VTK_LIBRARIES})
endforeach()
