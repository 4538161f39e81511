// Checkpoint and resume (io/checkpoint.hpp): a run stopped after N steps, written out, read into
// a newly built scene and continued for N steps ends bit for bit where the uninterrupted run
// (the same run() calls on one scene) ends, dry and wet; files and scenes that do not fit are
// errors naming the file or what differs.
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <wetdem/io/checkpoint.hpp>
#include <wetdem/wetdem.hpp>

#include "errors.hpp"

using namespace wetdem;
namespace u = wetdem::units;

namespace {
std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("wetdem_test_checkpoint_" + name)).string();
}

/// Every column of two scenes equal byte for byte; returns the names of those that differ.
template <class Scene>
std::string differing_columns(const Scene& a, const Scene& b) {
    std::string out;
    if (a.size() != b.size()) return "particle count " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
    b.particles().for_each_column([&](auto tag, const auto& cb) {
        using F = decltype(tag);
        const auto& ca = a.particles().template column<F>();
        if (ca.size() != cb.size() || std::memcmp(ca.data(), cb.data(), ca.size() * sizeof(ca[0])) != 0)
            out += std::string(out.empty() ? "" : ", ") + F::name;
    });
    return out;
}
std::string file_bytes(const std::string& path) {
    std::ifstream is(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(is), std::istreambuf_iterator<char>()};
}
/// Read back and written again, a checkpoint is the same file; and two scenes in the same state
/// write the same file (every piece of saved state equal, not only the columns compared here).
template <class Scene>
void check_round_trip(const Scene& resumed, const std::string& original) {
    const std::string again = original + ".again";
    io::save_checkpoint(resumed, again);
    CHECK(file_bytes(again) == file_bytes(original));
    std::remove(again.c_str());
}
template <class Scene>
void check_same_files(const Scene& a, const Scene& c, const std::string& path) {
    io::save_checkpoint(a, path + ".a");
    io::save_checkpoint(c, path + ".c");
    const auto fa = file_bytes(path + ".a");
    CHECK(fa.size() > 1000);
    CHECK(fa == file_bytes(path + ".c"));
    std::remove((path + ".a").c_str());
    std::remove((path + ".c").c_str());
}
template <class V>
bool same_bytes(const V& a, const V& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}
/// The pair list (topology, flags, histories, gaps) equal byte for byte.
template <class Scene>
void check_same_pairs(const Scene& a, const Scene& b) {
    const auto &pa = a.pairs(), &pb = b.pairs();
    CHECK(same_bytes(pa.topo.row, pb.topo.row));
    CHECK(same_bytes(pa.topo.partner, pb.topo.partner));
    CHECK(same_bytes(pa.closed, pb.closed));
    // the history of the closed entries (an open entry's slot is never read)
    bool same_history = pa.state.size() == pb.state.size();
    for (std::size_t k = 0; same_history && k < pa.state.size(); ++k)
        if (pa.closed[k]) same_history = std::memcmp(&pa.state[k], &pb.state[k], sizeof(pa.state[k])) == 0;
    CHECK(same_history);
    CHECK(same_bytes(pa.bridged, pb.bridged));
    CHECK(same_bytes(pa.bridge_volume, pb.bridge_volume));
    CHECK(same_bytes(pa.gap, pb.gap));
}
template <class Scene>
void check_same_walls(const Scene& a, const Scene& b) {
    for (std::uint32_t w = 0; w < a.wall_count(); ++w) {
        const wall_id id{w};
        const Eigen::Vector3d fa = a.wall_force(id).si(), fb = b.wall_force(id).si();
        const Eigen::Vector3d ta = a.wall_torque(id).si(), tb = b.wall_torque(id).si();
        CHECK(std::memcmp(fa.data(), fb.data(), sizeof(double) * 3) == 0);
        CHECK(std::memcmp(ta.data(), tb.data(), sizeof(double) * 3) == 0);
        CHECK(a.wall_power(id).value() == b.wall_power(id).value());
    }
}

// ---------------------------------------------------------------- a dry drum
using dry_scene = scene<contact::hertz_mindlin<contact::rolling::epsd>>;

/// Glass beads in the closed test drum (a mesh turning about z) under a plane lid; the lid
/// starts moving (set_wall_motion) at half time, which the checkpoint has to carry.
std::unique_ptr<dry_scene> dry_drum() {
    auto s = std::make_unique<dry_scene>();
    const auto glass = s->add_material({2500.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, 0.3, "glass"});
    const auto steel = s->add_material({7800.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, 0.3, "steel"});
    s->set_default_interaction({.restitution = 0.5, .friction = 0.5, .rolling_friction = 0.05});
    s->set_gravity(u::xyz(0.0, -9.81, 0.0) * u::metres_per_second_squared);
    s->add_wall(geometry::read_stl(WETDEM_MESH_DIR "/test_drum.stl"), steel,
                {{}, u::xyz(0.0, 0.0, 8.0) * u::radians_per_second, {}}, "drum");
    s->add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.03) * u::metres, u::xyz(0.0, 0.0, -1.0)}, glass, {}, "lid");
    for (int k = 0; k < 60; ++k)  // near the bottom of the drum: contacts within a few thousand steps
        s->add_particle({u::xyz(-0.0217 + 0.0062 * (k % 8), -0.035 + 0.0065 * (k / 8 % 2), 0.004 + 0.0065 * (k / 16)) * u::metres,
                         3e-3 * u::metres, glass, u::xyz(0.0, -0.1, 0.0) * u::metres_per_second});
    s->set_time_step(0.2 * s->critical_time_step());
    return s;
}
void lid_moves(dry_scene& s) { s.set_wall_motion(wall_id{1}, {u::xyz(0.0, 0.0, -0.02) * u::metres_per_second}); }

// ---------------------------------------------------------------- a wet box with water added
using wet_scene = scene<contact::hertz_mindlin<>, transfer::paper_model<2>, wet_contact::liquid_bridges>;

/// A layer of gravel on a floor in a box; water droplets rain on it from t = 0 and soak in
/// (droplets inserted and emptied ones removed on both sides of the checkpoint).
std::unique_ptr<wet_scene> wet_box() {
    auto s = std::make_unique<wet_scene>();
    const double r = 1e-3, side = 12 * r;
    const auto gravel = s->add_material({2650.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.25, "gravel"});
    const auto water = s->add_material({998.0 * u::kilograms_per_cubic_metre, 1e5 * u::pascals, 0.45, "water"});
    const auto steel = s->add_material({7800.0 * u::kilograms_per_cubic_metre, 5e7 * u::pascals, 0.3, "box"});
    s->set_default_interaction({.restitution = 0.3, .friction = 0.5});
    s->set_gravity(u::xyz(0.0, 0.0, -9.81) * u::metres_per_second_squared);
    s->add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, steel);
    s->add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(1.0, 0.0, 0.0)}, steel);
    s->add_wall(geometry::plane{u::xyz(side, 0.0, 0.0) * u::metres, u::xyz(-1.0, 0.0, 0.0)}, steel);
    s->add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 1.0, 0.0)}, steel);
    s->add_wall(geometry::plane{u::xyz(0.0, side, 0.0) * u::metres, u::xyz(0.0, -1.0, 0.0)}, steel);
    s->set_liquids(liquid::water_cement_model());
    transfer::parameters tp;
    tp.adhesion_volume = 1.5e-10 * u::cubic_metres;  // more than a droplet: emptied at first touch
    tp.exchange_fraction = 0.05 * u::si::hertz;
    tp.reference_shear_rate = 10.0 * u::si::hertz;
    tp.equalisation_rate = 1.0 * u::si::hertz;
    s->set_transfer(tp);
    s->set_transfer_interval(2);
    s->set_absorption(gravel, {1e-9 * u::square_metres, liquid::gravel_example(), r * u::metres});
    for (int k = 0; k < 50; ++k)
        s->add_particle({u::xyz(1.2e-3 + 2.4e-3 * (k % 5), 1.2e-3 + 2.4e-3 * (k / 5 % 5), 1.001e-3 + 2.4e-3 * (k / 25)) * u::metres,
                         r * u::metres, gravel});
    transfer::injector<2> in;
    in.region_lo = u::xyz(2e-3, 2e-3, 5.5e-3) * u::metres;
    in.region_hi = u::xyz(10e-3, 10e-3, 7e-3) * u::metres;
    in.flow_rate = units::flow_rate{2e-9 / 0.1 * 1000.0 * u::litres_per_second};
    in.droplet_radius = 0.3e-3 * u::metres;
    in.material = water;
    in.composition = {1.0, 0.0};
    in.start = 0.0 * u::seconds;
    in.end = 0.1 * u::seconds;
    in.velocity = u::xyz(0.0, 0.0, -0.3) * u::metres_per_second;
    in.seed = 7;
    s->add_injector(in);
    s->set_time_step(0.3 * s->critical_time_step());
    return s;
}
template <class Scene>
std::size_t droplets(const Scene& s) {
    std::size_t d = 0;
    for (auto c : s.particles().template column<field::core_radius>()) d += !(c > 0);
    return d;
}
}  // namespace

TEST_CASE("checkpoint: a dry drum with a mesh wall resumes bit for bit") {
    const std::string path = temp_path("dry.bin");
    const std::size_t N = 6000;
    // A: uninterrupted (the same run() calls as B; a run() boundary is where a checkpoint is taken)
    auto a = dry_drum();
    a->run(N / 2);
    lid_moves(*a);
    a->run(N / 2);
    a->run(N);
    // B: N steps, written; C: a new scene built the same way, loaded, N steps
    {
        auto b = dry_drum();
        b->run(N / 2);
        lid_moves(*b);
        b->run(N / 2);
        MESSAGE("at the checkpoint: " << b->contact_count() << " contacts, " << b->rebuilds() << " rebuilds, t = " << b->time());
        CHECK(b->contact_count() > 0);
        io::save_checkpoint(*b, path);
    }
    auto c = dry_drum();
    const auto user = io::load_checkpoint(*c, path);
    CHECK(user.empty());
    CHECK(c->steps() == N);
    check_round_trip(*c, path);
    c->run(N);
    CHECK(c->time() == a->time());
    CHECK(c->steps() == a->steps());
    CHECK(c->rebuilds() == a->rebuilds());
    CHECK(c->contact_count() == a->contact_count());
    CHECK(a->contact_count() > 0);
    CHECK(differing_columns(*a, *c) == "");
    const auto& xa = a->particles().column<field::position>();
    const auto& xc = c->particles().column<field::position>();
    CHECK(std::memcmp(xa.data(), xc.data(), xa.size() * sizeof(xa[0])) == 0);
    check_same_pairs(*a, *c);
    check_same_walls(*a, *c);
    CHECK(std::abs(a->wall_torque(wall_id{0}).si()[2]) > 0);  // the drum holds contacts
    CHECK(a->kinetic_energy().value() == c->kinetic_energy().value());
    check_same_files(*a, *c, path);
    std::remove(path.c_str());
}

TEST_CASE("checkpoint: a wet box with water injected resumes bit for bit, liquid ledger included") {
    const std::string path = temp_path("wet.bin");
    const std::size_t N = 5000;
    auto a = wet_box();
    a->run(N);
    a->run(N);
    std::uint64_t next_id_half = 0;
    std::size_t present_half = 0;
    {
        auto b = wet_box();
        b->run(N);
        present_half = b->size();
        for (auto id : b->particles().column<field::id>()) next_id_half = std::max(next_id_half, id + 1);
        MESSAGE("at the checkpoint: " << b->size() << " particles, " << droplets(*b) << " droplets, "
                                      << b->bridge_count() << " bridges, t = " << b->time());
        CHECK(droplets(*b) > 0);
        io::save_checkpoint(*b, path, std::string("user bytes \0 kept", 17));
    }
    auto c = wet_box();
    const auto user = io::load_checkpoint(*c, path);
    CHECK(user == std::string("user bytes \0 kept", 17));
    CHECK(c->size() == present_half);
    {
        // the user bytes are part of the file: written again with them, the file is the same
        const std::string again = path + ".again";
        io::save_checkpoint(*c, again, user);
        CHECK(file_bytes(again) == file_bytes(path));
        std::remove(again.c_str());
    }
    c->run(N);
    // water was added and emptied droplets were removed after the checkpoint
    std::uint64_t next_id_end = 0;
    for (auto id : a->particles().column<field::id>()) next_id_end = std::max(next_id_end, id + 1);
    const std::size_t gone = std::size_t(next_id_end - next_id_half) + present_half - a->size();
    MESSAGE("at the end: " << a->size() << " particles, " << droplets(*a) << " droplets, " << next_id_end - next_id_half
                           << " inserted and " << gone << " removed after the checkpoint, " << a->bridge_count()
                           << " bridges");
    CHECK(next_id_end > next_id_half);
    CHECK(gone > 0);
    CHECK(c->time() == a->time());
    CHECK(c->steps() == a->steps());
    CHECK(c->rebuilds() == a->rebuilds());
    CHECK(c->contact_count() == a->contact_count());
    CHECK(c->bridge_count() == a->bridge_count());
    CHECK(a->liquid_in_bridges() > 0);
    CHECK(c->liquid_in_bridges() == a->liquid_in_bridges());
    CHECK(differing_columns(*a, *c) == "");
    check_same_pairs(*a, *c);
    check_same_walls(*a, *c);
    CHECK(c->liquid_quanta_totals() == a->liquid_quanta_totals());
    CHECK(c->liquid_added() == a->liquid_added());
    CHECK(c->liquid_quanta_totals() == c->liquid_added());  // conservation holds across the resume
    check_same_files(*a, *c, path);
    std::remove(path.c_str());
}

TEST_CASE("checkpoint: a scene written before its first step resumes as if never stopped") {
    // a checkpoint before the first step: the resumed scene prepares itself as the first would
    const std::string path = temp_path("fresh.bin");
    auto a = dry_drum();
    io::save_checkpoint(*a, path);
    auto c = dry_drum();
    io::load_checkpoint(*c, path);
    a->run(200);
    c->run(200);
    CHECK(differing_columns(*a, *c) == "");
    check_same_files(*a, *c, path);
    std::remove(path.c_str());
}

TEST_CASE("checkpoint: errors name the file or what differs") {
    const std::string path = temp_path("errors.bin");
    auto a = dry_drum();
    a->run(10);
    io::save_checkpoint(*a, path);

    SUBCASE("another number of walls") {
        auto c = dry_drum();
        c->add_wall(geometry::plane{u::xyz(0.0, 0.0, 0.0) * u::metres, u::xyz(0.0, 0.0, 1.0)}, material_id{0});
        const auto e = error_of([&] { io::load_checkpoint(*c, path); });
        CHECK(e.find(path) != std::string::npos);
        CHECK(e.find("walls is 2 in the checkpoint, 3 in this scene") != std::string::npos);
    }
    SUBCASE("another number of materials") {
        auto c = dry_drum();
        c->add_material({1000.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, 0.3, "rubber"});
        const auto e = error_of([&] { io::load_checkpoint(*c, path); });
        CHECK(e.find("materials is 2 in the checkpoint, 3 in this scene") != std::string::npos);
    }
    SUBCASE("another scene type") {
        scene<contact::hertz_mindlin<>, precision<float>> c;
        c.add_material({2500.0 * u::kilograms_per_cubic_metre, 1e7 * u::pascals, 0.3, "glass"});
        const auto e = error_of([&] { io::load_checkpoint(c, path); });
        CHECK(e.find("real type bytes is 8 in the checkpoint, 4 in this scene") != std::string::npos);
    }
    SUBCASE("a wet scene's file into a dry scene") {
        auto w = wet_box();
        const std::string wp = temp_path("errors_wet.bin");
        io::save_checkpoint(*w, wp);
        auto c = dry_drum();
        const auto e = error_of([&] { io::load_checkpoint(*c, wp); });
        MESSAGE(e);
        CHECK(e.find(wp) != std::string::npos);
        CHECK(e.find("contact law is wetdem::contact::model<") != std::string::npos);
        std::remove(wp.c_str());
    }
    SUBCASE("another explicit skin") {
        auto c = dry_drum();
        c->neighbour_search().set_skin(1e-4 * u::metres);
        const auto e = error_of([&] { io::load_checkpoint(*c, path); });
        CHECK(e.find("'skin'") != std::string::npos);
    }
    SUBCASE("a truncated file") {
        const auto size = std::filesystem::file_size(path);
        std::filesystem::resize_file(path, size - 100);
        auto c = dry_drum();
        const auto e = error_of([&] { io::load_checkpoint(*c, path); });
        CHECK(e.find(path) != std::string::npos);
        CHECK(e.find("truncated") != std::string::npos);
        std::filesystem::resize_file(path, 20);
        CHECK(error_of([&] { io::load_checkpoint(*c, path); }).find("truncated") != std::string::npos);
    }
    SUBCASE("a corrupt file") {
        std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(200);
        f.put('\x5a');
        f.close();
        auto c = dry_drum();
        const auto e = error_of([&] { io::load_checkpoint(*c, path); });
        CHECK(e.find(path) != std::string::npos);
        CHECK(e.find("checksum") != std::string::npos);
    }
    SUBCASE("not a checkpoint") {
        std::ofstream(path, std::ios::binary | std::ios::trunc) << "solid drum\nendsolid drum\n and some more text";
        auto c = dry_drum();
        const auto e = error_of([&] { io::load_checkpoint(*c, path); });
        CHECK(e.find(path) != std::string::npos);
        CHECK(e.find("not a wetdem checkpoint") != std::string::npos);
    }
    SUBCASE("a missing file") {
        auto c = dry_drum();
        const std::string missing = temp_path("no_such_file.bin");
        const auto e = error_of([&] { io::load_checkpoint(*c, missing); });
        CHECK(e.find(missing) != std::string::npos);
        CHECK(e.find("cannot open") != std::string::npos);
    }
    SUBCASE("an unwritable place") {
        const auto e = error_of([&] { io::save_checkpoint(*a, "/nonexistent-dir/x.bin"); });
        CHECK(e.find("/nonexistent-dir/x.bin") != std::string::npos);
    }
    std::remove(path.c_str());
}
