// libFuzzer target for the Nrrd reader's in-memory entry point (see fuzz_detached_reader.h).
#include <lucent/io/nrrd.h>

#include "fuzz_detached_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const lucent::fuzz::EmptyDir dir("lucent-fuzz-nrrd-");
    return lucent::fuzz::fuzzDetachedReader(
        data, size, dir, "fuzz.nhdr", [](auto bytes) { return lucent::io::looksLikeNrrd(bytes); },
        [](auto bytes, const auto& options, const auto& path, bool confine) {
            return lucent::io::readNrrdBytes(bytes, options, path, confine);
        });
}
