#!/usr/bin/env python3
# Scenes: writes the lecture's rows (scenes/lecture/*.json) and the many-light scene
# (scenes/many_lights.json). This script is their single source: edit it, run it, commit both.
#
#     scripts/make_lecture_scenes.py            # from the repository root
#
# The layout every row shares, and why: five unit spheres at x = -5, -2.5, 0, 2.5, 5 under an
# orthographic camera looking down -z, 0.02 world units per pixel (625 x 125 pixels for
# [-6.25, 6.25] x [-1.25, 1.25]). Pixel (i, j) has its center at x = -6.25 + 0.02 (i + 1/2),
# so each sphere's center lands on the center of pixel column 62 + 125 k, row 62 (row 0 at the
# top). Every sphere has a segment count divisible by 4: the UV sphere then has a vertex at
# (0, 0, 1), its point nearest the camera, and that vertex projects exactly onto the center
# pixel, where the interpolated normal is the vertex's own exact normal (0, 0, 1). The hand
# computations in tests/test_lecture_scenes.cpp rely on that: N = V = (0, 0, 1) there, with no
# tessellation error at all, whatever the shininess (the q = 500 highlight included).
import json
import math
import re
import os

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
LECTURE = os.path.join(ROOT, "scenes", "lecture")

XS = [-5, -2.5, 0, 2.5, 5]
SEGMENTS = 64  # divisible by 4 (see above); 64 keeps the 50-pixel silhouettes within 0.2 px
BLACK = [0, 0, 0]

# The key light of the diffuse and ambient rows: directional, from the upper left and in front.
# At a sphere's center pixel N = (0, 0, 1), so N.L = 2 / sqrt(6).
KEY = [-1, 1, 2, 0]


def camera(near=1, far=20, eye_z=10, half_height=1.25):
    return {"eye": [0, 0, eye_z], "target": [0, 0, eye_z - 10], "up": [0, 1, 0], "near": near, "far": far,
            "ortho": [-6.25, 6.25, -half_height, half_height]}


def image(height=125):
    return {"width": 625, "height": height, "background": BLACK}


def sphere(x, material, y=0, z=0, rotate=None, color=None):
    transform = {"translate": [x, y, z]}
    if rotate:
        transform["rotate"] = rotate
    obj = {"mesh": "sphere", "material": material, "transform": transform, "tessellation": SEGMENTS}
    if color is not None:
        obj["color"] = color
    return obj


def gray(k):
    return [k, k, k]


def matte(kd, ka=0):
    return {"ambient": gray(ka), "diffuse": gray(kd)}


def dump(path, scene):
    # Indented, with each short list of numbers (a color, a vector) kept on one line.
    text = json.dumps(scene, indent=2)
    text = re.sub(r"\[\s+([-0-9.e,\s]+?)\s+\]", lambda m: "[" + ", ".join(m.group(1).split()).replace(",,", ",") + "]", text)
    with open(path, "w") as f:
        f.write(text + "\n")


def no_ambient():
    return {"ambient": BLACK}


def write_lecture():
    os.makedirs(LECTURE, exist_ok=True)

    # 1. Diffuse: kd = 0.4 .. 1 under Ip = 1, nothing else.
    kds = [0.4, 0.55, 0.7, 0.85, 1.0]
    dump(os.path.join(LECTURE, "01_diffuse.json"), {
        "image": image(), "camera": camera(), "lightModel": no_ambient(),
        "materials": {f"kd_{k}": matte(k) for k in kds},
        "lights": [{"position": KEY, "specular": BLACK}],
        "objects": [sphere(x, f"kd_{k}") for x, k in zip(XS, kds)]})

    # 2. Specular: one sphere per shininess q, white ks, Ia = Ip = 1, ka = 0.1, kd = 0.45, ks = 0.5.
    # The highlight's peak (R = V) is where N bisects L and V = (0, 0, 1). Choosing that normal as
    # N_peak = (-0.48, 0.36, 0.8) puts it 24 pixels left of and 18 pixels above the center pixel
    # (0.48 / 0.02 and 0.36 / 0.02), and gives L = 2 (N.V) N - V = (-0.768, 0.576, 0.28), a unit
    # vector, with N.L = N.V = 0.8 there. Each sphere is turned (about x, then y) so its vertex
    # (0, 0, 1) moves to N_peak: the peak pixel sits on a vertex, as the center pixel does in the
    # other rows, so its normal is exact and (R.V)^q = 1 for every q, 500 included.
    n_peak = (-0.48, 0.36, 0.8)
    light_peak = [2 * n_peak[2] * n_peak[0], 2 * n_peak[2] * n_peak[1], 2 * n_peak[2] * n_peak[2] - 1, 0]
    light_peak = [round(c, 12) for c in light_peak]
    # Rx(a) takes (0,0,1) to (0, -sin a, cos a); Ry(b) then to (cos a sin b, -sin a, cos a cos b).
    turn_x = math.degrees(math.asin(-n_peak[1]))
    turn_y = math.degrees(math.atan2(n_peak[0], n_peak[2]))
    turn = [turn_x, turn_y, 0]
    qs = [1, 8, 32, 128, 500]
    dump(os.path.join(LECTURE, "02_specular.json"), {
        "image": image(), "camera": camera(), "lightModel": {"ambient": gray(1)},
        "materials": {f"q_{q}": {"ambient": gray(0.1), "diffuse": gray(0.45), "specular": gray(0.5), "shininess": q}
                      for q in qs},
        "lights": [{"position": light_peak}],
        "objects": [sphere(x, f"q_{q}", rotate=turn) for x, q in zip(XS, qs)]})

    # "What color is the specular highlight?" Under a white light, the light's: a red matte sphere
    # and, beside it, the same red with white ks; then green, blue and yellow plastics. The
    # highlight adds Is ks (R.V)^q, the same to every channel, so the peak (ks = 1, R.V = 1)
    # saturates to white whatever the diffuse color.
    plastic = {"specular": gray(1), "shininess": 32}
    dump(os.path.join(LECTURE, "02_specular_color.json"), {
        "image": image(), "camera": camera(), "lightModel": no_ambient(),
        "materials": {
            "red_matte": {"ambient": BLACK, "diffuse": [0.7, 0.08, 0.06]},
            "red_plastic": {"ambient": BLACK, "diffuse": [0.7, 0.08, 0.06], **plastic},
            "green_plastic": {"ambient": BLACK, "diffuse": [0.1, 0.6, 0.15], **plastic},
            "blue_plastic": {"ambient": BLACK, "diffuse": [0.1, 0.2, 0.75], **plastic},
            "yellow_plastic": {"ambient": BLACK, "diffuse": [0.75, 0.6, 0.05], **plastic}},
        "lights": [{"position": light_peak}],
        "objects": [sphere(x, m, rotate=turn) for x, m in
                    zip(XS, ["red_matte", "red_plastic", "green_plastic", "blue_plastic", "yellow_plastic"])]})

    # 3. Light attenuation: three rows, one per (kc, kl, kq); sphere k of a row is lit by its own
    # light at distance d_k straight in front of its nearest point (N.L = 1 at the center pixel),
    # A = 1, ka = 0.1, kd = 0.9. Each light is a spot with exponent 0 (spot factor 1 inside the
    # cone) whose cutoff is 1 degree wider than the cone that grazes its own sphere, asin(1 / (1 + d)):
    # it lights all of its sphere that it could reach and none of the neighbours, which start at
    # least 3.5 degrees further out.
    ds = [1, 1.375, 1.75, 2.125, 2.5]
    coefficients = [(0, 0, 1), (0.25, 0.25, 0.5), (0, 1, 0)]
    lights, objects = [], []
    for row, (kc, kl, kq) in enumerate(coefficients):
        y = 2.5 * (1 - row)
        for x, d in zip(XS, ds):
            objects.append(sphere(x, "matte", y=y))
            cutoff = round(math.degrees(math.asin(1 / (1 + d))) + 1, 3)
            lights.append({"position": [x, y, 1 + d, 1], "specular": BLACK, "spotDirection": [0, 0, -1],
                           "spotCutoff": cutoff, "constantAttenuation": kc, "linearAttenuation": kl,
                           "quadraticAttenuation": kq})
    dump(os.path.join(LECTURE, "03_attenuation.json"), {
        "image": image(375), "camera": camera(half_height=3.75), "lightModel": {"ambient": gray(1)},
        "materials": {"matte": matte(0.9, ka=0.1)},
        "lights": lights, "objects": objects})

    # 4. Atmospheric attenuation (depth cueing): sphere k's nearest point at z0 = 1, 0.77, 0.55,
    # 0.32, 0.09, where z0 = (far - depth) / (far - near) is 1 at the near plane and 0 at the far.
    # near = 1 and far = 21 put the nearest points at eye depth 21 - 20 z0 = 1, 5.6, 10, 14.6,
    # 19.2; the farthest sphere's silhouette, 1 deeper, stays before the far plane. With the eye at
    # z = 10 the nearest point is at world z = 10 - depth and the center at one less. The light is
    # directional along the view axis, so its distance is the same for all. Ip = 1, kd = 0.9,
    # zf = 1, zb = 0, sf = 1, sb = 0.1, black atmosphere.
    z0s = [1, 0.77, 0.55, 0.32, 0.09]
    near, far = 1, 21
    centers_z = [round(10 - (far - (far - near) * z0) - 1, 12) for z0 in z0s]
    dump(os.path.join(LECTURE, "04_depth_cue.json"), {
        "image": image(), "camera": camera(near=near, far=far), "lightModel": no_ambient(),
        "depthCue": {"zf": 1, "zb": 0, "sf": 1, "sb": 0.1, "color": BLACK},
        "materials": {"matte": matte(0.9)},
        "lights": [{"position": [0, 0, 1, 0], "specular": BLACK}],
        "objects": [sphere(x, "matte", z=z) for x, z in zip(XS, centers_z)]})

    # 5. Ambient: Ia = Ip = 1 and kd = 0.4, with ka = 0 .. 0.6; then the ambient term alone (the
    # light's diffuse off): flat disks of ka.
    kas = [0, 0.15, 0.3, 0.45, 0.6]
    ambient_materials = {f"ka_{k}": {"ambient": gray(k), "diffuse": gray(0.4)} for k in kas}
    dump(os.path.join(LECTURE, "05_ambient.json"), {
        "image": image(), "camera": camera(), "lightModel": {"ambient": gray(1)},
        "materials": ambient_materials,
        "lights": [{"position": KEY, "specular": BLACK}],
        "objects": [sphere(x, f"ka_{k}") for x, k in zip(XS, kas)]})
    dump(os.path.join(LECTURE, "05_ambient_only.json"), {
        "image": image(), "camera": camera(), "lightModel": {"ambient": gray(1)},
        "materials": ambient_materials,
        "lights": [{"position": KEY, "diffuse": BLACK, "specular": BLACK}],
        "objects": [sphere(x, f"ka_{k}") for x, k in zip(XS, kas)]})

    # 6. Several lights whose sum saturates: two white lights (0.6, from the front and from above:
    # N.L = 1 and 0.8 at a center) and a red one (0.8, from the left: N.L = 0.8). Per channel at a
    # center, R = kd_r (0.6 + 0.6 * 0.8 + 0.8 * 0.8) and G = kd_g (0.6 + 0.6 * 0.8): the red light
    # pushes red past 1 while green and blue keep what the white lights give them.
    dump(os.path.join(LECTURE, "06_saturation.json"), {
        "image": image(), "camera": camera(), "lightModel": no_ambient(),
        "materials": {"gray_0.5": matte(0.5), "gray_0.75": matte(0.75), "white": matte(1.0),
                      "cyan": {"ambient": BLACK, "diffuse": [0, 0.9, 0.9]},
                      "orange": {"ambient": BLACK, "diffuse": [1, 0.6, 0.2]}},
        "lights": [{"position": [0, 0, 1, 0], "diffuse": gray(0.6), "specular": BLACK},
                   {"position": [0, 0.6, 0.8, 0], "diffuse": gray(0.6), "specular": BLACK},
                   {"position": [-0.6, 0, 0.8, 0], "diffuse": [0.8, 0, 0], "specular": BLACK}],
        "objects": [sphere(x, m) for x, m in zip(XS, ["gray_0.5", "gray_0.75", "white", "cyan", "orange"])]})

    # 7. Spotlights over a wall (the plane turned to face the camera: Rx(90) takes +y to +z),
    # kd = 0.9. Spot k hangs 2 units in front of the wall over a sphere's center column, pointing
    # straight at it. A wall point r units from the foot has cos(theta) = 2 / sqrt(r^2 + 4) for
    # both N.L and the spot's -L.S, so it gets kd cos(theta)^(1 + exponent) inside the cone and 0
    # outside. Cutoffs 10, 20, 30 with exponent 0 (hard edges), then 30 with exponents 8 and 64
    # (soft); the widest cone's footprint, 2 tan(30) = 1.15, stays clear of the next spot's.
    spots = [(10, 0), (20, 0), (30, 0), (30, 8), (30, 64)]
    wall = {"mesh": "plane", "material": "wall", "transform": {"rotate": [90, 0, 0], "scale": [6.25, 1, 1.25]}}
    dump(os.path.join(LECTURE, "07_spotlights.json"), {
        "image": image(), "camera": camera(), "lightModel": no_ambient(),
        "materials": {"wall": matte(0.9)},
        "lights": [{"position": [x, 0, 2, 1], "specular": BLACK, "spotDirection": [0, 0, -1],
                    "spotCutoff": c, "spotExponent": e} for x, (c, e) in zip(XS, spots)],
        "objects": [wall]})

    # Directional against positional light: the same five spheres under a directional light along
    # the view axis (w = 0: N.L = 1 at every center) and under a point light at (0, 0, 3) (w = 1:
    # at the center (x, 0, 1), L = (-x, 0, 2) / sqrt(x^2 + 4), so N.L = 2 / sqrt(x^2 + 4)).
    for name, position in [("07_directional.json", [0, 0, 1, 0]), ("07_positional.json", [0, 0, 3, 1])]:
        dump(os.path.join(LECTURE, name), {
            "image": image(), "camera": camera(), "lightModel": no_ambient(),
            "materials": {"matte": matte(0.9)},
            "lights": [{"position": position, "specular": BLACK}],
            "objects": [sphere(x, "matte") for x in XS]})

    # 8. Color material: five spheres share one material and differ only in their color, which
    # replaces ka and kd (glColorMaterial's GL_AMBIENT_AND_DIFFUSE). A = 0.1, the key light's
    # diffuse 0.8 and specular 1, ks = 0.3, q = 16. Each shaded value is color * D + S, with D and S
    # the same for every sphere; the white (1, 1, 1) and black (0, 0, 0) spheres give D + S and S.
    colors = [[1, 1, 1], [0.9, 0.15, 0.1], [0.2, 0.7, 0.25], [0.15, 0.3, 0.9], [0, 0, 0]]
    dump(os.path.join(LECTURE, "08_color_material.json"), {
        "image": image(), "camera": camera(), "lightModel": {"ambient": gray(0.1)},
        "materials": {"plastic": {"specular": gray(0.3), "shininess": 16}},
        "lights": [{"position": KEY, "diffuse": gray(0.8)}],
        "objects": [sphere(x, "plastic", color=c) for x, c in zip(XS, colors)]})

    # 9. No shadows: a sphere above a floor, lit straight from above by a directional light. The
    # model is local, so every floor point, the one under the sphere too, gets the same
    # A ka + Id kd (N.L = 1): 0.15 * 0.6 + 0.6.
    dump(os.path.join(LECTURE, "09_no_shadows.json"), {
        "image": {"width": 400, "height": 260, "background": BLACK},
        "camera": {"eye": [0, 3.6, 7], "target": [0, 0.7, 0], "up": [0, 1, 0], "fovy": 36, "near": 1, "far": 30},
        "lightModel": {"ambient": gray(0.15)},
        "materials": {"floor": matte(0.6, ka=0.6),
                      "ball": {"ambient": [0.8, 0.2, 0.15], "diffuse": [0.8, 0.2, 0.15], "specular": gray(0.4),
                               "shininess": 24}},
        "lights": [{"position": [0, 1, 0, 0]}],
        "objects": [{"mesh": "plane", "material": "floor", "transform": {"scale": [4, 1, 4]}},
                    {"mesh": "sphere", "material": "ball", "transform": {"translate": [0, 1.6, 0]}}]})


def write_many_lights():
    # Hundreds of small colored point lights over a field of spheres: lights on a 0.4 grid at
    # about the spheres' mid-height, leaving out those that would sit inside a sphere, their hues
    # going round the color wheel; each falls off as 1 / (0.4 + 10 d^2), so it makes a small pool
    # of its own color on the floor and a colored highlight on the spheres beside it.
    sphere_centers = [(-3.6 + 1.2 * i, -3.6 + 1.2 * j) for j in range(7) for i in range(7)]
    lights = []
    steps = 23
    for j in range(steps):
        for i in range(steps):
            x, z = -4.4 + 0.4 * i, -4.4 + 0.4 * j
            if any(math.hypot(x - cx, z - cz) < 0.55 for cx, cz in sphere_centers):
                continue
            r, g, b = hue_to_rgb(((i * 5 + j * 3) % 12) / 12)
            lights.append({"position": [round(x, 6), 0.45, round(z, 6), 1], "diffuse": [r, g, b],
                           "specular": [r, g, b], "constantAttenuation": 0.4, "quadraticAttenuation": 10})
    objects = [{"mesh": "plane", "material": "floor", "transform": {"scale": [5, 1, 5]}}]
    for cx, cz in sphere_centers:
        objects.append({"mesh": "sphere", "material": "pearl",
                        "transform": {"translate": [round(cx, 6), 0.4, round(cz, 6)], "scale": gray(0.4)}})
    dump(os.path.join(ROOT, "scenes", "many_lights.json"), {
        "image": {"width": 640, "height": 400, "background": [0.02, 0.02, 0.03]},
        "camera": {"eye": [0, 6.5, 8], "target": [0, 0, 0.4], "up": [0, 1, 0], "fovy": 40, "near": 1, "far": 40},
        "lightModel": {"ambient": gray(0.05), "localViewer": True},
        "materials": {"floor": {"ambient": gray(0.3), "diffuse": gray(0.45), "specular": gray(0.2), "shininess": 16},
                      "pearl": {"ambient": gray(0.4), "diffuse": gray(0.6), "specular": gray(0.8), "shininess": 48}},
        "lights": lights, "objects": objects})


def hue_to_rgb(hue):
    # A fully saturated color of this hue (0..1 around the wheel), brightest channel 1.
    sector = hue * 6
    k = int(sector) % 6
    f = sector - int(sector)
    rising, falling = round(f, 4), round(1 - f, 4)
    return [[1, rising, 0], [falling, 1, 0], [0, 1, rising], [0, falling, 1], [rising, 0, 1], [1, 0, falling]][k]


if __name__ == "__main__":
    write_lecture()
    write_many_lights()
