// Checked reads of glTF accessors: every byte offset is proven inside its bufferView and buffer first.
#include "scene/gltf_internal.hpp"

#include <cmath>
#include <cstring>

namespace nlbt::gltf {

std::string ref(const char* array, size_t index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}
std::string ref(const char* array, int index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}

namespace {

constexpr size_t kMaxCountWithoutView = size_t(1) << 24;

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "unknown";
    }
}

size_t component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;  // matrices are never read by this loader
    }
}

// glTF's component types; 5124 (INT) and 5130 (DOUBLE) are not part of glTF 2.0 although tinygltf accepts them.
size_t component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

// One element's components from raw bytes (memcpy: glTF data need not be aligned for us).
double read_component(const uint8_t* p, int component_type, bool normalized) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            int8_t v;
            std::memcpy(&v, p, 1);
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? p[0] / 255.0 : p[0];
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t v;
            std::memcpy(&v, p, 2);
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            uint32_t v;
            std::memcpy(&v, p, 4);
            return normalized ? v / 4294967295.0 : v;
        }
        default: return 0.0;
    }
}

std::string range_text(size_t begin, size_t end) {
    return std::to_string(begin) + ".." + std::to_string(end);
}

// A bufferView proven to lie inside its buffer.
Result<std::pair<const uint8_t*, size_t>> checked_view(const Context& ctx, int view_index, const std::string& who) {
    const auto& m = ctx.model;
    if (view_index < 0 || size_t(view_index) >= m.bufferViews.size())
        return ctx.fail(who + ": " + ref("bufferViews", view_index) + " does not exist (the file has " +
                        std::to_string(m.bufferViews.size()) + ")");
    const tinygltf::BufferView& view = m.bufferViews[size_t(view_index)];
    const std::string name = ref("bufferViews", view_index);
    if (view.buffer < 0 || size_t(view.buffer) >= m.buffers.size())
        return ctx.fail(name + ": " + ref("buffers", view.buffer) + " does not exist (the file has " +
                        std::to_string(m.buffers.size()) + ")");
    const tinygltf::Buffer& buffer = m.buffers[size_t(view.buffer)];
    size_t end = 0;
    if (__builtin_add_overflow(view.byteOffset, view.byteLength, &end) || end > buffer.data.size())
        return ctx.fail(name + ": byte range " + range_text(view.byteOffset, view.byteOffset + view.byteLength) +
                        " exceeds " + ref("buffers", view.buffer) + " (length " + std::to_string(buffer.data.size()) +
                        ")");
    if (view.byteLength == 0) return ctx.fail(name + ": byteLength is 0");
    return std::pair{buffer.data.data() + view.byteOffset, view.byteLength};
}

// An accessor's layout, checked: where element i starts is base + i * stride, and the last element ends
// inside the view. base is null for an accessor without bufferView (all zeros, before sparse values).
struct Layout {
    const tinygltf::Accessor* accessor = nullptr;
    size_t components = 0;
    size_t component_bytes = 0;
    size_t element_bytes = 0;
    size_t stride = 0;
    const uint8_t* base = nullptr;
};

// Which component types an accessor may have where it is used.
enum class Allowed { Float, FloatOrSmallIntegers, UnsignedIndices };

Result<Layout> check_accessor(const Context& ctx, int index, const std::string& use, int expected_type,
                              Allowed allowed) {
    const auto& m = ctx.model;
    if (index < 0 || size_t(index) >= m.accessors.size())
        return ctx.fail(use + ": " + ref("accessors", index) + " does not exist (the file has " +
                        std::to_string(m.accessors.size()) + ")");
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    const std::string name = ref("accessors", index) + " (" + use + ")";
    Layout layout;
    layout.accessor = &a;
    if (a.type != expected_type)
        return ctx.fail(name + ": type is " + type_name(a.type) + ", expected " + type_name(expected_type));
    layout.components = component_count(a.type);
    layout.component_bytes = component_size(a.componentType);
    const int ct = a.componentType;
    const bool is_float = ct == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool is_unsigned = ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                             ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    bool permitted = false;
    switch (allowed) {
        case Allowed::Float: permitted = is_float; break;
        case Allowed::FloatOrSmallIntegers:
            permitted = layout.component_bytes != 0 && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
            break;
        case Allowed::UnsignedIndices: permitted = is_unsigned; break;
    }
    if (!permitted)
        return ctx.fail(name + ": componentType " + std::to_string(a.componentType) + " is not allowed here");
    if (a.count == 0) return ctx.fail(name + ": count is 0");
    layout.element_bytes = layout.components * layout.component_bytes;
    layout.stride = layout.element_bytes;

    if (a.bufferView >= 0) {
        auto view = checked_view(ctx, a.bufferView, name);
        if (!view) return view.error();
        const auto [bytes, length] = view.value();
        const size_t view_stride = m.bufferViews[size_t(a.bufferView)].byteStride;
        if (view_stride != 0) {
            if (view_stride < layout.element_bytes)
                return ctx.fail(name + ": " + ref("bufferViews", a.bufferView) + ".byteStride " +
                                std::to_string(view_stride) + " is less than the element size " +
                                std::to_string(layout.element_bytes));
            layout.stride = view_stride;
        }
        // offset + stride * (count - 1) + element size, without wrapping around.
        size_t span = 0, end = 0;
        const bool overflow = __builtin_mul_overflow(layout.stride, a.count - 1, &span) ||
                              __builtin_add_overflow(span, layout.element_bytes, &span) ||
                              __builtin_add_overflow(span, a.byteOffset, &end);
        if (overflow || end > length) {
            const std::string range = overflow ? "starting at " + std::to_string(a.byteOffset) + " with " +
                                                     std::to_string(a.count) + " elements"
                                               : range_text(a.byteOffset, end);
            return ctx.fail(name + ": byte range " + range + " exceeds " + ref("bufferViews", a.bufferView) +
                            " (length " + std::to_string(length) + ")");
        }
        layout.base = bytes + a.byteOffset;
    } else {
        // Without a bufferView nothing bounds count by the file's size; refuse what would exhaust memory.
        if (a.count > kMaxCountWithoutView)
            return ctx.fail(name + ": count " + std::to_string(a.count) +
                            " is too large for an accessor without bufferView");
        if (!a.sparse.isSparse) ctx.warn(name + ": has neither bufferView nor sparse data; its values are all zero");
    }
    return layout;
}

// Reads element i's components into out (layout.components values).
void read_element(const Layout& layout, size_t i, double* out) {
    const tinygltf::Accessor& a = *layout.accessor;
    if (!layout.base) {
        for (size_t c = 0; c < layout.components; ++c) out[c] = 0.0;
        return;
    }
    const uint8_t* p = layout.base + i * layout.stride;
    for (size_t c = 0; c < layout.components; ++c)
        out[c] = read_component(p + c * layout.component_bytes, a.componentType, a.normalized);
}

// Applies a sparse accessor's substitutions to dense values (count × components).
template <typename T>
Status apply_sparse(const Context& ctx, const Layout& layout, const std::string& name, std::vector<T>& values) {
    const tinygltf::Accessor& a = *layout.accessor;
    if (!a.sparse.isSparse) return ok();
    const auto& s = a.sparse;
    if (s.count < 1 || size_t(s.count) > a.count)
        return ctx.fail(name + ": sparse.count " + std::to_string(s.count) + " is not within 1.." +
                        std::to_string(a.count));
    const size_t n = size_t(s.count);
    const int index_type = s.indices.componentType;
    const size_t index_bytes = index_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                               : index_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                               : index_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                                      : 0;
    if (index_bytes == 0)
        return ctx.fail(name + ": sparse.indices.componentType " + std::to_string(index_type) + " is not allowed");
    if (s.indices.byteOffset < 0 || s.values.byteOffset < 0) return ctx.fail(name + ": sparse byteOffset is negative");
    auto index_view = checked_view(ctx, s.indices.bufferView, name + " sparse.indices");
    if (!index_view) return index_view.error();
    auto value_view = checked_view(ctx, s.values.bufferView, name + " sparse.values");
    if (!value_view) return value_view.error();
    // n <= count and both views are in memory, so these products cannot wrap.
    const size_t index_end = size_t(s.indices.byteOffset) + n * index_bytes;
    if (index_end > index_view.value().second)
        return ctx.fail(name + ": sparse.indices byte range " + range_text(size_t(s.indices.byteOffset), index_end) +
                        " exceeds " + ref("bufferViews", s.indices.bufferView) + " (length " +
                        std::to_string(index_view.value().second) + ")");
    const size_t value_end = size_t(s.values.byteOffset) + n * layout.element_bytes;
    if (value_end > value_view.value().second)
        return ctx.fail(name + ": sparse.values byte range " + range_text(size_t(s.values.byteOffset), value_end) +
                        " exceeds " + ref("bufferViews", s.values.bufferView) + " (length " +
                        std::to_string(value_view.value().second) + ")");

    const uint8_t* indices = index_view.value().first + s.indices.byteOffset;
    Layout packed = layout;
    packed.base = value_view.value().first + s.values.byteOffset;
    packed.stride = layout.element_bytes;
    double element[4];
    int64_t previous = -1;
    for (size_t k = 0; k < n; ++k) {
        const auto target = int64_t(read_component(indices + k * index_bytes, index_type, false));
        if (target <= previous || size_t(target) >= a.count)
            return ctx.fail(name + ": sparse index " + std::to_string(target) + " at " + std::to_string(k) +
                            (target <= previous ? " is not greater than the one before it"
                                                : " is out of range (count " + std::to_string(a.count) + ")"));
        previous = target;
        read_element(packed, k, element);
        for (size_t c = 0; c < layout.components; ++c) values[size_t(target) * layout.components + c] = T(element[c]);
    }
    return ok();
}

}  // namespace

size_t accessor_count(const Context& ctx, int accessor) {
    if (accessor < 0 || size_t(accessor) >= ctx.model.accessors.size()) return 0;
    return ctx.model.accessors[size_t(accessor)].count;
}

Result<std::pair<const uint8_t*, size_t>> buffer_view_bytes(const Context& ctx, int view, const std::string& use) {
    return checked_view(ctx, view, use);
}

Result<std::vector<float>> read_floats(const Context& ctx, int accessor, const std::string& use, int expected_type,
                                       Components components) {
    auto layout =
        check_accessor(ctx, accessor, use, expected_type,
                       components == Components::FloatOrIntegers ? Allowed::FloatOrSmallIntegers : Allowed::Float);
    if (!layout) return layout.error();
    const Layout& l = layout.value();
    const std::string name = ref("accessors", accessor) + " (" + use + ")";
    std::vector<float> values(l.accessor->count * l.components);
    double element[4];
    for (size_t i = 0; i < l.accessor->count; ++i) {
        read_element(l, i, element);
        for (size_t c = 0; c < l.components; ++c) values[i * l.components + c] = float(element[c]);
    }
    NLBT_TRY(apply_sparse(ctx, l, name, values));
    for (size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i]))
            return ctx.fail(name + ": element " + std::to_string(i / l.components) + " is " +
                            (std::isnan(values[i]) ? "NaN" : "infinite"));
    }
    return values;
}

Result<std::vector<uint32_t>> read_indices(const Context& ctx, int accessor, const std::string& use) {
    auto layout = check_accessor(ctx, accessor, use, TINYGLTF_TYPE_SCALAR, Allowed::UnsignedIndices);
    if (!layout) return layout.error();
    const Layout& l = layout.value();
    const tinygltf::Accessor& a = *l.accessor;
    const std::string name = ref("accessors", accessor) + " (" + use + ")";
    if (a.normalized) return ctx.fail(name + ": indices must not be normalized");
    std::vector<uint32_t> values(a.count);
    double element[1];
    for (size_t i = 0; i < a.count; ++i) {
        read_element(l, i, element);
        values[i] = uint32_t(element[0]);
    }
    NLBT_TRY(apply_sparse(ctx, l, name, values));
    return values;
}

}  // namespace nlbt::gltf
