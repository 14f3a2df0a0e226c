// Shared helpers for Lucent's tests.
#pragma once

#include <lucent/volume/volume.h>

#include <filesystem>
#include <optional>
#include <string>

namespace lucent::test {

// ../shared/data (or $LUCENT_DATA_DIR); nullopt if it does not exist.
std::optional<std::filesystem::path> sharedDataDir();

// The path of a dataset under the shared data folder, or nullopt if it is absent.
// Tests call LUCENT_REQUIRE_DATA to skip with a clear message.
std::optional<std::filesystem::path> sharedData(const std::string& relative);

// The repository root (for bundled fixtures).
std::filesystem::path sourceDir();

// A fresh, empty temporary directory removed when the object dies.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

}  // namespace lucent::test

// Skips the current test (with the reason printed) when a shared dataset is missing.
#define LUCENT_REQUIRE_DATA(var, relative)                                        \
    auto var##Opt_ = ::lucent::test::sharedData(relative);                        \
    if (!var##Opt_)                                                               \
        GTEST_SKIP() << "shared dataset " << (relative)                           \
                     << " not found (expected ../shared/data beside the checkout" \
                        " or $LUCENT_DATA_DIR); skipping";                        \
    const std::filesystem::path var = *var##Opt_
