// The allocator of the particle columns: large columns on transparent huge pages.
//
// A column of WETDEM_HUGE_PAGE_MIN_BYTES or more is aligned to 2 MiB, its size rounded up to
// whole 2 MiB, and on Linux advised MADV_HUGEPAGE, so that one translation (TLB) entry covers
// 2 MiB of it instead of 4 KiB. The pair pass reads its partners' columns in an order that no
// prefetcher follows, and each touch of a 4 KiB page that has dropped out of the TLB costs a
// page walk (in a virtual machine, a two-level one). On this project's machine, whose kernel
// isolates page tables without PCID, every system call also empties the TLB (the reason the
// passes run on core/thread_team.hpp, which makes none in a step).
// settle100k, one thread: the advance 12 -> 7.3 s.
//
// Smaller columns keep std::allocator: rounding up to 2 MiB would cost more memory than a
// scene of a few thousand particles holds. `use_huge_pages` turns the advice off at run time;
// the alignment rule is fixed at compile time (deallocate() must apply the rule that
// allocate() applied).
#pragma once

#include <cstddef>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#ifndef WETDEM_HUGE_PAGE_MIN_BYTES
#define WETDEM_HUGE_PAGE_MIN_BYTES (std::size_t(256) << 10)
#endif

namespace wetdem {

/// Whether large columns are advised onto transparent huge pages (madvise MADV_HUGEPAGE; the
/// kernel's /sys/kernel/mm/transparent_hugepage/enabled must be "madvise" or "always").
inline bool use_huge_pages = true;

template <class T>
struct column_allocator {
    using value_type = T;
    static constexpr std::size_t huge_page = std::size_t(2) << 20;
    static constexpr std::size_t huge_min = WETDEM_HUGE_PAGE_MIN_BYTES;

    column_allocator() noexcept = default;
    template <class U>
    column_allocator(const column_allocator<U>&) noexcept {}

    /// Whether n elements go on huge pages.
    static constexpr bool is_huge(std::size_t n) noexcept { return n >= (huge_min + sizeof(T) - 1) / sizeof(T); }
    /// The bytes allocated for n elements on huge pages: whole huge pages.
    static constexpr std::size_t huge_bytes(std::size_t n) noexcept {
        return (n * sizeof(T) + huge_page - 1) / huge_page * huge_page;
    }

    T* allocate(std::size_t n) {
        if (!is_huge(n)) return std::allocator<T>().allocate(n);
        if (n > (std::size_t(-1) - huge_page) / sizeof(T)) throw std::bad_array_new_length();
        const std::size_t bytes = huge_bytes(n);
        void* p = ::operator new(bytes, std::align_val_t(huge_page));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        if (use_huge_pages) (void)::madvise(p, bytes, MADV_HUGEPAGE);  // advice: refusal is harmless
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        if (!is_huge(n)) return std::allocator<T>().deallocate(p, n);
        ::operator delete(p, huge_bytes(n), std::align_val_t(huge_page));
    }

    template <class U>
    bool operator==(const column_allocator<U>&) const noexcept {
        return true;
    }
};

/// A particle column: a std::vector on column_allocator.
template <class T>
using column_vector = std::vector<T, column_allocator<T>>;

}  // namespace wetdem
