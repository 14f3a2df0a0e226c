// Fuzz target: the raw reader. The first 8 bytes choose dims (1..256 each), voxel type, byte
// order and header skip; the rest is the file. Any input must give a volume or an Error.
#include <lucent/io/raw.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 8)
        return 0;
    static const std::filesystem::path file =
        std::filesystem::temp_directory_path() /
        ("lucent-fuzz-raw-" + std::to_string(::getpid()) + ".raw");
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(data + 8), std::streamsize(size - 8));
    }
    constexpr lucent::VoxelType kTypes[4] = {lucent::VoxelType::UInt8, lucent::VoxelType::Int16,
                                             lucent::VoxelType::UInt16, lucent::VoxelType::Float32};
    lucent::io::ReadOptions options;
    options.maxBytes = 16ull << 20;
    options.rawDims = lucent::Vec3i{data[0] + 1, data[1] + 1, data[2] + 1};
    options.rawType = kTypes[data[3] % 4];
    options.rawEndian = (data[4] & 1) ? lucent::io::Endian::Big : lucent::io::Endian::Little;
    options.rawHeaderBytes = data[5];
    if (data[6] & 1)
        options.spacingMm = lucent::Vec3d{0.5 + data[7] / 16.0, 1, 2};
    auto volume = lucent::io::readRaw(file, options);
    if (volume)
        (void)volume->range();
    return 0;
}
