// Compute pipelines from embedded SPIR-V. The descriptor layout is not written by hand:
// it is reflected from the SPIR-V (set 0 bindings, their names and kinds and whether the
// shader only reads or only writes them); the recorder binds by those names and derives
// barriers from the same facts.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "brume/gpu.h"

namespace brume::gpu {

enum class BindingKind { storage_image, sampled_image, storage_buffer, uniform_buffer };

struct BindingInfo {
    std::uint32_t binding = 0;
    BindingKind kind = BindingKind::storage_buffer;
    std::uint32_t count = 1;  // a fixed-size array of resources (`uniform sampler2D t[4]`): 4
    bool reads = true;
    bool writes = true;
    // What a dispatch binds it by (gpu::Bind::name), unique within the shader: the variable's
    // name (`uniform sampler3D prev_media` -> "prev_media"; `uniform Params {...} params` ->
    // "params"); a block declared without an instance name (`buffer BinEntries { uint
    // bin_entries[]; };`) is named by its block type in snake_case ("bin_entries").
    std::string name;
};

// An anonymous block's binding name from its type name: a '_' before each capital that
// follows a lower-case letter or digit or starts a word after an acronym, then lower case
// (Volumes -> volumes, BinEntries -> bin_entries, FroxelUniform -> froxel_uniform,
// HDRTarget -> hdr_target).
std::string snake_case(std::string_view type_name);

struct ShaderReflection {
    std::vector<BindingInfo> bindings;  // sorted by binding
    glm::uvec3 local_size{1, 1, 1};
    std::uint32_t push_constant_bytes = 0;  // 0 when the shader has no push constant block
};

// Parses the decorations and types Brume's shaders use; throws brume::Error on SPIR-V it
// does not understand (e.g. descriptor set != 0, arrays of resources), on a binding with no
// name (SPIR-V stripped of OpName) and on two bindings whose names are the same.
ShaderReflection reflect_spirv(std::span<const std::uint32_t> words, const std::string& name);

// The embedded SPIR-V module by name ("host/gbuffer"); empty when there is none.
std::span<const std::uint32_t> find_shader(const std::string& name);
std::vector<std::string> embedded_shader_names();

class Pipeline {
public:
    Pipeline(ContextState& state, const std::string& name);
    ~Pipeline();
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    const std::string& name() const { return name_; }
    const ShaderReflection& reflection() const { return reflection_; }
    const BindingInfo* binding(std::string_view name) const;  // null when not declared
    VkPipeline handle() const { return pipeline_; }
    VkPipelineLayout layout() const { return layout_; }
    // Workgroups needed to cover an extent with this shader's local size.
    glm::uvec3 groups_for(glm::uvec3 extent) const;

private:
    ContextState& state_;
    std::string name_;
    ShaderReflection reflection_;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipeline_ = VK_NULL_HANDLE;
};

}  // namespace brume::gpu
