// Shared by the fuzz targets of readers with detached data files (NRRD, MetaImage): detached
// files resolve in an empty temporary folder and are confined to it, so no input can make the
// reader open an arbitrary file; maxBytes is small so that no input can allocate much.
#pragma once

#include <lucent/io/read_options.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace lucent::fuzz {

// An empty folder for the life of the process, removed at exit.
struct EmptyDir {
    std::filesystem::path path;
    explicit EmptyDir(const std::string& prefix) {
        path = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
        std::error_code ec;
        std::filesystem::create_directories(path, ec);
    }
    ~EmptyDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

// Runs looksLike(bytes) and read(bytes, options, path, confine=true) on one input.
template <class LooksLike, class Read>
int fuzzDetachedReader(const std::uint8_t* data,
                       std::size_t size,
                       const EmptyDir& dir,
                       const char* fileName,
                       LooksLike looksLike,
                       Read read) {
    io::ReadOptions options;
    options.maxBytes = 64ull << 20;
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    (void)looksLike(bytes);
    auto volume = read(bytes, options, dir.path / fileName, /*confineDataFiles=*/true);
    if (volume) {
        // Touch every voxel and the geometry so that inconsistent results show up.
        (void)volume->range();
        (void)volume->geometry().orientationCode();
    } else {
        (void)volume.error().describe();
    }
    return 0;
}

}  // namespace lucent::fuzz
