#include <lucent/io/atomic_folder.h>
#include <lucent/io/temporaries.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace lucent::io {

namespace fs = std::filesystem;

namespace {

// Ok when the folder is absent, empty or holds only replaceable regular files.
Result<void> checkReplaceable(const fs::path& target, AtomicFolder::NameFilter replaceable) {
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(target, ec);
    if (!fs::exists(status))
        return {};
    if (!fs::is_directory(status)) {
        return makeError(ErrorCode::InvalidArgument,
                         "exists and is not a folder; refusing to replace it", target);
    }
    for (auto it = fs::directory_iterator(target, ec); !ec && it != fs::directory_iterator();
         it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (!it->is_regular_file(ec) || !replaceable(name)) {
            return makeError(ErrorCode::InvalidArgument,
                             "folder is not empty and holds files Lucent did not write here (" +
                                 name + "); choose an empty or new folder",
                             target);
        }
    }
    if (ec)
        return makeError(ErrorCode::Io, "cannot list folder: " + ec.message(), target);
    return {};
}

}  // namespace

Result<AtomicFolder> AtomicFolder::create(const fs::path& target, NameFilter replaceable) {
    LUCENT_TRY(checkReplaceable(target, replaceable));
    std::error_code ec;
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    if (ec)
        return makeError(ErrorCode::Io, "cannot create folder: " + ec.message(), parent);
    AtomicFolder f;
    f.target_ = target;
    f.replaceable_ = replaceable;
    f.temp_ = target;
    f.temp_ += ".tmp-" + std::to_string(::getpid());
    fs::remove_all(f.temp_, ec);  // a leftover of an earlier process with the same id
    if (!fs::create_directory(f.temp_, ec)) {
        return makeError(ErrorCode::Io,
                         "cannot create folder: " + (ec ? ec.message() : "it exists"), f.temp_);
    }
    f.slot_ = registerTemporary(f.temp_, /*folder=*/true);
    return f;
}

AtomicFolder::AtomicFolder(AtomicFolder&& other) noexcept
    : target_(std::move(other.target_)),
      temp_(std::move(other.temp_)),
      replaceable_(other.replaceable_),
      slot_(other.slot_),
      committed_(other.committed_) {
    other.slot_ = -1;
    other.committed_ = true;
}

AtomicFolder::~AtomicFolder() {
    if (!committed_) {
        std::error_code ec;
        fs::remove_all(temp_, ec);  // only files this run wrote
    }
    unregisterTemporary(slot_);
}

Result<void> AtomicFolder::commit() {
    // Checked again: files may have appeared in the target while the frames were written.
    LUCENT_TRY(checkReplaceable(target_, replaceable_));
    std::error_code ec;
    // rename(2) replaces an empty folder; an earlier output is moved aside first.
    fs::path old;
    if (fs::exists(target_, ec) && !fs::is_empty(target_, ec)) {
        old = target_;
        old += ".old-" + std::to_string(::getpid());
        fs::remove_all(old, ec);
        if (::rename(target_.c_str(), old.c_str()) != 0) {
            return makeError(
                ErrorCode::Io,
                std::string("cannot move the earlier output aside: ") + std::strerror(errno),
                target_);
        }
    }
    const int oldSlot = old.empty() ? -1 : registerTemporary(old, /*folder=*/true);
    if (::rename(temp_.c_str(), target_.c_str()) != 0) {
        const int error = errno;
        if (!old.empty())
            ::rename(old.c_str(), target_.c_str());  // put the earlier output back
        unregisterTemporary(oldSlot);
        return makeError(
            ErrorCode::Io,
            std::string("cannot rename the folder into place: ") + std::strerror(error), target_);
    }
    committed_ = true;
    unregisterTemporary(slot_);
    slot_ = -1;
    if (!old.empty())
        fs::remove_all(old, ec);  // held only replaceable files (checked above)
    unregisterTemporary(oldSlot);
    return {};
}

}  // namespace lucent::io
