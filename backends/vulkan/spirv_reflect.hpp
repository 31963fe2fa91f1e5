// Minimal SPIR-V reflection: which descriptors a shader declares, so pipelines are checked at creation.
#pragma once

#include "core/error.hpp"
#include "device/device.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace nlbt::gpu::vk {

struct ShaderBinding {
    uint32_t set = 0;
    uint32_t binding = 0;
    BindingType type = BindingType::StorageBuffer;
    bool writable = false;  // a storage buffer not declared readonly
};

struct ShaderInterface {
    std::vector<ShaderBinding> bindings;
    bool push_constants = false;
};

// Errors name the shader and the resource nlbt cannot bind (separate samplers, storage images, arrays).
Result<ShaderInterface> reflect_spirv(const std::vector<uint32_t>& spirv, const std::string& shader_name);

}  // namespace nlbt::gpu::vk
