// The scene: a type composed of policies (precision, contact law, integrator, neighbour search),
// its state plain SoA arrays, and one time step a short pipeline:
//   1 integrator advance, fused with the force reset and the Verlet displacement check
//   2 walls moved   3 neighbour and wall lists rebuilt if needed (with periodic spatial sorting)
//   4 pair and wall forces   5 integrator finish
#pragma once

#include <algorithm>
#include <atomic>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../config.hpp"
#include "../contact/model.hpp"
#include "../contact/wet.hpp"
#include "../geometry/mesh.hpp"
#include "../geometry/periodic.hpp"
#include "../geometry/planetary.hpp"
#include "../geometry/transform.hpp"
#include "../geometry/walls.hpp"
#include "../integrate/integrators.hpp"
#include "../io/checkpoint.hpp"
#include "../neighbour/verlet_list.hpp"
#include "../transfer/engine.hpp"
#include "../units/material.hpp"
#include "../units/vector.hpp"
#include "error.hpp"
#include "fields.hpp"
#include "contact_batch.hpp"
#include "suspension_batch.hpp"
#include "pair_list.hpp"
#include "parallel.hpp"
#include "particle.hpp"
#include "particle_store.hpp"
#include "policies.hpp"

namespace wetdem {

/// Whether set_time_step() enforces the stability limit.
enum class time_step_check { enforce, allow_unstable };

namespace detail {
template <bool Rotating>
using rotation_fields = std::conditional_t<Rotating, field::rotation, meta::type_list<>>;

inline std::string fmt_vec(const Eigen::Vector3d& v) {
    std::ostringstream s;
    s.precision(6);
    s << "(" << v[0] << ", " << v[1] << ", " << v[2] << ")";
    return s.str();
}
}  // namespace detail

template <class... Policies>
class alignas(64) scene {
    static_assert((detail::has_category<Policies> && ...),
                  "wetdem::scene: every policy must be a precision, contact law, integrator, "
                  "neighbour search or transfer policy (a type with a nested `category`)");
    static_assert(detail::count_category<precision_tag, Policies...> <= 1 &&
                      detail::count_category<contact_law_tag, Policies...> <= 1 &&
                      detail::count_category<integrator_tag, Policies...> <= 1 &&
                      detail::count_category<neighbour_search_tag, Policies...> <= 1 &&
                      detail::count_category<transfer_tag, Policies...> <= 1 &&
                      detail::count_category<wet_contact_tag, Policies...> <= 1 &&
                      detail::count_category<boundary_tag, Policies...> <= 1,
                  "wetdem::scene: at most one policy of each category");

public:
    using real = typename detail::find_policy<precision_tag, precision<double>, Policies...>::type::type;
    using law = typename detail::find_policy<contact_law_tag, contact::hertz_mindlin<>, Policies...>::type;
    using integrator = typename detail::find_policy<integrator_tag, integrate::velocity_verlet<>, Policies...>::type;
    using search_type = typename detail::find_policy<neighbour_search_tag, neighbour::verlet_list<>, Policies...>::type;
    using transfer_type = typename detail::find_policy<transfer_tag, transfer::none, Policies...>::type;
    using wet_contact_type = typename detail::find_policy<wet_contact_tag, wet_contact::none, Policies...>::type;
    using boundary_type = typename detail::find_policy<boundary_tag, boundary::open, Policies...>::type;

    static_assert(contact_law<law>, "wetdem::scene: the contact policy does not model wetdem::contact_law");
    static_assert(wetdem::integrator<integrator>, "wetdem::scene: the integrator policy does not model wetdem::integrator");
    static_assert(neighbour_search<search_type>, "wetdem::scene: the neighbour policy does not model wetdem::neighbour_search");
    static_assert(transfer_policy<transfer_type>, "wetdem::scene: the transfer policy does not model wetdem::transfer_policy");

    /// Rotational DOF exist only when the integrator keeps them and the law couples to them.
    static constexpr bool rotating = integrator::rotating && law::needs_rotation;
    static constexpr bool has_history = law::has_history;
    /// How far (in steps) the integrator's velocity trails the force evaluation.
    static constexpr real velocity_lag = real(integrator::velocity_lag);

    /// A wet scene (a transfer policy other than transfer::none) stores the moisture columns.
    static constexpr bool wet = transfer_type::active;
    static constexpr std::size_t constituents = transfer_type::constituents;
    /// Liquid bridges between moist particles (and to walls): a wet contact policy.
    static constexpr bool bridges = wet_contact_type::bridges;
    /// The Bingham law between suspension particles (eq. 4): a wet contact policy.
    static constexpr bool suspensions = wet_contact_type::suspension;
    /// Viscous (lubrication) forces on bridged pairs: a wet contact policy.
    static constexpr bool lubricated = wet_contact_type::lubrication;
    /// A periodic box with Lees-Edwards shear (boundary::lees_edwards): pair entries carry their
    /// partner's image. Open scenes compile none of it.
    static constexpr bool periodic = boundary_type::periodic;
    static_assert(!periodic || !search_type::every_step,
                  "wetdem::scene: a periodic box needs a Verlet list (its images are found at the builds)");
    static_assert(!wet_contact_type::active || wet,
                  "wetdem::scene: moisture-dependent contacts need a transfer policy (the moisture state)");

    /// Wet scenes with Verlet lists keep each particle's radius at the last build: the list stays
    /// valid while every particle's displacement plus growth is below half the skin.
    static constexpr bool tracks_growth = wet && !search_type::every_step;
    using fields = meta::unite<field::core, detail::rotation_fields<rotating>, typename search_type::fields,
                               typename transfer_type::fields,
                               std::conditional_t<tracks_growth, meta::type_list<field::reference_radius>, meta::type_list<>>>;
    using store_type = particle_store<real, fields>;
    /// The lanes of the suspension pairs (suspension_batch.hpp).
    using suspension_batch_type = detail::suspension_batch<rotating>;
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

    /// Room for n particles in every column: adding up to n then moves no column. A large scene
    /// built particle by particle otherwise grows each column by doubling, and the outgrown
    /// buffers stay with the allocator (peak memory).
    void reserve(std::size_t n) { store_.reserve(n); }

    /// Adds a particle and returns its id (stable; the index of a particle changes when the
    /// scene sorts particles spatially, see index_of()).
    std::uint64_t add_particle(const particle& p) {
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
        if constexpr (wet) wet_.init_particle(store_, i, r, 0.0, {}, p.material.value);
        prepared_ = false;
        return col<field::id>()[i];
    }

    // ------------------------------------------------------------------ liquid (wet scenes)
    /// The liquid constituents, types and classification rule.
    void set_liquids(const liquid::model<constituents>& m) requires wet { wet_.set_liquids(m); prepared_ = false; }
    /// Scene-wide transfer parameters (s0, adhesion volume, exchange rates, quantum...).
    void set_transfer(const transfer::parameters& p) requires wet {
        if (store_.size() > 0) throw state_error("set_transfer(): call it before adding particles (the quantum fixes their liquid)");
        wet_.set_parameters(p);
        prepared_ = false;
    }
    /// How a material takes up liquid (permeability, capacity curve, real grain radius).
    void set_absorption(material_id m, const liquid::absorption& a) requires wet {
        check_material(m);
        wet_.set_absorption(m.value, a);
        prepared_ = false;
    }
    /// Particles of material `solid` that turn suspension (a fine grain at its capacity) take the
    /// contact properties of material `paste` (e.g. a low friction: the liquid carries the shear,
    /// eq. 4) and the liquid type `paste_type` for their Bingham contacts, until they dry below
    /// suspension again. Mass is unchanged: the two materials must have the same density; `paste`
    /// takes up liquid as `solid` does. Applied after every transfer pass.
    void set_suspension_material(material_id solid, material_id paste, std::size_t paste_type) requires wet {
        check_material(solid);
        check_material(paste);
        if (solid.value == paste.value) throw invalid_parameter("suspension material", paste.value, "a material other than the solid's");
        if (materials_[solid.value].density != materials_[paste.value].density)
            throw invalid_parameter("density of suspension material " + names_[paste.value], materials_[paste.value].density,
                                    "the density of " + names_[solid.value] + " (" +
                                        std::to_string(materials_[solid.value].density) + " kg/m^3): mass is kept");
        for (const auto& m : suspension_materials_)
            if (m.solid == solid.value || m.paste == solid.value || m.solid == paste.value || m.paste == paste.value)
                throw invalid_parameter("suspension material", paste.value, "each material in one pair at most");
        suspension_materials_.push_back({solid.value, paste.value, paste_type});
        prepared_ = false;
    }
    /// Contact angle, force and rupture law and liquid share of the liquid bridges.
    void set_bridges(const wet_contact::parameters& p) requires bridges { bridge_ = wet_contact::parameters_si::from(p); }
    /// Regularisation and layer floor of the suspension contacts (eq. 4).
    void set_suspension(const wet_contact::suspension_parameters& p) requires suspensions {
        suspension_m_ = check::positive("regularisation", units::si_value(p.regularisation));
        suspension_h_min_ = check::positive("min_layer", units::si_value(p.min_layer));
        if (!(p.max_contacts >= 1)) throw invalid_parameter("max_contacts", p.max_contacts, "[1, inf)");
        suspension_contacts_ = p.max_contacts;
        if (p.films != wet_contact::film_contact::elastic && p.films != wet_contact::film_contact::layer)
            throw invalid_parameter("films (film_contact)", double(int(p.films)), "elastic (0) or layer (1)");
        core_contacts_ = p.films == wet_contact::film_contact::layer;
        prepared_ = false;
    }
    /// Suspension contacts (Bingham) at the last force evaluation.
    std::size_t suspension_contact_count() const requires suspensions { return suspension_pairs_; }
    /// Liquid bridges in place at the last force evaluation (pairs and walls).
    std::size_t bridge_count() const requires bridges {
        std::size_t c = 0;
        for (auto b : pairs_.bridged) c += b;
        for (const auto& w : planes_) for (auto b : w.list.bridged) c += b;
        for (const auto& w : cylinders_) for (auto b : w.list.bridged) c += b;
        for (const auto& w : meshes_) c += w.bridged.size();
        return c;
    }
    /// Liquid held in the liquid bridges (m^3): each bridge takes its volume from the films of
    /// the particles it joins when it forms and gives it back when it ruptures. It stays in
    /// those particles' `liquid_volume` (and mass), but transfer cannot move it.
    double liquid_in_bridges() const requires bridges {
        double v = 0;
        for (double h : held_) v += h;
        return v;
    }
    /// The liquid particle i has lent to its bridges (m^3).
    double liquid_in_bridges(std::size_t i) const requires bridges { return i < held_.size() ? held_[i] : 0.0; }

    /// Injected droplets far from everything join the lists without a rebuild (the default);
    /// `true` rebuilds the lists on every insertion instead (the same physics, another
    /// summation order).
    void set_rebuild_on_insertion(bool always) requires wet { rebuild_on_insertion_ = always; }
    /// Transfer every n steps (with n dt as its time step); 1 by default.
    void set_transfer_interval(std::size_t n) requires wet { wet_.set_interval(n); }

    /// A solid particle that carries liquid from the start (a moist or suspension particle).
    std::uint64_t add_particle(const particle& p, const transfer::initial_liquid<constituents>& w) requires wet {
        const auto f = liquid::checked_fractions(w.composition, "initial liquid composition");
        const double grain = check::non_negative("grain_radius", units::si_value(w.grain_radius));
        const auto q = wet_.to_quanta(w.volume.si(), f, "initial liquid volume");
        const std::uint64_t id = add_particle(p);
        const std::size_t i = store_.size() - 1;
        wet_.init_particle(store_, i, double(col<field::radius>()[i]), grain, q, p.material.value);
        return id;
    }
    /// A liquid particle (water added as a particle): no core; its mass is its liquid's.
    std::uint64_t add_liquid_particle(const transfer::liquid_particle<constituents>& p) requires wet {
        check_material(p.material);
        const double r = check::positive("radius", units::si_value(p.radius));
        for (int d = 0; d < 3; ++d) {
            check::finite("position", p.position.si()[d]);
            check::finite("velocity", p.velocity.si()[d]);
        }
        const auto f = liquid::checked_fractions(p.composition, "liquid particle composition");
        const auto q = wet_.to_quanta(4.0 / 3.0 * 3.14159265358979323846 * r * r * r, f, "liquid particle volume");
        const std::size_t i = append_liquid(p.position.si(), p.velocity.si(), p.material.value, q);
        prepared_ = false;
        return col<field::id>()[i];
    }
    /// Water addition: droplets at a flow rate in a region over a time interval.
    void add_injector(const transfer::injector<constituents>& in) requires wet {
        wet_.add_injector(in, materials_.size());
        prepared_ = false;
    }

    /// Total liquid per constituent (m^3), summed from the exact integer store.
    std::array<double, constituents> liquid_totals() const requires wet {
        std::array<double, constituents> out{};
        const auto t = liquid_quanta_totals();
        for (std::size_t c = 0; c < constituents; ++c) out[c] = double(t[c]) * wet_.quantum();
        return out;
    }
    /// The same in quanta: equals liquid_added() exactly at every step (conservation).
    std::array<std::int64_t, constituents> liquid_quanta_totals() const requires wet {
        std::array<std::int64_t, constituents> t{};
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (std::size_t c = 0; c < constituents; ++c) t[c] += col<field::liquid<constituents>>()[i][c];
        return t;
    }
    /// Liquid quanta ever put into the scene (initial liquid, liquid particles, injectors).
    const std::array<std::int64_t, constituents>& liquid_added() const requires wet { return wet_.added(); }
    /// Volume of one liquid quantum (m^3).
    double liquid_quantum() const requires wet { return wet_.quantum(); }
    /// The moisture state of the particle at index i.
    liquid::state moisture_state(std::size_t i) const requires wet {
        return liquid::state(col<field::moisture_state>()[i]);
    }
    /// The liquid machinery (parameters, types) of a wet scene.
    const auto& liquid_engine() const requires wet { return wet_; }

    wall_id add_wall(const geometry::plane& shape, material_id m, const geometry::rigid_motion& motion = {},
                     std::string name = {}) {
        check_material(m);
        planes_.push_back({geometry::plane_si::from(shape), geometry::motion_si::from(motion), m.value});
        const wall_id id = register_wall(kind::plane, planes_.size() - 1, std::move(name));
        planes_.back().name = walls_.back().name;
        return id;
    }
    wall_id add_wall(const geometry::cylinder& shape, material_id m, const geometry::rigid_motion& motion = {},
                     std::string name = {}) {
        check_material(m);
        cylinders_.push_back({geometry::cylinder_si::from(shape), geometry::motion_si::from(motion), m.value});
        const wall_id id = register_wall(kind::cylinder, cylinders_.size() - 1, std::move(name));
        cylinders_.back().name = walls_.back().name;
        return id;
    }

    /// An analytic wall over which the suspension's liquid slips freely: it keeps its dry
    /// (normal, friction) contact with suspension particles but no Bingham layer of eq. (4) (the
    /// default: the layer sticks to every wall, meshes included). For the end plates of a
    /// rheometer. Planes and cylinders only.
    void set_liquid_slip(wall_id w, bool slip = true) requires suspensions {
        const auto& ref = walls_.at(w.value);
        if (ref.k == kind::plane) planes_[ref.index].liquid_slip = slip;
        else if (ref.k == kind::cylinder) cylinders_[ref.index].liquid_slip = slip;
        else throw invalid_parameter("set_liquid_slip: wall " + ref.name, double(w.value),
                                     "a plane or cylinder (a mesh's layer cannot slip)");
    }

    /// A triangle-mesh wall (geometry/mesh.hpp) in its pose at t = now, moving rigidly. Face,
    /// edge and vertex contacts count once each; each keeps its own tangential history.
    wall_id add_wall(geometry::triangle_mesh mesh, material_id m, const geometry::rigid_motion& motion = {},
                     std::string name = {}) {
        check_material(m);
        mesh_wall e{std::move(mesh), geometry::motion_si::from(motion), m.value};
        e.motion.t0 = time_;
        meshes_.push_back(std::move(e));
        const wall_id id = register_wall(kind::mesh, meshes_.size() - 1, std::move(name));
        meshes_.back().name = walls_.back().name;
        return id;
    }

    /// Drives a mesh wall as a planetary tool (spin about its own axis while the axis orbits the
    /// bowl), from its current pose on.
    void set_wall_motion(wall_id w, const geometry::planetary_motion& motion) {
        const auto& ref = walls_.at(w.value);
        if (ref.k != kind::mesh) throw state_error("planetary motion: wall '" + ref.name + "' is not a mesh wall");
        auto& e = meshes_[ref.index];
        e.base = e.pose(time_);
        auto m = motion;
        m.start = time_ * units::seconds;
        e.planet = geometry::planetary_si::from(m);
        e.motion = geometry::motion_si{};
        e.motion.t0 = time_;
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
        else if (ref.k == kind::cylinder) apply(cylinders_[ref.index]);
        else {
            auto& e = meshes_[ref.index];
            e.base = e.pose(time_);
            e.planet.reset();
            e.motion = geometry::motion_si::from(motion);
            e.motion.t0 = time_;
        }
    }

    void set_gravity(const units::acceleration_vector& g) {
        for (int d = 0; d < 3; ++d) check::finite("gravity", g.si()[d]);
        gravity_ = g.si();
    }

    /// The periodic box [lo, hi) with Lees-Edwards shear at `shear_rate` (flow along x, gradient
    /// along y: the images above slide at +shear_rate L_y in x). Particles outside are brought in
    /// at the next list build. Each edge must hold three interaction cutoffs (checked at the builds).
    void set_lees_edwards(const units::length_vector& lo, const units::length_vector& hi, units::shear_rate rate,
                          units::length offset = units::length::from_value(0.0))
        requires periodic
    {
        for (int d = 0; d < 3; ++d) {
            const char* what = d == 0 ? "periodic box lo.x" : d == 1 ? "periodic box lo.y" : "periodic box lo.z";
            check::finite(what, lo.si()[d]);
            const double L = hi.si()[d] - lo.si()[d];
            if (!(L > 0))
                throw invalid_parameter(d == 0 ? "periodic box length x" : d == 1 ? "periodic box length y" : "periodic box length z",
                                        L, "(0, inf) m: hi must exceed lo");
        }
        const double g = check::finite("shear_rate", rate.si());
        box_.lo = lo.si();
        box_.size = hi.si() - lo.si();
        box_.shear_rate = g;
        box_.offset = check::finite("periodic box offset", units::si_value(offset));
        box_set_ = true;
        update_images();
        force_rebuild_ = true;
    }
    /// Changes the shear rate of the box (the offset reached so far is kept).
    void set_shear_rate(units::shear_rate rate) requires periodic {
        box_.shear_rate = check::finite("shear_rate", rate.si());
        update_images();
        force_rebuild_ = true;  // the streaming displacement since the build assumes one rate
    }
    /// Scales the box and every position in it affinely about the box's lower corner by `factor`
    /// (a compression below 1), with the velocities left as they are; the lists are rebuilt at
    /// the next step.
    void scale_box(double factor) requires periodic {
        check::positive("scale_box factor", factor);
        check::finite("scale_box factor", factor);
        auto& x = col<field::position>();
        for (std::size_t i = 0; i < store_.size(); ++i) {
            const Eigen::Vector3d p = box_.lo + factor * (x[i].template cast<double>().eigen() - box_.lo);
            x[i] = vec3<real>(real(p[0]), real(p[1]), real(p[2]));
        }
        box_.size *= factor;
        box_.offset *= factor;
        update_images();
        force_rebuild_ = true;
    }
    const periodic_box& box() const noexcept requires periodic { return box_; }
    /// Volume of the periodic box (m^3).
    double box_volume() const noexcept requires periodic { return box_.size.prod(); }
    /// Contact part of the Cauchy stress of the box at the last force evaluation (tension
    /// positive): sigma_ab = -(1/V) sum over pairs of d_a f_b, d = x_i - x_j (the partner's image),
    /// f the force on i: normal and tangential contact forces, bridges and the suspension law (Pa).
    /// sigma(1, 0) is the shear stress sigma_yx of the Lees-Edwards flow.
    Eigen::Matrix3d contact_stress() const requires periodic { return -virial_ / box_volume(); }
    /// The part of contact_stress() the liquid carries: bridges, their lubrication and the
    /// suspension law (the bridge pass); the rest is the contact law's (Pa).
    Eigen::Matrix3d wet_contact_stress() const requires periodic { return -virial_wet_ / box_volume(); }
    /// Kinetic part: -(1/V) sum m v'_a v'_b with v' the velocity less the streaming one (Pa).
    Eigen::Matrix3d kinetic_stress() const requires periodic {
        Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
        const auto& x = col<field::position>();
        const auto& v = col<field::velocity>();
        const auto& m = col<field::mass>();
        for (std::size_t i = 0; i < store_.size(); ++i) {
            Eigen::Vector3d p = v[i].template cast<double>().eigen();
            p[0] -= box_.streaming_velocity(double(x[i][1]));
            k -= double(m[i]) * p * p.transpose();
        }
        return k / box_volume();
    }

    /// Sets the time step; above the stability limit it is an error unless explicitly allowed.
    void set_time_step(units::time dt, time_step_check c = time_step_check::enforce) {
        dt_ = check::positive("time_step", units::si_value(dt));
        dt_check_ = c;
        prepared_ = false;
    }

    /// How the threaded contact and bridge passes split the particles (thread_balance: fixed,
    /// the default, or measured).
    void set_thread_balance(thread_balance b) noexcept { balance_ = b; }
    thread_balance get_thread_balance() const noexcept { return balance_; }
    /// Each thread's share of the rows' work estimate in the threaded passes since the last list
    /// build (sum 1; equal shares under thread_balance::fixed; one entry of 1 without threads).
    const std::vector<double>& thread_shares() const noexcept { return shares_; }

    /// Reorder particles along the neighbour grid every `rebuilds` list builds (0: never).
    void set_sort_interval(std::size_t rebuilds) { sort_interval_ = rebuilds; }

    /// Largest overlap at start, as a fraction of the smaller radius, before it is an error.
    void set_max_initial_overlap(double ratio) {
        max_initial_overlap_ = check::non_negative("max_initial_overlap", ratio);
    }

    search_type& neighbour_search() noexcept { return search_; }

    /// Stability limit of the explicit step for the particles and walls in the scene.
    units::time critical_time_step() {
        compile_coefficients();
        prepare_liquid();
        return units::time::from_value(compute_critical_step().first);
    }

    // ------------------------------------------------------------------ running
    /// One time step; on return every column is at the new time.
    void step() { step_impl(true); }

    /// n time steps (the integrator's closing half kick is merged into the next step's opening
    /// one where it can be: the same trajectory, one pass over the particles less per step).
    void run(std::size_t steps) {
        if (steps > 0 && fusable()) run_fused(steps);
        else
            for (std::size_t s = 0; s < steps; ++s) step_impl(s + 1 == steps || !integrator::deferrable_finish);
        check_finite_state();
    }

    /// Wall-clock seconds spent in each part of the steps since the scene was made (or since
    /// reset_phase_seconds()): integration, neighbour search (list builds and mesh candidate
    /// refreshes, including the removal and insertion rebuilds of the transfer pass: those are
    /// counted in transfer), pair and analytic-wall contacts, mesh-wall contacts, liquid bridges
    /// and suspension contacts, liquid transfer. Where run() goes on threads in fused passes
    /// (a dry scene without meshes: fused_steps), each step's advance runs inside the contact
    /// pass and counts as contacts; integrate then holds the first advance and the last half kick.
    struct phase_times {
        double integrate = 0, neighbours = 0, contacts = 0, meshes = 0, bridges = 0, transfer = 0;
        /// The threaded pair and wall passes: each pass adds its slowest thread's working time
        /// (rows, shares and walls, a fused pass's advance; not the waits) to contact_busy_max
        /// and the threads' mean to contact_busy_mean. Their ratio is the passes' balance (1: no
        /// thread waited).
        double contact_busy_max = 0, contact_busy_mean = 0;
        double total() const { return integrate + neighbours + contacts + meshes + bridges + transfer; }
        /// contact_busy_mean / contact_busy_max, 1 where no pass ran on threads.
        double contact_balance() const { return contact_busy_max > 0 ? contact_busy_mean / contact_busy_max : 1.0; }
    };
    const phase_times& phase_seconds() const noexcept { return phase_; }
    /// Why the neighbour lists were rebuilt: a particle's displacement (plus growth) reached half
    /// the skin, an analytic wall moved that far, liquid particles were inserted or removed (and
    /// how often droplets were inserted with no rebuild: far from everything).
    struct rebuild_count {
        std::size_t particles = 0, walls = 0, liquid_particles = 0;
        std::size_t liquid_particles_in_place = 0;  ///< insertions that needed no rebuild (not counted in rebuilds())
    };
    const rebuild_count& rebuild_causes() const noexcept { return rebuild_causes_; }
    void reset_phase_seconds() noexcept { phase_ = {}; }

    /// Validates the whole set-up and computes the initial forces; step() calls it when needed.
    void prepare() {
        if (!dt_) throw state_error("no time step set: call set_time_step() first");
        compile_coefficients();
        prepare_liquid();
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
        auto* f = store_.template data<field::force>();
        const auto* m = store_.template data<field::mass>();
        for (std::size_t i = 0; i < store_.size(); ++i) f[i] = m[i] * gravity_.cast<real>();
        if constexpr (rotating)
            for (auto& t : col<field::torque>()) t.setZero();
        contact_forces(time_);
        if constexpr (bridges) bridge_forces();
    }

    // ------------------------------------------------------------------ checkpoint
    // io/checkpoint.hpp writes and reads these. checkpoint_state() lists everything one step
    // carries to the next: a member added to the scene that a step reads from the previous one
    // belongs there too, or a resumed run is no longer bit-identical.

    /// The set-up a checkpoint must have been written by: (what, value) pairs compared in order.
    std::vector<std::pair<std::string, std::string>> checkpoint_fingerprint() const {
        std::vector<std::pair<std::string, std::string>> f;
        auto add = [&](std::string what, std::string value) { f.emplace_back(std::move(what), std::move(value)); };
        add("real type bytes", std::to_string(sizeof(real)));
        add("index bytes", std::to_string(sizeof(std::size_t)));
        add("contact law", io::detail::type_name<law>());
        add("integrator", io::detail::type_name<integrator>());
        add("neighbour search", io::detail::type_name<search_type>());
        add("transfer policy", io::detail::type_name<transfer_type>());
        add("wet-contact policy", io::detail::type_name<wet_contact_type>());
        std::string cols;
        store_.for_each_column([&](auto tag, const auto& c) {
            cols += std::string(cols.empty() ? "" : " ") + decltype(tag)::name + ":" +
                    std::to_string(sizeof(typename std::remove_cvref_t<decltype(c)>::value_type));
        });
        add("particle columns", cols);
        add("contact history bytes", std::to_string(sizeof(state_type)));
        add("mesh contact bytes", std::to_string(sizeof(mesh_contact_state)));
        add("materials", std::to_string(materials_.size()));
        for (std::size_t m = 0; m < materials_.size(); ++m) add("material " + std::to_string(m), "'" + names_[m] + "'");
        add("walls", std::to_string(walls_.size()));
        for (std::size_t w = 0; w < walls_.size(); ++w) {
            const auto& ref = walls_[w];
            std::string v = std::string(ref.k == kind::plane ? "plane" : ref.k == kind::cylinder ? "cylinder" : "mesh") +
                            " '" + ref.name + "'";
            if (ref.k == kind::mesh) {
                const auto& mesh = meshes_[ref.index].mesh;
                const auto vs = mesh.vertices();
                const auto ts = mesh.triangles();
                const auto h = io::detail::fnv1a(ts.data(), ts.size_bytes(), io::detail::fnv1a(vs.data(), vs.size_bytes()));
                std::ostringstream s;
                s << " of " << mesh.triangle_count() << " triangles, geometry hash " << std::hex << h;
                v += s.str();
            }
            if ((ref.k == kind::plane && planes_[ref.index].liquid_slip) ||
                (ref.k == kind::cylinder && cylinders_[ref.index].liquid_slip))
                v += ", liquid slips";
            add("wall " + std::to_string(w), v);
        }
        if constexpr (wet) {
            add("liquid constituents", std::to_string(constituents));
            add("liquid types", std::to_string(wet_.types().size()));
            add("injectors", std::to_string(wet_.injector_count()));
        }
        return f;
    }

    /// Writes the dynamic state (between run() calls) to a checkpoint_writer.
    template <class Archive>
    void save_state(Archive& ar) const {
        ar(search_.skin());
        checkpoint_state(*this, ar);
    }

    /// Replaces the dynamic state by a checkpoint_reader's. The scene is first prepared as the
    /// first step of the run that wrote it was (set-up checked, tables compiled); then every
    /// column, list, history, wall pose and motion, the transfer ledger and injectors, the time
    /// and the counters are read. The skin comes from the checkpoint (an explicit other skin is
    /// an error). Left in an unspecified state if the data turn out corrupt.
    template <class Archive>
    void load_state(Archive& ar) {
        double skin = 0;
        ar(skin);
        if constexpr (requires { search_.has_skin(); search_.set_skin(units::length{}); }) {
            if (skin > 0 && search_.has_skin() && search_.skin() != skin)  // 0: the saved scene had none yet
                throw invalid_parameter("skin", search_.skin(),
                                        "{" + std::to_string(skin) + "} m: the skin of the run that wrote the checkpoint");
            prepare();
            if (skin > 0) search_.set_skin(units::length::from_value(skin));
        } else {
            prepare();
        }
        checkpoint_state(*this, ar);
        const std::size_t n = store_.size();
        store_.for_each_column([&](auto tag, const auto& c) {
            if (c.size() != n)
                ar.corrupt(std::string("column ") + decltype(tag)::name + " holds " + std::to_string(c.size()) + " of " +
                           std::to_string(n) + " particles");
        });
        if (!prepared_) return;  // the next step prepares (and lists) afresh
        const auto m = pairs_.topo.partner.size();
        bool ok = pairs_.topo.row.size() == n + 1 && pairs_.closed.size() == m && pairs_.gap.size() == m &&
                  (!has_history || pairs_.state.size() == m) &&
                  (!bridges || (pairs_.bridged.size() == m && pairs_.bridge_volume.size() == m)) &&
                  pairs_.topo.row.back() == m;
        for (std::size_t k = 0; ok && k < m; ++k) ok = pairs_.topo.partner[k] < n;
        auto list_ok = [&](const auto& l) {
            const auto c = l.particle.size();
            bool good = l.closed.size() == c && (!has_history || l.state.size() == c) &&
                        (!bridges || (l.bridged.size() == c && l.bridge_volume.size() == c));
            for (auto i : l.particle) good = good && i < n;
            return good;
        };
        for (const auto& w : planes_) ok = ok && list_ok(w.list);
        for (const auto& w : cylinders_) ok = ok && list_ok(w.list);
        for (const auto& w : meshes_) {
            for (auto i : w.candidates) ok = ok && i < n;
            ok = ok && w.tri_begin.size() == w.candidates.size() + 1 && w.tri_begin.back() == w.tris.size();
            for (auto t : w.tris) ok = ok && t < w.mesh.triangles().size();
            ok = ok && (!bridges || w.bridge_volume.size() == w.bridged.size());
        }
        if constexpr (bridges) ok = ok && held_.size() <= n;
        if (!ok) ar.corrupt("the pair or wall lists do not match the " + std::to_string(n) + " particles");
    }

private:
    using clock = std::chrono::steady_clock;

    void step_impl(bool finish) {
        if (!prepared_) prepare();
        auto tick = clock::now();
        const real dt = real(*dt_);
        const bool deferred = finish_deferred_;
        const real moved2 = with_advance_hook([&](const auto& hook) { return integrator::advance(store_, dt, hook, deferred); });
        after_advance(moved2, tick);
        contact_forces(time_);
        lap(tick, phase_.contacts);
        phase_.contacts -= mesh_seconds_;  // the mesh pass ran inside, timed on its own
        phase_.meshes += mesh_seconds_;
        if constexpr (bridges) {
            bridge_forces();
            lap(tick, phase_.bridges);
        }
        if constexpr (wet) {
            if (wet_.growing()) {
                // receivers' spheres follow their thickening films (transfer::parameters::film_growth_speed)
                const double g = wet_.grow_films(store_, double(dt));
                if constexpr (!tracks_growth) growth_ += g;
            }
            if (wet_.wants_pass(steps_)) {
                transfer_pass();
            }
            lap(tick, phase_.transfer);
        }
        finish_deferred_ = !finish;
        if (finish) integrator::finish(store_, dt);
        lap(tick, phase_.integrate);
    }

    /// Adds the time since `tick` to `phase` and moves `tick` to now.
    static void lap(clock::time_point& tick, double& phase) {
        const auto now = clock::now();
        phase += std::chrono::duration<double>(now - tick).count();
        tick = now;
    }

    /// go(hook) with the hook the advance runs on each particle right after it moved: its force
    /// reset to gravity (and its torque to zero), and the bound of its gaps' closing since the
    /// last build, squared (its displacement, plus its radius growth where radii grow; in a
    /// periodic box less the streaming displacement). Returns what go returns.
    template <class Go>
    real with_advance_hook(Go&& go) {
        auto* f = store_.template data<field::force>();
        [[maybe_unused]] vec3<real>* tq = nullptr;
        if constexpr (rotating) tq = store_.template data<field::torque>();
        const auto* m = store_.template data<field::mass>();
        const vec3<real> g = gravity_.cast<real>();
        // in a periodic box the displacement less the streaming one since the build,
        // gammadot (y0 - y_c) tau e_x: the bound on a gap's closing adds gammadot D tau (after_advance)
        [[maybe_unused]] real stream = 0, yc = 0;
        if constexpr (periodic) {
            stream = real(box_.shear_rate * (time_ + *dt_ - build_time_));
            yc = real(box_.lo[1] + 0.5 * box_.size[1]);
        }
        [[maybe_unused]] auto peculiar = [=](const vec3<real>& xi, const vec3<real>& x0i) {
            vec3<real> d = xi - x0i;
            if constexpr (periodic) d[0] -= stream * (x0i[1] - yc);
            return d;
        };
        if constexpr (tracks_growth) {
            // displacement plus radius growth since the last build, the bound of a gap's closing
            const auto* x = store_.template data<field::position>();
            const auto* x0 = store_.template data<field::reference_position>();
            const auto* r = store_.template data<field::radius>();
            const auto* r0 = store_.template data<field::reference_radius>();
            return go([=](std::size_t i) {
                f[i] = m[i] * g;
                if constexpr (rotating) tq[i].setZero();
                const real d = peculiar(x[i], x0[i]).norm() + std::max(real(0), r[i] - r0[i]);
                return d * d;
            });
        } else if constexpr (store_type::template has<field::reference_position>) {
            const auto* x = store_.template data<field::position>();
            const auto* x0 = store_.template data<field::reference_position>();
            return go([=](std::size_t i) {
                f[i] = m[i] * g;
                if constexpr (rotating) tq[i].setZero();
                return peculiar(x[i], x0[i]).squaredNorm();
            });
        } else {
            go([=](std::size_t i) {
                f[i] = m[i] * g;
                if constexpr (rotating) tq[i].setZero();
                return real(0);
            });
            return real(0);
        }
    }

    /// What follows the advance of a step: the clock, the box's slide, the walls' motion, the
    /// bound of the gaps' closing and, where it needs one, a rebuild of the lists (moved2: the
    /// advance's largest value of its hook, with_advance_hook).
    void after_advance(real moved2, clock::time_point& tick) {
        if (advance_clock(moved2, tick)) {
            check_finite_state();
            rebuild_neighbours();
        } else if (!meshes_.empty()) {
            refresh_mesh_lists();
        }
        lap(tick, phase_.neighbours);
    }

    /// The part of after_advance that runs on one thread with no pass of its own (inside
    /// fused_steps' region too): the clock, the box's slide, the walls' motion and the bound of
    /// the gaps' closing; returns whether the lists must be rebuilt.
    bool advance_clock(real moved2, clock::time_point& tick) {
        time_ += *dt_;
        ++steps_;
        if constexpr (periodic) {
            box_.offset += box_.sliding_speed() * *dt_;
            // two particles' streaming displacements since the build differ by gammadot dy tau,
            // |dy| < D for every pair that can meet (a pair further apart in y stays apart)
            stream_closing_ = std::abs(box_.shear_rate) * stream_reach_ * (time_ - build_time_);
            update_images();
        }
        lap(tick, phase_.integrate);
        move_walls(time_);
        // a pair can have closed since the last build only if its gap then was below twice the
        // largest displacement since (float rounding of the gaps covered by the margin)
        // (in a periodic box plus the streaming motion's relative displacement)
        double streaming = 0;
        if constexpr (periodic) streaming = stream_closing_;
        reach_ = std::max(reach_, 2 * (std::sqrt(double(moved2)) + growth_) + streaming + 1e-4 * search_.skin());
        return needs_rebuild(moved2);
    }

    /// Whether run() can use fused_steps: a dry scene of planes and cylinders only (nothing else
    /// adds forces after the contact pass), on threads, with an integrator whose closing half
    /// kick the next advance absorbs and that advances a part of the particles (advance_part).
    bool fusable() const {
        if constexpr (bridges || wet || periodic || search_type::every_step || !integrator::deferrable_finish) {
            return false;
        } else if constexpr (!requires(store_type& s, real (*h)(std::size_t)) {
                                 integrator::advance_part(s, real(0), h, true, std::size_t(0), std::size_t(0));
                             }) {
            return false;
        } else {
            return meshes_.empty() && use_threads(store_.size()) && max_threads() > 1;
        }
    }

    /// run() on threads (fusable()): the first advance as step() makes it, then the steps in
    /// fused passes that compute the contact forces and, but in the last step, advance each
    /// thread's own particles at once, one parallel region for all the steps between two list
    /// builds (fused_steps). The same arithmetic as step() by step.
    void run_fused(std::size_t steps) {
        if (!prepared_) prepare();
        auto tick = clock::now();
        const real dt = real(*dt_);
        const bool deferred = finish_deferred_;
        const real moved2 = with_advance_hook([&](const auto& hook) { return integrator::advance(store_, dt, hook, deferred); });
        after_advance(moved2, tick);
        for (std::size_t s = 0; s < steps;) {
            s += fused_steps(s, steps, tick);
            if (s < steps) {  // the lists must be rebuilt (fused_steps moved the clock)
                check_finite_state();
                rebuild_neighbours();
                lap(tick, phase_.neighbours);
            }
        }
        finish_deferred_ = false;
        integrator::finish(store_, dt);
        lap(tick, phase_.integrate);
    }

    /// The state one step hands to the next, in a fixed order; Self is const when writing.
    /// Set-up (materials, interactions, wall shapes, meshes, liquids, parameters, time step) is
    /// not here: the loading scene is built with it. The history slot of an open list entry is
    /// never read and is not written, so that equal states give equal files.
    template <class Self, class Archive>
    static void checkpoint_state(Self& s, Archive& ar) {
        // a member added to these structs must be added below too (then update the mirrors)
        struct mesh_contact_mirror {
            std::uint64_t id;
            std::uint32_t feature;
            state_type state;
        };
        struct mesh_wall_mirror {
            geometry::triangle_mesh mesh;
            geometry::motion_si motion;
            std::uint16_t material;
            geometry::rigid_transform base;
            std::vector<std::uint32_t> candidates;
            std::vector<std::uint32_t> tri_begin, tris;
            geometry::rigid_transform built;
            std::vector<mesh_contact_state> history, next;
            std::vector<std::uint64_t> bridged;
            std::vector<double> bridge_volume;
            std::vector<mesh_bridge> bridged_next;
            std::string name;
            Eigen::Vector3d force, torque;
            std::optional<geometry::planetary_si> planet;
            double power;
        };
        struct plane_wall_mirror {
            geometry::plane_si shape;
            geometry::motion_si motion;
            std::uint16_t material;
            wall_list<state_type, has_history, bridges> list;
            geometry::plane_si built;
            std::string name;
            Eigen::Vector3d force, torque;
            bool liquid_slip;  // set-up (set_liquid_slip), not state: the loading scene has it
        };
        static_assert(sizeof(mesh_contact_state) == sizeof(mesh_contact_mirror) &&
                          sizeof(wall<geometry::plane_si>) == sizeof(plane_wall_mirror) &&
                          sizeof(mesh_wall) == sizeof(mesh_wall_mirror),
                      "scene: a wall or mesh-contact struct changed; add its new member to checkpoint_state()");
        ar(s.time_, s.steps_, s.rebuilds_, s.next_id_, s.prepared_, s.finish_deferred_);
        ar(s.reach_, s.growth_, s.box_lo_, s.box_hi_, s.mesh_reach_, s.rebuild_causes_, s.list_range_);
        if constexpr (Archive::loading) s.forget_active_entries();  // made again from the loaded list
        ar(s.bridge_count_, s.coordination_, s.suspension_pairs_, s.held_);
        // every column, raw
        std::uint64_t n = s.store_.size();
        ar(n);
        if constexpr (Archive::loading) s.store_.resize(std::size_t(n));
        s.store_.for_each_column([&](auto, auto& c) { ar(c); });
        // the histories of the closed entries only (read with `closed` first; open ones read back
        // as a default state)
        auto history = [&](auto& state, const auto& closed) {
            std::uint64_t m = state.size();
            ar(m);
            if constexpr (Archive::loading) {
                if (m != 0 && m != closed.size()) ar.corrupt("a history list does not match its contact list");
                state.assign(std::size_t(m), state_type{});
            }
            for (std::size_t k = 0; k < state.size(); ++k)
                if (closed[k]) ar(state[k]);
        };
        ar(s.pairs_.topo.row, s.pairs_.topo.partner, s.pairs_.closed, s.pairs_.bridged, s.pairs_.bridge_volume, s.pairs_.gap);
        history(s.pairs_.state, s.pairs_.closed);
        if constexpr (periodic) {
            // the box (set-up, but scale_box changes it), its offset and the images of the list
            ar(s.box_.lo, s.box_.size, s.box_.shear_rate, s.box_.offset, s.box_set_, s.force_rebuild_, s.build_time_,
               s.stream_reach_, s.stream_closing_,
               s.pairs_.topo.image, s.virial_, s.virial_wet_);
            if constexpr (Archive::loading) s.update_images();
        }
        // walls: pose (reference and current: set_wall_motion rebases), motion, candidates, the
        // pose at the last build, the last force and torque
        auto motion = [&](auto& m) { ar(m.v, m.w, m.c0, m.t0); };
        auto shape = [&](auto& sh) {
            if constexpr (requires { sh.n0; }) ar(sh.p0, sh.n0, sh.p, sh.n);
            else ar(sh.c0, sh.a0, sh.c, sh.a);
        };
        auto analytic = [&](auto& list) {
            for (auto& w : list) {
                shape(w.shape);
                shape(w.built);
                motion(w.motion);
                ar(w.list.particle, w.list.closed, w.list.bridged, w.list.bridge_volume, w.force, w.torque);
                history(w.list.state, w.list.closed);
            }
        };
        analytic(s.planes_);
        analytic(s.cylinders_);
        for (auto& w : s.meshes_) {
            motion(w.motion);
            ar(w.base.rotation, w.base.translation, w.built.rotation, w.built.translation);
            bool planet = w.planet.has_value();
            ar(planet);
            if constexpr (Archive::loading) {
                if (planet) w.planet.emplace();
                else w.planet.reset();
            }
            if (planet) ar(w.planet->o, w.planet->a, w.planet->p0, w.planet->w_orbit, w.planet->w_arm, w.planet->t0);
            ar(w.candidates, w.tri_begin, w.tris, w.bridged, w.bridge_volume, w.force, w.torque, w.power);  // (bridged_next, next: scratch)
            std::uint64_t nh = w.history.size();  // member by member: no padding bytes in the file
            ar(nh);
            if constexpr (Archive::loading) w.history.resize(std::size_t(nh));
            for (auto& h : w.history) ar(h.id, h.feature, h.state);
        }
        if constexpr (wet) std::remove_cvref_t<decltype(s.wet_)>::checkpoint_state(s.wet_, ar);
    }

public:

    // ------------------------------------------------------------------ observers
    double time() const noexcept { return time_; }
    std::size_t steps() const noexcept { return steps_; }
    double time_step() const noexcept { return dt_.value_or(0.0); }
    std::size_t size() const noexcept { return store_.size(); }
    std::size_t wall_count() const noexcept { return walls_.size(); }
    std::size_t rebuilds() const noexcept { return rebuilds_; }

    store_type& particles() noexcept { return store_; }
    const store_type& particles() const noexcept { return store_; }
    const pair_list<state_type, has_history, bridges>& pairs() const noexcept { return pairs_; }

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
        for (std::size_t i = 0; i < store_.size(); ++i) e -= double(m[i]) * gravity_.dot(x[i].template cast<double>().eigen());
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
                const double d = pair_separation(i, j, k).template cast<double>().norm();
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
        const auto& r = col<field::radius>();
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (auto k = pairs_.topo.row[i]; k < pairs_.topo.row[i + 1]; ++k) {
                const auto j = pairs_.topo.partner[k];
                const real s = r[i] + r[j];
                if (pair_separation(i, j, k).squaredNorm() < s * s) ++c;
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
        if (walls_.at(w.value).k == kind::mesh) return units::power::from_value(meshes_[walls_[w.value].index].power);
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
    enum class kind { plane, cylinder, mesh };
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
        wall_list<state_type, has_history, bridges> list{};  ///< candidates near the wall at the last build
        Shape built{};                              ///< pose at the last build
        std::string name{};
        Eigen::Vector3d force{Eigen::Vector3d::Zero()}, torque{Eigen::Vector3d::Zero()};
        bool liquid_slip = false;  ///< no Bingham layer sticks to it (set_liquid_slip)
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
        if (ref.k == kind::mesh) {
            const auto& e = meshes_[ref.index];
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
        for (const auto& w : meshes_)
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
        auto note = [&](std::size_t k, double ri, double mi) {
            if (rmin[k] == 0 || ri < rmin[k]) rmin[k] = ri;
            if (mmin[k] == 0 || mi < mmin[k]) mmin[k] = mi;
        };
        for (std::size_t i = 0; i < store_.size(); ++i) {
            double ri = double(r[i]), mi = double(m[i]);
            if constexpr (wet)
                if (col<field::core_radius>()[i] <= 0) {
                    // a liquid particle shrinks to dissolve_fraction of its volume before removal
                    const double f = wet_.parameters_in_si().dissolve_fraction;
                    ri *= std::cbrt(f);
                    mi *= f;
                }
            note(mat[i], ri, mi);
        }
        if constexpr (wet)
            for (const auto& [k, ri, mi] : wet_.injector_droplets()) {
                const double f = wet_.parameters_in_si().dissolve_fraction;
                note(k, ri * std::cbrt(f), mi * f);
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
            for (const auto& w : meshes_) consider(a, w.material, true);
        }
        if constexpr (lubricated) {
            // lubrication damping at the gap floor: c_n = 6 pi eta R*^2 / (ratio R*) on the lightest,
            // largest moist particles (R* = r/2 for equal spheres), dt < 2 m*/c per contact (12)
            double ml = 0, rl = 0, eta = 0;
            for (const auto& t : wet_.types()) eta = std::max(eta, t.viscosity);
            const auto& L = col<field::liquid_volume>();
            const auto& core = col<field::core_radius>();
            for (std::size_t i = 0; i < store_.size(); ++i) {
                if (!(L[i] > 0) || !(core[i] > 0)) continue;
                ml = ml == 0 ? double(m[i]) : std::min(ml, double(m[i]));
                rl = std::max(rl, double(r[i]));
            }
            if (ml > 0 && eta > 0) {
                const double rs = 0.5 * rl;
                const double c = 6 * std::numbers::pi * eta * rs * rs / (bridge_.min_gap_ratio * rs);
                const double dt = 2 * 0.5 * ml / (12 * c);
                if (dt < best) {
                    best = dt;
                    what = "lubrication of the liquid bridges (min_gap_ratio " + std::to_string(bridge_.min_gap_ratio) + ")";
                }
            }
        }
        if constexpr (suspensions) {
            // the viscous Bingham contacts of the suspension particles present (eq. 4): the
            // stiffest law, the lightest particle, the largest radius, the thinnest solid share
            double ms = 0, rs = 0, phi = 1;
            const auto& core = col<field::core_radius>();
            const auto& st = col<field::moisture_state>();
            for (std::size_t i = 0; i < store_.size(); ++i) {
                if (st[i] != std::uint8_t(liquid::state::suspension)) continue;
                ms = ms == 0 ? double(m[i]) : std::min(ms, double(m[i]));
                rs = std::max(rs, double(r[i]));
                phi = std::min(phi, std::pow(double(core[i]) / double(r[i]), 3));
            }
            if (ms > 0 && !bingham_table_.empty()) {
                const auto stiffest = *std::max_element(bingham_table_.begin(), bingham_table_.end(), [](const auto& a, const auto& b) {
                    return a.max_tangent_viscosity() < b.max_tangent_viscosity();
                });
                double me = 0.5 * ms;
                if constexpr (rotating) me = contact::suspension::tangential_effective_mass(me);
                const double dt = contact::suspension::critical_time_step(
                    stiffest, suspension_h_min_, {me, rs, std::max(phi, 1e-6), 1.0, suspension_contacts_, 0.0});
                if (dt < best) {
                    best = dt;
                    what = "Bingham suspension contacts (eq. 4, h_min " + std::to_string(suspension_h_min_) + " m)";
                }
            }
        }
        return {best, what};
    }

    /// Throws state_error naming the first particle whose position, velocity or angular
    /// velocity is not finite. On the threads each reads its own part (part_begin, the ranges
    /// of the contact pass): one thread reading every particle left the others' lines shared in
    /// its cache, and their first advance after each build waited for each line's invalidation
    /// (settle10k, two threads: thread 1's first pass after a build 340 against 186 us).
    void check_finite_state() const {
        const auto& x = col<field::position>();
        const auto& v = col<field::velocity>();
        const auto& ids = col<field::id>();
        const std::size_t n = store_.size();
        auto finite = [&](std::size_t i) {
            bool ok = all_finite(x[i]) & all_finite(v[i]);
            if constexpr (rotating) ok &= all_finite(col<field::angular_velocity>()[i]);
            return ok;
        };
        auto all_in = [&](std::size_t lo, std::size_t hi) {
            bool ok = true;
            for (std::size_t i = lo; i < hi; ++i) ok &= finite(i);
            return ok;
        };
        bool ok = true;
        if (use_threads(n)) {
            const std::size_t nt = std::size_t(max_threads());
            std::vector<thread_slot<bool>> part(nt);
            std::size_t used = 1;
            parallel_region([&](std::size_t t, std::size_t k) {
                if (t == 0) used = k;
                part[t].value = all_in(part_begin(n, t, k), part_begin(n, t + 1, k));
            });
            for (std::size_t t = 0; t < used; ++t) ok &= part[t].value;
        } else {
            ok = all_in(0, n);
        }
        if (ok) return;
        for (std::size_t i = 0; i < n; ++i) {
            if (!finite(i)) {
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
        const auto& r = col<field::radius>();
        const auto& ids = col<field::id>();
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (auto k = pairs_.topo.row[i]; k < pairs_.topo.row[i + 1]; ++k) {
                const auto j = pairs_.topo.partner[k];
                const double ov = double(r[i] + r[j]) - pair_separation(i, j, k).template cast<double>().norm();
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

    /// x_i - x_j of list entry k (the partner's image in a periodic box).
    vec3<real> pair_separation(std::size_t i, std::size_t j, std::size_t k) const {
        const auto& x = col<field::position>();
        vec3<real> d = x[i] - x[j];
        if constexpr (periodic) d -= image_shift_[pairs_.topo.image[k]];
        else (void)k;
        return d;
    }

    /// The shifts of the 27 images at the present offset (each step: the offset slides).
    void update_images() requires periodic {
        for (int c = 0; c < 27; ++c) {
            const Eigen::Vector3d a = box_.shift(c), b = box_.velocity_shift(c);
            image_shift_[std::size_t(c)] = vec3<real>(real(a[0]), real(a[1]), real(a[2]));
            image_velocity_[std::size_t(c)] = vec3<real>(real(b[0]), real(b[1]), real(b[2]));
        }
    }

    /// Brings every particle back into the periodic box (and the offset into [-L_x/2, L_x/2]:
    /// then every nearest image is within one box in x, periodic_box::nearest).
    void wrap_into_box() requires periodic {
        box_.offset -= std::round(box_.offset / box_.size[0]) * box_.size[0];
        auto* x = store_.template data<field::position>();
        auto* v = store_.template data<field::velocity>();
        for (std::size_t i = 0; i < store_.size(); ++i) box_.wrap(x[i], v[i]);
        update_images();
    }

    void move_walls(double t) {
        for (auto& w : planes_) w.shape.move_to(w.motion, t);
        for (auto& w : cylinders_) w.shape.move_to(w.motion, t);
    }

    /// The lists stay valid while every particle moved less than half the skin and no wall's
    /// surface moved more than half the skin since the last build (NaN forces a rebuild).
    bool needs_rebuild(real moved2) {
        if constexpr (search_type::every_step) {
            (void)moved2;
            return true;
        } else {
            // radii that grew (liquid uptake) close gaps as displacements do; in a periodic box
            // the streaming motion's relative displacement of two particles on top
            double half = 0.5 * search_.skin() - growth_;
            if constexpr (periodic) {
                if (force_rebuild_) return ++rebuild_causes_.particles, true;
                half -= 0.5 * stream_closing_;
            }
            if (!(half > 0) || !(double(moved2) <= half * half)) return ++rebuild_causes_.particles, true;
            for (const auto& w : planes_)
                if (w.shape.shift_bound(w.built, box_lo_, box_hi_) > half) return ++rebuild_causes_.walls, true;
            for (const auto& w : cylinders_)
                if (w.shape.shift_bound(w.built, box_lo_, box_hi_) > half) return ++rebuild_causes_.walls, true;
            return false;  // a mesh that moved rebuilds only its own candidates (refresh_mesh_lists)
        }
    }

    void rebuild_neighbours() {
        if constexpr (periodic) {
            if (!box_set_) throw state_error("a periodic scene needs its box: call set_lees_edwards() first");
            wrap_into_box();
        }
        // (on threads once more at the second build, the first whose old list can place the
        // particles next to the threads' splits: order_for_threads)
        if (sort_interval_ > 0 && (rebuilds_ % sort_interval_ == 0 || (rebuilds_ == 1 && use_threads(store_.size()))))
            sort_spatially();
        list_range_ = interaction_range();
        if constexpr (periodic) {
            periodic_search_.build(store_.template data<field::position>(), store_.template data<field::radius>(),
                                   store_.size(), list_range_ + search_.skin(), box_, fresh_);
            stream_reach_ = periodic_search_.cutoff();
            stream_closing_ = 0;
            build_time_ = time_;
            force_rebuild_ = false;
        } else {
            search_.build(store_, list_range_, fresh_);
        }
        order_rows_by_gap(fresh_);
        // a contact that opened in this very step is open now: the pair pass need not visit it
        // (its gap may exceed the active entries' bound), so its flag is cleared lest it resume
        // an old history
        const float* gap = pairs_.gap.data();
        pairs_.adopt(fresh_, [gap](std::uint32_t b) { return !(gap[b] > float(law::interaction_range)); });
        reach_ = 0;
        growth_ = 0;
        forget_active_entries();
        after_build();
        build_mesh_lists();
        weigh_rows();
        if constexpr (bridges) recount_bridge_liquid();  // bridges dropped with their pairs, a new order
        ++rebuilds_;
    }

    /// The rows' work estimate for the threads' split (first_row_of), from the fresh lists: an
    /// entry costs 1 (its test), one touching at the build 4 more (gather, law, scatter), a
    /// plane or cylinder candidate 5. A settling bed's lower rows hold most of the contacts and
    /// the floor; split by entries alone, their thread finished last (2 threads on settle10k).
    void weigh_rows() {
        const std::size_t n = store_.size();
        update_thread_shares();
        // without threads, or without an estimate at the build: split by entries (first_row_of)
        if (!use_threads(n) || row_work_.size() != n) {
            row_cost_.clear();
            return publish_split();
        }
        row_cost_.resize(n + 1);  // every element is written below (no zeroing on one thread)
        row_cost_[0] = 0;
        std::uint64_t* cost = row_cost_.data();
        const std::uint64_t* work = row_work_.data();
        const std::size_t nt = std::size_t(max_threads());
        if (range_costs_.size() < nt) range_costs_.resize(nt);
        // each thread its part's rows and wall candidates and their running sum, then (after a
        // barrier) the sums of the parts below: no thread reads the lines another wrote but
        // the parts' sums (a serial sum read all of them: 54 us of a settle10k build)
        parallel_region([&](std::size_t t, std::size_t k) {
            const std::size_t lo = part_begin(n, t, k), hi = part_begin(n, t + 1, k);
            std::copy(work + lo, work + hi, cost + lo + 1);
            add_candidate_costs(row_cost_, [](std::uint32_t p) { return std::size_t(p); }, lo, hi);
            for (std::size_t i = lo + 1; i < hi; ++i) cost[i + 1] += cost[i];
            range_costs_[t].value = hi > lo ? cost[hi] : 0;
            team_barrier();
            std::uint64_t below = 0;
            for (std::size_t u = 0; u < t; ++u) below += range_costs_[u].value;
            for (std::size_t i = lo + 1; i <= hi; ++i) cost[i] += below;
        });
        publish_split();
    }

    /// The work estimate of weigh_rows (and order_for_threads): each list entry, each entry
    /// touching at the build in addition, each plane or cylinder candidate.
    static constexpr std::uint64_t entry_cost = 1, touching_cost = 4, candidate_cost = 5;
    /// Each particle, where the pass also advances it (fused_steps: about 3 ns a particle against
    /// 1.6 ns a unit of the rows on settle10k).
    std::uint64_t particle_cost() const { return fusable() ? 2 : 0; }
    /// cost[at(p) + 1] += candidate_cost for every plane and cylinder candidate p in [lo, hi)
    /// (the lists are in index order).
    template <class At>
    void add_candidate_costs(std::vector<std::uint64_t>& cost, At at, std::size_t lo = 0,
                             std::size_t hi = std::numeric_limits<std::size_t>::max()) const {
        auto add = [&](const auto& walls) {
            for (const auto& w : walls) {
                const auto& p = w.list.particle;
                for (auto q = std::lower_bound(p.begin(), p.end(), std::uint32_t(lo)); q != p.end() && *q < hi; ++q)
                    cost[at(*q) + 1] += candidate_cost;
            }
        };
        add(planes_);
        add(cylinders_);
    }

    /// The threads' shares for the lists just built (weigh_rows, before it replaces the
    /// estimate of the last build): under thread_balance::measured thread t's share moves
    /// halfway to r_t / sum_u r_u, r_t = (its range's work estimate) / (its working seconds in
    /// the contact passes since that build), at least a tenth of an equal share; equal shares
    /// otherwise, and when the thread count changed. (weigh_rows then publishes the ranges for
    /// the particle loops: publish_split.)
    void update_thread_shares() {
        const std::size_t n = store_.size();
        const std::size_t k = use_threads(n) ? std::size_t(std::max(1, max_threads())) : 1;
        const bool measured = balance_ == thread_balance::measured && k > 1;
        const bool keep = measured && shares_.size() == k;
        if (keep && busy_sum_.size() == k && row_cost_.size() == n + 1) {
            std::vector<double> rate(k);
            double total = 0;
            for (std::size_t t = 0; t < k; ++t) {
                const double work = double(row_cost_[first_row_of(t + 1, k, n)] - row_cost_[first_row_of(t, k, n)]);
                rate[t] = busy_sum_[t] > 0 ? work / busy_sum_[t] : 0.0;
                total += rate[t];
            }
            if (total > 0 && std::isfinite(total)) {
                double sum = 0;
                for (std::size_t t = 0; t < k; ++t) {
                    shares_[t] = std::max(0.1 / double(k), 0.5 * shares_[t] + 0.5 * rate[t] / total);
                    sum += shares_[t];
                }
                for (auto& x : shares_) x /= sum;
            }
        } else if (!keep) {
            shares_.assign(k, 1.0 / double(k));
        }
        busy_sum_.assign(k, 0.0);
    }

    /// The ranges the threaded passes own (first_row_of) for the particle loops too (the
    /// advance, the next list build: set_loop_split), so that the core that works on a
    /// particle's rows in the contact pass also writes its lines in those loops.
    void publish_split() {
        const std::size_t n = store_.size();
        if (!use_threads(n)) return clear_loop_shares();
        const std::size_t k = std::size_t(max_threads());
        std::vector<std::size_t> first(k + 1);
        for (std::size_t t = 0; t <= k; ++t) first[t] = first_row_of(t, k, n);
        set_loop_split(n, first);
    }

    /// Sorts each row of a fresh topology by the pairs' surface gap (the search gives them in an
    /// order of its own; ties keep it) and records the gaps in pairs_.gap. On threads it also
    /// gives each row its work estimate in row_work_ (weigh_rows): its entries, those touching
    /// now, the particle (counted here branch-free; a loop to the first open entry of each
    /// gap-ordered row mispredicted once a row: 45 us of a settle10k build on each thread).
    void order_rows_by_gap(pair_topology& t) {
        const auto& x = col<field::position>();
        const auto& r = col<field::radius>();
        gap_scratch_.resize(t.size());
        float* gap = gap_scratch_.data();
        [[maybe_unused]] std::uint8_t* img = t.image.data();
        const bool weigh = use_threads(store_.size());
        row_work_.resize(weigh ? t.rows() : 0);
        std::uint64_t* work = row_work_.data();
        const std::uint64_t own = particle_cost();
        parallel_for(t.rows(), [&](std::size_t i) {  // rows are independent
            const auto b = t.row[i], e = t.row[i + 1];
            std::uint64_t touching = 0;
            for (auto k = b; k < e; ++k) {
                const auto j = t.partner[k];
                vec3<real> d = x[i] - x[j];
                if constexpr (periodic) d -= image_shift_[img[k]];
                gap[k] = float(double(d.norm()) - double(r[i] + r[j]));
                touching += std::uint64_t(gap[k] <= 0.0f);
            }
            if (weigh) work[i] = own + (e - b) * entry_cost + touching * touching_cost;
            for (auto u = b + 1; u < e; ++u)
                for (auto w = u; w > b && gap[w - 1] > gap[w]; --w) {
                    std::swap(gap[w - 1], gap[w]);
                    std::swap(t.partner[w - 1], t.partner[w]);
                    if constexpr (periodic) std::swap(img[w - 1], img[w]);
                }
        });
        pairs_.gap.swap(gap_scratch_);
    }

    /// A thread's share of after_build(): its particles' bounding box and candidates of each
    /// plane, then each cylinder.
    struct build_slot {
        Eigen::Vector3d lo, hi;
        std::vector<std::vector<std::uint32_t>> walls;
    };

    /// After a list build, one pass over the particles (on the threads, each its range; the
    /// same result on any number): the reference positions (and radii) of the displacement
    /// bound, the particles' bounding box (for the wall-shift bounds) and the candidates of
    /// the planes and cylinders, joined in index order. A serial pass here read every line the
    /// other threads' advance had written: on two threads it took 240 us of a settle10k build.
    void after_build() {
        const std::size_t n = store_.size();
        const std::size_t nw = planes_.size() + cylinders_.size();
        const std::size_t nt = use_threads(n) ? std::size_t(max_threads()) : 1;
        if (build_slots_.size() < nt) build_slots_.resize(nt);
        const real reach = real(search_.skin() + interaction_range());
        auto pass = [&](std::size_t t, std::size_t k) {
            const std::size_t lo = part_begin(n, t, k), hi = part_begin(n, t + 1, k);
            auto& slot = build_slots_[t].value;
            const auto* x = store_.template data<field::position>();
            const auto* r = store_.template data<field::radius>();
            if constexpr (!search_type::every_step) std::copy(x + lo, x + hi, store_.template data<field::reference_position>() + lo);
            if constexpr (tracks_growth) std::copy(r + lo, r + hi, store_.template data<field::reference_radius>() + lo);
            slot.lo.setConstant(std::numeric_limits<double>::max());
            slot.hi.setConstant(std::numeric_limits<double>::lowest());
            for (std::size_t i = lo; i < hi; ++i) {
                slot.lo = slot.lo.cwiseMin(x[i].template cast<double>().eigen());
                slot.hi = slot.hi.cwiseMax(x[i].template cast<double>().eigen());
            }
            slot.walls.resize(nw);
            std::size_t q = 0;
            auto candidates = [&](const auto& list) {
                for (const auto& w : list) {
                    const auto pose = w.shape.template pose<real>();
                    auto& c = slot.walls[q++];
                    c.clear();
                    for (std::size_t i = lo; i < hi; ++i)
                        if (pose.distance(x[i]) < r[i] + reach) c.push_back(std::uint32_t(i));
                }
            };
            candidates(planes_);
            candidates(cylinders_);
        };
        std::size_t used = 1;  // the pass's thread count (1 inside another pass)
        if (nt == 1) {
            pass(0, 1);
        } else {
            parallel_region([&](std::size_t t, std::size_t k) {
                if (t == 0) used = k;
                pass(t, k);
            });
        }
        box_lo_.setConstant(std::numeric_limits<double>::max());
        box_hi_.setConstant(std::numeric_limits<double>::lowest());
        for (std::size_t t = 0; t < used; ++t) {
            box_lo_ = box_lo_.cwiseMin(build_slots_[t].value.lo);
            box_hi_ = box_hi_.cwiseMax(build_slots_[t].value.hi);
        }
        std::size_t q = 0;
        auto adopt = [&](auto& list) {
            for (auto& w : list) {
                fresh_walls_.clear();
                for (std::size_t t = 0; t < used; ++t) {
                    const auto& c = build_slots_[t].value.walls[q];
                    fresh_walls_.insert(fresh_walls_.end(), c.begin(), c.end());
                }
                ++q;
                w.list.adopt(fresh_walls_);
                w.built = w.shape;
            }
        };
        adopt(planes_);
        adopt(cylinders_);
    }

    /// A particle's curve code and index (curve_order)
    using sort_key = std::pair<std::uint64_t, std::uint32_t>;

    /// Reorders the particles along a Z-order curve of cells about one diameter wide, so that
    /// neighbours in space are neighbours in memory; histories follow (pair_list::remap).
    void sort_spatially() {
        const std::size_t n = store_.size();
        if (n < 2) return;
        std::vector<std::uint32_t> order(n), where(n);
        curve_order(order, where);
        order_for_threads(order, where);
        store_.gather(order);
        pairs_.remap(where, n);
        for (auto& w : planes_) w.list.remap(where);
        for (auto& w : cylinders_) w.list.remap(where);
    }

    /// The Z-order of the particles: order[q] is the particle at place q, where[i] the place of
    /// particle i. Keys (curve code, index) are unique, so the order is the one a serial sort
    /// gives. On k threads each computes its part's keys and sends them to k buckets of about
    /// n / k keys (split at a sample's quantiles); thread u then sorts bucket u into its place.
    /// (The serial keys and sort read every line the other thread's advance had written.)
    void curve_order(std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& where) {
        const std::size_t n = store_.size();
        const auto* x = store_.template data<field::position>();
        const auto* r = store_.template data<field::radius>();
        const std::size_t nt = use_threads(n) ? std::size_t(max_threads()) : 1;
        if (sort_slots_.size() < nt) sort_slots_.resize(nt);
        sorted_keys_.resize(n);
        auto* out = sorted_keys_.data();
        auto spread = [](std::uint64_t v) {  // 21 bits -> every third bit
            v &= 0x1fffff;
            v = (v | v << 32) & 0x1f00000000ffffULL;
            v = (v | v << 16) & 0x1f0000ff0000ffULL;
            v = (v | v << 8) & 0x100f00f00f00f00fULL;
            v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
            v = (v | v << 2) & 0x1249249249249249ULL;
            return v;
        };
        auto pass = [&](std::size_t t, std::size_t k) {
            const std::size_t lo = part_begin(n, t, k), hi = part_begin(n, t + 1, k);
            auto& mine = sort_slots_[t].value;
            mine.lo.setConstant(std::numeric_limits<double>::max());
            mine.rmax = 0;
            for (std::size_t i = lo; i < hi; ++i) {
                mine.lo = mine.lo.cwiseMin(x[i].template cast<double>().eigen());
                mine.rmax = std::max(mine.rmax, double(r[i]));
            }
            team_barrier();
            Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
            double rmax = 0;
            for (std::size_t u = 0; u < k; ++u) {
                low = low.cwiseMin(sort_slots_[u].value.lo);
                rmax = std::max(rmax, sort_slots_[u].value.rmax);
            }
            const double inv_h = 1.0 / (2 * rmax + search_.skin() + law::interaction_range);
            auto& keys = mine.keys;
            keys.resize(hi - lo);
            mine.bits = 0;
            for (std::size_t i = lo; i < hi; ++i) {
                std::uint64_t c[3];
                for (int d = 0; d < 3; ++d) c[d] = std::uint64_t(std::max(0.0, (double(x[i][d]) - low[d]) * inv_h));
                keys[i - lo] = {spread(c[0]) | spread(c[1]) << 1 | spread(c[2]) << 2, std::uint32_t(i)};
                mine.bits |= keys[i - lo].first;
            }
            mine.sample.clear();
            for (std::size_t i = (lo + sort_sample - 1) / sort_sample * sort_sample; i < hi; i += sort_sample)
                mine.sample.push_back(keys[i - lo]);
            team_barrier();
            // bucket u: keys in [first[u], first[u + 1]), split at the quantiles of a sample
            // (every sort_sample-th particle's key: the same on any split); each thread sends
            // its keys to the buckets, then sorts its own
            std::vector<sort_key> sample, first(k + 1, sort_key{0, 0});
            std::uint64_t bits = 0;  // every bit a code sets
            for (std::size_t u = 0; u < k; ++u) {
                sample.insert(sample.end(), sort_slots_[u].value.sample.begin(), sort_slots_[u].value.sample.end());
                bits |= sort_slots_[u].value.bits;
            }
            std::sort(sample.begin(), sample.end());
            for (std::size_t u = 1; u < k; ++u) first[u] = sample[u * sample.size() / k];
            first[k] = {std::numeric_limits<std::uint64_t>::max(), 0};
            mine.to.resize(k);
            for (auto& v : mine.to) v.clear();
            for (const auto& e : keys)
                mine.to[std::size_t(std::upper_bound(first.begin() + 1, first.end(), e) - first.begin()) - 1].push_back(e);
            team_barrier();
            std::size_t at = 0;
            for (std::size_t u = 0; u < k; ++u)
                for (std::size_t v = 0; v < t; ++v) at += sort_slots_[u].value.to[v].size();
            const std::size_t q0 = at;
            // in ascending index (the threads' parts are), so a stable sort by code is the
            // sort by key
            for (std::size_t u = 0; u < k; ++u)
                for (const auto& e : sort_slots_[u].value.to[t]) out[at++] = e;
            radix_sort_codes(out + q0, at - q0, unsigned(std::bit_width(bits)), mine.scratch);
            for (std::size_t q = q0; q < at; ++q) {
                order[q] = out[q].second;
                where[out[q].second] = std::uint32_t(q);
            }
        };
        if (nt == 1) pass(0, 1);
        else parallel_region(pass);
    }

    /// Sorts a[0, m) by code, stably: least significant digit first, 11 bits a pass over the
    /// `bits` the codes use (two passes on settle10k, where std::sort took 300 us of a
    /// one-thread sort and this takes about 100).
    static void radix_sort_codes(sort_key* a, std::size_t m, unsigned bits, std::vector<sort_key>& scratch) {
        constexpr unsigned digit = 11;
        constexpr std::uint64_t mask = (std::uint64_t(1) << digit) - 1;
        scratch.resize(m);
        sort_key *src = a, *dst = scratch.data();
        std::array<std::uint32_t, std::size_t(1) << digit> count;
        for (unsigned shift = 0; shift < bits; shift += digit) {
            count.fill(0);
            for (std::size_t i = 0; i < m; ++i) ++count[(src[i].first >> shift) & mask];
            std::uint32_t sum = 0;
            for (auto& c : count) sum += std::exchange(c, sum);
            for (std::size_t i = 0; i < m; ++i) dst[count[(src[i].first >> shift) & mask]++] = src[i];
            std::swap(src, dst);
        }
        if (src != a) std::copy(src, src + m, a);
    }

    /// On k > 1 threads, within each thread's expected range of the new order, the particles
    /// that have a list partner in another range come next to the split (layer by layer, graph
    /// distance 1 to `thread_layers`), the rest keep the curve's order: the lines the threads
    /// share are then few and contiguous instead of one line for nearly every such particle.
    void order_for_threads(std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& where) {
        const std::size_t n = order.size();
        const std::size_t k = use_threads(n) ? std::size_t(std::max(1, max_threads())) : 1;
        if (k < 2 || pairs_.topo.rows() != n || pairs_.gap.size() != pairs_.topo.partner.size()) return;
        const auto& row = pairs_.topo.row;
        const auto& partner = pairs_.topo.partner;
        const auto& gap = pairs_.gap;
        // weigh_rows' estimate in the new order (an entry in the row of its lower index), split
        // as first_row_of splits it
        std::vector<std::uint64_t> cost(n + 1, particle_cost());
        cost[0] = 0;
        // the entries in the new indices (lower first), for the passes below
        auto& pairs = oft_pairs_;
        pairs.resize(partner.size());
        for (std::size_t i = 0; i < n; ++i)
            for (auto e = row[i]; e < row[i + 1]; ++e) {
                const auto a = where[i], b = where[partner[e]];
                pairs[e] = {std::min(a, b), std::max(a, b)};
                cost[pairs[e].first + 1] += entry_cost + (gap[e] <= 0 ? touching_cost : 0);
            }
        add_candidate_costs(cost, [&](std::uint32_t p) { return std::size_t(where[p]); });
        for (std::size_t i = 0; i < n; ++i) cost[i + 1] += cost[i];
        std::vector<std::uint32_t> part(n);
        std::vector<std::size_t> first(k + 1, 0);
        for (std::size_t t = 0, lo = 0; t < k; ++t) {
            const std::size_t hi = std::max(lo, share_bound(cost, t + 1, k, n));
            for (std::size_t p = lo; p < hi; ++p) part[p] = std::uint32_t(t);
            first[t + 1] = lo = hi;
        }
        // the build after the sort splits its particle loops (and the gather) at these ranges
        set_loop_split(n, first);
        constexpr std::uint8_t layers = thread_layers;
        std::vector<std::uint8_t> d_lo(n, 0), d_hi(n, 0);  // graph distance to a lower / higher range
        // on the threads, over the entries: every write in a layer's pass sets a distance still
        // 0 to the same value, so the distances do not depend on the split (relaxed atomic
        // bytes, as two threads may set one)
        auto set = [](std::uint8_t& v, std::uint8_t to) { std::atomic_ref<std::uint8_t>(v).store(to, std::memory_order_relaxed); };
        auto get = [](std::uint8_t& v) { return std::atomic_ref<std::uint8_t>(v).load(std::memory_order_relaxed); };
        parallel_region([&](std::size_t t, std::size_t kk) {
            const std::size_t m = pairs.size(), e0 = m * t / kk, e1 = m * (t + 1) / kk;
            for (std::size_t e = e0; e < e1; ++e) {
                const auto [a, b] = pairs[e];  // a < b: part[a] <= part[b]
                if (part[a] == part[b]) continue;
                set(d_hi[a], 1);
                set(d_lo[b], 1);
            }
            for (std::uint8_t d = 1; d < layers; ++d) {
                team_barrier();
                for (std::size_t e = e0; e < e1; ++e) {
                    const auto [a, b] = pairs[e];
                    if (part[a] != part[b]) continue;
                    for (auto* dist : {&d_lo, &d_hi}) {
                        auto& v = *dist;
                        const auto va = get(v[a]), vb = get(v[b]);
                        if (va == d && vb == 0) set(v[b], std::uint8_t(d + 1));
                        else if (vb == d && va == 0) set(v[a], std::uint8_t(d + 1));
                    }
                }
            }
        });
        // buckets per range: layers at the lower split (1 first), the rest, layers at the upper (1 last)
        const std::size_t per = 2 * std::size_t(layers) + 1;
        auto bucket = [&](std::size_t p) {
            const std::size_t base = part[p] * per;
            if (d_lo[p] && (!d_hi[p] || d_lo[p] <= d_hi[p])) return base + d_lo[p] - 1;
            if (d_hi[p]) return base + per - d_hi[p];
            return base + layers;
        };
        std::vector<std::uint32_t> start(k * per + 1, 0);
        for (std::size_t p = 0; p < n; ++p) ++start[bucket(p) + 1];
        for (std::size_t b = 0; b + 1 < start.size(); ++b) start[b + 1] += start[b];
        std::vector<std::uint32_t> next(n);
        for (std::size_t p = 0; p < n; ++p) next[start[bucket(p)]++] = order[p];
        order.swap(next);
        for (std::size_t q = 0; q < n; ++q) where[order[q]] = std::uint32_t(q);
    }

    /// Capacities, derived moisture columns and the suspension laws (wet scenes).
    void prepare_liquid() {
        if constexpr (wet) {
            std::vector<double> rho;
            for (const auto& m : materials_) rho.push_back(m.density);
            wet_.prepare(store_, rho);
        }
        if constexpr (suspensions) compile_suspension();
        if constexpr (wet) {
            for (const auto& m : suspension_materials_) {
                if (m.type >= wet_.types().size())
                    throw invalid_parameter("suspension material's liquid type", double(m.type),
                                            "[0, " + std::to_string(wet_.types().size()) + ")");
                wet_.copy_absorption(m.solid, m.paste);
            }
            apply_suspension_materials();
        }
    }
    /// Swaps solid and paste materials by the moisture state (set_suspension_material).
    void apply_suspension_materials() requires wet {
        if (suspension_materials_.empty()) return;
        auto* mat = store_.template data<field::material>();
        auto* type = store_.template data<field::liquid_type>();
        const auto* st = store_.template data<field::moisture_state>();
        for (std::size_t i = 0; i < store_.size(); ++i) {
            const bool susp = st[i] == std::uint8_t(liquid::state::suspension);
            for (const auto& m : suspension_materials_) {
                if (susp && (mat[i] == m.solid || mat[i] == m.paste)) {
                    mat[i] = m.paste;
                    type[i] = std::uint8_t(m.type);
                } else if (!susp && mat[i] == m.paste) {
                    mat[i] = m.solid;
                }
            }
        }
    }
    struct suspension_material {
        std::uint16_t solid, paste;
        std::size_t type;
    };
    std::vector<suspension_material> suspension_materials_;

    // ------------------------------------------------------------------ liquid bridges
    /// Surface gap within which pairs are listed: the law's range, and in scenes with liquid
    /// bridges the largest rupture distance the present films allow (with a margin of 1.5 for
    /// films that grow while the list lives).
    double interaction_range() const {
        double range = law::interaction_range;
        if constexpr (bridges) {
            const auto& L = col<field::liquid_volume>();
            const auto& r = col<field::radius>();
            const auto& core = col<field::core_radius>();
            const auto& st = col<field::moisture_state>();
            double lmax = 0, rmax = 0;
            for (std::size_t i = 0; i < store_.size(); ++i) {
                rmax = std::max(rmax, double(r[i]));
                // only particles that can hold a bridge: not liquid particles, not suspensions
                if (core[i] > 0 && st[i] != std::uint8_t(liquid::state::suspension)) lmax = std::max(lmax, double(L[i]));
            }
            if (lmax > 0) range = std::max(range, 1.5 * bridge_.law.rupture_distance(rmax, rmax, 2 * bridge_.share * lmax));
        }
        return range;
    }

    /// What the bridge pass reads of a particle (one definition for the pair, wall and mesh
    /// parts): whether it can hold a bridge (a solid core, not a suspension), the liquid a bridge
    /// forming now takes from it, the surface tension and viscosity of its liquid.
    struct bridge_rules {
        const real *L, *core;
        const std::uint8_t *st, *type;
        const std::uint32_t* count;
        const double* held;
        double share_fraction;
        const std::vector<liquid::type_si>* types;
        bool can_bridge(std::size_t i) const noexcept {
            return core[i] > 0 && st[i] != std::uint8_t(liquid::state::suspension);
        }
        /// The liquid a new bridge takes from i: `bridge_share` of its film over its bridges
        /// (`bridges_of_i`), at most what of that share the film has not lent yet (its bridges
        /// together never hold more than the share).
        double lend(std::size_t i, std::uint32_t bridges_of_i) const noexcept {
            if (!(L[i] > 0)) return 0.0;
            const double share = share_fraction * double(L[i]);
            return std::clamp(std::min(share - held[i], share / double(std::max<std::uint32_t>(1, bridges_of_i))), 0.0, share);
        }
        /// The same with i's bridges of the last pass (a bridge's volume in the pass it forms).
        double lend(std::size_t i) const noexcept { return lend(i, count[i] + 1); }
        double gamma(std::size_t i) const noexcept { return types->empty() ? 0.0 : (*types)[type[i]].surface_tension; }
        double viscosity(std::size_t i) const noexcept { return types->empty() ? 0.0 : (*types)[type[i]].viscosity; }
    };
    /// The rules over the present columns (after bridge_count_ and held_ have their size).
    bridge_rules bridge_rules_now() const requires bridges {
        return {store_.template data<field::liquid_volume>(), store_.template data<field::core_radius>(),
                store_.template data<field::moisture_state>(), store_.template data<field::liquid_type>(),
                bridge_count_.data(), held_.data(), bridge_.share, &wet_.types()};
    }

    /// What a bridge or suspension pair adds to its partner j: force, torque, a bridge and an
    /// outer-sphere contact to count. A thread applies it at once when it owns j, else after
    /// the barrier (bridge_forces()).
    struct partner_share {
        std::uint32_t j;
        vec3<real> f, tau;
        std::uint8_t bridge, touch;
    };

    /// Bridge forces (eq. 3) after the dry contact forces: formed at contact between two solid
    /// particles of which one holds liquid and neither is a suspension, kept until the gap exceeds
    /// the rupture distance. A bridge takes its liquid from the films when it forms (each side
    /// `bridge_share` of its film over its bridges, at most what the film has not lent yet: see
    /// bridge_rules::lend), keeps that volume while it lasts and gives each side its part back
    /// when it ruptures; held_ counts what each particle has lent.
    /// The pairs run on the threads as the contact forces do (each owns a contiguous range of
    /// rows holding an equal share of the list entries; shares for partners beyond it are
    /// applied by their owner after a barrier: no atomics, a fixed order per thread count); the
    /// wall and mesh bridges follow, serial; then, serial and in list order (the same for any
    /// thread count), the liquid of the ruptured bridges is freed and the new ones take theirs.
    void bridge_forces() requires bridges {
        const std::size_t n = store_.size();
        const auto* x = store_.template data<field::position>();
        const auto* r = store_.template data<field::radius>();
        const auto* L = store_.template data<field::liquid_volume>();
        const auto* st = store_.template data<field::moisture_state>();
        auto* f = store_.template data<field::force>();
        bridge_count_.resize(n, 0);
        next_count_.assign(n, 0);
        held_.resize(n, 0.0);
        if constexpr (suspensions) {
            coordination_.resize(n, 0);
            next_coordination_.assign(n, 0);
            suspension_pairs_ = 0;
        }
        const std::size_t nt = use_threads(n) ? std::size_t(max_threads()) : 1;
        bridge_threads_.resize(nt);
        for (auto& t : bridge_threads_) {
            t.value.cross.clear();
            t.value.forming.clear();
            t.value.freed.clear();
        }
        wall_forming_.clear();
        const bridge_rules rules = bridge_rules_now();
        if (!use_threads(n)) {
            auto& mine = bridge_threads_[0].value;
            suspension_pairs_ = bridge_rows(0, n, n, nullptr, mine.forming, mine.freed);
        } else {
            std::vector<std::size_t> pairs_of(nt, 0);
            parallel_region([&](std::size_t id, std::size_t k) {
                const std::size_t lo = first_row_of(id, k, n), hi = first_row_of(id + 1, k, n);
                auto& mine = bridge_threads_[id].value;
                pairs_of[id] = bridge_rows(lo, hi, hi, &mine.cross, mine.forming, mine.freed);
                team_barrier();
                for (std::size_t u = 0; u < k; ++u)
                    for (const auto& c : bridge_threads_[u].value.cross)
                        if (c.j >= lo && c.j < hi) apply_share(c);
            });
            for (auto p : pairs_of) suspension_pairs_ += p;
        }
        freed_walls_.clear();
        auto walls = [&](auto& list, std::uint8_t kind) {
            for (std::size_t wi = 0; wi < list.size(); ++wi) {
                auto& w = list[wi];
                const auto pose = w.shape.template pose<real>();
                const Eigen::Vector3d c = w.motion.centre(time_);
                // each particle is once in a wall's list: the threads' chunks of it touch
                // disjoint particles; their sums and lists are joined in list order
                over_wall_chunks(w.list.particle.size(), use_threads(w.list.particle.size()), [&](wall_slot& slot, std::size_t q0, std::size_t q1) {
                    Eigen::Vector3d& fw = slot.fw;
                    Eigen::Vector3d& tw = slot.tw;
                    auto& freed = slot.freed;
                    for (std::size_t q = q0; q < q1; ++q) {
                        const std::size_t i = w.list.particle[q];
                        auto& b = w.list.bridged[q];
                        auto& bv = w.list.bridge_volume[q];
                        auto rupture = [&] {
                            if (!b) return;
                            if (bv > 0) freed.push_back({std::uint32_t(i), bv});
                            b = 0;
                            bv = 0;
                        };
                        if constexpr (suspensions)
                            if (st[i] == std::uint8_t(liquid::state::suspension)) {
                                rupture();
                                if (!w.liquid_slip) suspension_wall(w, pose, i, c, fw, tw);
                                continue;
                            }
                        if (!(L[i] > 0) || !rules.can_bridge(i)) {
                            rupture();
                            continue;
                        }
                        const double gap = double(pose.distance(x[i])) - double(r[i]);
                        const bool forming = gap <= 0 && !b;
                        if (forming) b = 1;
                        if (!b) continue;
                        const double v = forming ? rules.lend(i) : bv;
                        if (forming && !(v > 0)) {  // no liquid left to lend: no bridge
                            b = 0;
                            continue;
                        }
                        if (!bridge_.law.holds_wall(double(r[i]), gap, v)) {
                            rupture();
                            continue;
                        }
                        if (forming) slot.forming.push_back({kind, std::uint32_t(wi), std::uint32_t(q), std::uint32_t(i)});
                        const double F = rules.gamma(i) * bridge_.law.holding_force_wall(double(r[i]), gap, v);
                        const vec3<real> nrm = pose.normal(x[i]);
                        const vec3<real> fi = real(-F) * nrm;  // towards the wall
                        f[i] += fi;
                        const Eigen::Vector3d on_wall = -fi.template cast<double>().eigen();
                        fw += on_wall;
                        const Eigen::Vector3d at = x[i].template cast<double>().eigen() - (double(r[i]) + gap) * nrm.template cast<double>().eigen();
                        tw += (at - c).cross(on_wall);
                        ++next_count_[i];
                    }
                });
                const wall_sums joined = join_wall_slots();
                w.force += joined.fw;
                w.torque += joined.tw;
            }
        };
        walls(planes_, 0);
        walls(cylinders_, 1);
        mesh_bridges(L, r, x, f, rules);
        bridge_count_.swap(next_count_);
        if constexpr (suspensions) coordination_.swap(next_coordination_);
        if constexpr (periodic) collect_virial(true);
        settle_bridge_liquid();
    }

    /// The end of the bridge pass (serial, in list order): the liquid of the bridges that
    /// ruptured goes back to the films it came from, then each new bridge takes its volume
    /// (bridge_rules::lend with the bridges of this pass). A bridge that finds no liquid to
    /// take (both films lent out) is not formed.
    void settle_bridge_liquid() requires bridges {
        if (recount_held_) {
            recount_bridge_liquid();  // also frees what the vanished bridges held
        } else {
            // pairs in row order (the threads' lists in turn), then walls and meshes
            for (const auto& t : bridge_threads_)
                for (const auto& [i, v] : t.value.freed) held_[i] = std::max(0.0, held_[i] - v);
            for (const auto& [i, v] : freed_walls_) held_[i] = std::max(0.0, held_[i] - v);
        }
        const bridge_rules rules = bridge_rules_now();
        auto take = [&](std::size_t i) {
            const double v = rules.lend(i, bridge_count_[i]);
            held_[i] += v;
            return v;
        };
        const auto& partner = pairs_.topo.partner;
        const auto& row = pairs_.topo.row;
        for (const auto& t : bridge_threads_)
            for (const std::uint32_t k : t.value.forming) {
                // the row of entry k: the last row starting at or before it
                const std::size_t i = std::size_t(std::upper_bound(row.begin(), row.end(), k) - row.begin()) - 1;
                const std::size_t j = partner[k];
                auto& bv = pairs_.bridge_volume[k];
                bv.own = take(i);
                bv.partner = take(j);
                if (!(bv.total() > 0)) pairs_.bridged[k] = 0;  // no liquid to form it
            }
        auto lend_to = [](auto& list, std::size_t q, double v) {
            list.bridge_volume[q] = v;
            if (!(v > 0)) list.bridged[q] = 0;  // no liquid to form it
        };
        bool mesh_formed = false;
        for (const auto& e : wall_forming_) {
            const double v = take(e.particle);
            if (e.kind == 0) lend_to(planes_[e.wall].list, e.entry, v);
            else if (e.kind == 1) lend_to(cylinders_[e.wall].list, e.entry, v);
            else meshes_[e.wall].bridge_volume[e.entry] = v;  // 0: dropped below
            mesh_formed = mesh_formed || e.kind == 2;
        }
        if (mesh_formed)
            for (auto& w : meshes_) {
                std::size_t kept = 0;
                for (std::size_t q = 0; q < w.bridged.size(); ++q)
                    if (w.bridge_volume[q] > 0) {
                        w.bridged[kept] = w.bridged[q];
                        w.bridge_volume[kept++] = w.bridge_volume[q];
                    }
                w.bridged.resize(kept);
                w.bridge_volume.resize(kept);
            }
    }

    /// held_ and bridge_count_ from the lists: after a build (pairs dropped from the lists, a
    /// new particle order), when a mesh bridge vanished unvisited.
    void recount_bridge_liquid() requires bridges {
        const std::size_t n = store_.size();
        held_.assign(n, 0.0);
        bridge_count_.assign(n, 0);
        const auto& row = pairs_.topo.row;
        const auto& partner = pairs_.topo.partner;
        for (std::size_t i = 0; i + 1 < row.size() && i < n; ++i)
            for (auto k = row[i]; k < row[i + 1]; ++k)
                if (pairs_.bridged[k]) {
                    held_[i] += pairs_.bridge_volume[k].own;
                    held_[partner[k]] += pairs_.bridge_volume[k].partner;
                    ++bridge_count_[i];
                    ++bridge_count_[partner[k]];
                }
        auto walls = [&](const auto& list) {
            for (const auto& w : list)
                for (std::size_t q = 0; q < w.list.particle.size(); ++q)
                    if (w.list.bridged[q]) {
                        held_[w.list.particle[q]] += w.list.bridge_volume[q];
                        ++bridge_count_[w.list.particle[q]];
                    }
        };
        walls(planes_);
        walls(cylinders_);
        bool meshes = false;
        for (const auto& w : meshes_) meshes = meshes || !w.bridged.empty();
        if (meshes) {
            const auto* id = store_.template data<field::id>();
            std::vector<std::pair<std::uint64_t, std::uint32_t>> by_id(n);
            for (std::size_t i = 0; i < n; ++i) by_id[i] = {id[i], std::uint32_t(i)};
            std::sort(by_id.begin(), by_id.end());
            for (auto& w : meshes_) {
                std::size_t kept = 0;
                for (std::size_t q = 0; q < w.bridged.size(); ++q) {
                    const auto it = std::lower_bound(by_id.begin(), by_id.end(), std::pair<std::uint64_t, std::uint32_t>{w.bridged[q], 0});
                    if (it == by_id.end() || it->first != w.bridged[q]) continue;  // the particle is gone
                    held_[it->second] += w.bridge_volume[q];
                    ++bridge_count_[it->second];
                    w.bridged[kept] = w.bridged[q];
                    w.bridge_volume[kept++] = w.bridge_volume[q];
                }
                w.bridged.resize(kept);
                w.bridge_volume.resize(kept);
            }
        }
        recount_held_ = false;
    }

    /// Partner j's share of a pair, applied by j's owner.
    void apply_share(const partner_share& c) requires bridges {
        store_.template data<field::force>()[c.j] += c.f;
        if constexpr (rotating) store_.template data<field::torque>()[c.j] += c.tau;
        next_count_[c.j] += c.bridge;
        if constexpr (suspensions) next_coordination_[c.j] += c.touch;
    }

    /// The bridge (and suspension) pairs of rows [i0, i1); shares for partners at or beyond
    /// `own` go to `deferred` (all applied at once without). Entries whose bridge formed go to
    /// `forming`, the liquid of those that ruptured to `freed`. Returns the suspension pairs
    /// counted.
    std::size_t bridge_rows(std::size_t i0, std::size_t i1, std::size_t own, std::vector<partner_share>* deferred,
                            std::vector<std::uint32_t>& forming, std::vector<std::pair<std::uint32_t, double>>& freed) requires bridges {
        const auto* x = store_.template data<field::position>();
        const auto* r = store_.template data<field::radius>();
        const auto* L = store_.template data<field::liquid_volume>();
        const auto* st = store_.template data<field::moisture_state>();
        auto* f = store_.template data<field::force>();
        [[maybe_unused]] auto* tq = rotating ? store_.template data<field::torque>() : nullptr;
        const bridge_rules rules = bridge_rules_now();
        auto to_partner = [&](const partner_share& c) {
            if (deferred && c.j >= own) deferred->push_back(c);
            else apply_share(c);
        };
        std::size_t suspension_pairs = 0;
        [[maybe_unused]] std::conditional_t<suspensions, suspension_batch_type, char> sb;
        const auto& row = pairs_.topo.row;
        const auto& partner = pairs_.topo.partner;
        [[maybe_unused]] Eigen::Matrix3d* virial = nullptr;
        if constexpr (periodic) virial = &virial_threads_[std::size_t(thread_id())].value;
        for (std::size_t i = i0; i < i1; ++i)
            for (auto k = row[i]; k < row[i + 1]; ++k) {
                const std::size_t j = partner[k];
                auto& b = pairs_.bridged[k];
                auto rupture = [&] {
                    if (!b) return;
                    auto& bv = pairs_.bridge_volume[k];
                    if (bv.own > 0) freed.push_back({std::uint32_t(i), bv.own});
                    if (bv.partner > 0) freed.push_back({std::uint32_t(j), bv.partner});
                    b = 0;
                    bv = bridge_liquid{};
                };
                if constexpr (suspensions)
                    if (st[i] == std::uint8_t(liquid::state::suspension) &&
                        st[j] == std::uint8_t(liquid::state::suspension)) {
                        rupture();
                        suspension_pairs += gather_suspension(sb, i, j, k);
                        if (sb.full()) flush_suspension(sb, to_partner);
                        continue;
                    }
                if (!(L[i] > 0 || L[j] > 0) || !rules.can_bridge(i) || !rules.can_bridge(j)) {
                    rupture();
                    continue;
                }
                vec3<real> d = x[j] - x[i];
                if constexpr (periodic) d += image_shift_[pairs_.topo.image[k]];
                const double dist = double(d.norm()), gap = dist - double(r[i] + r[j]);
                const bool fresh = gap <= 0 && !b;
                if (fresh) b = 1;
                if (!b) continue;
                // the bridge's liquid: what it took when it formed (in the pass it forms, what it
                // is about to take)
                const double v = fresh ? rules.lend(i) + rules.lend(j) : pairs_.bridge_volume[k].total();
                if (fresh && !(v > 0)) {  // no liquid left to lend: no bridge
                    b = 0;
                    continue;
                }
                if (!bridge_.law.holds(double(r[i]), double(r[j]), gap, v)) {
                    rupture();
                    continue;
                }
                if (fresh) forming.push_back(std::uint32_t(k));
                // gamma of the liquids at the contact: the mean of the two (a dry side has none)
                const double g = L[i] > 0 && L[j] > 0 ? 0.5 * (rules.gamma(i) + rules.gamma(j)) : (L[i] > 0 ? rules.gamma(i) : rules.gamma(j));
                const double F = g * bridge_.law.holding_force(double(r[i]), double(r[j]), gap, v);
                vec3<real> fij = real(F / dist) * d;  // on i, towards j
                partner_share c{std::uint32_t(j), vec3<real>::Zero(), vec3<real>::Zero(), 1, 0};
                if constexpr (lubricated) {
                    // the liquid's viscous resistance to the surfaces' relative motion
                    const auto* v = store_.template data<field::velocity>();
                    const vec3<double> nrm = (d / real(dist)).template cast<double>();
                    vec3<double> vrel = (v[i] - v[j]).template cast<double>();
                    if constexpr (periodic) vrel -= image_velocity_[pairs_.topo.image[k]].template cast<double>();
                    if constexpr (rotating) {
                        const auto* w = store_.template data<field::angular_velocity>();
                        vrel += cross(w[i].template cast<double>(), double(r[i]) * nrm) +
                                cross(w[j].template cast<double>(), double(r[j]) * nrm);
                    }
                    const double vn = dot(vrel, nrm);
                    const vec3<double> vt = vrel - vn * nrm;
                    const double rs = double(r[i]) * double(r[j]) / double(r[i] + r[j]);
                    const double eta = L[i] > 0 && L[j] > 0 ? 0.5 * (rules.viscosity(i) + rules.viscosity(j)) : (L[i] > 0 ? rules.viscosity(i) : rules.viscosity(j));
                    const auto [cn, ct] = wet_contact::lubrication(eta, rs, gap, bridge_.min_gap_ratio);
                    const vec3<double> fv = -(cn * vn) * nrm - ct * vt;  // on i
                    fij += fv.template cast<real>();
                    if constexpr (rotating) {
                        const vec3<double> ft = -ct * vt;
                        tq[i] += cross(double(r[i]) * nrm, ft).template cast<real>();
                        c.tau = cross(double(r[j]) * nrm, ft).template cast<real>();
                    }
                }
                f[i] += fij;
                if constexpr (periodic) add_virial(*virial, -d.template cast<double>(), fij.template cast<double>());
                ++next_count_[i];
                c.f = -fij;
                to_partner(c);
            }
        if constexpr (suspensions) flush_suspension(sb, to_partner);
        return suspension_pairs;
    }

    /// Sphere-wall bridges to the mesh walls: one bridge per (particle, mesh), to the nearest
    /// point of the mesh (a grain by a faceted wall wets it at one place). Formed at contact, kept
    /// until the gap to the nearest feature exceeds the rupture distance; the bridged particles'
    /// ids are kept per mesh (sorted) with each bridge's liquid, so the bridge survives list
    /// rebuilds and re-sorting. The reaction enters the mesh's force, torque and power.
    void mesh_bridges(const auto* L, const auto* r, const auto* x, auto* f, const bridge_rules& rules) requires bridges {
        if (meshes_.empty()) return;
        const auto* id = store_.template data<field::id>();
        [[maybe_unused]] const auto* st = store_.template data<field::moisture_state>();
        for (std::size_t wi = 0; wi < meshes_.size(); ++wi) {
            auto& w = meshes_[wi];
            const auto pose = w.pose(time_);
            const auto vel = w.velocity(time_);
            // a particle is once among a mesh's candidates: chunks per thread, joined in order
            over_wall_chunks(w.candidates.size(), use_threads(w.candidates.size()), [&](wall_slot& slot, std::size_t c0, std::size_t c1) {
                std::array<geometry::mesh_contact, geometry::mesh_contact_capacity> found;
                Eigen::Vector3d& fw = slot.fw;
                Eigen::Vector3d& tw = slot.tw;
                auto& freed = slot.freed;
                std::size_t& visited = slot.visited;  // of the old bridges (any not visited vanished: recount)
                for (std::size_t ci = c0; ci < c1; ++ci) {
                    const std::uint32_t i = w.candidates[ci];
                    const auto at = std::lower_bound(w.bridged.begin(), w.bridged.end(), id[i]);
                    const bool was = at != w.bridged.end() && *at == id[i];
                    const double held = was ? w.bridge_volume[std::size_t(at - w.bridged.begin())] : 0.0;
                    visited += was;
                    auto rupture = [&] {
                        if (was && held > 0) freed.push_back({i, held});
                    };
                    if constexpr (suspensions)
                        if (st[i] == std::uint8_t(liquid::state::suspension)) {
                            rupture();
                            // eq. (4) against the nearest feature the outer sphere overlaps (one
                            // layer per (particle, mesh), as for the bridges)
                            const Eigen::Vector3d xi = x[i].template cast<double>().eigen();
                            const std::size_t nc = std::min(w.mesh.contacts(pose, w.triangles_of(ci), xi, double(r[i]), found), found.size());
                            if (nc == 0) continue;
                            std::size_t best = 0;
                            for (std::size_t c = 1; c < nc; ++c)
                                if (found[c].distance < found[best].distance) best = c;
                            const Eigen::Vector3d cp = found[best].point.eigen();
                            suspension_surface(i, vec3<double>(found[best].normal.eigen()), found[best].distance,
                                               vec3<double>((vel.v + vel.w.cross(cp - vel.p)).eval()), vec3<double>(cp), vel.p, fw, tw);
                            continue;
                        }
                    if (!(L[i] > 0) || !rules.can_bridge(i)) {
                        rupture();
                        continue;
                    }
                    const double ri = double(r[i]), v = was ? held : rules.lend(i);
                    const double rupture_gap = bridge_.law.rupture_distance_wall(ri, v);
                    const Eigen::Vector3d xi = x[i].template cast<double>().eigen();
                    const std::size_t nc = std::min(w.mesh.contacts(pose, w.triangles_of(ci), xi, ri + rupture_gap, found), found.size());
                    std::size_t best = 0;
                    for (std::size_t c = 1; c < nc; ++c)
                        if (found[c].distance < found[best].distance) best = c;
                    const double gap = nc > 0 ? found[best].distance - ri : std::numeric_limits<double>::infinity();
                    if (!(gap <= 0) && !was) continue;  // forms only at contact
                    if (!was && !(v > 0)) continue;      // no liquid left to lend
                    if (!(gap < rupture_gap)) {          // ruptured
                        rupture();
                        continue;
                    }
                    slot.next.push_back({id[i], was ? held : -1.0, i});  // -1: forming, its liquid to take
                    const double F = rules.gamma(i) * bridge_.law.holding_force_wall(ri, gap, v);
                    const Eigen::Vector3d fi = -F * found[best].normal.eigen();  // towards the wall
                    f[i] += vec3<real>(fi.cast<real>().eval());
                    fw -= fi;
                    tw += (found[best].point.eigen() - vel.p).cross(-fi);
                    ++next_count_[i];
                }
            });
            w.bridged_next.clear();
            const wall_sums joined = join_wall_slots(&w.bridged_next);
            const Eigen::Vector3d fw = joined.fw, tw = joined.tw;
            if (joined.visited < w.bridged.size()) recount_held_ = true;
            std::sort(w.bridged_next.begin(), w.bridged_next.end(), [](const mesh_bridge& a, const mesh_bridge& b) { return a.id < b.id; });
            w.bridged.resize(w.bridged_next.size());
            w.bridge_volume.resize(w.bridged_next.size());
            for (std::size_t q = 0; q < w.bridged_next.size(); ++q) {
                const auto& nb = w.bridged_next[q];
                w.bridged[q] = nb.id;
                w.bridge_volume[q] = std::max(0.0, nb.volume);
                // a forming one takes its liquid in the serial settling (its entry is final now)
                if (nb.volume < 0) wall_forming_.push_back({2, std::uint32_t(wi), std::uint32_t(q), nb.particle});
            }
            w.force += fw;
            w.torque += tw;
            w.power = -(w.force.dot(vel.v) + w.torque.dot(vel.w));
        }
    }
    /// Eq. (4) on the pairs of suspension particles whose outer spheres overlap: the Bingham
    /// force F = -c v, |F| = 4 pi r^2 tau(|v| / h) / (phi k) (contact/bingham.hpp), with
    /// r = 2 r_i r_j / (r_i + r_j), h the liquid layer between the cores (films minus overlap,
    /// at least h_min), k the mean coordination of the two (outer-sphere contacts, last step, at
    /// least 1) and phi the pair's solid fraction (core volumes over outer volumes); v the
    /// tangential slip of the contact points, or with film_contact::layer their whole relative
    /// velocity (the dry law then sees the cores). gather_suspension writes the pair (row i,
    /// entry e) into the next lane and keeps it there only when the outer spheres overlap (a
    /// branch-free compaction, as in pair_rows: the test is unpredictable), counting the contact
    /// for i; flush_suspension gathers the rest of each lane, evaluates the lanes
    /// (suspension_batch.hpp) and scatters forces, torques and j's share.
    bool gather_suspension(suspension_batch_type& b, std::size_t i, std::size_t j, std::size_t e) requires suspensions {
        const auto* x = store_.template data<field::position>();
        const auto* r = store_.template data<field::radius>();
        vec3<double> d = (x[j] - x[i]).template cast<double>();
        if constexpr (periodic) d += image_shift_[pairs_.topo.image[e]].template cast<double>();
        const double rs = double(r[i]) + double(r[j]);
        const bool overlapping = norm2(d) < rs * rs;
        const int q = b.n;
        b.i[q] = std::uint32_t(i);
        b.j[q] = std::uint32_t(j);
        b.e[q] = std::uint32_t(e);
        b.dx[q] = d[0];
        b.dy[q] = d[1];
        b.dz[q] = d[2];
        b.n += overlapping;
        next_coordination_[i] += overlapping;
        return overlapping;
    }
    template <class ToPartner>
    void flush_suspension(suspension_batch_type& b, ToPartner& to_partner) requires suspensions {
        if (b.n == 0) return;
        const auto* v = store_.template data<field::velocity>();
        const auto* r = store_.template data<field::radius>();
        const auto* core = store_.template data<field::core_radius>();
        const auto* type = store_.template data<field::liquid_type>();
        const std::size_t nt = wet_.types().size();
        for (int q = 0; q < b.n; ++q) {
            const std::size_t i = b.i[q], j = b.j[q];
            vec3<double> vrel = (v[i] - v[j]).template cast<double>();
            if constexpr (periodic) vrel -= image_velocity_[pairs_.topo.image[b.e[q]]].template cast<double>();
            b.vx[q] = vrel[0];
            b.vy[q] = vrel[1];
            b.vz[q] = vrel[2];
            if constexpr (rotating) {
                const auto* w = store_.template data<field::angular_velocity>();
                for (int c = 0; c < 3; ++c) {
                    b.wi[c][q] = double(w[i][c]);
                    b.wj[c][q] = double(w[j][c]);
                }
            }
            b.ri[q] = double(r[i]);
            b.rj[q] = double(r[j]);
            b.ci[q] = double(core[i]);
            b.cj[q] = double(core[j]);
            b.k[q] = std::max(1.0, 0.5 * double(coordination_[i] + coordination_[j]));
            const auto& law = bingham_table_[std::size_t(type[i]) * nt + type[j]];
            b.tau0[q] = law.tau0;
            b.mu_p[q] = law.mu_p;
        }
        if (core_contacts_) b.template evaluate<true>(suspension_m_, suspension_h_min_);
        else b.template evaluate<false>(suspension_m_, suspension_h_min_);
        auto* f = store_.template data<field::force>();
        [[maybe_unused]] auto* tq = rotating ? store_.template data<field::torque>() : nullptr;
        // this batch's virial, summed in a local (no aliasing with f) and added once
        [[maybe_unused]] Eigen::Matrix3d vir = Eigen::Matrix3d::Zero();
        for (int q = 0; q < b.n; ++q) {
            const vec3<double> F(b.f[0][q], b.f[1][q], b.f[2][q]);
            partner_share c{b.j[q], -F.template cast<real>(), vec3<real>::Zero(), 0, 1};
            f[b.i[q]] += F.template cast<real>();
            if constexpr (periodic) add_virial(vir, vec3<double>(-b.dx[q], -b.dy[q], -b.dz[q]), F);
            if constexpr (rotating) {
                tq[b.i[q]] += vec3<real>(real(b.ti[0][q]), real(b.ti[1][q]), real(b.ti[2][q]));
                c.tau = vec3<real>(real(b.tj[0][q]), real(b.tj[1][q]), real(b.tj[2][q]));
            }
            to_partner(c);
        }
        if constexpr (periodic) virial_threads_[std::size_t(thread_id())].value += vir;
        b.n = 0;
    }
    /// Eq. (4) between a suspension particle and an analytic wall its outer sphere overlaps: the
    /// wall is coated by the particle's own liquid, the layer is the film minus the overlap (at
    /// least h_min), r = the particle's outer radius (rumpf_radius(r1)), phi = (core / outer)^3,
    /// k the particle's coordination (the wall counts as a neighbour); v_t the slip of the
    /// particle's contact point over the wall surface. The reaction enters the wall's force and
    /// torque (about c). Tangential only, like the pair law.
    template <class W, class Pose>
    void suspension_wall(W& w, const Pose& pose, std::size_t i, const Eigen::Vector3d& c, Eigen::Vector3d& fw,
                         Eigen::Vector3d& tw) requires suspensions {
        const auto* x = store_.template data<field::position>();
        const double dist = double(pose.distance(x[i]));
        if (!(dist < double(store_.template data<field::radius>()[i]))) return;
        const vec3<double> nrm = pose.normal(x[i]).template cast<double>();  // from the wall to i
        const vec3<double> cp = x[i].template cast<double>() - dist * nrm;    // contact point on the wall
        suspension_surface(i, nrm, dist, vec3<double>(w.motion.surface_velocity(cp.eigen(), time_)), cp, c, fw, tw);
    }
    /// The same against a surface point cp at distance dist from i's centre along the unit
    /// normal nrm (from the surface to i), moving at v_surface: the force on i, the reaction into
    /// fw and tw (about c).
    void suspension_surface(std::size_t i, const vec3<double>& nrm, double dist, const vec3<double>& v_surface,
                            const vec3<double>& cp, const Eigen::Vector3d& c, Eigen::Vector3d& fw,
                            Eigen::Vector3d& tw) requires suspensions {
        const auto* v = store_.template data<field::velocity>();
        const auto* r = store_.template data<field::radius>();
        const auto* core = store_.template data<field::core_radius>();
        const auto* type = store_.template data<field::liquid_type>();
        auto* f = store_.template data<field::force>();
        const double ri = double(r[i]);
        const double overlap = ri - dist;
        if (!(overlap > 0)) return;
        ++next_coordination_[i];
        vec3<double> vrel = v[i].template cast<double>() - v_surface;
        if constexpr (rotating) {
            const auto* om = store_.template data<field::angular_velocity>();
            vrel += cross(om[i].template cast<double>(), -dist * nrm);
        }
        const double ci = double(core[i]);
        const double phi = (ci * ci * ci) / (ri * ri * ri);
        const double k = std::max(1.0, double(coordination_.size() > i ? coordination_[i] : 0));
        const std::size_t nt = wet_.types().size();
        const auto& law = bingham_table_[std::size_t(type[i]) * nt + type[i]];
        const auto res = contact::suspension::shear_force(law, nrm, vrel, contact::suspension::rumpf_radius(ri),
                                                          contact::suspension::layer_thickness(ri - ci, overlap,
                                                                                               suspension_h_min_),
                                                          phi, k);
        f[i] += res.force.template cast<real>();
        if constexpr (rotating) {
            auto* tq = store_.template data<field::torque>();
            tq[i] += cross(-dist * nrm, res.force).template cast<real>();
        }
        const Eigen::Vector3d on_wall = -res.force.eigen();
        fw += on_wall;
        tw += (cp.eigen() - c).cross(on_wall);
    }
    /// Bingham laws per pair of liquid types (mean yield stress and plastic viscosity).
    void compile_suspension() requires suspensions {
        const auto& t = wet_.types();
        bingham_table_.clear();
        for (const auto& a : t)
            for (const auto& b : t)
                bingham_table_.push_back(contact::suspension::bingham::from_si(
                    0.5 * (a.yield_stress + b.yield_stress), 0.5 * (a.plastic_viscosity + b.plastic_viscosity),
                    suspension_m_));
    }
    std::vector<contact::suspension::bingham> bingham_table_;
    std::vector<std::uint32_t> coordination_, next_coordination_;
    std::size_t suspension_pairs_ = 0;
    double suspension_m_ = 1.0, suspension_h_min_ = 1e-5, suspension_contacts_ = 12;
    /// film_contact::layer: the dry law of two suspension particles acts on their cores.
    bool core_contacts_ = false;
    /// Bridges per particle (this pass and the last).
    std::vector<std::uint32_t> bridge_count_, next_count_;
    /// Liquid each particle has lent to its bridges (m^3; recounted from the lists at each build).
    std::vector<double> held_;
    /// A thread's part of the bridge pass over its rows: shares for partners beyond them
    /// (applied after the barrier), the entries whose bridge formed (their liquid still to lend)
    /// and the liquid of those that ruptured (particle, volume).
    struct bridge_scratch {
        std::vector<partner_share> cross;
        std::vector<std::uint32_t> forming;
        std::vector<std::pair<std::uint32_t, double>> freed;
    };
    std::vector<thread_slot<bridge_scratch>> bridge_threads_;
    /// Wall bridges formed in this pass (kind 0 plane, 1 cylinder, 2 mesh; wall; entry).
    struct wall_forming {
        std::uint8_t kind;
        std::uint32_t wall, entry;
        std::uint32_t particle;
    };
    std::vector<wall_forming> wall_forming_;
    /// Liquid freed by the wall and mesh bridges that ruptured in this pass (particle, volume).
    std::vector<std::pair<std::uint32_t, double>> freed_walls_;
    bool recount_held_ = false;  ///< a mesh bridge vanished unvisited: recount held_

    // ------------------------------------------------------------------ liquid transfer
    /// Appends a liquid particle (core 0) with the given liquid quanta; returns its index.
    std::size_t append_liquid(const Eigen::Vector3d& x, const Eigen::Vector3d& v, std::uint16_t material,
                              const std::array<std::int64_t, constituents>& q) requires wet {
        const std::size_t i = store_.append();
        col<field::position>()[i] = x.cast<real>();
        col<field::velocity>()[i] = v.cast<real>();
        col<field::material>()[i] = material;
        col<field::id>()[i] = next_id_++;
        col<field::mass>()[i] = real(0);
        wet_.init_particle(store_, i, 0.0, 0.0, q, material);
        wet_.refresh(store_, i);
        col<field::force>()[i] = vec3<real>((double(col<field::mass>()[i]) * gravity_).eval());
        return i;
    }

    /// The transfer pass (after the forces, before the closing kick), then removal of emptied
    /// liquid particles and insertion of injected ones; lists are rebuilt when either happened.
    void transfer_pass() requires wet {
        const double dt = *dt_ * double(wet_.interval());
        const double* held = nullptr;  // liquid lent to bridges: transfer cannot move it
        if constexpr (bridges) {
            held_.resize(store_.size(), 0.0);
            held = held_.data();
        }
        const periodic_box* images = nullptr;
        if constexpr (periodic) images = &box_;
        const auto res = wet_.pass(store_, pairs_, gravity_, dt, held, images);
        // growth since the build enters each particle's own bound (tracks_growth) when the lists
        // are Verlet lists; otherwise the bounded sum of each pass's largest growth
        if constexpr (!tracks_growth) growth_ += res.growth;
        apply_suspension_materials();
        const auto& due = wet_.due_droplets(time_);
        const auto& gone = *res.removed;
        if (gone.empty() && due.empty()) return;
        if (gone.empty() && !rebuild_on_insertion_ && insert_in_place(due)) return;
        const std::size_t n = store_.size();
        std::vector<std::uint32_t> order, where(n);
        order.reserve(n);
        std::size_t g = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (g < gone.size() && gone[g] == i) {
                where[i] = removed_index;
                ++g;
                continue;
            }
            where[i] = std::uint32_t(order.size());
            order.push_back(std::uint32_t(i));
        }
        if (!gone.empty()) store_.gather(order);
        for (const auto& d : due) append_liquid(d.x, d.v, d.material, d.q);
        pairs_.remap(where, store_.size());
        for (auto& w : planes_) w.list.remap(where);
        for (auto& w : cylinders_) w.list.remap(where);
        ++rebuild_causes_.liquid_particles;
        rebuild_neighbours();
    }

    /// Appends injected droplets without rebuilding the lists when each is far from everything:
    /// its surface gap to every particle (and to the droplets before it) above the list's range
    /// plus the skin, so the list a rebuild would make has no pair with it until the next
    /// rebuild (it and the others move less than half the skin each). It joins the wall and
    /// mesh candidates it is near, and the particle box of the wall bounds. False (nothing
    /// appended) when a droplet is not that far: the caller rebuilds.
    template <class Due>
    bool insert_in_place(const Due& due) requires wet {
        // its nearness test sees no periodic images: a periodic scene rebuilds instead
        if constexpr (periodic) {
            (void)due;
            return false;
        }
        if constexpr (!search_type::every_step) {
            const auto& x = col<field::position>();
            const auto& r = col<field::radius>();
            const std::size_t n = store_.size();
            const double clear = list_range_ + search_.skin();
            for (std::size_t a = 0; a < due.size(); ++a) {
                const double ra = std::cbrt(3.0 * wet_.volume_of(due[a].q) / (4.0 * std::numbers::pi));
                for (std::size_t j = 0; j < n; ++j) {
                    const double lim = ra + double(r[j]) + clear;
                    if ((x[j].template cast<double>().eigen() - due[a].x).squaredNorm() <= lim * lim) return false;
                }
                for (std::size_t b = 0; b < a; ++b) {
                    const double rb = std::cbrt(3.0 * wet_.volume_of(due[b].q) / (4.0 * std::numbers::pi));
                    const double lim = ra + rb + clear;
                    if ((due[b].x - due[a].x).squaredNorm() <= lim * lim) return false;
                }
            }
        }
        for (const auto& d : due) {
            const std::size_t i = append_liquid(d.x, d.v, d.material, d.q);
            if constexpr (!search_type::every_step) {
                pairs_.topo.row.push_back(pairs_.topo.row.back());  // an empty row
                col<field::reference_position>()[i] = col<field::position>()[i];
                if constexpr (tracks_growth) col<field::reference_radius>()[i] = col<field::radius>()[i];
                const auto xi = col<field::position>()[i];
                const double ri = double(col<field::radius>()[i]);
                box_lo_ = box_lo_.cwiseMin(xi.template cast<double>().eigen());
                box_hi_ = box_hi_.cwiseMax(xi.template cast<double>().eigen());
                const real reach = real(search_.skin() + list_range_);
                auto join = [&](auto& list) {
                    for (auto& w : list) {
                        // against the wall's pose at its build, as the list was made
                        const auto pose = w.built.template pose<real>();
                        if (pose.distance(xi) < real(ri) + reach) w.list.append(std::uint32_t(i));
                    }
                };
                join(planes_);
                join(cylinders_);
                for (auto& w : meshes_) {
                    const double range = ri + mesh_reach_;
                    const Eigen::Vector3d xd = xi.template cast<double>().eigen();
                    if (w.mesh.triangles_near(geometry::vec3d(w.built.apply_inverse(xd)), range, w.tris) == 0) continue;
                    w.candidates.push_back(std::uint32_t(i));
                    w.tri_begin.push_back(std::uint32_t(w.tris.size()));
                }
            }
        }
        ++rebuild_causes_.liquid_particles_in_place;
        return true;
    }
    double list_range_ = 0;  ///< the interaction range the lists were built with
    bool rebuild_on_insertion_ = false;

    // ------------------------------------------------------------------ mesh walls
    void build_mesh_lists() {
        mesh_reach_ = search_.skin() + interaction_range();
        for (auto& w : meshes_) build_mesh_list(w);
    }
    /// Candidates of one mesh: particles within r + skin + range of it now. Valid while the mesh
    /// moves less than half the skin (each particle moves less than half the skin between full
    /// builds, hence also since this one).
    template <class MeshWall>
    void build_mesh_list(MeshWall& w) {
        const auto& x = col<field::position>();
        const auto& r = col<field::radius>();
        const auto pose = w.pose(time_);
        const Eigen::Vector3d c = pose.apply(w.mesh.bounding_centre());
        const double rb = w.mesh.bounding_radius();
        w.candidates.clear();
        w.tris.clear();
        w.tri_begin.assign(1, 0);
        for (std::size_t i = 0; i < store_.size(); ++i) {
            const double range = double(r[i]) + mesh_reach_;
            const Eigen::Vector3d xi = x[i].template cast<double>().eigen();
            if ((xi - c).squaredNorm() > (rb + range) * (rb + range)) continue;  // outside its bounding sphere
            // the triangles it may reach before the next build (each moves < half the skin)
            if (w.mesh.triangles_near(geometry::vec3d(pose.apply_inverse(xi)), range, w.tris) == 0) continue;
            w.candidates.push_back(std::uint32_t(i));
            w.tri_begin.push_back(std::uint32_t(w.tris.size()));
        }
        w.built = pose;
    }
    void refresh_mesh_lists() {
        const double half = 0.5 * search_.skin();
        for (auto& w : meshes_)
            if (w.mesh.shift_bound(w.built, w.pose(time_)) > half) build_mesh_list(w);
    }
    double mesh_reach_ = 0;

    /// Contacts of the candidates with each mesh (serial), through the same batched law as the
    /// other walls; histories found again by (particle id, feature).
    template <class Batch>
    void mesh_pass(double t, Batch& b) {
        mesh_seconds_ = 0;
        if (meshes_.empty()) return;
        const auto t0 = clock::now();
        struct lap_on_exit {
            const clock::time_point t0;
            double& out;
            ~lap_on_exit() { out = std::chrono::duration<double>(clock::now() - t0).count(); }
        } timer{t0, mesh_seconds_};
        const auto* x = store_.template data<field::position>();
        const auto* r = store_.template data<field::radius>();
        const auto* mat = store_.template data<field::material>();
        const auto* id = store_.template data<field::id>();
        const bool uniform = materials_.size() == 1;
        std::array<geometry::mesh_contact, geometry::mesh_contact_capacity> found;
        for (auto& w : meshes_) {
            const auto pose = w.pose(t);
            const auto vel = w.velocity(t);  // v + w x (x - p)
            const vec3<real> wv = vec3<real>(vel.v.template cast<real>());
            const vec3<real> ww = vec3<real>(vel.w.template cast<real>());
            const vec3<real> wc = vec3<real>(vel.p.template cast<real>());
            Eigen::Vector3d fw = Eigen::Vector3d::Zero(), tw = Eigen::Vector3d::Zero();
            w.next.clear();
            // the lane's mesh feature rides in b.k (meshes keep no candidate slots)
            auto flush = [&]() {
                flush_wall_lanes(b, ww, wc, fw, tw, [&](int q) {
                    mesh_contact_state e{id[b.i[q]], b.k[q], {}};
                    if constexpr (has_history) e.state = b.get_state(q);
                    w.next.push_back(e);
                });
            };
            b.n = 0;
            for (std::size_t ci = 0; ci < w.candidates.size(); ++ci) {
                const std::uint32_t i = w.candidates[ci];
                std::size_t nc = std::min(w.mesh.contacts(pose, w.triangles_of(ci), x[i].template cast<double>().eigen(),
                                                          double(r[i]), found),
                                          found.size());
                // a curved surface made of facets: a sphere in a shallow crease touches both
                // facets; contacts whose normals differ by less than 10 degrees are one contact
                // (the deepest), as on the smooth surface. Sharper corners keep each contact.
                for (std::size_t a = 0; a < nc; ++a)
                    for (std::size_t c = a + 1; c < nc;) {
                        if (dot(found[a].normal, found[c].normal) > 0.985) {
                            if (found[c].overlap > found[a].overlap) found[a] = found[c];
                            found[c] = found[--nc];
                        } else {
                            ++c;
                        }
                    }
                for (std::size_t c = 0; c < nc; ++c) {
                    const auto& h = found[c];
                    const int q = b.n++;
                    b.k[q] = h.feature;
                    put_wall_lane(b, q, i, vec3<real>(h.normal.template cast<real>()), real(h.distance),
                                  vec3<real>(h.point.template cast<real>()), wv, ww, wc);
                    // the history of this (particle, feature), if it touched at the last step
                    const auto it = std::lower_bound(w.history.begin(), w.history.end(), std::pair{id[i], h.feature},
                                                     [](const mesh_contact_state& a, const std::pair<std::uint64_t, std::uint32_t>& k) {
                                                         return a.id != k.first ? a.id < k.first : a.feature < k.second;
                                                     });
                    const bool fresh = !(it != w.history.end() && it->id == id[i] && it->feature == h.feature);
                    b.fresh[q] = fresh ? real(1) : real(0);
                    if constexpr (has_history) {
                        if (fresh) b.zero_state(q);
                        else b.put_state(q, it->state);
                    }
                    if (!uniform) b.put_coefficients(q, coeff(mat[i], w.material));
                    if (b.full()) flush();
                }
            }
            flush();
            std::sort(w.next.begin(), w.next.end(), [](const mesh_contact_state& a, const mesh_contact_state& c) {
                return a.id != c.id ? a.id < c.id : a.feature < c.feature;
            });
            w.history.swap(w.next);
            w.force = fw;
            w.torque = tw;  // about the point p of the velocity field (a planetary tool's axis point)
            w.power = -(fw.dot(vel.v) + tw.dot(vel.w));
        }
    }

    // ------------------------------------------------------------------ forces

    using batch_type = detail::contact_batch<law, real, rotating, has_history>;

    /// One particle-wall lane: particle i, wall normal n (towards the particle), distance of the
    /// centre from the surface, contact point cp on a wall moving as v + w x (x - c). The caller
    /// sets b.k, the history and the coefficients.
    void put_wall_lane(batch_type& b, int q, std::uint32_t i, const vec3<real>& n, real dist, const vec3<real>& cp,
                       const vec3<real>& wv, const vec3<real>& ww, const vec3<real>& wc) {
        const auto* v = store_.template data<field::velocity>();
        b.i[q] = i;
        b.dx[q] = n[0];
        b.dy[q] = n[1];
        b.dz[q] = n[2];
        b.d2[q] = dist;
        b.ri[q] = store_.template data<field::radius>()[i];
        b.imi[q] = store_.template data<field::inv_mass>()[i];
        const vec3<real> dv = v[i] - (wv + cross(ww, vec3<real>(cp - wc)));
        b.vx[q] = dv[0];
        b.vy[q] = dv[1];
        b.vz[q] = dv[2];
        if constexpr (rotating) {
            const auto* om = store_.template data<field::angular_velocity>();
            for (int c = 0; c < 3; ++c) b.wi[c][q] = om[i][c];
        }
    }

    /// Evaluates the filled wall lanes, applies force and torque to the particles, sums the
    /// reaction on the wall (torque about c) and hands each lane to `keep(q)` for its history.
    template <class Keep>
    void flush_wall_lanes(batch_type& b, const vec3<real>& ww, const vec3<real>& wc, Eigen::Vector3d& fw,
                          Eigen::Vector3d& tw, Keep&& keep) {
        if (b.n == 0) return;
        const real dt = real(*dt_);
        if (materials_.size() == 1) b.template evaluate_wall<true>(coeff_[0], ww, dt, velocity_lag);
        else b.template evaluate_wall<false>(coeff_[0], ww, dt, velocity_lag);
        const auto* x = store_.template data<field::position>();
        auto* f = store_.template data<field::force>();
        [[maybe_unused]] vec3<real>* tq = nullptr;  // in a local, as in flush()
        if constexpr (rotating) tq = store_.template data<field::torque>();
        // the wall's sums in locals (the same additions in the same order): through the
        // references every contact stored them, as f[i] might alias them, and on two threads
        // one thread's last wall shared a cache line with the other's first (drum10k)
        Eigen::Vector3d sf = fw, st = tw;
        for (int q = 0; q < b.n; ++q) {
            const std::uint32_t i = b.i[q];
            const vec3<real> fq(b.f[0][q], b.f[1][q], b.f[2][q]);
            f[i] += fq;
            const vec3<real> n(b.dx[q], b.dy[q], b.dz[q]);
            const vec3<real> arm = x[i] - b.d2[q] * n - wc;  // contact point - rotation centre
            vec3<real> twq = -cross(arm, fq);
            if constexpr (rotating) {
                tq[i] += vec3<real>(b.ti[0][q], b.ti[1][q], b.ti[2][q]);
                twq -= vec3<real>(b.tj[0][q], b.tj[1][q], b.tj[2][q]);
            }
            sf -= fq.template cast<double>().eigen();
            st += twq.template cast<double>().eigen();
            keep(q);
        }
        fw = sf;
        tw = st;
        b.n = 0;
    }

    /// First row of part `part` of `parts` contiguous ranges of rows [0, n) holding equal shares
    /// of the rows' work estimate (weigh_rows; of the list entries where there is none), or
    /// under thread_balance::measured the threads' shares_: the ranges the threaded pair and
    /// bridge passes own.
    std::size_t first_row_of(std::size_t part, std::size_t parts, std::size_t n) const noexcept {
        return row_cost_.size() == n + 1 ? share_bound(row_cost_, part, parts, n) : share_bound(pairs_.topo.row, part, parts, n);
    }
    /// The first of rows [0, n) of part `part` of `parts`, where prefix[i] is the work of rows
    /// [0, i): equal shares, or the threads' shares_ under thread_balance::measured.
    template <class Prefix>
    std::size_t share_bound(const Prefix& prefix, std::size_t part, std::size_t parts, std::size_t n) const noexcept {
        if (part == 0) return 0;
        if (part == parts) return n;
        auto want = std::uint64_t(prefix[n]) * part / parts;
        if (balance_ == thread_balance::measured && shares_.size() == parts) {
            double below = 0;
            for (std::size_t u = 0; u < part; ++u) below += shares_[u];
            want = std::uint64_t(double(prefix[n]) * below);
        }
        const auto b = std::size_t(std::lower_bound(prefix.begin(), prefix.begin() + std::ptrdiff_t(n), want) - prefix.begin());
        // at a multiple of split_align: a range then starts on a cache line of every column
        return std::min(n, (b + split_align / 2) / split_align * split_align);
    }
    /// Particles per step of the threads' splits: 8 vec3 of doubles fill 3 cache lines. A range
    /// from elsewhere made the advance's vector loads straddle lines: 4.7 against 2.7 ns a
    /// particle on settle10k (fused_steps).
    static constexpr std::size_t split_align = 8;

    /// d (x) f into the virial sum: d = x_i - x_j, f the force on i.
    static void add_virial(Eigen::Matrix3d& w, const vec3<double>& d, const vec3<double>& f) noexcept {
        for (int a = 0; a < 3; ++a)
            for (int c = 0; c < 3; ++c) w(a, c) += d[a] * f[c];
    }
    /// The threads' virial sums (zeroed for the next pass) into virial_: the contact pass's
    /// replace it, the bridge pass's are added and also kept as virial_wet_.
    void collect_virial(bool bridge_pass) requires periodic {
        Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
        for (auto& w : virial_threads_) {
            sum += w.value;
            w.value.setZero();
        }
        if (bridge_pass) {
            virial_wet_ = sum;
            virial_ += sum;
        } else {
            virial_ = sum;
        }
    }

    /// The list entries a thread's pair pass visits: those of its rows [lo, hi) whose gap at
    /// the last build was at most `bound` (>= reach_, so no other entry can touch), in row
    /// order, with their rows. Rows are gap-ordered, so each row contributes a prefix. Made
    /// again when reach_ passes `bound` (set active_margin skins above it: a list's life sees a
    /// few of these), when the rows change and after every list build (bound < 0).
    struct active_entries {
        uninitialized_vector<std::uint32_t> i, k;  ///< row and entry index, ascending in both
        uninitialized_vector<std::uint32_t> row_of;  ///< the row of each entry of rows [lo, hi)
        double bound = -1;
        std::size_t lo = 0, hi = 0;
        /// The first entry of the first row with an entry whose partner lies at or beyond hi
        /// (another thread's): the rows from there on are the range's surface (fused_steps).
        std::size_t surface = 0;
    };
    static constexpr double active_margin = 0.25;
    /// Scenes of at least this many particles prefetch the partners' lines in the pair pass
    /// (pair_rows): below it the columns stay in cache and the prefetches only cost.
    static constexpr std::size_t prefetch_min_particles = 32768;
    /// How many active entries ahead pair_rows prefetches the partner's position.
    static constexpr std::size_t prefetch_ahead = 32;
    /// How many active entries ahead a thread's pair pass asks for the lines of a partner that
    /// another thread advanced (pair_rows): such a line comes from the other core, 90-240 ns on
    /// this project's machine, while an entry costs about 3 ns. Asked for one by one as the scan
    /// nears them, the lines arrive while the scan works; asked for all at once before the pass
    /// (the previous way), the requests queued behind each other and the pass waited for them
    /// (settle10k, 2 threads: that thread's rows 96 -> 88 us a pass; performance.md §3).
    static constexpr std::size_t ghost_prefetch_ahead = 128;

    active_entries& active_for(std::size_t slot, std::size_t lo, std::size_t hi) {
        active_entries& a = active_[slot].value;
        if (reach_ <= a.bound && a.lo == lo && a.hi == hi) return a;
        const std::uint32_t* row = pairs_.topo.row.data();
        const float* gap = pairs_.gap.data();
        const double bound = search_type::every_step ? std::numeric_limits<double>::infinity()
                                                     : reach_ + active_margin * search_.skin();
        const float fb = float(bound);
        const std::uint32_t* partner = pairs_.topo.partner.data();
        // one flat, branch-free pass over the range's entries (every entry writes its slot, the
        // count advances for an active one: the rows are gap-ordered, so these are each row's
        // first entries); a loop per row that stopped at the first inactive entry mispredicted
        // its exit once a row: 119 us of each of settle10k's four recomputes a list
        const std::uint32_t e0 = row[lo], e1 = row[hi];
        if (a.bound < 0 || a.lo != lo || a.hi != hi) {  // a new list or range: the entries' rows
            a.row_of.resize(e1 - e0);
            for (std::size_t i = lo; i < hi; ++i) std::fill(a.row_of.begin() + (row[i] - e0), a.row_of.begin() + (row[i + 1] - e0), std::uint32_t(i));
        }
        a.i.resize(e1 - e0);
        a.k.resize(e1 - e0);
        std::uint32_t* ai = a.i.data();
        std::uint32_t* ak = a.k.data();
        const std::uint32_t* of = a.row_of.data();
        std::size_t n = 0, first_cross = std::numeric_limits<std::size_t>::max();
        for (std::uint32_t e = e0; e < e1; ++e) {
            ai[n] = of[e - e0];
            ak[n] = e;
            const bool on = gap[e] <= fb;
            if (on & (partner[e] >= hi)) first_cross = std::min(first_cross, n);
            n += std::size_t(on);
        }
        a.i.resize(n);
        a.k.resize(n);
        // the surface: from the first entry of the first row with an active entry beyond hi
        a.surface = std::min(first_cross, n);
        while (a.surface > 0 && a.surface < n && ai[a.surface - 1] == ai[a.surface]) --a.surface;
        a.bound = bound;
        a.lo = lo;
        a.hi = hi;
        return a;
    }
    void forget_active_entries() noexcept {
        for (auto& a : active_) a.value.bound = -1;
    }

    /// Share of a pair for a partner owned by another thread, applied after the barrier.
    struct cross_share {
        std::uint32_t j;
        vec3<real> f, tau;
    };

    /// Pair and wall forces. With threads, one parallel region: thread t owns a contiguous range
    /// of the (spatially sorted) particles holding its share of the rows' work estimate (pairs
    /// and wall candidates: weigh_rows). Pairs inside the range scatter directly; pairs whose
    /// partner lies beyond it (a surface) are set aside; each thread treats the wall candidates
    /// of its own range, and after a barrier applies the shares set aside for its particles. No
    /// atomics, a fixed order for a given thread count (and split: thread_balance).
    void contact_forces(double t) {
        const std::size_t n = store_.size();
        const std::size_t nw = walls_.size();
        if constexpr (periodic) {
            // the slots are zeroed by collect_virial after each pass; new ones here
            const std::size_t slots = std::size_t(std::max(1, max_threads()));
            if (virial_threads_.size() != slots) {
                virial_threads_.resize(slots);
                for (auto& w : virial_threads_) w.value.setZero();
            }
        }
        if (active_.size() < std::size_t(std::max(1, max_threads()))) active_.resize(std::size_t(std::max(1, max_threads())));
        if (!use_threads(n)) {
            if (batches_.empty()) batches_.emplace_back(std::make_unique<batch_type>());
            rows(0, n, n, *batches_[0], nullptr);
            if constexpr (periodic) collect_virial(false);
            wall_sums_.assign(nw, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
            wall_pass(0, n, t, *batches_[0], wall_sums_.data());
            collect_wall_sums(1);
            mesh_pass(t, *batches_[0]);
            return;
        }
        const std::size_t stride = prepare_threaded_pass();
        std::size_t used = 1;
        parallel_region([&](std::size_t id, std::size_t k) {
            if (id == 0) used = k;
            const auto start = clock::now();
            const std::size_t lo = first_row_of(id, k, n), hi = first_row_of(id + 1, k, n);
            cross_[id].value.clear();
            rows(lo, hi, hi, *batches_[id], &cross_[id].value);
            // the walls before the barrier: the split (weigh_rows) balances rows and walls
            // together, and only the other threads' shares wait for it
            wall_pass(lo, hi, t, *batches_[id], wall_sums_.data() + id * stride);
            const auto arrived = clock::now();
            team_barrier();
            const auto resumed = clock::now();
            apply_cross_shares(k, lo, hi);
            busy_[id].value = std::chrono::duration<double>((arrived - start) + (clock::now() - resumed)).count();
        });
        account_busy(used);
        if constexpr (periodic) collect_virial(false);
        collect_wall_sums(used);
        mesh_pass(t, *batches_[0]);
    }

    /// Steps [s0, steps) of run_fused in one parallel region, up to the first step after which
    /// the lists must be rebuilt (the rebuild's passes then run outside it) or the run's last;
    /// returns the number of steps done. Each step is contact_forces on threads followed, but
    /// in the run's last step, by the next step's advance, with no barrier: thread t treats
    /// first the rows of its range's surface (those with partners in higher ranges, next to its
    /// upper split after a sort: order_for_threads), sets its flag, then its other rows and its
    /// walls; it waits for the flags of the threads below it (their shares for its particles
    /// are complete, and they have read its particles), applies those shares and advances its
    /// own particles. So no thread waits for a slower one's whole pass, and the split balances
    /// the sum of contacts and advance. Between two steps thread 0 waits for the others' done
    /// flags, sums their results and moves the clock and the walls (advance_clock) while they
    /// wait for its word: one line each way. (A region per step also had each worker read the
    /// pass's closure and its captures again, lines thread 0 had just written: a chain of
    /// hand-offs between the cores before its first row.) The same arithmetic per particle as
    /// contact_forces then the advance; the sums over a particle's pairs come in another order.
    std::size_t fused_steps(std::size_t s0, std::size_t steps, clock::time_point& tick) {
        const std::size_t n = store_.size();
        const std::size_t nt = std::size_t(max_threads());
        if (active_.size() < nt) active_.resize(nt);
        const std::size_t stride = prepare_threaded_pass();
        if (moved_.size() < nt) moved_.resize(nt);
        if (surface_ready_count_ < nt) {
            surface_ready_ = std::make_unique<thread_slot<std::atomic<std::uint64_t>>[]>(nt);
            step_done_ = std::make_unique<thread_slot<std::atomic<std::uint64_t>>[]>(nt);
            surface_ready_count_ = nt;
        }
        const real dt = real(*dt_);
        const std::uint64_t first = fused_passes_ + 1;
        auto* ready = surface_ready_.get();
        auto* finished = step_done_.get();
        // thread 0's word after step `pass` (in its own done slot, which it does not use):
        // pass << 1 | stop
        auto& word = finished[0].value;
        std::size_t done = 0;
        const std::size_t nw = walls_.size();
        const std::pair<Eigen::Vector3d, Eigen::Vector3d> zero{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
        with_advance_hook([&](const auto& hook) {
            parallel_region([&](std::size_t id, std::size_t k) {
                const std::size_t lo = first_row_of(id, k, n), hi = first_row_of(id + 1, k, n);
                auto* sums = wall_sums_.data() + id * stride;
                for (std::size_t s = s0;; ++s) {
                    const std::uint64_t pass = first + (s - s0);
                    const bool advance = s + 1 < steps;
                    const auto start = clock::now();
                    std::fill(sums, sums + nw, zero);  // each thread its own row (its lines stay in its cache)
                    cross_[id].value.clear();
                    rows(lo, hi, hi, *batches_[id], &cross_[id].value, true,
                         [&] { ready[id].value.store(pass, std::memory_order_release); });
                    wall_pass(lo, hi, time_, *batches_[id], sums);
                    const auto arrived = clock::now();
                    for (std::size_t u = 0; u < id; ++u)
                        for (std::uint32_t spins = 0; ready[u].value.load(std::memory_order_acquire) < pass;) spin_pause(spins);
                    const auto resumed = clock::now();
                    apply_cross_shares(id, lo, hi);  // (the threads above have no shares for this range)
                    moved_[id].value = advance ? integrator::advance_part(store_, dt, hook, true, lo, hi) : real(0);
                    busy_[id].value = std::chrono::duration<double>((arrived - start) + (clock::now() - resumed)).count();
                    if (id != 0) {
                        finished[id].value.store(pass, std::memory_order_release);
                        std::uint64_t w;
                        for (std::uint32_t spins = 0; ((w = word.load(std::memory_order_acquire)) >> 1) != pass;) spin_pause(spins);
                        if (w & 1) return;
                        continue;
                    }
                    for (std::size_t u = 1; u < k; ++u)
                        for (std::uint32_t spins = 0; finished[u].value.load(std::memory_order_acquire) < pass;) spin_pause(spins);
                    decltype(magnitude_bits(real(0))) worst = 0;
                    for (std::size_t u = 0; u < k; ++u) {
                        const auto b = magnitude_bits(moved_[u].value);
                        worst = b > worst ? b : worst;
                    }
                    account_busy(k);
                    collect_wall_sums(k);
                    lap(tick, phase_.contacts);  // the advance inside is counted here (phase_times)
                    ++done;
                    bool stop = !advance;
                    if (!stop) {
                        stop = advance_clock(from_magnitude_bits<real>(worst), tick);
                        if (!stop) lap(tick, phase_.neighbours);
                    }
                    word.store(pass << 1 | std::uint64_t(stop), std::memory_order_release);
                    if (stop) return;
                }
            });
            return real(0);
        });
        fused_passes_ = first + done - 1;
        return done;
    }

    /// The per-thread buffers of a threaded contact pass (batches, shares, working times) for
    /// max_threads() threads, the wall sums zeroed; returns the wall sums' stride.
    std::size_t prepare_threaded_pass() {
        const std::size_t nt = std::size_t(max_threads());
        while (batches_.size() < nt) batches_.emplace_back(std::make_unique<batch_type>());
        cross_.resize(nt);
        if (busy_.size() < nt) busy_.resize(nt);
        const std::size_t stride = wall_sum_stride();
        wall_sums_.assign(nt * stride, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
        return stride;
    }

    /// The shares that threads [0, from) set aside for the particles [lo, hi), in thread order.
    void apply_cross_shares(std::size_t from, std::size_t lo, std::size_t hi) {
        auto* f = store_.template data<field::force>();
        [[maybe_unused]] vec3<real>* tq = nullptr;
        if constexpr (rotating) tq = store_.template data<field::torque>();
        for (std::size_t u = 0; u < from; ++u)
            for (const auto& c : cross_[u].value)
                if (c.j >= lo && c.j < hi) {
                    f[c.j] -= c.f;
                    if constexpr (rotating) tq[c.j] += c.tau;
                }
    }

    /// A threaded pass's working times (busy_ of its `used` threads) into the phase times and,
    /// under thread_balance::measured, the sums since the last build.
    void account_busy(std::size_t used) {
        double most = 0, sum = 0;
        const bool measuring = busy_sum_.size() == used;
        for (std::size_t u = 0; u < used; ++u) {
            most = std::max(most, busy_[u].value);
            sum += busy_[u].value;
            if (measuring) busy_sum_[u] += busy_[u].value;
        }
        phase_.contact_busy_max += most;
        phase_.contact_busy_mean += sum / double(used);
    }

    /// Every wall's candidates among the particles [lo, hi).
    void wall_pass(std::size_t lo, std::size_t hi, double t, batch_type& b, std::pair<Eigen::Vector3d, Eigen::Vector3d>* sums) {
        for (std::size_t w = 0; w < walls_.size(); ++w) {
            const auto& ref = walls_[w];
            auto run = [&](auto& wall) {
                const auto& p = wall.list.particle;
                const std::size_t q0 = std::size_t(std::lower_bound(p.begin(), p.end(), std::uint32_t(lo)) - p.begin());
                const std::size_t q1 = std::size_t(std::lower_bound(p.begin(), p.end(), std::uint32_t(hi)) - p.begin());
                wall_rows(wall, t, q0, q1, b, sums[w].first, sums[w].second);
            };
            if (ref.k == kind::plane) run(planes_[ref.index]);
            else if (ref.k == kind::cylinder) run(cylinders_[ref.index]);  // meshes: mesh_pass()
        }
    }

    /// The distance between two threads' rows of wall_sums_: a gap of two (96 bytes) after each
    /// thread's walls, so that no cache line holds two threads' sums.
    std::size_t wall_sum_stride() const noexcept { return walls_.size() + 2; }

    void collect_wall_sums(std::size_t threads) {
        const std::size_t nw = walls_.size();
        const std::size_t stride = wall_sum_stride();  // one thread: only row 0 is read
        for (std::size_t w = 0; w < nw; ++w) {
            Eigen::Vector3d fs = Eigen::Vector3d::Zero(), ts = Eigen::Vector3d::Zero();
            for (std::size_t t = 0; t < threads; ++t) {
                fs += wall_sums_[t * stride + w].first;
                ts += wall_sums_[t * stride + w].second;
            }
            const auto& ref = walls_[w];
            if (ref.k == kind::mesh) continue;  // summed by mesh_pass()
            auto& e = ref.k == kind::plane ? planes_[ref.index].force : cylinders_[ref.index].force;
            auto& tq = ref.k == kind::plane ? planes_[ref.index].torque : cylinders_[ref.index].torque;
            e = fs;
            tq = ts;
        }
    }

    /// Sets a list entry's closed byte to `touching` and returns 1 if the contact has just closed
    /// (touching now, open at the last evaluation), else 0 (pair_rows, wall_rows). In integer
    /// arithmetic: written as `touching && !closed` it compiled to two branches on `closed`, as
    /// unpredictable as the touching test. The byte is written only when it changes, a branch
    /// that is predictable (a contact opens or closes seldom): a list holds the threads' entries
    /// side by side, and the line at each split, written every step, went back and forth
    /// between the cores (settle10k, two threads, 200 ns hand-off: thread 1's walls 8.8-9.1 ->
    /// 8.4-8.6 us a step).
    static unsigned close_entry(std::uint8_t& closed, bool touching) noexcept {
        const unsigned t = unsigned(touching), was = closed;
        if (t != was) closed = std::uint8_t(t);
        return t & (1u ^ was);
    }

    /// The pair rows, with the cores as the dry law's spheres of suspension pairs where the
    /// films are layers (film_contact::layer); a scene without suspensions compiles one kind.
    /// `surface_first`: the rows from the range's surface on first (active_entries::surface),
    /// then surface_done(), then the others (fused_steps); else in order, and surface_done() at
    /// the end.
    template <class Done = void (*)()>
    void rows(std::size_t i0, std::size_t i1, std::size_t own, batch_type& b, std::vector<cross_share>* cross,
              bool surface_first = false, Done&& surface_done = [] {}) {
        if constexpr (suspensions)
            if (core_contacts_) return pair_rows<true, false>(i0, i1, own, b, cross, surface_first, surface_done);
        if (store_.size() >= prefetch_min_particles) return pair_rows<false, true>(i0, i1, own, b, cross, surface_first, surface_done);
        pair_rows<false, false>(i0, i1, own, b, cross, surface_first, surface_done);
    }
    /// True where i and j are both suspension particles (their dry law sees the cores).
    bool suspension_pair_of(const std::uint8_t* st, std::size_t i, std::size_t j) const noexcept {
        constexpr auto susp = std::uint8_t(liquid::state::suspension);
        return st[i] == susp && st[j] == susp;
    }

    /// Rows [i0, i1): gathers touching pairs into the batch, evaluates full batches, scatters.
    /// The compaction is branch-free (every entry writes its lane, the count advances only when
    /// it touches: the touching test is unpredictable); the rest of a lane is gathered once the
    /// batch is full, for touching pairs only. Partners at or beyond `own` go to `cross`.
    /// `Prefetch`: each active entry asks for its partner's velocity, angular velocity, force and
    /// torque lines and for its own history, which complete_lanes and flush use once the batch
    /// is full, and for the position of the partner prefetch_ahead entries on (settle100k: the
    /// partner lines made the contact phase 8 % faster, the history and the position ahead a
    /// further 23 %; settle10k, whose columns fit in cache: 4-7 % slower, hence
    /// prefetch_min_particles).
    template <bool Cores, bool Prefetch, class Done>
    void pair_rows(std::size_t i0, std::size_t i1, std::size_t own, batch_type& b, std::vector<cross_share>* cross,
                   bool surface_first, Done& surface_done) {
        const auto* x = store_.template data<field::position>();
        const auto* r = store_.template data<field::radius>();
        [[maybe_unused]] const real* core = nullptr;
        [[maybe_unused]] const std::uint8_t* st = nullptr;
        if constexpr (Cores) {
            core = store_.template data<field::core_radius>();
            st = store_.template data<field::moisture_state>();
        }
        const std::uint32_t* partner = pairs_.topo.partner.data();
        std::uint8_t* closed = pairs_.closed.data();
        [[maybe_unused]] const std::uint8_t* img = pairs_.topo.image.data();
        const bool uniform = materials_.size() == 1;
        // the entries that can touch, in row order (active_entries): one flat loop with no
        // per-row exit (whose unpredictable trip count cost more than the pairs it skipped)
        const active_entries& act = active_for(std::size_t(thread_id()), i0, i1);
        const std::uint32_t* ai = act.i.data();
        const std::uint32_t* ak = act.k.data();
        const std::size_t m = act.i.size();
        int n = 0;  // lanes filled; a local, not b.n, so that it stays in a register
        [[maybe_unused]] const auto* v = store_.template data<field::velocity>();
        [[maybe_unused]] const auto* f = store_.template data<field::force>();
        [[maybe_unused]] const vec3<real>* w = nullptr;
        [[maybe_unused]] const vec3<real>* tq = nullptr;
        if constexpr (rotating) {
            w = store_.template data<field::angular_velocity>();
            tq = store_.template data<field::torque>();
        }
        [[maybe_unused]] const char* state = nullptr;
        if constexpr (has_history) state = reinterpret_cast<const char*>(pairs_.state.data());
        // partners at or beyond `own` were advanced by another thread: their lines are fetched
        // ghost_prefetch_ahead entries before they are needed (a loop-invariant test: false on
        // one thread and for the last thread's rows, which have no such partners)
        const bool ghosts = cross != nullptr && own < store_.size();
        // two parts, [qs, m) then [0, qs): with surface_first the surface's rows come first
        const std::size_t qs = surface_first ? act.surface : 0;
        for (int part = 0; part < 2; ++part) {
        const std::size_t qa = part == 0 ? qs : 0, qb = part == 0 ? m : qs;
        for (std::size_t q = qa; q < qb; ++q) {
            const std::uint32_t i = ai[q], k = ak[q];
            const std::uint32_t j = partner[k];
            if (ghosts && q + ghost_prefetch_ahead < qb) {
                const std::uint32_t ja = partner[ak[q + ghost_prefetch_ahead]];
                if (ja >= own) {
                    WETDEM_PREFETCH(x + ja, 0);
                    WETDEM_PREFETCH(v + ja, 0);
                    if constexpr (rotating) WETDEM_PREFETCH(w + ja, 0);
                }
            }
            if constexpr (Prefetch) {
                // the position of the partner prefetch_ahead entries on, and this entry's history
                // (both its lines: it is read by complete_lanes and written by flush)
                if (q + prefetch_ahead < qb) WETDEM_PREFETCH(x + partner[ak[q + prefetch_ahead]], 0);
                if constexpr (has_history) {
                    WETDEM_PREFETCH(state + std::size_t(k) * sizeof(state_type), 1);
                    WETDEM_PREFETCH(state + std::size_t(k) * sizeof(state_type) + (sizeof(state_type) - 1), 1);
                }
            }
            vec3<real> d = x[i] - x[j];
            if constexpr (periodic) d -= image_shift_[img[k]];
            real rs = r[i] + r[j];
            if constexpr (Cores)
                if (suspension_pair_of(st, i, j)) rs = core[i] + core[j];
            const real d2 = d.squaredNorm();
            const bool touching = d2 < rs * rs;
            if constexpr (Prefetch) {
                WETDEM_PREFETCH(v + j, 0);
                WETDEM_PREFETCH(f + j, 1);
                if constexpr (rotating) {
                    WETDEM_PREFETCH(w + j, 0);
                    WETDEM_PREFETCH(tq + j, 1);
                }
            }
            b.i[n] = i;
            b.j[n] = j;
            b.k[n] = k;
            b.dx[n] = d[0];
            b.dy[n] = d[1];
            b.dz[n] = d[2];
            b.d2[n] = d2;
            b.fresh[n] = real(int(close_entry(closed[k], touching)));
            n += int(touching);
            if (n == batch_type::size) {
                b.n = n;
                complete_lanes<Cores>(b, uniform);
                flush(b, uniform, own, cross);
                n = 0;
            }
        }
        b.n = n;
        complete_lanes<Cores>(b, uniform);
        flush(b, uniform, own, cross);
        n = 0;
        if (part == 0) surface_done();
        }
    }

    /// The per-particle data, history and coefficients of every lane of the batch (Cores: the
    /// core radii for a suspension pair).
    template <bool Cores>
    void complete_lanes(batch_type& b, bool uniform) {
        const auto* v = store_.template data<field::velocity>();
        const auto* r = store_.template data<field::radius>();
        const auto* im = store_.template data<field::inv_mass>();
        const auto* mat = store_.template data<field::material>();
        // every column and table the loop reads, in locals: a member read in the loop would be
        // a load from the scene object each time (the thread that runs it may not own its line)
        [[maybe_unused]] const std::uint8_t* st = nullptr;
        [[maybe_unused]] const real* core = nullptr;
        if constexpr (Cores) {
            st = store_.template data<field::moisture_state>();
            core = store_.template data<field::core_radius>();
        }
        [[maybe_unused]] const vec3<real>* w = nullptr;
        if constexpr (rotating) w = store_.template data<field::angular_velocity>();
        [[maybe_unused]] const state_type* state = nullptr;
        if constexpr (has_history) state = pairs_.state.data();
        [[maybe_unused]] const std::uint8_t* img = nullptr;
        if constexpr (periodic) img = pairs_.topo.image.data();
        const int n = b.n;
        for (int q = 0; q < n; ++q) {
            const std::uint32_t i = b.i[q], j = b.j[q], k = b.k[q];
            b.ri[q] = r[i];
            b.rj[q] = r[j];
            if constexpr (Cores)
                if (suspension_pair_of(st, i, j)) {
                    b.ri[q] = core[i];
                    b.rj[q] = core[j];
                }
            b.imi[q] = im[i];
            b.imj[q] = im[j];
            vec3<real> dv = v[i] - v[j];
            if constexpr (periodic) dv -= image_velocity_[img[k]];
            b.vx[q] = dv[0];
            b.vy[q] = dv[1];
            b.vz[q] = dv[2];
            if constexpr (rotating)
                for (int c = 0; c < 3; ++c) {
                    b.wi[c][q] = w[i][c];
                    b.wj[c][q] = w[j][c];
                }
            if constexpr (has_history) {
                if (b.fresh[q] != real(0)) b.zero_state(q);
                else b.put_state(q, state[k]);
            }
            if (!uniform) b.put_coefficients(q, coeff(mat[i], mat[j]));
        }
    }

    void flush(batch_type& b, bool uniform, std::size_t own, std::vector<cross_share>* cross) {
        const int n = b.n;
        if (n == 0) return;
        const real dt = real(*dt_);
        if (uniform) b.template evaluate<true>(coeff_[0], dt, velocity_lag);
        else b.template evaluate<false>(coeff_[0], dt, velocity_lag);
        auto* f = store_.template data<field::force>();
        [[maybe_unused]] vec3<real>* tq = nullptr;
        if constexpr (rotating) tq = store_.template data<field::torque>();
        [[maybe_unused]] state_type* state = nullptr;
        if constexpr (has_history) state = pairs_.state.data();
        [[maybe_unused]] Eigen::Matrix3d* virial = nullptr;
        if constexpr (periodic) virial = &virial_threads_[std::size_t(thread_id())].value;
        for (int q = 0; q < n; ++q) {
            const std::uint32_t i = b.i[q], j = b.j[q], k = b.k[q];
            const vec3<real> fq(b.f[0][q], b.f[1][q], b.f[2][q]);
            vec3<real> tjq;
            f[i] += fq;
            if constexpr (periodic) add_virial(*virial, vec3<double>(double(b.dx[q]), double(b.dy[q]), double(b.dz[q])), fq.template cast<double>());
            if constexpr (rotating) {
                tq[i] += vec3<real>(b.ti[0][q], b.ti[1][q], b.ti[2][q]);
                tjq = vec3<real>(b.tj[0][q], b.tj[1][q], b.tj[2][q]);
            }
            if (j < own) {
                f[j] -= fq;
                if constexpr (rotating) tq[j] += tjq;
            } else {
                cross->push_back({j, fq, tjq});
            }
            if constexpr (has_history) state[k] = b.get_state(q);
        }
        b.n = 0;
    }

    /// Candidates [q0, q1) of wall w: touching ones gathered into the batch, evaluated, scattered;
    /// the reaction force and torque (about the wall's rotation centre) summed into fw, tw.
    /// The compaction is branch-free, as in pair_rows: every candidate writes its lane, the count
    /// advances only when it touches; the rest of a lane is filled once the batch is full.
    template <class W>
    void wall_rows(W& w, double t, std::size_t q0, std::size_t q1, batch_type& b, Eigen::Vector3d& fw,
                   Eigen::Vector3d& tw) {
        const auto* x = store_.template data<field::position>();
        const auto* r = store_.template data<field::radius>();
        const auto pose = w.shape.template pose<real>();
        const vec3<real> wv = w.motion.v.template cast<real>();
        const vec3<real> ww = w.motion.w.template cast<real>();
        const vec3<real> wc = w.motion.centre(t).template cast<real>();
        const std::uint32_t* cand = w.list.particle.data();
        std::uint8_t* closed = w.list.closed.data();
        auto flush = [&](int n) {
            b.n = n;
            complete_wall_lanes(w, pose, b, wv, ww, wc);
            flush_wall_lanes(b, ww, wc, fw, tw, [&](int q) {
                if constexpr (has_history) w.list.state[b.k[q]] = b.get_state(q);
            });
        };
        int n = 0;  // lanes filled
        for (std::size_t qq = q0; qq < q1; ++qq) {
            const std::uint32_t i = cand[qq];
            const real dist = pose.distance(x[i]);
            const bool touching = dist < r[i];  // a NaN distance does not touch (the state check reports it)
            b.i[n] = i;
            b.k[n] = std::uint32_t(qq);
            b.d2[n] = dist;
            b.fresh[n] = real(int(close_entry(closed[qq], touching)));
            n += int(touching);
            if (n == batch_type::size) {
                flush(n);
                n = 0;
            }
        }
        flush(n);
    }

    /// The normal, contact point, particle data, history and coefficients of the wall lanes
    /// [0, b.n) that wall_rows compacted (b.i, b.k, b.d2 = distance, b.fresh set).
    template <class W, class Pose>
    void complete_wall_lanes(W& w, const Pose& pose, batch_type& b, const vec3<real>& wv, const vec3<real>& ww,
                             const vec3<real>& wc) {
        const auto* x = store_.template data<field::position>();
        const auto* mat = store_.template data<field::material>();
        const bool uniform = materials_.size() == 1;
        for (int q = 0; q < b.n; ++q) {
            const std::uint32_t i = b.i[q], k = b.k[q];
            const real dist = b.d2[q];
            const vec3<real> nrm = pose.normal(x[i]);
            put_wall_lane(b, q, i, nrm, dist, vec3<real>(x[i] - dist * nrm), wv, ww, wc);
            if constexpr (has_history) {
                if (b.fresh[q] != real(0)) b.zero_state(q);
                else b.put_state(q, w.list.state[k]);
            }
            if (!uniform) b.put_coefficients(q, coeff(mat[i], w.material));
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
    /// A mesh wall: body-frame mesh, motion since `base` (the pose when the motion was set),
    /// candidate particles near it at the last build, and contact histories keyed by
    /// (particle id, mesh feature): a sorted vector, rebuilt every step.
    struct mesh_contact_state {
        std::uint64_t id;
        std::uint32_t feature;
        state_type state;
    };
    struct mesh_bridge {  ///< scratch of the mesh bridge pass
        std::uint64_t id;
        double volume;
        std::uint32_t particle;
    };
    /// A thread's part of one wall's bridges: sums, ruptured and formed bridges, the kept mesh
    /// bridges, the old mesh bridges visited.
    struct wall_slot {
        Eigen::Vector3d fw = Eigen::Vector3d::Zero(), tw = Eigen::Vector3d::Zero();
        std::vector<std::pair<std::uint32_t, double>> freed;
        std::vector<wall_forming> forming;
        std::vector<mesh_bridge> next;
        std::size_t visited = 0;
    };
    std::vector<thread_slot<wall_slot>> wall_slots_;
    /// body(slot, q0, q1) over [0, n): one contiguous chunk per thread, in thread order, or all
    /// of it in slot 0 (the slots are emptied first).
    template <class Body>
    void over_wall_chunks(std::size_t n, bool threaded, Body&& body) {
        const std::size_t nt = threaded ? std::size_t(max_threads()) : 1;
        if (wall_slots_.size() < nt) wall_slots_.resize(nt);
        for (auto& t : wall_slots_) {
            t.value.fw.setZero();
            t.value.tw.setZero();
            t.value.freed.clear();
            t.value.forming.clear();
            t.value.next.clear();
            t.value.visited = 0;
        }
        if (!threaded) return body(wall_slots_[0].value, std::size_t(0), n);
        parallel_region([&](std::size_t id, std::size_t k) { body(wall_slots_[id].value, n * id / k, n * (id + 1) / k); });
    }
    /// The slots joined in thread order (= list order): the freed and formed bridges appended to
    /// the pass's lists, the kept mesh bridges to `next`; returns the sums.
    struct wall_sums {
        Eigen::Vector3d fw = Eigen::Vector3d::Zero(), tw = Eigen::Vector3d::Zero();
        std::size_t visited = 0;
    };
    wall_sums join_wall_slots(std::vector<mesh_bridge>* next = nullptr) {
        wall_sums all;
        for (auto& t : wall_slots_) {
            all.fw += t.value.fw;
            all.tw += t.value.tw;
            all.visited += t.value.visited;
            freed_walls_.insert(freed_walls_.end(), t.value.freed.begin(), t.value.freed.end());
            wall_forming_.insert(wall_forming_.end(), t.value.forming.begin(), t.value.forming.end());
            if (next) next->insert(next->end(), t.value.next.begin(), t.value.next.end());
        }
        return all;
    }
    struct mesh_wall {
        geometry::triangle_mesh mesh;
        geometry::motion_si motion;
        std::uint16_t material;
        geometry::rigid_transform base{geometry::rigid_transform::identity()};
        std::vector<std::uint32_t> candidates{};
        /// The triangles each candidate may touch before the next build: tris[tri_begin[c] ..
        /// tri_begin[c + 1]) for candidate c.
        std::vector<std::uint32_t> tri_begin{0}, tris{};
        std::span<const std::uint32_t> triangles_of(std::size_t c) const {
            return {tris.data() + tri_begin[c], tri_begin[c + 1] - tri_begin[c]};
        }
        geometry::rigid_transform built{geometry::rigid_transform::identity()};
        std::vector<mesh_contact_state> history{}, next{};
        std::vector<std::uint64_t> bridged{};  ///< ids of particles bridged to it (sorted)
        std::vector<double> bridge_volume{};   ///< the liquid each of those bridges holds (m^3)
        std::vector<mesh_bridge> bridged_next{};  ///< scratch of the mesh bridge pass
        std::string name{};
        Eigen::Vector3d force{Eigen::Vector3d::Zero()}, torque{Eigen::Vector3d::Zero()};
        std::optional<geometry::planetary_si> planet{};  ///< a planetary tool instead of `motion`
        double power = 0;                                ///< delivered by the wall (W), last step
        geometry::rigid_transform pose(double t) const {
            return (planet ? planet->pose(t) : geometry::pose_at(motion, t)) * base;
        }
        geometry::rigid_velocity velocity(double t) const {
            return planet ? planet->velocity_field(t) : geometry::velocity_at(motion, t);
        }
    };
    std::vector<mesh_wall> meshes_;
    std::vector<wall_ref> walls_;
    pair_list<state_type, has_history, bridges> pairs_;
    pair_topology fresh_;
    std::vector<std::uint32_t> fresh_walls_;
    std::vector<thread_slot<build_slot>> build_slots_;  ///< after_build()
    /// curve_order(): each thread's lowest corner and largest radius, its part's keys, and
    /// those keys by bucket
    struct sort_slot {
        Eigen::Vector3d lo;
        double rmax;
        std::vector<sort_key> keys, sample, scratch;
        std::vector<std::vector<sort_key>> to;
        std::uint64_t bits;  ///< every bit its part's codes set
    };
    static constexpr std::size_t sort_sample = 16;  ///< curve_order(): one key in 16 sets the buckets
    std::vector<thread_slot<sort_slot>> sort_slots_;
    std::vector<sort_key> sorted_keys_;  ///< curve_order()
    std::vector<std::pair<std::uint32_t, std::uint32_t>> oft_pairs_;  ///< order_for_threads()
    std::vector<float> gap_scratch_;
    std::vector<thread_slot<double>> busy_;  ///< each thread's working seconds in the last threaded contact pass
    thread_balance balance_ = thread_balance::fixed;
    std::vector<double> shares_{1.0};   ///< the threads' shares of the rows' work (update_thread_shares)
    std::vector<double> busy_sum_;      ///< each thread's contact-pass working seconds since the last build
    std::vector<std::uint64_t> row_cost_;  ///< prefix of the rows' work estimate (weigh_rows); empty: by entries
    std::vector<thread_slot<std::uint64_t>> range_costs_;  ///< weigh_rows: each thread's part's sum
    std::vector<std::uint64_t> row_work_;  ///< each row's work estimate at the build (order_rows_by_gap)
    phase_times phase_{};
    rebuild_count rebuild_causes_{};
    double mesh_seconds_ = 0;
    // the periodic box (boundary::lees_edwards): its state, the images' shifts at the present
    // offset, the offset's slide since the last build, the threads' virial sums
    periodic_box box_{};
    bool box_set_ = false, force_rebuild_ = false;
    double build_time_ = 0;      ///< when the lists were built (the streaming displacement's start)
    double stream_reach_ = 0;    ///< D: the largest y distance of two particles that can meet
    double stream_closing_ = 0;  ///< gammadot D (t - build_time_)
    std::array<vec3<real>, 27> image_shift_{}, image_velocity_{};
    neighbour::periodic_cells periodic_search_;
    Eigen::Matrix3d virial_ = Eigen::Matrix3d::Zero(), virial_wet_ = Eigen::Matrix3d::Zero();
    std::vector<thread_slot<Eigen::Matrix3d>> virial_threads_;
    double reach_ = 0;  ///< twice the largest displacement since the last build
    double growth_ = 0;  ///< largest radius growth since the last build (bounded sum over passes)
    [[no_unique_address]] transfer::engine<transfer_type, real> wet_{};
    wet_contact::parameters_si bridge_ = wet_contact::parameters_si::from({});
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> wall_sums_;  ///< (force, torque) per thread and wall
    Eigen::Vector3d box_lo_{Eigen::Vector3d::Zero()}, box_hi_{Eigen::Vector3d::Zero()};
    std::size_t sort_interval_ = 10;
    static constexpr std::uint8_t thread_layers = 3;
    std::vector<std::unique_ptr<batch_type>> batches_;
    std::vector<thread_slot<active_entries>> active_;  ///< per thread (active_for)
    std::vector<thread_slot<std::vector<cross_share>>> cross_;
    // fused_steps: each thread's flags (the pass whose surface rows it has done, the pass it
    // has done; thread 0's slot of the latter holds its word to the others), each thread's
    // advance's result
    std::unique_ptr<thread_slot<std::atomic<std::uint64_t>>[]> surface_ready_, step_done_;
    std::size_t surface_ready_count_ = 0;
    std::uint64_t fused_passes_ = 0;
    std::vector<thread_slot<real>> moved_;
    search_type search_{};
    Eigen::Vector3d gravity_{Eigen::Vector3d::Zero()};
    std::optional<double> dt_;
    time_step_check dt_check_ = time_step_check::enforce;
    double max_initial_overlap_ = 0.05;
    double time_ = 0;
    std::size_t steps_ = 0, rebuilds_ = 0;
    std::uint64_t next_id_ = 0;
    bool prepared_ = false;
    bool finish_deferred_ = false;  ///< the last step left its closing half kick to the next
};

}  // namespace wetdem
