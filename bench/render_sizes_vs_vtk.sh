#!/usr/bin/env bash
# How cost grows with the image size, beside bench/render_vs_vtk.sh (issue 16): VTK then Lucent,
# twice each, at 256², 512² and 1024² (half the frames at 1024²), for ct-bone and the non-preset
# bench/tf/ct-soft-tissue.json, printing wall and CPU milliseconds per frame (medians; CPU over
# all threads, the steadier figure on a shared machine) and Lucent's samples per frame.
#
#   bench/render_sizes_vs_vtk.sh VOLUME [FRAMES]     e.g. bench/render_sizes_vs_vtk.sh /tmp/ct.mha 12
#
# Needs build/bench (cmake --preset bench, with libvtk9-dev) and xvfb-run; LUCENT may name
# another lucent binary (default build/bench/bin/lucent).
set -euo pipefail
cd "$(dirname "$0")/.."
volume=${1:?usage: bench/render_sizes_vs_vtk.sh VOLUME [FRAMES]}
frames=${2:-12}
lucent=${LUCENT:-build/bench/bin/lucent}
vtk=build/bench/bin/vtk_render
for tool in "$lucent" "$vtk"; do
    [[ -x $tool ]] || { echo "render_sizes_vs_vtk: $tool is missing: build it with cmake --preset bench" >&2; exit 1; }
done
command -v xvfb-run > /dev/null || { echo "render_sizes_vs_vtk: xvfb-run is missing: apt-get install -y xvfb" >&2; exit 1; }
[[ -e $volume ]] || { echo "render_sizes_vs_vtk: $volume: no such file or folder" >&2; exit 2; }
[[ $frames =~ ^[1-9][0-9]{0,4}$ ]] || { echo "render_sizes_vs_vtk: FRAMES must be a whole number from 1 to 99999, got '$frames'" >&2; exit 1; }

# wall, CPU and samples per frame from the JSON object a benchmark prints.
fields() { python3 -c "
import json, sys
t = sys.stdin.read(); d = json.loads(t[t.index('{'):t.rindex('}') + 1])
print('%.1f %.1f %s' % (d['median_ms'], d['cpu_median_ms'], d.get('samples_per_frame', '-')))"; }
camera=$("$lucent" bench render "$volume" --frames 1 --json | python3 -c "
import json, sys
t = sys.stdin.read(); c = json.loads(t[t.index('{'):t.rindex('}') + 1])['camera']
print(','.join(str(x) for x in c['position'] + c['focal_point'] + c['view_up'] + [c['view_angle_deg']]))")
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-20s %6s %10s %10s %10s %10s %9s %12s\n' tf size vtk_ms vtk_cpu lucent_ms lucent_cpu cpu_ratio samples
for tf in src/transfer/presets/ct-bone.json bench/tf/ct-soft-tissue.json; do
    for n in 256 512 1024; do
        f=$frames
        [[ $n == 1024 ]] && f=$(((frames + 1) / 2))
        for round in 1 2; do
            read -r vm vc _ < <(xvfb-run -a "$vtk" "$volume" --tf "$tf" --size "$n" --frames "$f" \
                --camera "$camera" 2> /dev/null | fields)
            read -r lm lc ls < <("$lucent" bench render "$volume" --tf "$tf" --size "${n}x$n" \
                --frames "$f" --json | fields)
            printf '%-20s %6s %10s %10s %10s %10s %9.2f %12s\n' "$(basename "$tf" .json)" "$n" "$vm" \
                "$vc" "$lm" "$lc" "$(python3 -c "print($vc / $lc)")" "$ls"
        done
    done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
