// Support: std::vector with 64-byte aligned storage, for every plane of pixels or points.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace phongcl {

// A std::allocator that returns 64-byte aligned storage, so OpenCL can wrap a plane with
// CL_MEM_USE_HOST_PTR without copying it (PoCL keeps host memory when it is aligned) and
// explicit vector loads never straddle a cache line.
template <class T>
struct AlignedAllocator {
    using value_type = T;
    static constexpr std::size_t alignment = 64;
    AlignedAllocator() = default;
    template <class U>
    AlignedAllocator(const AlignedAllocator<U>&) {}
    T* allocate(std::size_t n) {
        std::size_t bytes = (n * sizeof(T) + alignment - 1) / alignment * alignment;
        void* p = std::aligned_alloc(alignment, bytes == 0 ? alignment : bytes);
        if (!p) throw std::bad_alloc();
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t) { std::free(p); }
    template <class U>
    bool operator==(const AlignedAllocator<U>&) const { return true; }
    template <class U>
    bool operator!=(const AlignedAllocator<U>&) const { return false; }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

}  // namespace phongcl
