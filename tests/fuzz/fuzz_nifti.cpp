// Fuzz target: the in-memory NIfTI reader under a 64 MiB limit. Any input must give a volume
// or an Error, never a crash, hang or giant allocation.
#include <lucent/io/nifti.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    lucent::io::ReadOptions options;
    options.maxBytes = 64ull << 20;
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    (void)lucent::io::looksLikeNifti(bytes.first(std::min<std::size_t>(size, 4096)));
    auto volume = lucent::io::readNiftiBytes(bytes, options, "fuzz.nii");
    if (volume)
        (void)volume->range();
    return 0;
}
