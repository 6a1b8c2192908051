#pragma once
// Statistics the benchmark subcommands report.
#include <algorithm>
#include <vector>

namespace cave {

// The median (the mean of the middle two for an even count); 0 for no values.
inline double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    if (n == 0) return 0.0;
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The value at fraction q (0..1) of the sorted values (index floor(q * (n - 1))); 0 for none.
inline double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace cave
