# LUCENT_SANITIZE: ASan + UBSan for every target of this build.
if(LUCENT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# LUCENT_FUZZ (clang): instrument every library for coverage so libFuzzer sees inside the
# readers; only the fuzz targets link the libFuzzer main (tests/fuzz/CMakeLists.txt).
if(LUCENT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
