#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves Inkscape extension, version 0.1.0
# Copyright (C) the dcurves authors
#
# This program is free software: you can redistribute it and/or modify it
# under the terms of the GNU General Public License as published by the Free
# Software Foundation, either version 3 of the License, or (at your option)
# any later version. It is distributed WITHOUT ANY WARRANTY; see the GNU
# General Public License (LICENSE in the dcurves sources) for details.
"""Inkscape effects for diffusion curves (spec/format.md), using the dcurves
Python module when it imports, else the dcurves CLI (dcurves_backend.py).

  --effect=render     "Render diffusion curves": render the document's curves
                      and put the picture into the document's preview image
                      (<image dcv:role="preview">, spec §10), replacing the
                      old one or inserting one under everything else.
  --effect=vectorize  "Vectorize bitmap to diffusion curves": each selected
                      <image> becomes a group of curves laid over it.

Inkscape runs this script as `python3 dcurves_ext.py [options] --output=OUT
IN.svg` (IN is a copy of the document; the result goes to OUT or stdout). On
any error it prints a message and exits with a non-zero status (inkex's
abort status, 251) writing nothing, so Inkscape leaves the document
unchanged.

The work is done by the dcurves Python module when `import dcurves` works,
else by the CLI: the --dcurves option (the dialog's "dcurves program" field)
if given, else the environment variable DCURVES, else `dcurves` on PATH.
$DCURVES_EXT_BACKEND=module|cli forces one (dcurves_backend.py).
"""

import base64
import copy
import os
import re
import tempfile
import urllib.parse

import inkex
from lxml import etree

from dcurves_backend import BackendError, choose

__version__ = "0.1.0"

DCV_NS = "urn:dcurves:diffusion-curves"
SVG_NS = "http://www.w3.org/2000/svg"
XLINK_NS = "http://www.w3.org/1999/xlink"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
SODIPODI_NS = "http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"

ROLE = "{%s}role" % DCV_NS
CURVE_ID = "{%s}id" % DCV_NS
XLINK_HREF = "{%s}href" % XLINK_NS
LABEL = "{%s}label" % INKSCAPE_NS
LOCKED = "{%s}insensitive" % SODIPODI_NS

# Canvas pixels per unit (spec §2.1 rule 1: CSS's 96 dpi).
UNITS = {"": 1.0, "px": 1.0, "in": 96.0, "cm": 96.0 / 2.54, "mm": 96.0 / 25.4,
         "pt": 4.0 / 3.0, "pc": 16.0}

# File name extensions for the bitmap types of data: URLs.
MIME_SUFFIX = {"image/png": ".png", "image/jpeg": ".jpg", "image/jpg": ".jpg",
               "image/tiff": ".tif", "image/bmp": ".bmp", "image/gif": ".gif",
               "image/webp": ".webp"}


# ---------------------------------------------------------------- geometry

def parse_length(text, what):
    """A length attribute ("12", "3.5mm") in px; percentages are refused."""
    match = re.fullmatch(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-z]*)\s*",
                         text or "")
    if not match or match.group(2) not in UNITS:
        raise inkex.AbortExtension(f"dcurves: unsupported {what} '{text}'")
    return float(match.group(1)) * UNITS[match.group(2)]


def fit_rect(box, width, height, par):
    """SVG's preserveAspectRatio: the map (sx, sy, tx, ty) that puts the
    rectangle box = (x, y, w, h) into a viewport of width x height at 0,0."""
    x, y, w, h = box
    words = (par or "xMidYMid meet").split()
    if words and words[0] == "defer":
        words = words[1:]
    align = words[0] if words else "xMidYMid"
    slice_ = len(words) > 1 and words[1] == "slice"
    sx, sy = width / w, height / h
    if align == "none":
        return sx, sy, -x * sx, -y * sy
    s = max(sx, sy) if slice_ else min(sx, sy)
    tx, ty = -x * s, -y * s
    if "xMid" in align:
        tx += (width - w * s) / 2
    elif "xMax" in align:
        tx += width - w * s
    if "YMid" in align:
        ty += (height - h * s) / 2
    elif "YMax" in align:
        ty += height - h * s
    return s, s, tx, ty


def canvas_of(root):
    """The canvas (spec §2): (width, height) in px and the map (sx, sy, tx,
    ty) from the root's user units to canvas pixels."""
    box = None
    if root.get("viewBox"):
        numbers = [float(v) for v in re.split(r"[\s,]+", root.get("viewBox").strip())]
        if len(numbers) != 4 or numbers[2] <= 0 or numbers[3] <= 0:
            raise inkex.AbortExtension(f"dcurves: bad viewBox '{root.get('viewBox')}'")
        box = numbers
    if root.get("width") is not None:
        width = parse_length(root.get("width"), "document width")
    elif box:
        width = box[2]
    else:
        raise inkex.AbortExtension("dcurves: the document has neither width nor viewBox")
    if root.get("height") is not None:
        height = parse_length(root.get("height"), "document height")
    elif box:
        height = box[3]
    else:
        raise inkex.AbortExtension("dcurves: the document has neither height nor viewBox")
    if box is None:
        return width, height, (1.0, 1.0, 0.0, 0.0)
    return width, height, fit_rect(box, width, height, root.get("preserveAspectRatio"))


def num(value):
    """A number for an attribute: 12 significant digits; rounding noise
    below 1e-9 (e.g. from centring an exactly fitting viewBox) becomes 0."""
    return "0" if abs(value) < 1e-9 else f"{value:.12g}"


def matrix(sx, sy, tx, ty):
    """The inkex Transform of x -> (sx x + tx, sy y + ty)."""
    return inkex.Transform((sx, 0.0, 0.0, sy, tx, ty))


def own_transform(elem):
    """The element's transform attribute. (Not inkex's elem.transform nor
    elem.get("transform"): reading those rewrites the attribute, with 6
    significant digits; so transform and style are read and written through
    elem.attrib here.)"""
    return inkex.Transform(elem.attrib.get("transform"))


def parent_to_root(elem):
    """The map from the coordinates of elem's parent to the root's user
    units: the transforms of its ancestors below the root."""
    result = inkex.Transform()
    parent = elem.getparent()
    while parent is not None and parent.getparent() is not None:
        result = own_transform(parent) @ result
        parent = parent.getparent()
    return result


def transform_text(transform):
    """A transform attribute with 12 significant digits (inkex's own str()
    keeps only 6, which can move curves on a large canvas)."""
    return "matrix(%s)" % " ".join(num(v) for v in transform.to_hexad())


# ---------------------------------------------------------------- helpers

def is_preview(elem):
    return (elem.get(ROLE) or "").strip() == "preview"


def get_href(elem):
    """An <image>'s xlink:href, or its SVG 2 href."""
    return elem.get(XLINK_HREF) or elem.get("href") or ""


def set_href(elem, url):
    """Sets the URL in the attribute the element already uses (xlink:href
    by default), and drops the other one so the two cannot disagree."""
    if elem.get("href") is not None and elem.get(XLINK_HREF) is None:
        elem.set("href", url)
    else:
        elem.set(XLINK_HREF, url)
        if "href" in elem.attrib:
            del elem.attrib["href"]


def declare_dcv(root):
    """Declares xmlns:dcv on the root (spec §1 rule 2), moving any inner
    declarations of our namespace up there; keeps every other declaration."""
    prefix = next((p for p, uri in root.nsmap.items() if uri == DCV_NS), None)
    if prefix is None:
        prefix = "dcv"
        while prefix in root.nsmap:
            prefix += "_"
    keep = {p for e in root.iter() if isinstance(e.tag, str)
            for p in e.nsmap if p is not None}
    etree.cleanup_namespaces(root, top_nsmap={prefix: DCV_NS}, keep_ns_prefixes=sorted(keep))


# ---------------------------------------------------------------- effects

class DiffusionCurves(inkex.EffectExtension):
    """Both effects; --effect chooses (a hidden parameter of each .inx)."""

    def add_arguments(self, pars):
        pars.add_argument("--effect", choices=["render", "vectorize"], default="render")
        pars.add_argument("--dcurves", default="", help="path of the dcurves CLI")
        # render
        pars.add_argument("--fast", type=inkex.Boolean, default=False,
                          help="fast approximate quality (render --fast)")
        # vectorize
        pars.add_argument("--min_lifetime", type=float, default=0.0,
                          help="drop curves whose lifetime is below this")
        pars.add_argument("--embed_preview", type=inkex.Boolean, default=False,
                          help="also place a rendering of the new curves under them")
        pars.add_argument("--original", choices=["keep", "hide", "delete"], default="hide",
                          help="what to do with the vectorized image")

    def effect(self):
        try:
            if self.options.effect == "render":
                self.render()
            else:
                self.vectorize()
        except BackendError as error:
            raise inkex.AbortExtension(str(error)) from error

    # -- Render diffusion curves

    def render(self):
        root = self.svg
        backend = choose(self.options.dcurves)
        width, height, (sx, sy, tx, ty) = canvas_of(root)
        previews = [e for e in root.iter("{%s}image" % SVG_NS) if is_preview(e)]
        with tempfile.TemporaryDirectory(prefix="dcurves-inkscape-") as tmp:
            # Render a copy without the old preview(s): a file with two is
            # invalid, and the old picture is not needed.
            document = copy.deepcopy(self.document)
            for old in document.getroot().iter("{%s}image" % SVG_NS):
                if is_preview(old):
                    old.getparent().remove(old)
            source = os.path.join(tmp, "document.svg")
            document.write(source, encoding="utf-8", xml_declaration=True)
            picture = os.path.join(tmp, "preview.png")
            backend.render_png(source, picture, self.options.fast)  # canvas size in pixels
            with open(picture, "rb") as stream:
                url = "data:image/png;base64," + base64.b64encode(stream.read()).decode("ascii")

        if previews:
            image = previews[0]
            for extra in previews[1:]:  # a second preview is invalid (spec §10)
                extra.getparent().remove(extra)
        else:
            # First child of the root, so it is painted under everything.
            image = inkex.Image()
            root.insert(0, image)
            taken = root.getElementById("dcurves-preview") is not None
            image.set("id", root.get_unique_id("dcurves-preview") if taken else "dcurves-preview")
            image.set(LABEL, "diffusion-curve preview")
            image.set(LOCKED, "true")  # locked: clicks go to the curves
            image.set(ROLE, "preview")
        # Cover the canvas: its corners in the root's user units, then in the
        # image's parent's coordinates (a preview kept inside a transformed
        # layer gets the inverse transform).
        image.set("x", num(-tx / sx))
        image.set("y", num(-ty / sy))
        image.set("width", num(width / sx))
        image.set("height", num(height / sy))
        image.set("preserveAspectRatio", "none")
        parent_map = parent_to_root(image)
        if parent_map == inkex.Transform():
            image.attrib.pop("transform", None)
        else:
            image.attrib["transform"] = transform_text(-parent_map)
        set_href(image, url)
        declare_dcv(root)

    # -- Vectorize bitmap to diffusion curves

    def vectorize(self):
        images = []
        for elem in self.svg.selection.values():
            candidates = [elem] if isinstance(elem, inkex.Image) else elem.iter("{%s}image" % SVG_NS)
            images += [e for e in candidates if not is_preview(e) and e not in images]
        if not images:
            raise inkex.AbortExtension(
                "dcurves: select one or more bitmap images (<image>) to vectorize "
                "(the diffusion-curve preview does not count).")
        if any(g.get("{%s}keyframe" % DCV_NS) is not None for g in self.svg.iter("{%s}g" % SVG_NS)):
            # Curves outside the keyframe groups would make it invalid (spec §17).
            raise inkex.AbortExtension(
                "dcurves: this document is an animation (keyframe groups); vectorize "
                "into a still document instead.")
        backend = choose(self.options.dcurves)
        taken = self.curve_ids()
        with tempfile.TemporaryDirectory(prefix="dcurves-inkscape-") as tmp:
            # Vectorize everything first; change the document only at the end
            # so an error leaves it untouched.
            results = [(image, self.vectorize_one(backend, image, tmp, n))
                       for n, image in enumerate(images)]
        for image, curves in results:
            self.insert_curves(image, curves, taken)
        declare_dcv(self.svg)

    def vectorize_one(self, backend, image, tmp, n):
        """Vectorizes the image's bitmap (`dcurves vectorize`); returns the
        resulting document's root."""
        bitmap = self.extract_bitmap(image, tmp, n)
        output = os.path.join(tmp, f"curves{n}.svg")
        backend.vectorize(bitmap, output, self.options.min_lifetime, self.options.embed_preview)
        return inkex.load_svg(output).getroot()

    def extract_bitmap(self, image, tmp, n):
        """The image's bitmap as a file: data: URLs are decoded into the temp
        folder, linked files are used where they are."""
        href = get_href(image).strip()
        name = image.get("id") or "image"
        if href.startswith("data:"):
            header, _, data = href[5:].partition(",")
            mime = header.split(";")[0].strip().lower()
            if mime not in MIME_SUFFIX:
                raise inkex.AbortExtension(f"dcurves: image '{name}': unsupported type '{mime}'")
            if ";base64" in header:
                raw = base64.b64decode(re.sub(r"\s+", "", data))
            else:
                raw = urllib.parse.unquote_to_bytes(data)
            path = os.path.join(tmp, f"bitmap{n}{MIME_SUFFIX[mime]}")
            with open(path, "wb") as stream:
                stream.write(raw)
            return path
        if href.startswith("file:"):
            path = urllib.parse.unquote(urllib.parse.urlparse(href).path)
        elif re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*://", href):
            raise inkex.AbortExtension(f"dcurves: image '{name}': cannot read '{href}'")
        else:
            path = self.absolute_href(urllib.parse.unquote(href)) if href else ""
        if not os.path.isfile(path):
            # Inkscape remembers a linked file's absolute path here.
            path = image.get("{%s}absref" % SODIPODI_NS) or path
        if not os.path.isfile(path):
            raise inkex.AbortExtension(
                f"dcurves: image '{name}': linked file not found: '{path or href}'")
        return path

    def curve_ids(self):
        """Ids already used by curves (spec §9: dcv:id, else the SVG id)."""
        taken = set()
        for path in self.svg.iter("{%s}path" % SVG_NS):
            taken.update(v for v in (path.get(CURVE_ID), path.get("id")) if v)
        return taken

    def insert_curves(self, image, curves, taken):
        """Puts the vectorized document's content into a group over the
        image: 1 canvas px of `curves` = 1 bitmap pixel, mapped onto the
        image's x, y, width, height as SVG maps the bitmap (its
        preserveAspectRatio and transform)."""
        width, height, _ = canvas_of(curves)  # the bitmap's size in pixels
        x = parse_length(image.get("x") or "0", "image x")
        y = parse_length(image.get("y") or "0", "image y")
        w = parse_length(image.get("width"), "image width") if image.get("width") else width
        h = parse_length(image.get("height"), "image height") if image.get("height") else height
        if w <= 0 or h <= 0:
            raise inkex.AbortExtension(f"dcurves: image '{image.get('id')}' has no area")
        # The bitmap is fitted into the image's box as a viewBox into a viewport.
        sx, sy, tx, ty = fit_rect((0, 0, width, height), w, h, image.get("preserveAspectRatio"))
        place = matrix(sx, sy, x + tx, y + ty)

        group = inkex.Group()
        group.attrib["transform"] = transform_text(own_transform(image) @ place)
        name = image.get("id") or "image"
        group.set(LABEL, f"diffusion curves of {name}")

        # Curve ids: prefixed with the image's id, unique in the document.
        prefix = re.sub(r"[^A-Za-z0-9_.:-]", "_", name)
        paths = [p for p in curves.iter("{%s}path" % SVG_NS) if p.get(CURVE_ID)]
        k = 1
        while any(f"{prefix}-{p.get(CURVE_ID)}" in taken for p in paths):
            k += 1
            prefix = f"{re.sub(r'[^A-Za-z0-9_.:-]', '_', name)}-{k}"
        for p in paths:
            p.set(CURVE_ID, f"{prefix}-{p.get(CURVE_ID)}")
            taken.add(p.get(CURVE_ID))

        for child in list(curves):
            if isinstance(child.tag, str) and child.tag == "{%s}image" % SVG_NS and is_preview(child):
                # The CLI's preview of these curves: kept as an ordinary
                # picture under them (a document has one preview at most).
                del child.attrib[ROLE]
                child.set(LABEL, f"rendering of the curves of {name}")
                child.set(LOCKED, "true")
            group.append(child)
        image.addnext(group)

        if self.options.original == "hide":
            style = inkex.Style(image.attrib.get("style") or "")
            style["display"] = "none"
            image.attrib["style"] = str(style)
        elif self.options.original == "delete":
            image.getparent().remove(image)


if __name__ == "__main__":
    DiffusionCurves().run()
