// Piecewise-linear transfer functions with vtkPiecewiseFunction / vtkColorTransferFunction
// semantics: points sorted by x, linear in between, clamped to the end values outside.
// x is in the volume's physical units (HU for CT), or gradient magnitude per mm.
#pragma once

#include <array>
#include <vector>

namespace lucent::transfer {

struct ValueInterval {
    double lower = 0;
    double upper = 0;
    bool operator==(const ValueInterval&) const = default;
};

class PiecewiseFunction {
public:
    struct Point {
        double x = 0;
        double y = 0;
        bool operator==(const Point&) const = default;
    };

    PiecewiseFunction() = default;
    explicit PiecewiseFunction(std::vector<Point> points);

    // Adds a point, replacing one at the same x (as vtkPiecewiseFunction::AddPoint).
    void addPoint(double x, double y);
    const std::vector<Point>& points() const { return points_; }
    bool empty() const { return points_.empty(); }

    // Linear between points, clamped outside; 0 when there are no points.
    double evaluate(double x) const;
    // Smallest and largest x of the points (0, 0 when empty).
    double minX() const;
    double maxX() const;
    // Closed intervals where the function is > 0, merged; a positive end value extends to
    // +-infinity (clamping).
    std::vector<ValueInterval> positiveRanges() const;
    void shift(double dx);
    bool operator==(const PiecewiseFunction&) const = default;

private:
    std::vector<Point> points_;
};

class ColorTransferFunction {
public:
    struct Point {
        double x = 0;
        std::array<double, 3> rgb{0, 0, 0};  // sRGB-encoded components in [0, 1]
        bool operator==(const Point&) const = default;
    };

    ColorTransferFunction() = default;
    explicit ColorTransferFunction(std::vector<Point> points);

    void addPoint(double x, double r, double g, double b);
    const std::vector<Point>& points() const { return points_; }
    bool empty() const { return points_.empty(); }
    // Linear interpolation of the components between points, clamped outside; white when empty.
    std::array<double, 3> evaluate(double x) const;
    double minX() const;
    double maxX() const;
    void shift(double dx);
    bool operator==(const ColorTransferFunction&) const = default;

private:
    std::vector<Point> points_;
};

}  // namespace lucent::transfer
