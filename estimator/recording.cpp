#include "estimator/recording.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "estimator/file_path.h"
#include "estimator/text_util.h"

namespace intentbody {
namespace {

constexpr int kColumns = 23;

[[noreturn]] void fail(const std::string& name, size_t line, const std::string& why) {
    throw std::runtime_error(name + ":" + std::to_string(line) + ": " + why);
}

int format_sample(char* out, size_t cap, const TrackingSample& s, double t) {
    auto pq = [](const Pose& p) {
        return std::array<float, 7>{p.position.x(), p.position.y(), p.position.z(), p.orientation.x(),
                                    p.orientation.y(), p.orientation.z(), p.orientation.w()};
    };
    const auto h = pq(s.head), l = pq(s.left), r = pq(s.right);
    return std::snprintf(out, cap,
                         "%.6f,%.6f,%.6f,%.6f,%.7f,%.7f,%.7f,%.7f,%.6f,%.6f,%.6f,%.7f,%.7f,%.7f,%.7f,"
                         "%.6f,%.6f,%.6f,%.7f,%.7f,%.7f,%.7f,%u\n",
                         t, h[0], h[1], h[2], h[3], h[4], h[5], h[6], l[0], l[1], l[2], l[3], l[4], l[5], l[6], r[0],
                         r[1], r[2], r[3], r[4], r[5], r[6], static_cast<unsigned>(s.flags));
}

// A stored orientation is a unit quaternion up to rounding: the reader refuses a norm outside
// this, so the writer never writes one.
bool storable_orientation(float norm) { return norm > 0.5f && norm < 1.5f; }

// One sample line; empty on success, else the reason it is refused.
std::string parse_sample(const std::string& line, double last_t, TrackingSample* out) {
    double v[kColumns];
    const char* p = line.data();
    const char* end = line.data() + line.size();
    for (int c = 0; c < kColumns; ++c) {
        const char* field_end = static_cast<const char*>(std::memchr(p, ',', size_t(end - p)));
        if (!field_end) field_end = end;
        if (c < kColumns - 1 && field_end == end)
            return "expected " + std::to_string(kColumns) + " columns, found " + std::to_string(c + 1);
        auto [ptr, ec] = std::from_chars(p, field_end, v[c]);
        // Poses are stored as float: a value finite as a double but not as a float is refused too.
        if (ec != std::errc() || ptr != field_end || !std::isfinite(v[c]) || (c > 0 && !std::isfinite(float(v[c]))))
            return "column " + std::to_string(c + 1) + " is '" + std::string(p, field_end) +
                   "', expected a finite number (within float range)";
        p = field_end + 1;
        if (c == kColumns - 1 && field_end != end)
            return "expected " + std::to_string(kColumns) + " columns, found more";
    }
    if (v[0] < last_t) return "t goes backwards (" + std::to_string(v[0]) + " after " + std::to_string(last_t) + ")";
    const double flags = v[kColumns - 1];
    if (flags < 0 || flags > double(kAllValid) || flags != std::floor(flags))
        return "flags is " + std::to_string(flags) + ", expected an integer bitmask 0..7";
    TrackingSample s;
    s.t = v[0];
    Pose* poses[3] = {&s.head, &s.left, &s.right};
    for (int k = 0; k < 3; ++k) {
        const double* b = v + 1 + 7 * k;
        poses[k]->position = Eigen::Vector3f(float(b[0]), float(b[1]), float(b[2]));
        Eigen::Quaternionf q{float(b[6]), float(b[3]), float(b[4]), float(b[5])};
        const float n = q.norm();
        if (!storable_orientation(n))
            return "quaternion " + std::to_string(k + 1) + " has norm " + std::to_string(n) + ", expected 1";
        poses[k]->orientation = q.normalized();
    }
    s.flags = static_cast<uint32_t>(flags);
    *out = s;
    return {};
}

}  // namespace

Recording parse_recording(const std::string& text, const std::string& name, bool allow_partial_last_line) {
    Recording rec;
    std::istringstream in(text);
    std::string line;
    size_t lineno = 0;
    bool header_seen = false;
    double last_t = -INFINITY;
    while (std::getline(in, line)) {
        ++lineno;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        if (line[0] == '#') {
            rec.comments.push_back(line.substr(1));
            continue;
        }
        if (!header_seen) {
            if (line != kRecordingHeader)
                fail(name, lineno, std::string("expected the header line '") + kRecordingHeader + "'");
            header_seen = true;
            continue;
        }
        TrackingSample s;
        const std::string why = parse_sample(line, last_t, &s);
        if (!why.empty()) {
            // No line end after it: the writer stopped mid-line (the app died); keep what came before.
            if (allow_partial_last_line && in.eof()) {
                rec.partial_last_line = lineno;
                break;
            }
            fail(name, lineno, why);
        }
        last_t = s.t;
        rec.samples.push_back(s);
    }
    if (!header_seen) fail(name, std::max<size_t>(lineno, 1), std::string("no header line; expected '") + kRecordingHeader + "'");
    return rec;
}

std::string partial_line_note(const Recording& rec, const std::string& name) {
    if (!rec.partial_last_line) return {};
    return name + ":" + std::to_string(rec.partial_last_line) +
           ": unfinished last line left out (the recording stopped mid-line); " + std::to_string(rec.samples.size()) +
           " samples before it kept";
}

Recording read_recording(const std::string& path) {
    return parse_recording(read_file(path, "a recording CSV file"), path, true);
}

void write_recording(const std::string& path, const Recording& rec) {
    RecordingWriter w;
    std::string err;
    if (!w.open(path, rec.comments, &err)) throw std::runtime_error(err);
    for (size_t i = 0; i < rec.samples.size(); ++i)
        if (!w.append(rec.samples[i]))
            throw std::runtime_error(path + ": sample " + std::to_string(i + 1) +
                                     " not written: expected finite values, unit quaternions, flags 0..7 and t not going backwards");
    if (!w.flush()) throw std::runtime_error(path + ": write failed");
    w.close();
}

RecordingWriter::~RecordingWriter() { close(); }

bool RecordingWriter::open(const std::string& path, const std::vector<std::string>& comments, std::string* out_error) {
    close();
    file_ = open_file(path, "wb");
    if (!file_) {
        if (out_error) *out_error = path + ": cannot create (" + std::strerror(errno) + ")";
        return false;
    }
    std::setvbuf(file_, nullptr, _IONBF, 0);  // we buffer whole lines ourselves
    buffer_.assign(256 * 1024, '\0');
    used_ = 0;
    count_ = 0;
    last_t_ = 0.0;
    std::string head;
    for (const auto& c : comments) head += "#" + c + "\n";
    head += kRecordingHeader;
    head += "\n";
    if (std::fwrite(head.data(), 1, head.size(), file_) != head.size()) {
        if (out_error) *out_error = path + ": write failed";
        close();
        return false;
    }
    return true;
}

bool RecordingWriter::append(const TrackingSample& s) {
    if (!file_) return false;
    // Never write a line the reader refuses: one such line would make the whole file unreadable.
    const Pose* parts[3] = {&s.head, &s.left, &s.right};
    for (const Pose* p : parts)
        if (!p->position.allFinite() || !p->orientation.coeffs().allFinite() ||
            !storable_orientation(p->orientation.norm()))
            return false;
    if (!std::isfinite(s.t) || s.flags > kAllValid) return false;
    const double t = count_ == 0 ? 0.0 : s.t - t0_;
    if (count_ > 0 && !(t >= last_t_)) return false;
    char line[512];
    const int n = format_sample(line, sizeof line, s, t);
    if (n <= 0 || n >= int(sizeof line)) return false;
    if (used_ + n > buffer_.size() && (!flush() || used_ + n > buffer_.size())) return false;
    if (count_ == 0) t0_ = s.t;
    last_t_ = t;
    std::memcpy(buffer_.data() + used_, line, n);
    used_ += n;
    ++count_;
    return true;
}

void RecordingWriter::append_comment(const std::string& text) {
    if (!file_) return;
    const std::string line = "#" + text + "\n";
    if (used_ + line.size() > buffer_.size() && !flush()) return;
    if (line.size() > buffer_.size()) return;
    std::memcpy(buffer_.data() + used_, line.data(), line.size());
    used_ += line.size();
}

bool RecordingWriter::flush() {
    if (!file_) return false;
    if (used_ == 0) return true;
    const size_t written = std::fwrite(buffer_.data(), 1, used_, file_);
    if (written < used_) {
        // Cut short (disk full, file size limit): keep the rest, so the line that was cut is
        // finished by the next flush rather than followed by other lines.
        std::memmove(buffer_.data(), buffer_.data() + written, used_ - written);
        used_ -= written;
        std::clearerr(file_);
        return false;
    }
    used_ = 0;
    return std::fflush(file_) == 0;
}

void RecordingWriter::close() {
    if (!file_) return;
    flush();
    std::fclose(file_);
    file_ = nullptr;
}

}  // namespace intentbody
