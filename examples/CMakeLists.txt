# Lucent's examples, built as an outside project would build them: against an installed Lucent.
#   cmake --install build/release --prefix /tmp/lucent
#   cmake -S examples -B /tmp/examples -DCMAKE_PREFIX_PATH=/tmp/lucent && cmake --build /tmp/examples
cmake_minimum_required(VERSION 3.25)
project(lucent_examples LANGUAGES CXX)

find_package(Lucent 0.1 CONFIG REQUIRED)

foreach(example IN ITEMS open_info render_png mpr_slice isosurface_stl)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE lucent::lucent)
endforeach()
