#include <lucent/ultrasound/transform_repository.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>

namespace lucent::ultrasound {

Result<void> TransformRepository::set(const FrameTransform& transform) {
    const double det = transform.matrix.linear.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-12)
        return makeError(ErrorCode::InvalidFormat,
                         "the transform " + transform.from + "To" + transform.to + " is singular");
    std::erase_if(transforms_, [&](const FrameTransform& t) {
        return (t.from == transform.from && t.to == transform.to) ||
               (t.from == transform.to && t.to == transform.from);
    });
    transforms_.push_back(transform);
    return {};
}

Result<void> TransformRepository::setAll(const std::vector<FrameTransform>& transforms) {
    for (const FrameTransform& t : transforms) LUCENT_TRY(set(t));
    return {};
}

Result<Affine3> TransformRepository::get(const std::string& from, const std::string& to) const {
    // Breadth first from `from`: toFrame[f] maps `from` coordinates to f's.
    std::map<std::string, Affine3> toFrame{{from, Affine3{}}};
    std::queue<std::string> queue;
    queue.push(from);
    while (!queue.empty() && !toFrame.count(to)) {
        const std::string frame = queue.front();
        queue.pop();
        const Affine3 reached = toFrame.at(frame);
        for (const FrameTransform& t : transforms_) {
            if (t.from == frame && !toFrame.count(t.to)) {
                toFrame[t.to] = t.matrix * reached;
                queue.push(t.to);
            } else if (t.to == frame && !toFrame.count(t.from)) {
                toFrame[t.from] = t.matrix.inverse() * reached;
                queue.push(t.from);
            }
        }
    }
    const auto found = toFrame.find(to);
    if (found == toFrame.end()) {
        std::string known;
        for (const std::string& name : frameNames()) known += (known.empty() ? "" : ", ") + name;
        return makeError(ErrorCode::InvalidFormat, "no stored transforms join " + from + " to " +
                                                       to + " (frames known: " + known + ")");
    }
    return found->second;
}

std::vector<std::string> TransformRepository::frameNames() const {
    std::set<std::string> names;
    for (const FrameTransform& t : transforms_) {
        names.insert(t.from);
        names.insert(t.to);
    }
    return {names.begin(), names.end()};
}

}  // namespace lucent::ultrasound
