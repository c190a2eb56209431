// The query pass's sampling body (shared/barrier_sample_body.h) over a field read back from
// the GPU (SNORM16 pairs, x fastest): what an answer to gameplay must equal.
#pragma once

#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include "shared/barrier.h"

namespace brume::shd {

struct FieldSampler {
    BarrierQueryParams query{};
    const std::vector<glm::i16vec2>* texels = nullptr;
    vec2 br_barrier_field_texel(ivec3 v) const {
        const auto n = std::size_t(query.box_origin.w);
        const glm::i16vec2 t =
            (*texels)[(std::size_t(v.z) * n + std::size_t(v.y)) * n + std::size_t(v.x)];
        return glm::max(vec2(t) / BARRIER_SNORM_STEPS, vec2(-1.0f));
    }
#include "shared/barrier_sample_body.h"
};

}  // namespace brume::shd
