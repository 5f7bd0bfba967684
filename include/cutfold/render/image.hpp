// RGB images, PNG files, and the default texture.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cutfold {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes per pixel
  std::uint8_t* at(int x, int y) { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
  const std::uint8_t* at(int x, int y) const { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
};

// Throws IoError (cannot open, or libpng reports an error, with the path).
Image read_png(const std::string& path);
void write_png(const std::string& path, const Image& image);
// The PNG file's bytes, in memory (for a glTF's embedded image). Throws IoError if libpng fails.
std::string png_bytes(const Image& image);

// A texture that shows distortion plainly: a 16 x 16 checkerboard whose
// light squares run through a colour gradient (red to blue along u, with
// green rising along v), with thin grid lines and a marked (0,0) corner.
Image default_texture(int size = 1024);

}  // namespace cutfold
