// Shared by the OME-Zarr tests: Debian's python3-zarr as an independent implementation, and
// small helpers to write metadata and chunks by hand.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace lucent::omz_test {

// A Python with zarr and numcodecs ("" if none): Debian's /usr/bin/python3 first, since a
// python3 earlier on PATH (pyenv) may lack Debian's packages.
inline std::string zarrPython() {
    for (const char* py : {"/usr/bin/python3", "python3"}) {
        const std::string cmd = std::string(py) + " -c 'import zarr, numcodecs' >/dev/null 2>&1";
        if (std::system(cmd.c_str()) == 0)
            return py;
    }
    return "";
}

inline void writeText(const std::filesystem::path& p, const std::string& text) {
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
}

// Runs a Python script (with its arguments) and returns its exit code; its output goes to
// the test log.
inline int runPython(const std::string& python,
                     const std::filesystem::path& dir,
                     const std::string& script,
                     const std::string& args) {
    const auto file = dir / "script.py";
    writeText(file, script);
    const std::string cmd = python + " '" + file.string() + "' " + args + " 2>&1";
    return std::system(cmd.c_str());
}

}  // namespace lucent::omz_test

#define LUCENT_REQUIRE_ZARR_PYTHON(py)                                             \
    const std::string py = ::lucent::omz_test::zarrPython();                       \
    if (py.empty())                                                                \
    GTEST_SKIP() << "python3-zarr is not installed (apt-get install python3-zarr " \
                    "python3-numcodecs, as scripts/setup.sh does); OME-Zarr oracle tests skipped"
