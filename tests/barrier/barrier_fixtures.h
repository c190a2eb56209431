// Seeds for the barrier field's tests: class patterns over a box (spheres, thin sheets, many
// small blobs, empty, full, geometry walls) and the source volumes that reproduce them
// exactly through the seed pass (one texel per voxel, aligned with the box, so that the
// trilinear fetch at a voxel centre is the texel itself).
#pragma once

#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "shared/barrier.h"

namespace brume::test {

using ClassPattern = std::function<std::uint32_t(glm::ivec3)>;

inline std::vector<std::uint8_t> pattern_classes(const ClassPattern& pattern, std::uint32_t n) {
    std::vector<std::uint8_t> out(std::size_t(n) * n * n);
    for (std::uint32_t z = 0; z < n; ++z)
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x)
                out[(std::size_t(z) * n + y) * n + x] =
                    std::uint8_t(pattern(glm::ivec3(int(x), int(y), int(z))));
    return out;
}

struct NamedPattern {
    std::string name;
    ClassPattern pattern;
};

// Deadly inside dangerous: the classes the seed gives a deadly voxel.
inline constexpr std::uint32_t deadly_fog = shd::BARRIER_DANGEROUS | shd::BARRIER_DEADLY;

// The seeds every transform test runs, for a box of n voxels.
inline std::vector<NamedPattern> transform_patterns(std::uint32_t n) {
    const float c = float(n) / 2.0f;
    std::vector<NamedPattern> out;
    out.push_back({"spheres", [c, n](glm::ivec3 v) -> std::uint32_t {
                       const glm::vec3 p(v);
                       if (glm::length(p - glm::vec3(c * 0.6f, c, c * 1.1f)) < float(n) * 0.12f)
                           return deadly_fog;
                       if (glm::length(p - glm::vec3(c * 1.3f, c * 0.8f, c)) < float(n) * 0.2f)
                           return shd::BARRIER_DANGEROUS;
                       return 0u;
                   }});
    out.push_back({"thin sheets", [c](glm::ivec3 v) -> std::uint32_t {
                       // A tilted one-voxel sheet of dangerous fog and an axis-aligned deadly one.
                       const float s = float(v.x) * 0.3f + float(v.y) * 0.9f + float(v.z) * 0.2f;
                       if (std::abs(s - c * 1.2f) < 0.5f) return shd::BARRIER_DANGEROUS;
                       if (v.z == int(c * 1.5f)) return deadly_fog;
                       return 0u;
                   }});
    out.push_back({"many small blobs", [n](glm::ivec3 v) -> std::uint32_t {
                       // ~1/500 of the voxels, hashed: single voxels scattered everywhere.
                       std::uint32_t h = std::uint32_t(v.x) * 73856093u ^
                                         std::uint32_t(v.y) * 19349663u ^
                                         std::uint32_t(v.z) * 83492791u ^ n;
                       h ^= h >> 13;
                       h *= 0x5bd1e995u;
                       h ^= h >> 15;
                       if (h % 500u == 0u) return deadly_fog;
                       if (h % 500u < 3u) return shd::BARRIER_DANGEROUS;
                       return 0u;
                   }});
    out.push_back({"empty", [](glm::ivec3) -> std::uint32_t { return 0u; }});
    out.push_back({"full", [](glm::ivec3) -> std::uint32_t { return deadly_fog; }});
    out.push_back({"geometry wall", [c](glm::ivec3 v) -> std::uint32_t {
                       // A slab of fog cut by a wall of rock: no fog in the rock.
                       if (v.x == int(c) || v.x == int(c) + 1) return shd::BARRIER_GEOMETRY;
                       if (v.y < int(c)) return shd::BARRIER_DANGEROUS;
                       return 0u;
                   }});
    return out;
}

}  // namespace brume::test
