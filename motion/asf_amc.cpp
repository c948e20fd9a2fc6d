#include "motion/asf_amc.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include "estimator/text_util.h"

namespace intentbody {
namespace {

namespace fs = std::filesystem;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(const std::string& name, size_t line, const std::string& why) {
    throw std::runtime_error(name + ":" + std::to_string(line) + ": " + why);
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

char lower(char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; }
bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (lower(a[i]) != lower(b[i])) return false;
    return true;
}
std::string sq(std::string_view s) {
    std::string out;
    out.reserve(s.size() + 2);
    out.push_back('\'');
    out.append(s);
    out.push_back('\'');
    return out;
}

// One line's words (whitespace separated; '(' and ')' are words of their own; '#' starts a
// comment), with its 1-based number. CRLF and LF both end a line.
struct Line {
    size_t number = 0;
    std::vector<std::string_view> words;
};

void split_words(std::string_view l, std::vector<std::string_view>& out) {
    out.clear();
    size_t i = 0;
    while (i < l.size()) {
        while (i < l.size() && is_space(l[i])) ++i;
        if (i >= l.size() || l[i] == '#') break;
        if (l[i] == '(' || l[i] == ')') {
            out.push_back(l.substr(i, 1));
            ++i;
            continue;
        }
        size_t j = i;
        while (j < l.size() && !is_space(l[j]) && l[j] != '(' && l[j] != ')') ++j;
        out.push_back(l.substr(i, j - i));
        i = j;
    }
}

// Calls fn(line_number, words) for every line with words.
template <class Fn>
void for_each_line(const std::string& text, Fn&& fn) {
    std::vector<std::string_view> words;
    size_t start = 0, number = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        ++number;
        split_words(std::string_view(text.data() + start, end - start), words);
        if (!words.empty()) fn(number, words);
        start = end + 1;
    }
}

bool parse_double(std::string_view s, double* out) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return ec == std::errc() && p == s.data() + s.size() && std::isfinite(*out);
}

bool parse_long(std::string_view s, long* out) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
    return ec == std::errc() && p == s.data() + s.size();
}

const char* dof_name(AsfDof d) {
    switch (d) {
        case AsfDof::kRx: return "rx";
        case AsfDof::kRy: return "ry";
        case AsfDof::kRz: return "rz";
        case AsfDof::kTx: return "tx";
        case AsfDof::kTy: return "ty";
        case AsfDof::kTz: return "tz";
        case AsfDof::kL: return "l";
    }
    return "?";
}

std::optional<AsfDof> dof_from(std::string_view s, bool allow_l) {
    for (AsfDof d : {AsfDof::kRx, AsfDof::kRy, AsfDof::kRz, AsfDof::kTx, AsfDof::kTy, AsfDof::kTz, AsfDof::kL})
        if (iequals(s, dof_name(d)) && (allow_l || d != AsfDof::kL)) return d;
    return std::nullopt;
}

bool is_rotation(AsfDof d) { return d == AsfDof::kRx || d == AsfDof::kRy || d == AsfDof::kRz; }

Mat3 axis_rotation(int axis, double radians) {
    static const Vec3 kAxes[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    return Eigen::AngleAxisd(radians, kAxes[axis]).toRotationMatrix();
}

// Euler angles applied in `order` (axis indices, first applied first): R = R_last ... R_first.
Mat3 euler(const int* order, const double* radians, int n) {
    Mat3 r = Mat3::Identity();
    for (int i = 0; i < n; ++i) r = axis_rotation(order[i], radians[i]) * r;
    return r;
}

// "XYZ" (any permutation, any case) to axis indices; false when not a permutation of X, Y, Z.
bool parse_axis_order(std::string_view s, int out[3]) {
    if (s.size() != 3) return false;
    bool seen[3] = {};
    for (int i = 0; i < 3; ++i) {
        const char c = lower(s[size_t(i)]);
        const int a = c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
        if (a < 0 || seen[a]) return false;
        seen[a] = true;
        out[i] = a;
    }
    return true;
}

// R = Rz(z) Ry(y) Rx(x): (z, y, x) in degrees, z and x in (-180, 180], y in [-90, 90].
Vec3 zyx_degrees(const Mat3& r) {
    const double cy = std::hypot(r(0, 0), r(1, 0));
    const double y = std::atan2(-r(2, 0), cy);
    double z, x;
    if (cy > 1e-12) {
        z = std::atan2(r(1, 0), r(0, 0));
        x = std::atan2(r(2, 1), r(2, 2));
    } else {  // y = +-90 degrees: only z -+ x is defined; put it all in z
        z = std::atan2(-r(0, 1), r(1, 1));
        x = 0;
    }
    return Vec3(z, y, x) / kDeg;
}

double wrap_degrees(double a) {  // into [-180, 180)
    if (a >= -180.0 && a < 180.0) return a;
    return a - 360.0 * std::floor((a + 180.0) / 360.0);
}

// ---- ASF ----

struct RawBone {
    size_t line = 0;  // of `begin`
    std::string name;
    bool has_direction = false, has_length = false, has_dof = false;
    Vec3 direction = Vec3::Zero();
    double length = 0;
    Vec3 axis = Vec3::Zero();  // file angle units
    int axis_order[3] = {0, 1, 2};
    std::vector<AsfDof> dofs;
    size_t limits = 0;  // (min max) pairs read
    size_t limits_line = 0;
};

class AsfParser {
public:
    AsfParser(const std::string& name) : name_(name) {}

    AsfSkeleton parse(const std::string& text) {
        for_each_line(text, [&](size_t n, const std::vector<std::string_view>& w) { line(n, w); });
        last_line_ = std::max<size_t>(last_line_, 1);
        if (in_bone_) fail(name_, last_line_, "bone " + sq(bone_.name) + " (begun on line " +
                                                  std::to_string(bone_.line) + "): expected 'end', found the end of the file");
        if (section_ == "hierarchy" && in_hier_) fail(name_, last_line_, ":hierarchy: expected 'end', found the end of the file");
        if (!seen_root_) fail(name_, last_line_, "no :root section; expected ':root' with order, axis, position, orientation");
        return finish();
    }

private:
    void line(size_t n, const std::vector<std::string_view>& w) {
        last_line_ = n;
        if (w[0][0] == ':') {
            if (in_bone_) fail(name_, n, "bone " + sq(bone_.name) + ": expected 'end' before " + sq(w[0]));
            if (in_hier_) fail(name_, n, ":hierarchy: expected 'end' before " + sq(w[0]));
            start_section(n, w);
            return;
        }
        if (section_ == "units") units(n, w);
        else if (section_ == "root") root(n, w);
        else if (section_ == "bonedata") bonedata(n, w);
        else if (section_ == "hierarchy") hierarchy(n, w);
        else if (section_.empty()) fail(name_, n, "expected a ':' section keyword (':version', ':units', ':root', ...), found " + sq(w[0]));
        // :documentation, :version, :name, :skin and other sections: free text, ignored.
    }

    void start_section(size_t n, const std::vector<std::string_view>& w) {
        std::string s(w[0].substr(1));
        for (char& c : s) c = lower(c);
        for (const char* once : {"units", "root", "bonedata", "hierarchy"})
            if (s == once && !seen_sections_.insert(s).second) fail(name_, n, "second ':" + s + "' section; expected one");
        section_ = s;
        if (s == "root") seen_root_ = true;
        if (s == "hierarchy" && bones_.empty())
            fail(name_, n, ":hierarchy before :bonedata; expected the bones first");
        if ((s == "units" || s == "root" || s == "bonedata" || s == "hierarchy") && w.size() > 1)
            fail(name_, n, "':" + s + "' followed by " + sq(w[1]) + "; expected its entries on the next lines");
    }

    double number(size_t n, std::string_view word, const std::string& what) {
        double v;
        if (!parse_double(word, &v)) fail(name_, n, what + ": expected a finite number, got " + sq(word));
        return v;
    }
    void count(size_t n, const std::vector<std::string_view>& w, size_t expected, const std::string& what) {
        if (w.size() != expected + 1)
            fail(name_, n, what + ": expected " + std::to_string(expected) + " value" + (expected == 1 ? "" : "s") +
                               " after " + sq(w[0]) + ", got " + std::to_string(w.size() - 1));
    }
    Vec3 vec3(size_t n, const std::vector<std::string_view>& w, size_t first, const std::string& what) {
        return Vec3(number(n, w[first], what), number(n, w[first + 1], what), number(n, w[first + 2], what));
    }

    void units(size_t n, const std::vector<std::string_view>& w) {
        if (iequals(w[0], "mass") || iequals(w[0], "length")) {
            const bool mass = iequals(w[0], "mass");
            const std::string what = std::string(":units ") + (mass ? "mass" : "length");
            count(n, w, 1, what);
            const double v = number(n, w[1], what);
            if (!(v > 0) || v > 1e6) fail(name_, n, what + ": expected a positive number up to 1e6, got " + sq(w[1]));
            (mass ? skel_.mass_unit : skel_.length_unit) = v;
        } else if (iequals(w[0], "angle")) {
            count(n, w, 1, ":units angle");
            if (iequals(w[1], "deg") || iequals(w[1], "degree") || iequals(w[1], "degrees")) skel_.degrees = true;
            else if (iequals(w[1], "rad") || iequals(w[1], "radian") || iequals(w[1], "radians")) skel_.degrees = false;
            else fail(name_, n, ":units angle: expected 'deg' or 'rad', got " + sq(w[1]));
        } else {
            fail(name_, n, ":units: expected 'mass', 'length' or 'angle', got " + sq(w[0]));
        }
    }

    void root(size_t n, const std::vector<std::string_view>& w) {
        if (iequals(w[0], "order")) {
            if (w.size() < 2 || w.size() > 7)
                fail(name_, n, ":root order: expected 1 to 6 of TX TY TZ RX RY RZ, got " + std::to_string(w.size() - 1));
            skel_.root_order.clear();
            for (size_t i = 1; i < w.size(); ++i) {
                const auto d = dof_from(w[i], false);
                if (!d) fail(name_, n, ":root order: expected TX, TY, TZ, RX, RY or RZ, got " + sq(w[i]));
                if (std::find(skel_.root_order.begin(), skel_.root_order.end(), *d) != skel_.root_order.end())
                    fail(name_, n, ":root order: " + sq(w[i]) + " repeats; expected each at most once");
                skel_.root_order.push_back(*d);
            }
        } else if (iequals(w[0], "axis")) {
            count(n, w, 1, ":root axis");
            if (!parse_axis_order(w[1], root_axis_order_))
                fail(name_, n, ":root axis: expected a rotation order such as XYZ (a permutation of X, Y, Z), got " + sq(w[1]));
        } else if (iequals(w[0], "position")) {
            count(n, w, 3, ":root position");
            skel_.root_position = vec3(n, w, 1, ":root position");
        } else if (iequals(w[0], "orientation")) {
            count(n, w, 3, ":root orientation");
            root_orientation_ = vec3(n, w, 1, ":root orientation");
        } else {
            fail(name_, n, ":root: expected 'order', 'axis', 'position' or 'orientation', got " + sq(w[0]));
        }
    }

    void bonedata(size_t n, const std::vector<std::string_view>& w) {
        if (!in_bone_) {
            if (!iequals(w[0], "begin")) fail(name_, n, ":bonedata: expected 'begin', got " + sq(w[0]));
            if (w.size() != 1) fail(name_, n, ":bonedata: expected 'begin' alone on its line, got " + sq(w[1]) + " after it");
            if (int(bones_.size()) >= kMaxAsfBones)
                fail(name_, n, ":bonedata: more than " + std::to_string(kMaxAsfBones) + " bones; expected at most that many");
            in_bone_ = true;
            in_limits_ = false;
            bone_ = RawBone{};
            bone_.line = n;
            return;
        }
        const std::string who = "bone " + sq(bone_.name.empty() ? "(unnamed, begun on line " + std::to_string(bone_.line) + ")" : bone_.name);
        if (w[0] == "(") {
            if (!in_limits_) fail(name_, n, who + ": expected a bone entry (id, name, direction, length, axis, dof, limits, end), got '('");
            limits(n, w, 0, who);
            return;
        }
        in_limits_ = false;
        if (iequals(w[0], "begin")) fail(name_, n, who + ": expected 'end' before the next 'begin'");
        if (iequals(w[0], "end")) {
            if (w.size() != 1) fail(name_, n, who + ": expected 'end' alone on its line");
            end_bone(n, who);
        } else if (iequals(w[0], "id")) {
            count(n, w, 1, who + " id");
            long id;
            if (!parse_long(w[1], &id)) fail(name_, n, who + ": expected an integer 'id', got " + sq(w[1]));
        } else if (iequals(w[0], "name")) {
            count(n, w, 1, who + " name");
            if (!bone_.name.empty()) fail(name_, n, who + ": a second 'name'; expected one");
            bone_.name = std::string(w[1]);
            if (iequals(bone_.name, "root")) fail(name_, n, "bone named 'root': expected another name (root is the :root section)");
        } else if (iequals(w[0], "direction")) {
            count(n, w, 3, who + " direction");
            bone_.direction = vec3(n, w, 1, who + " direction");
            bone_.has_direction = true;
        } else if (iequals(w[0], "length")) {
            count(n, w, 1, who + " length");
            bone_.length = number(n, w[1], who + " length");
            if (bone_.length < 0 || bone_.length > 1e6)
                fail(name_, n, who + ": expected a 'length' from 0 to 1e6, got " + sq(w[1]));
            bone_.has_length = true;
        } else if (iequals(w[0], "axis")) {
            count(n, w, 4, who + " axis");
            bone_.axis = vec3(n, w, 1, who + " axis");
            if (!parse_axis_order(w[4], bone_.axis_order))
                fail(name_, n, who + ": expected an 'axis' order such as XYZ (a permutation of X, Y, Z), got " + sq(w[4]));
        } else if (iequals(w[0], "dof")) {
            if (bone_.has_dof) fail(name_, n, who + ": a second 'dof' line; expected one");
            if (w.size() < 2 || w.size() > 8)
                fail(name_, n, who + ": expected 1 to 7 'dof' values of rx ry rz tx ty tz l, got " + std::to_string(w.size() - 1));
            bone_.has_dof = true;
            for (size_t i = 1; i < w.size(); ++i) {
                const auto d = dof_from(w[i], true);
                if (!d) fail(name_, n, who + ": expected 'dof' values rx ry rz tx ty tz l, got " + sq(w[i]));
                if (std::find(bone_.dofs.begin(), bone_.dofs.end(), *d) != bone_.dofs.end())
                    fail(name_, n, who + ": 'dof' " + sq(w[i]) + " repeats; expected each at most once");
                bone_.dofs.push_back(*d);
            }
        } else if (iequals(w[0], "limits")) {
            if (bone_.limits_line) fail(name_, n, who + ": a second 'limits'; expected one");
            bone_.limits_line = n;
            in_limits_ = true;
            limits(n, w, 1, who);
        } else if (iequals(w[0], "bodymass") || iequals(w[0], "cofmass")) {
            count(n, w, 1, who + " " + std::string(w[0]));
            number(n, w[1], who + " " + std::string(w[0]));
        } else {
            fail(name_, n, who + ": expected id, name, direction, length, axis, dof, limits, bodymass, cofmass or end, got " +
                               sq(w[0]));
        }
    }

    // "(min max)" pairs; each value a number or +-inf.
    void limits(size_t n, const std::vector<std::string_view>& w, size_t i, const std::string& who) {
        if (i >= w.size()) return;  // "limits" alone: the pairs follow
        while (i < w.size()) {
            if (i + 3 >= w.size() || w[i] != "(" || w[i + 3] != ")")
                fail(name_, n, who + ": expected 'limits' as (min max) pairs, got " + sq(w[i]));
            for (size_t k = i + 1; k <= i + 2; ++k) {
                double v;
                const std::string_view s = w[k][0] == '+' || w[k][0] == '-' ? w[k].substr(1) : w[k];
                if (!parse_double(w[k], &v) && !iequals(s, "inf"))
                    fail(name_, n, who + ": expected a 'limits' number or inf, got " + sq(w[k]));
            }
            if (++bone_.limits > 7) fail(name_, n, who + ": more than 7 'limits' pairs; expected one per dof");
            i += 4;
        }
    }

    void end_bone(size_t n, const std::string& who) {
        in_bone_ = false;
        if (bone_.name.empty()) fail(name_, n, "bone begun on line " + std::to_string(bone_.line) + ": expected a 'name'");
        if (!bone_.has_direction) fail(name_, n, who + ": expected a 'direction'");
        if (!bone_.has_length) fail(name_, n, who + ": expected a 'length'");
        const double norm = bone_.direction.norm();
        if (norm > 1e-9) bone_.direction /= norm;
        else if (bone_.length > 0) fail(name_, n, who + ": 'direction' is the zero vector; expected a unit vector");
        if (bone_.limits_line && bone_.limits != bone_.dofs.size())
            fail(name_, bone_.limits_line, who + ": " + std::to_string(bone_.limits) + " 'limits' pairs; expected one per dof (" +
                                               std::to_string(bone_.dofs.size()) + ")");
        if (index_.count(bone_.name)) fail(name_, bone_.line, who + ": the name repeats; expected each bone once");
        index_[bone_.name] = int(bones_.size());
        bones_.push_back(std::move(bone_));
    }

    void hierarchy(size_t n, const std::vector<std::string_view>& w) {
        if (!in_hier_) {
            if (!iequals(w[0], "begin") || w.size() != 1) fail(name_, n, ":hierarchy: expected 'begin', got " + sq(w[0]));
            if (hier_done_) fail(name_, n, ":hierarchy: a second 'begin'; expected one begin ... end");
            in_hier_ = true;
            return;
        }
        if (iequals(w[0], "end") && w.size() == 1) {
            in_hier_ = false;
            hier_done_ = true;
            return;
        }
        int parent = -1;
        if (!iequals(w[0], "root")) {
            auto it = index_.find(std::string(w[0]));
            if (it == index_.end()) fail(name_, n, ":hierarchy: expected 'root' or a bone of :bonedata, got " + sq(w[0]));
            parent = it->second;
        }
        if (w.size() < 2) fail(name_, n, ":hierarchy: " + sq(w[0]) + " has no children; expected 'PARENT CHILD...'");
        children_.resize(bones_.size() + 1);
        for (size_t i = 1; i < w.size(); ++i) {
            auto it = index_.find(std::string(w[i]));
            if (it == index_.end()) fail(name_, n, ":hierarchy: expected a bone of :bonedata as a child, got " + sq(w[i]));
            if (parent_of_.empty()) parent_of_.assign(bones_.size(), -2);
            if (parent_of_[size_t(it->second)] != -2)
                fail(name_, n, ":hierarchy: bone " + sq(w[i]) + " has a second parent; expected one");
            parent_of_[size_t(it->second)] = parent;
            children_[size_t(parent + 1)].push_back(it->second);
        }
    }

    AsfSkeleton finish() {
        const double a = skel_.degrees ? kDeg : 1.0;
        const double ro[3] = {root_orientation_[root_axis_order_[0]] * a, root_orientation_[root_axis_order_[1]] * a,
                              root_orientation_[root_axis_order_[2]] * a};
        skel_.root_axis = euler(root_axis_order_, ro, 3);
        if (bones_.empty()) return skel_;
        if (!hier_done_) fail(name_, last_line_, "no :hierarchy section; expected ':hierarchy' with begin ... end");
        parent_of_.resize(bones_.size(), -2);
        children_.resize(bones_.size() + 1);  // a :hierarchy of only 'begin' and 'end' listed none
        // Depth-first from the root, children in the listed order.
        std::vector<int> new_index(bones_.size(), -1);
        std::vector<std::pair<int, int>> stack;  // (old bone index, depth)
        const auto& top = children_[0];
        for (auto it = top.rbegin(); it != top.rend(); ++it) stack.push_back({*it, 1});
        while (!stack.empty()) {
            const auto [b, depth] = stack.back();
            stack.pop_back();
            if (depth > kMaxAsfDepth)
                fail(name_, bones_[size_t(b)].line, "bone " + sq(bones_[size_t(b)].name) + " is nested " +
                                                        std::to_string(depth) + " deep; expected at most " +
                                                        std::to_string(kMaxAsfDepth) + " levels");
            new_index[size_t(b)] = int(skel_.bones.size());
            const RawBone& r = bones_[size_t(b)];
            AsfBone bone;
            bone.name = r.name;
            bone.parent = parent_of_[size_t(b)] < 0 ? -1 : new_index[size_t(parent_of_[size_t(b)])];
            bone.direction = r.direction;
            bone.length = r.length;
            const double ax[3] = {r.axis[r.axis_order[0]] * a, r.axis[r.axis_order[1]] * a, r.axis[r.axis_order[2]] * a};
            bone.axis = euler(r.axis_order, ax, 3);
            bone.dofs = r.dofs;
            skel_.bones.push_back(std::move(bone));
            const auto& ch = children_[size_t(b) + 1];
            for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back({*it, depth + 1});
        }
        for (size_t b = 0; b < bones_.size(); ++b)
            if (new_index[b] < 0)
                fail(name_, bones_[b].line, "bone " + sq(bones_[b].name) +
                                                (parent_of_[b] == -2 ? " is in no line of :hierarchy"
                                                                     : " is not connected to root (a cycle in :hierarchy)") +
                                                "; expected every bone below root");
        return skel_;
    }

    const std::string& name_;
    AsfSkeleton skel_;
    std::string section_;
    std::unordered_map<std::string, int> index_;  // raw bone index by name
    std::vector<RawBone> bones_;
    RawBone bone_;
    bool in_bone_ = false, in_limits_ = false, in_hier_ = false, hier_done_ = false, seen_root_ = false;
    std::set<std::string> seen_sections_;
    int root_axis_order_[3] = {0, 1, 2};
    Vec3 root_orientation_ = Vec3::Zero();
    std::vector<int> parent_of_;               // raw parent index (-1 root, -2 none yet)
    std::vector<std::vector<int>> children_;   // [0] = root's, [b + 1] = raw bone b's
    size_t last_line_ = 0;
};

// Where each joint's values go on a Bvh frame, and what turns AMC values into them.
struct JointPlan {
    Mat3 c = Mat3::Identity(), c_inv = Mat3::Identity();
    int first = 0;          // first channel
    bool position = false;  // has Xposition Yposition Zposition first
    int rot_axes[7] = {}, trans_axes[7] = {};  // per dof slot: axis index or -1
    int own_l = -1;         // the `l` value slot of this joint's bone (moves its children)
    int parent_l = -1;      // the `l` value slot of the parent's bone, which moves this joint
    Vec3 parent_dir = Vec3::Zero();
    int slot0 = 0, ndof = 0;  // this joint's values in the per-frame dof array
    bool rotates = false;     // has rotation dofs (else the rotation is identity)
    bool end_joint = false;   // the NAME_end joint of a leaf bone with `l`
};

}  // namespace

int AsfSkeleton::index_of(const std::string& bone) const {
    for (size_t i = 0; i < bones.size(); ++i)
        if (bones[i].name == bone) return int(i);
    return -1;
}

AsfSkeleton parse_asf(const std::string& text, const std::string& name) { return AsfParser(name).parse(text); }

AsfSkeleton read_asf(const std::string& path) { return parse_asf(read_file(path, "an ASF skeleton file"), path); }

Bvh amc_to_bvh(const AsfSkeleton& asf, const std::string& text, const std::string& name, double fps,
               const std::string& asf_name) {
    if (!(fps >= 0.1 && fps <= 10000)) throw std::runtime_error(name + ": fps " + std::to_string(fps) + ", expected 0.1 to 10000");
    const double cm = asf.cm_per_unit();
    const size_t nb = asf.bones.size();
    Bvh bvh;
    bvh.frame_time = 1.0 / fps;
    std::vector<JointPlan> plan;
    // Joint 0 = root, joint b + 1 = bone b (the ASF's bones are already parents-first), then the
    // NAME_end joints of leaf bones with an `l` dof.
    std::vector<bool> has_child(nb, false);
    for (const AsfBone& b : asf.bones)
        if (b.parent >= 0) has_child[size_t(b.parent)] = true;
    auto has = [](const std::vector<AsfDof>& d, AsfDof x) { return std::find(d.begin(), d.end(), x) != d.end(); };
    auto has_translation = [&](const std::vector<AsfDof>& d) {
        return has(d, AsfDof::kTx) || has(d, AsfDof::kTy) || has(d, AsfDof::kTz);
    };
    std::vector<int> slot0(nb + 1);
    int nslots = int(asf.root_order.size());
    for (size_t b = 0; b < nb; ++b) {
        slot0[b + 1] = nslots;
        nslots += int(asf.bones[b].dofs.size());
    }
    auto add_joint = [&](const std::string& jname, int parent, const Vec3& offset, bool position, bool rotation) {
        BvhJoint j;
        j.name = jname;
        j.parent = parent;
        j.offset = offset;
        j.first_channel = bvh.num_channels;
        if (position) j.channels = {BvhChannel::kXpos, BvhChannel::kYpos, BvhChannel::kZpos};
        if (rotation)
            for (BvhChannel c : {BvhChannel::kZrot, BvhChannel::kYrot, BvhChannel::kXrot}) j.channels.push_back(c);
        bvh.num_channels += int(j.channels.size());
        bvh.joints.push_back(std::move(j));
        JointPlan p;
        p.first = bvh.joints.back().first_channel;
        p.position = position;
        std::fill(std::begin(p.rot_axes), std::end(p.rot_axes), -1);
        std::fill(std::begin(p.trans_axes), std::end(p.trans_axes), -1);
        plan.push_back(p);
    };
    auto fill_dofs = [&](JointPlan& p, const std::vector<AsfDof>& dofs, int first_slot) {
        p.slot0 = first_slot;
        p.ndof = int(dofs.size());
        for (size_t i = 0; i < dofs.size(); ++i) {
            switch (dofs[i]) {
                case AsfDof::kRx: p.rot_axes[i] = 0; p.rotates = true; break;
                case AsfDof::kRy: p.rot_axes[i] = 1; p.rotates = true; break;
                case AsfDof::kRz: p.rot_axes[i] = 2; p.rotates = true; break;
                case AsfDof::kTx: p.trans_axes[i] = 0; break;
                case AsfDof::kTy: p.trans_axes[i] = 1; break;
                case AsfDof::kTz: p.trans_axes[i] = 2; break;
                case AsfDof::kL: p.own_l = first_slot + int(i); break;
            }
        }
    };
    add_joint("root", -1, asf.root_position * cm, true, true);
    plan[0].c = asf.root_axis;
    plan[0].c_inv = asf.root_axis.transpose();
    fill_dofs(plan[0], asf.root_order, 0);
    // Joints in depth-first order (the bones already are), a NAME_end joint right after its leaf.
    std::vector<int> joint_of_bone(nb);
    for (size_t b = 0; b < nb; ++b) {
        const AsfBone& bone = asf.bones[b];
        const AsfBone* parent = bone.parent >= 0 ? &asf.bones[size_t(bone.parent)] : nullptr;
        const int parent_joint = parent ? joint_of_bone[size_t(bone.parent)] : 0;
        const bool parent_l = parent && has(parent->dofs, AsfDof::kL);
        joint_of_bone[b] = int(bvh.joints.size());
        add_joint(bone.name, parent_joint, parent ? Vec3(parent->direction * parent->length * cm) : Vec3::Zero(),
                  has_translation(bone.dofs) || parent_l, true);
        JointPlan& p = plan.back();
        p.c = bone.axis;
        p.c_inv = bone.axis.transpose();
        fill_dofs(p, bone.dofs, slot0[b + 1]);
        if (parent_l) {
            p.parent_l = plan[size_t(parent_joint)].own_l;
            p.parent_dir = parent->direction;
        }
        if (has_child[b]) continue;
        const Vec3 end = bone.direction * bone.length * cm;
        if (!has(bone.dofs, AsfDof::kL)) {
            bvh.joints.back().has_end_site = true;
            bvh.joints.back().end_site = end;
            continue;
        }
        const std::string end_name = bone.name + "_end";
        if (asf.index_of(end_name) >= 0)
            throw std::runtime_error(name + ": leaf bone '" + bone.name + "' has an 'l' dof and its end joint name '" +
                                     end_name + "' is taken by a bone of " + asf_name + "; expected another bone name");
        const int own_l = p.own_l;
        add_joint(end_name, joint_of_bone[b], end, true, false);
        JointPlan& e = plan.back();
        e.end_joint = true;
        e.parent_l = own_l;
        e.parent_dir = bone.direction;
    }

    // AMC bone name -> k (0 = root, b + 1 = bone b): the index of `seen`; plan index plan_of[k].
    std::unordered_map<std::string_view, int> slot_of;
    std::vector<int> plan_of(nb + 1, 0);
    slot_of.emplace("root", 0);
    for (size_t b = 0; b < nb; ++b) {
        slot_of.emplace(asf.bones[b].name, int(b) + 1);
        plan_of[b + 1] = joint_of_bone[b];
    }

    bool fully_specified = false, degrees = asf.degrees, header = true;
    std::vector<double> dof(size_t(nslots), 0.0);       // current AMC values (radians / length units)
    std::vector<char> seen(nb + 1, 0);
    long frame_number = 0, frames = 0;
    size_t frame_line = 0;
    std::vector<double> prev(size_t(bvh.num_channels), 0.0);
    const double budget = kMaxAmcValuesPerByte * double(text.size()) + 1e6;

    auto end_frame = [&](size_t line_no) {
        if (fully_specified)
            for (size_t j = 0; j <= nb; ++j) {
                const int nd = plan[size_t(plan_of[j])].ndof;
                if (nd > 0 && !seen[j])
                    fail(name, line_no, "frame " + std::to_string(frame_number) + " (line " + std::to_string(frame_line) +
                                            "): no values for " + (j ? "bone " + sq(asf.bones[j - 1].name) : std::string("root")) +
                                            "; expected every bone with dof in every frame (:FULLY-SPECIFIED)");
            }
        if (double(frames + 1) * bvh.num_channels > budget)
            fail(name, line_no, "more than " + std::to_string(long(budget)) + " values for " + std::to_string(frames + 1) +
                                    " frames of " + std::to_string(bvh.num_channels) + " channels; expected at most " +
                                    std::to_string(kMaxAmcValuesPerByte) + " per byte of the AMC");
        const size_t base = bvh.values.size();
        bvh.values.resize(base + size_t(bvh.num_channels), 0.0);
        double* out = bvh.values.data() + base;
        for (size_t j = 0; j < plan.size(); ++j) {
            const JointPlan& p = plan[j];
            int c = p.first;
            if (p.position) {
                Vec3 t = Vec3::Zero();
                for (int i = 0; i < p.ndof; ++i)
                    if (p.trans_axes[i] >= 0) t[p.trans_axes[i]] = dof[size_t(p.slot0 + i)];
                t = j == 0 ? t : Vec3(p.c * t);  // root: world translation; bones: in their axis frame
                if (p.parent_l >= 0) t += p.parent_dir * dof[size_t(p.parent_l)];
                for (int k = 0; k < 3; ++k) out[c++] = t[k] * cm;
            }
            if (p.end_joint) continue;
            Vec3 zyx = Vec3::Zero();
            if (p.rotates) {
                int axes[7];
                double angles[7];
                int n = 0;
                for (int i = 0; i < p.ndof; ++i)
                    if (p.rot_axes[i] >= 0) {
                        axes[n] = p.rot_axes[i];
                        angles[n++] = dof[size_t(p.slot0 + i)];
                    }
                zyx = zyx_degrees(p.c * euler(axes, angles, n) * p.c_inv);
            }
            for (int k = 0; k < 3; ++k, ++c) {
                double v = zyx[k];
                if (frames > 0) v += 360.0 * std::round((prev[size_t(c)] - v) / 360.0);  // continuous in time
                out[c] = prev[size_t(c)] = v;
            }
        }
        ++frames;
        std::fill(seen.begin(), seen.end(), 0);
    };

    size_t last_line = 1;
    for_each_line(text, [&](size_t n, const std::vector<std::string_view>& w) {
        last_line = n;
        if (w[0][0] == ':') {
            if (!header) fail(name, n, sq(w[0]) + " after the first frame; expected header keywords before frame 1");
            if (iequals(w[0], ":FULLY-SPECIFIED")) fully_specified = true;
            else if (iequals(w[0], ":DEGREES")) degrees = true;
            else if (iequals(w[0], ":RADIANS")) degrees = false;
            else fail(name, n, "expected :FULLY-SPECIFIED, :DEGREES or :RADIANS, got " + sq(w[0]));
            return;
        }
        long num;
        if (w.size() == 1 && parse_long(w[0], &num)) {
            if (!header) end_frame(n);
            else if (num < 0) fail(name, n, "frame number " + std::string(w[0]) + "; expected a non-negative integer");
            if (!header && num != frame_number + 1)
                fail(name, n, "frame number " + std::string(w[0]) + " after frame " + std::to_string(frame_number) +
                                  "; expected " + std::to_string(frame_number + 1) + " (consecutive frames)");
            header = false;
            frame_number = num;
            frame_line = n;
            return;
        }
        if (header) fail(name, n, "expected a frame number before bone values, got " + sq(w[0]));
        auto it = slot_of.find(w[0]);
        if (it == slot_of.end())
            fail(name, n, "bone " + sq(w[0]) + ": expected a bone of " + asf_name + " (or 'root')");
        const int j = it->second;
        const JointPlan& p = plan[size_t(plan_of[size_t(j)])];
        if (seen[size_t(j)]) fail(name, n, "bone " + sq(w[0]) + " twice in frame " + std::to_string(frame_number) + "; expected once");
        seen[size_t(j)] = 1;
        const std::vector<AsfDof>& dofs = j == 0 ? asf.root_order : asf.bones[size_t(j - 1)].dofs;
        if (int(w.size()) - 1 != p.ndof) {
            std::string list;
            for (AsfDof d : dofs) list += std::string(list.empty() ? "" : " ") + dof_name(d);
            fail(name, n, "bone " + sq(w[0]) + ": " + std::to_string(w.size() - 1) + " values; expected " +
                              std::to_string(p.ndof) + (p.ndof ? " (" + list + ")" : std::string(" (it has no dof)")));
        }
        for (int i = 0; i < p.ndof; ++i) {
            double v;
            if (!parse_double(w[size_t(i) + 1], &v))
                fail(name, n, "bone " + sq(w[0]) + " value " + std::to_string(i + 1) + " (" + dof_name(dofs[size_t(i)]) +
                                  "): expected a finite number, got " + sq(w[size_t(i) + 1]));
            if (is_rotation(dofs[size_t(i)])) v = degrees ? wrap_degrees(v) * kDeg : wrap_degrees(v / kDeg) * kDeg;
            dof[size_t(p.slot0 + i)] = v;
        }
    });
    if (header) fail(name, last_line, "no frames; expected a frame number line followed by bone values");
    end_frame(last_line);
    return bvh;
}

Bvh read_asf_amc(const std::string& asf_path, const std::string& amc_path, double fps) {
    const AsfSkeleton asf = read_asf(asf_path);
    return amc_to_bvh(asf, read_file(amc_path, "an AMC motion file"), amc_path, fps, asf_path);
}

namespace {
std::string lower_ext(const fs::path& p) {
    std::string e = p.extension().string();
    for (char& c : e) c = lower(c);
    return e;
}
}  // namespace

std::string find_asf_for_amc(const std::string& amc_path) {
    const fs::path amc(amc_path);
    const fs::path dir = amc.has_parent_path() ? amc.parent_path() : fs::path(".");
    std::vector<fs::path> asfs;
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (lower_ext(it->path()) == ".asf" && it->is_regular_file(ec)) asfs.push_back(it->path());
    if (ec) throw std::runtime_error(amc_path + ": cannot list its folder " + dir.string() + " (" + ec.message() + ")");
    if (asfs.size() == 1) return asfs[0].string();
    // CMU: SS_TT.amc -> SS.asf; HDM05: HDM_xx_<motion>_<n>_<fps>.amc -> HDM_xx.asf.
    const std::string stem = amc.stem().string();
    std::vector<std::string> wanted;
    if (const size_t u = stem.find('_'); u != std::string::npos) {
        wanted.push_back(stem.substr(0, u));
        if (const size_t u2 = stem.find('_', u + 1); u2 != std::string::npos) wanted.push_back(stem.substr(0, u2));
    }
    for (const std::string& w : wanted)
        for (const fs::path& a : asfs)
            if (a.stem().string() == w) return a.string();
    throw std::runtime_error(amc_path + ": " + (asfs.empty() ? "no .asf skeleton" : std::to_string(asfs.size()) + " .asf skeletons") +
                             " in " + dir.string() + "; expected one .asf, or SS.asf for SS_TT.amc (CMU), HDM_xx.asf for "
                             "HDM_xx_*.amc (HDM05)");
}

Bvh read_mocap(const std::string& path) {
    const std::string e = lower_ext(path);
    if (e == ".bvh") return read_bvh(path);
    if (e == ".amc") return read_asf_amc(find_asf_for_amc(path), path);
    if (e == ".asf")
        throw std::runtime_error(path + ": an ASF is a skeleton without motion; expected its .amc motion file "
                                        "(the .asf is found next to it)");
    throw std::runtime_error(path + ": unknown motion-capture file type '" + e + "'; expected .bvh or .amc (+ .asf)");
}

bool is_mocap_file(const std::string& path) {
    const std::string e = lower_ext(path);
    return e == ".bvh" || e == ".amc";
}

}  // namespace intentbody
