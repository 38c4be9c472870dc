"""Bad scan input: each case raises asiswalk's exception naming the file and the problem."""
import struct

import pytest

import asiswalk

VERTEX3 = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
           "property float z\nend_header\n")


def _format_error(path):
    with pytest.raises(asiswalk.ScanFormatError) as info:
        asiswalk.read_scan(path)
    err = info.value
    assert err.path == str(path)
    assert str(path) in str(err)
    return err


def test_truncated_binary_file(tmp_path):
    path = tmp_path / "t.ply"
    path.write_bytes(VERTEX3.replace("ascii", "binary_little_endian").encode()
                     + struct.pack("<fffff", 1, 2, 3, 4, 5))
    err = _format_error(path)
    assert err.offset is not None and err.offset > 0
    assert "truncated" in err.problem


def test_truncated_header(tmp_path):
    path = tmp_path / "h.pcd"
    path.write_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n")
    assert "DATA" in _format_error(path).problem


def test_wrong_magic(tmp_path):
    path = tmp_path / "w.ply"
    path.write_text("plyx\nformat ascii 1.0\n")
    err = _format_error(path)
    assert "magic" in err.problem and err.offset == 0
    las = tmp_path / "w.las"
    las.write_bytes(b"LASX" + bytes(400))
    assert "magic" in _format_error(las).problem


def test_header_count_mismatch(tmp_path):
    path = tmp_path / "c.ply"
    path.write_text(VERTEX3 + "1 2 3\n4 5 6\n")
    err = _format_error(path)
    assert "header says 3" in err.problem and err.line == 9
    pcd = tmp_path / "c.pcd"
    pcd.write_text("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 3\n"
                   "DATA ascii\n1 2 3\n4 5 6\n")
    assert "mismatch" in _format_error(pcd).problem


def test_short_property_list(tmp_path):
    path = tmp_path / "s.ply"
    path.write_text(VERTEX3 + "1 2 3\n4 5\n7 8 9\n")
    err = _format_error(path)
    assert err.line == 9 and "short property list" in err.problem
    xyz = tmp_path / "s.xyz"
    xyz.write_text("1 2 3\n4 5\n")
    assert _format_error(xyz).line == 2


def test_non_numeric_value_in_ascii(tmp_path):
    path = tmp_path / "n.ply"
    path.write_text(VERTEX3 + "1 2 3\n4 five 6\n7 8 9\n")
    err = _format_error(path)
    assert err.line == 9 and 'not a number: "five"' in err.problem
    csv = tmp_path / "n.csv"
    csv.write_text("x,y,z\n1,2,3\n4,oops,6\n")
    err = _format_error(csv)
    assert err.line == 3 and "oops" in err.problem


def test_all_nonfinite_is_an_error_naming_the_count(tmp_path):
    path = tmp_path / "nan.xyz"
    path.write_text("nan 1 2\n1 inf 2\n")
    assert "all 2 points" in _format_error(path).problem


def test_empty_cloud(tmp_path):
    path = tmp_path / "e.ply"
    path.write_text(VERTEX3.replace("vertex 3", "vertex 0"))
    assert "empty cloud" in _format_error(path).problem
    empty = tmp_path / "e.xyz"
    empty.write_text("")
    assert "empty" in _format_error(empty).problem


def test_missing_path(tmp_path):
    path = tmp_path / "missing.ply"
    with pytest.raises(asiswalk.InputFileError) as info:
        asiswalk.read_scan(path)
    assert info.value.path == str(path) and "no such file" in str(info.value)


def test_unreadable_path_a_directory(tmp_path):
    # Tests run as root, so chmod 000 would not stop reading; a directory does.
    folder = tmp_path / "scan.ply"
    folder.mkdir()
    with pytest.raises(asiswalk.InputFileError) as info:
        asiswalk.read_scan(folder)
    assert "directory" in str(info.value) and str(folder) in str(info.value)
    with pytest.raises(asiswalk.InputFileError):
        asiswalk.read_scan(tmp_path / "scan.laz")  # the Python-side readers check too


def test_unknown_extension(tmp_path):
    path = tmp_path / "scan.dwg"
    path.write_bytes(b"\x00\x01binary")
    err = _format_error(path)
    assert "unknown scan format" in err.problem and ".dwg" in err.problem


def test_bad_arguments():
    with pytest.raises(asiswalk.ParameterError):
        asiswalk.read_scan([])
    with pytest.raises(asiswalk.ParameterError, match="origin"):
        asiswalk.read_scan("x.ply", origin=(1, 2))
    with pytest.raises(asiswalk.ParameterError, match="origin"):
        asiswalk.read_scan("x.ply", origin=(1, 2, float("nan")))
