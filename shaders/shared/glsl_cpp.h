// Lets a file of shared shader math compile both as GLSL 450 and as C++20 with GLM.
//
// Usage in C++:   #include "shared/glsl_cpp.h"  then  namespace nlbt::glsl { #include "shared/x.glsl" }
//   (glsl_cpp.h opens no namespace itself; the including file puts `using namespace glm;` in scope
//   through NLBT_GLSL_NAMESPACE_BEGIN / END.)
// Rules for shared files: no #version, no swizzles beyond single components (.x .y .z .w), float
// literals with an f suffix (0.5f: GLM will not mix float and double), no in/out/inout qualifiers
// except through NLBT_IN / NLBT_INOUT / NLBT_OUT (NLBT_IN: a large struct only read, a const reference in C++
// instead of a copy per call), functions declared NLBT_FN, no array parameters (use structs).
#ifndef NLBT_GLSL_CPP_H
#define NLBT_GLSL_CPP_H

#ifdef __cplusplus
#include <glm/glm.hpp>
#include <glm/gtc/matrix_access.hpp>
#define NLBT_FN inline
#define NLBT_IN(T) const T&
#define NLBT_INOUT(T) T&
#define NLBT_OUT(T) T&
#define NLBT_GLSL_NAMESPACE_BEGIN namespace nlbt::glsl { using namespace glm;
#define NLBT_GLSL_NAMESPACE_END }
#else
#define NLBT_FN
#define NLBT_IN(T) T
#define NLBT_INOUT(T) inout T
#define NLBT_OUT(T) out T
#define NLBT_GLSL_NAMESPACE_BEGIN
#define NLBT_GLSL_NAMESPACE_END
#endif

#endif
