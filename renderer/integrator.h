// renderer/integrator.h: renders one frame of a RayScene through a Camera.
//
//   renderer::RenderSettings s{.spp = 4, .frame = 12};
//   renderer::FrameStats stats;
//   renderer::Image img = renderer::render_frame(scene, camera, s, &stats);
//
// The integrators (RenderSettings::integrator):
//   preview  headlight shading of the base colour, no secondary rays (direct_integrator.h);
//   direct   sun, punctual lights and emissive triangles by shadow rays, sky light by occlusion
//            rays (direct_integrator.h);
//   path     unidirectional path tracing with next-event estimation and MIS (path_tracer.h).
// Escaping camera rays see the sky and the sun's disc; alpha is the fraction of a pixel's
// samples that hit geometry.
//
// The image is split into square tiles (RenderSettings::tile_size, 16 pixels by default)
// rendered in parallel with TBB. Tiles write only their own pixels and every sample is a pure
// function of (frame, pixel, sample, dimension), so the result is bit-identical for any thread
// count, tile order or tile size.
#pragma once

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/ray_scene.h"
#include "renderer/render_settings.h"

namespace renderer {

// Renders with the TBB arena of the caller (limit threads with tbb::global_control or a
// tbb::task_arena). stats, when given, receives ray counts. Throws renderer::Error for a bad
// settings.tile_size.
Image render_frame(const RayScene& scene, const Camera& camera, const RenderSettings& settings,
                   FrameStats* stats = nullptr);

}  // namespace renderer
