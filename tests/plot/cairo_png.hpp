// Reads a PNG file back for the plot tests with cairo's PNG loader (libpng underneath: signature,
// chunk CRCs and zlib are checked there), and gives pixels as 8-bit RGB.
#pragma once

#include <cairo.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "walk/plot/png_plot.hpp"

namespace walk::plot::test {

class PngImage {
 public:
  explicit PngImage(const std::string& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str()), cairo_surface_destroy) {
    const cairo_status_t st = cairo_surface_status(surface_.get());
    if (st != CAIRO_STATUS_SUCCESS)
      throw std::runtime_error("cannot read PNG '" + path + "': " + cairo_status_to_string(st));
    cairo_surface_flush(surface_.get());
    width = cairo_image_surface_get_width(surface_.get());
    height = cairo_image_surface_get_height(surface_.get());
    format = cairo_image_surface_get_format(surface_.get());
  }

  // Opaque pixel (x, y) (the charts have no transparency; ARGB32 data is premultiplied).
  Rgb at(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    const std::uint32_t v =
        *reinterpret_cast<const std::uint32_t*>(data + static_cast<long>(y) * stride + 4L * x);
    return Rgb{static_cast<std::uint8_t>((v >> 16) & 0xFF), static_cast<std::uint8_t>((v >> 8) & 0xFF),
               static_cast<std::uint8_t>(v & 0xFF)};
  }

  int width = 0, height = 0;
  cairo_format_t format = CAIRO_FORMAT_INVALID;

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
};

inline PngImage readPng(const std::string& path) { return PngImage(path); }

}  // namespace walk::plot::test
