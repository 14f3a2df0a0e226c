# Compiler flags live only in these INTERFACE targets.
add_library(lucent_warnings INTERFACE)
target_compile_options(lucent_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(LUCENT_WERROR)
  target_compile_options(lucent_warnings INTERFACE -Werror)
endif()

# SIMD: AVX2+FMA is the baseline of any x86-64 CPU sold since 2015; LUCENT_NATIVE tunes further.
add_library(lucent_simd INTERFACE)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  if(LUCENT_NATIVE)
    target_compile_options(lucent_simd INTERFACE -march=native)
  else()
    target_compile_options(lucent_simd INTERFACE -mavx2 -mfma -mf16c)
  endif()
endif()
