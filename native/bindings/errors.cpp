// Maps the core's error types to asiswalk's Python exception classes. The
// classes live in Python (asiswalk/core/errors.py) and are handed over once by
// the loader through _set_error_classes, so this works whatever the package is
// called (an add-on, or bl_ext.<repo>.asiswalk as a Blender extension).
#include <pybind11/stl.h>

#include "asiswalk/error.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;

namespace {

py::dict& error_classes() {
  static py::dict* classes = new py::dict();  // leaked on purpose: outlives interpreter teardown order
  return *classes;
}

py::object error_class(const char* name) {
  auto& classes = error_classes();
  if (classes.contains(name)) return classes[name];
  return py::reinterpret_borrow<py::object>(PyExc_RuntimeError);
}

void raise(const char* cls_name, const std::string& message, py::dict attributes) {
  py::object cls = error_class(cls_name);
  py::object exc = cls(message, **attributes);
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

py::object optional_int(std::int64_t v) { return v >= 0 ? py::object(py::int_(v)) : py::none(); }

}  // namespace

void bind_errors(py::module_& m) {
  m.def("_set_error_classes", [](py::dict classes) { error_classes() = classes; },
        "Called once by asiswalk.core.native with the exception classes to raise.");

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const FormatError& e) {
      const char* cls = e.kind() == FileKind::Scan     ? "ScanFormatError"
                        : e.kind() == FileKind::Motion ? "MotionFormatError"
                                                       : "ModelFormatError";
      raise(cls, e.what(),
            py::dict(py::arg("path") = e.path(), py::arg("offset") = optional_int(e.offset()),
                     py::arg("line") = optional_int(e.line()), py::arg("problem") = e.problem()));
    } catch (const FileError& e) {
      raise("InputFileError", e.what(), py::dict(py::arg("path") = e.path()));
    } catch (const ParameterError& e) {
      raise("ParameterError", e.what(), py::dict(py::arg("parameter") = e.parameter()));
    } catch (const Cancelled& e) {
      raise("CancelledError", e.what(), py::dict());
    } catch (const Error& e) {
      raise("AsiswalkError", e.what(), py::dict());
    } catch (const std::bad_alloc&) {
      raise("AsiswalkError", "out of memory", py::dict());
    }
  });
}

}  // namespace asiswalk::bindings
