"""The Blender-free layer: numpy in, numpy out, over the native module."""
from .errors import (AsiswalkError, CancelledError, FormatError, InputFileError,
                     ModelFormatError, MotionFormatError, ParameterError, ScanFormatError)
from .scan import PointCloud, read_scan

__all__ = [
    "AsiswalkError", "CancelledError", "FormatError", "InputFileError", "ModelFormatError",
    "MotionFormatError", "ParameterError", "ScanFormatError",
    "PointCloud", "read_scan",
]
