"""The Blender-free layer: numpy in, numpy out, over the native module."""
from .errors import (AsiswalkError, CancelledError, FormatError, InputFileError,
                     ModelFormatError, MotionFormatError, ParameterError, ScanFormatError)
from .scan import PointCloud, read_scan
from .cloud_ops import estimate_normals, voxel_downsample  # method §3.1
from .walk_surface import WalkSurfaceOptions, extract_walk_surfaces  # method §3.2
from .scanner_sim import ScanOptions, simulate_scan  # simulated scans (tests, demos)

__all__ = [
    "AsiswalkError", "CancelledError", "FormatError", "InputFileError", "ModelFormatError",
    "MotionFormatError", "ParameterError", "ScanFormatError",
    "PointCloud", "read_scan",
    "voxel_downsample", "estimate_normals", "WalkSurfaceOptions", "extract_walk_surfaces",
    "ScanOptions", "simulate_scan",
]
