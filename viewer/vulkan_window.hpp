// The viewer's Vulkan window: its own instance, device and swapchain on a GLFW window (no GL context), two frames in
// flight, nlbt recording each frame straight into the acquired swapchain image (SceneRenderer::render_to), and the
// Dear ImGui overlay drawn over it with ImGui's Vulkan backend before the image is presented.
#pragma once

#include <nlbt/nlbt.hpp>
#include <nlbt/vulkan.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>

struct GLFWwindow;

namespace nlbt::viewer {

class VulkanWindow {
public:
    // Over a GLFW window created with GLFW_CLIENT_API = GLFW_NO_API. Errors name what is missing (no surface, no
    // device that presents to it, a missing extension).
    static Result<std::unique_ptr<VulkanWindow>> create(GLFWwindow* window, bool validation, bool overlay);
    ~VulkanWindow();

    // What nlbt's Context is created over (ContextDesc::vulkan).
    const VulkanObjects& objects() const;
    // Called once the Context exists: nlbt's timeline semaphore, signalled by every frame's submission.
    void set_context(const Context& context);

    // One frame: acquires a swapchain image (recreating the swapchain when the window changed), records nlbt's
    // frame `desc` into it (desc's size is set to the image's), then the overlay (`ui` issues the ImGui calls; null:
    // none), submits and presents. `screenshot`: also copies what is presented to that PNG (waits for it).
    // `recorded` gets the frame's result before `ui` runs (the overlay shows its figures).
    Result<FrameResult> frame(SceneRenderer& renderer, FrameDesc desc, const std::function<void()>& ui,
                              const std::optional<std::string>& screenshot, FrameResult* recorded = nullptr);

    struct Impl;

private:
    explicit VulkanWindow(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace nlbt::viewer
