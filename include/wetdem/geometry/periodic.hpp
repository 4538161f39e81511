// Boundary policies and the periodic box with Lees-Edwards shear (Lees and Edwards 1972, J. Phys.
// C 5, 1921). The box is periodic in x, y and z; the images across the y faces slide in x: the
// image at y + n L_y sits at x + n delta(t), delta = gammadot L_y t, and moves at
// v + n gammadot L_y e_x. A suspension in it flows in homogeneous simple shear, v_x = gammadot y,
// with no wall to slip on and no centrifugal force (flow direction x, gradient y).
//
// The scene keeps positions in the box at the list builds only: a pair entry holds the image of
// its partner (one of 27) found then, and each step evaluates the pair with that image's shift at
// the present delta. Between builds particles may leave the box by less than half the skin.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "../core/error.hpp"
#include "../core/pair_list.hpp"
#include "../core/vec3.hpp"

namespace wetdem {

struct boundary_tag {};

namespace boundary {

/// Open space (the default): particles are bounded by walls, no images.
struct open {
    using category = boundary_tag;
    static constexpr bool periodic = false;
};

/// A periodic box with Lees-Edwards shear (scene::set_lees_edwards). A scene with it compiles the
/// image shifts into its pair passes; one without pays nothing for them.
struct lees_edwards {
    using category = boundary_tag;
    static constexpr bool periodic = true;
};

}  // namespace boundary

/// The box at run time: its lower corner and edge lengths (m), the shear rate (1/s) and the
/// present offset delta of the images across the y faces (m, brought into [-L_x/2, L_x/2] at
/// the builds: then the nearest image of two particles in the box is at most one box away in x).
struct periodic_box {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), size = Eigen::Vector3d::Ones();
    double shear_rate = 0;
    double offset = 0;

    /// Image code of the shift (nx, ny, nz) in {-1, 0, 1}^3: 0..26, 13 is no shift, and 26 - c
    /// the opposite shift (pair_list::remap relies on that).
    static constexpr int code(int nx, int ny, int nz) noexcept { return (nx + 1) + 3 * (ny + 1) + 9 * (nz + 1); }
    static constexpr int ny_of(int c) noexcept { return (c / 3) % 3 - 1; }

    /// Velocity of the top image relative to the box: gammadot L_y (m/s).
    double sliding_speed() const noexcept { return shear_rate * size[1]; }

    /// Where the image c of a particle at the origin sits.
    Eigen::Vector3d shift(int c) const noexcept {
        const int nx = c % 3 - 1, ny = ny_of(c), nz = c / 9 - 1;
        return {nx * size[0] + ny * offset, ny * size[1], nz * size[2]};
    }
    Eigen::Vector3d velocity_shift(int c) const noexcept { return {ny_of(c) * sliding_speed(), 0.0, 0.0}; }

    /// The streaming velocity of homogeneous shear at height y: gammadot (y - centre) e_x.
    double streaming_velocity(double y) const noexcept { return shear_rate * (y - (lo[1] + 0.5 * size[1])); }

    /// The nearest image of a partner at separation d = x_j - x_i (both in or near the box):
    /// adds its shift to d and returns its code. The code is exact while |delta| <= L_x/2 (as at
    /// the builds); beyond, an image two boxes away in x has no code and d alone is right.
    int nearest(Eigen::Vector3d& d) const noexcept {
        const int ny = -int(std::lround(d[1] / size[1]));
        d[1] += ny * size[1];
        d[0] += ny * offset;
        const int nx = -int(std::lround(d[0] / size[0]));
        d[0] += nx * size[0];
        const int nz = -int(std::lround(d[2] / size[2]));
        d[2] += nz * size[2];
        return code(std::clamp(nx, -1, 1), std::clamp(ny, -1, 1), std::clamp(nz, -1, 1));
    }

    /// Brings a particle back into the box: across a y face it takes the image's place, shifted
    /// by the offset and the sliding speed.
    template <class V>
    void wrap(V& x, V& v) const {
        using T = std::decay_t<decltype(x[0])>;
        const double n = std::floor((double(x[1]) - lo[1]) / size[1]);  // the faces crossed
        if (n != 0) {
            x[1] -= T(n * size[1]);
            x[0] -= T(n * offset);
            v[0] -= T(n * sliding_speed());
        }
        for (int d : {0, 2}) {
            const double f = std::floor((double(x[d]) - lo[d]) / size[d]);
            if (f != 0) x[d] -= T(f * size[d]);
        }
    }
};

namespace neighbour {

/// Linked cells in the periodic box: cells at least one cutoff wide, at least three per edge;
/// the cells across the y faces are looked up at the sliding offset. A half list (j > i) with
/// the image of each partner, rows ascending by partner. Serial.
class periodic_cells {
public:
    /// Pairs whose nearest images are within r_i + r_j + extra. Positions must lie in the box.
    template <class T>
    void build(const vec3<T>* x, const T* r, std::size_t n, double extra, const periodic_box& box, pair_topology& out) {
        double rmax = 0;
        for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, double(r[i]));
        const double h = 2 * rmax + extra;
        cutoff_ = h;
        for (int d = 0; d < 3; ++d) {
            dims_[d] = std::max<std::int64_t>(1, std::int64_t(std::floor(box.size[d] / h)));
            if (dims_[d] < 3)
                throw state_error("periodic box: edge " + std::string(1, char('x' + d)) + " = " +
                                  std::to_string(box.size[d]) + " m is below three interaction cutoffs (" +
                                  std::to_string(3 * h) + " m); make the box larger");
            width_[d] = box.size[d] / double(dims_[d]);
        }
        const std::size_t cells = std::size_t(dims_[0] * dims_[1] * dims_[2]);
        cell_of_.resize(n);
        start_.assign(cells + 1, 0);
        for (std::size_t i = 0; i < n; ++i) {
            std::int64_t c[3];
            for (int d = 0; d < 3; ++d) c[d] = cell(double(x[i][d]) - box.lo[d], d);
            cell_of_[i] = std::uint32_t((c[2] * dims_[1] + c[1]) * dims_[0] + c[0]);
            ++start_[cell_of_[i] + 1];
        }
        for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
        sorted_.resize(n);
        fill_.assign(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) sorted_[fill_[cell_of_[i]]++] = std::uint32_t(i);

        out.clear(n);
        out.image.clear();
        const std::int64_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
        for (std::size_t i = 0; i < n; ++i) {
            row_.clear();
            const std::int64_t c = cell_of_[i];
            const std::int64_t cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
            const Eigen::Vector3d xi(double(x[i][0]), double(x[i][1]), double(x[i][2]));
            for (std::int64_t dz = -1; dz <= 1; ++dz)
                for (std::int64_t dy = -1; dy <= 1; ++dy) {
                    const std::int64_t y = cy + dy;
                    const std::int64_t wy = (y % ny + ny) % ny;
                    const std::int64_t wz = ((cz + dz) % nz + nz) % nz;
                    // a row across a y face: the partners' cells sit at the offset
                    std::int64_t x0 = cx;
                    if (y != wy) {
                        const double sx = double(xi[0]) - box.lo[0] + (y < 0 ? box.offset : -box.offset);
                        x0 = cell(sx - std::floor(sx / box.size[0]) * box.size[0], 0);
                    }
                    for (std::int64_t dx = -1; dx <= 1; ++dx) {
                        const std::int64_t wx = ((x0 + dx) % nx + nx) % nx;
                        const std::size_t cc = std::size_t((wz * ny + wy) * nx + wx);
                        for (auto q = start_[cc]; q < start_[cc + 1]; ++q) {
                            const std::uint32_t j = sorted_[q];
                            if (j <= i) continue;
                            Eigen::Vector3d dd(double(x[j][0]) - xi[0], double(x[j][1]) - xi[1], double(x[j][2]) - xi[2]);
                            const int img = box.nearest(dd);
                            const double cut = double(r[i]) + double(r[j]) + extra;
                            if (dd.squaredNorm() < cut * cut) row_.push_back({j, std::uint8_t(img)});
                        }
                    }
                }
            std::sort(row_.begin(), row_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            // a partner seen through two cells (an edge of three cells) is listed once
            row_.erase(std::unique(row_.begin(), row_.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                       row_.end());
            for (const auto& [j, img] : row_) {
                out.partner.push_back(j);
                out.image.push_back(img);
            }
            out.row[i + 1] = std::uint32_t(out.partner.size());
        }
    }

    /// The cell width's lower bound of the last build: 2 r_max + extra, the largest distance of
    /// two particles that can be listed.
    double cutoff() const noexcept { return cutoff_; }

private:
    std::int64_t cell(double s, int d) const noexcept {
        return std::clamp<std::int64_t>(std::int64_t(s / width_[d]), 0, dims_[d] - 1);
    }
    std::int64_t dims_[3]{1, 1, 1};
    double width_[3]{1, 1, 1};
    double cutoff_ = 0;
    std::vector<std::uint32_t> cell_of_, start_, sorted_, fill_;
    std::vector<std::pair<std::uint32_t, std::uint8_t>> row_;
};

}  // namespace neighbour
}  // namespace wetdem
