#!/usr/bin/env bash
# Image quality beside bench/render_vs_vtk.sh's timings ("at equal or better quality"): each
# program's default frame against its own converged one, at the benchmark's first view, 512².
# VTK: the default step (half the smallest spacing) against an eighth of it; Lucent: the default
# against `lucent render --reference` (double precision, 1/8 step, no jitter). The two programs'
# images are not compared with each other (they interpolate colours and shade differently).
#
#   bench/render_quality_vs_vtk.sh VOLUME [OUT_DIR]     e.g. bench/render_quality_vs_vtk.sh /tmp/ct.mha
#
# Needs build/bench (cmake --preset bench, with libvtk9-dev) and xvfb-run; LUCENT may name
# another lucent binary (default build/bench/bin/lucent). The PNGs stay in OUT_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
volume=${1:?usage: bench/render_quality_vs_vtk.sh VOLUME [OUT_DIR]}
out=${2:-$(mktemp -d /tmp/render_quality.XXXXXX)}
lucent=${LUCENT:-build/bench/bin/lucent}
vtk=build/bench/bin/vtk_render
presets=src/transfer/presets
for tool in "$lucent" "$vtk"; do
    [[ -x $tool ]] || { echo "render_quality_vs_vtk: $tool is missing: build it with cmake --preset bench" >&2; exit 1; }
done
command -v xvfb-run > /dev/null || { echo "render_quality_vs_vtk: xvfb-run is missing: apt-get install -y xvfb" >&2; exit 1; }
[[ -e $volume ]] || { echo "render_quality_vs_vtk: $volume: no such file or folder" >&2; exit 2; }
{ mkdir -p "$out" 2> /dev/null && [[ -d $out && -w $out ]]; } ||
    { echo "render_quality_vs_vtk: $out: cannot make or write to this folder" >&2; exit 2; }

camera=$("$lucent" bench render "$volume" --frames 1 --json | python3 -c "
import json, sys
t = sys.stdin.read(); c = json.loads(t[t.index('{'):t.rindex('}') + 1])['camera']
print(','.join(str(x) for x in c['position'] + c['focal_point'] + c['view_up'] + [c['view_angle_deg']]))")
step=$(python3 -c "
import json, sys
print(json.load(sys.stdin)['sample_distance_mm'] / 8)" <<< "$("$lucent" bench render "$volume" --frames 1 --json)")

echo "camera: $camera; VTK's fine step: $step mm; images in $out"
printf '%-14s %14s %18s\n' case vtk_vs_1/8_dB lucent_vs_ref_dB
quality_case() {
    local name=$1 tf=$2 mode=$3
    shift 3
    xvfb-run -a "$vtk" "$volume" --tf "$tf" ${mode:+--mode "$mode"} --frames 1 --camera "$camera" \
        --save "$out/$name-vtk.png" > /dev/null 2>&1
    xvfb-run -a "$vtk" "$volume" --tf "$tf" ${mode:+--mode "$mode"} --frames 1 --camera "$camera" \
        --sample-distance "$step" --save "$out/$name-vtk8.png" > /dev/null 2>&1
    # --turntable frames use the benchmark's framing: frame_000.png is its first view.
    "$lucent" render "$volume" "$@" ${mode:+--mode "$mode"} --turntable 1 -o "$out/$name-lucent" > /dev/null
    "$lucent" render "$volume" "$@" ${mode:+--mode "$mode"} --turntable 1 --reference \
        -o "$out/$name-lucent-reference" > /dev/null
    printf '%-14s %14s %18s\n' "$name" \
        "$(python3 bench/png_psnr.py "$out/$name-vtk.png" "$out/$name-vtk8.png")" \
        "$(python3 bench/png_psnr.py "$out/$name-lucent/frame_000.png" "$out/$name-lucent-reference/frame_000.png")"
}
soft=bench/tf/ct-soft-tissue.json
quality_case ct-bone $presets/ct-bone.json "" --preset ct-bone
quality_case ct-skin-bone $presets/ct-skin-bone.json "" --preset ct-skin-bone
quality_case mip $presets/ct-mip.json mip --preset ct-mip
quality_case soft-tissue $soft "" --tf $soft
quality_case soft-mip $soft mip --tf $soft
