// JPEG slices through libjpeg-turbo. libjpeg reports fatal errors through error_exit, which
// here longjmps back to the function that called setjmp; those functions (startDecoder,
// decodeRows) hold only trivially destructible locals, and every C++ object lives in
// decodeJpeg, which never is a jump target itself.
#include <algorithm>
#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <limits>
// jpeglib.h needs FILE and size_t declared before it.
#include <jerror.h>
#include <jpeglib.h>

#include "io/image_decode.h"

namespace lucent::io::detail {

namespace {

// Progressive JPEGs can carry thousands of tiny scans that take minutes to decode; real
// files have at most a few dozen.
constexpr int kMaxScans = 1000;

struct JpegErrorState {
    jpeg_error_mgr mgr;  // first member: libjpeg hands us a pointer to it
    std::jmp_buf jump;
    bool truncated;
    char message[JMSG_LENGTH_MAX];
};

struct JpegProgress {
    jpeg_progress_mgr mgr;  // first member, as above
};

[[noreturn]] void onJpegError(j_common_ptr cinfo) {
    auto* state = reinterpret_cast<JpegErrorState*>(cinfo->err);
    (*cinfo->err->format_message)(cinfo, state->message);
    std::longjmp(state->jump, 1);
}

// Warnings (level < 0) never reach stderr. Most are glitches libjpeg repairs (extraneous bytes
// between markers), but these mean image data is missing and libjpeg would fill the rest with
// gray: "premature end of JPEG file", "premature end of data segment", a lost restart marker.
void onJpegMessage(j_common_ptr cinfo, int level) {
    if (level >= 0)
        return;
    const int code = cinfo->err->msg_code;
    if (code == JWRN_JPEG_EOF || code == JWRN_HIT_MARKER || code == JWRN_MUST_RESYNC) {
        auto* state = reinterpret_cast<JpegErrorState*>(cinfo->err);
        state->truncated = true;
        onJpegError(cinfo);
    }
}

void onJpegOutput(j_common_ptr) {}  // library code never prints

void onJpegProgress(j_common_ptr cinfo) {
    if (!cinfo->is_decompressor)
        return;
    auto* dinfo = reinterpret_cast<j_decompress_ptr>(cinfo);
    if (dinfo->input_scan_number > kMaxScans) {
        auto* state = reinterpret_cast<JpegErrorState*>(cinfo->err);
        std::snprintf(state->message, sizeof state->message, "more than %d scans", kMaxScans);
        std::longjmp(state->jump, 1);
    }
}

bool startDecoder(j_decompress_ptr cinfo,
                  JpegErrorState* state,
                  JpegProgress* progress,
                  const unsigned char* data,
                  unsigned long size,
                  long maxMemory) {
    if (setjmp(state->jump))
        return false;
    jpeg_create_decompress(cinfo);
    cinfo->progress = &progress->mgr;
    cinfo->mem->max_memory_to_use = maxMemory;
    jpeg_mem_src(cinfo, data, size);
    jpeg_read_header(cinfo, TRUE);
    return true;
}

// 0 = decoded, 1 = libjpeg error (message in state), 2 = unexpected output layout.
int decodeRows(j_decompress_ptr cinfo,
               JpegErrorState* state,
               unsigned char* dst,
               JDIMENSION width) {
    if (setjmp(state->jump))
        return 1;
    jpeg_start_decompress(cinfo);
    if (cinfo->output_components != 1 || cinfo->output_width != width)
        return 2;
    while (cinfo->output_scanline < cinfo->output_height) {
        JSAMPROW row = dst + std::size_t(cinfo->output_scanline) * width;
        jpeg_read_scanlines(cinfo, &row, 1);
    }
    jpeg_finish_decompress(cinfo);
    return 0;
}

struct JpegHandle {
    jpeg_decompress_struct cinfo;
    ~JpegHandle() { jpeg_destroy_decompress(&cinfo); }  // safe on a zeroed struct
};

}  // namespace

Result<SliceHeader> decodeJpeg(std::span<const std::byte> data,
                               const Name& name,
                               std::uint64_t maxBytes,
                               const SliceDestination& destination) {
    if (data.size() > std::numeric_limits<unsigned long>::max()) {
        return makeError(ErrorCode::TooLarge, "JPEG file too large", name);
    }
    JpegErrorState state;
    std::memset(&state, 0, sizeof state);
    jpeg_std_error(&state.mgr);
    state.mgr.error_exit = onJpegError;
    state.mgr.emit_message = onJpegMessage;
    state.mgr.output_message = onJpegOutput;
    JpegProgress progress;
    std::memset(&progress, 0, sizeof progress);
    progress.mgr.progress_monitor = onJpegProgress;

    JpegHandle h;
    std::memset(&h.cinfo, 0, sizeof h.cinfo);
    h.cinfo.err = &state.mgr;
    auto fail = [&](const char* stage) {
        // 12-bit and lossless JPEG are valid files this libjpeg build cannot decode.
        if (std::strstr(state.message, "data precision") ||
            std::strstr(state.message, "JPEG process")) {
            return makeError(ErrorCode::Unsupported,
                             std::string("JPEG not supported: ") + state.message, name);
        }
        return makeError(state.truncated ? ErrorCode::Truncated : ErrorCode::InvalidFormat,
                         std::string("corrupt JPEG ") + stage + ": " + state.message, name);
    };
    const long maxMemory = static_cast<long>(
        std::min<std::uint64_t>(maxBytes, std::uint64_t(std::numeric_limits<long>::max())));
    if (!startDecoder(&h.cinfo, &state, &progress,
                      reinterpret_cast<const unsigned char*>(data.data()),
                      static_cast<unsigned long>(data.size()), maxMemory)) {
        return fail("header");
    }
    switch (h.cinfo.jpeg_color_space) {
        case JCS_GRAYSCALE:
        case JCS_YCbCr:  // gray output is the Y channel: Rec. 601 luma
        case JCS_RGB:    // libjpeg converts with Rec. 601 weights (summing to 1: R=G=B exact)
            h.cinfo.out_color_space = JCS_GRAYSCALE;
            break;
        default:
            return makeError(ErrorCode::Unsupported,
                             "JPEG colour space " + std::to_string(int(h.cinfo.jpeg_color_space)) +
                                 " (CMYK/YCCK) is not supported; expected gray, YCbCr or RGB",
                             name);
    }
    const std::int64_t width = h.cinfo.image_width;
    const std::int64_t height = h.cinfo.image_height;
    LUCENT_TRY(checkImageSize(width, height, 1, 1, maxBytes, name, "JPEG"));

    const SliceHeader header{width, height, 8};
    LUCENT_ASSIGN_OR_RETURN(const std::span<std::byte> out, destination(header));
    const int rc = decodeRows(&h.cinfo, &state, reinterpret_cast<unsigned char*>(out.data()),
                              static_cast<JDIMENSION>(width));
    if (rc == 1)
        return fail("image data");
    if (rc == 2)
        return makeError(ErrorCode::Internal, "libjpeg gave an unexpected output layout", name);
    return header;
}

}  // namespace lucent::io::detail
