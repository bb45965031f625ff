#include "kernels/functional_cache.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "kernels/errors.h"
#include "kernels/fnv1a.h"
#include "kernels/image_io.h"
#include "kernels/report_json.h"
#include "plensim_source_fingerprint.h"   // generated (cmake/source_fingerprint.cmake)

#include <sys/types.h>

namespace plensim {
namespace {

// Version 2 ends in an FNV-1a 64 checksum of everything before it: a damaged file is recomputed,
// never taken for the frame's results.
constexpr char kMagic[8] = {'P', 'L', 'F', 'C', 'A', 'C', 'H', '2'};

std::string path_of(const std::string& dir, std::uint64_t key) {
    return (std::filesystem::path(dir) / (hex16(key) + ".plf")).string();
}

template <typename T>
void append(std::string& out, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

template <typename T>
bool take(std::string_view text, std::size_t& pos, std::vector<T>& v) {
    const std::size_t n = v.size() * sizeof(T);
    if (text.size() - pos < n) return false;
    std::memcpy(v.data(), text.data() + pos, n);
    pos += n;
    return true;
}

}  // namespace

std::uint64_t functional_key(const GreyImage& image, const Calibration& calibration, const AlgorithmParams& params) {
    const std::int32_t size[2] = {image.width, image.height};
    std::uint64_t h = fnv1a64(size, sizeof size);
    h = fnv1a64(image.data.data(), image.data.size(), h);
    // Every value exactly: two calibrations 1e-13 apart give other depth maps (the lens border
    // decides which pixels are valid), and the file's 12 decimals once made them one key.
    const std::string xml = calibration_to_xml_text(calibration, CalibrationDigits::exact);
    h = fnv1a64(xml.data(), xml.size(), h);
    AlgorithmParams p = params;
    p.threads = 1;   // results do not depend on the thread count
    const std::string json = params_to_json(p).dump();
    h = fnv1a64(json.data(), json.size(), h);
    // Results of other kernel code are other results: a changed kernel never reads an old file.
    return fnv1a64(build::kKernelSources, std::strlen(build::kKernelSources), h);
}

std::optional<FunctionalFrame> load_functional_frame(const std::string& dir, std::uint64_t key, int width, int height) {
    std::ifstream in(path_of(dir, key), std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream content;
    content << in.rdbuf();
    const std::string text = content.str();
    std::uint64_t checksum = 0;
    std::int32_t size[2];
    if (text.size() < sizeof kMagic + sizeof size + sizeof checksum) return std::nullopt;
    const std::size_t body = text.size() - sizeof checksum;
    std::memcpy(&checksum, text.data() + body, sizeof checksum);
    std::memcpy(size, text.data() + sizeof kMagic, sizeof size);
    if (std::memcmp(text.data(), kMagic, sizeof kMagic) != 0 || size[0] != width || size[1] != height ||
        fnv1a64(text.data(), body) != checksum)
        return std::nullopt;
    FunctionalFrame f{Plane<CensusCode>(width, height), {Plane<BestMatch>(width, height), Plane<PixelWork>(width, height)},
                      DepthMap(width, height)};
    std::size_t pos = sizeof kMagic + sizeof size;
    const std::string_view payload(text.data(), body);
    if (!take(payload, pos, f.census.data) || !take(payload, pos, f.matches.matches.data) ||
        !take(payload, pos, f.matches.work.data) || !take(payload, pos, f.depth.data) || pos != body)
        return std::nullopt;
    return f;
}

namespace {

void remove_stale_partials(const std::string& dir) {
    std::error_code ec;   // a directory that cannot be listed keeps its files; nothing here throws
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        std::error_code rm;
        if (partial_output_of_ended_process(it->path())) std::filesystem::remove(it->path(), rm);
    }
}

}  // namespace

void prepare_functional_cache_dir(const std::string& dir) {
    // Create first, look second: sweep points start together and share one cache, so a check
    // before the creation could see another process's half-made directory as "exists, not a directory".
    std::error_code create_error, ec;
    std::filesystem::create_directories(dir, create_error);
    if (std::filesystem::is_directory(dir, ec)) {
        remove_stale_partials(dir);
        return;
    }
    if (std::filesystem::exists(dir, ec))
        throw InputError(located(dir, 0, "is not a directory (the functional cache is one)"));
    throw InputError(located(dir, 0, "cannot create the functional cache directory: " + create_error.message()));
}

std::string functional_frame_path(const std::string& dir, std::uint64_t key) { return path_of(dir, key); }

void store_functional_frame(const std::string& dir, std::uint64_t key, const FunctionalFrame& f) {
    prepare_functional_cache_dir(dir);   // and the stale staged files gone
    std::string out(kMagic, sizeof kMagic);
    const std::int32_t size[2] = {f.census.width, f.census.height};
    out.append(reinterpret_cast<const char*>(size), sizeof size);
    append(out, f.census.data);
    append(out, f.matches.matches.data);
    append(out, f.matches.work.data);
    append(out, f.depth.data);
    const std::uint64_t checksum = fnv1a64(out.data(), out.size());
    out.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
    write_text_file_atomic(path_of(dir, key), out);
}

}  // namespace plensim
