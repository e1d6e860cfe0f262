#include "sim_service/render/render.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim_service/core/box_geometry.h"

namespace usar::sim {
namespace {

struct Rgb {
  std::uint8_t r, g, b;
};

constexpr Rgb kBackground{255, 255, 255};
constexpr Rgb kCovered{255, 236, 170};
constexpr Rgb kVoid{228, 228, 232};
constexpr Rgb kObstacle{90, 90, 96};
constexpr Rgb kWall{20, 20, 20};
constexpr Rgb kOpening{255, 140, 0};
constexpr Rgb kReal{30, 170, 60};
constexpr Rgb kNegative{40, 90, 220};
constexpr Rgb kRobot{220, 30, 30};
constexpr Rgb kMark{200, 0, 200};
constexpr Rgb kPalette[] = {{220, 30, 30}, {30, 120, 220}, {20, 160, 80}, {230, 130, 0}, {150, 60, 200}, {0, 170, 170}};
constexpr double kWallThickness = 0.2;

std::string hex(Rgb c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

Rgb path_colour(std::size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

class Raster {
 public:
  Raster(const World& w, double ppm) : w_(w), ppm_(ppm) {
    margin_ = kWallThickness;
    img_.width = std::max(1, static_cast<int>(std::ceil((w.width + 2 * margin_) * ppm)));
    img_.height = std::max(1, static_cast<int>(std::ceil((w.height + 2 * margin_) * ppm)));
    img_.rgb.assign(static_cast<std::size_t>(img_.width) * img_.height * 3, 255);
  }
  /// World coordinates of the centre of pixel (px, py).
  Vec2 world(int px, int py) const {
    return {(px + 0.5) / ppm_ - margin_, w_.height + margin_ - (py + 0.5) / ppm_};
  }
  int px(double x) const { return static_cast<int>(std::floor((x + margin_) * ppm_)); }
  int py(double y) const { return static_cast<int>(std::floor((w_.height + margin_ - y) * ppm_)); }
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height) return;
    std::uint8_t* p = img_.at(x, y);
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  void fill_box(const Box& b, Rgb c) {
    const Aabb a = box_aabb(b);
    for (int y = py(a.y1) - 1; y <= py(a.y0) + 1; ++y)
      for (int x = px(a.x0) - 1; x <= px(a.x1) + 1; ++x)
        if (x >= 0 && y >= 0 && x < img_.width && y < img_.height && point_in_box(world(x, y), b)) set(x, y, c);
  }
  void line(const Vec2& a, const Vec2& b, Rgb c, int thickness) {
    const double len = (b - a).norm() * ppm_;
    const int steps = std::max(1, static_cast<int>(std::ceil(len * 2)));
    for (int k = 0; k <= steps; ++k) {
      const Vec2 p = a + (b - a) * (static_cast<double>(k) / steps);
      const int cx = px(p.x()), cy = py(p.y());
      for (int dy = -(thickness / 2); dy <= thickness / 2; ++dy)
        for (int dx = -(thickness / 2); dx <= thickness / 2; ++dx) set(cx + dx, cy + dy, c);
    }
  }
  Image& image() { return img_; }

 private:
  const World& w_;
  double ppm_, margin_;
  Image img_;
};

}  // namespace

Image render_image(const World& w, const Overlay& overlay, const RenderOptions& o) {
  Raster r(w, o.pixels_per_m);
  Image& img = r.image();
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Vec2 p = r.world(x, y);
      Rgb c = kBackground;
      if (o.voids)
        for (const Void& v : w.voids)
          if (p.x() >= v.x && p.x() <= v.x + v.width && p.y() >= v.y && p.y() <= v.y + v.height) c = kVoid;
      if (overlay.coverage && overlay.coverage->covered(p)) c = kCovered;
      r.set(x, y, c);
    }
  for (const Box& b : arena_walls(w, kWallThickness)) r.fill_box(b, kWall);
  for (const Box& b : w.obstacles) r.fill_box(b, kObstacle);
  if (o.voids)
    for (const Void& v : w.voids)
      for (const Opening& op : v.openings) r.line(op.a, op.b, kOpening, std::max(1, static_cast<int>(o.pixels_per_m * 0.1)));
  for (std::size_t i = 0; i < overlay.paths.size(); ++i) {
    const auto& path = overlay.paths[i].second;
    for (std::size_t k = 1; k < path.size(); ++k)
      r.line(path[k - 1].position(), path[k].position(), path_colour(i), std::max(1, static_cast<int>(o.pixels_per_m / 15)));
  }
  if (o.victims)
    for (const Victim& v : w.victims) r.fill_box({v.position.x(), v.position.y(), kVictimSize, kVictimSize, 0.0}, v.real ? kReal : kNegative);
  if (o.robots) {
    auto robot = [&](const Pose2D& p, Rgb c) {
      r.fill_box(robot_box(p, 0.4), c);
      r.line(p.position(), p.to_world({0.35, 0.0}), kWall, std::max(1, static_cast<int>(o.pixels_per_m / 15)));
    };
    for (const RobotStart& s : w.robots) robot(s.pose, kRobot);
    for (std::size_t i = 0; i < overlay.paths.size(); ++i)
      if (!overlay.paths[i].second.empty()) robot(overlay.paths[i].second.back(), path_colour(i));
  }
  for (const Vec2& m : overlay.marks) {
    r.line(m + Vec2(-0.2, -0.2), m + Vec2(0.2, 0.2), kMark, std::max(1, static_cast<int>(o.pixels_per_m / 12)));
    r.line(m + Vec2(-0.2, 0.2), m + Vec2(0.2, -0.2), kMark, std::max(1, static_cast<int>(o.pixels_per_m / 12)));
  }
  return std::move(img);
}

std::string render_svg(const World& w, const Overlay& overlay, const RenderOptions& o) {
  const double m = kWallThickness, s = o.pixels_per_m;
  std::ostringstream out;
  out.precision(6);
  // viewBox in metres with y flipped by a group transform, so coordinates stay in world units.
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << (w.width + 2 * m) * s << "\" height=\""
      << (w.height + 2 * m) * s << "\" viewBox=\"" << -m << " " << -m << " " << w.width + 2 * m << " " << w.height + 2 * m
      << "\">\n";
  out << "<title>" << w.name << " (" << w.width << " m x " << w.height << " m, " << w.obstacles.size()
      << " obstacles, " << w.voids.size() << " voids, " << w.victims.size() << " victims)</title>\n";
  out << "<g transform=\"translate(0 " << w.height << ") scale(1 -1)\">\n";
  out << "<rect x=\"0\" y=\"0\" width=\"" << w.width << "\" height=\"" << w.height << "\" fill=\"" << hex(kBackground) << "\"/>\n";
  auto rect = [&](const Box& b, Rgb c, const char* cls) {
    out << "<rect class=\"" << cls << "\" x=\"" << b.x - b.width / 2 << "\" y=\"" << b.y - b.height / 2 << "\" width=\""
        << b.width << "\" height=\"" << b.height << "\" fill=\"" << hex(c) << "\"";
    if (b.theta != 0.0) out << " transform=\"rotate(" << rad_to_deg(b.theta) << " " << b.x << " " << b.y << ")\"";
    out << "/>\n";
  };
  if (o.voids)
    for (const Void& v : w.voids) rect({v.x + v.width / 2, v.y + v.height / 2, v.width, v.height, 0.0}, kVoid, "void");
  if (overlay.coverage) {
    const double c = overlay.coverage->params().cell_m;
    for (double y = c / 2; y < w.height; y += c)
      for (double x = c / 2; x < w.width; x += c)
        if (overlay.coverage->covered({x, y})) rect({x, y, c, c, 0.0}, kCovered, "covered");
  }
  for (const Box& b : arena_walls(w, kWallThickness)) rect(b, kWall, "wall");
  for (const Box& b : w.obstacles) rect(b, kObstacle, "obstacle");
  if (o.voids)
    for (const Void& v : w.voids)
      for (const Opening& op : v.openings)
        out << "<line class=\"opening\" x1=\"" << op.a.x() << "\" y1=\"" << op.a.y() << "\" x2=\"" << op.b.x() << "\" y2=\""
            << op.b.y() << "\" stroke=\"" << hex(kOpening) << "\" stroke-width=\"0.1\"/>\n";
  for (std::size_t i = 0; i < overlay.paths.size(); ++i) {
    out << "<polyline class=\"path\" data-robot=\"" << overlay.paths[i].first << "\" fill=\"none\" stroke=\""
        << hex(path_colour(i)) << "\" stroke-width=\"0.06\" points=\"";
    for (const Pose2D& p : overlay.paths[i].second) out << p.x << "," << p.y << " ";
    out << "\"/>\n";
  }
  if (o.victims)
    for (const Victim& v : w.victims)
      rect({v.position.x(), v.position.y(), kVictimSize, kVictimSize, 0.0}, v.real ? kReal : kNegative,
           v.real ? "victim real" : "victim negative");
  if (o.robots) {
    auto robot = [&](const Pose2D& p, Rgb c) {
      rect(robot_box(p, 0.4), c, "robot");
      const Vec2 tip = p.to_world({0.35, 0.0});
      out << "<line x1=\"" << p.x << "\" y1=\"" << p.y << "\" x2=\"" << tip.x() << "\" y2=\"" << tip.y()
          << "\" stroke=\"" << hex(kWall) << "\" stroke-width=\"0.05\"/>\n";
    };
    for (const RobotStart& r : w.robots) robot(r.pose, kRobot);
    for (std::size_t i = 0; i < overlay.paths.size(); ++i)
      if (!overlay.paths[i].second.empty()) robot(overlay.paths[i].second.back(), path_colour(i));
  }
  for (const Vec2& mk : overlay.marks)
    out << "<path class=\"mark\" d=\"M " << mk.x() - 0.2 << " " << mk.y() - 0.2 << " L " << mk.x() + 0.2 << " "
        << mk.y() + 0.2 << " M " << mk.x() - 0.2 << " " << mk.y() + 0.2 << " L " << mk.x() + 0.2 << " " << mk.y() - 0.2
        << "\" stroke=\"" << hex(kMark) << "\" stroke-width=\"0.08\"/>\n";
  out << "</g>\n</svg>\n";
  return out.str();
}

void write_png(const Image& image, const std::string& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot write PNG '" + path + "': " + why);
  }
}

void save_rendering(const World& w, const Overlay& overlay, const RenderOptions& o, const std::string& path) {
  auto ends_with = [&](const char* suffix) {
    const std::string s(suffix);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends_with(".png")) {
    write_png(render_image(w, overlay, o), path);
  } else if (ends_with(".svg")) {
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write SVG '" + path + "'");
    f << render_svg(w, overlay, o);
    if (!f) throw std::runtime_error("error writing SVG '" + path + "'");
  } else {
    throw std::runtime_error("'" + path + "': the output must end in .svg or .png");
  }
}

}  // namespace usar::sim
