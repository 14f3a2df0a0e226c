# Compiler flags live only in these INTERFACE targets.
add_library(lucent_warnings INTERFACE)
target_compile_options(lucent_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(LUCENT_WERROR)
  target_compile_options(lucent_warnings INTERFACE -Werror)
endif()

# Implicit conversions that may change a value (int64 -> int, double -> float, int -> uint8),
# per target until each is clean: lucent_warn_conversions(<target>...). Sign conversions are
# left out (GCC's -Wconversion omits them in C++, clang's includes them): every one GCC reports
# here is a small int index into std::array, none a lost value.
add_library(lucent_conversion_warnings INTERFACE)
target_compile_options(lucent_conversion_warnings INTERFACE -Wconversion -Wno-sign-conversion)
function(lucent_warn_conversions)
  foreach(target IN LISTS ARGN)
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:lucent_conversion_warnings>)
  endforeach()
endfunction()

# SIMD: the library runs on any x86-64 (and ARM). Only src/render/kernels_avx2.cpp compiles its
# kernels for AVX2+FMA (#pragma GCC target) and they run where the CPU has them. No contraction
# of a * b + c into FMAs elsewhere (explicit FMA intrinsics are unaffected): the baseline has no
# FMA, and results do not depend on where the compiler found one. Only kernels_avx2.cpp
# contracts (CMakeLists.txt). LUCENT_NATIVE tunes further.
add_library(lucent_simd INTERFACE)
target_compile_options(lucent_simd INTERFACE -ffp-contract=off)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 gives a false -Wrestrict in std::string's inlined copies (a known regression) that the
  # baseline instruction set brings out in src/io (dicom_validate.cpp, nrrd_writer.cpp).
  target_compile_options(lucent_simd INTERFACE -Wno-restrict)
endif()
if(LUCENT_NATIVE)
  target_compile_options(lucent_simd INTERFACE -march=native)
endif()
