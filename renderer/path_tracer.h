// renderer/path_tracer.h (internal to renderer/): the `path` integrator behind render_frame.
//
// Unidirectional path tracing in wavefronts per tile: all paths of a tile's sample are extended
// bounce by bounce in one batch (camera rays coherent, later bounces incoherent), so the
// result does not depend on threads or tile order. At every hit: next-event estimation of the
// sun (a sample on its disc) and of each punctual light (shadow rays), and of the sky by a
// cosine-distributed sample, and of emissive triangles by a point chosen by power
// (emitters.h), both combined with BSDF sampling by the power heuristic (MIS): a BSDF-sampled
// ray that hits an emitter or escapes to the sky takes its MIS weight (the density the light
// sampler would have had, measured from the last scattering vertex across thin-glass
// pass-throughs); camera rays take emission and sky in full. The path continues by sampling
// the BSDF (shading.h). Directions into refracting glass are sampled from its far side. Escaping camera rays see the sky and the sun's
// disc; escaping bounce rays see the sky only (the sun is counted by next-event estimation)
// with their MIS weight. Russian roulette from the fourth bounce (survival = max throughput,
// at most 0.95); at most `max_bounces` bounces.
// Glass (shading.h): refraction starts the next ray on the far side and, entering a volume
// through its front, absorbs exp(-sigma d) over each segment inside until it leaves; a
// pass-through of thin glass continues the ray unchanged and keeps the MIS state of the last
// scattering vertex (it is no scattering event: it counts against max_bounces + 32 passes,
// not against max_bounces). Next-event shadow rays pass thin glass, attenuated
// (shadow_transmittance), and stop at anything else.
#pragma once

#include "renderer/camera.h"
#include "renderer/image.h"
#include "renderer/ray_scene.h"
#include "renderer/render_settings.h"

namespace renderer {

// The tile size is checked and the scene faced to the camera by the caller (render_frame).
Image render_path(const RayScene& scene, const Camera& camera, const RenderSettings& settings, FrameStats* stats);

}  // namespace renderer
