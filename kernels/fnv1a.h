#pragma once
// FNV-1a 64 (Fowler–Noll–Vo): the one hash every fingerprint of the project uses (config hashes,
// sweep point ids and identities, functional-cache keys and checksums). Not cryptographic: it
// tells inputs apart, it does not defend against forgery.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace plensim {

inline constexpr std::uint64_t kFnv1a64OffsetBasis = 0xcbf29ce484222325ULL;
inline constexpr std::uint64_t kFnv1a64Prime = 0x100000001b3ULL;

// Continues `hash` over `bytes` bytes of `data` (start from kFnv1a64OffsetBasis).
inline std::uint64_t fnv1a64(const void* data, std::size_t bytes, std::uint64_t hash = kFnv1a64OffsetBasis) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * kFnv1a64Prime;
    return hash;
}
inline std::uint64_t fnv1a64(std::string_view text) { return fnv1a64(text.data(), text.size()); }

// 16 lower-case hex digits.
inline std::string hex16(std::uint64_t value) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
    return text;
}

}  // namespace plensim
