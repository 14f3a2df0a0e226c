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
    target_link_libraries(${target} PRIVATE lucent_conversion_warnings)
  endforeach()
endfunction()

# SIMD: AVX2+FMA is the baseline of any x86-64 CPU sold since 2015; LUCENT_NATIVE tunes further.
add_library(lucent_simd INTERFACE)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  if(LUCENT_NATIVE)
    target_compile_options(lucent_simd INTERFACE -march=native)
  else()
    target_compile_options(lucent_simd INTERFACE -mavx2 -mfma -mf16c)
  endif()
endif()
