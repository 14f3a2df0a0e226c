// libFuzzer target for the OME-Zarr metadata parsers: the input is a .zattrs document, a NUL
// byte, then a .zarray document (without a NUL both parsers get the whole input). Whatever
// they accept must give a geometry that passes VolumeGeometry::validate; the level tried is
// taken from the input's length so that levels other than 0 are exercised too.
#include <lucent/io/ome_zarr.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::size_t nul = text.find('\0');
    const std::string_view zattrs = nul == std::string_view::npos ? text : text.substr(0, nul);
    const std::string_view zarray = nul == std::string_view::npos ? text : text.substr(nul + 1);
    for (int level : {0, int(size % 3)}) {
        auto g = lucent::io::omeZarrGeometryFromJson(zattrs, zarray, level, "fuzz.ome.zarr");
        if (!g) {
            (void)g.error().describe();
            continue;
        }
        if (!g->validate())
            std::abort();  // the parser accepted a geometry no volume can have
    }
    return 0;
}
