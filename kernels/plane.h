#pragma once
// A dense 2-D array of samples in row-major order (image frame: x right, y down).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace plensim {

template <typename T>
struct Plane {
    using value_type = T;
    int width = 0;
    int height = 0;
    std::vector<T> data;

    Plane() = default;
    Plane(int w, int h, T fill = T{}) : width(w), height(h), data(static_cast<std::size_t>(w) * h, fill) {}

    // A w x h plane that keeps the storage it has (a reused output plane: no fresh allocation); the
    // samples are left as they are, so the caller writes every one.
    void reshape(int w, int h) {
        width = w;
        height = h;
        data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    }

    [[nodiscard]] std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
    [[nodiscard]] bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
    T& at(int x, int y) { return data[index(x, y)]; }
    const T& at(int x, int y) const { return data[index(x, y)]; }
    [[nodiscard]] std::size_t size() const { return data.size(); }
    bool operator==(const Plane&) const = default;
};

// Scan order of a frame that arrives in slices (the SystemC stages): rows, or columns (Fig. 16).
enum class SliceAxis : std::uint8_t { rows, columns };

using GreyImage = Plane<std::uint8_t>;   // raw sensor image, 8-bit grey
using DepthMap = Plane<float>;           // virtual depth, 0 = no estimate

}  // namespace plensim
