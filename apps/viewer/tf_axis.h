// Value ticks for the transfer-function editor's axis: round numbers (1, 2 or 5 times a power
// of ten) inside [lower, upper], at most maxTicks of them.
#pragma once

#include <QString>
#include <vector>

namespace lucent::viewer {

std::vector<double> niceTicks(double lower, double upper, int maxTicks);
// A tick's label with no more digits than the step needs ("-1000", "0.25").
QString tickLabel(double value, double step);

}  // namespace lucent::viewer
