// libFuzzer target for the NRRD reader's in-memory entry point. Detached data files resolve in
// an empty temporary folder and are confined to it, so no input can make the reader open an
// arbitrary file; maxBytes is small so that no input can allocate much.
#include <lucent/io/nrrd.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace {

// An empty folder for the life of the process, removed at exit.
struct EmptyDir {
    std::filesystem::path path;
    EmptyDir() {
        path = std::filesystem::temp_directory_path() /
               ("lucent-fuzz-nrrd-" + std::to_string(::getpid()));
        std::error_code ec;
        std::filesystem::create_directories(path, ec);
    }
    ~EmptyDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const EmptyDir dir;
    lucent::io::ReadOptions options;
    options.maxBytes = 64ull << 20;
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    (void)lucent::io::looksLikeNrrd(bytes);
    auto volume = lucent::io::readNrrdBytes(bytes, options, dir.path / "fuzz.nhdr",
                                            /*confineDataFiles=*/true);
    if (volume) {
        // Touch every voxel and the geometry so that inconsistent results show up.
        const auto range = volume->range();
        (void)range;
        (void)volume->geometry().orientationCode();
    } else {
        (void)volume.error().describe();
    }
    return 0;
}
