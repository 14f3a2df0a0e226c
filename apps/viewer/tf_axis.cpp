#include "tf_axis.h"

#include <algorithm>
#include <cmath>

namespace lucent::viewer {

std::vector<double> niceTicks(double lower, double upper, int maxTicks) {
    std::vector<double> ticks;
    if (!(upper > lower) || !std::isfinite(lower) || !std::isfinite(upper) || maxTicks < 1)
        return ticks;
    const double rough = (upper - lower) / maxTicks;
    const double power = std::pow(10.0, std::floor(std::log10(rough)));
    double step = power * 10;
    for (const double m : {1.0, 2.0, 5.0, 10.0}) {
        if (power * m >= rough) {
            step = power * m;
            break;
        }
    }
    const double first = std::ceil(lower / step - 1e-9) * step;
    for (int i = 0; i <= maxTicks + 1; ++i) {
        const double t = first + i * step;
        if (t > upper + step * 1e-9)
            break;
        ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    }
    return ticks;
}

QString tickLabel(double value, double step) {
    const int decimals = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
    return QString::number(value, 'f', std::clamp(decimals, 0, 6));
}

}  // namespace lucent::viewer
