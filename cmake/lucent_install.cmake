# `cmake --install`: the libraries, the public headers under include/lucent, the programs, a CMake
# package (find_package(Lucent CONFIG) -> lucent::lucent and lucent::<module>) and lucent.pc.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(LUCENT_MODULES core volume io transfer render surface mpr scene segment overlay endoscopy ultrasound cinematic)
set(LUCENT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Lucent)

set(lucent_module_targets lucent_lucent)
foreach(module IN LISTS LUCENT_MODULES)
  list(APPEND lucent_module_targets lucent_${module})
endforeach()
install(TARGETS ${lucent_module_targets} EXPORT LucentTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/lucent DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/generated/lucent/core/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lucent/core)
install(EXPORT LucentTargets NAMESPACE lucent:: DESTINATION ${LUCENT_CMAKE_DIR})

configure_package_config_file(cmake/LucentConfig.cmake.in ${PROJECT_BINARY_DIR}/LucentConfig.cmake
  INSTALL_DESTINATION ${LUCENT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/LucentConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/LucentConfig.cmake ${PROJECT_BINARY_DIR}/LucentConfigVersion.cmake
  DESTINATION ${LUCENT_CMAKE_DIR})

# lucent.pc: static libraries, so the dependencies' flags go in Requires.private / Libs.private
# and a consumer links with `pkg-config --static --libs lucent`.
set(LUCENT_PC_LIBS "")
foreach(module IN ITEMS ultrasound segment scene cinematic endoscopy overlay mpr surface render transfer io volume core)
  string(APPEND LUCENT_PC_LIBS " -llucent_${module}")
endforeach()
set(LUCENT_PC_REQUIRES_PRIVATE "zlib libpng libjpeg libtiff-4 blosc libzstd libdeflate pugixml nlohmann_json")
set(LUCENT_PC_LIBS_PRIVATE "-lmeshoptimizer -lgif -pthread")
if(LUCENT_WITH_GDCM)
  string(PREPEND LUCENT_PC_LIBS_PRIVATE "-lgdcmMSFF -lgdcmDSED -lgdcmCommon ")
endif()
# Relative to the .pc file, so `cmake --install --prefix P` gives a working file anywhere.
file(RELATIVE_PATH LUCENT_PC_TO_PREFIX /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
configure_file(cmake/lucent.pc.in ${PROJECT_BINARY_DIR}/lucent.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/lucent.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# `cpack -G DEB` (in the build folder): one lucent_<version>_<arch>.deb with everything above,
# installed under /usr. Its run-time dependencies come from dpkg-shlibdeps (the shared libraries
# the programs and the Python module link); the static libraries' users also need the -dev
# packages, which the package recommends.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lucent)
set(CPACK_PACKAGE_VENDOR "Lucent")
set(CPACK_PACKAGE_CONTACT "Lucent maintainers <maintainers@users.noreply.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Medical volume rendering: CLI, Qt viewer, C++ library, Python module")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-numpy")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "libgdcm-dev, libpng-dev, zlib1g-dev, libjpeg-dev, libtiff-dev, libgif-dev, nlohmann-json3-dev, libmeshoptimizer-dev, libpugixml-dev, libblosc-dev, libzstd-dev, libdeflate-dev, python3-distributed")
include(CPack)
