// renderer/direct_integrator.h (internal to renderer/): the `preview` and `direct` integrators
// behind render_frame (integrator.h).
//
// preview: base colour x (0.15 + 0.85 |n . view|), a headlight, no secondary rays.
// direct: base colour lit by the punctual lights (one shadow ray each per sample), by emissive
// triangles (one shadow ray per sample towards a point chosen by power, emitters.h), by the sun
// (one shadow ray per sample towards a point on its disc) and by the sky (sky_samples
// cosine-weighted occlusion rays per sample that take the sky's radiance where they escape).
// Both: escaping camera rays see the sky and the sun's disc; a transmissive hit also sends the
// camera ray straight on behind it (no refraction, at most 8 layers), tinted by its base colour
// and Fresnel transmittance. Per tile (settings.tile_size, 16 by default), camera and shadow
// rays are coherent batches (rtcIntersect1M / rtcOccluded1M), sky rays one incoherent batch.
#pragma once

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/ray_scene.h"
#include "renderer/render_settings.h"

namespace renderer {

// settings.integrator is kPreview or kDirect; the tile size is checked and the scene faced
// to the camera by the caller (render_frame).
Image render_direct(const RayScene& scene, const Camera& camera, const RenderSettings& settings, FrameStats* stats);

}  // namespace renderer
