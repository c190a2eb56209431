#include "froxel/froxel_passes.h"

namespace brume::froxel {

// Media, other lights' in-scatter and the cascades' light visibility (through the volumetric
// shadow volume) at a jittered point of
// each froxel, blended with the reprojected history (froxel/populate.comp).
void record_populate_pass(gpu::Recorder& rec, FroxelPassResources& r, gpu::Image& cascades,
                          gpu::Buffer& shadow_volume, gpu::Image& shadow_optical_depth,
                          gpu::Image& ground_fog_field) {
    gpu::ScopedPass pass(rec, "froxel populate");
    auto& p = rec.context().pipeline("froxel/populate");
    rec.dispatch(p,
                 {{"froxel", &r.constants},
                  {"volumes", &r.volumes},
                  {"lights", &r.lights},
                  {"sky", &r.sky},
                  {"cascades", &cascades, rec.context().nearest_clamp_sampler()},
                  {"prev_media", &r.prev_media},
                  {"prev_radiance", &r.prev_radiance},
                  {"prev_phase", &r.prev_phase},
                  {"out_media", &r.media},
                  {"out_radiance", &r.radiance},
                  {"out_phase", &r.phase},
                  {"bins", &r.bins},
                  {"bin_entries", &r.bin_entries},
                  {"density", &r.density},
                  {"shadow_volume", &shadow_volume},
                  {"shadow_optical_depth", &shadow_optical_depth},
                  {"ground_fog_field", &ground_fog_field, rec.context().nearest_clamp_sampler()}},
                 nullptr, 0, p.groups_for(r.grid));
}

}  // namespace brume::froxel
