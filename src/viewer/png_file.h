// Writes a window picture as PNG through stb_image_write (Debian's libstb).
#pragma once
#include <string>

#include "swapchain.h"

namespace gdmr {

// Throws InputError when the file cannot be written.
void write_picture_png(const std::string& path, const Picture& p);

}  // namespace gdmr
