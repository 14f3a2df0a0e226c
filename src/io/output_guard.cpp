#include <fnmatch.h>
#include <lucent/io/output_guard.h>
#include <sys/stat.h>

#include <fstream>
#include <system_error>

#include "data_files.h"
#include "header_tokens.h"

namespace lucent::io {

namespace fs = std::filesystem;
using namespace detail;

namespace {

constexpr std::size_t kHeaderBytes = 1 << 16;

std::vector<std::string> headerLines(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        return {};
    std::ifstream in(path, std::ios::binary);
    std::string text(kHeaderBytes, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos)
            end = text.size();
        std::string line = text.substr(start, end - start);
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        lines.push_back(std::move(line));
        start = end + 1;
    }
    return lines;
}

// The value of the data-file key and the lines after it (for LIST); nullopt without the key.
struct DataFileField {
    std::string value;
    std::vector<std::string> following;
};

std::optional<DataFileField> findField(const std::vector<std::string>& lines) {
    if (lines.empty())
        return std::nullopt;
    const bool nrrd = lines[0].rfind("NRRD", 0) == 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& line = lines[i];
        if (nrrd && trim(line).empty())
            break;  // end of the NRRD header
        std::size_t sep = nrrd ? line.find(':') : line.find('=');
        if (sep == std::string::npos || (nrrd && line.compare(sep, 2, ":=") == 0))
            continue;
        const std::string key = toLower(trim(std::string_view(line).substr(0, sep)));
        const bool match =
            nrrd ? key == "data file" || key == "datafile" : key == "elementdatafile";
        if (!match)
            continue;
        DataFileField f;
        f.value = std::string(trim(std::string_view(line).substr(sep + 1)));
        for (std::size_t j = i + 1; j < lines.size(); ++j) {
            if (nrrd && trim(lines[j]).empty())
                break;
            if (!trim(lines[j]).empty())
                f.following.emplace_back(trim(lines[j]));
        }
        return f;
    }
    return std::nullopt;
}

fs::path resolved(const fs::path& header, const std::string& name) {
    const fs::path p(name);
    return p.is_absolute() ? p : header.parent_path() / p;
}

// True when `path` lies (at any depth) inside `folder`, both compared by identity.
bool isInside(const fs::path& path, const fs::path& folder) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    while (p.has_relative_path()) {
        p = p.parent_path();
        if (fs::equivalent(p, folder, ec))
            return true;
    }
    return false;
}

// True when the absolute, normalised `path` lies below `folder` (which need not exist yet).
bool lexicallyInside(const fs::path& path, const fs::path& folder) {
    const fs::path rel = path.lexically_relative(folder);
    return !rel.empty() && *rel.begin() != ".." && rel != ".";
}

bool sameFile(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

bool isGlob(const fs::path& path) {
    return path.string().find_first_of("*?[") != std::string::npos;
}

struct Protected {
    std::vector<fs::path> files;
    std::vector<fs::path> folders;
    std::vector<fs::path> globs;
};

Protected protectedBy(const std::vector<fs::path>& inputs) {
    Protected p;
    std::error_code ec;
    for (const fs::path& input : inputs) {
        if (input.empty())
            continue;
        if (isGlob(input) && !fs::exists(input, ec)) {
            p.globs.push_back(input);
        } else if (fs::is_directory(input, ec)) {
            p.folders.push_back(input);
        } else {
            p.files.push_back(input);
            if (auto data = detachedDataFiles(input)) {
                p.files.insert(p.files.end(), data->begin(), data->end());
            } else {
                p.folders.push_back(input.has_parent_path() ? input.parent_path() : fs::path("."));
            }
        }
    }
    return p;
}

Error refused(const fs::path& output, const std::string& why) {
    return makeError(ErrorCode::InvalidArgument, why + "; inputs are never overwritten", output);
}

Result<void> checkOne(const fs::path& written,
                      const fs::path& output,
                      bool folder,
                      const Protected& p) {
    for (const fs::path& f : p.files) {
        if (sameFile(written, f)) {
            return refused(output, written == output ? "is the input " + f.string()
                                                     : "would replace " + written.string() +
                                                           ", which the input reads");
        }
        if (folder && isInside(f, written))
            return refused(output, "would replace the folder holding " + f.string());
    }
    for (const fs::path& d : p.folders) {
        if (sameFile(written, d))
            return refused(output, "is the input folder " + d.string());
        if (isInside(written, d))
            return refused(output, "is inside the input folder " + d.string());
        if (folder && isInside(d, written))
            return refused(output, "would replace the folder holding " + d.string());
    }
    for (const fs::path& g : p.globs) {
        const fs::path dir = g.has_parent_path() ? g.parent_path() : fs::path(".");
        const fs::path parent = written.has_parent_path() ? written.parent_path() : fs::path(".");
        if (sameFile(parent, dir) &&
            ::fnmatch(g.filename().c_str(), written.filename().c_str(), 0) == 0) {
            return refused(output, "matches the input " + g.string());
        }
    }
    return {};
}

}  // namespace

std::optional<std::vector<fs::path>> detachedDataFiles(const fs::path& header) {
    const auto field = findField(headerLines(header));
    if (!field)
        return std::vector<fs::path>{};
    const std::vector<std::string_view> words = splitWords(field->value);
    if (words.empty() || equalsIgnoreCase(words[0], "LOCAL"))
        return std::vector<fs::path>{};
    std::vector<fs::path> files;
    if (equalsIgnoreCase(words[0], "LIST")) {
        for (const std::string& name : field->following) files.push_back(resolved(header, name));
        return files;
    }
    if (field->value.find('%') != std::string::npos && words.size() >= 4) {
        auto first = parseInt(words[1]), last = parseInt(words[2]), step = parseInt(words[3]);
        if (!first || !last || !step || *step == 0)
            return std::nullopt;
        auto names = expandFilePattern(words[0], *first, *last, *step, 65536, header);
        if (!names)
            return std::nullopt;
        for (const std::string& name : *names) files.push_back(resolved(header, name));
        return files;
    }
    files.push_back(resolved(header, field->value));
    return files;
}

bool isMetaImageDataFileOf(const fs::path& header, const fs::path& data) {
    const std::string stem = header.stem().string() + ".";
    const std::string name = data.filename().string();
    if (name.size() != stem.size() + 16 + 4 || name.compare(0, stem.size(), stem) != 0 ||
        name.compare(name.size() - 4, 4, ".raw") != 0 ||
        data.parent_path() != header.parent_path()) {
        return false;
    }
    return name.find_first_not_of("0123456789abcdef", stem.size()) == stem.size() + 16;
}

std::vector<fs::path> filesWrittenFor(const fs::path& output) {
    std::vector<fs::path> files{output};
    if (toLower(output.extension().string()) == ".mhd") {
        if (auto data = detachedDataFiles(output);
            data && data->size() == 1 && isMetaImageDataFileOf(output, data->front()))
            files.push_back(data->front());
    }
    return files;
}

Result<void> checkOutputs(const std::vector<fs::path>& inputs,
                          const std::vector<OutputPath>& outputs) {
    const Protected p = protectedBy(inputs);
    std::error_code ec;
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const OutputPath& o = outputs[i];
        if (o.path.empty())
            continue;
        for (std::size_t j = 0; j < i; ++j) {
            const fs::path& other = outputs[j].path;
            if (other.empty())
                continue;
            const fs::path a = fs::weakly_canonical(fs::absolute(o.path, ec), ec);
            const fs::path b = fs::weakly_canonical(fs::absolute(other, ec), ec);
            if (a == b || sameFile(o.path, other)) {
                return makeError(ErrorCode::InvalidArgument,
                                 "is given for two outputs; one would overwrite the other", o.path);
            }
            // A file inside a folder output would be swept away with it (or block its swap).
            if ((outputs[j].folder && lexicallyInside(a, b)) ||
                (o.folder && lexicallyInside(b, a))) {
                return makeError(ErrorCode::InvalidArgument,
                                 "is inside the folder of another output", o.path);
            }
        }
        if (!o.folder && fs::is_directory(o.path, ec)) {
            return makeError(ErrorCode::InvalidArgument, "is a folder; expected a file name",
                             o.path);
        }
        for (const fs::path& written :
             o.folder ? std::vector<fs::path>{o.path} : filesWrittenFor(o.path)) {
            LUCENT_TRY(checkOne(written, o.path, o.folder, p));
        }
    }
    return {};
}

Result<void> checkOutputExtension(const fs::path& output,
                                  std::initializer_list<std::string_view> extensions,
                                  std::string_view format) {
    struct stat st {};
    if (::stat(output.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)))
        return {};
    const std::string name = toLower(output.filename().string());
    std::string list;
    for (std::string_view ext : extensions) {
        if (name.size() > ext.size() &&
            name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
            return {};
        list += (list.empty() ? "" : ", ") + std::string(ext);
    }
    return makeError(ErrorCode::InvalidArgument,
                     "writes " + std::string(format) + "; the file name must end in " + list,
                     output);
}

}  // namespace lucent::io
