#include "kernels/image_io.h"

#include <charconv>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <chrono>
#include <optional>
#include <filesystem>
#include <string_view>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <tiffio.h>

#include "kernels/errors.h"

namespace plensim {
namespace {

// Redirects file descriptor 2 to /dev/null for its lifetime.
// What a decoder prints on stderr while this lives, kept instead of shown (the user gets one line
// from us): libjpeg says "Corrupt JPEG data" and decodes the image all the same, which only its
// words tell; libtiff's warnings about private tags are only discarded.
class StderrCapture {
public:
    StderrCapture() : saved_(::dup(2)), file_(std::tmpfile()) {
        std::fflush(stderr);
        if (file_) {
            ::dup2(::fileno(file_), 2);
        } else if (const int null_fd = ::open("/dev/null", O_WRONLY); null_fd >= 0) {   // no temporary file: discarded, unread
            ::dup2(null_fd, 2);
            ::close(null_fd);
        }
    }
    ~StderrCapture() {
        restore();
        if (file_) std::fclose(file_);
    }
    StderrCapture(const StderrCapture&) = delete;
    StderrCapture& operator=(const StderrCapture&) = delete;

    // Ends the capture; the text printed until then.
    std::string text() {
        restore();
        std::string out;
        if (!file_) return out;
        std::rewind(file_);
        char buf[4096];
        for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, file_)) > 0 && out.size() < (1u << 16);) out.append(buf, n);
        return out;
    }

private:
    void restore() {
        std::fflush(stderr);
        if (saved_ >= 0) {
            ::dup2(saved_, 2);
            ::close(saved_);
            saved_ = -1;
        }
    }
    int saved_;
    std::FILE* file_;
};

// The PNG encoding of `mat` (InputError naming `path` when it fails), as the bytes of a file.
std::string png_bytes(const std::string& path, const cv::Mat& mat) {
    std::vector<unsigned char> buf;
    if (!cv::imencode(".png", mat, buf)) throw InputError(located(path, 0, "PNG encoding failed"));
    return {buf.begin(), buf.end()};
}

// PFM, one channel, little endian, bottom row first.
std::string pfm_bytes(const DepthMap& map) {
    // The floats are copied in the host's byte order; the scale's sign says which it is (PFM: < 0 little-endian).
    const char* scale = std::endian::native == std::endian::little ? "-1.0" : "1.0";
    std::string s = "Pf\n" + std::to_string(map.width) + " " + std::to_string(map.height) + "\n" + scale + "\n";
    const std::size_t header = s.size();
    s.resize(header + map.size() * sizeof(float));
    char* dst = s.data() + header;
    for (int y = map.height - 1; y >= 0; --y) {
        std::memcpy(dst, &map.data[map.index(0, y)], sizeof(float) * static_cast<std::size_t>(map.width));
        dst += sizeof(float) * static_cast<std::size_t>(map.width);
    }
    return s;
}

cv::Mat depth_png_image(const DepthMap& map);

}  // namespace

namespace {
// The signal that came while a SignalsHeld lived: a handler can tell nothing but process-wide
// state (as apps/runtime/interrupt_cleanup.h's table of paths), so this is the file's one global.
// Lock-free, so that a handler on another thread may set it (a volatile sig_atomic_t is only
// safe for the thread the handler interrupts).
std::atomic<int> g_held_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
extern "C" void note_held_signal(int sig) { g_held_signal.store(sig); }
}  // namespace

SignalsHeld::SignalsHeld() {
    struct sigaction note {};
    note.sa_handler = note_held_signal;
    sigemptyset(&note.sa_mask);
    note.sa_flags = SA_RESTART;
    for (std::size_t i = 0; i < std::size(kSignals); ++i) sigaction(kSignals[i], &note, &before_[i]);
}

SignalsHeld::~SignalsHeld() {
    for (std::size_t i = 0; i < std::size(kSignals); ++i) sigaction(kSignals[i], &before_[i], nullptr);
    // Now the command's own handler (its clean-up, then the default action), or the one of an
    // enclosing SignalsHeld, which notes it again; an ignored signal stays ignored.
    if (const int sig = g_held_signal.exchange(0)) std::raise(sig);
}

namespace {

// The staged files and earlier-file copies (`<name>.partial.<pid>[.<ext>][.earlier]`) of ended
// processes beside `target`, which has just been committed: a copy of an earlier file is removed
// only now that the target is in place, so no file is lost.
void remove_ended_processes_partials(const std::string& target) {
    const std::filesystem::path t(target);
    const std::string prefix = t.filename().string() + ".partial.";
    std::error_code ec;   // after the commit: nothing here may throw
    for (std::filesystem::directory_iterator it(t.parent_path().empty() ? "." : t.parent_path(), ec), end; !ec && it != end;
         it.increment(ec)) {
        const std::string name = it->path().filename().string();
        std::error_code rm;
        if (name.rfind(prefix, 0) == 0 && partial_output_of_ended_process(it->path())) std::filesystem::remove(it->path(), rm);
    }
}

}  // namespace

std::string put_files_back(const std::vector<std::pair<std::string, std::string>>& moved_aside) {
    std::string left_aside;
    for (const auto& [path, aside] : moved_aside) {
        std::error_code ec;
        std::filesystem::rename(aside, path, ec);
        if (ec) left_aside += (left_aside.empty() ? "" : ", ") + path + " as " + aside + " (" + ec.message() + ")";
    }
    return left_aside.empty() ? left_aside : " (could not put back the earlier file " + left_aside + ")";
}

OutputFileSet::~OutputFileSet() {
    std::error_code ec;
    for (const staged_file& f : staged_) std::filesystem::remove(f.temp, ec);
}

void OutputFileSet::add_bytes(const std::string& given_path, std::string_view bytes) {
    const std::string path = output_file_target(given_path, "output");
    staged_file f{path, partial_output_path(path)};   // the same staging name as the traces'
    // The stream leaves the system call's errno in place: say why (no space, no permission).
    const auto reason = [] { return errno ? std::string(": ") + std::strerror(errno) : std::string(); };
    errno = 0;
    std::ofstream out(f.temp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(located(path, 0, "cannot write file" + reason()));
    staged_.push_back(f);   // removed again by the destructor unless committed
    errno = 0;
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw InputError(located(path, 0, "write failed" + reason()));
    if (durable_) {
        const int fd = ::open(f.temp.c_str(), O_RDONLY);
        errno = 0;
        const bool synced = fd >= 0 && ::fsync(fd) == 0;
        if (fd >= 0) ::close(fd);
        if (!synced) throw InputError(located(path, 0, "write failed (fsync)" + reason()));
    }
}

void OutputFileSet::add_png(const std::string& path, const GreyImage& image) {
    add_bytes(path, png_bytes(path, cv::Mat(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data.data()))));
}

void OutputFileSet::add_pfm(const std::string& path, const DepthMap& map) { add_bytes(path, pfm_bytes(map)); }

void OutputFileSet::add_depth_png(const std::string& path, const DepthMap& map) {
    add_bytes(path, png_bytes(path, depth_png_image(map)));
}

void OutputFileSet::commit() {
    const SignalsHeld held;   // a signal now would leave some files replaced and some not
    // A target that is a directory cannot be replaced: refuse before anything is renamed.
    for (const staged_file& f : staged_) {
        std::error_code ec;
        if (std::filesystem::is_directory(f.target, ec))
            throw InputError(located(f.target, 0, "is a directory, not a file the run can replace"));
    }
    // The stale files go aside first (renamed, so that one that cannot be removed, e.g. immutable,
    // fails the commit before any target is replaced), and back again if a later step fails.
    std::vector<std::pair<std::string, std::string>> stale_aside;   // {path, its name aside}
    auto put_stale_back = [&] {
        std::string left_aside = put_files_back(stale_aside);
        stale_aside.clear();
        return left_aside;
    };
    for (const std::string& path : stale_) {
        std::error_code ec;
        const std::filesystem::file_status stale = std::filesystem::symlink_status(path, ec);
        if (!std::filesystem::exists(stale)) continue;
        if (std::filesystem::is_directory(stale)) {   // not an earlier output: the user's, left alone
            const std::string left_aside = put_stale_back();
            throw InputError(located(path, 0, "is a directory where this run would remove an earlier file" + left_aside));
        }
        const std::string aside = partial_output_path(path) + ".earlier";
        std::filesystem::rename(path, aside, ec);
        if (ec) {
            const std::string why = ec.message();
            const std::string left_aside = put_stale_back();
            throw InputError(located(path, 0, "cannot remove this earlier file, which this run does not write: " + why + left_aside));
        }
        stale_aside.emplace_back(path, aside);
    }
    // The earlier files stay reachable under a second name until every rename has succeeded, so a
    // rename that fails part-way puts the earlier ones back: all or none. The second name is a
    // hard link (the target stays in place), or where no link can be made (vfat, a link limit) the
    // earlier file itself moved aside until its replacement comes.
    struct earlier_file {
        bool existed = false;
        std::string backup;   // its second name; empty when it did not exist or has been put back
        bool moved = false;   // the backup is the file itself: the target is absent until renamed
    };
    std::vector<earlier_file> earlier(staged_.size());
    auto put_back = [&](std::size_t j) {   // the earlier file at its target again; false if that failed
        std::error_code ec;
        if (earlier[j].backup.empty()) {
            if (!earlier[j].existed) std::filesystem::remove(staged_[j].target, ec);
            return !ec;
        }
        std::filesystem::rename(earlier[j].backup, staged_[j].target, ec);
        if (!ec) earlier[j].backup.clear();
        return !ec;
    };
    auto kept_copies = [&] {   // the backups left because putting them back failed
        std::string list;
        for (const earlier_file& e : earlier)
            if (!e.backup.empty()) list += (list.empty() ? "" : ", ") + e.backup;
        return list.empty() ? list : " (the earlier files are kept as " + list + ")";
    };
    for (std::size_t i = 0; i < staged_.size(); ++i) {
        std::error_code ec;
        if (!std::filesystem::exists(staged_[i].target, ec)) continue;
        earlier[i].existed = true;
        const std::string backup = staged_[i].temp + ".earlier";
        std::filesystem::remove(backup, ec);
        std::filesystem::create_hard_link(staged_[i].target, backup, ec);
        if (ec) {
            ec.clear();
            std::filesystem::rename(staged_[i].target, backup, ec);
            earlier[i].moved = !ec;
        }
        if (ec) {   // no second name: refuse before anything is replaced
            const std::string why = ec.message();
            for (std::size_t j = 0; j < i; ++j) {
                std::error_code gone;
                if (earlier[j].moved) put_back(j);
                else if (!earlier[j].backup.empty()) {
                    std::filesystem::remove(earlier[j].backup, gone);
                    earlier[j].backup.clear();
                }
            }
            const std::string left_aside = put_stale_back();
            throw InputError(located(staged_[i].target, 0, "cannot keep the earlier file while replacing it: " + why + kept_copies() + left_aside));
        }
        earlier[i].backup = backup;
    }
    for (std::size_t i = 0; i < staged_.size(); ++i) {
        std::error_code ec;
        std::filesystem::rename(staged_[i].temp, staged_[i].target, ec);
        if (!ec) continue;
        for (std::size_t j = 0; j < staged_.size(); ++j) {
            std::error_code gone;
            if (j < i || earlier[j].moved) put_back(j);   // replaced, or moved aside: back it comes
            else if (!earlier[j].backup.empty()) {         // a link beside the untouched earlier file
                std::filesystem::remove(earlier[j].backup, gone);
                earlier[j].backup.clear();
            }
        }
        const std::string left_aside = put_stale_back();
        const std::string message = "cannot rename temporary file: " + ec.message() + kept_copies() + left_aside;
        const std::string target = staged_[i].target;
        staged_.erase(staged_.begin(), staged_.begin() + static_cast<std::ptrdiff_t>(i));   // renamed or put back
        throw InputError(located(target, 0, message));
    }
    std::vector<std::string> committed;
    for (staged_file& f : staged_) committed.push_back(f.target), f.temp.clear();   // in place: nothing for the destructor to remove
    staged_.clear();
    for (const earlier_file& e : earlier) {
        std::error_code ec;
        if (!e.backup.empty()) std::filesystem::remove(e.backup, ec);
    }
    for (const auto& [path, aside] : stale_aside) {
        std::error_code ec;
        std::filesystem::remove(aside, ec);
    }
    stale_.clear();
    for (const std::string& target : committed) remove_ended_processes_partials(target);
    if (durable_) {   // the renames themselves, in each directory once
        std::vector<std::string> dirs;
        for (const std::string& target : committed) dirs.push_back(std::filesystem::path(target).parent_path().string());
        std::sort(dirs.begin(), dirs.end());
        dirs.erase(std::unique(dirs.begin(), dirs.end()), dirs.end());
        for (const std::string& dir : dirs)
            if (const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY); fd >= 0) {
                ::fsync(fd);
                ::close(fd);
            }
    }
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
    OutputFileSet files;
    files.add_text(path, text);
    files.commit();
}

std::string output_file_target(const std::string& path, const std::string& what) {
    std::error_code ec;
    // Through a symbolic link to the file it names: renaming onto the link would replace the link.
    const std::string target = std::filesystem::is_symlink(path, ec) ? std::filesystem::weakly_canonical(path, ec).string() : path;
    const std::filesystem::file_status st = std::filesystem::status(target, ec);
    if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) && !std::filesystem::is_directory(st))
        // A device (/dev/null), a FIFO or a socket would be replaced by a regular file.
        throw InputError(located(path, 0, "is not a regular file (a device, FIFO or socket); write the " + what + " to a file"));
    return target;
}

void require_input_file(const std::string& path, const std::string& what) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        const bool vowel = !what.empty() && std::string_view("aeiou").find(what.front()) != std::string_view::npos;
        throw InputError(located(path, 0, std::string("is a directory, not ") + (vowel ? "an " : "a ") + what));
    }
    if (!std::filesystem::exists(path, ec)) throw InputError(located(path, 0, what + " does not exist"));
    // A device or FIFO (/dev/zero) never ends: it would be read until memory runs out.
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(located(path, 0, "is not a regular file (a device or FIFO); the " + what + " must be one"));
}

void require_text_input(const std::string& path, const std::string& what) {
    require_input_file(path, what);
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (!ec && bytes > kMaxTextInputBytes) {
        char size[64];   // the bytes too: 64 MiB and one byte would read "64.0 MiB"
        std::snprintf(size, sizeof size, "%.1f MiB (%ju bytes)", static_cast<double>(bytes) / (1 << 20), bytes);
        throw InputError(located(path, 0, "a " + what + " of " + size + ": larger than the " + std::to_string(kMaxTextInputBytes >> 20) +
                                              " MiB any " + what + " takes (is it the right file?)"));
    }
}

std::string read_text_input(const std::string& path, const std::string& what) {
    require_text_input(path, what);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(located(path, 0, "cannot open the " + what));
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string partial_output_path(const std::string& path) { return path + ".partial." + std::to_string(::getpid()); }

long partial_output_owner(const std::string& file_name) {
    constexpr std::string_view marker = ".partial.";
    const std::size_t at = file_name.rfind(marker);
    if (at == std::string::npos) return 0;
    const char* last = file_name.data() + file_name.size();
    long pid = 0;
    const auto [end, error] = std::from_chars(file_name.data() + at + marker.size(), last, pid);
    // The pid ends the name, or an extension follows it.
    const bool ends_well = end == last || (*end == '.' && end + 1 != last);
    return error == std::errc() && pid > 0 && ends_well ? pid : 0;
}

namespace {

// When a process started, in seconds since the epoch, from its /proc/<pid>/stat text (field 22, clock
// ticks after boot, plus /proc/stat's btime); nullopt where /proc does not say.
std::optional<double> process_start_s(const std::string& stat_text) {
    const std::size_t name_end = stat_text.rfind(')');
    if (name_end == std::string::npos || name_end + 2 > stat_text.size()) return std::nullopt;
    std::istringstream fields(stat_text.substr(name_end + 2));   // field 3 (state) onwards
    std::string field;
    for (int n = 3; n <= 22 && fields >> field; ++n)
        if (n == 22) {
            std::ifstream boot("/proc/stat");
            for (std::string key; boot >> key;)
                if (key == "btime") {
                    double btime = 0;
                    if (!(boot >> btime)) return std::nullopt;
                    const long ticks = ::sysconf(_SC_CLK_TCK);
                    unsigned long long started_ticks = 0;   // from_chars: nothing here may throw (a commit calls it)
                    const auto [end, err] = std::from_chars(field.data(), field.data() + field.size(), started_ticks);
                    if (err != std::errc() || end != field.data() + field.size() || ticks <= 0) return std::nullopt;
                    return btime + static_cast<double>(started_ticks) / static_cast<double>(ticks);
                }
            return std::nullopt;
        }
    return std::nullopt;
}

}  // namespace

bool partial_output_of_ended_process(const std::filesystem::path& file) {
    const long pid = partial_output_owner(file.filename().string());
    if (pid <= 0) return false;
    if (::kill(static_cast<pid_t>(pid), 0) != 0) return errno == ESRCH;
    // A zombie has ended but is not reaped yet (a sweep's point worker until init takes it):
    // its state in /proc/<pid>/stat, after the parenthesised command name, is Z.
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    const std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const std::size_t name_end = text.rfind(')');
    if (name_end != std::string::npos && name_end + 2 < text.size() && text[name_end + 2] == 'Z') return true;
    // A process that started after the file's inode last changed is not its writer: the pid was
    // reused. The change time, not the modification time: a commit's copy of the earlier file
    // (`.earlier`, a hard link or a rename) keeps the earlier file's mtime, but the link or rename
    // sets its ctime. 2 s of slack for btime's whole seconds and the file system's clock.
    struct stat st {};
    const std::optional<double> started = process_start_s(text);
    if (::stat(file.c_str(), &st) != 0 || !started) return false;
    const double changed_s = static_cast<double>(st.st_ctim.tv_sec) + static_cast<double>(st.st_ctim.tv_nsec) * 1e-9;
    return *started > changed_s + 2.0;
}

std::FILE* open_partial_output(const std::string& final_path, const std::string& partial_path, const std::string& what) {
    if (std::filesystem::is_directory(final_path)) throw InputError(final_path + ": is a directory, not a " + what);
    std::FILE* file = std::fopen(partial_path.c_str(), "wb");
    if (!file) throw InputError(final_path + ": cannot create the " + what + ": " + std::strerror(errno));
    return file;
}

bool written_file_may_be_cut(const std::string& path) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) return true;
    rlimit limit{};
    if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && size >= limit.rlim_cur) return true;
    struct statvfs fs {};
    if (::statvfs(path.c_str(), &fs) != 0) return false;
    const auto free_blocks = ::geteuid() == 0 ? fs.f_bfree : fs.f_bavail;   // root may use the reserved blocks
    return free_blocks == 0;
}

BayerPattern bayer_pattern_from(const std::string& name) {
    std::string lower(name);
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    for (BayerPattern p : {BayerPattern::none, BayerPattern::rggb, BayerPattern::bggr, BayerPattern::grbg, BayerPattern::gbrg})
        if (lower == to_string(p)) return p;
    throw InputError("unknown Bayer pattern '" + name + "' (expected rggb, bggr, grbg, gbrg or none)");
}

std::string to_string(BayerPattern pattern) {
    switch (pattern) {
        case BayerPattern::rggb: return "rggb";
        case BayerPattern::bggr: return "bggr";
        case BayerPattern::grbg: return "grbg";
        case BayerPattern::gbrg: return "gbrg";
        case BayerPattern::none: break;
    }
    return "none";
}

namespace {

int bayer_to_grey_code(BayerPattern pattern) {
    switch (pattern) {
        case BayerPattern::rggb: return cv::COLOR_BayerRGGB2GRAY;
        case BayerPattern::bggr: return cv::COLOR_BayerBGGR2GRAY;
        case BayerPattern::grbg: return cv::COLOR_BayerGRBG2GRAY;
        case BayerPattern::gbrg: return cv::COLOR_BayerGBRG2GRAY;
        case BayerPattern::none: break;
    }
    return -1;
}

// True for a JPEG (it starts with the SOI marker FF D8) without an EOI marker (FF D9) after its
// last start-of-scan marker (FF DA): the file was cut inside the scan. libjpeg only warns
// ("Premature end of JPEG file") and fills the missing rows with grey. Entropy-coded data never
// holds an unstuffed FF DA, so the last one starts the last scan; an EXIF thumbnail's scan and EOI
// come before the image's.
bool is_truncated_jpeg(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char soi[2] = {};
    if (!in.read(soi, 2) || static_cast<unsigned char>(soi[0]) != 0xFF || static_cast<unsigned char>(soi[1]) != 0xD8) return false;
    std::ostringstream rest;
    rest << in.rdbuf();
    const std::string bytes = rest.str();
    const std::size_t scan = bytes.rfind("\xFF\xDA");
    return scan == std::string::npos || bytes.find("\xFF\xD9", scan + 2) == std::string::npos;
}

}  // namespace

namespace {
// What a TIFF's first directory declares, read with libtiff (nullopt for a file that is no TIFF).
struct TiffDirectory {
    std::uint32_t width = 0, height = 0;
    std::uint16_t orientation = ORIENTATION_TOPLEFT;
    std::uint16_t bits_per_sample = 0;
    std::uint16_t sample_format = SAMPLEFORMAT_UINT;
    std::uint16_t samples_per_pixel = 1;
    std::uint16_t planar_config = PLANARCONFIG_CONTIG;
    std::uint16_t photometric = PHOTOMETRIC_MINISBLACK;
    bool tiled = false;
};

std::optional<TiffDirectory> tiff_directory(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char magic[4] = {};
    if (!in.read(magic, 4)) return std::nullopt;
    const bool little = std::memcmp(magic, "II*\0", 4) == 0, big = std::memcmp(magic, "MM\0*", 4) == 0;
    const bool big_tiff = std::memcmp(magic, "II+\0", 4) == 0 || std::memcmp(magic, "MM\0+", 4) == 0;
    if (!little && !big && !big_tiff) return std::nullopt;
    const StderrCapture quiet;   // libtiff's warnings about private tags
    TIFF* tif = TIFFOpen(path.c_str(), "r");
    if (!tif) return std::nullopt;
    TiffDirectory d;
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &d.width);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &d.height);
    TIFFGetFieldDefaulted(tif, TIFFTAG_ORIENTATION, &d.orientation);
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &d.bits_per_sample);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &d.sample_format);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &d.samples_per_pixel);
    TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &d.planar_config);
    TIFFGetField(tif, TIFFTAG_PHOTOMETRIC, &d.photometric);
    d.tiled = TIFFIsTiled(tif) != 0;
    TIFFClose(tif);
    return d;
}

// Whether every strip (or tile) of a TIFF's first directory decodes: OpenCV keeps the rows of a
// strip whose compressed data are cut or garbled as zeros and reports no error, nor for a
// compression it lacks in some builds, so the file is decoded once more with libtiff, strip by strip.
bool tiff_strips_decode(const std::string& path) {
    const StderrCapture quiet;   // libtiff's own words about the strip
    TIFF* tif = TIFFOpen(path.c_str(), "r");
    if (!tif) return false;
    bool ok = true;
    if (TIFFIsTiled(tif)) {
        std::vector<unsigned char> tile(static_cast<std::size_t>(std::max<tmsize_t>(TIFFTileSize(tif), 1)));
        for (uint32_t t = 0, n = TIFFNumberOfTiles(tif); ok && t < n; ++t)
            ok = TIFFReadEncodedTile(tif, t, tile.data(), static_cast<tmsize_t>(tile.size())) >= 0;
    } else {
        std::vector<unsigned char> strip(static_cast<std::size_t>(std::max<tmsize_t>(TIFFStripSize(tif), 1)));
        for (uint32_t st = 0, n = TIFFNumberOfStrips(tif); ok && st < n; ++st)
            ok = TIFFReadEncodedStrip(tif, st, strip.data(), static_cast<tmsize_t>(strip.size())) >= 0;
    }
    TIFFClose(tif);
    return ok;
}

// OpenCV's TIFF decoder turns the stored grid into the display one that the Orientation tag
// (TIFF 6.0 tag 274) names, even with IMREAD_UNCHANGED and IMREAD_IGNORE_ORIENTATION. The
// calibration describes the sensor, i.e. the stored grid, as a PNG or JPEG is read (OpenCV
// ignores their EXIF orientation with IMREAD_UNCHANGED): undo the turn.
cv::Mat stored_tiff_grid(const cv::Mat& decoded, std::uint16_t orientation) {
    cv::Mat stored;
    switch (orientation) {
        case ORIENTATION_TOPRIGHT: cv::flip(decoded, stored, 1); break;                    // mirrored left-right
        case ORIENTATION_BOTRIGHT: cv::flip(decoded, stored, -1); break;                   // turned 180 degrees
        case ORIENTATION_BOTLEFT: cv::flip(decoded, stored, 0); break;                     // mirrored top-bottom
        case ORIENTATION_LEFTTOP: cv::transpose(decoded, stored); break;                   // transposed
        case ORIENTATION_RIGHTTOP: cv::rotate(decoded, stored, cv::ROTATE_90_COUNTERCLOCKWISE); break;   // turned clockwise
        case ORIENTATION_RIGHTBOT: cv::transpose(decoded, stored); cv::flip(stored, stored, -1); break;  // anti-transposed
        case ORIENTATION_LEFTBOT: cv::rotate(decoded, stored, cv::ROTATE_90_CLOCKWISE); break;           // turned anticlockwise
        default: stored = decoded; break;
    }
    return stored;
}

// A TIFF that declares 12 bits per sample reaches us widened to 0..65535 by OpenCV: its samples
// then use all 16 bits, which a user who knows the file as 12-bit would not expect. A TIFF by its
// header (tiff_directory), not by its file name.
std::string tiff_widening_note(const std::optional<TiffDirectory>& tiff) {
    return tiff ? " (a TIFF of fewer bits per sample is read widened to 0..65535 and needs no --sample-bits)" : "";
}
}  // namespace

GreyImage read_grey_image(const std::string& path, BayerPattern bayer, int sample_bits, ImageSamples* samples) {
    if (sample_bits != 0 && (sample_bits < 9 || sample_bits > 16))
        throw InputError(located(path, 0, "sample bits " + std::to_string(sample_bits) + ": expected 9 to 16 (a 16-bit image's significant bits)"));
    require_input_file(path, "image file");
    cv::Mat m;
    std::string decoder_words;
    {
        // libpng, libjpeg and libtiff print their own diagnostics on stderr; the user gets one line from us.
        StderrCapture decoder;
        try {
            m = cv::imread(path, cv::IMREAD_UNCHANGED);
        } catch (const cv::Exception& e) {
            // A good file too large to decode is no corrupt one: say which limit it met.
            if (e.code == cv::Error::StsNoMem)
                throw InputError(located(path, 0, "cannot decode image: out of memory for its samples (the image is too large for this machine)"));
            if (e.err.find("CV_IO_MAX_IMAGE_PIXELS") != std::string::npos)
                throw InputError(located(path, 0, "cannot decode image: more than 2^30 pixels, the most OpenCV's decoders take "
                                                  "(CV_IO_MAX_IMAGE_PIXELS)"));
            m = cv::Mat();
        }
        decoder_words = decoder.text();
    }
    if (const std::size_t at = decoder_words.find("Corrupt JPEG data"); !m.empty() && at != std::string::npos) {
        const std::string words = decoder_words.substr(at, decoder_words.find('\n', at) - at);
        throw InputError(located(path, 0, "cannot decode image (corrupt JPEG: the decoder says \"" + words + "\")"));
    }
    const std::optional<TiffDirectory> tiff = tiff_directory(path);
    if (!m.empty() && tiff && !tiff_strips_decode(path))
        throw InputError(located(path, 0, "cannot decode image (corrupt TIFF: a strip or tile of its data does not decode)"));
    if (m.empty() && tiff && (tiff->sample_format != SAMPLEFORMAT_UINT || (tiff->bits_per_sample != 8 && tiff->bits_per_sample != 16)))
        throw InputError(located(path, 0, "unsupported TIFF samples (" + std::to_string(tiff->bits_per_sample) + "-bit " +
                                              (tiff->sample_format == SAMPLEFORMAT_IEEEFP ? "floating point" : tiff->sample_format == SAMPLEFORMAT_INT ? "signed" : "unsigned") +
                                              "; need 8 or 16 bit unsigned integer samples)"));
    if (m.empty()) throw InputError(located(path, 0, "cannot decode image (corrupt or unsupported format)"));
    // Layouts OpenCV 4.6 decodes into other samples than stored, without a word: refused, not guessed.
    if (tiff && tiff->bits_per_sample == 16 && tiff->photometric == PHOTOMETRIC_MINISWHITE)
        throw InputError(located(path, 0, "a 16-bit min-is-white TIFF (Photometric 0) is read inverted by OpenCV; save it min-is-black"));
    if (tiff && tiff->bits_per_sample == 16 && tiff->samples_per_pixel > 1 && tiff->planar_config == PLANARCONFIG_SEPARATE)
        throw InputError(located(path, 0, "a 16-bit TIFF with its colour planes stored apart (PlanarConfiguration 2) is misread by "
                                          "OpenCV; save it with the samples interleaved"));
    // OpenCV turns an 8-bit tiled TIFF tile by tile, so no turn of the whole image undoes it.
    const bool turned = tiff && tiff->orientation >= ORIENTATION_TOPRIGHT && tiff->orientation <= ORIENTATION_LEFTBOT;
    if (turned && tiff->tiled && tiff->bits_per_sample != 16)
        throw InputError(located(path, 0, "a tiled TIFF with an Orientation tag (" + std::to_string(tiff->orientation) +
                                              ") cannot be read as stored (OpenCV turns each tile on its own); save it in strips or "
                                              "without the tag"));
    std::uint16_t ignored_orientation = ORIENTATION_TOPLEFT;
    if (turned) {
        m = stored_tiff_grid(m, tiff->orientation);
        if (static_cast<std::uint32_t>(m.cols) != tiff->width || static_cast<std::uint32_t>(m.rows) != tiff->height)
            throw InputError(located(path, 0, "TIFF Orientation tag " + std::to_string(tiff->orientation) + ": the decoded image is " +
                                                  std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", not the stored " +
                                                  std::to_string(tiff->width) + "x" + std::to_string(tiff->height)));
        ignored_orientation = tiff->orientation;
    }
    if (is_truncated_jpeg(path))
        throw InputError(located(path, 0, "cannot decode image (truncated JPEG: no end-of-image marker after the scan data)"));
    if (m.depth() != CV_8U && m.depth() != CV_16U)
        throw InputError(located(path, 0, "unsupported bit depth (need 8 or 16 bit integer samples)"));
    // The sensor's samples as stored, before a demosaic or colour conversion averages them: the
    // checks of their bits below are about these.
    double largest = 0.0;   // an 8-bit image is not scanned for it
    if (m.depth() == CV_16U) {
        // The colour (or grey) channels only: an alpha channel (OpenCV reads grey + alpha as BGRA)
        // is no sensor sample, and an opaque one is 65535.
        std::vector<cv::Mat> planes;
        cv::split(m, planes);
        const std::size_t colours = m.channels() == 4 ? 3 : m.channels() == 2 ? 1 : planes.size();
        for (std::size_t c = 0; c < colours; ++c) {
            double plane_largest = 0.0;
            cv::minMaxLoc(planes[c], nullptr, &plane_largest);
            largest = std::max(largest, plane_largest);
        }
    }
    if (bayer != BayerPattern::none) {
        // A grey mosaic stored with an alpha channel (or as RGB) decodes to equal colour channels:
        // that is still the one-channel mosaic, so take it.
        if (m.channels() == 3 || m.channels() == 4) {
            std::vector<cv::Mat> planes;
            cv::split(m, planes);
            if (cv::countNonZero(planes[0] != planes[1]) == 0 && cv::countNonZero(planes[0] != planes[2]) == 0) m = planes[0];
        }
        if (m.channels() != 1)
            throw InputError(located(path, 0, "a Bayer pattern (" + to_string(bayer) + ") needs the sensor's one-channel mosaic; the image has " +
                                                  std::to_string(m.channels()) + " colour channels that differ"));
        if (m.cols < 2 || m.rows < 2) throw InputError(located(path, 0, "a Bayer mosaic needs at least 2 x 2 pixels"));
        cv::cvtColor(m, m, bayer_to_grey_code(bayer));
    } else if (m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
    else if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2GRAY);
    else if (m.channels() != 1) throw InputError(located(path, 0, "unsupported channel count " + std::to_string(m.channels())));
    if (sample_bits != 0 && m.depth() != CV_16U)
        throw InputError(located(path, 0, "sample bits " + std::to_string(sample_bits) + " given for an 8-bit image (they describe 16-bit samples)"));
    if (samples) *samples = {m.depth() == CV_16U ? 16 : 8, static_cast<unsigned>(largest), ignored_orientation};
    if (sample_bits != 0) {
        // Scaling by 255 / (2^N - 1) would saturate larger samples, most of the image when they use
        // more bits (OpenCV widens a 12-bit TIFF to the 16-bit range).
        const int limit = (1 << sample_bits) - 1;
        if (largest > limit) {
            const int needed = static_cast<int>(std::bit_width(static_cast<unsigned>(largest)));
            throw InputError(located(path, 0, "sample bits " + std::to_string(sample_bits) + ": the largest sample, " +
                                                  std::to_string(static_cast<int>(largest)) + ", does not fit in " + std::to_string(sample_bits) +
                                                  " bits (at most " + std::to_string(limit) + "); leave out --sample-bits, or give at least " +
                                                  std::to_string(needed) + tiff_widening_note(tiff)));
        }
    }
    if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 255.0 / ((1 << (sample_bits ? sample_bits : 16)) - 1));
    GreyImage img(m.cols, m.rows);
    for (int y = 0; y < m.rows; ++y) std::memcpy(&img.data[img.index(0, y)], m.ptr<std::uint8_t>(y), static_cast<std::size_t>(m.cols));
    return img;
}

void write_png(const std::string& path, const GreyImage& image) {
    OutputFileSet files;
    files.add_png(path, image);
    files.commit();
}

DepthMap read_pfm(const std::string& path) {
    require_input_file(path, "PFM file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(located(path, 0, "cannot open PFM file"));
    std::string magic;
    int w = 0, h = 0;
    double scale = 0.0;
    in >> magic;
    if (!in || magic != "Pf") throw InputError(located(path, 0, "not a one-channel PFM (header must start with 'Pf')"));
    in >> w >> h;
    if (!in || w <= 0 || h <= 0 || w > 65536 || h > 65536)
        throw InputError(located(path, 0, "bad PFM size (expected width and height from 1 to 65536 after 'Pf')"));
    in >> scale;
    if (!in || scale == 0.0 || !std::isfinite(scale))
        throw InputError(located(path, 0, "bad PFM scale (expected a non-zero number; negative means little-endian)"));
    // The scale's sign gives the samples' byte order: negative little-endian, positive big-endian.
    const bool file_little_endian = scale < 0.0;
    in.get();   // the single whitespace after the scale
    // Where the samples start, taken before any peek: at the end of a file without samples,
    // tellg() after a peek is -1.
    const std::streamoff after_scale = in.tellg();
    if (after_scale < 0) throw InputError(located(path, 0, "PFM file is truncated (it ends after its header)"));
    std::uint64_t header_bytes = static_cast<std::uint64_t>(after_scale);
    // A header written with Windows line ends ("\r\n") has one byte more before the samples; the
    // file's size tells it from a sample that happens to be '\n'.
    const auto samples_bytes = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h) * sizeof(float);
    std::error_code ec;
    const std::uint64_t file_bytes = std::filesystem::file_size(path, ec);
    if (!ec && file_bytes == header_bytes + samples_bytes + 1 && in.peek() == '\n') {
        in.get();
        ++header_bytes;
    }
    // A header that claims more samples than the file holds is said before the map is allocated
    // (65536 x 65536 floats are 16 GiB).
    if (!ec && file_bytes < header_bytes + samples_bytes)
        throw InputError(located(path, 0, "PFM file is truncated: its header gives " + std::to_string(w) + " x " + std::to_string(h) +
                                              " samples (" + std::to_string(samples_bytes) + " bytes), the file holds " +
                                              std::to_string(file_bytes - std::min(file_bytes, header_bytes)) + " bytes after it"));
    DepthMap map(w, h);
    for (int y = h - 1; y >= 0; --y) {   // PFM stores the bottom row first
        in.read(reinterpret_cast<char*>(&map.data[map.index(0, y)]), static_cast<std::streamsize>(sizeof(float)) * w);
        if (!in) throw InputError(located(path, 0, "PFM file is truncated"));
    }
    if (file_little_endian != (std::endian::native == std::endian::little))
        for (float& v : map.data) {
            std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
            bits = (bits >> 24) | ((bits >> 8) & 0xFF00u) | ((bits << 8) & 0xFF0000u) | (bits << 24);
            v = std::bit_cast<float>(bits);
        }
    // Bytes after the samples: another size than the header says, or two files run together.
    if (!ec && static_cast<std::uint64_t>(in.tellg()) < file_bytes)
        throw InputError(located(path, 0, std::to_string(file_bytes - static_cast<std::uint64_t>(in.tellg())) +
                                              " bytes after the " + std::to_string(w) + " x " + std::to_string(h) +
                                              " samples the header gives (another size, or a damaged file)"));
    return map;
}

void write_pfm(const std::string& path, const DepthMap& map) {
    OutputFileSet files;
    files.add_pfm(path, map);
    files.commit();
}

void write_depth_png(const std::string& path, const DepthMap& map) {
    OutputFileSet files;
    files.add_depth_png(path, map);
    files.commit();
}

namespace {

cv::Mat depth_png_image(const DepthMap& map) {
    // Robust range: 2nd..90th percentile of the estimates (chance matches at small disparities give
    // a long tail of large virtual depths that would otherwise flatten the scale).
    std::vector<float> values;
    for (float v : map.data)
        if (v > 0.0f) values.push_back(v);
    float lo = 1.0f, hi = 2.0f;
    if (!values.empty()) {
        std::sort(values.begin(), values.end());
        lo = values[values.size() * 2 / 100];
        hi = values[std::min(values.size() - 1, values.size() * 90 / 100)];
        if (hi <= lo) hi = lo + 1.0f;
    }
    constexpr int bar_height_px = 28;
    // Wide enough for the two end values and the label between them on one line (a narrow frame's
    // legend overlapped: "2.61 virtual depth18.82").
    constexpr int legend_min_width_px = 220;
    const int width = std::max(map.width, legend_min_width_px);
    cv::Mat grey(map.height, map.width, CV_8UC1);
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x) {
            const float v = map.at(x, y);
            const float t = std::clamp((v - lo) / (hi - lo), 0.0f, 1.0f);
            grey.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(t * 255.0f));
        }
    cv::Mat colour;
    cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
    for (int y = 0; y < map.height; ++y)
        for (int x = 0; x < map.width; ++x)
            if (map.at(x, y) <= 0.0f) colour.at<cv::Vec3b>(y, x) = cv::Vec3b(0, 0, 0);   // no estimate
    cv::Mat out(map.height + bar_height_px, width, CV_8UC3, cv::Scalar(255, 255, 255));
    colour.copyTo(out(cv::Rect(0, 0, map.width, map.height)));
    // Scale bar: the colour ramp from lo (left) to hi (right) with its end values.
    const int bar_x0 = 40, bar_x1 = width - 40;
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat ramp_colour;
    cv::applyColorMap(ramp, ramp_colour, cv::COLORMAP_TURBO);
    for (int x = bar_x0; x < bar_x1; ++x) {
        const int i = (x - bar_x0) * 255 / std::max(1, bar_x1 - bar_x0 - 1);
        cv::line(out, {x, map.height + 4}, {x, map.height + 12}, ramp_colour.at<cv::Vec3b>(0, i));
    }
    char lo_text[32], hi_text[32];
    std::snprintf(lo_text, sizeof lo_text, "%.2f", lo);
    std::snprintf(hi_text, sizeof hi_text, "%.2f", hi);
    const int baseline_y = map.height + bar_height_px - 3;
    constexpr double font_scale = 0.35;
    auto text_width = [&](const char* text) {
        int baseline = 0;
        return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, 1, &baseline).width;
    };
    // The low end under the bar's left end, the high end right-aligned under its right end, the label centred.
    const char* label = "virtual depth";
    cv::putText(out, lo_text, {std::max(2, bar_x0 - text_width(lo_text) / 2), baseline_y}, cv::FONT_HERSHEY_SIMPLEX, font_scale,
                cv::Scalar(0, 0, 0), 1);
    cv::putText(out, hi_text, {std::min(width - 2, bar_x1 + text_width(hi_text) / 2) - text_width(hi_text), baseline_y},
                cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0, 0, 0), 1);
    cv::putText(out, label, {(width - text_width(label)) / 2, baseline_y}, cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0, 0, 0), 1);
    return out;
}

}  // namespace

}  // namespace plensim
