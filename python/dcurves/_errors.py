# SPDX-License-Identifier: GPL-3.0-or-later
"""The exceptions of dcurves: one class per library ErrorCode
(include/dcurves/core/result.h), all subclasses of dcurves.Error."""

import enum

__all__ = ["ErrorCode", "Error", "IoError", "ParseError", "InvalidError", "LimitError",
           "UnsupportedError", "ArgumentError", "InternalError", "OutOfMemoryError",
           "ReadWarning"]


class ErrorCode(enum.IntEnum):
    """The library's error codes (the C API's dcv_status values)."""
    OK = 0
    IO = 1            # file cannot be opened, read, written or renamed
    PARSE = 2         # malformed XML, path data, number, colour ...
    INVALID = 3       # well-formed but semantically wrong (bad stop order ...)
    LIMIT = 4         # exceeds a configured limit (canvas, curves, stops ...)
    UNSUPPORTED = 5   # valid syntax this version does not implement
    ARGUMENT = 6      # a bad argument to a library function
    INTERNAL = 7      # an internal failure reported as a value
    MEMORY = 8        # not enough memory for the work


class Error(Exception):
    """A dcurves error: code (ErrorCode), file ("" when not from a file),
    line and column (1-based, 0 = unknown) and message. str(e) is
    "file:line:column: error: message" with the parts that are known."""

    code = ErrorCode.INTERNAL

    def __init__(self, message, file="", line=0, column=0):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.column = column

    def __str__(self):
        where = self.file
        if where and self.line > 0:
            where += f":{self.line}"
            if self.column > 0:
                where += f":{self.column}"
        return f"{where}: error: {self.message}" if where else f"error: {self.message}"

    def __reduce__(self):
        return (type(self), (self.message, self.file, self.line, self.column))


class IoError(Error, OSError):
    """A file cannot be opened, read, written or renamed (also an OSError)."""
    code = ErrorCode.IO


class ParseError(Error):
    """Malformed XML, path data, number, colour ... (line and column say where)."""
    code = ErrorCode.PARSE


class InvalidError(Error):
    """Well-formed but semantically wrong (bad stop order ...)."""
    code = ErrorCode.INVALID


class LimitError(Error):
    """Exceeds a configured limit (canvas, curves, stops, file or image size)."""
    code = ErrorCode.LIMIT


class UnsupportedError(Error):
    """Valid syntax this version does not implement, or a missing plugin."""
    code = ErrorCode.UNSUPPORTED


class ArgumentError(Error, ValueError):
    """A bad argument to a library function (also a ValueError)."""
    code = ErrorCode.ARGUMENT


class InternalError(Error):
    """An internal failure reported as a value."""
    code = ErrorCode.INTERNAL


class OutOfMemoryError(Error, MemoryError):
    """Not enough memory for the work (also a MemoryError)."""
    code = ErrorCode.MEMORY


class ReadWarning(UserWarning):
    """Something the SVG reader repaired (spec §5.6); the file is valid."""


_CLASSES = {c.code: c for c in (IoError, ParseError, InvalidError, LimitError, UnsupportedError,
                                ArgumentError, InternalError, OutOfMemoryError)}


def _from_parts(code, file, line, column, message):
    """The exception for a library Error (called by the compiled module)."""
    cls = _CLASSES.get(code, InternalError)
    return cls(message, file, line, column)
