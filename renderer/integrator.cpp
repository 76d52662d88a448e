#include "renderer/integrator.h"

#include "renderer/direct_integrator.h"
#include "renderer/path_tracer.h"

namespace renderer {

Image render_frame(const RayScene& scene, const Camera& camera, const RenderSettings& settings, FrameStats* stats) {
  check_tile_size(settings.tile_size);
  scene.face(camera);  // points and lines sized for this camera
  if (settings.integrator == Integrator::kPath) return render_path(scene, camera, settings, stats);
  return render_direct(scene, camera, settings, stats);
}

}  // namespace renderer
