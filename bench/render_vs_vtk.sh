#!/usr/bin/env bash
# Rendering against VTK, as in docs/PERFORMANCE.md: for each case VTK then Lucent, twice, in one
# session (so both see the same machine load), printing the medians, their ratio, Lucent's
# samples per frame and both programs' peak memory. Besides the presets, bench/tf/ct-soft-tissue.json
# is a transfer function that is not one of them (issue 16), given to both programs as a file.
#
#   bench/render_vs_vtk.sh VOLUME [FRAMES]      e.g. bench/render_vs_vtk.sh /tmp/ct.mha 36
#
# Needs build/bench (cmake --preset bench, with libvtk9-dev) and xvfb-run; LUCENT may name
# another lucent binary (default build/bench/bin/lucent).
set -euo pipefail
cd "$(dirname "$0")/.."
volume=${1:?usage: bench/render_vs_vtk.sh VOLUME [FRAMES]}
frames=${2:-36}
lucent=${LUCENT:-build/bench/bin/lucent}
vtk=build/bench/bin/vtk_render
presets=src/transfer/presets
for tool in "$lucent" "$vtk"; do
    [[ -x $tool ]] || { echo "render_vs_vtk: $tool is missing: build it with cmake --preset bench" >&2; exit 1; }
done
command -v xvfb-run > /dev/null || { echo "render_vs_vtk: xvfb-run is missing: apt-get install -y xvfb" >&2; exit 1; }
[[ -e $volume ]] || { echo "render_vs_vtk: $volume: no such file or folder" >&2; exit 2; }
[[ $frames =~ ^[1-9][0-9]*$ ]] || { echo "render_vs_vtk: FRAMES must be a positive whole number, got '$frames'" >&2; exit 1; }

# One field of the JSON object a benchmark prints (other output around it is ignored).
field() { python3 -c "import json,sys; t=sys.stdin.read(); print(json.loads(t[t.index('{'):t.rindex('}') + 1]).get('$1', '-'))"; }

# Both programs render the same views: VTK takes the camera of Lucent's first view (Lucent fits
# the volume's corners; VTK's own ResetCamera fits its bounding sphere, from farther away).
camera=$("$lucent" bench render "$volume" --frames 1 --json | python3 -c "
import json, sys
t = sys.stdin.read(); c = json.loads(t[t.index('{'):t.rindex('}') + 1])['camera']
print(','.join(str(x) for x in c['position'] + c['focal_point'] + c['view_up'] + [c['view_angle_deg']]))")

echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "camera (position, focal point, view up, view angle): $camera"
# ratio: of the wall-clock medians; cpu_ratio: of the process CPU time per frame (all threads),
# steadier when other work shares the machine.
printf '%-14s %10s %10s %7s %10s %10s %9s %12s %9s %9s\n' case vtk_ms lucent_ms ratio vtk_cpu lucent_cpu \
    cpu_ratio samples vtk_MiB lucent_MiB
# run_case NAME TF.json MODE LUCENT_APPEARANCE...: the same transfer function file for VTK; Lucent
# takes it as a preset name or as --tf FILE.
run_case() {
    local name=$1 tf=$2 mode=$3
    shift 3
    for round in 1 2; do
        local v l
        v=$(xvfb-run -a "$vtk" "$volume" --tf "$tf" ${mode:+--mode "$mode"} --frames "$frames" \
            --camera "$camera" 2> /dev/null)
        l=$("$lucent" bench render "$volume" "$@" ${mode:+--mode "$mode"} --frames "$frames" --json)
        local vm lm vc lc
        vm=$(field median_ms <<< "$v")
        lm=$(field median_ms <<< "$l")
        vc=$(field cpu_median_ms <<< "$v")
        lc=$(field cpu_median_ms <<< "$l")
        printf '%-14s %10.1f %10.1f %7.2f %10.1f %10.1f %9.2f %12s %9.0f %9.0f\n' "$name" "$vm" "$lm" \
            "$(python3 -c "print($vm / $lm)")" "$vc" "$lc" "$(python3 -c "print($vc / $lc)")" \
            "$(field samples_per_frame <<< "$l")" "$(field peak_rss_mb <<< "$v")" "$(field peak_rss_mb <<< "$l")"
    done
}
soft=bench/tf/ct-soft-tissue.json
run_case ct-bone $presets/ct-bone.json "" --preset ct-bone
run_case ct-skin-bone $presets/ct-skin-bone.json "" --preset ct-skin-bone
run_case mip $presets/ct-mip.json mip --preset ct-mip
run_case soft-tissue $soft "" --tf $soft
run_case soft-mip $soft mip --tf $soft
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
