// The GL context a device runs on: an owned surfaceless EGL context, or the caller's current one.
#pragma once

#include "core/error.hpp"

#include <memory>
#include <string>

namespace nlbt::gpu::gl {

class GlContext {
public:
    virtual ~GlContext() = default;
    virtual bool owned() const = 0;
    // Makes this context current on the calling thread if it is not (owned contexts only).
    virtual void make_current() {}
};

// A surfaceless EGL display and a 4.5 core context (debug when asked), current on this thread.
Result<std::unique_ptr<GlContext>> create_owned_context(bool debug);
// The context current on this thread (EGL or GLX), checked to be at least 4.5 core.
Result<std::unique_ptr<GlContext>> borrow_current_context();

// Checks the current context: version >= 4.5 and core profile. `what` names it in messages.
Status check_current_context(const std::string& what);

}  // namespace nlbt::gpu::gl
