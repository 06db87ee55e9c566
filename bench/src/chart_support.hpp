// Private: the pieces every cairo chart of the bench module draws with.
#pragma once

#include <cairo.h>

#include <cmath>
#include <string>

namespace hybridnav::bench::detail {

/// A cairo write callback appending to the std::string at `closure`.
inline cairo_status_t appendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

/// "Nice" tick step for a span: 1, 2 or 5 times a power of ten, about five ticks.
inline double tickStep(double span) {
  const double raw = span / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10.0 * mag;
}

/// Text at (x, y) with its left (align_x 0), centre (0.5) or right (1) there.
inline void text(cairo_t* cr, double x, double y, const std::string& s, double align_x,
                 double size) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

}  // namespace hybridnav::bench::detail
