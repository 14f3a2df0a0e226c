// Shared by the binding files of the `lucent` Python module: the module's exception and the
// NumPy conversions both directions need.
#pragma once

#include <lucent/core/result.h>
#include <lucent/volume/volume.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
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

// Applies each keyword argument with apply(name, value); a value of the wrong type becomes a
// TypeError naming the function and the option instead of pybind11's generic cast message.
template <typename Apply>
void forEachOption(const char* function, const py::kwargs& kwargs, Apply apply) {
    for (const auto& [key, value] : kwargs) {
        const std::string name = py::str(key);
        try {
            apply(name, value);
        } catch (const py::cast_error&) {
            throw py::type_error(std::string(function) + ": option '" + name +
                                 "' cannot take this " +
                                 std::string(py::str(value.get_type().attr("__name__"))) +
                                 " (see help(" + function + "))");
        }
    }
}

// threads: 0 = all cores, else at most this many (the CLI's --threads).
inline int checkedThreads(int threads, const char* function) {
    if (threads < 0)
        throw py::value_error(std::string(function) + ": threads must be 0 (all cores) or more");
    return threads;
}

void bindVolume(py::module_& module);
void bindRender(py::module_& module);
void bindSliceAndSurface(py::module_& module);

}  // namespace lucent::python
