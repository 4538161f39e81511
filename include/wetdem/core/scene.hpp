// The scene: a type composed of policies (precision, contact law, integrator, neighbour search),
// its state plain SoA arrays, and one time step a short pipeline:
//   1 integrator first half   2 walls moved   3 neighbour list rebuilt if needed
//   4 pair and wall forces    5 integrator second half
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../config.hpp"
#include "../contact/model.hpp"
#include "../geometry/walls.hpp"
#include "../integrate/integrators.hpp"
#include "../neighbour/verlet_list.hpp"
#include "../units/material.hpp"
#include "../units/vector.hpp"
#include "error.hpp"
#include "fields.hpp"
#include "pair_list.hpp"
#include "parallel.hpp"
#include "particle_store.hpp"
#include "policies.hpp"

namespace wetdem {

/// Index of a material in a scene's material table.
struct material_id {
    std::uint16_t value = 0;
    friend bool operator==(material_id, material_id) = default;
};
/// Index of a wall in the order walls were added.
struct wall_id {
    std::uint32_t value = 0;
};

/// One particle as the user gives it.
struct particle {
    units::length_vector position{};
    units::length radius{units::length::from_value(0.0)};
    material_id material{};
    units::velocity_vector velocity{};
    units::angular_velocity_vector angular_velocity{};
};

/// Whether set_time_step() enforces the stability limit.
enum class time_step_check { enforce, allow_unstable };

namespace detail {
template <bool Rotating>
using rotation_fields = std::conditional_t<Rotating, field::rotation, meta::type_list<>>;

template <class T, class State>
struct force_record {
    vec3<T> f;      ///< force on the row owner i (partner gets -f)
    vec3<T> tau_j;  ///< torque on the partner j
};

inline std::string fmt_vec(const Eigen::Vector3d& v) {
    std::ostringstream s;
    s.precision(6);
    s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
    return s.str();
}
}  // namespace detail

template <class... Policies>
class scene {
    static_assert((detail::has_category<Policies> && ...),
                  "wetdem::scene: every policy must be a precision, contact law, integrator or "
                  "neighbour search (a type with a nested `category`)");
    static_assert(detail::count_category<precision_tag, Policies...> <= 1 &&
                      detail::count_category<contact_law_tag, Policies...> <= 1 &&
                      detail::count_category<integrator_tag, Policies...> <= 1 &&
                      detail::count_category<neighbour_search_tag, Policies...> <= 1,
                  "wetdem::scene: at most one policy of each category");

public:
    using real = typename detail::find_policy<precision_tag, precision<double>, Policies...>::type::type;
    using law = typename detail::find_policy<contact_law_tag, contact::hertz_mindlin<>, Policies...>::type;
    using integrator = typename detail::find_policy<integrator_tag, integrate::velocity_verlet<>, Policies...>::type;
    using search_type = typename detail::find_policy<neighbour_search_tag, neighbour::verlet_list<>, Policies...>::type;

    static_assert(contact_law<law>, "wetdem::scene: the contact policy does not model wetdem::contact_law");
    static_assert(wetdem::integrator<integrator>, "wetdem::scene: the integrator policy does not model wetdem::integrator");
    static_assert(neighbour_search<search_type>, "wetdem::scene: the neighbour policy does not model wetdem::neighbour_search");

    /// Rotational DOF exist only when the integrator keeps them and the law couples to them.
    static constexpr bool rotating = integrator::rotating && law::needs_rotation;
    static constexpr bool has_history = law::has_history;
    /// How far (in steps) the integrator's velocity trails the force evaluation.
    static constexpr real velocity_lag = real(integrator::velocity_lag);

    using fields = meta::unite<field::core, detail::rotation_fields<rotating>, typename search_type::fields>;
    using store_type = particle_store<real, fields>;
    using state_type = typename law::template state<real>;
    using coefficients_type = typename law::template coefficients<real>;

    // ------------------------------------------------------------------ set-up
    material_id add_material(const material& m) {
        if (materials_.size() >= 65535) throw state_error("too many materials (65535 at most)");
        materials_.push_back(validate(m));
        names_.push_back(m.name.empty() ? "material " + std::to_string(materials_.size() - 1) : m.name);
        const std::size_t nm = materials_.size();
        std::vector<std::optional<interaction>> grown(nm * nm);
        for (std::size_t a = 0; a + 1 < nm; ++a)
            for (std::size_t b = 0; b + 1 < nm; ++b) grown[a * nm + b] = interactions_[a * (nm - 1) + b];
        interactions_.swap(grown);
        prepared_ = false;
        return {std::uint16_t(nm - 1)};
    }

    /// Sets the interaction of materials a and b (symmetric).
    void set_interaction(material_id a, material_id b, const interaction& p) {
        check_material(a);
        check_material(b);
        validate(p);
        const std::size_t nm = materials_.size();
        interactions_[a.value * nm + b.value] = p;
        interactions_[b.value * nm + a.value] = p;
        prepared_ = false;
    }
    /// Interaction used for every pair of materials without one of its own.
    void set_default_interaction(const interaction& p) {
        validate(p);
        default_interaction_ = p;
        prepared_ = false;
    }

    std::size_t add_particle(const particle& p) {
        check_material(p.material);
        const double r = check::positive("radius", units::si_value(p.radius));
        for (int d = 0; d < 3; ++d) {
            check::finite("position", p.position.si()[d]);
            check::finite("velocity", p.velocity.si()[d]);
            check::finite("angular_velocity", p.angular_velocity.si()[d]);
        }
        const material_si& m = materials_[p.material.value];
        const double mass = m.density * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
        const std::size_t i = store_.append();
        col<field::position>()[i] = p.position.si().cast<real>();
        col<field::velocity>()[i] = p.velocity.si().cast<real>();
        col<field::radius>()[i] = real(r);
        col<field::mass>()[i] = real(mass);
        col<field::inv_mass>()[i] = real(1.0 / mass);
        col<field::material>()[i] = p.material.value;
        col<field::id>()[i] = next_id_++;
        if constexpr (rotating) {
            col<field::angular_velocity>()[i] = p.angular_velocity.si().cast<real>();
            col<field::inv_inertia>()[i] = real(1.0 / (0.4 * mass * r * r));
        }
        for (auto& w : planes_) w.state.emplace_back();
        for (auto& w : cylinders_) w.state.emplace_back();
        prepared_ = false;
        return i;
    }

    wall_id add_wall(const geometry::plane& shape, material_id m, const geometry::rigid_motion& motion = {},
                     std::string name = {}) {
        check_material(m);
        planes_.push_back({geometry::plane_si::from(shape), geometry::motion_si::from(motion), m.value});
        planes_.back().state.resize(store_.size());
        const wall_id id = register_wall(kind::plane, planes_.size() - 1, std::move(name));
        planes_.back().name = walls_.back().name;
        return id;
    }
    wall_id add_wall(const geometry::cylinder& shape, material_id m, const geometry::rigid_motion& motion = {},
                     std::string name = {}) {
        check_material(m);
        cylinders_.push_back({geometry::cylinder_si::from(shape), geometry::motion_si::from(motion), m.value});
        cylinders_.back().state.resize(store_.size());
        const wall_id id = register_wall(kind::cylinder, cylinders_.size() - 1, std::move(name));
        cylinders_.back().name = walls_.back().name;
        return id;
    }

    /// Replaces a wall's prescribed motion from now on: the wall continues from its current pose
    /// (the centre of the new motion is given in the current configuration).
    void set_wall_motion(wall_id w, const geometry::rigid_motion& motion) {
        auto apply = [&](auto& e) {
            e.shape.move_to(e.motion, time_);
            e.shape.rebase();
            e.motion = geometry::motion_si::from(motion);
            e.motion.t0 = time_;
        };
        const auto& ref = walls_.at(w.value);
        if (ref.k == kind::plane) apply(planes_[ref.index]);
        else apply(cylinders_[ref.index]);
    }

    void set_gravity(const units::acceleration_vector& g) {
        for (int d = 0; d < 3; ++d) check::finite("gravity", g.si()[d]);
        gravity_ = g.si();
    }

    /// Sets the time step; above the stability limit it is an error unless explicitly allowed.
    void set_time_step(units::time dt, time_step_check c = time_step_check::enforce) {
        dt_ = check::positive("time_step", units::si_value(dt));
        dt_check_ = c;
        prepared_ = false;
    }

    /// Largest overlap at start, as a fraction of the smaller radius, before it is an error.
    void set_max_initial_overlap(double ratio) {
        max_initial_overlap_ = check::non_negative("max_initial_overlap", ratio);
    }

    search_type& neighbour_search() noexcept { return search_; }

    /// Stability limit of the explicit step for the particles and walls in the scene.
    units::time critical_time_step() {
        compile_coefficients();
        return units::time::from_value(compute_critical_step().first);
    }

    // ------------------------------------------------------------------ running
    void step() {
        if (!prepared_) prepare();
        const real dt = real(*dt_);
        integrator::first_half(store_, dt);
        const double tf = integrator::force_at_end ? time_ + *dt_ : time_;
        move_walls(tf);
        update_neighbours();
        compute_forces(tf);
        integrator::second_half(store_, dt);
        time_ += *dt_;
        ++steps_;
    }

    void run(std::size_t steps) {
        for (std::size_t s = 0; s < steps; ++s) step();
        check_finite_state();
    }

    /// Validates the whole set-up and computes the initial forces; step() calls it when needed.
    void prepare() {
        if (!dt_) throw state_error("no time step set: call set_time_step() first");
        compile_coefficients();
        const auto [limit, what] = compute_critical_step();
        if (*dt_ > limit && dt_check_ == time_step_check::enforce) {
            std::ostringstream s;
            s.precision(6);
            s << "(0, " << limit << "] s: the stability limit of " << what
              << "; pass time_step_check::allow_unstable to override";
            throw invalid_parameter("time_step", *dt_, s.str());
        }
        if constexpr (requires { search_.default_skin(0.0); }) {
            const auto& r = col<field::radius>();
            const double rmin = r.empty() ? 0.0 : double(*std::min_element(r.begin(), r.end()));
            search_.default_skin(rmin > 0 ? 0.2 * rmin : 1e-3);
        }
        check_finite_state();
        move_walls(time_);
        check_inside_walls();
        rebuild_neighbours();
        check_initial_overlaps();
        prepared_ = true;
        compute_forces(time_);
    }

    // ------------------------------------------------------------------ observers
    double time() const noexcept { return time_; }
    std::size_t steps() const noexcept { return steps_; }
    double time_step() const noexcept { return dt_.value_or(0.0); }
    std::size_t size() const noexcept { return store_.size(); }
    std::size_t wall_count() const noexcept { return walls_.size(); }
    std::size_t rebuilds() const noexcept { return rebuilds_; }

    store_type& particles() noexcept { return store_; }
    const store_type& particles() const noexcept { return store_; }
    const pair_list<state_type, has_history>& pairs() const noexcept { return pairs_; }

    /// Translational kinetic energy, sum of m v^2 / 2 (J).
    units::energy kinetic_energy() const {
        double e = 0;
        const auto& v = col<field::velocity>();
        const auto& m = col<field::mass>();
        for (std::size_t i = 0; i < store_.size(); ++i) e += 0.5 * double(m[i]) * double(v[i].squaredNorm());
        return units::energy::from_value(e);
    }
    /// Rotational kinetic energy, sum of I w^2 / 2 (J); zero without rotational DOF.
    units::energy rotational_energy() const {
        double e = 0;
        if constexpr (rotating) {
            const auto& w = col<field::angular_velocity>();
            const auto& ii = col<field::inv_inertia>();
            for (std::size_t i = 0; i < store_.size(); ++i) e += 0.5 * double(w[i].squaredNorm()) / double(ii[i]);
        }
        return units::energy::from_value(e);
    }
    /// Gravitational potential energy -sum m g.x (J), zero at the origin.
    units::energy potential_energy() const {
        double e = 0;
        const auto& x = col<field::position>();
        const auto& m = col<field::mass>();
        for (std::size_t i = 0; i < store_.size(); ++i) e -= double(m[i]) * gravity_.dot(x[i].template cast<double>());
        return units::energy::from_value(e);
    }
    /// Elastic energy stored in all particle-particle and particle-wall contacts (J).
    units::energy elastic_energy() const {
        double e = 0;
        const auto& x = col<field::position>();
        const auto& r = col<field::radius>();
        const auto& mat = col<field::material>();
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (auto k = pairs_.topo.row[i]; k < pairs_.topo.row[i + 1]; ++k) {
                const auto j = pairs_.topo.partner[k];
                const double d = (x[i] - x[j]).template cast<double>().norm();
                const double ov = double(r[i] + r[j]) - d;
                if (ov > 0) e += law::elastic_energy(ov, double(r[i] * r[j] / (r[i] + r[j])), coeff(mat[i], mat[j]));
            }
        auto walls = [&](const auto& list) {
            for (const auto& w : list) {
                const auto pose = w.shape.template pose<double>();
                for (std::size_t i = 0; i < store_.size(); ++i) {
                    const double ov = double(r[i]) - pose.distance(x[i].template cast<double>());
                    if (ov > 0) e += law::elastic_energy(ov, double(r[i]), coeff(mat[i], w.material));
                }
            }
        };
        walls(planes_);
        walls(cylinders_);
        return units::energy::from_value(e);
    }

    /// Touching particle-particle pairs.
    std::size_t contact_count() const {
        std::size_t c = 0;
        const auto& x = col<field::position>();
        const auto& r = col<field::radius>();
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (auto k = pairs_.topo.row[i]; k < pairs_.topo.row[i + 1]; ++k) {
                const auto j = pairs_.topo.partner[k];
                const real s = r[i] + r[j];
                if ((x[i] - x[j]).squaredNorm() < s * s) ++c;
            }
        return c;
    }
    /// Mean particle-particle contacts per particle (2 x pairs / N, as LAMMPS' contact/atom).
    double mean_contacts() const {
        return store_.empty() ? 0.0 : 2.0 * double(contact_count()) / double(store_.size());
    }

    /// Force the particles exert on a wall, accumulated over the last force evaluation.
    units::force_vector wall_force(wall_id w) const { return units::force_vector::from_si(wall_entry(w).force); }
    /// Torque the particles exert on a wall about its current rotation centre.
    units::torque_vector wall_torque(wall_id w) const { return units::torque_vector::from_si(wall_entry(w).torque); }
    /// Power the wall's prescribed motion puts into the particles: -(F.v + T.w) (W).
    units::power wall_power(wall_id w) const {
        const auto& e = wall_entry(w);
        return units::power::from_value(-(e.force.dot(e.motion.v) + e.torque.dot(e.motion.w)));
    }
    const std::string& wall_name(wall_id w) const { return walls_.at(w.value).name; }

    const std::vector<material_si>& materials() const noexcept { return materials_; }
    const std::string& material_name(material_id m) const { return names_.at(m.value); }
    /// Compiled coefficients of a pair of materials (after prepare()).
    const coefficients_type& coefficients(material_id a, material_id b) const { return coeff(a.value, b.value); }

    /// Index of the particle with a given id (linear search; for tests and tools).
    std::optional<std::size_t> index_of(std::uint64_t id) const {
        const auto& ids = col<field::id>();
        for (std::size_t i = 0; i < store_.size(); ++i)
            if (ids[i] == id) return i;
        return std::nullopt;
    }

private:
    enum class kind { plane, cylinder };
    struct wall_ref {
        kind k;
        std::size_t index;
        std::string name;
    };
    template <class Shape>
    struct wall {
        Shape shape;
        geometry::motion_si motion;
        std::uint16_t material;
        std::vector<state_type> state{};
        std::string name{};
        Eigen::Vector3d force{Eigen::Vector3d::Zero()}, torque{Eigen::Vector3d::Zero()};
    };

    template <class F>
    auto& col() noexcept { return store_.template column<F>(); }
    template <class F>
    const auto& col() const noexcept { return store_.template column<F>(); }

    void check_material(material_id m) const {
        if (m.value >= materials_.size())
            throw invalid_parameter("material", m.value,
                                    "[0, " + std::to_string(materials_.size()) + "): add_material() first");
    }

    wall_id register_wall(kind k, std::size_t idx, std::string name) {
        if (name.empty()) name = "wall " + std::to_string(walls_.size());
        walls_.push_back({k, idx, std::move(name)});
        prepared_ = false;
        return {std::uint32_t(walls_.size() - 1)};
    }
    struct wall_view {
        const geometry::motion_si& motion;
        const Eigen::Vector3d& force;
        const Eigen::Vector3d& torque;
    };
    wall_view wall_entry(wall_id w) const {
        const auto& ref = walls_.at(w.value);
        if (ref.k == kind::plane) {
            const auto& e = planes_[ref.index];
            return {e.motion, e.force, e.torque};
        }
        const auto& e = cylinders_[ref.index];
        return {e.motion, e.force, e.torque};
    }

    const coefficients_type& coeff(std::size_t a, std::size_t b) const { return coeff_[a * materials_.size() + b]; }

    void compile_coefficients() {
        const std::size_t nm = materials_.size();
        if (nm == 0) throw state_error("no materials: call add_material() first");
        coeff_.assign(nm * nm, coefficients_type{});
        for (std::size_t a = 0; a < nm; ++a)
            for (std::size_t b = a; b < nm; ++b) {
                const auto& p = interactions_[a * nm + b] ? interactions_[a * nm + b] : default_interaction_;
                if (!p) {
                    // walls never meet walls: a pair matters when a particle material meets
                    // a particle or wall material
                    const bool needed = (material_of_particles(a) && material_used(b)) ||
                                        (material_of_particles(b) && material_used(a));
                    if (!needed) continue;
                    throw state_error("no interaction between '" + names_[a] + "' and '" + names_[b] +
                                      "': call set_interaction() or set_default_interaction()");
                }
                coeff_[a * nm + b] = coeff_[b * nm + a] = law::template compile<real>(materials_[a], materials_[b], *p);
            }
    }

    bool material_of_particles(std::size_t m) const {
        for (auto v : col<field::material>())
            if (v == m) return true;
        return false;
    }
    bool material_used(std::size_t m) const {
        if (material_of_particles(m)) return true;
        for (const auto& w : planes_)
            if (w.material == m) return true;
        for (const auto& w : cylinders_)
            if (w.material == m) return true;
        return false;
    }

    /// Smallest stability limit over the material pairs that can meet; and what sets it.
    std::pair<double, std::string> compute_critical_step() const {
        const std::size_t nm = materials_.size();
        std::vector<double> rmin(nm, 0.0), mmin(nm, 0.0);
        const auto& r = col<field::radius>();
        const auto& m = col<field::mass>();
        const auto& mat = col<field::material>();
        for (std::size_t i = 0; i < store_.size(); ++i) {
            const auto k = mat[i];
            if (rmin[k] == 0 || r[i] < rmin[k]) rmin[k] = double(r[i]);
            if (mmin[k] == 0 || m[i] < mmin[k]) mmin[k] = double(m[i]);
        }
        double best = std::numeric_limits<double>::infinity();
        std::string what = "the scene";
        auto consider = [&](std::size_t a, std::size_t b, bool wall_b) {
            const double dt = law::normal_slot::critical_time_step(
                coeff(a, b).n, materials_[a], materials_[b], rmin[a], wall_b ? 0.0 : rmin[b], mmin[a],
                wall_b ? 0.0 : mmin[b]);
            if (dt < best) {
                best = dt;
                what = std::string(law::normal_slot::name) + " contacts between '" + names_[a] + "' and '" +
                       names_[b] + (wall_b ? "' (wall)" : "'");
            }
        };
        for (std::size_t a = 0; a < nm; ++a)
            for (std::size_t b = a; b < nm; ++b)
                if (rmin[a] > 0 && rmin[b] > 0) consider(a, b, false);
        for (std::size_t a = 0; a < nm; ++a) {
            if (rmin[a] == 0) continue;
            for (const auto& w : planes_) consider(a, w.material, true);
            for (const auto& w : cylinders_) consider(a, w.material, true);
        }
        return {best, what};
    }

    void check_finite_state() const {
        const auto& x = col<field::position>();
        const auto& v = col<field::velocity>();
        const auto& ids = col<field::id>();
        for (std::size_t i = 0; i < store_.size(); ++i) {
            const bool ok = all_finite(x[i]) && all_finite(v[i]);
            bool ok_w = true;
            if constexpr (rotating) ok_w = all_finite(col<field::angular_velocity>()[i]);
            if (!ok || !ok_w) {
                std::ostringstream s;
                s << "non-finite state of particle id " << ids[i] << " at step " << steps_ << " (t = " << time_
                  << " s): position " << detail::fmt_vec(x[i].template cast<double>()) << ", velocity "
                  << detail::fmt_vec(v[i].template cast<double>())
                  << "; the time step may be too large for the contact stiffness";
                throw state_error(s.str());
            }
        }
    }

    void check_inside_walls() const {
        const auto& x = col<field::position>();
        const auto& ids = col<field::id>();
        auto check = [&](const auto& list) {
            for (const auto& w : list) {
                const auto pose = w.shape.template pose<double>();
                for (std::size_t i = 0; i < store_.size(); ++i) {
                    const double d = pose.distance(x[i].template cast<double>());
                    if (d < 0) {
                        std::ostringstream s;
                        s << "particle id " << ids[i] << " at " << detail::fmt_vec(x[i].template cast<double>())
                          << " lies outside the domain of wall '" << w.name << "' (signed distance " << d
                          << " m, must be >= 0)";
                        throw state_error(s.str());
                    }
                }
            }
        };
        check(planes_);
        check(cylinders_);
    }
    void check_initial_overlaps() const {
        const auto& x = col<field::position>();
        const auto& r = col<field::radius>();
        const auto& ids = col<field::id>();
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (auto k = pairs_.topo.row[i]; k < pairs_.topo.row[i + 1]; ++k) {
                const auto j = pairs_.topo.partner[k];
                const double ov = double(r[i] + r[j]) - (x[i] - x[j]).template cast<double>().norm();
                const double rel = ov / double(std::min(r[i], r[j]));
                if (rel > max_initial_overlap_) {
                    std::ostringstream s;
                    s << "particles id " << ids[i] << " and id " << ids[j] << " overlap by " << ov << " m = " << rel
                      << " of the smaller radius at start (accepted: <= " << max_initial_overlap_
                      << ", see set_max_initial_overlap())";
                    throw state_error(s.str());
                }
            }
    }

    void move_walls(double t) {
        for (auto& w : planes_) w.shape.move_to(w.motion, t);
        for (auto& w : cylinders_) w.shape.move_to(w.motion, t);
    }

    void update_neighbours() {
        if (search_.needs_rebuild(store_, 0.0)) {
            check_finite_state();
            rebuild_neighbours();
        }
    }

    void rebuild_neighbours() {
        search_.build(store_, law::interaction_range, fresh_);
        pairs_.adopt(fresh_);
        search_.mark_built(store_);
        ++rebuilds_;
    }

    // ------------------------------------------------------------------ forces
    void compute_forces(double t) {
        const std::size_t n = store_.size();
        auto* f = store_.template data<field::force>();
        const auto* m = store_.template data<field::mass>();
        const vec3<real> g = gravity_.cast<real>();
        parallel_for(n, [=](std::size_t i) { f[i] = m[i] * g; });
        if constexpr (rotating) {
            auto* tq = store_.template data<field::torque>();
            parallel_for(n, [=](std::size_t i) { tq[i].setZero(); });
        }
        if (use_threads(n)) pair_forces_threaded();
        else pair_forces_serial();
        wall_forces(planes_, t);
        wall_forces(cylinders_, t);
    }

    struct pair_eval {
        bool touching;
        contact::pair_force<real> pf;
        vec3<real> n;
        real li, lj;
    };

    /// Geometry and law for list entry k of row i.
    WETDEM_ALWAYS_INLINE pair_eval evaluate_pair(std::size_t i, std::uint32_t j, std::uint32_t k, real dt) {
        const auto* x = store_.template data<field::position>();
        const auto* v = store_.template data<field::velocity>();
        const auto* r = store_.template data<field::radius>();
        const auto* im = store_.template data<field::inv_mass>();
        const auto* mat = store_.template data<field::material>();
        pair_eval e;
        const vec3<real> d = x[i] - x[j];
        const real rs = r[i] + r[j];
        const real d2 = d.squaredNorm();
        // the overlap itself decides: in float, sqrt(d2) may round above rs although d2 < rs^2
        const real dist = d2 < rs * rs ? std::sqrt(d2) : rs;
        if (!(dist < rs)) {
            if constexpr (has_history)
                if (pairs_.state[k].active != real(0)) pairs_.state[k] = state_type{};
            e.touching = false;
            return e;
        }
        e.touching = true;
        contact::pair_kinematics<real> kin;
        kin.normal = d / dist;
        kin.overlap = rs - dist;
        kin.r_eff = r[i] * r[j] / rs;
        kin.m_eff = real(1) / (im[i] + im[j]);
        e.li = r[i] - real(0.5) * kin.overlap;
        e.lj = r[j] - real(0.5) * kin.overlap;
        kin.v_rel = v[i] - v[j];
        if constexpr (rotating) {
            const auto* w = store_.template data<field::angular_velocity>();
            kin.v_rel -= cross(vec3<real>(e.li * w[i] + e.lj * w[j]), kin.normal);
            kin.w_rel = w[i] - w[j];
        } else {
            kin.w_rel.setZero();
        }
        e.n = kin.normal;
        state_type dummy{};
        state_type& s = [&]() -> state_type& {
            if constexpr (has_history) return pairs_.state[k];
            else return dummy;
        }();
        e.pf = law::evaluate(kin, coeff(mat[i], mat[j]), s, dt, velocity_lag);
        return e;
    }

    void pair_forces_serial() {
        const std::size_t n = store_.size();
        auto* f = store_.template data<field::force>();
        const real dt = real(*dt_);
        const auto& row = pairs_.topo.row;
        const auto& partner = pairs_.topo.partner;
        for (std::size_t i = 0; i < n; ++i) {
            for (auto k = row[i]; k < row[i + 1]; ++k) {
                const auto j = partner[k];
                const pair_eval e = evaluate_pair(i, j, k, dt);
                if (!e.touching) continue;
                f[i] += e.pf.force;
                f[j] -= e.pf.force;
                if constexpr (rotating) {
                    auto* tq = store_.template data<field::torque>();
                    const vec3<real> c = cross(e.n, e.pf.tangential);
                    tq[i] += e.pf.rolling - e.li * c;
                    tq[j] -= e.pf.rolling + e.lj * c;
                }
            }
        }
    }

    /// Two passes, no atomics: rows accumulate on their owner and record the partner's share,
    /// then each particle gathers what its partners recorded. Same sums for any thread count.
    void pair_forces_threaded() {
        const std::size_t n = store_.size();
        if (pairs_.trow.size() != n + 1) pairs_.build_transpose(n);
        records_.resize(pairs_.size());
        auto* f = store_.template data<field::force>();
        const real dt = real(*dt_);
        const auto& row = pairs_.topo.row;
        const auto& partner = pairs_.topo.partner;
        WETDEM_OMP(parallel)
        {
            WETDEM_OMP(for schedule(static))
            for (std::size_t i = 0; i < n; ++i) {
                vec3<real> fi = vec3<real>::Zero(), ti = vec3<real>::Zero();
                for (auto k = row[i]; k < row[i + 1]; ++k) {
                    const pair_eval e = evaluate_pair(i, partner[k], k, dt);
                    auto& rec = records_[k];
                    if (!e.touching) {
                        rec.f.setZero();
                        rec.tau_j.setZero();
                        continue;
                    }
                    fi += e.pf.force;
                    rec.f = e.pf.force;
                    if constexpr (rotating) {
                        const vec3<real> c = cross(e.n, e.pf.tangential);
                        ti += e.pf.rolling - e.li * c;
                        rec.tau_j = -(e.pf.rolling + e.lj * c);
                    }
                }
                f[i] += fi;
                if constexpr (rotating) store_.template data<field::torque>()[i] += ti;
            }
            WETDEM_OMP(for schedule(static))
            for (std::size_t j = 0; j < n; ++j) {
                vec3<real> fj = vec3<real>::Zero(), tj = vec3<real>::Zero();
                for (auto q = pairs_.trow[j]; q < pairs_.trow[j + 1]; ++q) {
                    const auto& rec = records_[pairs_.tentry[q]];
                    fj -= rec.f;
                    if constexpr (rotating) tj += rec.tau_j;
                }
                f[j] += fj;
                if constexpr (rotating) store_.template data<field::torque>()[j] += tj;
            }
        }
    }

    template <class W>
    void wall_forces(std::vector<W>& list, double t) {
        const std::size_t n = store_.size();
        const auto* x = store_.template data<field::position>();
        const auto* v = store_.template data<field::velocity>();
        const auto* r = store_.template data<field::radius>();
        const auto* mass = store_.template data<field::mass>();
        const auto* mat = store_.template data<field::material>();
        auto* f = store_.template data<field::force>();
        const real dt = real(*dt_);
        for (auto& w : list) {
            const auto pose = w.shape.template pose<real>();
            const vec3<real> wv = w.motion.v.template cast<real>();
            const vec3<real> ww = w.motion.w.template cast<real>();
            const vec3<real> wc = w.motion.centre(t).template cast<real>();
            const int nt = use_threads(n) ? max_threads() : 1;
            auto& fsum = wall_fsum_;
            auto& tsum = wall_tsum_;
            fsum.assign(std::size_t(nt), Eigen::Vector3d::Zero());
            tsum.assign(std::size_t(nt), Eigen::Vector3d::Zero());
            auto body = [&]() {
                const std::size_t tid = std::size_t(thread_id());
                Eigen::Vector3d fw = Eigen::Vector3d::Zero(), tw = Eigen::Vector3d::Zero();
                WETDEM_OMP(for schedule(static))
                for (std::size_t i = 0; i < n; ++i) {
                    const real dist = pose.distance(x[i]);
                    if (dist >= r[i]) {
                        if constexpr (has_history)
                            if (w.state[i].active != real(0)) w.state[i] = state_type{};
                        continue;
                    }
                    contact::pair_kinematics<real> kin;
                    kin.normal = pose.normal(x[i]);
                    kin.overlap = r[i] - dist;
                    kin.r_eff = r[i];
                    kin.m_eff = mass[i];
                    const vec3<real> cp = x[i] - dist * kin.normal;  // contact point on the surface
                    const vec3<real> vw = wv + cross(ww, vec3<real>(cp - wc));
                    kin.v_rel = v[i] - vw;
                    if constexpr (rotating) {
                        const auto* om = store_.template data<field::angular_velocity>();
                        kin.v_rel -= dist * cross(om[i], kin.normal);
                        kin.w_rel = om[i] - ww;
                    } else {
                        kin.w_rel.setZero();
                    }
                    state_type dummy{};
                    state_type& s = [&]() -> state_type& {
                        if constexpr (has_history) return w.state[i];
                        else return dummy;
                    }();
                    const auto pf = law::evaluate(kin, coeff(mat[i], w.material), s, dt, velocity_lag);
                    f[i] += pf.force;
                    const vec3<real> arm = cp - wc;
                    vec3<real> tw_i = -cross(arm, pf.force);
                    if constexpr (rotating) {
                        auto* tq = store_.template data<field::torque>();
                        tq[i] += pf.rolling - dist * cross(kin.normal, pf.tangential);
                        tw_i -= pf.rolling;
                    }
                    fw -= pf.force.template cast<double>();
                    tw += tw_i.template cast<double>();
                }
                fsum[tid] = fw;
                tsum[tid] = tw;
            };
            if (nt > 1) {
                WETDEM_OMP(parallel)
                body();
            } else {
                body();
            }
            w.force.setZero();
            w.torque.setZero();
            for (int k = 0; k < nt; ++k) {
                w.force += fsum[std::size_t(k)];
                w.torque += tsum[std::size_t(k)];
            }
        }
    }

    // ------------------------------------------------------------------ data
    store_type store_;
    std::vector<material_si> materials_;
    std::vector<std::string> names_;
    std::vector<std::optional<interaction>> interactions_;
    std::optional<interaction> default_interaction_;
    std::vector<coefficients_type> coeff_;
    std::vector<wall<geometry::plane_si>> planes_;
    std::vector<wall<geometry::cylinder_si>> cylinders_;
    std::vector<wall_ref> walls_;
    pair_list<state_type, has_history> pairs_;
    pair_topology fresh_;
    std::vector<Eigen::Vector3d> wall_fsum_, wall_tsum_;
    std::vector<detail::force_record<real, state_type>> records_;
    search_type search_{};
    Eigen::Vector3d gravity_{Eigen::Vector3d::Zero()};
    std::optional<double> dt_;
    time_step_check dt_check_ = time_step_check::enforce;
    double max_initial_overlap_ = 0.05;
    double time_ = 0;
    std::size_t steps_ = 0, rebuilds_ = 0;
    std::uint64_t next_id_ = 0;
    bool prepared_ = false;
};

}  // namespace wetdem
