#include "cave/ui/ui_context.hpp"

#include <algorithm>
#include <cfloat>
#include <stdexcept>
#include <system_error>

#include "cave/core/log.hpp"

namespace cave {

namespace {

// A font from `file` at `px`, or ImGui's built-in one scaled to about that size.
ImFont* add_font(ImFontAtlas& atlas, const std::filesystem::path& file, float px, std::string& warning) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(file, ec)) {
        if (ImFont* font = atlas.AddFontFromFileTTF(file.c_str(), px)) return font;
    }
    if (warning.empty()) warning = "cannot read the font " + file.string() + " (Debian package fonts-dejavu-core): ImGui's built-in font is used";
    ImFontConfig config;
    config.SizePixels = px;  // the built-in bitmap font scaled: blurrier, as readable
    return atlas.AddFontDefault(&config);
}

}  // namespace

UiContext::UiContext(AssetStore& assets, const UiOptions& options) {
    ImGuiContext* previous = ImGui::GetCurrentContext();
    context_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(context_);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini beside the program: layouts are the code's
    io.LogFilename = nullptr;
    io.BackendRendererName = "cave::Renderer (screen layer)";
    io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
    body_ = add_font(*io.Fonts, options.font_file, options.body_px, font_warning_);
    title_ = add_font(*io.Fonts, options.bold_font_file, options.title_px, font_warning_);
    small_ = add_font(*io.Fonts, options.font_file, options.small_px, font_warning_);
    io.FontDefault = body_;
    unsigned char* pixels = nullptr;
    int width = 0, height = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
    if (!pixels || width <= 0 || height <= 0) throw std::runtime_error("ui: ImGui did not build its font atlas");
    Texture texture;
    texture.name = "ui.font_atlas";
    texture.width = width;
    texture.height = height;
    texture.rgba.assign(pixels, pixels + std::size_t(width) * std::size_t(height) * 4);
    atlas_ = assets.add(std::move(texture));
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(atlas_.index)));
    io.Fonts->ClearTexData();  // the asset store has the pixels
    ImGuiStyle& style = ImGui::GetStyle();
    style.WindowRounding = 6;
    style.FrameRounding = 4;
    style.WindowBorderSize = 0;
    if (!font_warning_.empty()) log_warn("ui", "{}", font_warning_);
    reference_height_ = options.reference_height;
    if (previous) ImGui::SetCurrentContext(previous);
}

UiContext::~UiContext() { ImGui::DestroyContext(context_); }

bool UiInput::held(std::string_view key) const { return std::find(keys_down.begin(), keys_down.end(), key) != keys_down.end(); }

namespace {

// ImGui 1.86's navigation keys, as the keyboard stream names them.
constexpr std::pair<ImGuiKey_, const char*> nav_keys[] = {
    {ImGuiKey_Tab, "Tab"},       {ImGuiKey_LeftArrow, "Left"}, {ImGuiKey_RightArrow, "Right"},
    {ImGuiKey_UpArrow, "Up"},    {ImGuiKey_DownArrow, "Down"}, {ImGuiKey_Enter, "Enter"},
    {ImGuiKey_Escape, "Escape"}, {ImGuiKey_Space, "Space"},    {ImGuiKey_Backspace, "Backspace"},
};

}  // namespace

void UiContext::begin_frame(glm::uvec2 size, float dt, const UiInput* input) {
    ImGui::SetCurrentContext(context_);
    if (in_frame_) ImGui::EndFrame();  // a frame begun and never drawn (a skipped image)
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(std::max(size.x, 1u)), static_cast<float>(std::max(size.y, 1u)));
    io.DisplayFramebufferScale = ImVec2(1, 1);
    io.DeltaTime = dt > 0 ? dt : 1e-6f;  // ImGui needs time to pass, if only a little
    scale_ = io.DisplaySize.y / reference_height_;
    io.FontGlobalScale = scale_;
    const UiInput none;
    const UiInput& in = input ? *input : none;
    io.MousePos = in.mouse.x >= 0 && in.mouse.y >= 0 ? ImVec2(in.mouse.x, in.mouse.y) : ImVec2(-FLT_MAX, -FLT_MAX);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = in.mouse_down[b];
    io.MouseWheel = in.wheel;
    int slot = 0;
    for (const auto& [key, name] : nav_keys) {
        io.KeyMap[key] = slot;
        io.KeysDown[slot] = in.held(name);
        ++slot;
    }
    if (input) io.ConfigFlags |= ImGuiConfigFlags_NavEnableKeyboard;
    ImGui::NewFrame();
    in_frame_ = true;
}

void UiContext::end_frame(ScreenLayer& out) {
    ImGui::SetCurrentContext(context_);
    if (!in_frame_) throw std::logic_error("UiContext::end_frame without begin_frame");
    ImGui::Render();
    in_frame_ = false;
    if (const ImDrawData* data = ImGui::GetDrawData()) append_draw_data(*data, out);
}

void append_draw_data(const ImDrawData& data, ScreenLayer& out) {
    const ImVec2 origin = data.DisplayPos;
    for (int l = 0; l < data.CmdListsCount; ++l) {
        const ImDrawList& list = *data.CmdLists[l];
        const auto vertex_base = static_cast<std::int32_t>(out.vertices.size());
        const auto index_base = static_cast<std::uint32_t>(out.indices.size());
        for (const ImDrawVert& v : list.VtxBuffer) out.vertices.push_back({{v.pos.x - origin.x, v.pos.y - origin.y}, {v.uv.x, v.uv.y}, v.col});
        for (const ImDrawIdx i : list.IdxBuffer) out.indices.push_back(i);
        for (const ImDrawCmd& cmd : list.CmdBuffer) {
            if (cmd.UserCallback) continue;  // no callbacks are used (ResetRenderState among them)
            ScreenDraw d;
            d.clip = glm::ivec4(static_cast<int>(cmd.ClipRect.x - origin.x), static_cast<int>(cmd.ClipRect.y - origin.y),
                                static_cast<int>(cmd.ClipRect.z - origin.x + 0.5f), static_cast<int>(cmd.ClipRect.w - origin.y + 0.5f));
            d.texture.index = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(cmd.TextureId));
            d.first_index = index_base + cmd.IdxOffset;
            d.index_count = cmd.ElemCount;
            d.vertex_offset = vertex_base + static_cast<std::int32_t>(cmd.VtxOffset);
            out.draws.push_back(d);
        }
    }
}

}  // namespace cave
