# SPDX-License-Identifier: GPL-3.0-or-later
# dcurves Inkscape extension, version 0.1.0: the backend
# Copyright (C) the dcurves authors
#
# This program is free software: you can redistribute it and/or modify it
# under the terms of the GNU General Public License as published by the Free
# Software Foundation, either version 3 of the License, or (at your option)
# any later version. It is distributed WITHOUT ANY WARRANTY; see the GNU
# General Public License (LICENSE in the dcurves sources) for details.
"""What the extension asks of dcurves, without inkex (so it is testable
without Inkscape): render a document file to PNG bytes, vectorize a bitmap
file into a document file.

Two backends do the same work and write the same bytes: the dcurves Python
module (in-process, no temporary files beyond the extension's own) when
`import dcurves` works, else the dcurves command-line program (a
subprocess). $DCURVES_EXT_BACKEND chooses: "module", "cli" or "auto"
(default: the module when it imports, the CLI otherwise).
"""

import os
import shutil
import subprocess


class BackendError(Exception):
    """A failure to report to the user (the extension aborts with it)."""


def find_cli(option):
    """Path of the dcurves CLI: the dialog's field, else $DCURVES, else PATH."""
    name = (option or "").strip() or os.environ.get("DCURVES", "").strip() or "dcurves"
    name = os.path.expanduser(name)
    found = shutil.which(name)
    if found is None:
        raise BackendError(
            f"dcurves: cannot find the dcurves command-line program '{name}'.\n"
            "Set its full path in the extension's 'dcurves program' field, or in "
            "the DCURVES environment variable, or put it on PATH.")
    return found


class CliBackend:
    """The dcurves command-line program, run as a subprocess."""

    name = "cli"

    def __init__(self, option=""):
        self.option = option
        self._cli = None

    @property
    def cli(self):
        if self._cli is None:
            self._cli = find_cli(self.option)
        return self._cli

    def run(self, args):
        """Runs the CLI; on failure raises BackendError with its own message."""
        command = [self.cli] + [str(a) for a in args]
        try:
            result = subprocess.run(command, stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, check=False)
        except OSError as error:
            raise BackendError(f"dcurves: cannot run '{self.cli}': {error}") from error
        if result.returncode != 0:
            message = (result.stderr or result.stdout).decode("utf-8", "replace").strip()
            raise BackendError(
                f"dcurves {args[0]} failed (exit status {result.returncode}); "
                f"the document was not changed:\n{message}")

    def render_png(self, document, picture, fast=False):
        """Renders the document file at its canvas size into the PNG file."""
        args = ["render", document, "-o", picture]
        if fast:
            args.append("--fast")
        self.run(args)

    def vectorize(self, bitmap, output, min_lifetime=0.0, preview=False):
        """Vectorizes the bitmap file into the document file `output`."""
        args = ["vectorize", bitmap, "-o", output, "--quiet"]
        if min_lifetime > 0:
            args += ["--min-lifetime", min_lifetime]
        if preview:
            args.append("--preview")
        self.run(args)


class ModuleBackend:
    """The dcurves Python module, in this process: the same library calls
    with the same defaults as the CLI commands above, so the same bytes."""

    name = "module"

    def __init__(self, module):
        self.dcurves = module

    def failed(self, command, error):
        return BackendError(f"dcurves {command} failed; the document was not changed:\n{error}")

    def render_png(self, document, picture, fast=False):
        try:
            image = self.dcurves.load(document).render(fast=fast)
            self.dcurves.write_image(image, picture)
        except self.dcurves.Error as error:
            raise self.failed("render", error) from error

    def vectorize(self, bitmap, output, min_lifetime=0.0, preview=False):
        try:
            photo = self.dcurves.read_image(bitmap)
            doc = self.dcurves.vectorize(photo, min_lifetime=float(min_lifetime))
            doc.save(output, preview=preview)
        except self.dcurves.Error as error:
            raise self.failed("vectorize", error) from error


def choose(option=""):
    """The backend: $DCURVES_EXT_BACKEND ("module", "cli", "auto"/unset: the
    module when it imports, else the CLI). `option` is the dialog's CLI path."""
    wanted = os.environ.get("DCURVES_EXT_BACKEND", "auto").strip().lower() or "auto"
    if wanted not in ("auto", "module", "cli"):
        raise BackendError(f"dcurves: DCURVES_EXT_BACKEND must be module, cli or auto, not '{wanted}'")
    if wanted != "cli":
        try:
            import dcurves  # pylint: disable=import-outside-toplevel
            return ModuleBackend(dcurves)
        except ImportError as error:
            if wanted == "module":
                raise BackendError(f"dcurves: the dcurves Python module does not import: {error}") from error
    return CliBackend(option)
