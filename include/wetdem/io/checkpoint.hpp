// Checkpoints: the whole dynamic state of a running scene in one binary file, so that a run
// resumed from it continues bit for bit as the uninterrupted run (same program, same thread
// count, the same run() calls after the checkpoint).
//
//   io::save_checkpoint(scene, path, user_bytes)   between run() calls
//   user_bytes = io::load_checkpoint(scene, path)  into a scene built as the one that wrote it
//
// File layout (native byte order, written once and read back on the same kind of machine):
//   header   "WETDEMCK", format version (u32), byte-order mark (u32), payload size (u64),
//            FNV-1a hash of the payload (u64)
//   payload  the scene's set-up fingerprint as (what, value) texts, compared in order on load;
//            the scene's state (scene::save_state: every column, the pair and wall lists with
//            their histories, the walls' poses and motions, the transfer ledger and injectors,
//            time and counters); the caller's own bytes.
// A file that is missing, truncated, corrupt or of another format is a file_error naming it; a
// scene built differently from the one that wrote it is a state_error naming what differs.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#if __has_include(<cxxabi.h>)
#include <cxxabi.h>
#endif

#include "../core/error.hpp"

namespace wetdem::io {

/// 3: the liquid each bridge holds (per list entry) and each particle's lent sum.
inline constexpr std::uint32_t checkpoint_format_version = 3;

namespace detail {
inline constexpr char checkpoint_magic[8] = {'W', 'E', 'T', 'D', 'E', 'M', 'C', 'K'};
inline constexpr std::uint32_t byte_order_mark = 0x01020304u;
inline constexpr std::size_t checkpoint_header_bytes = 8 + 4 + 4 + 8 + 8;

/// 64-bit FNV-1a hash of a byte range (the payload check; mesh fingerprints).
inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
    return h;
}

/// A readable name of a type (demangled where the ABI allows), for set-up fingerprints.
template <class T>
std::string type_name() {
    const char* raw = typeid(T).name();
#if __has_include(<cxxabi.h>)
    int status = 0;
    char* d = abi::__cxa_demangle(raw, nullptr, nullptr, &status);
    if (status == 0 && d) {
        std::string out(d);
        std::free(d);
        return out;
    }
#endif
    return raw;
}

template <class T>
concept fixed_eigen = requires(const T& m) {
    typename T::Scalar;
    T::SizeAtCompileTime;
    m.data();
} && (int(T::SizeAtCompileTime) > 0);
template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
}  // namespace detail

/// Appends values to a byte string: trivially copyable values as their bytes, fixed-size Eigen
/// matrices as their coefficients, strings and vectors with their length first.
class checkpoint_writer {
public:
    static constexpr bool loading = false;

    template <class... T>
    void operator()(const T&... v) {
        (put(v), ...);
    }
    /// A value through its operator<< (random generators: the standard's portable state text).
    template <class T>
    void streamed(const T& v) {
        std::ostringstream os;
        os << v;
        put(os.str());
    }
    const std::string& bytes() const noexcept { return out_; }

private:
    void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
    template <class T>
    void put(const T& v) {
        if constexpr (detail::fixed_eigen<T>) {
            raw(v.data(), sizeof(typename T::Scalar) * std::size_t(T::SizeAtCompileTime));
        } else if constexpr (std::is_same_v<T, std::string>) {
            put(std::uint64_t(v.size()));
            raw(v.data(), v.size());
        } else if constexpr (detail::is_vector<T>::value) {
            using E = typename T::value_type;
            put(std::uint64_t(v.size()));
            if constexpr (std::is_trivially_copyable_v<E>)
                raw(v.data(), v.size() * sizeof(E));
            else
                for (const auto& e : v) put(e);
        } else {
            static_assert(std::is_trivially_copyable_v<T>, "checkpoint_writer: no byte encoding for this type");
            raw(&v, sizeof(T));
        }
    }
    std::string out_;
};

/// Reads what checkpoint_writer wrote, in the same order; reading past the end or a length that
/// does not fit is a file_error naming `source`.
class checkpoint_reader {
public:
    static constexpr bool loading = true;

    checkpoint_reader(std::string_view bytes, std::string source) : in_(bytes), source_(std::move(source)) {}

    template <class... T>
    void operator()(T&... v) {
        (get(v), ...);
    }
    template <class T>
    void streamed(T& v) {
        std::string text;
        get(text);
        std::istringstream is(text);
        is >> v;
        if (!is) corrupt("a streamed value (random generator state) does not parse");
    }
    std::size_t left() const noexcept { return in_.size() - pos_; }
    void expect_end() const {
        if (left() != 0) corrupt(std::to_string(left()) + " bytes left over after the last field");
    }
    [[noreturn]] void corrupt(const std::string& what) const {
        throw file_error(source_, "corrupt checkpoint: " + what);
    }
    const std::string& source() const noexcept { return source_; }

private:
    void raw(void* p, std::size_t n) {
        if (n > left())
            corrupt("a field of " + std::to_string(n) + " bytes at byte " + std::to_string(pos_) + " runs past the end (" +
                    std::to_string(in_.size()) + " bytes)");
        if (n) std::memcpy(p, in_.data() + pos_, n);
        pos_ += n;
    }
    std::size_t length(std::size_t element) {
        std::uint64_t n = 0;
        get(n);
        if (element > 0 && n > left() / element)
            corrupt("a length of " + std::to_string(n) + " at byte " + std::to_string(pos_) + " exceeds the file");
        return std::size_t(n);
    }
    template <class T>
    void get(T& v) {
        if constexpr (detail::fixed_eigen<T>) {
            raw(v.data(), sizeof(typename T::Scalar) * std::size_t(T::SizeAtCompileTime));
        } else if constexpr (std::is_same_v<T, std::string>) {
            v.resize(length(1));
            raw(v.data(), v.size());
        } else if constexpr (detail::is_vector<T>::value) {
            using E = typename T::value_type;
            if constexpr (std::is_trivially_copyable_v<E>) {
                v.resize(length(sizeof(E)));
                raw(v.data(), v.size() * sizeof(E));
            } else {
                v.resize(length(1));
                for (auto& e : v) get(e);
            }
        } else {
            static_assert(std::is_trivially_copyable_v<T>, "checkpoint_reader: no byte encoding for this type");
            raw(&v, sizeof(T));
        }
    }
    std::string_view in_;
    std::size_t pos_ = 0;
    std::string source_;
};

/// Writes the scene's state and `user` (the caller's own bytes, e.g. a checkpoint_writer's) to
/// `path`, between run() calls. The file is written next to `path` and renamed over it, so that
/// an interrupted write leaves the previous checkpoint intact.
template <class Scene>
void save_checkpoint(const Scene& s, const std::string& path, std::string_view user = {}) {
    checkpoint_writer w;
    const auto fp = s.checkpoint_fingerprint();
    w(std::uint64_t(fp.size()));
    for (const auto& [what, value] : fp) w(what, value);
    s.save_state(w);
    w(std::string(user));
    const std::string& payload = w.bytes();
    const std::uint64_t size = payload.size(), hash = detail::fnv1a(payload.data(), payload.size());
    const std::string tmp = path + ".part";
    {
        std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
        if (!os) throw file_error(tmp, "cannot open for writing (checkpoint)");
        os.write(detail::checkpoint_magic, 8);
        os.write(reinterpret_cast<const char*>(&checkpoint_format_version), 4);
        os.write(reinterpret_cast<const char*>(&detail::byte_order_mark), 4);
        os.write(reinterpret_cast<const char*>(&size), 8);
        os.write(reinterpret_cast<const char*>(&hash), 8);
        os.write(payload.data(), std::streamsize(payload.size()));
        os.close();
        if (!os) throw file_error(tmp, "writing the checkpoint failed (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw file_error(path, "cannot move the written checkpoint " + tmp + " into place: " + ec.message());
}

/// Replaces the whole dynamic state of `s` by the checkpoint's and returns the caller's bytes
/// saved with it. `s` must be built as the scene that wrote it (the same materials, walls, meshes,
/// liquids, transfer parameters, injectors, time step and skin); the walls' motions set during the
/// run come from the file (call set_wall_motion() after loading to change one).
template <class Scene>
std::string load_checkpoint(Scene& s, const std::string& path) {
    std::ifstream is(path, std::ios::binary);
    if (!is) throw file_error(path, "cannot open the checkpoint for reading (missing or unreadable)");
    std::string file((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
    if (is.bad()) throw file_error(path, "reading the checkpoint failed");
    if (file.size() < detail::checkpoint_header_bytes)
        throw file_error(path, "truncated checkpoint: " + std::to_string(file.size()) + " bytes, shorter than the " +
                                   std::to_string(detail::checkpoint_header_bytes) + "-byte header");
    if (std::memcmp(file.data(), detail::checkpoint_magic, 8) != 0)
        throw file_error(path, "not a wetdem checkpoint (no WETDEMCK header)");
    std::uint32_t version = 0, bom = 0;
    std::uint64_t size = 0, hash = 0;
    std::memcpy(&version, file.data() + 8, 4);
    std::memcpy(&bom, file.data() + 12, 4);
    std::memcpy(&size, file.data() + 16, 8);
    std::memcpy(&hash, file.data() + 24, 8);
    if (bom != detail::byte_order_mark) throw file_error(path, "checkpoint written on a machine of another byte order");
    if (version != checkpoint_format_version)
        throw file_error(path, "checkpoint format version " + std::to_string(version) + "; this build reads version " +
                                   std::to_string(checkpoint_format_version));
    const std::uint64_t held = file.size() - detail::checkpoint_header_bytes;
    if (held != size)
        throw file_error(path, (held < size ? "truncated checkpoint: " : "corrupt checkpoint: ") + std::to_string(held) +
                                   " payload bytes, the header announces " + std::to_string(size));
    const std::string_view payload(file.data() + detail::checkpoint_header_bytes, held);
    if (detail::fnv1a(payload.data(), payload.size()) != hash)
        throw file_error(path, "corrupt checkpoint: the payload does not match its checksum");

    checkpoint_reader r(payload, path);
    // the set-up must match before anything in the scene changes
    std::uint64_t count = 0;
    r(count);
    const auto own = s.checkpoint_fingerprint();
    for (std::uint64_t k = 0; k < count; ++k) {
        std::string what, value;
        r(what, value);
        if (k >= own.size() || own[k].first != what)
            throw state_error("checkpoint '" + path + "' was written by a scene of another kind: its set-up lists '" + what +
                              "' where this scene lists '" + (k < own.size() ? own[k].first : std::string("nothing")) + "'");
        if (own[k].second != value)
            throw state_error("checkpoint '" + path + "' does not fit this scene: " + what + " is " + value +
                              " in the checkpoint, " + own[k].second + " in this scene (build the scene as the one that wrote it)");
    }
    if (count != own.size())
        throw state_error("checkpoint '" + path + "' was written by a scene of another kind: this scene lists '" +
                          own[count].first + "' after the checkpoint's set-up ends");
    s.load_state(r);
    std::string user;
    r(user);
    r.expect_end();
    return user;
}

}  // namespace wetdem::io
