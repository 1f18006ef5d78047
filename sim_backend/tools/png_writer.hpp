#ifndef OPENRAL_SIM_TOOLS__PNG_WRITER_HPP_
#define OPENRAL_SIM_TOOLS__PNG_WRITER_HPP_

/// @file
/// PNG files from 8-bit RGB images (libpng).

#include <string>
#include <vector>

namespace openral::sim::tools
{

/// Write `rgb_top_down` (`width` x `height` pixels, 3 bytes each, first row at the top) to
/// `path`. @throws std::runtime_error naming the file when it cannot be written.
void write_png(const std::string & path, const std::vector<unsigned char> & rgb_top_down, int width,
               int height);

}  // namespace openral::sim::tools

#endif  // OPENRAL_SIM_TOOLS__PNG_WRITER_HPP_
