// The generator's free floor: which 0.2 m cells a person's centre may stand on or walk through.
#include <algorithm>

#include "random_draw.h"

namespace persontrack::sim::gen {

FreeSpace::FreeSpace(double length, double width)
    : L_(length),
      W_(width),
      nx_(std::max(1, int(std::ceil(length / kCell)))),
      ny_(std::max(1, int(std::ceil(width / kCell)))),
      blocked_(size_t(nx_) * size_t(ny_), 0) {
    for (int j = 0; j < ny_; ++j)
        for (int i = 0; i < nx_; ++i) {
            const double x = (i + 0.5) * kCell, y = (j + 0.5) * kCell;
            if (x < kBodyMargin || y < kBodyMargin || x > L_ - kBodyMargin || y > W_ - kBodyMargin)
                blocked_[size_t(j) * nx_ + i] = 1;
        }
}

void FreeSpace::block_box(P2 c, double lx, double ly, double margin) {
    const double x0 = c[0] - 0.5 * lx - margin, x1 = c[0] + 0.5 * lx + margin;
    const double y0 = c[1] - 0.5 * ly - margin, y1 = c[1] + 0.5 * ly + margin;
    const int i0 = std::max(0, int(x0 / kCell)), i1 = std::min(nx_ - 1, int(x1 / kCell));
    const int j0 = std::max(0, int(y0 / kCell)), j1 = std::min(ny_ - 1, int(y1 / kCell));
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) blocked_[size_t(j) * nx_ + i] = 1;
}

void FreeSpace::block_disc(P2 c, double r) { block_box(c, 2 * r, 2 * r, 0); }

bool FreeSpace::free(P2 p) const {
    if (p[0] <= 0 || p[1] <= 0 || p[0] >= L_ || p[1] >= W_) return false;
    const int i = std::min(nx_ - 1, int(p[0] / kCell)), j = std::min(ny_ - 1, int(p[1] / kCell));
    return !blocked_[size_t(j) * nx_ + i];
}

bool FreeSpace::segment_free(P2 a, P2 b) const {
    const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    const int n = std::max(1, int(std::ceil(len / (0.5 * kCell))));
    for (int k = 0; k <= n; ++k) {
        const double f = double(k) / n;
        if (!free({a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])})) return false;
    }
    return true;
}

bool FreeSpace::random_free(Draw& d, P2& out, int tries) const {
    for (int k = 0; k < tries; ++k) {
        const P2 p{Draw::r3(d.uniform(0, L_)), Draw::r3(d.uniform(0, W_))};
        if (free(p)) {
            out = p;
            return true;
        }
    }
    return false;
}

FreeSpace free_space_of(const Scenario& sc) {
    FreeSpace space(sc.room.size[0], sc.room.size[1]);
    for (const ObjectSpec& o : sc.objects) {
        const bool turned = std::abs(std::remainder(o.yaw_deg, 180.0)) > 45.0;
        const double lx = turned ? o.size[1] : o.size[0], ly = turned ? o.size[0] : o.size[1];
        if (o.z < 2.0) space.block_box(o.at, lx, ly, kBodyMargin);  // not what hangs overhead
    }
    return space;
}

}  // namespace persontrack::sim::gen
