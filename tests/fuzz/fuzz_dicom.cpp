// Fuzz target for the single-file DICOM read path (structure check, GDCM header and pixel
// decoding, geometry), from memory with a small memory limit.
#include <lucent/io/dicom.h>

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    lucent::io::ReadOptions options;
    options.maxBytes = 64ull << 20;
    options.threads = 1;
    auto bytes = std::as_bytes(std::span(data, size));
    auto volume = lucent::io::readDicomBuffer(bytes, options, "fuzz.dcm");
    if (volume)
        (void)volume->range();
    return 0;
}
