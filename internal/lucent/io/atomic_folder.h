// A folder of outputs written as a whole (turntable frames, a DICOM series): the files go into
// a temporary sibling folder "<target>.tmp-<pid>" and commit() swaps it into place, so an
// interrupted or failed run leaves no partial folder and no stale file of an earlier run.
#pragma once

#include <lucent/core/result.h>

#include <filesystem>
#include <string>

namespace lucent::io {

class AtomicFolder {
public:
    // True for the file names an earlier output of the same kind holds ("frame_000.png").
    using NameFilter = bool (*)(const std::string& name);

    // The target may be absent, an empty folder, or a folder holding only files `replaceable`
    // accepts (an earlier output, replaced by commit()); anything else is refused
    // (InvalidArgument), so no user file is ever deleted. Missing parent folders are created.
    static Result<AtomicFolder> create(const std::filesystem::path& target, NameFilter replaceable);
    AtomicFolder(AtomicFolder&& other) noexcept;
    AtomicFolder& operator=(AtomicFolder&&) = delete;
    AtomicFolder(const AtomicFolder&) = delete;
    ~AtomicFolder();

    // Where to write the files until commit().
    const std::filesystem::path& path() const { return temp_; }
    Result<void> commit();

private:
    AtomicFolder() = default;
    std::filesystem::path target_;
    std::filesystem::path temp_;
    NameFilter replaceable_ = nullptr;
    int slot_ = -1;
    bool committed_ = false;
};

}  // namespace lucent::io
