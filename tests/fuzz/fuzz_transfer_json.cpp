// libFuzzer target for the appearance (transfer-function) JSON parser, appearanceFromJson,
// and for what the renderer does with an accepted appearance: resolve fractions for a value
// range, shift it, bake the lookup table and evaluate the functions. An accepted appearance
// must survive appearanceToJson -> appearanceFromJson unchanged (the header promises it).
#include <lucent/transfer/appearance.h>
#include <lucent/transfer/lookup_table.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

namespace {

void useLikeTheRenderer(const lucent::transfer::Appearance& parsed,
                        const lucent::ValueRange& range) {
    using namespace lucent::transfer;
    Appearance a = parsed.resolvedFor(range);
    a.shift(-1024);
    const auto table = BakedLookupTable::bake(a, 0.5, 64);
    for (double v : {range.min, 0.5 * (range.min + range.max), range.max, -1e9, 1e9}) {
        (void)table.lookup(float(v));
        (void)a.scalarOpacity.evaluate(v);
        (void)a.color.evaluate(v);
        (void)a.gradientOpacity.evaluate(v);
    }
    (void)a.visibleValueRanges();
    (void)a.projectionWindow();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace lucent::transfer;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto parsed = appearanceFromJson(text, "fuzz.json");
    if (!parsed) {
        (void)parsed.error().describe();
        return 0;
    }
    auto again = appearanceFromJson(appearanceToJson(*parsed), "round trip");
    if (!again || !(*again == *parsed))
        std::abort();  // the round trip lost or changed something
    useLikeTheRenderer(*parsed, {0, 1});
    useLikeTheRenderer(*parsed, {-1024, 3071});
    useLikeTheRenderer(*parsed, {5, 5});
    return 0;
}
