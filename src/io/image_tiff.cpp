// TIFF slices through libtiff, opened over memory with TIFFClientOpenExt. Errors and warnings
// go to per-handle handlers (libtiff >= 4.5) that record the message instead of printing.
// One page (directory) is read per call; the header says how many pages the file holds so the
// stack reader can read every page of a multi-page file, or refuse one among single images.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/image_decode.h"

namespace lucent::io::detail {

namespace {

struct TiffMemory {
    const unsigned char* data = nullptr;
    std::uint64_t size = 0;
    std::uint64_t pos = 0;
    char message[200] = {};
};

tsize_t readProc(thandle_t handle, tdata_t buf, tsize_t n) {
    auto* m = static_cast<TiffMemory*>(handle);
    if (n <= 0 || m->pos >= m->size)
        return 0;
    const std::uint64_t count = std::min<std::uint64_t>(std::uint64_t(n), m->size - m->pos);
    std::memcpy(buf, m->data + m->pos, count);
    m->pos += count;
    return static_cast<tsize_t>(count);
}
tsize_t writeProc(thandle_t, tdata_t, tsize_t) {
    return 0;
}
toff_t seekProc(thandle_t handle, toff_t offset, int whence) {
    auto* m = static_cast<TiffMemory*>(handle);
    std::uint64_t base = 0;
    if (whence == SEEK_CUR)
        base = m->pos;
    if (whence == SEEK_END)
        base = m->size;
    if (offset > UINT64_MAX - base)
        return static_cast<toff_t>(-1);
    m->pos = base + offset;  // past the end is allowed; reads there return 0 bytes
    return m->pos;
}
int closeProc(thandle_t) {
    return 0;
}
toff_t sizeProc(thandle_t handle) {
    return static_cast<TiffMemory*>(handle)->size;
}
int mapProc(thandle_t, tdata_t*, toff_t*) {
    return 0;
}
void unmapProc(thandle_t, tdata_t, toff_t) {}

int onTiffError(TIFF*, void* user, const char* module, const char* fmt, va_list ap) {
    // Keep the latest error: libtiff reports some recoverable problems as errors before the
    // one that makes the call fail. Callers clear the message before each libtiff call.
    auto* m = static_cast<TiffMemory*>(user);
    char text[160];
    std::vsnprintf(text, sizeof text, fmt, ap);
    std::snprintf(m->message, sizeof m->message, "%s%s%s", module ? module : "", module ? ": " : "",
                  text);
    return 1;  // handled: do not call the global (printing) handler
}
int onTiffWarning(TIFF*, void*, const char*, const char*, va_list) {
    return 1;
}

struct TiffHandle {
    TIFF* tif = nullptr;
    TIFFOpenOptions* options = nullptr;
    ~TiffHandle() {
        if (tif)
            TIFFClose(tif);
        if (options)
            TIFFOpenOptionsFree(options);
    }
};

enum class Photometric { MinIsBlack, MinIsWhite, Rgb, Palette };

struct TiffLayout {
    std::int64_t width = 0;
    std::int64_t height = 0;
    int bits = 0;
    int samples = 0;
    Photometric photometric = Photometric::MinIsBlack;
    // Palette: 8-bit luma of each colour-map entry.
    std::vector<std::uint8_t> paletteLuma;
};

template <class T>
void pixelsToGray(const unsigned char* src, T* dst, std::int64_t count, const TiffLayout& l) {
    constexpr std::uint32_t kMax = sizeof(T) == 1 ? 0xffu : 0xffffu;
    for (std::int64_t x = 0; x < count; ++x) {
        T s[4] = {};
        std::memcpy(s, src + x * l.samples * std::int64_t(sizeof(T)),
                    sizeof(T) * std::size_t(std::min(l.samples, 4)));
        switch (l.photometric) {
            case Photometric::MinIsBlack:
                dst[x] = s[0];
                break;
            case Photometric::MinIsWhite:
                dst[x] = static_cast<T>(kMax - s[0]);
                break;
            case Photometric::Rgb:
                dst[x] = static_cast<T>(lumaRec601(s[0], s[1], s[2]));
                break;
            case Photometric::Palette:
                dst[x] = static_cast<T>(l.paletteLuma[s[0]]);
                break;
        }
    }
}

void convertPixels(const unsigned char* src,
                   std::byte* dst,
                   std::int64_t count,
                   const TiffLayout& l) {
    if (l.bits == 8) {
        pixelsToGray(src, reinterpret_cast<std::uint8_t*>(dst), count, l);
    } else {
        pixelsToGray(src, reinterpret_cast<std::uint16_t*>(dst), count, l);
    }
}

Result<TiffLayout> readLayout(TIFF* tif, const Name& name, std::uint64_t maxBytes) {
    std::uint32_t width = 0, height = 0;
    std::uint16_t bits = 1, samples = 1, photometric = PHOTOMETRIC_MINISBLACK,
                  planar = PLANARCONFIG_CONTIG;
    std::uint16_t sampleFormat = SAMPLEFORMAT_UINT, compression = COMPRESSION_NONE;
    if (!TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &width) ||
        !TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &height)) {
        return makeError(ErrorCode::InvalidFormat, "TIFF without ImageWidth/ImageLength", name);
    }
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bits);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
    TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &sampleFormat);
    TIFFGetFieldDefaulted(tif, TIFFTAG_COMPRESSION, &compression);
    TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &photometric);  // absent: assume min-is-black

    auto unsupported = [&](const std::string& what) {
        return makeError(ErrorCode::Unsupported, "TIFF " + what + " is not supported", name);
    };
    if (width == 0 || height == 0)
        return makeError(ErrorCode::InvalidFormat, "TIFF of size 0", name);
    if (bits != 8 && bits != 16) {
        return unsupported(std::to_string(bits) + "-bit samples (expected 8 or 16)");
    }
    if (sampleFormat != SAMPLEFORMAT_UINT)
        return unsupported("signed or floating-point samples");
    if (samples < 1)
        return makeError(ErrorCode::InvalidFormat, "TIFF with 0 samples per pixel", name);
    if (planar != PLANARCONFIG_CONTIG && samples > 1)
        return unsupported("separate colour planes");

    TiffLayout l;
    l.width = width;
    l.height = height;
    l.bits = bits;
    l.samples = samples;
    switch (photometric) {
        case PHOTOMETRIC_MINISBLACK:
            l.photometric = Photometric::MinIsBlack;
            break;
        case PHOTOMETRIC_MINISWHITE:
            l.photometric = Photometric::MinIsWhite;
            break;
        case PHOTOMETRIC_YCBCR:
            if (compression != COMPRESSION_JPEG)
                return unsupported("YCbCr without JPEG compression");
            // The JPEG codec converts YCbCr to RGB for us.
            TIFFSetField(tif, TIFFTAG_JPEGCOLORMODE, JPEGCOLORMODE_RGB);
            [[fallthrough]];
        case PHOTOMETRIC_RGB:
            if (samples < 3)
                return makeError(ErrorCode::InvalidFormat, "RGB TIFF with fewer than 3 samples",
                                 name);
            l.photometric = Photometric::Rgb;
            break;
        case PHOTOMETRIC_PALETTE: {
            if (bits != 8)
                return unsupported("16-bit palette");
            std::uint16_t *r = nullptr, *g = nullptr, *b = nullptr;
            if (!TIFFGetField(tif, TIFFTAG_COLORMAP, &r, &g, &b) || !r || !g || !b) {
                return makeError(ErrorCode::InvalidFormat, "palette TIFF without a colour map",
                                 name);
            }
            // Some writers store 8-bit values in the 16-bit colour map (libtiff's checkcmap).
            bool eightBit = true;
            for (int i = 0; i < 256; ++i)
                eightBit = eightBit && r[i] < 256 && g[i] < 256 && b[i] < 256;
            const int shift = eightBit ? 0 : 8;
            l.paletteLuma.resize(256);
            for (int i = 0; i < 256; ++i) {
                l.paletteLuma[std::size_t(i)] = static_cast<std::uint8_t>(
                    lumaRec601(r[i] >> shift, g[i] >> shift, b[i] >> shift));
            }
            l.photometric = Photometric::Palette;
            break;
        }
        default:
            return unsupported("photometric interpretation " + std::to_string(photometric));
    }
    LUCENT_TRY(checkImageSize(l.width, l.height, 1, bits / 8, maxBytes, name, "TIFF"));
    return l;
}

}  // namespace

Result<SliceHeader> decodeTiff(std::span<const std::byte> data,
                               const Name& name,
                               std::uint64_t maxBytes,
                               const SliceDestination& destination) {
    return decodeTiffPage(data, name, maxBytes, 0, destination);
}

Result<SliceHeader> decodeTiffPage(std::span<const std::byte> data,
                                   const Name& name,
                                   std::uint64_t maxBytes,
                                   int page,
                                   const SliceDestination& destination) {
    TiffMemory mem;
    mem.data = reinterpret_cast<const unsigned char*>(data.data());
    mem.size = data.size();
    TiffHandle h;
    h.options = TIFFOpenOptionsAlloc();
    if (!h.options)
        return makeError(ErrorCode::Internal, "libtiff could not start", name);
    TIFFOpenOptionsSetErrorHandlerExtR(h.options, onTiffError, &mem);
    TIFFOpenOptionsSetWarningHandlerExtR(h.options, onTiffWarning, &mem);
    TIFFOpenOptionsSetMaxSingleMemAlloc(h.options, static_cast<tmsize_t>(std::min<std::uint64_t>(
                                                       maxBytes, std::uint64_t(1) << 40)));
    // "m": never memory-map (there is no file), "r": read only.
    h.tif = TIFFClientOpenExt("tiff", "rm", &mem, readProc, writeProc, seekProc, closeProc,
                              sizeProc, mapProc, unmapProc, h.options);
    auto fail = [&](const char* stage) {
        // libtiff's messages for data past the end of the file say "Read error" or "EOF".
        const bool truncated =
            std::strstr(mem.message, "Read error") || std::strstr(mem.message, "EOF");
        return makeError(truncated ? ErrorCode::Truncated : ErrorCode::InvalidFormat,
                         std::string("corrupt TIFF ") + stage + ": " +
                             (mem.message[0] ? mem.message : "libtiff error"),
                         name);
    };
    if (!h.tif)
        return fail("header");
    mem.message[0] = '\0';
    const tdir_t pages = TIFFNumberOfDirectories(h.tif);
    if (page < 0 || page >= int(pages))
        return makeError(ErrorCode::InvalidArgument,
                         "TIFF page " + std::to_string(page) + " does not exist", name);
    if (page > 0 && !TIFFSetDirectory(h.tif, tdir_t(page)))
        return fail(("page " + std::to_string(page)).c_str());

    LUCENT_ASSIGN_OR_RETURN(const TiffLayout l, readLayout(h.tif, name, maxBytes));
    const std::uint64_t pixelBytes = std::uint64_t(l.samples) * std::uint64_t(l.bits / 8);
    const std::size_t outPixelBytes = std::size_t(l.bits / 8);

    SliceHeader header{l.width, l.height, l.bits};
    header.pages = std::max(1, int(pages));
    LUCENT_ASSIGN_OR_RETURN(const std::span<std::byte> out, destination(header));
    std::byte* dst = out.data();

    if (TIFFIsTiled(h.tif)) {
        std::uint32_t tileW = 0, tileH = 0;
        TIFFGetField(h.tif, TIFFTAG_TILEWIDTH, &tileW);
        TIFFGetField(h.tif, TIFFTAG_TILELENGTH, &tileH);
        if (tileW == 0 || tileH == 0)
            return makeError(ErrorCode::InvalidFormat, "TIFF tile of size 0", name);
        LUCENT_TRY(
            checkImageSize(tileW, tileH, l.samples, l.bits / 8, maxBytes, name, "TIFF tile"));
        const std::uint64_t tileBytes = TIFFTileSize64(h.tif);
        if (tileBytes < std::uint64_t(tileW) * tileH * pixelBytes || tileBytes > maxBytes) {
            return makeError(ErrorCode::InvalidFormat,
                             "TIFF tile size inconsistent with its tile dimensions", name);
        }
        std::vector<unsigned char> tile(tileBytes);
        for (std::int64_t y0 = 0; y0 < l.height; y0 += tileH) {
            for (std::int64_t x0 = 0; x0 < l.width; x0 += tileW) {
                mem.message[0] = '\0';
                if (TIFFReadTile(h.tif, tile.data(), std::uint32_t(x0), std::uint32_t(y0), 0, 0) <
                    0) {
                    return fail("tile");
                }
                const std::int64_t rows = std::min<std::int64_t>(tileH, l.height - y0);
                const std::int64_t cols = std::min<std::int64_t>(tileW, l.width - x0);
                for (std::int64_t y = 0; y < rows; ++y) {
                    convertPixels(tile.data() + std::uint64_t(y) * tileW * pixelBytes,
                                  dst + ((y0 + y) * l.width + x0) * std::int64_t(outPixelBytes),
                                  cols, l);
                }
            }
        }
        return header;
    }

    const std::uint64_t lineBytes = TIFFScanlineSize64(h.tif);
    LUCENT_TRY(checkImageSize(l.width, 1, l.samples, l.bits / 8, maxBytes, name, "TIFF scanline"));
    if (lineBytes < std::uint64_t(l.width) * pixelBytes || lineBytes > maxBytes) {
        return makeError(ErrorCode::InvalidFormat, "TIFF scanline size inconsistent with its width",
                         name);
    }
    std::vector<unsigned char> line(lineBytes);
    for (std::int64_t y = 0; y < l.height; ++y) {
        if (TIFFReadScanline(h.tif, line.data(), std::uint32_t(y), 0) < 0)
            return fail("image data");
        convertPixels(line.data(), dst + y * l.width * std::int64_t(outPixelBytes), l.width, l);
    }
    return header;
}

}  // namespace lucent::io::detail
