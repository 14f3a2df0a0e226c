// Shared by the binding files of the `lucent` Python module: the module's exception and the
// NumPy conversions both directions need.
#pragma once

#include <lucent/core/result.h>
#include <lucent/volume/volume.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <utility>

namespace lucent::python {

namespace py = pybind11;

// lucent.Error(message) with .code ("InvalidArgument", ...), .exit_code (the CLI's) and .path.
void registerError(py::module_& module);
[[noreturn]] void raise(const Error& error);

template <typename T>
T orRaise(Result<T> result) {
    if (!result)
        raise(result.error());
    if constexpr (!std::is_void_v<T>)
        return std::move(result).value();
}

void bindVolume(py::module_& module);
void bindRender(py::module_& module);
void bindSliceAndSurface(py::module_& module);

}  // namespace lucent::python
