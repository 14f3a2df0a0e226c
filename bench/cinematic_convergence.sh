#!/usr/bin/env bash
# How fast `lucent render --mode cinematic` converges: PSNR of 1, 4, 16, 64 and 256 samples per
# pixel against a high-spp reference of the same view (rendered with another seed, so that its
# noise is independent of theirs), with the seconds each render took (the path tracer's own
# time, loading excluded).
#
#   bench/cinematic_convergence.sh VOLUME PRESET [SIZE] [REFERENCE_SPP] [OUT_DIR] [-- FLAGS...]
#   e.g. bench/cinematic_convergence.sh /tmp/ct.mha ct-bone 512x512 1024
#
# The reference's own noise lowers every PSNR a little: at REFERENCE_SPP = 4 x the largest spp
# the error is about 1 dB there and under 0.3 dB at a quarter of it. LUCENT may name another
# lucent binary (default build/release/bin/lucent). The PNGs stay in OUT_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
volume=${1:?usage: bench/cinematic_convergence.sh VOLUME PRESET [SIZE] [REFERENCE_SPP] [OUT_DIR] [-- FLAGS...]}
preset=${2:?usage: bench/cinematic_convergence.sh VOLUME PRESET [SIZE] [REFERENCE_SPP] [OUT_DIR]}
size=${3:-512x512}
reference_spp=${4:-1024}
out=${5:-$(mktemp -d /tmp/cinematic_convergence.XXXXXX)}
shift $(($# < 5 ? $# : 5))
[[ ${1:-} == -- ]] && shift
lucent=${LUCENT:-build/release/bin/lucent}
[[ -x $lucent ]] || { echo "cinematic_convergence: $lucent is missing: build it first" >&2; exit 1; }
[[ -e $volume ]] || { echo "cinematic_convergence: $volume: no such file or folder" >&2; exit 2; }
[[ $reference_spp =~ ^[0-9]+$ && $reference_spp -ge 2 ]] ||
    { echo "cinematic_convergence: REFERENCE_SPP must be a whole number >= 2" >&2; exit 1; }
{ mkdir -p "$out" 2> /dev/null && [[ -d $out && -w $out ]]; } ||
    { echo "cinematic_convergence: $out: cannot make or write to this folder" >&2; exit 2; }

# Renders with N spp to $out/spp_N.png and prints the path tracer's seconds.
render() {
    local spp=$1 log
    shift
    log=$("$lucent" render "$volume" --preset "$preset" --mode cinematic --size "$size" \
        --spp "$spp" "$@" -o "$out/spp_$spp.png" 2>&1 > /dev/null) ||
        { echo "$log" >&2; exit 2; }
    sed -n 's/^cinematic: .* bounces, \([0-9.]*\) s.*/\1/p' <<< "$log"
}

shift_flags=("$@")
echo "volume $volume, preset $preset, $size, reference $reference_spp spp, images in $out"
reference_seconds=$(render "$reference_spp" --seed 7919 "${shift_flags[@]}")
echo "reference: ${reference_seconds} s"
printf '%6s %10s %10s\n' spp seconds psnr_dB
for spp in 1 4 16 64 256; do
    ((spp < reference_spp)) || continue
    seconds=$(render "$spp" "${shift_flags[@]}")
    psnr=$(python3 bench/png_psnr.py "$out/spp_$spp.png" "$out/spp_$reference_spp.png")
    printf '%6d %10s %10s\n' "$spp" "$seconds" "$psnr"
done
