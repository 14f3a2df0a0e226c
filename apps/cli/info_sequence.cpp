#include "info_sequence.h"

#include <cstdio>
#include <map>

namespace lucent::cli {

namespace {

struct Summary {
    std::map<std::string, int> okFrames;  // transform name -> frames where its status is OK
    int imagesNotOk = 0;
    double firstS = 0, lastS = 0;
};

Summary summarize(const ultrasound::TrackedSequence& seq) {
    Summary s;
    for (const std::string& name : seq.transformNames()) s.okFrames[name] = 0;
    for (const ultrasound::TrackedFrame& f : seq.frames) {
        for (const ultrasound::FrameTransform& t : f.transforms) ++s.okFrames[t.from + "To" + t.to];
        s.imagesNotOk += !f.imageOk;
    }
    if (!seq.frames.empty()) {
        s.firstS = seq.frames.front().timestampS;
        s.lastS = seq.frames.back().timestampS;
    }
    return s;
}

}  // namespace

void printSequence(const ultrasound::TrackedSequence& seq) {
    const Summary s = summarize(seq);
    const Vec3i d = seq.images->dims();
    std::printf("sequence     %zu tracked frames of %lld x %lld pixels, orientation %s\n",
                seq.frames.size(), (long long)d.x, (long long)d.y,
                seq.storedOrientation.empty() ? "(not given: MF)" : seq.storedOrientation.c_str());
    std::printf("timestamps   %.3f .. %.3f s\n", s.firstS, s.lastS);
    for (const auto& [name, ok] : s.okFrames)
        std::printf("transform    %s (status OK in %d of %zu frames)\n", name.c_str(), ok,
                    seq.frames.size());
    if (s.imagesNotOk)
        std::printf("note         %d frames have an ImageStatus other than OK\n", s.imagesNotOk);
    std::printf(
        "note         reconstruct a volume with: lucent reconstruct SEQ -o OUT.mha "
        "--plus-config CONFIG.xml\n");
}

nlohmann::json sequenceJson(const ultrasound::TrackedSequence& seq) {
    const Summary s = summarize(seq);
    nlohmann::json transforms = nlohmann::json::object();
    for (const auto& [name, ok] : s.okFrames) transforms[name] = {{"frames_ok", ok}};
    return {{"frames", seq.frames.size()},
            {"frame_size", {seq.images->dims().x, seq.images->dims().y}},
            {"orientation", seq.storedOrientation},
            {"timestamps", {s.firstS, s.lastS}},
            {"transforms", transforms},
            {"images_not_ok", s.imagesNotOk}};
}

}  // namespace lucent::cli
