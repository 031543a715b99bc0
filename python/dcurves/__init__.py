# SPDX-License-Identifier: GPL-3.0-or-later
"""Diffusion curves: vector images whose curves carry colours on both sides
and blur; pixels come from solving a Poisson equation (Orzan et al. 2008).

    import dcurves
    doc = dcurves.load("drawing.svg")          # also bytes, and the 2008 XML
    img = doc.render(width=1024)               # float32 (H, W, 3), sRGB-encoded
    doc2 = dcurves.vectorize(photo)            # (H, W, 3|4) uint8 or float
    doc2.save("photo.svg", preview=True)
    for c in doc.curves: c.id, c.points, c.left, c.right, c.blur
    dcurves.write_image(img, "x.png")
    import dcurves.dask                        # tiles, photo folders, frames on Dask

See docs/PYTHON.md in the dcurves sources.
"""

from ._errors import (ArgumentError, Error, ErrorCode, InternalError, InvalidError, IoError,
                      LimitError, OutOfMemoryError, ParseError, ReadWarning, UnsupportedError)
from ._dcurves import (Animation, Curve, CurveList, Document, Plan, Renderer, __version__, load,
                       load_animation, read_image, tile_rect, vectorize, write_image)

__all__ = [
    "Animation", "ArgumentError", "Curve", "CurveList", "Document", "Error", "ErrorCode",
    "InternalError", "InvalidError", "IoError", "LimitError", "OutOfMemoryError", "ParseError",
    "Plan", "ReadWarning", "Renderer", "UnsupportedError", "load", "load_animation", "read_image",
    "tile_rect", "vectorize", "write_image",
]
