#!/usr/bin/env bash
# The installed package as an outside project uses it (issue 17): `cmake --install` into a
# temporary prefix, examples/ configured with find_package(Lucent) and built against it, one
# example built again with pkg-config only, and each run on a phantom. The oracle for the
# programs is the `lucent` CLI of the same build: the same render and isosurface, byte for byte.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER
set -euo pipefail
build=$1 source=$2 cxx=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >/dev/null
for f in include/lucent/lucent.h include/lucent/core/version.h bin/lucent; do
  [ -e "$prefix/$f" ] || { echo "consumer_test: $f was not installed"; exit 1; }
done
if find "$prefix/include" -name file_util.h -o -name lookup_table.h | grep -q .; then
  echo "consumer_test: internal headers were installed"; exit 1
fi

cmake -S "$source/examples" -B "$work/examples" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/examples" -j2 >/dev/null

pc_dir=$(dirname "$(find "$prefix" -name lucent.pc)")
PKG_CONFIG_PATH=$pc_dir "$cxx" -std=c++20 -O1 "$source/examples/open_info.cpp" -o "$work/open_info_pc" \
  $(PKG_CONFIG_PATH=$pc_dir pkg-config --static --cflags --libs lucent)

lucent=$prefix/bin/lucent
"$lucent" phantom --dims 64,72,60 --spacing 1.5,1.5,2 "$work/p.nii" >/dev/null
cd "$work"

for info in examples/open_info open_info_pc; do
  out=$("./$info" p.nii)
  grep -q "^dims 64 x 72 x 60, int16$" <<<"$out" || { echo "consumer_test: $info: $out"; exit 1; }
  grep -q "^spacing 1.5 x 1.5 x 2 mm$" <<<"$out" || { echo "consumer_test: $info: $out"; exit 1; }
done

examples/render_png p.nii example.png ct-bone >/dev/null
"$lucent" render p.nii --preset ct-bone -o cli.png >/dev/null
cmp example.png cli.png || { echo "consumer_test: render_png differs from lucent render"; exit 1; }

examples/mpr_slice p.nii slice.png coronal >/dev/null
[ "$(head -c 8 slice.png | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
  { echo "consumer_test: mpr_slice wrote no PNG"; exit 1; }

examples/isosurface_stl p.nii 300 example.stl >/dev/null
"$lucent" surface p.nii --iso 300 -o cli.stl >/dev/null
cmp example.stl cli.stl || { echo "consumer_test: isosurface_stl differs from lucent surface"; exit 1; }

# Bad input gets the library's one-line error and the CLI's exit code for it (2: bad file).
set +e
examples/open_info missing.nii 2>err.txt
code=$?
set -e
[ "$code" -eq 2 ] && grep -q missing.nii err.txt ||
  { echo "consumer_test: open_info on a missing file exited $code: $(cat err.txt)"; exit 1; }
# The Python module, when it was built, imports from the prefix alone.
site=$prefix/lib/python3/dist-packages
if [ -d "$site/lucent" ]; then
  PYTHONPATH=$site /usr/bin/python3 -c "import lucent, numpy
v = lucent.open('p.nii'); assert v.dims == (64, 72, 60), v.dims
assert lucent.render(v, size=(32, 16)).shape == (16, 32, 4)" ||
    { echo "consumer_test: the installed Python module does not work"; exit 1; }
fi
echo "consumer_test: installed to a temporary prefix; examples built with find_package and pkg-config; outputs match the CLI"
