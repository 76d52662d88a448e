// renderer/exr_file.h (internal to renderer/): the one place EXR scanline files are written.
#pragma once

#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>

#include <filesystem>

namespace renderer {

// Writes `rows` scanlines of `fb` under `header` to `path` atomically (renderer/atomic_file.h);
// throws renderer::Error naming the file when OpenEXR or the file system fails.
void write_exr_file(const std::filesystem::path& path, const Imf::Header& header, const Imf::FrameBuffer& fb, int rows);

}  // namespace renderer
