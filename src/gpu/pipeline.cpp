#include "gpu/pipeline.h"

#include <algorithm>
#include <cstddef>
#include <map>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "brume/error.h"
#include "gpu/context_state.h"

namespace brume::gpu::embedded {
struct Entry {
    std::string_view name;
    const std::uint32_t* words;
    const std::size_t* count;
};
extern const Entry k_shaders[];
extern const std::size_t k_shader_count;
}  // namespace brume::gpu::embedded

namespace brume::gpu {

std::span<const std::uint32_t> find_shader(const std::string& name) {
    for (std::size_t i = 0; i < embedded::k_shader_count; ++i) {
        const auto& e = embedded::k_shaders[i];
        if (e.name == name) return {e.words, *e.count};
    }
    return {};
}

std::vector<std::string> embedded_shader_names() {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < embedded::k_shader_count; ++i)
        names.emplace_back(embedded::k_shaders[i].name);
    return names;
}

namespace {

// SPIR-V opcodes, decorations and storage classes that reflection needs (SPIR-V 1.5 spec).
enum Op : std::uint32_t {
    OpName = 5,
    OpExecutionMode = 16,
    OpTypeInt = 21,
    OpTypeFloat = 22,
    OpTypeVector = 23,
    OpTypeMatrix = 24,
    OpTypeImage = 25,
    OpTypeSampledImage = 27,
    OpTypeArray = 28,
    OpTypeRuntimeArray = 29,
    OpTypeStruct = 30,
    OpTypePointer = 32,
    OpConstant = 43,
    OpVariable = 59,
    OpDecorate = 71,
    OpMemberDecorate = 72,
};
enum Decoration : std::uint32_t {
    Block = 2,
    BufferBlock = 3,
    ArrayStride = 6,
    MatrixStride = 7,
    NonWritable = 24,
    NonReadable = 25,
    Binding = 33,
    DescriptorSet = 34,
    Offset = 35,
};
enum StorageClass : std::uint32_t {
    UniformConstant = 0,
    Uniform = 2,
    PushConstant = 9,
    StorageBuffer = 12,
};
constexpr std::uint32_t k_execution_mode_local_size = 17;

struct Type {
    std::uint32_t op = 0;
    std::vector<std::uint32_t> operands;  // words after the result id
};

struct Module {
    std::map<std::uint32_t, Type> types;
    std::map<std::uint32_t, std::uint32_t> constants;  // 32-bit integer constants
    std::map<std::uint32_t, std::string> names;
    std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>>
        decorations;  // id -> deco -> value
    std::map<std::uint32_t, std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>>>
        member_decorations;  // struct -> member -> deco -> value
    struct Variable {
        std::uint32_t id, pointer_type, storage_class;
    };
    std::vector<Variable> variables;
    glm::uvec3 local_size{1, 1, 1};
};

std::string literal_string(std::span<const std::uint32_t> words) {
    std::string s;
    for (std::uint32_t w : words) {
        for (int b = 0; b < 4; ++b) {
            char c = static_cast<char>((w >> (8 * b)) & 0xffu);
            if (c == 0) return s;
            s.push_back(c);
        }
    }
    return s;
}

Module parse(std::span<const std::uint32_t> words, const std::string& name) {
    if (words.size() < 5 || words[0] != 0x07230203u)
        throw Error(fmt::format("shader '{}': not a SPIR-V module", name));
    Module m;
    std::size_t i = 5;
    while (i < words.size()) {
        const std::uint32_t count = words[i] >> 16;
        const std::uint32_t op = words[i] & 0xffffu;
        if (count == 0 || i + count > words.size())
            throw Error(fmt::format("shader '{}': truncated SPIR-V", name));
        std::span<const std::uint32_t> w = words.subspan(i + 1, count - 1);
        switch (op) {
            case OpName:
                m.names[w[0]] = literal_string(w.subspan(1));
                break;
            case OpExecutionMode:
                if (w[1] == k_execution_mode_local_size) m.local_size = {w[2], w[3], w[4]};
                break;
            case OpTypeInt:
            case OpTypeFloat:
            case OpTypeVector:
            case OpTypeMatrix:
            case OpTypeImage:
            case OpTypeSampledImage:
            case OpTypeArray:
            case OpTypeRuntimeArray:
            case OpTypeStruct:
            case OpTypePointer:
                m.types[w[0]] = Type{op, {w.begin() + 1, w.end()}};
                break;
            case OpConstant:
                if (w.size() >= 3) m.constants[w[1]] = w[2];
                break;
            case OpVariable:
                m.variables.push_back({w[1], w[0], w[2]});
                break;
            case OpDecorate:
                m.decorations[w[0]][w[1]] = w.size() > 2 ? w[2] : 1u;
                break;
            case OpMemberDecorate:
                m.member_decorations[w[0]][w[1]][w[2]] = w.size() > 3 ? w[3] : 1u;
                break;
            default:
                break;
        }
        i += count;
    }
    return m;
}

bool has(const std::map<std::uint32_t, std::uint32_t>* decos, std::uint32_t d) {
    return decos != nullptr && decos->count(d) != 0;
}

// Byte size of a type in an explicitly laid out block (push constants).
std::uint32_t type_bytes(const Module& m, std::uint32_t id, std::uint32_t matrix_stride) {
    const Type& t = m.types.at(id);
    switch (t.op) {
        case OpTypeInt:
        case OpTypeFloat:
            return t.operands[0] / 8;
        case OpTypeVector:
            return t.operands[1] * type_bytes(m, t.operands[0], 0);
        case OpTypeMatrix:
            return t.operands[1] *
                   (matrix_stride ? matrix_stride : type_bytes(m, t.operands[0], 0));
        case OpTypeArray: {
            auto deco = m.decorations.find(id);
            std::uint32_t stride = deco != m.decorations.end() && deco->second.count(ArrayStride)
                                       ? deco->second.at(ArrayStride)
                                       : type_bytes(m, t.operands[0], 0);
            return stride * m.constants.at(t.operands[1]);
        }
        case OpTypeStruct: {
            std::uint32_t size = 0;
            auto members = m.member_decorations.find(id);
            for (std::uint32_t k = 0; k < t.operands.size(); ++k) {
                std::uint32_t offset = 0, mstride = 0;
                if (members != m.member_decorations.end() && members->second.count(k)) {
                    const auto& d = members->second.at(k);
                    if (d.count(Offset)) offset = d.at(Offset);
                    if (d.count(MatrixStride)) mstride = d.at(MatrixStride);
                }
                size = std::max(size, offset + type_bytes(m, t.operands[k], mstride));
            }
            return size;
        }
        default:
            return 0;
    }
}

}  // namespace

std::string snake_case(std::string_view type_name) {
    auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
    auto upper = [](char c) { return c >= 'A' && c <= 'Z'; };
    auto digit = [](char c) { return c >= '0' && c <= '9'; };
    std::string s;
    for (std::size_t i = 0; i < type_name.size(); ++i) {
        const char c = type_name[i];
        if (upper(c) && i > 0) {
            const char prev = type_name[i - 1];
            const bool next_lower = i + 1 < type_name.size() && lower(type_name[i + 1]);
            if (lower(prev) || digit(prev) || (upper(prev) && next_lower)) s.push_back('_');
        }
        s.push_back(upper(c) ? static_cast<char>(c - 'A' + 'a') : c);
    }
    return s;
}

ShaderReflection reflect_spirv(std::span<const std::uint32_t> words, const std::string& name) {
    const Module m = parse(words, name);
    ShaderReflection r;
    r.local_size = m.local_size;
    for (const auto& v : m.variables) {
        const Type& ptr = m.types.at(v.pointer_type);
        std::uint32_t type_id = ptr.operands[1];
        if (v.storage_class == PushConstant) {
            r.push_constant_bytes = type_bytes(m, type_id, 0);
            continue;
        }
        if (v.storage_class != UniformConstant && v.storage_class != Uniform &&
            v.storage_class != StorageBuffer)
            continue;
        auto deco_it = m.decorations.find(v.id);
        const auto* decos = deco_it == m.decorations.end() ? nullptr : &deco_it->second;
        if (!has(decos, Binding)) continue;
        const Type* t = &m.types.at(type_id);
        // A block with no instance name has an empty variable name: it goes by its type's.
        std::string var_name = m.names.count(v.id) ? m.names.at(v.id) : "";
        if (var_name.empty() && t->op == OpTypeStruct && m.names.count(type_id))
            var_name = snake_case(m.names.at(type_id));
        if (var_name.empty())
            throw Error(
                fmt::format("shader '{}': binding {} has no name (SPIR-V without OpName; "
                            "compile with glslc -g)",
                            name, decos->at(Binding)));
        if (has(decos, DescriptorSet) && decos->at(DescriptorSet) != 0)
            throw Error(fmt::format("shader '{}': '{}' uses descriptor set {}, Brume uses set 0",
                                    name, var_name, decos->at(DescriptorSet)));
        if (t->op == OpTypeRuntimeArray)
            throw Error(
                fmt::format("shader '{}': '{}' is an array of resources without a size, which "
                            "Brume does not bind (give it one)",
                            name, var_name));
        BindingInfo b;
        if (t->op == OpTypeArray) {
            // A descriptor array: its element type is the resource, its length the count.
            b.count = m.constants.at(t->operands[1]);
            type_id = t->operands[0];
            t = &m.types.at(type_id);
        }
        b.binding = decos->at(Binding);
        b.name = var_name;
        if (t->op == OpTypeSampledImage) {
            b.kind = BindingKind::sampled_image;
            b.writes = false;
        } else if (t->op == OpTypeImage) {
            if (t->operands[5] != 2)
                throw Error(
                    fmt::format("shader '{}': '{}': separate images/samplers are not "
                                "supported, use sampler2D/3D or image2D/3D",
                                name, var_name));
            b.kind = BindingKind::storage_image;
            b.reads = !has(decos, NonReadable);
            b.writes = !has(decos, NonWritable);
        } else if (t->op == OpTypeStruct) {
            auto sdeco = m.decorations.find(type_id);
            const bool buffer_block =
                sdeco != m.decorations.end() && sdeco->second.count(BufferBlock);
            b.kind = (v.storage_class == StorageBuffer || buffer_block)
                         ? BindingKind::storage_buffer
                         : BindingKind::uniform_buffer;
            if (b.kind == BindingKind::uniform_buffer) {
                b.writes = false;
            } else {
                // A block is read-only when every member is NonWritable (GLSL `readonly`).
                bool all_non_writable = true, all_non_readable = true;
                auto members = m.member_decorations.find(type_id);
                for (std::uint32_t k = 0; k < t->operands.size(); ++k) {
                    const std::map<std::uint32_t, std::uint32_t>* md = nullptr;
                    if (members != m.member_decorations.end() && members->second.count(k))
                        md = &members->second.at(k);
                    all_non_writable = all_non_writable && has(md, NonWritable);
                    all_non_readable = all_non_readable && has(md, NonReadable);
                }
                b.reads = !all_non_readable && !has(decos, NonReadable);
                b.writes = !all_non_writable && !has(decos, NonWritable);
            }
        } else {
            throw Error(fmt::format("shader '{}': '{}' has a resource type Brume does not bind",
                                    name, var_name));
        }
        r.bindings.push_back(b);
    }
    std::sort(r.bindings.begin(), r.bindings.end(),
              [](const BindingInfo& a, const BindingInfo& b) { return a.binding < b.binding; });
    for (std::size_t i = 0; i < r.bindings.size(); ++i)
        for (std::size_t j = i + 1; j < r.bindings.size(); ++j)
            if (r.bindings[i].name == r.bindings[j].name)
                throw Error(fmt::format(
                    "shader '{}': bindings {} and {} are both named '{}'; "
                    "dispatches bind by name, so rename one",
                    name, r.bindings[i].binding, r.bindings[j].binding, r.bindings[i].name));
    return r;
}

namespace {
// lavapipe (Mesa 22.3) compiles a new variant of a shader whose branches or loop bounds depend
// only on uniform-block values, with those values inlined, every time its pipeline is bound,
// and keeps every variant until the device is destroyed: 1-4 MB more per frame and, without
// Mesa's disk cache, 50-300 ms of LLVM per froxel pass and frame. It never inlines storage
// buffer loads, so there each uniform block is declared as a read-only storage buffer: the
// members keep their explicit (std140) offsets, so the data and the results are the same.
std::vector<std::uint32_t> uniform_blocks_as_storage(std::span<const std::uint32_t> words) {
    constexpr std::uint32_t OpTypeForwardPointer = 39;
    std::vector<std::uint32_t> out(words.begin(), words.end());
    std::vector<std::uint32_t> converted;
    std::size_t annotations_end = 0;
    for (std::size_t i = 5; i < out.size();) {
        const std::uint32_t count = out[i] >> 16, op = out[i] & 0xffffu;
        if (count == 0 || i + count > out.size()) return {words.begin(), words.end()};
        if (op == OpDecorate && count >= 3 && out[i + 2] == BufferBlock)
            return {words.begin(), words.end()};  // an old-style storage block: leave as is
        if (op == OpDecorate || op == OpMemberDecorate) annotations_end = i + count;
        if ((op == OpTypePointer || op == OpTypeForwardPointer) && count >= 3 &&
            out[i + 2] == Uniform)
            out[i + 2] = StorageBuffer;
        if (op == OpVariable && count >= 4 && out[i + 3] == Uniform) {
            out[i + 3] = StorageBuffer;
            converted.push_back(out[i + 2]);
        }
        i += count;
    }
    if (converted.empty() || annotations_end == 0) return out;
    std::vector<std::uint32_t> decorations;
    for (std::uint32_t id : converted)
        decorations.insert(decorations.end(), {(3u << 16) | OpDecorate, id, NonWritable});
    out.insert(out.begin() + static_cast<std::ptrdiff_t>(annotations_end), decorations.begin(),
               decorations.end());
    return out;
}

VkDescriptorType descriptor_type(BindingKind kind) {
    switch (kind) {
        case BindingKind::storage_image:
            return VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        case BindingKind::sampled_image:
            return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        case BindingKind::storage_buffer:
            return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        case BindingKind::uniform_buffer:
            return VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    }
    return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}
}  // namespace

Pipeline::Pipeline(ContextState& state, const std::string& name) : state_(state), name_(name) {
    const auto embedded = find_shader(name);
    if (embedded.empty()) throw Error(fmt::format("no embedded shader named '{}'", name));
    const std::vector<std::uint32_t> words =
        state_.uniform_blocks_as_storage
            ? uniform_blocks_as_storage(embedded)
            : std::vector<std::uint32_t>(embedded.begin(), embedded.end());
    reflection_ = reflect_spirv(words, name);
    if (reflection_.push_constant_bytes > 128)
        throw Error(
            fmt::format("shader '{}': {} bytes of push constants, more than the 128 "
                        "every Vulkan device guarantees",
                        name, reflection_.push_constant_bytes));

    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (const auto& b : reflection_.bindings) {
        bindings.push_back(
            {b.binding, descriptor_type(b.kind), b.count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    }
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    set_info.bindingCount = static_cast<std::uint32_t>(bindings.size());
    set_info.pBindings = bindings.data();
    check_vk(vkCreateDescriptorSetLayout(state_.device, &set_info, nullptr, &set_layout_),
             "vkCreateDescriptorSetLayout");

    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, reflection_.push_constant_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_;
    layout_info.pushConstantRangeCount = reflection_.push_constant_bytes ? 1 : 0;
    layout_info.pPushConstantRanges = &range;
    check_vk(vkCreatePipelineLayout(state_.device, &layout_info, nullptr, &layout_),
             "vkCreatePipelineLayout");

    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = words.size() * sizeof(std::uint32_t);
    module_info.pCode = words.data();
    VkShaderModule module = VK_NULL_HANDLE;
    check_vk(vkCreateShaderModule(state_.device, &module_info, nullptr, &module),
             "vkCreateShaderModule");

    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.layout = layout_;
    VkResult result =
        vkCreateComputePipelines(state_.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline_);
    vkDestroyShaderModule(state_.device, module, nullptr);
    check_vk(result, "vkCreateComputePipelines");
}

Pipeline::~Pipeline() {
    vkDestroyPipeline(state_.device, pipeline_, nullptr);
    vkDestroyPipelineLayout(state_.device, layout_, nullptr);
    vkDestroyDescriptorSetLayout(state_.device, set_layout_, nullptr);
}

const BindingInfo* Pipeline::binding(std::string_view name) const {
    for (const auto& b : reflection_.bindings)
        if (b.name == name) return &b;
    return nullptr;
}

glm::uvec3 Pipeline::groups_for(glm::uvec3 extent) const {
    const glm::uvec3 l = reflection_.local_size;
    return {(extent.x + l.x - 1) / l.x, (extent.y + l.y - 1) / l.y, (extent.z + l.z - 1) / l.z};
}

}  // namespace brume::gpu
