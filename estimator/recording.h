// The input-recording CSV (docs/formats.md): header line, '#' comment lines, one sample a line.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "estimator/tracking.h"

namespace intentbody {

inline constexpr const char* kRecordingHeader =
    "t,head_px,head_py,head_pz,head_qx,head_qy,head_qz,head_qw,"
    "lhand_px,lhand_py,lhand_pz,lhand_qx,lhand_qy,lhand_qz,lhand_qw,"
    "rhand_px,rhand_py,rhand_pz,rhand_qx,rhand_qy,rhand_qz,rhand_qw,flags";

struct Recording {
    std::vector<std::string> comments;  // without the leading '#', in file order
    std::vector<TrackingSample> samples;
    // Line number of an unfinished last line (no line end, malformed) that was left out: what a
    // writer killed mid-line leaves; 0 when there was none.
    size_t partial_last_line = 0;
};

// Throws std::runtime_error "FILE:LINE: reason" for the first malformed line. read_recording
// (a file on disk) keeps the samples before an unfinished last line and notes it in
// `partial_last_line`; parse_recording does so only with `allow_partial_last_line`.
Recording read_recording(const std::string& path);
Recording parse_recording(const std::string& text, const std::string& name = "<text>",
                          bool allow_partial_last_line = false);
void write_recording(const std::string& path, const Recording& rec);
// "NAME:LINE: unfinished last line left out (...)" for a recording with `partial_last_line`, else "".
std::string partial_line_note(const Recording& rec, const std::string& name);

// Appends samples to a CSV. Lines are formatted into a preallocated buffer and written whole, so
// the file on disk ends at a line boundary after every successful flush (a crash loses at most the
// unflushed lines). When a write is cut short (disk full), the bytes not written stay in the buffer
// and are written first by the next flush, so the file never gets a broken line in its middle;
// samples that find the buffer full are dropped whole. append() refuses (returns false for) a
// sample the reader would refuse: a non-finite value, a quaternion whose norm is not near 1,
// flags above 7, or t before the previous sample's. append() does not allocate; flush() writes and fflushes.
class RecordingWriter {
public:
    RecordingWriter() = default;
    ~RecordingWriter();
    RecordingWriter(const RecordingWriter&) = delete;
    RecordingWriter& operator=(const RecordingWriter&) = delete;

    // Creates/truncates `path`, writes the comments and the header. False (with `out_error`) on failure.
    bool open(const std::string& path, const std::vector<std::string>& comments, std::string* out_error);
    bool is_open() const { return file_ != nullptr; }
    // `t` is written relative to the first appended sample's time. False when the sample was
    // dropped (not open, refused as above, or the buffer is full and cannot be written out).
    bool append(const TrackingSample& s);
    // Adds a '#' comment line at the current position (readers accept comments anywhere).
    void append_comment(const std::string& text);
    bool flush();
    void close();
    size_t samples_written() const { return count_; }

private:
    std::FILE* file_ = nullptr;
    std::vector<char> buffer_;
    size_t used_ = 0;
    size_t count_ = 0;
    double t0_ = 0.0;
    double last_t_ = 0.0;  // the last appended sample's t (file time)
};

}  // namespace intentbody
