#pragma once
// Image and depth-map files. Every writer is atomic (temp file in the same directory + rename).
#include <cstdio>
#include <string>

#include "kernels/plane.h"

namespace plensim {

// 8- or 16-bit grey or colour PNG/TIFF/...; colour is converted to grey (ITU-R BT.601 weights),
// 16-bit is scaled to 8 bits. Throws InputError naming the file on anything else.
GreyImage read_grey_image(const std::string& path);
void write_png(const std::string& path, const GreyImage& image);

// PFM, one channel, 32-bit float, little endian, stored bottom row first as the format requires.
DepthMap read_pfm(const std::string& path);
void write_pfm(const std::string& path, const DepthMap& map);

// Colour-mapped depth (0 = black) with a scale bar and its range in virtual depth.
void write_depth_png(const std::string& path, const DepthMap& map);

// Writes text atomically.
void write_text_file_atomic(const std::string& path, const std::string& text);

// Opens `partial_path` for writing an output that is renamed to `final_path` when complete (a
// trace, written while the simulation runs). A `final_path` that is a directory, or a partial file
// that cannot be created, is an InputError naming `final_path` and `what` ("VCD file").
std::FILE* open_partial_output(const std::string& final_path, const std::string& partial_path, const std::string& what);

}  // namespace plensim
