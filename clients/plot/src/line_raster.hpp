// Anti-aliased thick polylines and discs, accumulated into a CoverageMask (clipped to it).
#pragma once

#include <span>

#include "canvas.hpp"

namespace walk::plot {

// Polyline through (px[i], py[i]) in canvas pixel coordinates (pixel centres at +0.5).
// A non-finite coordinate ends the current piece (gap); an isolated finite point becomes a dot.
// Segments are capsules (round caps and joins) of the given width; coverage falls off linearly
// over one pixel at the edge. Dashes follow the arc length along each piece.
void rasterizePolyline(CoverageMask& mask, std::span<const double> px, std::span<const double> py,
                       double width_px, Dash dash);

// Filled disc, anti-aliased edge.
void rasterizeDisc(CoverageMask& mask, double cx, double cy, double radius_px);

}  // namespace walk::plot
