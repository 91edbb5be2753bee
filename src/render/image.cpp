#include "render/image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <system_error>

#include "orthoset/mesh/error.hpp"

namespace orthoset {

Image::Image(int w, int h, Color fill) : width(w), height(h) {
  if (w < 0 || h < 0) throw InvalidInput("Image size must not be negative.");
  rgb.resize(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
  for (size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

Color Image::at(int x, int y) const {
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2], 255};
}

void Image::set(int x, int y, Color c) {
  if (!contains(x, y)) return;
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
  rgb[i] = c.r;
  rgb[i + 1] = c.g;
  rgb[i + 2] = c.b;
}

void Image::blend(int x, int y, Color c, double alpha) {
  if (!contains(x, y)) return;
  alpha = std::clamp(alpha, 0.0, 1.0);
  const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * 3;
  const auto mix = [alpha](std::uint8_t dst, std::uint8_t src) {
    return static_cast<std::uint8_t>(std::lround(dst + alpha * (static_cast<double>(src) - dst)));
  };
  rgb[i] = mix(rgb[i], c.r);
  rgb[i + 1] = mix(rgb[i + 1], c.g);
  rgb[i + 2] = mix(rgb[i + 2], c.b);
}

void Image::fill_rect(int x0, int y0, int x1, int y1, Color c) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, width);
  y1 = std::min(y1, height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) set(x, y, c);
  }
}

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

[[noreturn]] void png_error_handler(png_structp png, png_const_charp message) {
  // libpng requires this not to return; we leave through longjmp to the setjmp in the caller.
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  if (text) *text = message;
  png_longjmp(png, 1);
}

void png_warning_handler(png_structp, png_const_charp) {}

// The libpng calls live in functions without C++ objects of their own, so longjmp skips no destructor.
bool encode(std::FILE* file, const Image& image, int compression, std::string* error) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, error, png_error_handler, png_warning_handler);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, compression);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB | PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const size_t stride = static_cast<size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.rgb.data() + static_cast<size_t>(y) * stride);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool decode(std::FILE* file, std::vector<std::uint8_t>* rgb, int* width, int* height, std::string* error) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, error, png_error_handler, png_warning_handler);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_set_user_limits(png, 1 << 15, 1 << 15);
  png_read_info(png, info);
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_strip_alpha(png);
  png_read_update_info(png, info);
  *width = static_cast<int>(png_get_image_width(png, info));
  *height = static_cast<int>(png_get_image_height(png, info));
  const size_t stride = static_cast<size_t>(*width) * 3;
  if (png_get_rowbytes(png, info) != stride) {
    *error = "unexpected row size";
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  rgb->resize(stride * static_cast<size_t>(*height));
  for (int y = 0; y < *height; ++y) png_read_row(png, rgb->data() + static_cast<size_t>(y) * stride, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

void write_png(const Image& image, const std::filesystem::path& path, const PngOptions& options) {
  if (image.empty()) throw InvalidInput("Cannot write an empty image to " + path.string() + ".");
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::string error;
  {
    FilePtr file(std::fopen(tmp.c_str(), "wb"));
    if (!file) throw IoError(path, "cannot open for writing");
    if (!encode(file.get(), image, std::clamp(options.compression, 0, 9), &error)) {
      file.reset();
      std::filesystem::remove(tmp);
      throw IoError(path, "PNG encoding failed (" + error + ")");
    }
    if (std::fflush(file.get()) != 0 || std::ferror(file.get())) {
      file.reset();
      std::filesystem::remove(tmp);
      throw IoError(path, "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw IoError(path, "cannot rename the temporary file into place: " + ec.message());
  }
}

Image read_png(const std::filesystem::path& path) {
  FilePtr file(std::fopen(path.c_str(), "rb"));
  if (!file) throw IoError(path, "cannot open for reading");
  unsigned char sig[8] = {};
  if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    throw FormatError(path, "not a PNG file (bad signature)");
  }
  std::rewind(file.get());
  Image image;
  std::string error;
  if (!decode(file.get(), &image.rgb, &image.width, &image.height, &error)) {
    throw FormatError(path, "malformed PNG (" + error + ")");
  }
  return image;
}

}  // namespace orthoset
