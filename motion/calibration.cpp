#include "motion/calibration.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>
#include <numbers>

#include "estimator/height_estimate.h"
#include "estimator/skeleton.h"
#include "estimator/text_util.h"

namespace intentbody {
namespace {

namespace fs = std::filesystem;

double median(std::vector<double> v) {
    const size_t n = v.size();
    std::nth_element(v.begin(), v.begin() + n / 2, v.end());
    const double hi = v[n / 2];
    if (n % 2) return hi;
    return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + n / 2));
}

struct Window {
    size_t first = 0, last = 0;  // indices into the samples, inclusive
    double motion_rms = INFINITY;
};

// The stillest window of the head: among the stretches of usable head samples (tracked, finite,
// within kMaxRoomM of the origin) without a gap over max_gap_s, every window that starts at a
// sample and spans window_s, its motion computed from its own samples (no running sums that one
// wild value could cancel). *longest_stretch: the longest such stretch, in seconds.
Window stillest_window(const std::vector<TrackingSample>& s, const CalibrationOptions& opt, double* longest_stretch) {
    constexpr double kMaxRoomM = 100.0;
    auto usable = [&](size_t k) {
        const Pose& h = s[k].head;
        return (s[k].flags & kHeadValid) && h.position.allFinite() && h.orientation.coeffs().allFinite() &&
               h.position.cast<double>().norm() < kMaxRoomM && std::isfinite(s[k].t);
    };
    Window best;
    *longest_stretch = 0;
    size_t a = 0;
    while (a < s.size()) {
        if (!usable(a)) {
            ++a;
            continue;
        }
        size_t b = a + 1;  // the stretch is [a, b)
        while (b < s.size() && usable(b) && s[b].t - s[b - 1].t <= opt.max_gap_s) ++b;
        *longest_stretch = std::max(*longest_stretch, s[b - 1].t - s[a].t);
        size_t j = a;
        for (size_t i = a; i < b; ++i) {
            j = std::max(j, i);
            while (j < b && s[j].t - s[i].t < opt.window_s) ++j;
            if (j == b) break;  // no window of window_s from i on in this stretch
            const double n = double(j - i + 1);
            if (n < opt.min_window_samples) continue;
            Eigen::Vector3d mean = Eigen::Vector3d::Zero();
            for (size_t k = i; k <= j; ++k) mean += s[k].head.position.cast<double>();
            mean /= n;
            double var = 0;
            for (size_t k = i; k <= j; ++k) var += (s[k].head.position.cast<double>() - mean).squaredNorm();
            const double rms = std::sqrt(var / n);
            if (rms < best.motion_rms) best = {i, j, rms};
        }
        a = b;
    }
    return best;
}

// Height, spread and tilt of the headset over the window, and the user height they give.
void measure_window(const std::vector<TrackingSample>& s, const Window& best, CalibrationResult* r) {
    const Skeleton& sk = default_skeleton();
    const double head_rest_y = rest_positions(sk)[kHead].y();
    std::vector<double> heights, scales, tilts;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = best.first; k <= best.last; ++k) {
        const Pose& h = s[k].head;
        const double y = h.position.y();
        const double up = std::clamp(double((h.orientation * Eigen::Vector3f::UnitY()).y()), -1.0, 1.0);
        heights.push_back(y);
        scales.push_back(standing_height_for_headset(h, head_rest_y, 1.0));
        tilts.push_back(std::acos(up) * (180.0 / std::numbers::pi));
        lo = std::min(lo, y);
        hi = std::max(hi, y);
    }
    r->hmd_height_m = median(heights);
    r->head_height_spread_m = hi - lo;
    r->tilt_deg = median(tilts);
    r->user_height_m = median(scales) * sk.height();
}

}  // namespace

CalibrationResult calibrate_height(const Recording& rec, const std::string& name, const CalibrationOptions& opt) {
    const auto& s = rec.samples;
    CalibrationResult r;
    r.total_samples = int(s.size());
    if (s.empty())
        throw CalibrationError(CalibrationFailure::kNoSamples,
                               name + ": no samples; expected a recording of the user standing still, upright and "
                                      "looking ahead, for a few seconds");
    for (const auto& x : s) r.head_tracked_samples += (x.flags & kHeadValid) ? 1 : 0;
    if (r.head_tracked_samples == 0)
        throw CalibrationError(CalibrationFailure::kHeadNotTracked,
                               name + ": the head is not tracked in any of the " + std::to_string(s.size()) +
                                   " samples (flags bit 1 never set); expected the headset tracked while the user "
                                   "stands still");

    double longest_stretch = 0;
    const Window best = stillest_window(s, opt, &longest_stretch);
    if (!std::isfinite(best.motion_rms))
        throw CalibrationError(CalibrationFailure::kTooShort,
                               name + strprintf(": the head is tracked for at most %.2f s without a break (a gap over %.2f s "
                                          "or an untracked sample breaks it); expected at least %.2f s with %.0f "
                                          "samples or more",
                                          longest_stretch, opt.max_gap_s, opt.window_s, double(opt.min_window_samples)));

    r.window_start_s = s[best.first].t;
    r.window_end_s = s[best.last].t;
    r.window_samples = int(best.last - best.first + 1);
    r.head_motion_rms_m = best.motion_rms;
    const std::string where = strprintf("t = %.2f-%.2f s", r.window_start_s, r.window_end_s);
    if (best.motion_rms > opt.max_motion_m)
        throw CalibrationError(CalibrationFailure::kNoStillWindow,
                               name + ": the head moves in every " + strprintf("%.2f", opt.window_s) +
                                   " s window (the stillest, " + where +
                                   strprintf(", moves %.1f cm RMS); expected one that moves at most %.1f cm: stand still, "
                                       "upright, looking ahead",
                                       best.motion_rms * 100, opt.max_motion_m * 100));

    measure_window(s, best, &r);
    if (r.tilt_deg > opt.max_tilt_deg)
        throw CalibrationError(CalibrationFailure::kNotUpright,
                               name + strprintf(": the headset is tilted %.0f deg from upright", r.tilt_deg) + " (" + where +
                                   strprintf("); expected at most %.0f deg: stand upright, look straight ahead",
                                       opt.max_tilt_deg));
    if (!(r.user_height_m >= opt.min_height_m && r.user_height_m <= opt.max_height_m))
        throw CalibrationError(
            CalibrationFailure::kHeightOutOfRange,
            name + strprintf(": the headset at %.2f m", r.hmd_height_m) + " (" + where +
                strprintf(") gives a height of %.2f m; expected %.2f-%.2f m (the layer's user_height_m range)",
                    r.user_height_m, opt.min_height_m, opt.max_height_m));
    return r;
}

void set_config_value(const std::string& path, const std::string& key, const std::string& value_json) {
    fs::path target = path;
    std::error_code ec;
    if (fs::is_symlink(target, ec)) target = fs::weakly_canonical(target);
    nlohmann::ordered_json doc = nlohmann::ordered_json::object();
    const bool existed = fs::exists(target, ec);
    if (existed) {
        const std::string text = read_file(target.string(), "the layer config (JSON)");
        try {
            doc = nlohmann::ordered_json::parse(text);
        } catch (const nlohmann::json::parse_error& e) {
            throw std::runtime_error(path + ": not valid JSON (" + e.what() + "); expected the layer config object");
        }
        if (!doc.is_object())
            throw std::runtime_error(path + ": the JSON is a " + std::string(doc.type_name()) +
                                     ", expected an object (the layer config)");
    }
    doc[key] = nlohmann::ordered_json::parse(value_json);
    const std::string text = doc.dump(4) + "\n";

    const fs::path tmp = target.string() + ".tmp-" + std::to_string(std::random_device{}() & 0xffffffu);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            throw std::runtime_error(path + ": cannot create the temporary file " + tmp.string() + " (" +
                                     std::strerror(errno) + ")");
        out << text;
        out.flush();
        if (!out) {
            fs::remove(tmp, ec);
            throw std::runtime_error(path + ": writing the temporary file " + tmp.string() + " failed");
        }
    }
    if (existed) fs::permissions(tmp, fs::status(target, ec).permissions(), ec);
    fs::rename(tmp, target, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw std::runtime_error(path + ": cannot replace (" + ec.message() + ")");
    }
}

}  // namespace intentbody
