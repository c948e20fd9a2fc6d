#include "motion/bvh.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <numbers>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "estimator/text_util.h"

namespace intentbody {
namespace {

constexpr int kMaxBvhDepth = 256;  // nesting; real rigs are < 20 deep (deeper would exhaust the stack)
// Frame Time bounds: 10 kHz to one frame per 10 s (resampling a clip of 1e300 s frames would not end).
constexpr double kMinFrameTime = 1e-4, kMaxFrameTime = 10.0;

[[noreturn]] void fail(const std::string& name, size_t line, const std::string& why) {
    throw std::runtime_error(name + ":" + std::to_string(line) + ": " + why);
}

struct Token {
    std::string text;
    size_t line;
};

// Splits the text into lines (LF or CRLF; the cgspeed files mix both).
std::vector<std::string_view> split_lines(const std::string& text) {
    std::vector<std::string_view> lines;
    size_t start = 0;
    while (start <= text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string_view l(text.data() + start, end - start);
        if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
        lines.push_back(l);
        if (end == text.size()) break;
        start = end + 1;
    }
    return lines;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

bool parse_double(std::string_view s, double* out) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return ec == std::errc() && p == s.data() + s.size();
}

bool channel_from_name(const std::string& s, BvhChannel* out) {
    static const struct {
        const char* name;
        BvhChannel ch;
    } kNames[] = {{"Xposition", BvhChannel::kXpos}, {"Yposition", BvhChannel::kYpos}, {"Zposition", BvhChannel::kZpos},
                  {"Xrotation", BvhChannel::kXrot}, {"Yrotation", BvhChannel::kYrot}, {"Zrotation", BvhChannel::kZrot}};
    for (const auto& n : kNames)
        if (s == n.name) {
            *out = n.ch;
            return true;
        }
    return false;
}

const char* channel_name(BvhChannel c) {
    switch (c) {
        case BvhChannel::kXpos: return "Xposition";
        case BvhChannel::kYpos: return "Yposition";
        case BvhChannel::kZpos: return "Zposition";
        case BvhChannel::kXrot: return "Xrotation";
        case BvhChannel::kYrot: return "Yrotation";
        case BvhChannel::kZrot: return "Zrotation";
    }
    return "?";
}

class HierarchyParser {
public:
    HierarchyParser(const std::vector<Token>& t, const std::string& name) : t_(t), name_(name) {}

    void parse(Bvh& bvh) {
        expect("HIERARCHY");
        expect("ROOT");
        parse_joint(bvh, -1, 0);
        if (pos_ < t_.size()) fail(name_, t_[pos_].line, "expected MOTION after the hierarchy, found '" + t_[pos_].text + "'");
        if (bvh.num_channels == 0) fail(name_, last_line(), "the hierarchy has no channels");
    }

private:
    size_t last_line() const { return t_.empty() ? 1 : t_.back().line; }
    const Token& next(const char* what) {
        if (pos_ >= t_.size()) fail(name_, last_line(), std::string("unexpected end of the hierarchy, expected ") + what);
        return t_[pos_++];
    }
    void expect(const char* word) {
        const Token& tk = next(word);
        if (tk.text != word) fail(name_, tk.line, std::string("expected '") + word + "', found '" + tk.text + "'");
    }
    Eigen::Vector3d vec3(const char* what) {
        Eigen::Vector3d v;
        for (int i = 0; i < 3; ++i) {
            const Token& tk = next(what);
            if (!parse_double(tk.text, &v[i]) || !std::isfinite(v[i]))
                fail(name_, tk.line, std::string(what) + " value '" + tk.text + "' is not a finite number");
        }
        return v;
    }
    void parse_joint(Bvh& bvh, int parent, int depth) {
        const Token& name_tok = next("a joint name");
        if (name_tok.text == "{") fail(name_, name_tok.line, "joint without a name");
        if (depth >= kMaxBvhDepth)
            fail(name_, name_tok.line, "joint '" + name_tok.text + "' is nested " + std::to_string(depth + 1) +
                                           " deep, expected at most " + std::to_string(kMaxBvhDepth) + " levels");
        BvhJoint j;
        j.name = name_tok.text;
        j.parent = parent;
        if (!names_.insert(j.name).second) fail(name_, name_tok.line, "joint name '" + j.name + "' repeats");
        expect("{");
        const int index = static_cast<int>(bvh.joints.size());
        bvh.joints.push_back(j);
        bool offset_seen = false, channels_seen = false;
        while (true) {
            const Token& tk = next("'}'");
            if (tk.text == "OFFSET") {
                bvh.joints[index].offset = vec3("OFFSET");
                offset_seen = true;
            } else if (tk.text == "CHANNELS") {
                if (channels_seen) fail(name_, tk.line, "joint '" + bvh.joints[index].name + "' has two CHANNELS lines");
                channels_seen = true;
                const Token& n_tok = next("a channel count");
                int n = -1;
                auto [p, ec] = std::from_chars(n_tok.text.data(), n_tok.text.data() + n_tok.text.size(), n);
                if (ec != std::errc() || p != n_tok.text.data() + n_tok.text.size() || (n != 3 && n != 6 && n != 0))
                    fail(name_, n_tok.line, "CHANNELS count '" + n_tok.text + "' of joint '" + bvh.joints[index].name +
                                                "', expected 0, 3 or 6");
                BvhJoint& jj = bvh.joints[index];
                jj.first_channel = bvh.num_channels;
                for (int c = 0; c < n; ++c) {
                    if (pos_ >= t_.size() || t_[pos_].line != n_tok.line)
                        fail(name_, n_tok.line, "CHANNELS of joint '" + jj.name + "' says " + std::to_string(n) +
                                                    " channels, found " + std::to_string(c));
                    const Token& ct = next("a channel name");
                    BvhChannel ch;
                    if (!channel_from_name(ct.text, &ch))
                        fail(name_, ct.line, "unknown channel name '" + ct.text +
                                                 "', expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation");
                    for (BvhChannel seen : jj.channels)
                        if (seen == ch) fail(name_, ct.line, "channel '" + ct.text + "' repeats in joint '" + jj.name + "'");
                    jj.channels.push_back(ch);
                }
                if (pos_ < t_.size() && t_[pos_].line == n_tok.line)
                    fail(name_, n_tok.line, "CHANNELS of joint '" + jj.name + "' says " + std::to_string(n) +
                                                " channels, found more");
                bvh.num_channels += n;
            } else if (tk.text == "JOINT") {
                parse_joint(bvh, index, depth + 1);
            } else if (tk.text == "End") {
                expect("Site");
                expect("{");
                expect("OFFSET");
                bvh.joints[index].end_site = vec3("End Site OFFSET");
                bvh.joints[index].has_end_site = true;
                expect("}");
            } else if (tk.text == "}") {
                if (!offset_seen) fail(name_, tk.line, "joint '" + bvh.joints[index].name + "' has no OFFSET");
                return;
            } else {
                fail(name_, tk.line, "unexpected '" + tk.text + "' in joint '" + bvh.joints[index].name +
                                         "', expected OFFSET, CHANNELS, JOINT, End Site or '}'");
            }
        }
    }

    const std::vector<Token>& t_;
    const std::string& name_;
    size_t pos_ = 0;
    std::unordered_set<std::string> names_;
};

// "WORD: value" header lines of the MOTION block, e.g. "Frames: 120", "Frame Time: 0.0083".
std::string_view after_prefix(std::string_view line, std::string_view prefix) {
    size_t i = 0;
    while (i < line.size() && is_space(line[i])) ++i;
    line.remove_prefix(i);
    if (line.substr(0, prefix.size()) != prefix) return {};
    line.remove_prefix(prefix.size());
    while (!line.empty() && is_space(line.front())) line.remove_prefix(1);
    while (!line.empty() && is_space(line.back())) line.remove_suffix(1);
    return line;
}

bool blank(std::string_view l) {
    for (char c : l)
        if (!is_space(c)) return false;
    return true;
}

}  // namespace

int Bvh::index_of(const std::string& name) const {
    for (size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

Bvh parse_bvh(const std::string& text, const std::string& name) {
    const auto lines = split_lines(text);
    // The hierarchy: whitespace tokens up to the MOTION line.
    std::vector<Token> tokens;
    size_t motion_line = 0;  // 0-based index of the MOTION line
    bool motion_found = false;
    for (size_t li = 0; li < lines.size() && !motion_found; ++li) {
        std::string_view l = lines[li];
        size_t i = 0;
        while (i < l.size()) {
            while (i < l.size() && is_space(l[i])) ++i;
            size_t j = i;
            while (j < l.size() && !is_space(l[j])) ++j;
            if (j > i) {
                std::string word(l.substr(i, j - i));
                if (word == "MOTION") {
                    motion_found = true;
                    motion_line = li;
                    break;
                }
                tokens.push_back({std::move(word), li + 1});
            }
            i = j;
        }
    }
    if (tokens.empty() || tokens.front().text != "HIERARCHY")
        fail(name, tokens.empty() ? 1 : tokens.front().line,
             "missing HIERARCHY: expected the file to start with 'HIERARCHY'");
    if (!motion_found) fail(name, lines.size(), "missing MOTION section after the hierarchy");
    Bvh bvh;
    HierarchyParser(tokens, name).parse(bvh);

    size_t li = motion_line + 1;
    while (li < lines.size() && blank(lines[li])) ++li;
    std::string_view frames_s = li < lines.size() ? after_prefix(lines[li], "Frames:") : std::string_view{};
    long frames = -1;
    if (frames_s.empty() ||
        std::from_chars(frames_s.data(), frames_s.data() + frames_s.size(), frames).ptr != frames_s.data() + frames_s.size() ||
        frames < 0)
        fail(name, li + 1, "expected 'Frames: N' with N a non-negative integer");
    ++li;
    std::string_view ft_s = li < lines.size() ? after_prefix(lines[li], "Frame Time:") : std::string_view{};
    if (ft_s.empty() || !parse_double(ft_s, &bvh.frame_time) || !(bvh.frame_time >= kMinFrameTime) ||
        !(bvh.frame_time <= kMaxFrameTime))
        fail(name, li + 1, strprintf("expected 'Frame Time: T' with T from %g to %g seconds", kMinFrameTime, kMaxFrameTime));
    ++li;
    const int nc = bvh.num_channels;
    // Never more frames than lines left: a lying 'Frames:' must not size the allocation.
    bvh.values.resize(size_t(std::min<long>(frames, long(lines.size() - std::min(li, lines.size())))) * size_t(nc));
    long f = 0;
    for (; li < lines.size(); ++li) {
        std::string_view l = lines[li];
        if (blank(l)) continue;
        if (f >= frames) fail(name, li + 1, "more frame lines than 'Frames: " + std::to_string(frames) + "'");
        double* out = bvh.values.data() + size_t(f) * nc;
        const char* p = l.data();
        const char* end = l.data() + l.size();
        int c = 0;
        while (true) {
            while (p < end && is_space(*p)) ++p;
            if (p == end) break;
            const char* q = p;
            while (q < end && !is_space(*q)) ++q;
            if (c >= nc) fail(name, li + 1, "frame line has more than " + std::to_string(nc) + " values (expected " + std::to_string(nc) + ")");
            double v;
            if (!parse_double(std::string_view(p, q - p), &v))
                fail(name, li + 1, "value " + std::to_string(c + 1) + " '" + std::string(p, q) + "' is not a number");
            if (!std::isfinite(v))
                fail(name, li + 1, "value " + std::to_string(c + 1) + " '" + std::string(p, q) + "' is not finite");
            out[c++] = v;
            p = q;
        }
        if (c != nc)
            fail(name, li + 1, "frame line has " + std::to_string(c) + " values, expected " + std::to_string(nc) +
                                   " (the hierarchy's channel count)");
        ++f;
    }
    if (f != frames)
        fail(name, lines.size(), "'Frames: " + std::to_string(frames) + "' but the file has " + std::to_string(f) + " frame lines");
    return bvh;
}

Bvh read_bvh(const std::string& path) {
    return parse_bvh(read_file(path, "a BVH file"), path);
}

std::string format_bvh(const Bvh& bvh) {
    std::string out = "HIERARCHY\n";
    char buf[128];
    // Children of each joint in file order.
    std::vector<std::vector<int>> children(bvh.joints.size());
    for (size_t j = 1; j < bvh.joints.size(); ++j) children[bvh.joints[j].parent].push_back(int(j));
    auto emit = [&](auto&& self, int j, int depth) -> void {
        const BvhJoint& jt = bvh.joints[j];
        const std::string ind(2 * depth, ' ');
        out += ind + (jt.parent < 0 ? "ROOT " : "JOINT ") + jt.name + "\n" + ind + "{\n";
        std::snprintf(buf, sizeof buf, "%s  OFFSET %.6g %.6g %.6g\n", ind.c_str(), jt.offset.x(), jt.offset.y(), jt.offset.z());
        out += buf;
        out += ind + "  CHANNELS " + std::to_string(jt.channels.size());
        for (BvhChannel c : jt.channels) out += std::string(" ") + channel_name(c);
        out += "\n";
        for (int c : children[j]) self(self, c, depth + 1);
        if (jt.has_end_site) {
            out += ind + "  End Site\n" + ind + "  {\n";
            std::snprintf(buf, sizeof buf, "%s    OFFSET %.6g %.6g %.6g\n", ind.c_str(), jt.end_site.x(), jt.end_site.y(),
                          jt.end_site.z());
            out += buf;
            out += ind + "  }\n";
        }
        out += ind + "}\n";
    };
    if (!bvh.joints.empty()) emit(emit, 0, 0);
    out += "MOTION\nFrames: " + std::to_string(bvh.num_frames()) + "\n";
    std::snprintf(buf, sizeof buf, "Frame Time: %.8g\n", bvh.frame_time);
    out += buf;
    for (int f = 0; f < bvh.num_frames(); ++f) {
        const double* v = bvh.frame(f);
        for (int c = 0; c < bvh.num_channels; ++c) {
            std::snprintf(buf, sizeof buf, c ? " %.6g" : "%.6g", std::abs(v[c]) < 1e-9 ? 0.0 : v[c]);
            out += buf;
        }
        out += "\n";
    }
    return out;
}

void write_bvh(const std::string& path, const Bvh& bvh) {
    std::ofstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path + ": cannot create (" + std::strerror(errno) + ")");
    const std::string s = format_bvh(bvh);
    f.write(s.data(), std::streamsize(s.size()));
    if (!f) throw std::runtime_error(path + ": write failed");
}

Eigen::Quaterniond bvh_local_rotation(const Bvh& bvh, int joint, const double* v) {
    const BvhJoint& j = bvh.joints[joint];
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    constexpr double kDeg = std::numbers::pi / 180.0;
    for (size_t c = 0; c < j.channels.size(); ++c) {
        const double a = v ? v[j.first_channel + c] * kDeg : 0.0;
        switch (j.channels[c]) {
            case BvhChannel::kXrot: q = q * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()); break;
            case BvhChannel::kYrot: q = q * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()); break;
            case BvhChannel::kZrot: q = q * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()); break;
            default: break;
        }
    }
    return q;
}

void bvh_forward_kinematics(const Bvh& bvh, int frame, std::vector<Eigen::Vector3d>& pos,
                            std::vector<Eigen::Quaterniond>& rot) {
    const size_t n = bvh.joints.size();
    pos.resize(n);
    rot.resize(n);
    const double* v = frame >= 0 ? bvh.frame(frame) : nullptr;
    for (size_t i = 0; i < n; ++i) {
        const BvhJoint& j = bvh.joints[i];
        Eigen::Vector3d t = j.offset;
        for (size_t c = 0; c < j.channels.size() && v; ++c) {
            const double x = v[j.first_channel + c];
            switch (j.channels[c]) {
                case BvhChannel::kXpos: t.x() = j.offset.x() + x; break;
                case BvhChannel::kYpos: t.y() = j.offset.y() + x; break;
                case BvhChannel::kZpos: t.z() = j.offset.z() + x; break;
                default: break;
            }
        }
        const Eigen::Quaterniond local = bvh_local_rotation(bvh, int(i), v);
        if (j.parent < 0) {
            pos[i] = t;
            rot[i] = local;
        } else {
            pos[i] = pos[j.parent] + rot[j.parent] * t;
            rot[i] = rot[j.parent] * local;
        }
    }
}

Bvh bvh_frames(const Bvh& bvh, int first, int count) {
    Bvh out = bvh;
    first = std::max(0, std::min(first, bvh.num_frames()));
    count = std::max(0, std::min(count, bvh.num_frames() - first));
    out.values.assign(bvh.values.begin() + size_t(first) * bvh.num_channels,
                      bvh.values.begin() + size_t(first + count) * bvh.num_channels);
    return out;
}

}  // namespace intentbody
