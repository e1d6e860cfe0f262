#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/core/geometry.h"
#include "sim_service/core/coverage.h"
#include "sim_service/core/world.h"

namespace usar::sim {

/// What to draw over a world.
struct Overlay {
  /// Robot paths (id, poses in order), drawn as polylines in one colour per robot.
  std::vector<std::pair<std::string, std::vector<Pose2D>>> paths;
  /// Ground-truth coverage: covered cells are shaded (nullptr: none).
  const CoverageTracker* coverage = nullptr;
  /// Points to mark (e.g. DifficultyReport::minima), drawn as crosses.
  std::vector<Vec2> marks;
};

struct RenderOptions {
  double pixels_per_m = 30.0;
  bool victims = true;   ///< green real, blue negative (ground truth: for metrics, docs and trials)
  bool robots = true;    ///< start poses (red, with a heading tick) and, with paths, final poses
  bool voids = true;     ///< shade void interiors and mark their openings
};

/// An 8-bit RGB raster, rows top (north) to bottom.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

/// The world as SVG text (world y points up; 1 unit = 1 m scaled by pixels_per_m).
std::string render_svg(const World& w, const Overlay& overlay = {}, const RenderOptions& o = {});

/// The world rasterised.
Image render_image(const World& w, const Overlay& overlay = {}, const RenderOptions& o = {});

/// Writes an image as PNG; throws std::runtime_error naming the file and libpng's reason.
void write_png(const Image& image, const std::string& path);

/// Renders to `path`: SVG if it ends in .svg, PNG if it ends in .png; anything else throws.
void save_rendering(const World& w, const Overlay& overlay, const RenderOptions& o, const std::string& path);

}  // namespace usar::sim
