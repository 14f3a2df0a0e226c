# Every option with a one-line description; tests and apps default ON only for the top-level build.
option(LUCENT_BUILD_TESTS "Build the GoogleTest suites and register them with CTest" ${LUCENT_MASTER_PROJECT})
option(LUCENT_BUILD_APPS "Build the lucent command-line tool" ${LUCENT_MASTER_PROJECT})
option(LUCENT_WITH_GDCM "Read and write DICOM through GDCM (libgdcm-dev)" ON)
option(LUCENT_BUILD_BENCHMARKS "Build bench/ (the VTK comparison only if libvtk9-dev is installed)" OFF)
option(LUCENT_FUZZ "Build libFuzzer targets (clang only) instead of the corpus replay tests" OFF)
option(LUCENT_WERROR "Treat compiler warnings as errors" OFF)
option(LUCENT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LUCENT_NATIVE "Compile for the building machine's CPU (-march=native)" OFF)
