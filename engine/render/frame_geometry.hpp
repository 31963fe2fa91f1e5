// The frame's scene triangles in world space, as the beam passes and the atlas shading read them: every draw's
// own triangles, then the coarser LOD levels (scene/lod.hpp) that some beam chose, each emitted once a frame.
#pragma once

#include <nlbt/scene.hpp>
#include "beam/beam_pass.hpp"
#include "scene/lod.hpp"
#include "shared/composite_data.h"

#include <cstdint>
#include <vector>

namespace nlbt {

class FrameGeometry {
public:
    struct Range {
        uint32_t first = 0, end = 0;  // scene triangles [first, end) of the batch
        uint32_t count() const { return end - first; }
    };

    // Emits level 0 of every draw of `frame` into batch.triangles / triangle_ids and `shade` (one ShadeTriangle
    // per scene triangle; a hit's id indexes it). chains: per draw, its primitive's LOD chain, or null (level 0
    // only); empty: no LOD at all. All references must outlive this object.
    FrameGeometry(const Scene& scene, const SceneFrame& frame, std::vector<const LodChain*> chains, BeamBatch& batch,
                  std::vector<glsl::ShadeTriangle>& shade);

    // The triangles of draw d at `level` (clamped to its chain), emitted on first use.
    Range range(size_t d, int level = 0);
    const LodChain* chain(size_t d) const { return d < chains_.size() ? chains_[d] : nullptr; }
    size_t triangle_count() const { return shade_.size(); }

private:
    Range emit(size_t d, const std::vector<uint32_t>& indices);

    const Scene& scene_;
    const SceneFrame& frame_;
    std::vector<const LodChain*> chains_;
    BeamBatch& batch_;
    std::vector<glsl::ShadeTriangle>& shade_;
    std::vector<std::vector<Range>> ranges_;  // per draw, per level; empty range: not emitted yet
};

}  // namespace nlbt
