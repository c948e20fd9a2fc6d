#include "sheet_svg.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace intentbody::sheet {
namespace {

struct P2 {
    float x, y;
};

std::string escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '&') out += "&amp;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else out += c;
    }
    return out;
}

#if defined(__GNUC__)
void append(std::string& out, const char* format, ...) __attribute__((format(printf, 2, 3)));
#endif
void append(std::string& out, const char* format, ...) {
    char buf[1024];
    va_list ap;
    va_start(ap, format);
    const int n = std::vsnprintf(buf, sizeof buf, format, ap);
    va_end(ap);
    if (n > 0) out.append(buf, std::min<size_t>(size_t(n), sizeof buf - 1));
}

}  // namespace

const char* const kLegend =
    "front view (top, room axes: the user's left on the right) and side view (bottom, forward to the right). "
    "Avatar: blue = left, red = right. "
    "Tracked: green = head, orange = hands.";

std::vector<size_t> evenly_spaced(size_t count, int n) {
    std::vector<size_t> picks;
    const size_t k = std::min(count, size_t(std::max(n, 0)));
    for (size_t i = 0; i < k; ++i) picks.push_back(size_t((double(i) + 0.5) * double(count) / double(k)));
    return picks;
}

const TrackingSample* sample_near(const std::vector<TrackingSample>& samples, double t, double within_s) {
    if (samples.empty()) return nullptr;
    auto it = std::lower_bound(samples.begin(), samples.end(), t,
                               [](const TrackingSample& s, double v) { return s.t < v; });
    if (it == samples.end() || (it != samples.begin() && t - (it - 1)->t < it->t - t)) --it;
    return std::abs(it->t - t) <= within_s ? &*it : nullptr;
}

std::string to_svg(const Sheet& sheet) {
    const int n = int(sheet.frames.size());
    const float W = 170.f, H = 250.f, S = 105.f, top = 40.f;
    // Wide enough for the title and subtitle too (they name the file, model, mode and height; a
    // sheet of a few frames cut them off): ~0.55 em a character, 14 and 11 px fonts.
    const float text_w = 20.f + std::max(7.7f * float(sheet.title.size()), 6.1f * float(sheet.subtitle.size()));
    std::string f;
    append(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\">\n",
           std::max(W * n + 20, text_w), top + 2 * H + 60);
    append(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    f += "<text x=\"10\" y=\"20\" font-size=\"14\">" + escaped(sheet.title) + "</text>\n";
    f += "<text x=\"10\" y=\"34\" font-size=\"11\" fill=\"#444\">" + escaped(sheet.subtitle) + "</text>\n";
    for (int i = 0; i < n; ++i) {
        const Frame& fr = sheet.frames[size_t(i)];
        const Eigen::Vector3f& root = fr.centre;
        append(f, "<g class=\"frame\" id=\"frame-%d\">\n", i);
        for (int view = 0; view < 2; ++view) {
            const float ox = 10.f + W * i + W / 2, oy = top + H * (view + 1) - 10.f;
            auto proj = [&](const Eigen::Vector3f& p) {
                // Front view: seen from in front of a user facing -z (the user's left, -x, on the
                // picture's right). Side view: seen from the user's right, forward (-z) to the right.
                const float h = view == 0 ? -(p.x() - root.x()) : -(p.z() - root.z());
                return P2{ox + S * h, oy - S * p.y()};
            };
            append(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"#ddd\"/>\n",
                   10.f + W * i, top + H * view, W, H);
            append(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#999\"/>\n", 10.f + W * i + 5, oy,
                   10.f + W * (i + 1) - 5, oy);
            for (const Bone& b : fr.bones) {
                const P2 pa = proj(b.from), pb = proj(b.to);
                append(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"%s\"/>\n",
                       pa.x, pa.y, pb.x, pb.y,
                       b.side == Side::kLeft ? "#2b6cd6" : b.side == Side::kRight ? "#d63a2b" : "#333",
                       b.thin ? "0.7" : "2");
            }
            if (fr.has_head) {
                const P2 ph = proj(fr.head);
                append(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"none\" stroke=\"#333\"/>\n", ph.x, ph.y);
            }
            if (fr.has_tracked) {
                const Pose* pts[3] = {&fr.tracked.head, &fr.tracked.left, &fr.tracked.right};
                for (int k = 0; k < 3; ++k) {
                    if (!(fr.tracked.flags & (1u << k))) continue;  // not tracked at that time
                    const P2 q = proj(pts[k]->position);
                    append(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\" fill-opacity=\"0.7\"/>\n", q.x, q.y,
                           k == 0 ? "#2ca02c" : "#ff9f1c");
                }
            }
        }
        append(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">", 14.f + W * i, top + 2 * H + 16);
        f += escaped(fr.label) + "</text>\n</g>\n";
    }
    f += "</svg>\n";
    return f;
}

void write_svg(const std::string& path, const Sheet& sheet) {
    const std::string text = to_svg(sheet);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot create (" + std::strerror(errno) + ")");
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !ok) throw std::runtime_error(path + ": write failed");
}

}  // namespace intentbody::sheet
