// Outputs never destroy inputs: the files a writer would create or replace are compared with
// every file an input reads (the file, a detached header's data files, the files of an input
// folder or glob) by identity (std::filesystem::equivalent: symlinks and hard links too), and
// an output extension must match the format actually written. Programs call checkOutputs
// once, before any work, for everything they will write.
#pragma once

#include <lucent/core/result.h>

#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string_view>
#include <vector>

namespace lucent::io {

// The data files a detached header reads besides itself (MetaImage ElementDataFile, NRRD
// "data file": one name, LIST or a pattern), resolved against the header's folder. Empty for
// attached data or a file that is not such a header; nullopt when the header names data files
// that cannot be listed (an unreadable pattern): callers then treat the header's folder as read.
std::optional<std::vector<std::filesystem::path>> detachedDataFiles(
    const std::filesystem::path& header);

// True for the names writeMetaImage gives the data of "<stem>.mhd": "<stem>.<16 hex>.raw",
// unique to each write. Only such a file is ever removed when its header is replaced.
bool isMetaImageDataFileOf(const std::filesystem::path& header, const std::filesystem::path& data);

// The existing files a write to `output` creates or replaces: the output itself and, for a
// .mhd header, the data file of the header being replaced, which the writer removes once the
// new pair is in place (see writeMetaImage).
std::vector<std::filesystem::path> filesWrittenFor(const std::filesystem::path& output);

struct OutputPath {
    std::filesystem::path path;
    bool folder = false;  // a folder of outputs (turntable frames, a DICOM series)
};

// InvalidArgument naming the output when it is, replaces or lies inside an input (an input
// file, its data files, an input folder or a file a glob input matches), when a file output
// names an existing folder, or when a folder output would replace a folder holding an input.
Result<void> checkOutputs(const std::vector<std::filesystem::path>& inputs,
                          const std::vector<OutputPath>& outputs);

// InvalidArgument unless the output ends in one of `extensions` (lower case, e.g. ".png") or
// is a character device or FIFO (written as is). `format` names what is written ("PNG").
Result<void> checkOutputExtension(const std::filesystem::path& output,
                                  std::initializer_list<std::string_view> extensions,
                                  std::string_view format);

}  // namespace lucent::io
