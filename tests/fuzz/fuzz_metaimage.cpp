// libFuzzer target for the MetaImage reader's in-memory entry point (see fuzz_detached_reader.h).
#include <lucent/io/metaimage.h>

#include "fuzz_detached_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const lucent::fuzz::EmptyDir dir("lucent-fuzz-metaimage-");
    return lucent::fuzz::fuzzDetachedReader(
        data, size, dir, "fuzz.mhd",
        [](auto bytes) { return lucent::io::looksLikeMetaImage(bytes); },
        [](auto bytes, const auto& options, const auto& path, bool confine) {
            return lucent::io::readMetaImageBytes(bytes, options, path, confine);
        });
}
