#include "recording_summary.h"

#include <Eigen/Core>

namespace demo {

void print_recording_summary(std::FILE* out, const intentbody::Recording& rec) {
    const auto& v = rec.samples;
    if (v.empty()) {
        std::fprintf(out, "recording: no samples\n");
        return;
    }
    const double duration = v.back().t - v.front().t;
    std::fprintf(out, "recording: %zu samples over %.2f s (%.1f Hz)\n", v.size(), duration,
                 duration > 0 ? double(v.size() - 1) / duration : 0.0);
    const char* names[3] = {"head", "left hand", "right hand"};
    for (int k = 0; k < 3; ++k) {
        int valid = 0;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
        for (const auto& s : v) {
            if (!(s.flags & (1u << k))) continue;
            const intentbody::Pose& p = k == 0 ? s.head : k == 1 ? s.left : s.right;
            const Eigen::Vector3d x = p.position.cast<double>();
            sum += x;
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
            ++valid;
        }
        if (!valid) {
            std::fprintf(out, "  %-10s never tracked\n", names[k]);
            continue;
        }
        const Eigen::Vector3d mean = sum / valid;
        const Eigen::Vector3d range = hi - lo;
        std::fprintf(out, "  %-10s tracked %5.1f%%  mean (%+.3f, %+.3f, %+.3f) m  range (%.3f, %.3f, %.3f) m\n", names[k],
                     100.0 * valid / double(v.size()), mean.x(), mean.y(), mean.z(), range.x(), range.y(), range.z());
    }
}

}  // namespace demo
