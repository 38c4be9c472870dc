"""asiswalk's exception types.

Every error that bad input can cause is one of these, so a caller (an operator,
a batch script) can catch ``AsiswalkError`` and show ``str(exc)``: the message
names the file or parameter and the problem. The native module raises the same
classes (see ``core/native.py``).
"""
from __future__ import annotations


class AsiswalkError(Exception):
    """Base class of everything asiswalk raises on bad input or a failed job."""


class ParameterError(AsiswalkError, ValueError):
    """A bad argument or option. ``parameter`` names it."""

    def __init__(self, message: str, parameter: str | None = None):
        super().__init__(message)
        self.parameter = parameter


class InputFileError(AsiswalkError, OSError):
    """A path that does not exist or cannot be read. ``path`` names it."""

    def __init__(self, message: str, path: str | None = None):
        super().__init__(message)
        self.path = path

    def __str__(self) -> str:  # OSError's __str__ would show errno fields
        return self.args[0] if self.args else ""


class FormatError(AsiswalkError):
    """A malformed file: ``path``, ``offset`` (byte) and/or ``line`` (1-based), ``problem``."""

    def __init__(self, message: str, path: str | None = None, offset: int | None = None,
                 line: int | None = None, problem: str | None = None):
        super().__init__(message)
        self.path = path
        self.offset = offset
        self.line = line
        self.problem = problem if problem is not None else message


class ScanFormatError(FormatError):
    """A point-cloud file that cannot be read."""


class MotionFormatError(FormatError):
    """A motion-capture (BVH) file that cannot be read."""


class ModelFormatError(FormatError):
    """A saved environment model that cannot be read."""


class CancelledError(AsiswalkError):
    """A job stopped because its progress callback asked it to."""


# Handed to the native module so C++ errors arrive as these classes.
NATIVE_ERROR_CLASSES = {cls.__name__: cls for cls in (
    AsiswalkError, ParameterError, InputFileError, FormatError, ScanFormatError,
    MotionFormatError, ModelFormatError, CancelledError)}
