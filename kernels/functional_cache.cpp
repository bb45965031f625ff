#include "kernels/functional_cache.h"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <type_traits>

#include "kernels/image_io.h"
#include "kernels/report_json.h"
#include "plensim_source_fingerprint.h"   // generated (cmake/source_fingerprint.cmake)

namespace plensim {
namespace {

constexpr char kMagic[8] = {'P', 'L', 'F', 'C', 'A', 'C', 'H', '1'};

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

std::string path_of(const std::string& dir, std::uint64_t key) {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.plf", static_cast<unsigned long long>(key));
    return (std::filesystem::path(dir) / name).string();
}

template <typename T>
void append(std::string& out, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

template <typename T>
bool take(std::ifstream& in, std::vector<T>& v) {
    in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
    return static_cast<bool>(in);
}

}  // namespace

std::uint64_t functional_key(const GreyImage& image, const Calibration& calibration, const AlgorithmParams& params) {
    std::uint64_t h = 14695981039346656037ull;
    const std::int32_t size[2] = {image.width, image.height};
    h = fnv1a(h, size, sizeof size);
    h = fnv1a(h, image.data.data(), image.data.size());
    const std::string xml = calibration_to_xml_text(calibration);
    h = fnv1a(h, xml.data(), xml.size());
    AlgorithmParams p = params;
    p.threads = 1;   // results do not depend on the thread count
    const std::string json = params_to_json(p).dump();
    h = fnv1a(h, json.data(), json.size());
    // Results of other kernel code are other results: a changed kernel never reads an old file.
    return fnv1a(h, build::kKernelSources, std::strlen(build::kKernelSources));
}

std::optional<FunctionalFrame> load_functional_frame(const std::string& dir, std::uint64_t key, int width, int height) {
    std::ifstream in(path_of(dir, key), std::ios::binary);
    if (!in) return std::nullopt;
    char magic[8];
    std::int32_t size[2];
    in.read(magic, sizeof magic);
    in.read(reinterpret_cast<char*>(size), sizeof size);
    if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0 || size[0] != width || size[1] != height) return std::nullopt;
    FunctionalFrame f{Plane<CensusCode>(width, height), {Plane<BestMatch>(width, height), Plane<PixelWork>(width, height)},
                      DepthMap(width, height)};
    if (!take(in, f.census.data) || !take(in, f.matches.matches.data) || !take(in, f.matches.work.data) ||
        !take(in, f.depth.data))
        return std::nullopt;
    return f;
}

void store_functional_frame(const std::string& dir, std::uint64_t key, const FunctionalFrame& f) {
    std::filesystem::create_directories(dir);
    std::string out(kMagic, sizeof kMagic);
    const std::int32_t size[2] = {f.census.width, f.census.height};
    out.append(reinterpret_cast<const char*>(size), sizeof size);
    append(out, f.census.data);
    append(out, f.matches.matches.data);
    append(out, f.matches.work.data);
    append(out, f.depth.data);
    write_text_file_atomic(path_of(dir, key), out);
}

}  // namespace plensim
