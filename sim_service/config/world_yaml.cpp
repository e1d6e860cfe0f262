#include "sim_service/config/world_yaml.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/config/yaml_reader.h"
#include "sim_service/core/generator.h"

namespace usar::sim {

using config::ConfigError;
using config::Errors;
using config::IntRange;
using config::MapReader;
using config::Range;

namespace {

World read_world(const YAML::Node& node, const std::string& origin) {
  Errors errors;
  World w;
  {
    MapReader m(node, origin, "", errors);
    m.get("name", w.name);
    int seed = 0;
    m.get("seed", seed, IntRange{0, 2147483647});
    w.seed = static_cast<std::uint32_t>(seed);
    std::vector<double> size{w.width, w.height};
    m.get("size_m", size, Range{1.0, 10000.0, "m"}, 2);
    w.width = size[0];
    w.height = size[1];
    for (auto& om : m.list_of_maps("obstacles")) {
      Box b;
      om.get("x", b.x);
      om.get("y", b.y);
      om.get("width", b.width, Range{0.001, 1000.0, "m"});
      om.get("height", b.height, Range{0.001, 1000.0, "m"});
      om.get("theta", b.theta, Range{-10.0, 10.0, "rad"});
      w.obstacles.push_back(b);
    }
    for (auto& vm : m.list_of_maps("voids")) {
      Void v;
      vm.get("x", v.x);
      vm.get("y", v.y);
      vm.get("width", v.width, Range{0.0, 1000.0, "m"});
      vm.get("height", v.height, Range{0.0, 1000.0, "m"});
      for (auto& opm : vm.list_of_maps("openings")) {
        std::vector<double> a{0, 0}, b{0, 0};
        opm.get("a", a, Range{}, 2);
        opm.get("b", b, Range{}, 2);
        v.openings.push_back({Vec2(a[0], a[1]), Vec2(b[0], b[1])});
      }
      w.voids.push_back(std::move(v));
    }
    for (auto& vm : m.list_of_maps("victims")) {
      Victim v;
      int id = 0, fid = 0;
      vm.get("id", id, IntRange{0, 2147483647});
      vm.get("fiducial", fid, IntRange{0, 2147483647});
      v.id = static_cast<std::uint32_t>(id);
      v.fiducial_id = static_cast<std::uint32_t>(fid);
      std::vector<double> p{0, 0};
      vm.get("position", p, Range{}, 2);
      v.position = Vec2(p[0], p[1]);
      std::string kind = "real";
      vm.get("kind", kind);
      if (kind != "real" && kind != "negative") vm.error("kind", "'" + kind + "' is not allowed (allowed: real, negative)");
      v.real = kind == "real";
      w.victims.push_back(v);
    }
    for (auto& rm : m.list_of_maps("robots")) {
      RobotStart r;
      rm.get("id", r.id);
      std::vector<double> p{0, 0, 0};
      rm.get("pose", p, Range{}, 3);
      r.pose = Pose2D{p[0], p[1], p[2]};
      if (r.id.empty()) rm.error("id", "every robot needs an id, e.g. robot_1");
      w.robots.push_back(r);
    }
  }
  errors.throw_if_any("invalid world '" + origin + "'");
  return w;
}

}  // namespace

World parse_world(const std::string& text, const std::string& origin) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  return read_world(node, origin);
}

World load_world(const std::string& file) { return read_world(config::load_file(file), file); }

std::string world_to_yaml(const World& w) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // exact round trip: load_world(save_world(w)) == w
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << w.name;
  out << YAML::Key << "seed" << YAML::Value << w.seed;
  out << YAML::Key << "size_m" << YAML::Value << YAML::Flow << std::vector<double>{w.width, w.height};
  out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const Box& b : w.obstacles)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "x" << YAML::Value << b.x << YAML::Key << "y" << YAML::Value
        << b.y << YAML::Key << "width" << YAML::Value << b.width << YAML::Key << "height" << YAML::Value << b.height
        << YAML::Key << "theta" << YAML::Value << b.theta << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "voids" << YAML::Value << YAML::BeginSeq;
  for (const Void& v : w.voids) {
    out << YAML::BeginMap << YAML::Key << "x" << YAML::Value << v.x << YAML::Key << "y" << YAML::Value << v.y
        << YAML::Key << "width" << YAML::Value << v.width << YAML::Key << "height" << YAML::Value << v.height;
    out << YAML::Key << "openings" << YAML::Value << YAML::BeginSeq;
    for (const Opening& o : v.openings)
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "a" << YAML::Value << YAML::Flow
          << std::vector<double>{o.a.x(), o.a.y()} << YAML::Key << "b" << YAML::Value << YAML::Flow
          << std::vector<double>{o.b.x(), o.b.y()} << YAML::EndMap;
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "victims" << YAML::Value << YAML::BeginSeq;
  for (const Victim& v : w.victims)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << v.id << YAML::Key << "fiducial"
        << YAML::Value << v.fiducial_id << YAML::Key << "kind" << YAML::Value << (v.real ? "real" : "negative")
        << YAML::Key << "position" << YAML::Value << YAML::Flow << std::vector<double>{v.position.x(), v.position.y()}
        << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
  for (const RobotStart& r : w.robots)
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << r.id << YAML::Key << "pose"
        << YAML::Value << YAML::Flow << std::vector<double>{r.pose.x, r.pose.y, r.pose.theta} << YAML::EndMap;
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void save_world(const World& w, const std::string& file) {
  std::ofstream f(file);
  if (!f) throw std::runtime_error("cannot write world file '" + file + "'");
  f << world_to_yaml(w);
  if (!f) throw std::runtime_error("error writing world file '" + file + "'");
}

World make_world(const WorldConfig& c) {
  World w = c.source == WorldSource::kFile ? load_world(c.file) : generate_world(c.generator);
  if (w.robots.empty()) throw std::runtime_error("world '" + w.name + "' has no robots");
  return w;
}

}  // namespace usar::sim
