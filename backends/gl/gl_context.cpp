// EGL surfaceless context creation and checks of a borrowed (application-owned) context.
#include "gl/gl_context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <dlfcn.h>

#include <cstring>
#include <initializer_list>
#include <map>
#include <mutex>
#include <vector>

namespace nlbt::gpu::gl {

namespace {

std::string egl_error_name(EGLint error) {
    switch (error) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        default: return "EGL error " + std::to_string(error);
    }
}

bool has_word(const char* list, const char* word) {
    if (!list) return false;
    const size_t n = std::strlen(word);
    for (const char* p = list; (p = std::strstr(p, word)) != nullptr; p += n) {
        const bool starts = p == list || p[-1] == ' ';
        const bool ends = p[n] == ' ' || p[n] == '\0';
        if (starts && ends) return true;
    }
    return false;
}

// eglInitialize is not reference counted, and eglGetPlatformDisplay hands every caller the same
// display: terminate only displays that nobody had initialized before us, when our last user goes.
std::mutex g_display_mutex;
std::map<EGLDisplay, int> g_display_users;

void release_display(EGLDisplay display) {
    std::lock_guard lock(g_display_mutex);
    auto it = g_display_users.find(display);
    if (it == g_display_users.end()) return;  // initialized by someone else: theirs to terminate
    if (--it->second == 0) {
        g_display_users.erase(it);
        eglTerminate(display);
    }
}

Result<EGLDisplay> open_surfaceless_display() {
    // Epoxy assumes EGL 1.4 while no display is current, so fetch the 1.5 entry point by hand.
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    EGLDisplay display = EGL_NO_DISPLAY;
    if (has_word(client, "EGL_MESA_platform_surfaceless")) {
        auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYPROC>(eglGetProcAddress("eglGetPlatformDisplay"));
        if (get_platform_display) {
            display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        } else if (has_word(client, "EGL_EXT_platform_base")) {
            auto get_platform_display_ext =
                reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
            if (get_platform_display_ext)
                display = get_platform_display_ext(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        }
    }
    // Without the platform extension, Mesa still picks surfaceless when EGL_PLATFORM=surfaceless.
    if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY)
        return Error::runtime(
            "OpenGL: no EGL display (EGL_MESA_platform_surfaceless is missing and "
            "eglGetDisplay failed; try EGL_PLATFORM=surfaceless)");

    std::lock_guard lock(g_display_mutex);
    auto it = g_display_users.find(display);
    if (it != g_display_users.end()) {
        ++it->second;
        return display;
    }
    // A display initialized by the application answers eglQueryString; ours to terminate otherwise.
    const bool initialized_elsewhere = eglQueryString(display, EGL_VERSION) != nullptr;
    eglGetError();  // clears the EGL_NOT_INITIALIZED that the probe may leave
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor))
        return Error::runtime("OpenGL: eglInitialize failed (" + egl_error_name(eglGetError()) + ")");
    if (!initialized_elsewhere) g_display_users[display] = 1;
    return display;
}

class OwnedContext final : public GlContext {
public:
    OwnedContext(EGLDisplay display, EGLContext context) : display_(display), context_(context) {
        previous_display_ = eglGetCurrentDisplay();
        previous_context_ = eglGetCurrentContext();
        previous_draw_ = eglGetCurrentSurface(EGL_DRAW);
        previous_read_ = eglGetCurrentSurface(EGL_READ);
    }
    ~OwnedContext() override {
        if (context_ != EGL_NO_CONTEXT) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            eglDestroyContext(display_, context_);
        }
        if (previous_context_ != EGL_NO_CONTEXT)
            eglMakeCurrent(previous_display_, previous_draw_, previous_read_, previous_context_);
        release_display(display_);
    }
    bool owned() const override { return true; }
    void make_current() override {
        if (eglGetCurrentContext() != context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
    }
    EGLContext& context() { return context_; }

private:
    EGLDisplay display_;
    EGLContext context_;
    EGLDisplay previous_display_;
    EGLContext previous_context_;
    EGLSurface previous_draw_;
    EGLSurface previous_read_;
};

class BorrowedContext final : public GlContext {
public:
    bool owned() const override { return false; }
};

// GLX can only be current when the application loaded libGL/libGLX; never load it ourselves.
bool glx_context_current() {
    for (const char* lib : {"libGLX.so.0", "libGL.so.1"}) {
        void* handle = dlopen(lib, RTLD_NOW | RTLD_NOLOAD);
        if (!handle) continue;
        using GetCurrent = void* (*)();
        auto get_current = reinterpret_cast<GetCurrent>(dlsym(handle, "glXGetCurrentContext"));
        const bool current = get_current && get_current() != nullptr;
        dlclose(handle);
        if (current) return true;
    }
    return false;
}

// Epoxy loads libEGL and the GL library itself on first use, and aborts when it cannot: look first.
Status check_libraries() {
    auto loadable = [](std::initializer_list<const char*> names, std::string& error) {
        for (const char* name : names) {
            if (void* handle = dlopen(name, RTLD_LAZY | RTLD_LOCAL)) {
                dlclose(handle);
                return true;
            }
            if (const char* e = dlerror()) error = e;
        }
        return false;
    };
    std::string error;
    if (!loadable({"libEGL.so.1"}, error)) return Error::runtime("OpenGL: cannot load libEGL.so.1 (" + error + ")");
    if (!loadable({"libOpenGL.so.0", "libGL.so.1"}, error))
        return Error::runtime("OpenGL: cannot load libOpenGL.so.0 or libGL.so.1 (" + error + ")");
    return ok();
}

}  // namespace

Status check_current_context(const std::string& what) {
    if (!epoxy_is_desktop_gl())
        return Error::runtime("OpenGL: " + what + " is OpenGL ES; nlbt needs desktop OpenGL 4.5");
    const int version = epoxy_gl_version();
    const char* version_text = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    const std::string shown = version_text ? version_text : "unknown";
    if (version < 45) return Error::runtime("OpenGL: " + what + " is version " + shown + "; nlbt needs 4.5 core");
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    if (!(profile & GL_CONTEXT_CORE_PROFILE_BIT))
        return Error::runtime("OpenGL: " + what + " (" + shown +
                              ") is not a core profile context; nlbt needs 4.5 core");
    return ok();
}

Result<std::unique_ptr<GlContext>> create_owned_context(bool debug) {
    NLBT_TRY(check_libraries());
    auto display = open_surfaceless_display();
    if (!display) return display.error();
    const EGLDisplay dpy = display.value();
    auto fail = [&](std::string message) -> Result<std::unique_ptr<GlContext>> {
        release_display(dpy);
        return Error::runtime("OpenGL: " + message);
    };

    const char* extensions = eglQueryString(dpy, EGL_EXTENSIONS);
    const char* egl_version = eglQueryString(dpy, EGL_VERSION);
    const bool egl15 = egl_version && std::strncmp(egl_version, "1.5", 3) >= 0;
    if (!has_word(extensions, "EGL_KHR_surfaceless_context"))
        return fail("the EGL display lacks EGL_KHR_surfaceless_context");
    if (!egl15 && !has_word(extensions, "EGL_KHR_create_context"))
        return fail("the EGL display lacks EGL_KHR_create_context (needed for a 4.5 core context)");
    if (!eglBindAPI(EGL_OPENGL_API)) return fail("eglBindAPI(EGL_OPENGL_API) failed: no desktop OpenGL in EGL");

    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!has_word(extensions, "EGL_KHR_no_config_context") && !has_word(extensions, "EGL_MESA_configless_context")) {
        const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
        EGLint count = 0;
        if (!eglChooseConfig(dpy, config_attribs, &config, 1, &count) || count == 0)
            return fail("no EGL config renders desktop OpenGL");
    }

    std::vector<EGLint> attribs = {EGL_CONTEXT_MAJOR_VERSION_KHR,       4,
                                   EGL_CONTEXT_MINOR_VERSION_KHR,       5,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT_KHR};
    if (debug) {
        attribs.insert(attribs.end(), {EGL_CONTEXT_FLAGS_KHR, EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR});
    }
    attribs.push_back(EGL_NONE);
    EGLContext context = eglCreateContext(dpy, config, EGL_NO_CONTEXT, attribs.data());
    if (context == EGL_NO_CONTEXT)
        return fail("cannot create a 4.5 core context (" + egl_error_name(eglGetError()) +
                    "); the driver may not support OpenGL 4.5 core");

    auto owned = std::make_unique<OwnedContext>(dpy, context);
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
        const std::string error = egl_error_name(eglGetError());
        eglDestroyContext(dpy, context);
        owned->context() = EGL_NO_CONTEXT;
        return Error::runtime("OpenGL: eglMakeCurrent without a surface failed (" + error + ")");
    }
    NLBT_TRY(check_current_context("the created context"));
    return std::unique_ptr<GlContext>(std::move(owned));
}

Result<std::unique_ptr<GlContext>> borrow_current_context() {
    NLBT_TRY(check_libraries());
    // Ask EGL and GLX first: a GL call without a current context aborts inside epoxy.
    if (eglGetCurrentContext() == EGL_NO_CONTEXT && !glx_context_current())
        return Error::runtime("OpenGL: no GL context is current on this thread (neither EGL nor GLX)");
    NLBT_TRY(check_current_context("the current context"));
    return std::unique_ptr<GlContext>(std::make_unique<BorrowedContext>());
}

}  // namespace nlbt::gpu::gl
