#!/usr/bin/env bash
# Scenes: renders every scene into a gallery folder with build/phongcl; --docs also refreshes
# the small PNGs under docs/gallery/ that the README shows.
#
#   scripts/render-gallery.sh [--docs] [OUT]     (OUT defaults to gallery/ in the repository)
#
# OUT/lecture/NAME.png      each scenes/lecture/NAME.json, per-pixel Phong (the kernels)
# OUT/meshes/NAME_phong.png, NAME_gouraud.png, NAME_phong_vs_gouraud.png (the two side by side)
#                           for the teapot (whole and without its lid), bunny, spot and fandisk scenes
# OUT/many_lights.png, OUT/default.png
#
# The side-by-side pictures and the docs/ copies are made with oiiotool (Debian's
# openimageio-tools). PHONGCL=path overrides the program.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
phongcl=${PHONGCL:-$root/build/phongcl}
docs=0
out=$root/gallery
for arg in "$@"; do
    case $arg in
        --docs) docs=1 ;;
        -h|--help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
        -*) echo "render-gallery.sh: unknown option $arg (try --help)" >&2; exit 2 ;;
        *) out=$arg ;;
    esac
done
if [[ ! -x $phongcl ]]; then
    echo "render-gallery.sh: $phongcl not found; build first: cmake -S . -B build && cmake --build build -j2" >&2
    exit 2
fi
if ! command -v oiiotool >/dev/null; then
    echo "render-gallery.sh: oiiotool not found (Debian package openimageio-tools)" >&2
    exit 2
fi

meshes=(teapot teapot_open bunny spot fandisk)
mkdir -p "$out/lecture" "$out/meshes"

render() {  # render SCENE OUT [METHOD]; phongcl names each file it writes
    "$phongcl" render "$1" -o "$2" --method "${3:-phong}"
}

echo "lecture rows:"
for scene in "$root"/scenes/lecture/*.json; do
    render "$scene" "$out/lecture/$(basename "$scene" .json).png"
done

echo "meshes, Phong and Gouraud:"
for name in "${meshes[@]}"; do
    render "$root/scenes/$name.json" "$out/meshes/${name}_phong.png" phong
    render "$root/scenes/$name.json" "$out/meshes/${name}_gouraud.png" gouraud
    oiiotool "$out/meshes/${name}_phong.png" "$out/meshes/${name}_gouraud.png" --mosaic 2x1 \
        -o "$out/meshes/${name}_phong_vs_gouraud.png"
done

echo "many lights and the default scene:"
render "$root/scenes/many_lights.json" "$out/many_lights.png"
render "$root/scenes/default.json" "$out/default.png"

if (( docs )); then
    # Small copies for the README: the lecture rows as rendered (625 pixels wide, the size their
    # tables' pixel coordinates refer to), the rest halved.
    dest=$root/docs/gallery
    mkdir -p "$dest"
    cp "$out"/lecture/*.png "$dest/"
    for name in "${meshes[@]}"; do
        oiiotool "$out/meshes/${name}_phong_vs_gouraud.png" --resize 50% -o "$dest/${name}_phong_vs_gouraud.png"
    done
    oiiotool "$out/many_lights.png" --resize 75% -o "$dest/many_lights.png"
    oiiotool "$out/default.png" --resize 50% -o "$dest/default.png"
    pictures=("$dest"/*.png)
    echo "docs/gallery: $(du -ch "${pictures[@]}" | tail -1 | cut -f1) in ${#pictures[@]} files"
fi
echo "gallery: $out"
