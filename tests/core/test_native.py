"""The native module loads and maps C++ errors to asiswalk's classes."""
import asiswalk
from asiswalk.core.native import native


def test_native_module_loads_with_version():
    assert native.__version__ == "0.1.0"


def test_error_classes_are_a_hierarchy():
    assert issubclass(asiswalk.ScanFormatError, asiswalk.FormatError)
    assert issubclass(asiswalk.ParameterError, ValueError)
    err = asiswalk.ScanFormatError("a.ply, byte 3: bad", path="a.ply", offset=3)
    assert err.path == "a.ply" and err.offset == 3 and str(err) == "a.ply, byte 3: bad"
