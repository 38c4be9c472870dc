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


class RouteError(AsiswalkError):
    """No route between start and goal (method §4.2). ``reason`` is one of
    ``start_off_surface``/``goal_off_surface`` (more than ~1 m from every walk-surface node),
    ``start_in_obstacle``/``goal_in_obstacle`` (inside a wall or obstacle),
    ``start_excluded``/``goal_excluded`` (only near nodes the constraints exclude) and
    ``disconnected``; for the last, ``start_component``/``goal_component`` are dicts
    (id, node_count, bbox_min, bbox_max, centroid) and ``separated_by_constraints`` says
    whether only the constraints (step-free, slope, width, step height) separate them."""

    def __init__(self, message: str, reason: str | None = None, start_component=None,
                 goal_component=None, separated_by_constraints: bool = False):
        super().__init__(message)
        self.reason = reason
        self.start_component = start_component
        self.goal_component = goal_component
        self.separated_by_constraints = separated_by_constraints


# Handed to the native module so C++ errors arrive as these classes.
NATIVE_ERROR_CLASSES = {cls.__name__: cls for cls in (
    AsiswalkError, ParameterError, InputFileError, FormatError, ScanFormatError,
    MotionFormatError, ModelFormatError, CancelledError, RouteError)}
