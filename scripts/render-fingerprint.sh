#!/usr/bin/env bash
# Refactoring check: renders every committed scene with every method and kernel variant into
# OUT, as float EXR (the clamped colour and, per pixel, with --hdr the sum before the clamp) and PNG, so
# that two trees can be compared bit for bit:
#
#   scripts/render-fingerprint.sh OUT [EXTRA phongcl render OPTIONS...]
#   scripts/render-fingerprint.sh --compare BEFORE AFTER
#
# --compare holds every PNG and EXR pixel for pixel (idiff with a zero threshold: EXR headers
# carry the time they were written, and a PNG's bytes depend on its encoder's settings, as
# zlib's level) and exits 1 on any difference. PNGs are RGB; a baseline made when they still
# stored an alpha of 1 differs in every PNG (idiff counts the fourth channel): make it again.
#
# Lecture scenes at their own size; mesh scenes at 320x240 to keep it under a few minutes.
# PHONGCL=path overrides the program.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
phongcl=${PHONGCL:-$root/build/phongcl}
if (($# < 1)); then sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 2; fi
if [[ $1 == --compare ]]; then
    before=$2 after=$3 differing=0 compared=0
    for a in "$before"/*; do
        name=$(basename "$a") b=$after/$name
        compared=$((compared + 1))
        if [[ ! -f $b ]]; then echo "missing: $name"; differing=$((differing + 1)); continue; fi
        case $name in
            *.exr | *.png) idiff -q -a -fail 0 -warn 0 "$a" "$b" >/dev/null 2>&1 || { echo "differs: $name"; differing=$((differing + 1)); } ;;
            *) cmp -s "$a" "$b" || { echo "differs: $name"; differing=$((differing + 1)); } ;;
        esac
    done
    echo "render-fingerprint: $compared files compared, $differing differ"
    ((differing == 0))
    exit
fi
out=$1
shift
mkdir -p "$out"

kernels=(exact fast-math power-table power-exp2-log2 power-schlick half-gbuffer per-pixel)
render() {  # render SCENE NAME [options...]; --hdr only per pixel (gouraud and flat have no sum before the clamp)
    local scene=$1 name=$2
    shift 2
    "$phongcl" render "$scene" -o "$out/$name.exr" "$@" "${extra[@]}" >/dev/null
    "$phongcl" render "$scene" -o "$out/$name.png" "$@" "${extra[@]}" >/dev/null
    if [[ " $* " != *" --method "* ]]; then
        "$phongcl" render "$scene" -o "$out/$name.hdr.exr" --hdr "$@" "${extra[@]}" >/dev/null
    fi
}
extra=("$@")

for scene in "$root"/scenes/lecture/*.json "$root"/scenes/default.json "$root"/scenes/many_lights.json; do
    name=$(basename "$scene" .json)
    for k in "${kernels[@]}"; do render "$scene" "${name}_$k" --kernel "$k"; done
    render "$scene" "${name}_gouraud" --method gouraud
    render "$scene" "${name}_flat" --method flat
done
for name in teapot bunny spot fandisk; do
    scene=$root/scenes/$name.json
    for k in exact power-exp2-log2 half-gbuffer; do render "$scene" "${name}_$k" --kernel "$k" --width 320 --height 240; done
    render "$scene" "${name}_gouraud" --method gouraud --width 320 --height 240
    "$phongcl" render "$scene" -o "$out/${name}_gbuffer.png" --gbuffer "$out/${name}_gbuffer.exr" \
        --width 320 --height 240 "${extra[@]}" >/dev/null
done
echo "render-fingerprint: $(ls "$out" | wc -l) files in $out"
