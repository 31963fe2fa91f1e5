// nlbt: real-time nonlinear beam tracing ("Nonlinear Beam Tracing on a GPU", Liu, Wei, Yang, Ma, Xu, Guo, Wu;
// Computer Graphics Forum 30(8), 2011). The umbrella header: everything an application uses.
//   nlbt/result.hpp    errors, results, messages
//   nlbt/image.hpp     CPU images, PNG files
//   nlbt/scene.hpp     the scene graph, its evaluation at a time, cameras
//   nlbt/gltf.hpp      glTF 2.0 loading and scene validation
//   nlbt/options.hpp   the beam renderer's options
//   nlbt/stats.hpp     a frame's figures
//   nlbt/renderer.hpp  Context and SceneRenderer: the frame loop
// nlbt/vulkan.hpp (the application's Vulkan objects) is apart: it needs <vulkan/vulkan.h>.
#pragma once

#include <nlbt/gltf.hpp>
#include <nlbt/image.hpp>
#include <nlbt/options.hpp>
#include <nlbt/renderer.hpp>
#include <nlbt/result.hpp>
#include <nlbt/scene.hpp>
#include <nlbt/stats.hpp>
#include <nlbt/version.hpp>
