// Error values inside the engine: the public ones (nlbt/result.hpp) and the macro that propagates them.
#pragma once

#include <nlbt/result.hpp>

// Propagate an error from an expression returning Result<...> (Dawn's DAWN_TRY, in miniature).
#define NLBT_TRY(expr)                                          \
    do {                                                        \
        auto&& nlbt_try_result_ = (expr);                       \
        if (!nlbt_try_result_) return nlbt_try_result_.error(); \
    } while (0)
