#!/usr/bin/env bash
# The Debian package (issue 17): `cpack -G DEB` in the build folder makes one .deb whose control
# data names its dependencies and whose files are the installed tree under /usr. The package is
# unpacked (not installed) into a temporary folder and its `lucent` runs from there.
# Usage: deb_test.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work" >/dev/null)
deb=$(find "$work" -maxdepth 1 -name 'lucent_*.deb')
[ -n "$deb" ] || { echo "deb_test: cpack made no lucent_*.deb"; exit 1; }
depends=$(dpkg-deb -f "$deb" Depends)
for need in libgdcm python3-numpy libpng16 libQt6Widgets6 libdeflate; do
  grep -qi "$need" <<<"$depends" || { echo "deb_test: Depends lacks $need: $depends"; exit 1; }
done
dpkg-deb -x "$deb" "$work/root"
for f in usr/bin/lucent usr/bin/lucent-view usr/include/lucent/lucent.h \
         usr/lib/python3/dist-packages/lucent/__init__.py; do
  [ -e "$work/root/$f" ] || { echo "deb_test: $f is not in the package"; exit 1; }
done
find "$work/root" -name LucentConfig.cmake | grep -q . || { echo "deb_test: no LucentConfig.cmake"; exit 1; }
"$work/root/usr/bin/lucent" --version | grep -q "$(dpkg-deb -f "$deb" Version)" ||
  { echo "deb_test: lucent --version does not match the package version"; exit 1; }
echo "deb_test: $(basename "$deb"), Depends: $depends"
