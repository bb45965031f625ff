#pragma once
// Image and depth-map files. Every writer is atomic (temp file in the same directory + rename).
#include <cstdio>
#include <csignal>
#include <iterator>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kernels/plane.h"

namespace plensim {

// The colour filter array of a raw sensor image, named by its top-left 2 x 2 block (row by row).
enum class BayerPattern { none, rggb, bggr, grbg, gbrg };
// "rggb", "bggr", "grbg", "gbrg" (any case) or "none"; throws InputError naming the choices.
BayerPattern bayer_pattern_from(const std::string& name);
std::string to_string(BayerPattern pattern);

// 8- or 16-bit grey or colour PNG/TIFF/...; colour is converted to grey (ITU-R BT.601 weights),
// 16-bit is scaled to 8 bits: by 255 / 65535, or, with `sample_bits` N (9..16), by 255 / (2^N - 1)
// for a sensor of N bits stored in 16-bit samples (values 0..4095 of a 12-bit sensor would otherwise
// fill a sixteenth of the 8-bit range); a sample above 2^N - 1 is an error, not saturated. With a
// Bayer pattern the file must be one channel, the sensor's mosaic as recorded by a colour camera,
// and is demosaiced to grey (the same weights) first. Throws InputError naming the file on anything
// else (`sample_bits` on an 8-bit image too, a truncated JPEG).
// What the file held before the conversion to 8 bits (for a warning about unused sample bits).
struct ImageSamples {
    int file_bits = 8;          // 8 or 16 bits a sample
    unsigned largest_sample = 0;  // the largest sample of a 16-bit file as stored, any channel (0 for an 8-bit one)
    int ignored_orientation = 1;  // a TIFF's Orientation tag (2-8) when it asked for a turn that was not made; 1 otherwise
};
GreyImage read_grey_image(const std::string& path, BayerPattern bayer = BayerPattern::none, int sample_bits = 0,
                          ImageSamples* samples = nullptr);
void write_png(const std::string& path, const GreyImage& image);

// PFM, one channel, 32-bit float, stored bottom row first as the format requires; read in either byte
// order (the scale's sign: negative little-endian, positive big-endian), written little-endian.
DepthMap read_pfm(const std::string& path);
void write_pfm(const std::string& path, const DepthMap& map);

// Colour-mapped depth (0 = black) with a scale bar and its range in virtual depth.
void write_depth_png(const std::string& path, const DepthMap& map);

// Writes text atomically.
void write_text_file_atomic(const std::string& path, const std::string& text);

// While alive, the signals that end a command (SIGINT, SIGTERM, SIGHUP, SIGXFSZ) wait: a set of
// files replaced under it is replaced whole before a signal can end the process. SIGXFSZ among
// them, so that a write past the file-size limit fails (and is undone) instead. A signal mask
// would hold them for one thread only, and a process-directed signal goes to any thread that does
// not block it (OpenCV's worker threads), so the handlers themselves are swapped for one that notes
// the signal; the destructor puts the command's handlers back and raises what came meanwhile.
// Nested ones unwind in order; two threads must not hold one at the same time (the handlers are
// the process's).
class SignalsHeld {
public:
    SignalsHeld();
    ~SignalsHeld();
    SignalsHeld(const SignalsHeld&) = delete;
    SignalsHeld& operator=(const SignalsHeld&) = delete;

private:
    static constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGXFSZ};
    struct sigaction before_[std::size(kSignals)];
};

// The files one command writes, all or none. Each add_* encodes its file and writes it to a
// temporary file beside its target (InputError naming the target when that fails, e.g. a full
// disk); commit() renames them into place and removes the stale files named, with the signals
// held (SignalsHeld). Until commit() nothing at the targets changes: an error or an exception
// before it leaves an earlier run's files as they were, and the destructor removes the temporary
// files. A stale file that cannot be removed fails the commit as a rename does (nothing replaced).
// After it, the staged files and earlier-file copies that an ended process left beside the
// targets (a run killed with SIGKILL) are removed.
class OutputFileSet {
public:
    OutputFileSet() = default;
    ~OutputFileSet();
    OutputFileSet(const OutputFileSet&) = delete;
    OutputFileSet& operator=(const OutputFileSet&) = delete;

    void add_bytes(const std::string& path, std::string_view bytes);
    void add_text(const std::string& path, const std::string& text) { add_bytes(path, text); }
    void add_png(const std::string& path, const GreyImage& image);
    void add_pfm(const std::string& path, const DepthMap& map);
    void add_depth_png(const std::string& path, const DepthMap& map);
    // A file already written whole under `written` (a trace the simulation streamed to its partial
    // name), renamed to `path` at commit() with the others; removed like them if never committed.
    void adopt(const std::string& path, const std::string& written) { staged_.push_back({path, written}); }
    // `path` is removed at commit(): an earlier run's output that this one does not write.
    void remove_at_commit(const std::string& path) { stale_.push_back(path); }
    // Files added from now on reach the disk before they are renamed, and commit() syncs their
    // directories after: a merge's results may be the only copy of a shard's rows, which a power
    // loss after the command must not leave empty.
    void make_durable() { durable_ = true; }
    void commit();

private:
    bool durable_ = false;
    struct staged_file {
        std::string target, temp;
    };
    std::vector<staged_file> staged_;
    std::vector<std::string> stale_;
};

// Renames each {path, aside} pair's file from `aside` back to `path` (a failed commit's files that
// went aside). Returns "" when all are back, else " (could not put back the earlier file P as A
// (why), ...)" for the message of the error, so that the user learns where an earlier file is.
std::string put_files_back(const std::vector<std::pair<std::string, std::string>>& moved_aside);

// InputError "path: is a directory, not a <what>" or "path: <what> does not exist" unless `path`
// names a file (a directory opens as an empty stream and would read as an empty file).
void require_input_file(const std::string& path, const std::string& what);
// A text input (a design, sweep, scene, camera or calibration file) larger than this is no such
// file (an image or a disk image given by mistake): refused before it is read into memory.
inline constexpr std::uintmax_t kMaxTextInputBytes = std::uintmax_t{64} << 20;
// require_input_file, then InputError when the file is over kMaxTextInputBytes.
void require_text_input(const std::string& path, const std::string& what);
// require_text_input, then the file's bytes.
std::string read_text_input(const std::string& path, const std::string& what);

// The file an output at `path` goes to: the file a symbolic link names, or `path`. InputError when
// that is a device, FIFO or socket (writing it would replace the special file with a regular one).
std::string output_file_target(const std::string& path, const std::string& what);

// Where an output is written while it is incomplete: `path`.partial.<pid>, so that concurrent
// processes writing the same output do not collide.
std::string partial_output_path(const std::string& path);
// The process a partial output's file name belongs to: <pid> of `<name>.partial.<pid>` or of
// `<name>.partial.<pid>.<ext>` (a VCD, whose name SystemC extends); 0 for any other name.
long partial_output_owner(const std::string& file_name);
// Whether `file` is a partial output of a process that no longer runs (kill(pid, 0): ESRCH, or a
// zombie not yet reaped; a process of another user, EPERM, is running), or whose pid a process
// started after the file was last written now has (the pid was reused: the writer has ended).
bool partial_output_of_ended_process(const std::filesystem::path& file);
// Opens `partial_path` for writing an output that is renamed to `final_path` when complete (a
// trace, written while the simulation runs). A `final_path` that is a directory, or a partial file
// that cannot be created, is an InputError naming `final_path` and `what` ("VCD file").
std::FILE* open_partial_output(const std::string& final_path, const std::string& partial_path, const std::string& what);
// Whether a file another library wrote (SystemC's VCD writer, which reports no write error) may
// have been cut short: it reached the process's file size limit, or its file system has no block
// left for this user.
bool written_file_may_be_cut(const std::string& path);

}  // namespace plensim
