#!/usr/bin/env bash
# Scenes: prints the 8-bit values of an image at the given pixels (column,row; row 0 at the top),
# as the README's gallery tables quote them.
#
#   scripts/pixel-values.sh IMAGE X,Y [X,Y ...]
set -euo pipefail
if (( $# < 2 )); then
    echo "usage: scripts/pixel-values.sh IMAGE X,Y [X,Y ...]" >&2
    exit 2
fi
image=$1
shift
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for point in "$@"; do
    x=${point%,*}
    y=${point#*,}
    oiiotool "$image" --cut "1x1+$x+$y" -d uint8 -o "$scratch/pixel.png"
    # --dumpdata prints "Pixel (0, 0): R G B A (r g b a)": keep the 8-bit R, G and B.
    values=$(oiiotool --dumpdata "$scratch/pixel.png" | sed -n 's/.*Pixel (0, 0): \([0-9]*\) \([0-9]*\) \([0-9]*\).*/\1 \2 \3/p')
    echo "$x,$y: $values"
done
