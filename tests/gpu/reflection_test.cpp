// Shader reflection: the descriptor layout and the read/write facts barriers come from.
#include <cstring>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "brume/error.h"
#include "gpu/pipeline.h"
#include "support/test_files.h"

namespace brume::gpu {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::vector<std::string> binding_names(const ShaderReflection& r) {
    std::vector<std::string> names;
    for (const auto& b : r.bindings) names.push_back(b.name);
    return names;
}

constexpr std::uint32_t k_op_name = 5;

// A copy of the module with the OpName `from` spelt `to`, which must take as many words.
std::vector<std::uint32_t> renamed(std::span<const std::uint32_t> words, const std::string& from,
                                   const std::string& to) {
    EXPECT_EQ(from.size() / 4, to.size() / 4);
    std::vector<std::uint32_t> out(words.begin(), words.end());
    for (std::size_t i = 5; i < out.size(); i += out[i] >> 16) {
        if ((out[i] & 0xffffu) != k_op_name) continue;
        char* name = reinterpret_cast<char*>(&out[i + 2]);  // NUL-terminated, padded to words
        if (name != from) continue;
        std::memset(name, 0, 4 * ((out[i] >> 16) - 2));
        std::memcpy(name, to.data(), to.size());
    }
    return out;
}

TEST(Reflection, FindsEveryBindingKindAndAccess) {
    const auto words = find_shader("tests/reflect_probe");
    ASSERT_FALSE(words.empty());
    const ShaderReflection r = reflect_spirv(words, "tests/reflect_probe");
    EXPECT_EQ(r.local_size, glm::uvec3(8, 4, 1));
    // mat4 (64) + vec4 (16) + uint (4) laid out at offsets 0, 64, 80.
    EXPECT_EQ(r.push_constant_bytes, 84u);
    ASSERT_EQ(r.bindings.size(), 7u);
    struct Expect {
        BindingKind kind;
        bool reads, writes;
    };
    const Expect expected[] = {
        {BindingKind::uniform_buffer, true, false}, {BindingKind::storage_buffer, true, false},
        {BindingKind::storage_buffer, false, true}, {BindingKind::storage_image, true, false},
        {BindingKind::storage_image, false, true},  {BindingKind::sampled_image, true, false},
        {BindingKind::storage_image, true, true},
    };
    for (std::uint32_t i = 0; i < 7; ++i) {
        SCOPED_TRACE(i);
        EXPECT_EQ(r.bindings[i].binding, i);
        EXPECT_EQ(r.bindings[i].kind, expected[i].kind);
        EXPECT_EQ(r.bindings[i].reads, expected[i].reads);
        EXPECT_EQ(r.bindings[i].writes, expected[i].writes);
    }
}

TEST(Reflection, NamesEachBindingByItsVariableOrElseItsBlockTypeInSnakeCase) {
    // Instance names (`uniform Params {...} params`) and plain variables keep their names.
    EXPECT_THAT(binding_names(reflect_spirv(find_shader("tests/reflect_probe"), "probe")),
                ElementsAre("params", "input_buffer", "output_buffer", "in_image", "out_image",
                            "sampled", "read_write_image"));
    // `buffer Samples { float samples[]; };` has no instance name: its block type names it.
    EXPECT_THAT(binding_names(reflect_spirv(find_shader("tests/volume_probe"), "volume")),
                ElementsAre("volume_out", "volume_in", "samples"));
    EXPECT_THAT(
        binding_names(reflect_spirv(find_shader("froxel/populate"), "populate")),
        ElementsAre("froxel", "volumes", "lights", "sky", "cascades", "prev_media", "prev_radiance",
                    "out_media", "out_radiance", "out_phase", "bins", "bin_entries", "density",
                    "prev_phase", "shadow_volume", "shadow_optical_depth", "ground_fog_field"));
}

TEST(Reflection, SnakeCaseOfBlockTypeNames) {
    EXPECT_EQ(snake_case("Volumes"), "volumes");
    EXPECT_EQ(snake_case("BinEntries"), "bin_entries");
    EXPECT_EQ(snake_case("Sky"), "sky");
    EXPECT_EQ(snake_case("FroxelUniform"), "froxel_uniform");
    EXPECT_EQ(snake_case("HDRTarget"), "hdr_target");
    EXPECT_EQ(snake_case("Lut2Data"), "lut2_data");
    EXPECT_EQ(snake_case("already_snake"), "already_snake");
}

TEST(Reflection, RefusesTwoBindingsOfOneName) {
    const auto words = find_shader("tests/reflect_probe");
    // "params" and "sampled" both take two words with their terminator.
    const auto twice = renamed(words, "params", "sampled");
    const std::string msg =
        test::error_message_of([&] { reflect_spirv(twice, "tests/renamed_probe"); });
    EXPECT_THAT(msg, HasSubstr("tests/renamed_probe"));
    EXPECT_THAT(msg, HasSubstr("'sampled'"));
}

TEST(Reflection, RefusesBindingsWithoutNames) {
    // SPIR-V stripped of its names (glslc -O without -g) cannot be bound by name.
    const auto words = find_shader("tests/reflect_probe");
    std::vector<std::uint32_t> stripped(words.begin(), words.end());
    for (std::size_t i = 5; i < stripped.size(); i += stripped[i] >> 16)
        if ((stripped[i] & 0xffffu) == k_op_name) stripped[i] &= 0xffff0000u;  // -> OpNop
    const std::string msg =
        test::error_message_of([&] { reflect_spirv(stripped, "tests/stripped_probe"); });
    EXPECT_THAT(msg, HasSubstr("tests/stripped_probe"));
    EXPECT_THAT(msg, HasSubstr("no name"));
}

TEST(Reflection, EveryEmbeddedShaderReflects) {
    const auto names = embedded_shader_names();
    EXPECT_GE(names.size(), 4u);
    for (const auto& name : names) {
        SCOPED_TRACE(name);
        const ShaderReflection r = reflect_spirv(find_shader(name), name);
        EXPECT_GT(r.local_size.x * r.local_size.y * r.local_size.z, 0u);
        EXPECT_LE(r.push_constant_bytes, 128u);
    }
}

TEST(Reflection, RejectsWhatIsNotSpirv) {
    const std::uint32_t garbage[] = {1, 2, 3, 4, 5, 6};
    EXPECT_THROW(reflect_spirv(garbage, "garbage"), Error);
    const auto words = find_shader("tests/reflect_probe");
    std::vector<std::uint32_t> truncated(words.begin(), words.begin() + words.size() / 2);
    // Cut mid-instruction: the length of the last instruction runs past the end.
    truncated.back() = 0xffff0000u | (truncated.back() & 0xffffu);
    EXPECT_THROW(reflect_spirv(truncated, "truncated"), Error);
}

}  // namespace
}  // namespace brume::gpu
