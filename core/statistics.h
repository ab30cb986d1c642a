#pragma once

#include <vector>

namespace yardstick {

// The q-quantile (q in [0, 1]) of values sorted ascending, interpolated linearly between the
// two order statistics around q * (n - 1) (R's type 7, numpy's default): the definition behind
// the median and p90 of the paper's tables (ablation.csv), the sweep summaries and the plots'
// boxes. 0 for no values. One copy on purpose: a truncating variant in a plot would draw a
// different median than the table prints.
double Quantile(const std::vector<double>& sorted, double q);

}  // namespace yardstick
