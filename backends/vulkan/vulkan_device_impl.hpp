// The Vulkan Device: submissions on a timeline, uploads and readbacks through staging memory.
#pragma once

#include "vulkan/vulkan_commands.hpp"
#include "vulkan/vulkan_context.hpp"

#include <memory>
#include <unordered_map>
#include <vector>

namespace nlbt::gpu::vk {

// Not thread-safe: one thread at a time uses a device and its objects (and, over an application's
// objects, nobody else submits to the queue meanwhile).
class VulkanDevice final : public Device {
public:
    VulkanDevice(std::shared_ptr<Context> ctx, DeviceInfo info) : ctx_(std::move(ctx)), info_(std::move(info)) {}
    ~VulkanDevice() override;
    Status init();

    const DeviceInfo& info() const override { return info_; }
    uint64_t cpu_waits() const override;
    Result<std::unique_ptr<Buffer>> create_buffer(const BufferDesc& desc) override;
    Result<std::unique_ptr<Texture>> create_texture(const TextureDesc& desc) override;
    Result<std::unique_ptr<Sampler>> create_sampler(const SamplerDesc& desc) override;
    Result<std::unique_ptr<Shader>> create_shader(const ShaderDesc& desc) override;
    Result<std::unique_ptr<Pipeline>> create_pipeline(const GraphicsPipelineDesc& desc) override;
    Result<std::unique_ptr<ComputePipeline>> create_compute_pipeline(const ComputePipelineDesc& desc) override;
    Result<std::unique_ptr<QueryPool>> create_query_pool(const QueryPoolDesc& desc) override;

    void write_buffer(Buffer& buffer, uint64_t offset, const void* data, uint64_t bytes) override;
    void write_texture(Texture& texture, const void* data) override;

    std::unique_ptr<CommandList> create_command_list() override;
    Fence submit(CommandList& commands) override;
    void wait(Fence fence) override;
    void wait_idle() override;

    void read_texture(const Texture& texture, const Rect& rect, void* out) override;
    void read_buffer(const Buffer& buffer, uint64_t offset, uint64_t bytes, void* out) override;
    void read_queries(QueryPool& pool, uint32_t first, uint32_t count, uint64_t* out) override;
    Readback read_buffer_later(const Buffer& buffer, uint64_t offset, uint64_t bytes) override;
    Readback read_queries_later(QueryPool& pool, uint32_t first, uint32_t count) override;
    bool take_readback(Readback readback, void* out, bool wait) override;
    void drop_readback(Readback readback) override;

    // Recording into an application's command buffer (vulkan_device.hpp).
    Status begin_external(VkCommandBuffer cb);
    Fence end_external();
    void abandon_external();
    VkSemaphore timeline() const { return ctx_->timeline; }
    Result<std::unique_ptr<Texture>> wrap_image(VkImage image, const TextureDesc& desc, VkImageLayout layout);
    void release_image(Texture& texture, VkImageLayout layout);

private:
    // A wait for work that only the application can submit would never return: reported instead.
    bool refuse_wait(const char* what) const;

    // Host-visible memory for uploads and readbacks, handed out linearly and reused once the
    // submission that last used it has completed.
    struct StagingChunk {
        VkBuffer buffer = VK_NULL_HANDLE;
        VkDeviceMemory memory = VK_NULL_HANDLE;
        uint8_t* mapped = nullptr;
        uint64_t size = 0, used = 0;
        uint64_t fence = 0;
    };
    struct Staging {
        VkBuffer buffer = VK_NULL_HANDLE;
        uint64_t offset = 0;
        uint8_t* data = nullptr;
    };
    struct CommandBuffer {
        VkCommandBuffer cb = VK_NULL_HANDLE;
        uint64_t fence = 0;
    };

    // The command buffer that uploads, readbacks and the next submitted list record into.
    VkCommandBuffer open();
    // Submits the open command buffer (even an empty one) and returns its fence.
    Fence flush();
    Result<Staging> stage(uint64_t bytes);
    void recycle();
    // Copies the staging bytes of finished readbacks out before their chunks can be reused.
    void harvest();
    // Converts timestamp ticks to nanoseconds (timestampPeriod, timestampValidBits).
    void to_nanoseconds(uint64_t* values, uint32_t count) const;
    void destroy_chunk(StagingChunk& chunk);

    std::shared_ptr<Context> ctx_;
    DeviceInfo info_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    std::vector<CommandBuffer> command_buffers_;
    int open_index_ = -1;
    VkCommandBuffer external_ = VK_NULL_HANDLE;  // the application's, while recording into it
    std::vector<StagingChunk> chunks_;
    struct PendingReadback {
        uint64_t fence = 0;
        const uint8_t* staged = nullptr;  // in a chunk fenced by `fence`, until harvested
        uint64_t bytes = 0;
        bool timestamps = false;
        bool harvested = false;
        std::vector<uint8_t> data;
    };
    std::unordered_map<Readback, PendingReadback> readbacks_;
    Readback next_readback_ = 1;
};

}  // namespace nlbt::gpu::vk
