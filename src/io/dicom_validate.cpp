// A structural check of a DICOM file before GDCM reads it (PS3.5 7.1-7.5): every element,
// sequence item and pixel-data fragment must lie inside the file. The Debian GDCM 3.0 build
// keeps its assert()s, and those abort the process on truncated or inconsistent streams, so
// such files are refused here with a clear error instead.
#include <gdcmTransferSyntax.h>
#include <lucent/io/inflate.h>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "io/dicom_internal.h"
#include "io/header_tokens.h"

namespace lucent::io::dicom {

namespace {

constexpr int kMaxDepth = 12;
constexpr std::int64_t kMaxElements = 2'000'000;

class ByteSource {
public:
    explicit ByteSource(const Source& s) : mem_(s.memory.get()) {
        if (!mem_)
            file_.open(s.path, std::ios::binary);
    }
    bool read(std::uint64_t offset, void* dst, std::size_t n) {
        if (mem_) {
            if (offset + n > mem_->size())
                return false;
            std::memcpy(dst, mem_->data() + offset, n);
            return true;
        }
        file_.clear();
        file_.seekg(std::streamoff(offset));
        file_.read(static_cast<char*>(dst), std::streamsize(n));
        return file_.gcount() == std::streamsize(n);
    }
    std::string readString(std::uint64_t offset, std::size_t n) {
        std::string s(n, '\0');
        if (!read(offset, s.data(), n))
            return {};
        while (!s.empty() && (s.back() == '\0' || s.back() == ' ')) s.pop_back();
        return s;
    }

private:
    const std::string* mem_ = nullptr;
    std::ifstream file_;
};

bool isKnownVr(const char* vr) {
    static const char* const kVrs[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD",
                                       "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV", "OW",
                                       "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC",
                                       "UI", "UL", "UN", "UR", "US", "UT", "UV"};
    for (const char* v : kVrs) {
        if (vr[0] == v[0] && vr[1] == v[1])
            return true;
    }
    return false;
}

std::string hex4(std::uint32_t v) {
    char buf[8];
    std::snprintf(buf, sizeof(buf), "%04x", unsigned(v & 0xffff));
    return buf;
}

bool hasLongLength(const char* vr) {
    static const char* const kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                        "SV", "UC", "UN", "UR", "UT", "UV"};
    for (const char* v : kLong) {
        if (vr[0] == v[0] && vr[1] == v[1])
            return true;
    }
    return false;
}

// The VR of the attributes GDCM reads through gdcm::Attribute while building the image
// (PixmapReader, ImageHelper): Attribute asserts that an explicit VR is compatible (equal, or UN).
const char* expectedVr(std::uint32_t g, std::uint32_t e) {
    struct Entry {
        std::uint16_t g, e;
        const char* vr;
    };
    static const Entry kTable[] = {
        {0x0028, 0x0002, "US"}, {0x0028, 0x0006, "US"}, {0x0028, 0x0008, "IS"},
        {0x0028, 0x0010, "US"}, {0x0028, 0x0011, "US"}, {0x0028, 0x0030, "DS"},
        {0x0028, 0x0034, "IS"}, {0x0028, 0x0100, "US"}, {0x0028, 0x0101, "US"},
        {0x0028, 0x0102, "US"}, {0x0028, 0x0103, "US"}, {0x0028, 0x1052, "DS"},
        {0x0028, 0x1053, "DS"}, {0x0018, 0x0050, "DS"}, {0x0018, 0x0088, "DS"},
        {0x0018, 0x1164, "DS"}, {0x0020, 0x0032, "DS"}, {0x0020, 0x0037, "DS"},
        {0x3004, 0x000c, "DS"},
    };
    for (const Entry& t : kTable) {
        if (t.g == g && t.e == e)
            return t.vr;
    }
    return nullptr;
}

struct Walker {
    ByteSource& src;
    std::uint64_t size;
    bool explicitVr = true;
    bool bigEndian = false;
    std::int64_t elements = 0;
    std::string problem{};
    std::uint64_t problemAt = 0;
    PixelDataExtent pixelData{};
    bool rle = false;             // RLE Lossless: check each frame's RLE header
    bool countFragments = false;  // walking the top-level PixelData's fragments
    std::int64_t pixelItems = 0;

    std::uint32_t u16(const unsigned char* p) const {
        return bigEndian ? (std::uint32_t(p[0]) << 8) | p[1]
                         : std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8);
    }
    std::uint32_t u32(const unsigned char* p) const {
        return bigEndian ? (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) |
                               (std::uint32_t(p[2]) << 8) | p[3]
                         : std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) |
                               (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[3]) << 24);
    }
    bool fail(const std::string& what, std::uint64_t at) {
        problem = what;
        problemAt = at;
        return false;
    }

    // Items of a sequence (or fragments of encapsulated pixel data) from pos until the
    // sequence delimiter (undefined length) or end.
    bool walkItems(
        std::uint64_t& pos, std::uint64_t end, bool undefined, int depth, bool fragments) {
        std::int64_t index = 0;
        while (undefined || pos < end) {
            unsigned char h[8];
            if (pos + 8 > size || !src.read(pos, h, 8))
                return fail("sequence runs past the end of the file", pos);
            const std::uint32_t g = u16(h), e = u16(h + 2), len = u32(h + 4);
            pos += 8;
            if (g != 0xfffe)
                return fail("expected a sequence item", pos - 8);
            if (e == 0xe0dd) {
                // PS3.5 7.5: its length is 0; GDCM reads any other as a value and allocates it.
                return len == 0 ? true : fail("sequence delimiter with a non-zero length", pos - 8);
            }
            if (e != 0xe000)
                return fail("unexpected delimiter in a sequence", pos - 8);
            if (++elements > kMaxElements)
                return fail("too many elements", pos);
            if (len == 0xffffffffu) {
                if (fragments)
                    return fail("pixel data fragment of undefined length", pos - 8);
                if (!walkDataSet(pos, size, true, depth + 1))
                    return false;
            } else {
                if (pos + len > size || (!undefined && pos + len > end)) {
                    return fail("sequence item runs past the end of the file", pos - 8);
                }
                // The first item is the Basic Offset Table, not a frame's data.
                if (fragments && countFragments && pixelItems++ > 0) {
                    ++pixelData.fragments;
                    pixelData.bytes += len;
                }
                // The first item is the Basic Offset Table; each later one an RLE frame.
                if (fragments && rle && index++ > 0 && !rleHeaderOk(pos, len)) {
                    return fail("RLE fragment header is invalid (segment count or offsets)",
                                pos - 8);
                }
                if (!fragments) {
                    std::uint64_t inner = pos;
                    if (!walkDataSet(inner, pos + len, false, depth + 1))
                        return false;
                }
                pos += len;
            }
        }
        return true;
    }

    // PS3.5 G.5: a 64-byte header of 16 little-endian UL, the segment count (1..15) and the
    // segment offsets, increasing and inside the fragment. GDCM's RLECodec trusts them all.
    bool rleHeaderOk(std::uint64_t pos, std::uint64_t len) {
        unsigned char hd[64];
        if (len < 64 || !src.read(pos, hd, 64))
            return false;
        auto le32 = [&](int i) {
            const unsigned char* p = hd + 4 * i;
            return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
                   (std::uint32_t(p[3]) << 24);
        };
        const std::uint32_t count = le32(0);
        if (count < 1 || count > 15)
            return false;
        std::uint32_t previous = 63;
        for (std::uint32_t i = 1; i <= count; ++i) {
            const std::uint32_t offset = le32(int(i));
            if (offset <= previous || offset >= len)
                return false;
            previous = offset;
        }
        return true;
    }

    // The value prefixes GDCM's PixmapReader accepts for (0008,0010).
    bool recognitionCodeOk(std::uint64_t pos, std::uint64_t len, std::uint64_t end) {
        if (len == 0xffffffffu || pos + len > end)
            return false;
        const std::string v = src.readString(pos, std::size_t(std::min<std::uint64_t>(len, 8)));
        return v.rfind("ACR-NEMA", 0) == 0 || v.rfind("ACRNEMA", 0) == 0 ||
               v.rfind("MIPS 2.0", 0) == 0;
    }

    // Elements from pos to end (or to an item delimiter when undefined).
    bool walkDataSet(std::uint64_t& pos, std::uint64_t end, bool untilDelimiter, int depth) {
        if (depth > kMaxDepth)
            return fail("sequences nested too deeply", pos);
        while (pos < end) {
            if (++elements > kMaxElements)
                return fail("too many elements", pos);
            unsigned char h[12];
            if (pos + 8 > end || !src.read(pos, h, 8))
                return fail("element header cut off", pos);
            const std::uint64_t start = pos;
            const std::uint32_t g = u16(h), e = u16(h + 2);
            if (g == 0xfffe) {
                if (e == 0xe00d && untilDelimiter) {
                    if (u32(h + 4) != 0)
                        return fail("item delimiter with a non-zero length", pos);
                    pos += 8;
                    return true;
                }
                return fail("unexpected item tag in a data set", pos);
            }
            std::uint64_t len = 0;
            bool sequence = false;
            const bool explicitHere = explicitVr && g != 0xfffe;
            char vr[2] = {char(h[4]), char(h[5])};
            if (explicitHere) {
                if (!isKnownVr(vr))
                    return fail("invalid VR", pos + 4);
                const char* want = expectedVr(g, e);
                if (want && !(vr[0] == want[0] && vr[1] == want[1]) &&
                    !(vr[0] == 'U' && vr[1] == 'N')) {
                    return fail("(" + hex4(g) + "," + hex4(e) + ") has VR " + std::string(vr, 2) +
                                    ", not " + want,
                                pos);
                }
                if (hasLongLength(vr)) {
                    if (pos + 12 > end || !src.read(pos + 8, h + 8, 4))
                        return fail("element header cut off", pos);
                    len = u32(h + 8);
                    pos += 12;
                } else {
                    len = u16(h + 6);
                    pos += 8;
                }
                sequence = vr[0] == 'S' && vr[1] == 'Q';
            } else {
                len = u32(h + 4);
                pos += 8;
            }
            if (depth == 0 && g == 0x0008 && e == 0x0010 && len != 0 &&
                !recognitionCodeOk(pos, len, end)) {
                // GDCM's PixmapReader asserts that a RecognitionCode names ACR-NEMA.
                return fail("RecognitionCode (0008,0010) is not an ACR-NEMA one", start);
            }
            // Encapsulated pixel data, also inside an icon image sequence.
            const bool pixelLike =
                (g == 0x7fe0 && e == 0x0010) ||
                (explicitHere && (vr[0] == 'O' && (vr[1] == 'B' || vr[1] == 'W')));
            const bool topPixelData = depth == 0 && g == 0x7fe0 && e == 0x0010;
            if (topPixelData) {
                this->pixelData = {};
                this->pixelData.present = true;
                if (len != 0xffffffffu)
                    this->pixelData.bytes = len;
            }
            if (len == 0xffffffffu) {
                // Only PixelData itself may be encapsulated (also in an icon image sequence):
                // GDCM asserts on an undefined-length OB/OW under any other tag.
                const bool pixelTag = g == 0x7fe0 && e == 0x0010;
                const bool un = explicitHere && vr[0] == 'U' && vr[1] == 'N';
                const bool obOw = explicitHere && vr[0] == 'O' && (vr[1] == 'B' || vr[1] == 'W');
                if (pixelTag && (!explicitHere || obOw || un)) {
                    countFragments = topPixelData;
                    pixelItems = 0;
                    const bool ok = walkItems(pos, size, true, depth, true);
                    countFragments = false;
                    if (!ok)
                        return false;
                    if (topPixelData)
                        this->pixelData.encapsulated = true;
                } else if (!pixelTag && (sequence || !explicitHere || un)) {
                    if (!walkItems(pos, size, true, depth, false))
                        return false;
                } else {
                    return fail("undefined length on a non-sequence element", start);
                }
                continue;
            }
            if (pos + len > end) {
                return fail(pixelLike ? "PixelData runs past the end of the file"
                                      : "element value runs past the end of the file",
                            start);
            }
            if (sequence) {
                std::uint64_t inner = pos;
                if (!walkItems(inner, pos + len, false, depth, false))
                    return false;
            }
            pos += len;
        }
        if (untilDelimiter)
            return fail("item without a delimiter", pos);
        return true;
    }
};

// The data set of a Deflated Explicit VR Little Endian file (PS3.5 A.5: raw deflate from
// byte `from` on), at most maxBytes of it.
Result<std::string> inflateDataSet(const Source& source,
                                   std::uint64_t from,
                                   std::uint64_t maxBytes) {
    const auto open = [&]() -> Result<Inflater> {
        if (!source.memory)
            return Inflater::fromFile(source.path, from, DeflateWrapper::Raw);
        const auto* bytes = reinterpret_cast<const std::byte*>(source.memory->data());
        return Inflater::fromMemory(std::span(bytes, source.memory->size()).subspan(from),
                                    DeflateWrapper::Raw, source.path);
    };
    LUCENT_ASSIGN_OR_RETURN(Inflater in, open());
    return inflateAllToString(in, maxBytes, "deflated data set");
}

// The data set encoding GDCM's FileMetaInformation::ReadCompat guesses from the first element
// of a file without (usable) meta information; the walk must use the same one, or an element
// length it sees as small is gigabytes to GDCM.
Result<std::string> guessEncoding(const unsigned char* h) {
    const std::uint32_t g = std::uint32_t(h[0]) | (std::uint32_t(h[1]) << 8);
    const std::uint32_t e = std::uint32_t(h[2]) | (std::uint32_t(h[3]) << 8);
    const char vr[2] = {char(h[4]), char(h[5])};
    const bool explicitVr = isKnownVr(vr);
    const char* const kImplicitLe = "1.2.840.10008.1.2";
    const char* const kExplicitLe = "1.2.840.10008.1.2.1";
    const char* const kExplicitBe = "1.2.840.10008.1.2.2";
    if (g == 0x0008 || (g != 0x0800 && e == 0x0010))
        return std::string(explicitVr ? kExplicitLe : kImplicitLe);
    if (g == 0x0800) {
        if (explicitVr)
            return std::string(kExplicitBe);
        return makeError(ErrorCode::Unsupported,
                         "implicit VR big endian (ACR-NEMA) is not supported", "");
    }
    if (explicitVr)
        return std::string(g > 0xff || e > 0xff ? kExplicitBe : kExplicitLe);
    const std::uint32_t vl = std::uint32_t(h[4]) | (std::uint32_t(h[5]) << 8) |
                             (std::uint32_t(h[6]) << 16) | (std::uint32_t(h[7]) << 24);
    if (g == 0 && e == 0 && vl == 4)
        return std::string(kImplicitLe);
    return makeError(ErrorCode::InvalidFormat,
                     "not a DICOM file (no encoding fits its first element)", "");
}

// Group 0002 at the start of a file without preamble, explicit or implicit VR (GDCM decides
// by the first element's VR bytes). Leaves pos at the first data set element and the
// transfer syntax in st if the group names one GDCM knows.
Result<void> walkBareMeta(ByteSource& src,
                          std::uint64_t size,
                          const std::string& path,
                          std::uint64_t& pos,
                          Structure& st) {
    unsigned char h[12];
    if (!src.read(0, h, 8))
        return makeError(ErrorCode::InvalidFormat, "too short for DICOM", path);
    const char vr0[2] = {char(h[4]), char(h[5])};
    const bool explicitVr = isKnownVr(vr0);
    std::string ts;
    pos = 0;
    while (true) {
        if (pos + 8 > size || !src.read(pos, h, 4)) {
            return makeError(ErrorCode::Truncated, "no data set after the file meta information",
                             path);
        }
        if ((std::uint32_t(h[0]) | (std::uint32_t(h[1]) << 8)) != 0x0002)
            break;
        const std::uint32_t e = std::uint32_t(h[2]) | (std::uint32_t(h[3]) << 8);
        const std::uint64_t start = pos;
        src.read(pos, h, 8);
        std::uint64_t length = 0;
        if (explicitVr) {
            const char vr[2] = {char(h[4]), char(h[5])};
            if (!isKnownVr(vr) || (vr[0] == 'S' && vr[1] == 'Q')) {
                return makeError(ErrorCode::InvalidFormat,
                                 "invalid VR in the file meta information", path,
                                 std::int64_t(pos));
            }
            if (hasLongLength(vr)) {
                if (pos + 12 > size || !src.read(pos, h, 12)) {
                    return makeError(ErrorCode::Truncated, "file meta information is cut off", path,
                                     std::int64_t(start));
                }
                length = std::uint32_t(h[8]) | (std::uint32_t(h[9]) << 8) |
                         (std::uint32_t(h[10]) << 16) | (std::uint32_t(h[11]) << 24);
                pos += 12;
            } else {
                length = std::uint32_t(h[6]) | (std::uint32_t(h[7]) << 8);
                pos += 8;
            }
        } else {
            length = std::uint32_t(h[4]) | (std::uint32_t(h[5]) << 8) |
                     (std::uint32_t(h[6]) << 16) | (std::uint32_t(h[7]) << 24);
            pos += 8;
        }
        if (length == 0xffffffffu || pos + length > size) {
            return makeError(ErrorCode::Truncated, "file meta information is cut off", path,
                             std::int64_t(start));
        }
        if (e == 0x0010)
            ts = src.readString(pos, std::size_t(std::min<std::uint64_t>(length, 64)));
        pos += length;
    }
    // An unknown UID makes GDCM fail (explicit) or guess from the next element (implicit).
    if (gdcm::TransferSyntax::GetTSType(ts.c_str()) != gdcm::TransferSyntax::TS_END) {
        st.transferSyntax = ts;
    } else if (explicitVr) {
        return makeError(ErrorCode::Unsupported,
                         "transfer syntax \"" + ts + "\" is not one Lucent can read", path);
    } else {
        // The loop above left 8 bytes of the next element readable.
        src.read(pos, h, 8);
        const char vr[2] = {char(h[4]), char(h[5])};
        st.transferSyntax = isKnownVr(vr) ? "1.2.840.10008.1.2.1" : "1.2.840.10008.1.2";
    }
    return {};
}

}  // namespace

Result<Structure> validateStructure(const Source& source,
                                    std::uint64_t size,
                                    std::uint64_t maxBytes) {
    ByteSource src(source);
    Structure st;
    Walker w{src, size};
    std::uint64_t pos = 0;
    unsigned char head[132] = {};
    const bool preamble =
        size >= 132 && src.read(0, head, 132) && std::memcmp(head + 128, "DICM", 4) == 0;
    if (preamble) {
        st.hasMeta = true;
        pos = 132;
        unsigned char first[2];
        if (size < 136 || !src.read(pos, first, 2) || (first[0] | (first[1] << 8)) != 0x0002) {
            // GDCM then guesses the encoding from the first element (big endian when its group
            // or element exceeds 0xff), which the walk below cannot know: refuse the guess.
            return makeError(ErrorCode::Unsupported,
                             "no file meta information (group 0002) after the DICM prefix; the "
                             "encoding is ambiguous",
                             source.path);
        }
        // File meta group: always explicit VR little endian.
        while (pos + 8 <= size) {
            unsigned char h[8];
            if (!src.read(pos, h, 8))
                break;
            const std::uint32_t g = w.u16(h), e = w.u16(h + 2);
            if (g != 0x0002)
                break;
            std::uint64_t start = pos;
            std::uint64_t length = 0;
            const char vr[2] = {char(h[4]), char(h[5])};
            if (!isKnownVr(vr)) {
                return makeError(ErrorCode::InvalidFormat,
                                 "invalid VR in the file meta information", source.path,
                                 std::int64_t(pos));
            }
            if (hasLongLength(vr)) {
                unsigned char l[4];
                if (!src.read(pos + 8, l, 4))
                    break;
                length = w.u32(l);
                pos += 12;
            } else {
                length = w.u16(h + 6);
                pos += 8;
            }
            if (length == 0xffffffffu || pos + length > size) {
                return makeError(ErrorCode::Truncated, "file meta information is cut off",
                                 source.path, std::int64_t(start));
            }
            if (e == 0x0002)
                st.mediaStorageSopClass =
                    src.readString(pos, std::size_t(std::min<std::uint64_t>(length, 64)));
            if (e == 0x0010)
                st.transferSyntax =
                    src.readString(pos, std::size_t(std::min<std::uint64_t>(length, 64)));
            pos += length;
        }
        if (pos >= size) {
            return makeError(ErrorCode::Truncated, "no data set after the file meta information",
                             source.path);
        }
    } else {
        // No preamble: guess the encoding from the first element (as GDCM does).
        unsigned char h[8];
        if (size < 8 || !src.read(0, h, 8)) {
            return makeError(ErrorCode::InvalidFormat, "too short for DICOM", source.path);
        }
        if (w.u16(h) == 0x0002) {
            // A file meta group without preamble (GDCM's ReadCompat): GDCM asserts unless every
            // element lies inside the file and a data set element follows the group.
            LUCENT_TRY(walkBareMeta(src, size, source.path, pos, st));
        } else {
            // guessEncoding's errors carry no path: the file's is added.
            LUCENT_ASSIGN_OR_RETURN(st.transferSyntax,
                                    detail::withPath(guessEncoding(h), source.path));
        }
    }
    if (st.mediaStorageSopClass == "1.2.840.10008.1.3.10")
        return st;  // directory: not read
    if (st.transferSyntax == "1.2.840.10008.1.2.1.99") {
        // Deflated: check the inflated data set the same way.
        auto inflated = inflateDataSet(source, pos, maxBytes);
        if (!inflated) {
            Error e = std::move(inflated).error();
            e.byteOffset = std::int64_t(pos);
            return e;
        }
        Source inner{source.path, std::make_shared<const std::string>(std::move(*inflated))};
        ByteSource innerSrc(inner);
        Walker iw{innerSrc, inner.memory->size()};
        std::uint64_t ipos = 0;
        if (!iw.walkDataSet(ipos, inner.memory->size(), false, 0)) {
            return makeError(ErrorCode::InvalidFormat, "deflated data set: " + iw.problem,
                             source.path);
        }
        st.pixelData = iw.pixelData;
        return st;
    }
    w.explicitVr = st.transferSyntax != "1.2.840.10008.1.2";
    w.bigEndian = st.transferSyntax == "1.2.840.10008.1.2.2";
    w.rle = st.transferSyntax == "1.2.840.10008.1.2.5";
    if (!w.walkDataSet(pos, size, false, 0)) {
        const bool cut = w.problem.find("past the end") != std::string::npos ||
                         w.problem.find("cut off") != std::string::npos ||
                         w.problem.find("without a delimiter") != std::string::npos;
        return makeError(cut ? ErrorCode::Truncated : ErrorCode::InvalidFormat, w.problem,
                         source.path, std::int64_t(w.problemAt));
    }
    st.pixelData = w.pixelData;
    return st;
}

}  // namespace lucent::io::dicom
