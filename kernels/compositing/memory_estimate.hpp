#pragma once
// Estimates of what a request will hold in memory, checked against the machine before anything
// large is allocated: a request that cannot fit is refused with its estimate in the message
// instead of dying halfway (std::bad_alloc, the OOM killer) or wrapping a size to a small one.
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

namespace sortlast {

// The product of the factors, or nullopt when it does not fit in 64 bits (never wrapped).
std::optional<std::uint64_t> checked_product(std::initializer_list<std::uint64_t> factors);

// The memory a request may use: $SORTLAST_MEMORY_LIMIT if set (bytes, or a number with a
// binary suffix K, M, G or T, e.g. "8G"), else the machine's physical memory
// (sysconf(_SC_PHYS_PAGES) x sysconf(_SC_PAGESIZE)). Throws std::invalid_argument for a
// malformed $SORTLAST_MEMORY_LIMIT.
std::uint64_t memory_limit_bytes();
// "this machine's 23.4 GiB", or "SORTLAST_MEMORY_LIMIT's 8.0 GiB" when the variable is set.
std::string memory_limit_description();

// "512 B", "3.0 KiB", "4.0 TiB" (binary units, one decimal above bytes).
std::string format_bytes(std::uint64_t bytes);

// Bytes a volume of nx x ny x nz voxels holds while it is read: the stored uint16 voxels plus
// `input_bytes_per_voxel` per voxel of input (the file's bytes, decoded buffers; 0 for a
// phantom). nullopt when the count overflows 64 bits.
std::optional<std::uint64_t> volume_bytes(std::uint64_t nx, std::uint64_t ny, std::uint64_t nz,
                                          std::uint64_t input_bytes_per_voxel);

// Bytes a frame of a width x height screen at n processors holds (16-byte pixels): the sparse
// subimages and the compositors' buffers built from them, which hold the same pixels, plus the
// final and the reference image. A processor's brick of a k-d split projects to about n^-2/3
// of the screen, so a dense scene's n subimages cover about n^1/3 screens; the compositors'
// screen-sized buffers are mapped lazily (pages only where pixels are written), so n full
// screens would be address space, not memory. nullopt when the count overflows 64 bits.
std::optional<std::uint64_t> frame_bytes(std::uint64_t width, std::uint64_t height,
                                         std::uint64_t n);

// Empty when `bytes` (nullopt: more than 64 bits count) fits under memory_limit_bytes(), else
// "needs about X<of>, more than this machine's Y" (of: e.g. " of subimages"), to follow the
// request's description.
std::string memory_refusal(std::optional<std::uint64_t> bytes, const std::string& of = "");

} // namespace sortlast
