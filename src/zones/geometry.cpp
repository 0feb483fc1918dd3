// Signed distances and crossings for zone polygons and lines (geometry.h).
#include "persontrack/zones/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace persontrack::zones {
namespace {

double cross(Point2 o, Point2 a, Point2 b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double segment_distance(Point2 a, Point2 b, Point2 p) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

// Even-odd rule: a ray to +x crosses the boundary an odd number of times from inside.
bool inside_polygon(const std::vector<Point2>& poly, Point2 p) {
    bool in = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const Point2 a = poly[i], b = poly[j];
        if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
            in = !in;
    }
    return in;
}

bool segments_cross(Point2 a, Point2 b, Point2 c, Point2 d) {
    const double d1 = cross(c, d, a), d2 = cross(c, d, b);
    const double d3 = cross(a, b, c), d4 = cross(a, b, d);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0;
}

}  // namespace

double polygon_signed_distance(const std::vector<Point2>& poly, Point2 p) {
    if (poly.size() < 3) return -std::numeric_limits<double>::infinity();
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
        d = std::min(d, segment_distance(poly[j], poly[i], p));
    return inside_polygon(poly, p) ? d : -d;
}

double polyline_signed_distance(const std::vector<Point2>& line, Point2 p) {
    double best = std::numeric_limits<double>::infinity();
    double sign = 1;
    for (size_t i = 0; i + 1 < line.size(); ++i) {
        const double d = segment_distance(line[i], line[i + 1], p);
        if (d < best) {
            best = d;
            sign = cross(line[i], line[i + 1], p) >= 0 ? 1 : -1;
        }
    }
    return sign * best;
}

bool crosses_polyline(const std::vector<Point2>& line, Point2 a, Point2 b) {
    for (size_t i = 0; i + 1 < line.size(); ++i)
        if (segments_cross(a, b, line[i], line[i + 1])) return true;
    return false;
}

}  // namespace persontrack::zones
