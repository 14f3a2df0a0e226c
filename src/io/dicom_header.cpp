// DICOM header reading through GDCM: reads up to PixelData and keeps only the fields the
// volume assembly needs (never patient-identifying ones).
#include <gdcmReader.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <lucent/io/dicom.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>

#include "io/dicom_internal.h"

namespace lucent::io {

namespace fs = std::filesystem;

bool isDicomFile(const fs::path& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
        return false;
    std::ifstream in(path, std::ios::binary);
    unsigned char head[132] = {};
    in.read(reinterpret_cast<char*>(head), sizeof(head));
    const auto got = in.gcount();
    if (got >= 132 && std::memcmp(head + 128, "DICM", 4) == 0)
        return true;
    if (got < 8)
        return false;
    // No preamble: a data set starting with group 0x0002 or 0x0008, either byte order, with
    // an element number that is small (the first elements of those groups).
    const unsigned groupLe = head[0] | (head[1] << 8);
    const unsigned groupBe = (head[0] << 8) | head[1];
    const unsigned elemLe = head[2] | (head[3] << 8);
    const unsigned elemBe = (head[2] << 8) | head[3];
    const bool le = (groupLe == 0x0002 || groupLe == 0x0008) && elemLe < 0x0100;
    const bool be = (groupBe == 0x0002 || groupBe == 0x0008) && elemBe < 0x0100;
    return le || be;
}

}  // namespace lucent::io

namespace lucent::io::dicom {

std::unique_ptr<std::istringstream> attachSource(gdcm::Reader& reader, const Source& source) {
    if (!source.memory) {
        reader.SetFileName(source.path.string().c_str());
        return nullptr;
    }
    auto stream = std::make_unique<std::istringstream>(*source.memory);
    reader.SetStream(*stream);
    return stream;
}

namespace {

const gdcm::Tag kPixelData(0x7fe0, 0x0010);

std::string trimmed(const char* p, std::size_t n) {
    std::string s(p, n);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && s[b] == ' ') ++b;
    return s.substr(b);
}

std::optional<std::string> getString(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    if (!ds.FindDataElement(tag))
        return std::nullopt;
    const gdcm::DataElement& de = ds.GetDataElement(tag);
    const gdcm::ByteValue* bv = de.GetByteValue();
    if (!bv || !bv->GetPointer())
        return std::nullopt;
    return trimmed(bv->GetPointer(), bv->GetLength());
}

// A backslash-separated list of decimal strings (DS / IS). Unparseable entries become NaN so
// that geometry validation reports them.
std::vector<double> getNumbers(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    std::vector<double> out;
    auto s = getString(ds, tag);
    if (!s || s->empty())
        return out;
    std::size_t start = 0;
    while (start <= s->size() && out.size() < 64) {
        std::size_t end = s->find('\\', start);
        if (end == std::string::npos)
            end = s->size();
        std::string item = trimmed(s->data() + start, end - start);
        char* stop = nullptr;
        double v = std::strtod(item.c_str(), &stop);
        if (item.empty() || stop != item.c_str() + item.size())
            v = std::nan("");
        out.push_back(v);
        start = end + 1;
    }
    return out;
}

// US: two bytes in host order (GDCM swaps big-endian data sets when it reads them).
std::optional<int> getUShort(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    if (!ds.FindDataElement(tag))
        return std::nullopt;
    const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
    if (!bv || !bv->GetPointer() || bv->GetLength() < 2)
        return std::nullopt;
    std::uint16_t v = 0;
    std::memcpy(&v, bv->GetPointer(), 2);
    return int(v);
}

std::optional<double> getNumber(const gdcm::DataSet& ds, const gdcm::Tag& tag) {
    auto v = getNumbers(ds, tag);
    if (v.empty())
        return std::nullopt;
    return v[0];
}

// The first item's nested data set of a sequence, or nullptr.
const gdcm::DataSet* firstItem(const gdcm::DataSet& ds,
                               const gdcm::Tag& tag,
                               gdcm::SmartPointer<gdcm::SequenceOfItems>& keep) {
    if (!ds.FindDataElement(tag))
        return nullptr;
    keep = ds.GetDataElement(tag).GetValueAsSQ();
    if (!keep || keep->GetNumberOfItems() < 1)
        return nullptr;
    return &keep->GetItem(1).GetNestedDataSet();
}

// Functional-group macros of enhanced objects (PS3.3 C.7.6.16): a sub-sequence inside the
// shared group, or else inside the first per-frame item.
const gdcm::DataSet* functionalGroup(const gdcm::DataSet& ds,
                                     const gdcm::Tag& macro,
                                     std::vector<gdcm::SmartPointer<gdcm::SequenceOfItems>>& keep) {
    for (const gdcm::Tag& group : {gdcm::Tag(0x5200, 0x9229), gdcm::Tag(0x5200, 0x9230)}) {
        keep.emplace_back();
        const gdcm::DataSet* g = firstItem(ds, group, keep.back());
        if (!g)
            continue;
        keep.emplace_back();
        const gdcm::DataSet* m = firstItem(*g, macro, keep.back());
        if (m)
            return m;
    }
    return nullptr;
}

std::optional<Vec3d> toVec3(const std::vector<double>& v) {
    if (v.size() < 3)
        return std::nullopt;
    return Vec3d{v[0], v[1], v[2]};
}

void readGeometry(const gdcm::DataSet& ds, FileHeader& h) {
    const gdcm::Tag kIop(0x0020, 0x0037), kIpp(0x0020, 0x0032), kSpacing(0x0028, 0x0030);
    auto iop = getNumbers(ds, kIop);
    if (iop.size() >= 6)
        h.orientation = std::array<double, 6>{iop[0], iop[1], iop[2], iop[3], iop[4], iop[5]};
    h.position = toVec3(getNumbers(ds, kIpp));
    auto ps = getNumbers(ds, kSpacing);
    if (ps.size() < 2)
        ps = getNumbers(ds, gdcm::Tag(0x0018, 0x1164));  // ImagerPixelSpacing
    if (ps.size() >= 2)
        h.pixelSpacing = std::array<double, 2>{ps[0], ps[1]};
    h.sliceThickness = getNumber(ds, gdcm::Tag(0x0018, 0x0050)).value_or(0);
    h.spacingBetweenSlices = getNumber(ds, gdcm::Tag(0x0018, 0x0088)).value_or(0);
    if (auto s = getNumber(ds, gdcm::Tag(0x0028, 0x1053)))
        h.slope = *s;
    if (auto i = getNumber(ds, gdcm::Tag(0x0028, 0x1052)))
        h.intercept = *i;

    // Enhanced multi-frame objects keep these in functional groups.
    std::vector<gdcm::SmartPointer<gdcm::SequenceOfItems>> keep;
    if (const gdcm::DataSet* po = functionalGroup(ds, gdcm::Tag(0x0020, 0x9116), keep)) {
        auto v = getNumbers(*po, kIop);
        if (v.size() >= 6)
            h.orientation = std::array<double, 6>{v[0], v[1], v[2], v[3], v[4], v[5]};
    }
    if (const gdcm::DataSet* pm = functionalGroup(ds, gdcm::Tag(0x0028, 0x9110), keep)) {
        auto v = getNumbers(*pm, kSpacing);
        if (v.size() >= 2)
            h.pixelSpacing = std::array<double, 2>{v[0], v[1]};
        if (auto t = getNumber(*pm, gdcm::Tag(0x0018, 0x0050)))
            h.sliceThickness = *t;
        if (auto t = getNumber(*pm, gdcm::Tag(0x0018, 0x0088)))
            h.spacingBetweenSlices = *t;
    }
    if (const gdcm::DataSet* pv = functionalGroup(ds, gdcm::Tag(0x0028, 0x9145), keep)) {
        if (auto s = getNumber(*pv, gdcm::Tag(0x0028, 0x1053)))
            h.slope = *s;
        if (auto i = getNumber(*pv, gdcm::Tag(0x0028, 0x1052)))
            h.intercept = *i;
    }

    // Per-frame positions (PlanePositionSequence in each per-frame item).
    const gdcm::Tag kPerFrame(0x5200, 0x9230), kPlanePosition(0x0020, 0x9113);
    if (h.frames > 1 && ds.FindDataElement(kPerFrame)) {
        auto sq = ds.GetDataElement(kPerFrame).GetValueAsSQ();
        if (sq && std::int64_t(sq->GetNumberOfItems()) == h.frames) {
            h.framePositions.resize(std::size_t(h.frames));
            for (std::int64_t f = 0; f < h.frames; ++f) {
                const gdcm::DataSet& item = sq->GetItem(std::size_t(f) + 1).GetNestedDataSet();
                gdcm::SmartPointer<gdcm::SequenceOfItems> pp;
                if (const gdcm::DataSet* p = firstItem(item, kPlanePosition, pp)) {
                    h.framePositions[std::size_t(f)] = toVec3(getNumbers(*p, kIpp));
                }
            }
            if (!h.position)
                h.position = h.framePositions[0];
        }
    }
}

Result<FileHeader> readHeaderImpl(const Source& source, std::uint64_t maxBytes) {
    std::uint64_t size = 0;
    if (source.memory) {
        size = source.memory->size();
    } else {
        std::error_code ec;
        size = fs::file_size(source.path, ec);
        if (ec)
            return makeError(ErrorCode::Io, "cannot read: " + ec.message(), source.path);
    }
    LUCENT_ASSIGN_OR_RETURN(const auto structure, validateStructure(source, size, maxBytes));
    if (structure.mediaStorageSopClass == "1.2.840.10008.1.3.10") {
        FileHeader dir;
        dir.source = source;
        dir.sopClassUid = structure.mediaStorageSopClass;
        return dir;
    }
    // A transfer syntax GDCM does not know (exit 3): the data set encoding cannot even be guessed.
    const std::string& ts = structure.transferSyntax;
    if (!ts.empty() &&
        gdcm::TransferSyntax::GetTSType(ts.c_str()) == gdcm::TransferSyntax::TS_END) {
        return makeError(ErrorCode::Unsupported,
                         "transfer syntax \"" + ts + "\" is not one Lucent can read", source.path);
    }

    gdcm::Reader reader;
    const auto stream = attachSource(reader, source);
    if (!reader.ReadUpToTag(kPixelData, {kPixelData})) {
        return makeError(ErrorCode::InvalidFormat, "not a readable DICOM file", source.path);
    }
    const gdcm::File& file = reader.GetFile();
    const gdcm::DataSet& ds = file.GetDataSet();
    FileHeader h;
    h.source = source;
    h.transferSyntax = file.GetHeader().GetDataSetTransferSyntax().GetString()
                           ? file.GetHeader().GetDataSetTransferSyntax().GetString()
                           : "";
    // A UID GDCM does not know: keep the file's own, for the "not supported" message.
    if (h.transferSyntax.empty())
        h.transferSyntax = structure.transferSyntax;
    h.sopClassUid = getString(ds, gdcm::Tag(0x0008, 0x0016)).value_or("");
    if (h.sopClassUid.empty()) {
        if (auto ms = getString(file.GetHeader(), gdcm::Tag(0x0002, 0x0002)))
            h.sopClassUid = *ms;
    }
    h.seriesUid = getString(ds, gdcm::Tag(0x0020, 0x000e)).value_or("");
    h.modality = getString(ds, gdcm::Tag(0x0008, 0x0060)).value_or("");
    h.description = getString(ds, gdcm::Tag(0x0008, 0x103e)).value_or("");
    h.studyUid = getString(ds, gdcm::Tag(0x0020, 0x000d)).value_or("");
    h.studyDescription = getString(ds, gdcm::Tag(0x0008, 0x1030)).value_or("");
    h.photometric = getString(ds, gdcm::Tag(0x0028, 0x0004)).value_or("MONOCHROME2");
    h.rows = getUShort(ds, gdcm::Tag(0x0028, 0x0010)).value_or(0);
    h.columns = getUShort(ds, gdcm::Tag(0x0028, 0x0011)).value_or(0);
    h.samplesPerPixel = getUShort(ds, gdcm::Tag(0x0028, 0x0002)).value_or(1);
    h.bitsAllocated = getUShort(ds, gdcm::Tag(0x0028, 0x0100)).value_or(0);
    h.bitsStored = getUShort(ds, gdcm::Tag(0x0028, 0x0101)).value_or(h.bitsAllocated);
    h.highBit = getUShort(ds, gdcm::Tag(0x0028, 0x0102)).value_or(h.bitsStored - 1);
    h.pixelRepresentation = getUShort(ds, gdcm::Tag(0x0028, 0x0103)).value_or(0);
    // IS is an integer string, but "nan" or 1e300 must not reach the int conversion (UB).
    const double instance = getNumber(ds, gdcm::Tag(0x0020, 0x0013)).value_or(0);
    h.instanceNumber = std::abs(instance) <= 2147483647.0 ? int(instance) : 0;
    if (auto nf = getNumber(ds, gdcm::Tag(0x0028, 0x0008))) {
        if (!std::isfinite(*nf) || *nf < 1 || *nf > 1e7) {
            return makeError(ErrorCode::InvalidFormat,
                             "NumberOfFrames " + std::to_string(*nf) + " is not in 1..1e7",
                             source.path);
        }
        h.frames = std::int64_t(*nf);
    }
    readGeometry(ds, h);

    // The header read stops in front of PixelData, or at the end of the file (position -1).
    const std::size_t pos = reader.GetStreamCurrentPosition();
    h.fileSize = size;
    h.pixelExtent = structure.pixelData;
    h.hasPixelData = pos != std::size_t(-1) && pos > 0 && std::uint64_t(pos) + 8 <= size &&
                     h.rows > 0 && h.columns > 0;
    if (h.hasPixelData && h.transferSyntax != "1.2.840.10008.1.2.1.99") {
        // Not deflated: the position is a file offset just past the PixelData element header
        // (12 bytes explicit VR, 8 implicit); check the tag is really there.
        const std::size_t from = pos >= 12 ? pos - 12 : 0;
        std::string bytes;
        if (source.memory) {
            bytes = source.memory->substr(from, pos + 4 - from);
        } else {
            std::ifstream in(source.path, std::ios::binary);
            in.seekg(std::streamoff(from));
            bytes.resize(pos + 4 - from);
            in.read(bytes.data(), std::streamsize(bytes.size()));
            bytes.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
        }
        const bool le = bytes.find(std::string("\xe0\x7f\x10\x00", 4)) != std::string::npos;
        const bool be = bytes.find(std::string("\x7f\xe0\x00\x10", 4)) != std::string::npos;
        h.hasPixelData = le || be;
        h.pixelDataOffset = pos;
    }
    return h;
}

}  // namespace

bool FileHeader::isDirectoryFile() const {
    // Media Storage Directory Storage: DICOMDIR and Philips DIRFILE.
    return sopClassUid == "1.2.840.10008.1.3.10";
}

void quietGdcm() {
    static std::once_flag once;
    std::call_once(once, [] {
        gdcm::Trace::SetDebug(false);
        gdcm::Trace::SetWarning(false);
        gdcm::Trace::SetError(false);
    });
}

std::vector<std::pair<std::string, std::string>> readPatientFields(const Source& source) {
    static const std::pair<const char*, gdcm::Tag> kFields[] = {
        {"PatientName", gdcm::Tag(0x0010, 0x0010)},
        {"PatientID", gdcm::Tag(0x0010, 0x0020)},
        {"PatientBirthDate", gdcm::Tag(0x0010, 0x0030)},
        {"PatientSex", gdcm::Tag(0x0010, 0x0040)},
        {"PatientAge", gdcm::Tag(0x0010, 0x1010)},
        {"StudyDate", gdcm::Tag(0x0008, 0x0020)},
        {"AccessionNumber", gdcm::Tag(0x0008, 0x0050)},
        {"InstitutionName", gdcm::Tag(0x0008, 0x0080)},
        {"ReferringPhysicianName", gdcm::Tag(0x0008, 0x0090)},
    };
    std::vector<std::pair<std::string, std::string>> out;
    try {
        gdcm::Reader reader;
        const auto stream = attachSource(reader, source);
        if (!reader.ReadUpToTag(kPixelData, {kPixelData}))
            return out;
        const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
        for (const auto& [keyword, tag] : kFields) {
            if (auto v = getString(ds, tag))
                out.emplace_back(keyword, *v);
        }
    } catch (const std::exception&) {
        // The header was read once already; a failure here only means no fields to show.
    }
    return out;
}

Result<FileHeader> readHeader(const Source& source, std::uint64_t maxBytes) {
    quietGdcm();
    try {
        return readHeaderImpl(source, maxBytes);
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        return makeError(ErrorCode::InvalidFormat, std::string("malformed DICOM: ") + e.what(),
                         source.path);
    } catch (...) {
        return makeError(ErrorCode::InvalidFormat, "malformed DICOM header", source.path);
    }
}

}  // namespace lucent::io::dicom
