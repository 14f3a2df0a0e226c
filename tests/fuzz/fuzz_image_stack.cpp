// Fuzzes the in-memory slice decoder (PNG, JPEG, BMP, TIFF by magic number) with a 64 MiB
// memory limit: any input must give an image or an Error, never a crash, hang or huge
// allocation.
#include <lucent/io/image_stack.h>

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    auto image = lucent::io::decodeSliceImage(bytes, "fuzz-input", 64ull << 20);
    if (image) {
        // Touch the result so a wrong size would show under ASan.
        const auto expected =
            std::size_t(image->width) * std::size_t(image->height) * image->bytesPerPixel();
        if (image->pixels.size() != expected)
            __builtin_trap();
    }
    return 0;
}
