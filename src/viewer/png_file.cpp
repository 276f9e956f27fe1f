#include "png_file.h"

#include <stb_image_write.h>

#include "core/error.h"

namespace gdmr {

void write_picture_png(const std::string& path, const Picture& p) {
  if (p.width <= 0 || p.height <= 0 || p.rgba.size() != size_t(p.width) * p.height * 4)
    throw InputError(path + ": no picture to write");
  if (!stbi_write_png(path.c_str(), p.width, p.height, 4, p.rgba.data(), p.width * 4))
    throw InputError(path + ": cannot write the PNG file");
}

}  // namespace gdmr
