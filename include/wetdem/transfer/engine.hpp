// The liquid machinery of a wet scene (paper sections 2-3): one transfer pass over the touching
// pairs after the contact forces, the volume change of the particles it touched, the removal of
// emptied liquid particles and the water injectors. A scene with transfer::none holds an empty
// `engine<none>` and calls nothing.
//
// One pass:
//   1 proposals: for every touching pair with liquid, the roles (the wetter particle gives) and
//     the laws' net flow and exchange volume (transfer::contact);
//   2 limiter: each giver's outflows are scaled to what it holds and each receiver's inflows to
//     the room below its capacity (union into a suspension has no cap), so that nothing ever
//     overshoots; between two solids the flow also stops where their saturations are equal;
//   3 apply in whole liquid quanta per constituent (int64): what one particle loses the other
//     gains, so every constituent is conserved exactly and nothing becomes negative;
//   4 update: liquid volume, outer radius r = (r_core^3 + 3 V / 4 pi)^(1/3), mass (the momentum
//     carried by the moved liquid is conserved), inverse inertia, liquid type, moisture state;
//   5 liquid particles below `dissolve_fraction` of their initial volume hand the rest to the
//     particle they gave most to (where it has room) and are removed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "../core/error.hpp"
#include "../core/particle.hpp"
#include "../core/vec3.hpp"
#include "../geometry/periodic.hpp"
#include "../liquid/absorption.hpp"
#include "../liquid/liquid.hpp"
#include "../liquid/moisture.hpp"
#include "laws.hpp"

namespace wetdem::transfer {

/// 128-bit integers for exact proportional splits of liquid quanta (a GCC/Clang extension).
__extension__ typedef __int128 wide_int;

/// A liquid particle as the user gives it (water added as particles): no solid core.
template <std::size_t K>
struct liquid_particle {
    units::length_vector position{};
    units::length radius{units::length::from_value(0.0)};
    material_id material{};  ///< the contact properties of the liquid particle
    units::velocity_vector velocity{};
    std::array<double, K> composition{};  ///< volume fractions of the constituents (sum 1)
};

/// Liquid already on a solid particle when it is added (a moist or suspension particle).
template <std::size_t K>
struct initial_liquid {
    units::liquid_volume volume{};
    std::array<double, K> composition{};
    /// Real grain radius; zero: the material's absorption grain radius.
    units::length grain_radius{units::length::from_value(0.0)};
};

/// Adds liquid particles of one radius at random places in a box, at a volume flow rate, from
/// `start` to `end`. Droplets appear where the box is: keep it clear of the bed.
template <std::size_t K>
struct injector {
    units::length_vector region_lo{}, region_hi{};
    units::flow_rate flow_rate{};
    units::length droplet_radius{units::length::from_value(0.0)};
    material_id material{};
    std::array<double, K> composition{};
    units::time start{units::time::from_value(0.0)}, end{units::time::from_value(0.0)};
    units::velocity_vector velocity{};
    std::uint64_t seed = 1;
};

/// What a pass did that the scene has to follow up.
struct pass_result {
    double growth = 0;                   ///< largest radius increase of the pass (Verlet criterion)
    std::vector<std::uint32_t>* removed = nullptr;  ///< indices of particles to remove (ascending)
};

template <class Transfer, class Real>
class engine {
public:
    static constexpr bool active = false;
};

template <std::size_t K, class... Laws, class Real>
class engine<moisture<K, Laws...>, Real> {
public:
    static constexpr bool active = true;
    using quanta = std::array<std::int64_t, K>;
    using policy = moisture<K, Laws...>;

    // ------------------------------------------------------------------ set-up (scene API)
    void set_liquids(const liquid::model<K>& m) {
        types_ = m.validated();
        for (std::size_t c = 0; c < K; ++c) rho_[c] = units::si_value(m.parts[c].density);
        classify_ = m.classify;
        model_ = m;
        has_model_ = true;
    }
    void set_parameters(const parameters& p) { p_ = validate(p); }
    void set_absorption(std::size_t material, const liquid::absorption& a) {
        if (absorption_.size() <= material) absorption_.resize(material + 1);
        absorption_[material] = liquid::validate(a);
    }
    /// Material `to` takes up liquid as `from` does (a suspension material standing for it).
    void copy_absorption(std::size_t from, std::size_t to) {
        if (absorption_.size() <= std::max(from, to)) absorption_.resize(std::max(from, to) + 1);
        absorption_[to] = absorption_[from];
    }
    void add_injector(const injector<K>& in, std::size_t materials) {
        injector_state s;
        s.lo = in.region_lo.si();
        s.hi = in.region_hi.si();
        for (int d = 0; d < 3; ++d) {
            check::finite("injector.region_lo", s.lo[d]);
            check::finite("injector.region_hi", s.hi[d]);
            if (!(s.hi[d] >= s.lo[d])) throw invalid_parameter("injector.region_hi", s.hi[d], "[region_lo, inf) in each axis");
        }
        s.rate = check::positive("injector.flow_rate", in.flow_rate.si());
        s.radius = check::positive("injector.droplet_radius", units::si_value(in.droplet_radius));
        if (in.material.value >= materials)
            throw invalid_parameter("injector.material", in.material.value, "[0, " + std::to_string(materials) + ")");
        s.material = in.material.value;
        s.fractions = liquid::checked_fractions(in.composition, "injector.composition");
        s.start = check::non_negative("injector.start", units::si_value(in.start));
        s.end = units::si_value(in.end);
        if (!(s.end > s.start)) throw invalid_parameter("injector.end", s.end, "(start, inf) s");
        s.v = in.velocity.si();
        for (int d = 0; d < 3; ++d) check::finite("injector.velocity", s.v[d]);
        s.rng.seed(in.seed);
        injectors_.push_back(std::move(s));
    }
    void set_interval(std::size_t steps) {
        if (steps == 0) throw invalid_parameter("transfer interval", 0, "[1, inf) steps");
        interval_ = steps;
    }

    const parameters_si& parameters_in_si() const noexcept { return p_; }
    const std::vector<liquid::type_si>& types() const noexcept { return types_; }
    std::size_t interval() const noexcept { return interval_; }
    bool wants_pass(std::size_t step) const noexcept { return step % interval_ == 0; }

    /// Liquid quanta added by injectors (and initial liquid) per constituent: the ledger against
    /// which the scene's total is checked.
    const quanta& added() const noexcept { return added_; }
    double quantum() const noexcept { return p_.quantum; }
    double density_of(std::size_t c) const noexcept { return rho_[c]; }
    std::size_t injector_count() const noexcept { return injectors_.size(); }

    /// What the engine carries from pass to pass, for checkpoints (io/checkpoint.hpp): the
    /// ledger and each injector's volume so far and random generator (the rest is set-up or
    /// scratch). Self is the engine, const when writing.
    template <class Self, class Archive>
    static void checkpoint_state(Self& e, Archive& ar) {
        ar(e.added_);
        for (auto& in : e.injectors_) {
            ar(in.injected);
            ar.streamed(in.rng);
        }
    }

    /// Validates what the set-up needs (called by the scene's prepare()).
    void validate_setup() const {
        if (!has_model_) throw state_error("wet scene: no liquid model (call set_liquids())");
    }

    // ------------------------------------------------------------------ particles
    /// Whole quanta of a volume split by volume fractions (largest remainder: exact total).
    quanta to_quanta(double volume, const std::array<double, K>& f, const std::string& what) const {
        check::non_negative(what, volume);
        const double q = std::round(volume / p_.quantum);
        if (!(q < 9e18)) throw invalid_parameter(what + " / quantum", q, "(0, 9e18): choose a larger quantum");
        const auto total = std::int64_t(q);
        quanta out{};
        std::array<double, K> rem{};
        std::int64_t given = 0;
        for (std::size_t c = 0; c < K; ++c) {
            const double exact = double(total) * f[c];
            out[c] = std::int64_t(std::floor(exact));
            rem[c] = exact - double(out[c]);
            given += out[c];
        }
        while (given < total) {
            const std::size_t c = std::size_t(std::max_element(rem.begin(), rem.end()) - rem.begin());
            ++out[c];
            rem[c] = -1;
            ++given;
        }
        return out;
    }

    /// Fills the moisture columns of particle i: solid (core_radius > 0) or liquid (core 0).
    template <class Store>
    void init_particle(Store& s, std::size_t i, double core_radius, double grain_radius, const quanta& q,
                       std::size_t material) {
        s.template column<field::liquid<K>>()[i] = q;
        s.template column<field::core_radius>()[i] = Real(core_radius);
        s.template column<field::grain_radius>()[i] = Real(grain_radius);
        s.template column<field::penetration_depth>()[i] = Real(p_.s0);
        s.template column<field::wetted>()[i] = 0;
        for (std::size_t c = 0; c < K; ++c) added_[c] += q[c];
        s.template column<field::droplet_volume>()[i] = core_radius > 0 ? Real(0) : Real(volume_of(q));
        (void)material;
    }

    /// Grain radius and capacity of every solid particle from its material's absorption, and
    /// the derived columns of all (the scene's prepare()).
    template <class Store>
    void prepare(Store& s, const std::vector<double>& solid_density) {
        validate_setup();
        density_ = solid_density;
        auto& grain = s.template column<field::grain_radius>();
        auto& cap = s.template column<field::capacity>();
        const auto& core = s.template column<field::core_radius>();
        const auto& mat = s.template column<field::material>();
        for (std::size_t i = 0; i < s.size(); ++i) {
            const auto* a = absorption_of(mat[i]);
            if (core[i] > 0 && grain[i] <= 0) grain[i] = a ? Real(a->grain_radius) : core[i];
            cap[i] = core[i] > 0 && a ? Real(a->capacity.of_particle(double(core[i]), double(grain[i]))) : Real(0);
            refresh(s, i);
        }
    }

    // ------------------------------------------------------------------ the transfer pass
    template <class Store, class Pairs>
    /// `held`: per particle, liquid it may not give (lent to liquid bridges), or null. `images`:
    /// the periodic box whose image codes the pair list holds (pairs.topo.image), or null.
    pass_result pass(Store& s, const Pairs& pairs, const Eigen::Vector3d& gravity, double dt, const double* held = nullptr,
                     const periodic_box* images = nullptr) {
        const std::size_t n = s.size();
        pass_result res;
        removed_.clear();
        res.removed = &removed_;
        if (n == 0) return res;
        auto& q = s.template column<field::liquid<K>>();
        auto& L = s.template column<field::liquid_volume>();
        auto& pen = s.template column<field::penetration_depth>();
        auto& wetted = s.template column<field::wetted>();
        const auto& core = s.template column<field::core_radius>();
        const auto& grain = s.template column<field::grain_radius>();
        const auto& cap = s.template column<field::capacity>();
        const auto& type = s.template column<field::liquid_type>();
        const auto& st = s.template column<field::moisture_state>();
        const auto& x = s.template column<field::position>();
        const auto& v = s.template column<field::velocity>();
        const auto& r = s.template column<field::radius>();
        const auto& mat = s.template column<field::material>();
        const double gn = gravity.norm();
        const Eigen::Vector3d up = gn > 0 ? Eigen::Vector3d(-gravity / gn) : Eigen::Vector3d::Zero();

        // 1 proposals
        props_.clear();
        const auto& row = pairs.topo.row;
        const auto& partner = pairs.topo.partner;
        for (std::size_t i = 0; i + 1 < row.size() && i < n; ++i) {
            for (auto k = row[i]; k < row[i + 1]; ++k) {
                const std::size_t j = partner[k];
                if (!(L[i] > 0) && !(L[j] > 0)) continue;
                Eigen::Vector3d dij = (x[i] - x[j]).template cast<double>().eigen();
                Eigen::Vector3d wj = Eigen::Vector3d::Zero();  // velocity of j's image less j's
                if (images) {
                    dij -= images->shift(pairs.topo.image[k]);
                    wj = images->velocity_shift(pairs.topo.image[k]);
                }
                const double d2 = dij.squaredNorm(), rs = double(r[i] + r[j]);
                if (d2 >= rs * rs) continue;
                propose(s, i, j, dij, wj, up, gn, dt);
            }
        }
        (void)grain;
        (void)mat;
        (void)type;
        (void)st;
        if (props_.empty() && injectors_.empty()) return res;

        // 2 limiter
        out_.assign(n, 0.0);
        in_.assign(n, 0.0);
        for (const auto& p : props_) {
            out_[p.g] += p.flow;
            if (!p.is_union) in_[p.r] += p.flow;
        }
        for (auto& p : props_) {
            if (!(p.flow > 0)) continue;
            double scale = 1;
            const double spare = held ? std::max(0.0, double(L[p.g]) - held[p.g]) : double(L[p.g]);
            if (out_[p.g] > spare) scale = std::min(scale, spare / out_[p.g]);
            if (!p.is_union) {
                const double room = std::max(0.0, double(cap[p.r]) - double(L[p.r]));
                if (in_[p.r] > room) scale = std::min(scale, room / in_[p.r]);
            }
            p.flow *= scale;
        }

        // 3 apply in quanta
        dp_.assign(n, Eigen::Vector3d::Zero());
        dm_.assign(n, 0.0);
        touched_.assign(n, 0);
        best_.assign(n, {0.0, removed_index_});
        for (const auto& p : props_) {
            const std::int64_t Q = std::min(std::int64_t(std::floor(p.flow / p_.quantum)), total(q[p.g]));
            if (Q > 0) {
                const quanta moved = split(Q, q[p.g]);
                move(q, p.g, p.r, moved, v);
                if (p.flow > best_[p.g].first) best_[p.g] = {p.flow, std::uint32_t(p.r)};
            }
            if (p.exchange > 0) {
                const double e = std::min({p.exchange, volume_of(q[p.g]), volume_of(q[p.r])});
                const std::int64_t E = std::min({std::int64_t(std::floor(e / p_.quantum)), total(q[p.g]), total(q[p.r])});
                if (E > 0) {
                    const quanta a = split(E, q[p.g]), b = split(E, q[p.r]);
                    move(q, p.g, p.r, a, v);
                    move(q, p.r, p.g, b, v);
                }
            }
            if (p.new_penetration > double(pen[p.r])) pen[p.r] = Real(p.new_penetration);
            touched_[p.g] = touched_[p.r] = 1;
        }

        // 5 (before the update, so that the hand-off's momentum is included) emptied droplets
        for (std::size_t i = 0; i < n; ++i) {
            if (!touched_[i] || core[i] > 0) continue;
            const double left = volume_of(q[i]);
            if (left >= p_.dissolve_fraction * double(s.template column<field::droplet_volume>()[i])) continue;
            if (left > 0) {
                const auto to = best_[i].second;
                if (to == removed_index_) continue;
                const double room = core[to] > 0 && st[to] != std::uint8_t(liquid::state::suspension)
                                        ? double(cap[to]) - volume_of(q[to])
                                        : std::numeric_limits<double>::infinity();
                if (room < left) continue;  // no room: the droplet stays (nothing is deleted)
                const quanta rest = q[i];  // a copy: move() changes q[i]
                move(q, i, to, rest, v);
                touched_[to] = 1;
            }
            removed_.push_back(std::uint32_t(i));
        }

        // 4 update the touched particles
        for (std::size_t i = 0; i < n; ++i) {
            if (!touched_[i]) continue;
            const double r_old = double(r[i]);
            refresh(s, i, true, true);
            res.growth = std::max(res.growth, double(r[i]) - r_old);
        }
        (void)wetted;
        return res;
    }

    /// Adds the droplets an injector owes by time t; returns them for the scene to insert.
    struct droplet {
        Eigen::Vector3d x, v;
        double radius;
        std::uint16_t material;
        quanta q;
    };
    const std::vector<droplet>& due_droplets(double t) {
        due_.clear();
        for (auto& in : injectors_) {
            const double elapsed = std::min(t, in.end) - in.start;
            if (elapsed <= 0) continue;
            const double vd = 4.0 / 3.0 * std::numbers::pi * in.radius * in.radius * in.radius;
            const double owed = in.rate * elapsed;
            std::uniform_real_distribution<double> u(0.0, 1.0);
            while (in.injected + vd <= owed * (1 + 1e-12)) {
                droplet d;
                for (int k = 0; k < 3; ++k) d.x[k] = in.lo[k] + u(in.rng) * (in.hi[k] - in.lo[k]);
                d.v = in.v;
                d.radius = in.radius;
                d.material = in.material;
                d.q = to_quanta(vd, in.fractions, "droplet volume");
                due_.push_back(d);
                in.injected += vd;
            }
        }
        return due_;
    }
    /// The largest droplet radius of the injectors (the scene's stability check includes it).
    /// (material, radius, mass) of each injector's droplets (the scene's stability check).
    std::vector<std::tuple<std::uint16_t, double, double>> injector_droplets() const {
        std::vector<std::tuple<std::uint16_t, double, double>> out;
        for (const auto& in : injectors_) {
            const double vd = 4.0 / 3.0 * std::numbers::pi * in.radius * in.radius * in.radius;
            double rho = 0;
            for (std::size_t c = 0; c < K; ++c) rho += in.fractions[c] * rho_[c];
            out.push_back({in.material, in.radius, rho * vd});
        }
        return out;
    }

    double volume_of(const quanta& a) const noexcept { return double(total(a)) * p_.quantum; }

    /// Derived columns of particle i from its quanta: liquid volume, target radius, mass,
    /// inertia, type, state; the radius too, unless `gradual` and it grows (grow_films() moves
    /// it then). With `conserve`, the velocity follows from the momentum collected in dp_/dm_.
    template <class Store>
    void refresh(Store& s, std::size_t i, bool conserve = false, bool gradual = false) {
        const auto& q = s.template column<field::liquid<K>>()[i];
        const double core = double(s.template column<field::core_radius>()[i]);
        const double Lv = volume_of(q);
        s.template column<field::liquid_volume>()[i] = Real(Lv);
        const double r_new = std::cbrt(core * core * core + 3.0 * Lv / (4.0 * std::numbers::pi));
        double m_liq = 0;
        for (std::size_t c = 0; c < K; ++c) m_liq += double(q[c]) * p_.quantum * rho_[c];
        const auto mat = s.template column<field::material>()[i];
        const double rho_s = mat < density_.size() ? density_[mat] : 0.0;
        const double m_new = rho_s * 4.0 / 3.0 * std::numbers::pi * core * core * core + m_liq;
        auto& m = s.template column<field::mass>()[i];
        auto& vel = s.template column<field::velocity>()[i];
        if (conserve && m_new > 0) {
            // m_new v' = m_old v + sum(dm_in v_giver) - sum(dm_out v_self): momentum is conserved
            const Eigen::Vector3d p = double(m) * vel.template cast<double>().eigen() + dp_[i];
            vel = vec3<Real>(p / m_new);
        }
        if (m_new > 0) {
            m = Real(m_new);
            s.template column<field::inv_mass>()[i] = Real(1.0 / m_new);
            if constexpr (Store::template has<field::inv_inertia>)
                s.template column<field::inv_inertia>()[i] = Real(1.0 / (0.4 * m_new * r_new * r_new));
        }
        s.template column<field::target_radius>()[i] = Real(r_new);
        auto& r_now = s.template column<field::radius>()[i];
        if (gradual && Real(r_new) > r_now)
            growing_ = true;
        else
            r_now = Real(r_new);
        std::array<double, K> f{};
        if (Lv > 0)
            for (std::size_t c = 0; c < K; ++c) f[c] = double(q[c]) * p_.quantum / Lv;
        else
            f[0] = 1;
        const std::size_t t = classify_ ? classify_(f) : 0;
        s.template column<field::liquid_type>()[i] = std::uint8_t(t < types_.size() ? t : 0);
        s.template column<field::moisture_state>()[i] = std::uint8_t(liquid::classify(
            core, Lv, double(s.template column<field::capacity>()[i]), double(s.template column<field::grain_radius>()[i]),
            p_.fine_grain, p_.suspension_saturation, p_.quantum));
    }

    /// Whether a particle's radius may still be below its target radius.
    bool growing() const noexcept { return growing_; }

    /// One step of film growth: every radius below its target grows by film_growth_speed * dt
    /// (at most to the target). Returns the largest increase (the Verlet bound of the scene).
    template <class Store>
    double grow_films(Store& s, double dt) {
        auto* r = s.template data<field::radius>();
        const auto* target = s.template data<field::target_radius>();
        const Real step = Real(p_.film_growth_speed * dt);
        Real largest = 0;
        bool still = false;
        for (std::size_t i = 0; i < s.size(); ++i) {
            if (!(r[i] < target[i])) continue;
            const Real next = std::min(target[i], r[i] + step);
            largest = std::max(largest, next - r[i]);
            r[i] = next;
            still = still || next < target[i];
        }
        growing_ = still;
        return double(largest);
    }

private:
    bool growing_ = true;  ///< true until a scan finds no radius below its target (also after a restart)
    struct proposal {
        std::size_t g, r;
        double flow, exchange, new_penetration;
        bool is_union;
    };
    struct injector_state {
        Eigen::Vector3d lo, hi, v;
        double rate = 0, radius = 0, start = 0, end = 0, injected = 0;
        std::uint16_t material = 0;
        std::array<double, K> fractions{};
        std::mt19937_64 rng;
    };
    static constexpr std::uint32_t removed_index_ = std::numeric_limits<std::uint32_t>::max();

    static std::int64_t total(const quanta& a) noexcept {
        std::int64_t t = 0;
        for (auto v : a) t += v;
        return t;
    }
    /// Q of the quanta in `have`, in proportion: floor(Q h_c / T) in exact 128-bit integers,
    /// the rest by largest remainder (never more than held of any constituent).
    static quanta split(std::int64_t Q, const quanta& have) {
        const std::int64_t T = total(have);
        if (Q >= T) return have;
        quanta out{};
        std::array<std::int64_t, K> rem{};
        std::int64_t given = 0;
        for (std::size_t c = 0; c < K; ++c) {
            const wide_int prod = (wide_int)Q * have[c];
            out[c] = std::int64_t(prod / T);
            rem[c] = std::int64_t(prod % T);
            given += out[c];
        }
        while (given < Q) {  // at most K - 1 rounds; a remainder > 0 means out < exact <= have
            std::size_t c = 0;
            for (std::size_t u = 1; u < K; ++u)
                if (rem[u] > rem[c]) c = u;
            ++out[c];
            rem[c] = -1;
            ++given;
        }
        return out;
    }
    /// Whether two liquids have the same composition (exactly, in quanta ratios).
    static bool same_composition(const quanta& a, const quanta& b) {
        if constexpr (K == 1) {
            return true;
        } else {
            const std::int64_t ta = total(a), tb = total(b);
            for (std::size_t c = 0; c < K; ++c)
                if ((wide_int)a[c] * tb != (wide_int)b[c] * ta) return false;
            return true;
        }
    }
    /// Moves quanta from a to b with the momentum they carry (at a's velocity).
    template <class Q, class V>
    void move(Q& q, std::size_t a, std::size_t b, quanta moved, const V& v) {
        double dm = 0;
        for (std::size_t c = 0; c < K; ++c) {
            q[a][c] -= moved[c];
            q[b][c] += moved[c];
            dm += double(moved[c]) * p_.quantum * rho_[c];
        }
        const Eigen::Vector3d pv = dm * v[a].template cast<double>().eigen();
        dp_[a] -= pv;
        dp_[b] += pv;
        dm_[a] -= dm;
        dm_[b] += dm;
    }
    const liquid::absorption_si* absorption_of(std::size_t m) const {
        return m < absorption_.size() && absorption_[m] ? &*absorption_[m] : nullptr;
    }

    /// The proposal of one touching pair (i, j) at separation dij = x_i - x_j (the partner's
    /// image), the image moving at v_j + wj.
    template <class Store>
    void propose(Store& s, std::size_t i, std::size_t j, const Eigen::Vector3d& dij, const Eigen::Vector3d& wj,
                 const Eigen::Vector3d& up, double gn, double dt) {
        const double l = dij.norm();
        const auto& L = s.template column<field::liquid_volume>();
        const auto& core = s.template column<field::core_radius>();
        const auto& cap = s.template column<field::capacity>();
        const auto& st = s.template column<field::moisture_state>();
        auto sat = [&](std::size_t a) {
            if (core[a] <= 0) return std::numeric_limits<double>::infinity();
            if (cap[a] > 0) return double(L[a]) / double(cap[a]);
            return L[a] > 0 ? std::numeric_limits<double>::infinity() : 0.0;
        };
        const double si = sat(i), sj = sat(j);
        // equal saturations carry no net flow and equal compositions nothing to exchange
        const auto& lq = s.template column<field::liquid<K>>();
        if (si == sj && same_composition(lq[i], lq[j])) return;
        const std::size_t g = si >= sj ? i : j, r = g == i ? j : i;
        const bool giver_liquid = core[g] <= 0, receiver_solid = core[r] > 0;
        auto& wetted = s.template column<field::wetted>();
        proposal p{g, r, 0.0, 0.0, double(s.template column<field::penetration_depth>()[r]), false};
        // Figure 4, left: a liquid particle touching a suspension particle unites with it
        if (giver_liquid && receiver_solid && st[r] == std::uint8_t(liquid::state::suspension)) {
            p.flow = double(L[g]);
            p.is_union = true;
            props_.push_back(p);
            return;
        }
        const auto& v = s.template column<field::velocity>();
        const auto& rad = s.template column<field::radius>();
        const double rg = double(rad[g]), rr = double(rad[r]);
        // intersection circle of the two spheres: a^2 = r_r^2 - z^2, z from the receiver's centre
        const double z = (l * l + rr * rr - rg * rg) / (2 * l);
        const double a2 = std::max(0.0, rr * rr - z * z);
        const Eigen::Vector3d n = (r == i ? dij : Eigen::Vector3d(-dij)) / l;  // from the giver to the receiver
        Eigen::Vector3d dv = v[r].template cast<double>().eigen() - v[g].template cast<double>().eigen();
        dv += r == j ? wj : Eigen::Vector3d(-wj);
        if constexpr (Store::template has<field::angular_velocity>) {
            const auto& w = s.template column<field::angular_velocity>();
            dv += (w[r].template cast<double>().eigen() * rr).cross(-n) - (w[g].template cast<double>().eigen() * rg).cross(n);
        }
        const Eigen::Vector3d dvt = dv - dv.dot(n) * n;
        const auto& t = types_[s.template column<field::liquid_type>()[g]];
        const auto* ab = absorption_of(s.template column<field::material>()[r]);
        contact c{};
        c.area = std::numbers::pi * a2;
        c.distance = l;
        c.rise = l * n.dot(up);
        c.shear_rate = dvt.norm() / l;
        c.dt = dt;
        c.gravity = gn;
        c.giver_liquid = double(L[g]);
        c.surface_tension = t.surface_tension;
        c.viscosity = t.viscosity;
        c.density = t.density;
        c.giver_is_fluid = giver_liquid || st[g] == std::uint8_t(liquid::state::suspension);
        c.receiver_liquid = double(L[r]);
        c.receiver_capacity = double(cap[r]);
        c.grain_radius = double(s.template column<field::grain_radius>()[r]);
        c.permeability = receiver_solid && ab ? ab->permeability : 0.0;
        c.penetration = double(s.template column<field::penetration_depth>()[r]);
        c.receiver_solid = receiver_solid;
        c.receiver_wetted = wetted[r] != 0;
        c.saturation_differs = si != sj;
        const double rmin = std::min(rg, rr);
        c.v_min = 4.0 / 3.0 * std::numbers::pi * rmin * rmin * rmin;
        c.p = &p_;
        policy::apply(c);
        if (c.giver_is_fluid && receiver_solid) wetted[r] = 1;
        double flow = c.saturation_differs ? c.flow : 0.0;
        if (!giver_liquid && receiver_solid && cap[g] > 0 && cap[r] > 0) {
            // between two solids the flow stops where the saturations are equal
            const double equal = (double(L[g]) * double(cap[r]) - double(L[r]) * double(cap[g])) /
                                 (double(cap[g]) + double(cap[r]));
            flow = std::min(flow, std::max(0.0, equal));
        }
        p.flow = std::max(0.0, flow);
        // an exchange between equal compositions changes nothing: skip it
        p.exchange = c.exchange > 0 && !same_composition(s.template column<field::liquid<K>>()[g],
                                                         s.template column<field::liquid<K>>()[r])
                         ? c.exchange
                         : 0.0;
        p.new_penetration = c.new_penetration;
        if (p.flow > 0 || p.exchange > 0 || p.new_penetration != c.penetration) props_.push_back(p);
    }

    parameters_si p_ = validate(parameters{});
    std::vector<liquid::type_si> types_;
    std::array<double, K> rho_{};
    std::function<std::size_t(const std::array<double, K>&)> classify_;
    liquid::model<K> model_{};
    bool has_model_ = false;
    std::vector<std::optional<liquid::absorption_si>> absorption_;
    std::vector<double> density_;
    std::vector<injector_state> injectors_;
    std::size_t interval_ = 1;
    quanta added_{};
    // scratch, reused between passes
    std::vector<proposal> props_;
    std::vector<double> out_, in_, dm_;
    std::vector<Eigen::Vector3d> dp_;
    std::vector<std::uint8_t> touched_;
    std::vector<std::pair<double, std::uint32_t>> best_;
    std::vector<std::uint32_t> removed_;
    std::vector<droplet> due_;
};

}  // namespace wetdem::transfer
