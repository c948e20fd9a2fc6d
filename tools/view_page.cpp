#include "view_page.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <random>
#include <stdexcept>

#include "estimator/text_util.h"

namespace intentbody::view {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

double r4(float v) { return std::round(double(v) * 1e4) / 1e4; }  // 0.1 mm: what the page needs

[[noreturn]] void bad(const std::string& name, const std::string& field, const std::string& expected,
                      const std::string& found) {
    throw std::runtime_error(name + ": " + field + ": expected " + expected + ", found " + found);
}

// Replaces the one `placeholder` of `page` by `text`.
void fill(std::string& page, const std::string& placeholder, const std::string& text) {
    const size_t at = page.find(placeholder);
    if (at == std::string::npos) throw std::runtime_error("viewer.html: no " + placeholder + " to fill");
    page.replace(at, placeholder.size(), text);
}

// Shell quoting for std::system (POSIX sh).
std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

int Replay::frames() const {
    if (!tracks.empty() && joints() > 0) return int(tracks.front().positions.size()) / joints();
    return int(markers.size());
}

void Replay::compute_errors() {
    error_cm.clear();
    joint_error_cm.clear();
    mpjpe_cm = 0.0;
    if (tracks.size() < 2 || tracks[0].positions.size() != tracks[1].positions.size()) return;
    const int J = joints(), F = frames();
    double sum = 0.0;
    for (int f = 0; f < F; ++f) {
        double frame = 0.0;
        for (int j = 0; j < J; ++j) {
            const size_t k = size_t(f) * size_t(J) + size_t(j);
            const float e = 100.f * (tracks[0].positions[k] - tracks[1].positions[k]).norm();
            joint_error_cm.push_back(e);
            frame += e;
        }
        error_cm.push_back(float(frame / J));
        sum += frame / J;
    }
    mpjpe_cm = F ? sum / F : 0.0;
}

Track clip_track(const MotionClip& clip, const std::string& name, const std::string& color) {
    Track t{name, color, {}};
    std::vector<Eigen::Vector3f> p(size_t(clip.num_joints()));
    std::vector<Eigen::Quaternionf> q(size_t(clip.num_joints()));
    for (int f = 0; f < clip.num_frames(); ++f) {
        clip_pose(clip, f, p.data(), q.data());
        t.positions.insert(t.positions.end(), p.begin(), p.end());
    }
    return t;
}

std::string to_json(const Replay& r) {
    json j = {{"format", "intentbody-replay"}, {"version", 1}, {"title", r.title}, {"fps", r.fps}, {"names", r.names},
              {"parents", r.parents}, {"live", r.live}};
    if (r.guide) {
        j["guide"] = true;
        j["captions"] = json::array();
        for (const Replay::Caption& c : r.captions)
            j["captions"].push_back({{"from", c.from}, {"to", c.to}, {"text", c.text}, {"countdown", c.countdown}});
    }
    const int J = r.joints(), F = r.frames();
    j["tracks"] = json::array();
    for (const Track& t : r.tracks) {
        json frames = json::array();
        for (int f = 0; f < F; ++f) {
            json p = json::array();
            for (int k = 0; k < J; ++k)
                for (int c = 0; c < 3; ++c) p.push_back(r4(t.positions[size_t(f * J + k)][c]));
            frames.push_back(std::move(p));
        }
        j["tracks"].push_back({{"name", t.name}, {"color", t.color}, {"frames", std::move(frames)}});
    }
    if (r.markers.empty()) {
        j["markers"] = nullptr;
    } else {
        j["markers"] = json::array();
        for (const TrackingSample& s : r.markers) {
            json m = json::array();
            for (const Pose* p : {&s.head, &s.left, &s.right})
                for (int c = 0; c < 3; ++c) m.push_back(r4(p->position[c]));
            m.push_back(s.flags);
            j["markers"].push_back(std::move(m));
        }
    }
    if (r.error_cm.empty()) {
        j["error_cm"] = j["joint_error_cm"] = j["mpjpe_cm"] = nullptr;
    } else {
        json e = json::array(), je = json::array();
        for (float v : r.error_cm) e.push_back(r4(v));
        for (int f = 0; f < F; ++f) {
            json row = json::array();
            for (int k = 0; k < J; ++k) row.push_back(std::round(r.joint_error_cm[size_t(f * J + k)] * 100.0) / 100.0);
            je.push_back(std::move(row));
        }
        j["error_cm"] = std::move(e);
        j["joint_error_cm"] = std::move(je);
        j["mpjpe_cm"] = r.mpjpe_cm;
    }
    return j.dump();
}

Replay from_json(const std::string& text, const std::string& name) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        bad(name, "file", "a replay (JSON)", std::string("invalid JSON (") + e.what() + ")");
    }
    if (!j.is_object() || j.value("format", "") != "intentbody-replay")
        bad(name, "format", "\"intentbody-replay\" (written by intentbody eval --save)", j.is_object() ? j.value("format", "none") : "not an object");
    Replay r;
    try {
        r.title = j.at("title").get<std::string>();
        r.fps = j.at("fps").get<double>();
        r.names = j.at("names").get<std::vector<std::string>>();
        r.parents = j.at("parents").get<std::vector<int>>();
        const int J = r.joints();
        if (!(r.fps > 0.0)) bad(name, "fps", "a positive number", j["fps"].dump());
        if (int(r.parents.size()) != J) bad(name, "parents", std::to_string(J) + " entries (one per name)", std::to_string(r.parents.size()));
        for (const json& t : j.at("tracks")) {
            Track tr{t.at("name").get<std::string>(), t.at("color").get<std::string>(), {}};
            for (const json& f : t.at("frames")) {
                if (!f.is_array() || int(f.size()) != 3 * J)
                    bad(name, "tracks." + tr.name + ".frames[" + std::to_string(tr.positions.size() / size_t(std::max(J, 1))) + "]",
                        std::to_string(3 * J) + " numbers", f.is_array() ? std::to_string(f.size()) : f.type_name());
                for (int k = 0; k < J; ++k) tr.positions.emplace_back(f[size_t(3 * k)].get<float>(), f[size_t(3 * k + 1)].get<float>(), f[size_t(3 * k + 2)].get<float>());
            }
            if (!r.tracks.empty() && tr.positions.size() != r.tracks.front().positions.size())
                bad(name, "tracks." + tr.name + ".frames", std::to_string(r.frames()) + " frames (as the first track)",
                    std::to_string(tr.positions.size() / size_t(std::max(J, 1))));
            r.tracks.push_back(std::move(tr));
        }
        if (j.contains("markers") && j["markers"].is_array())
            for (const json& m : j["markers"]) {
                if (!m.is_array() || m.size() != 10) bad(name, "markers[" + std::to_string(r.markers.size()) + "]", "10 numbers", m.dump().substr(0, 40));
                TrackingSample s;
                Pose* parts[3] = {&s.head, &s.left, &s.right};
                for (int k = 0; k < 3; ++k) parts[k]->position = Eigen::Vector3f(m[size_t(3 * k)].get<float>(), m[size_t(3 * k + 1)].get<float>(), m[size_t(3 * k + 2)].get<float>());
                s.flags = m[9].get<uint32_t>();
                r.markers.push_back(s);
            }
    } catch (const json::exception& e) {
        bad(name, "replay", "the fields title, fps, names, parents, tracks of docs/formats.md, \"Replay file\"", e.what());
    }
    if (!r.markers.empty() && !r.tracks.empty() && int(r.markers.size()) != r.frames())
        bad(name, "markers", std::to_string(r.frames()) + " entries (one per frame)", std::to_string(r.markers.size()));
    r.compute_errors();
    return r;
}

std::string viewer_dir() {
    std::vector<std::string> dirs;
    if (const char* e = std::getenv("INTENTBODY_VIEWER_DIR"); e && *e) dirs.push_back(e);
    dirs.push_back(INTENTBODY_VIEWER_BUILD_DIR);
    dirs.push_back(INTENTBODY_VIEWER_INSTALL_DIR);
    std::string looked;
    for (const std::string& d : dirs) {
        if (fs::exists(fs::path(d) / "three.module.min.js") && fs::exists(fs::path(d) / "viewer.html")) return d;
        looked += (looked.empty() ? "" : ", ") + d;
    }
    throw std::runtime_error("the 3D viewer's files (viewer.html and three.js) are not in " + looked +
                             "; run scripts/bootstrap (it installs three.js from npm into tools/viewer) and build again");
}

std::string page_html(const Replay& r) {
    const fs::path dir = viewer_dir();
    std::string page = read_file((dir / "viewer.html").string(), "the viewer page");
    fill(page, "@THREE@", read_file((dir / "three.module.min.js").string(), "three.js"));
    fill(page, "@VIEWER@", read_file((dir / "viewer.js").string(), "the viewer script"));
    std::string data = to_json(r);
    for (size_t at = data.find("</"); at != std::string::npos; at = data.find("</", at + 2)) data.replace(at, 2, "<\\/");
    fill(page, "@DATA@", data);
    return page;
}

void write_page(const std::string& path, const Replay& r) {
    const std::string page = page_html(r);
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot be created");
    f << page;
    if (!f) throw std::runtime_error(path + ": write failed");
}

namespace {

// $`env` when set, else the first of `names` on PATH, else "".
std::string find_program(const char* env, std::initializer_list<const char*> names) {
    if (const char* e = std::getenv(env); e && *e) return e;
    const char* path = std::getenv("PATH");
    std::string p = path ? path : "/usr/bin:/bin";
    for (size_t at = 0; at <= p.size();) {
        const size_t end = std::min(p.find(':', at), p.size());
        for (const char* exe : names) {
            const fs::path c = fs::path(p.substr(at, end - at)) / exe;
            std::error_code ec;
            if (end > at && fs::is_regular_file(c, ec)) return c.string();
        }
        at = end + 1;
    }
    return {};
}

}  // namespace

std::string find_chromium() { return find_program("INTENTBODY_CHROMIUM", {"chromium", "chromium-browser"}); }
std::string find_ffmpeg() { return find_program("INTENTBODY_FFMPEG", {"ffmpeg"}); }

namespace {

std::string chromium_command(const std::string& chromium, const std::string& profile, int width, int height) {
    // Software WebGL (SwiftShader through ANGLE): no GPU needed. The virtual time budget lets the
    // page's modules load and its first frame render before the screenshot or the DOM is taken.
    return quote(chromium) + " --headless=new --no-sandbox --disable-gpu-sandbox --use-angle=swiftshader" +
           " --enable-unsafe-swiftshader --hide-scrollbars --mute-audio --no-first-run --user-data-dir=" + quote(profile) +
           " --window-size=" + std::to_string(width) + "," + std::to_string(height) + " --virtual-time-budget=5000";
}

// Runs headless Chromium on page `html` (+ `hash`) with `what` (--screenshot=... or --dump-dom),
// stdout to `out`; its exit status.
int run_chromium(const std::string& html, const std::string& hash, const std::string& what, const std::string& out,
                 int width, int height) {
    const std::string chromium = find_chromium();
    if (chromium.empty())
        throw std::runtime_error("no Chromium to render with (apt-get install chromium, or set INTENTBODY_CHROMIUM); " +
                                 html + " can be opened in any browser");
    const fs::path profile = fs::temp_directory_path() / ("intentbody-view-" + std::to_string(std::random_device{}()));
    const bool http = html.rfind("http://", 0) == 0;
    const std::string url = (http ? html : "file://" + fs::absolute(html).string()) + (hash.empty() ? "" : "#" + hash);
    const std::string cmd = chromium_command(chromium, profile.string(), width, height) + " " + what + " " + quote(url) +
                            " > " + quote(out) + " 2> /dev/null";
    const int rc = std::system(cmd.c_str());
    std::error_code ec;
    fs::remove_all(profile, ec);
    return rc;
}

}  // namespace

void render_png(const std::string& html, const std::string& png, int frame, int width, int height) {
    std::error_code ec;
    fs::remove(png, ec);
    const int rc = run_chromium(html, "frame=" + std::to_string(frame),
                                "--screenshot=" + quote(fs::absolute(png).string()), "/dev/null", width, height);
    if (rc != 0 || !fs::exists(png))
        throw std::runtime_error(png + ": headless Chromium (" + find_chromium() + ") did not render " + html +
                                 " (exit status " + std::to_string(rc) + ")");
}

std::string dump_dom(const std::string& html, const std::string& hash, int width, int height) {
    const fs::path out = fs::temp_directory_path() / ("intentbody-dom-" + std::to_string(std::random_device{}()) + ".html");
    const int rc = run_chromium(html, hash, "--dump-dom", out.string(), width, height);
    const std::string dom = read_file(out.string(), "Chromium's DOM dump");
    std::error_code ec;
    fs::remove(out, ec);
    if (rc != 0 || dom.empty())
        throw std::runtime_error(html + ": headless Chromium (" + find_chromium() + ") gave no DOM (exit status " +
                                 std::to_string(rc) + ")");
    return dom;
}

namespace {

// The bytes of base64 `text` (RFC 4648, padded); throws naming `what` at the first bad character.
std::string base64_decode(const std::string& text, size_t begin, size_t end, const std::string& what) {
    std::string out;
    out.reserve((end - begin) / 4 * 3);
    unsigned acc = 0;
    int bits = 0;
    for (size_t i = begin; i < end && text[i] != '='; ++i) {
        const char c = text[i];
        const int v = c >= 'A' && c <= 'Z' ? c - 'A' : c >= 'a' && c <= 'z' ? c - 'a' + 26 : c >= '0' && c <= '9' ? c - '0' + 52
                      : c == '+' ? 62 : c == '/' ? 63 : -1;
        if (v < 0) throw std::runtime_error(what + ": not base64 at character " + std::to_string(i - begin));
        acc = (acc << 6) | unsigned(v);
        if ((bits += 6) >= 8) {
            bits -= 8;
            out += char((acc >> bits) & 0xff);
        }
    }
    return out;
}

}  // namespace

std::vector<std::string> render_frames(const std::string& html, int from, int to, int step, int width, int height) {
    const std::string dom = dump_dom(html, "export=" + std::to_string(from) + "," + std::to_string(to) + "," + std::to_string(step) + "," +
                                         std::to_string(width) + "," + std::to_string(height),
                                     width, height);
    const std::string tag = "<pre id=\"export\">", prefix = "data:image/png;base64,";
    const size_t a = dom.find(tag), b = a == std::string::npos ? a : dom.find("</pre>", a);
    if (b == std::string::npos) throw std::runtime_error(html + ": the page wrote no <pre id=\"export\"> (is it a viewer page?)");
    std::vector<std::string> frames;
    for (size_t at = a + tag.size(); at < b;) {
        const size_t end = std::min(dom.find('\n', at), b);
        if (dom.compare(at, prefix.size(), prefix) != 0)
            throw std::runtime_error(html + ": export line " + std::to_string(frames.size() + 1) + ": expected a PNG data URL");
        frames.push_back(base64_decode(dom, at + prefix.size(), end, html + ": export frame " + std::to_string(frames.size())));
        at = end + 1;
    }
    if (frames.empty()) throw std::runtime_error(html + ": no frames in " + std::to_string(from) + ".." + std::to_string(to));
    return frames;
}

void encode_video(const std::vector<std::string>& frames, double fps, const std::string& out) {
    const std::string ffmpeg = find_ffmpeg();
    if (ffmpeg.empty()) throw std::runtime_error(out + ": no ffmpeg to encode with (apt-get install ffmpeg, or set INTENTBODY_FFMPEG)");
    const bool gif = out.size() >= 4 && out.compare(out.size() - 4, 4, ".gif") == 0;
    const fs::path dir = fs::temp_directory_path() / ("intentbody-frames-" + std::to_string(std::random_device{}()));
    fs::create_directories(dir);
    for (size_t i = 0; i < frames.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "f%05zu.png", i);
        std::ofstream f(dir / name, std::ios::binary);
        f << frames[i];
        if (!f) throw std::runtime_error((dir / name).string() + ": write failed");
    }
    // GIF: one palette made for the whole clip (few colours: background, grid, avatar), looping.
    // MP4: H.264 in yuv420p, which every player takes (so even sizes), index at the front.
    const std::string codec = gif ? " -filter_complex '[0:v]split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=none' -loop 0"
                                  : " -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -pix_fmt yuv420p -crf 20 -movflags +faststart";
    const std::string log = (dir / "ffmpeg.log").string();
    char rate[32];
    std::snprintf(rate, sizeof rate, "%.6g", fps);
    std::error_code ec;
    fs::remove(out, ec);
    const std::string cmd = quote(ffmpeg) + " -nostdin -y -loglevel error -framerate " + rate + " -i " +
                            quote((dir / "f%05d.png").string()) + codec + " " + quote(out) + " > " + quote(log) + " 2>&1";
    const int rc = std::system(cmd.c_str());
    std::string why;
    if (rc != 0 || !fs::exists(out)) {
        std::ifstream l(log);
        std::getline(l, why);
    }
    fs::remove_all(dir, ec);
    if (rc != 0 || !fs::exists(out))
        throw std::runtime_error(out + ": ffmpeg (" + ffmpeg + ") failed (exit status " + std::to_string(rc) + "): " + why);
}

}  // namespace intentbody::view
