// An application's own GL context, as the embedding tests make one: EGL, surfaceless, 4.5, current.
#pragma once

#include <doctest/doctest.h>
#include <epoxy/egl.h>

namespace nlbt::test::gl {

// What an application does on its own: a surfaceless display and a 4.5 core context, current.
struct AppContext {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;

    explicit AppContext(EGLint profile = EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT) {
        auto get_platform_display =
            reinterpret_cast<PFNEGLGETPLATFORMDISPLAYPROC>(eglGetProcAddress("eglGetPlatformDisplay"));
        REQUIRE(bool(get_platform_display));
        display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        REQUIRE(display != EGL_NO_DISPLAY);
        REQUIRE(eglInitialize(display, nullptr, nullptr));
        REQUIRE(eglBindAPI(EGL_OPENGL_API));
        const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                  4,
                                  EGL_CONTEXT_MINOR_VERSION,
                                  5,
                                  EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                  profile,
                                  EGL_NONE};
        context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
        REQUIRE(context != EGL_NO_CONTEXT);
        REQUIRE(eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context));
    }
    ~AppContext() {
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display, context);
        eglTerminate(display);
    }
};

}  // namespace nlbt::test::gl
