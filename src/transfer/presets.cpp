#include <lucent/transfer/presets.h>
#include <lucent/volume/modality_guess.h>

namespace lucent::transfer {

std::vector<std::string> presetNames() {
    std::vector<std::string> names;
    for (const auto& s : presetSources()) names.emplace_back(s.name);
    return names;
}

Result<Appearance> loadPreset(std::string_view name) {
    for (const auto& s : presetSources()) {
        if (s.name == name) {
            auto a = appearanceFromJson(s.json, std::string("preset ") + std::string(name));
            // The embedded presets are tested to parse; a failure here is a bug.
            if (!a)
                return makeError(ErrorCode::Internal, a.error().describe());
            return a;
        }
    }
    std::string list;
    for (const auto& n : presetNames()) list += (list.empty() ? "" : ", ") + n;
    return makeError(ErrorCode::InvalidArgument,
                     "unknown preset '" + std::string(name) + "'; the presets are: " + list);
}

std::string presetForModality(std::string_view modality) {
    if (modality == "CT")
        return "ct-skin-bone";
    if (modality == "MR")
        return "mr-default";
    if (modality == "US")
        return "us-fetal";
    return "generic";
}

std::string autoPresetName(const Volume& volume, const ValueRange& range) {
    return presetForModality(guessModality(volume, range).modality);
}

}  // namespace lucent::transfer
