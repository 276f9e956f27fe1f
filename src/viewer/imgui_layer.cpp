#include "imgui_layer.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include "backends/vulkan/vk_check.h"
#include "gpu_device.h"
#include "swapchain.h"
#include "window.h"

namespace gdmr {

namespace {
void check_vk(VkResult r) {
  if (r != VK_SUCCESS) throw VulkanError(std::string("imgui vulkan backend: ") + vk_result_name(r), r);
}
}  // namespace

ImGuiLayer::ImGuiLayer(GpuDevice& gpu, Window& window, Swapchain& swapchain) : gpu_(gpu), swapchain_(swapchain) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini in whatever directory the viewer was started from
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0.0f;

  // The font atlas is the backend's only texture: a handful of combined image samplers is plenty.
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
  VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  dpi.maxSets = 16;
  dpi.poolSizeCount = 1;
  dpi.pPoolSizes = &size;
  GDMR_VK_CHECK(vkCreateDescriptorPool(gpu_.device(), &dpi, nullptr, &pool_));

  ImGui_ImplGlfw_InitForVulkan(window.handle(), true);
  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = gpu_.instance();
  info.PhysicalDevice = gpu_.physical();
  info.Device = gpu_.device();
  info.QueueFamily = gpu_.queue_family();
  info.Queue = gpu_.queue();
  info.DescriptorPool = pool_;
  info.Subpass = 0;
  info.MinImageCount = swapchain_.min_image_count();
  info.ImageCount = swapchain_.image_count();
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = check_vk;
  ImGui_ImplVulkan_Init(&info, swapchain_.render_pass());
  generation_ = swapchain_.generation();

  // Upload the font atlas with the engine context's one-shot command buffer (same queue, waits until done).
  gpu_.context().submit_and_wait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

ImGuiLayer::~ImGuiLayer() {
  vkDeviceWaitIdle(gpu_.device());
  ImGui_ImplVulkan_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  vkDestroyDescriptorPool(gpu_.device(), pool_, nullptr);
}

void ImGuiLayer::new_frame() {
  if (swapchain_.generation() != generation_) {
    ImGui_ImplVulkan_SetMinImageCount(swapchain_.min_image_count());
    generation_ = swapchain_.generation();
  }
  ImGui_ImplVulkan_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void ImGuiLayer::render(VkCommandBuffer cmd) {
  ImGui::Render();
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
}

void ImGuiLayer::skip() { ImGui::EndFrame(); }

}  // namespace gdmr
