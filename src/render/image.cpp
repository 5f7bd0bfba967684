#include "cutfold/render/image.hpp"

#include <png.h>

#include <cstdio>
#include <memory>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
}  // namespace

Image read_png(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw IoError(path + ": cannot open the image for reading", Location{path});
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_stdio(&img, f.get()))
    throw IoError(path + ": not a readable PNG (" + img.message + ")", Location{path});
  img.format = PNG_FORMAT_RGB;
  if (img.width == 0 || img.height == 0 || img.width > 32768 || img.height > 32768) {
    png_image_free(&img);
    throw IoError(path + ": image size " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                      " is outside 1..32768", Location{path});
  }
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr))
    throw IoError(path + ": PNG decoding failed (" + img.message + ")", Location{path});
  return out;
}

void write_png(const std::string& path, const Image& image) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(image.width);
  img.height = static_cast<png_uint_32>(image.height);
  img.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&img, path.c_str(), 0, image.rgb.data(), 0, nullptr))
    throw IoError(path + ": cannot write PNG (" + img.message + ")", Location{path});
}

std::string png_bytes(const Image& image) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  img.width = static_cast<png_uint_32>(image.width);
  img.height = static_cast<png_uint_32>(image.height);
  img.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&img, nullptr, &size, 0, image.rgb.data(), 0, nullptr))
    throw IoError(std::string("png_bytes: cannot encode PNG (") + img.message + ")");
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&img, out.data(), &size, 0, image.rgb.data(), 0, nullptr))
    throw IoError(std::string("png_bytes: cannot encode PNG (") + img.message + ")");
  out.resize(size);
  return out;
}

Image default_texture(int size) {
  Image t;
  t.width = t.height = size;
  t.rgb.resize(3 * static_cast<std::size_t>(size) * size);
  const int cells = 16;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      double u = (x + 0.5) / size, v = 1.0 - (y + 0.5) / size;
      int cu = static_cast<int>(u * cells), cv = static_cast<int>(v * cells);
      bool light = (cu + cv) % 2 == 0;
      double r = 1.0 - u, g = 0.25 + 0.6 * v, b = u;
      double k = light ? 1.0 : 0.35;
      double fu = u * cells - cu, fv = v * cells - cv;
      bool line = fu < 0.04 || fu > 0.96 || fv < 0.04 || fv > 0.96;
      if (line) k = 0.1;
      if (u < 1.0 / cells && v < 1.0 / cells) r = 1, g = 1, b = 0, k = 1;  // the (0,0) corner
      std::uint8_t* p = t.at(x, y);
      p[0] = static_cast<std::uint8_t>(255 * std::min(1.0, k * r));
      p[1] = static_cast<std::uint8_t>(255 * std::min(1.0, k * g));
      p[2] = static_cast<std::uint8_t>(255 * std::min(1.0, k * b));
    }
  return t;
}

}  // namespace cutfold
