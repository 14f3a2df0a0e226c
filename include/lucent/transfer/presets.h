// The preset library: appearances stored as JSON data files (src/transfer/presets/*.json,
// embedded in the library by src/transfer/presets_data.cpp so the binary needs no files).
#pragma once

#include <lucent/core/result.h>
#include <lucent/transfer/appearance.h>
#include <lucent/volume/volume.h>

#include <string>
#include <string_view>
#include <vector>

namespace lucent::transfer {

struct PresetSource {
    std::string_view name;
    std::string_view json;
};

// Every preset's name and embedded JSON text, in listing order.
const std::vector<PresetSource>& presetSources();
std::vector<std::string> presetNames();

// The named preset (not yet resolved for a value range: see Appearance::resolvedFor). An
// unknown name fails with InvalidArgument and a message listing the names.
Result<Appearance> loadPreset(std::string_view name);

// The preset for a modality: CT -> ct-skin-bone, MR -> mr-default, US -> us-fetal, anything
// else (or "") -> generic.
std::string presetForModality(std::string_view modality);
// The preset used when none is asked for: the one for guessModality(volume, range) (the tag,
// else the guess from the values and the format).
std::string autoPresetName(const Volume& volume, const ValueRange& range);

}  // namespace lucent::transfer
