#!/usr/bin/env python3
"""Writes a G-buffer for `phongcl shade`: a unit sphere 4 units in front of an orthographic
camera, its left half made of the scene's material "red", its right half of "blue"."""
import sys

import numpy as np
import OpenImageIO as oiio

width = height = 64
# Eye space: the camera at the origin looking down -z; the view spans [-1.5, 1.5] both ways.
x = -1.5 + 3.0 * (np.arange(width) + 0.5) / width
y = 1.5 - 3.0 * (np.arange(height) + 0.5) / height  # row 0 is the top
X, Y = np.meshgrid(x, y)
inside = X * X + Y * Y < 1.0
dz = np.sqrt(np.where(inside, 1.0 - X * X - Y * Y, 0.0))
Z = -4.0 + dz
channels = {
    "P.X": X, "P.Y": Y, "P.Z": Z,
    "N.X": X, "N.Y": Y, "N.Z": dz,                 # need not be unit length
    "material": np.where(X < 0.0, 0.0, 1.0),       # indices into phongcl:materials
    "mask": inside.astype(float),                  # 0: background, the rest is ignored
}
spec = oiio.ImageSpec(width, height, len(channels), "float")  # float: whole-number materials
spec.channelnames = tuple(channels)
spec.attribute("phongcl:materials", "string[2]", ("red", "blue"))
near, far = 1.0, 10.0
identity = (1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)
ortho = (2 / 3, 0, 0, 0, 0, 2 / 3, 0, 0, 0, 0, -2 / (far - near), 0,  # glOrtho, column by column
         0, 0, -(far + near) / (far - near), 1)
spec.attribute("phongcl:view_from_world", "matrix", identity)
spec.attribute("phongcl:clip_from_view", "matrix", ortho)
spec.attribute("phongcl:near", near)
spec.attribute("phongcl:far", far)
out = oiio.ImageOutput.create(sys.argv[1])
out.open(sys.argv[1], spec)
out.write_image(np.dstack(list(channels.values())).astype(np.float32))
out.close()
