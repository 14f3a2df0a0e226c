#include <lucent/transfer/transfer_function.h>

#include <algorithm>
#include <limits>

namespace lucent::transfer {

namespace {
template <class P>
void sortPoints(std::vector<P>& points) {
    std::stable_sort(points.begin(), points.end(),
                     [](const P& a, const P& b) { return a.x < b.x; });
    // Keep the last of equal x (a later point replaces an earlier one).
    std::vector<P> unique;
    for (const P& p : points) {
        if (!unique.empty() && unique.back().x == p.x) {
            unique.back() = p;
        } else {
            unique.push_back(p);
        }
    }
    points = std::move(unique);
}

// Index of the first point with x > value (upper bound), for interpolation.
template <class P>
std::size_t upper(const std::vector<P>& points, double x) {
    return static_cast<std::size_t>(std::upper_bound(points.begin(), points.end(), x,
                                                     [](double v, const P& p) { return v < p.x; }) -
                                    points.begin());
}
}  // namespace

PiecewiseFunction::PiecewiseFunction(std::vector<Point> points) : points_(std::move(points)) {
    sortPoints(points_);
}

void PiecewiseFunction::addPoint(double x, double y) {
    points_.push_back({x, y});
    sortPoints(points_);
}

double PiecewiseFunction::evaluate(double x) const {
    if (points_.empty())
        return 0;
    if (!(x > points_.front().x))
        return points_.front().y;  // NaN clamps low
    if (x >= points_.back().x)
        return points_.back().y;
    const std::size_t hi = upper(points_, x);
    const Point& a = points_[hi - 1];
    const Point& b = points_[hi];
    const double t = (x - a.x) / (b.x - a.x);
    return a.y + t * (b.y - a.y);
}

double PiecewiseFunction::minX() const {
    return points_.empty() ? 0 : points_.front().x;
}
double PiecewiseFunction::maxX() const {
    return points_.empty() ? 0 : points_.back().x;
}

std::vector<ValueInterval> PiecewiseFunction::positiveRanges() const {
    std::vector<ValueInterval> out;
    if (points_.empty())
        return out;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    auto add = [&](double lo, double hi) {
        if (!out.empty() && lo <= out.back().upper) {
            out.back().upper = std::max(out.back().upper, hi);
        } else {
            out.push_back({lo, hi});
        }
    };
    if (points_.front().y > 0)
        add(-kInf, points_.front().x);
    for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
        const Point& a = points_[i];
        const Point& b = points_[i + 1];
        // A segment is positive on (a.x, b.x) except where it touches zero at an end; keep the
        // closed segment (conservative by at most the end point itself).
        if (a.y > 0 || b.y > 0)
            add(a.x, b.x);
    }
    if (points_.back().y > 0)
        add(points_.back().x, kInf);
    return out;
}

void PiecewiseFunction::shift(double dx) {
    for (Point& p : points_) p.x += dx;
}

ColorTransferFunction::ColorTransferFunction(std::vector<Point> points)
    : points_(std::move(points)) {
    sortPoints(points_);
}

void ColorTransferFunction::addPoint(double x, double r, double g, double b) {
    points_.push_back({x, {r, g, b}});
    sortPoints(points_);
}

std::array<double, 3> ColorTransferFunction::evaluate(double x) const {
    if (points_.empty())
        return {1, 1, 1};
    if (!(x > points_.front().x))
        return points_.front().rgb;
    if (x >= points_.back().x)
        return points_.back().rgb;
    const std::size_t hi = upper(points_, x);
    const Point& a = points_[hi - 1];
    const Point& b = points_[hi];
    const double t = (x - a.x) / (b.x - a.x);
    return {a.rgb[0] + t * (b.rgb[0] - a.rgb[0]), a.rgb[1] + t * (b.rgb[1] - a.rgb[1]),
            a.rgb[2] + t * (b.rgb[2] - a.rgb[2])};
}

double ColorTransferFunction::minX() const {
    return points_.empty() ? 0 : points_.front().x;
}
double ColorTransferFunction::maxX() const {
    return points_.empty() ? 0 : points_.back().x;
}

void ColorTransferFunction::shift(double dx) {
    for (Point& p : points_) p.x += dx;
}

}  // namespace lucent::transfer
