// Plane geometry of zones: signed distances to a polygon or polyline, segment crossings.
#pragma once

#include <vector>

#include "persontrack/zones/zones.h"

namespace persontrack::zones {

// Distance from p to the polygon's boundary, positive inside, negative outside.
double polygon_signed_distance(const std::vector<Point2>& polygon, Point2 p);
// Distance from p to the polyline, positive on its left (walking from the first point to the
// last), negative on its right.
double polyline_signed_distance(const std::vector<Point2>& line, Point2 p);
// True when the segment a-b crosses any segment of the polyline.
bool crosses_polyline(const std::vector<Point2>& line, Point2 a, Point2 b);

}  // namespace persontrack::zones
