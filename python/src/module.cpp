// The `lucent._lucent` extension module; python/lucent/__init__.py is its public face.
#include <lucent/core/version.h>

#include "bindings.h"

namespace lucent::python {
namespace {

PyObject* errorType = nullptr;

}  // namespace

void registerError(py::module_& module) {
    errorType = PyErr_NewExceptionWithDoc(
        "lucent.Error",
        "A Lucent error: the library's one-line message, with .code (the kind of error, e.g. "
        "'not found'), .exit_code (what the lucent CLI exits with for it) and .path (the file, "
        "or '').",
        PyExc_RuntimeError, nullptr);
    module.attr("Error") = py::handle(errorType);
}

void raise(const Error& error) {
    py::object exception = py::reinterpret_steal<py::object>(
        PyObject_CallFunction(errorType, "s", error.describe().c_str()));
    exception.attr("code") = toString(error.code);
    exception.attr("exit_code") = exitCodeFor(error.code);
    exception.attr("path") = error.path.string();
    PyErr_SetObject(errorType, exception.ptr());
    throw py::error_already_set();
}

}  // namespace lucent::python

PYBIND11_MODULE(_lucent, module) {
    using namespace lucent::python;
    module.doc() = "Lucent: medical volume reading, rendering, reslicing and isosurfaces.";
    module.attr("__version__") = lucent::kVersion;
    registerError(module);
    bindVolume(module);
    bindRender(module);
    bindSliceAndSurface(module);
}
