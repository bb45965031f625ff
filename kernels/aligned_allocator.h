#pragma once
// A std::allocator replacement that aligns every allocation to a 64-byte cache line, so that the
// vectorised loops' whole-block loads and stores of a row do not straddle two lines.
#include <cstddef>
#include <new>
#include <vector>

namespace plensim {

template <typename T>
struct Aligned64 {
    using value_type = T;
    Aligned64() = default;
    template <typename U>
    Aligned64(const Aligned64<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{64})); }
    void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{64}); }
    template <typename U>
    bool operator==(const Aligned64<U>&) const { return true; }
};

template <typename T>
using AlignedVector = std::vector<T, Aligned64<T>>;

}  // namespace plensim
