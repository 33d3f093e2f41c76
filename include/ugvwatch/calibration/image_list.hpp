// Which images a calibration reads: each argument is an image file, a directory (its image files)
// or a glob pattern ("calib/*.png"). Image files are recognised by extension.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace ugvwatch::calibration {

// Sorted by path within each argument, in argument order, each file once. Throws CalibrationError
// naming the argument that does not exist, or that matches no image.
[[nodiscard]] std::vector<std::filesystem::path> expand_image_arguments(
    std::span<const std::string> arguments);

[[nodiscard]] bool has_image_extension(const std::filesystem::path& path);

}  // namespace ugvwatch::calibration
