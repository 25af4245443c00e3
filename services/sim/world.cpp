#include "sim/world.hpp"


#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace swap::sim {
namespace {

// Error context: "file: object 'x': key 'k' <problem>".
class Context {
 public:
  Context(std::string file, std::string object = {}) : file_(std::move(file)), object_(std::move(object)) {}
  Context withObject(const std::string& object) const { return Context(file_, object); }

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    std::string msg = file_ + ": ";
    if (!object_.empty()) msg += "object '" + object_ + "': ";
    if (!key.empty()) msg += "key '" + key + "' ";
    throw WorldError(msg + problem);
  }

 private:
  std::string file_;
  std::string object_;
};

void requireMap(const YAML::Node& n, const std::string& key, const Context& ctx) {
  if (!n.IsMap()) ctx.fail(key, "must be a mapping");
}

// Refuses keys outside `allowed` so that typos do not silently fall back to defaults.
void checkKeys(const YAML::Node& n, const std::set<std::string>& allowed, const Context& ctx) {
  for (const auto& kv : n) {
    const auto key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ctx.fail(key, "is unknown (allowed: " + list + ")");
    }
  }
}

double toNumber(const YAML::Node& n, const std::string& key, const Context& ctx) {
  if (!n.IsScalar()) ctx.fail(key, "must be a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    ctx.fail(key, "must be a number (got '" + n.Scalar() + "')");
  }
  if (!std::isfinite(v)) ctx.fail(key, "must be finite");
  return v;
}

double number(const YAML::Node& parent, const std::string& key, const Context& ctx) {
  const YAML::Node n = parent[key];
  if (!n) ctx.fail(key, "is missing");
  return toNumber(n, key, ctx);
}

double numberOr(const YAML::Node& parent, const std::string& key, double fallback, const Context& ctx) {
  const YAML::Node n = parent[key];
  return n ? toNumber(n, key, ctx) : fallback;
}

// Lengths and coordinates beyond this are typos, and would overflow facet counts or float precision.
constexpr double kMaxLength = 1e5;

double positive(const YAML::Node& parent, const std::string& key, const Context& ctx) {
  const double v = number(parent, key, ctx);
  if (!(v > 0.0)) ctx.fail(key, "must be > 0");
  if (v > kMaxLength) ctx.fail(key, "must be <= 100000");
  return v;
}

Eigen::Vector3d toVec3(const YAML::Node& n, const std::string& key, const Context& ctx) {
  if (!n.IsSequence() || n.size() != 3) ctx.fail(key, "must be a list of 3 numbers");
  const Eigen::Vector3d v(toNumber(n[0], key, ctx), toNumber(n[1], key, ctx), toNumber(n[2], key, ctx));
  if (v.cwiseAbs().maxCoeff() > kMaxLength) ctx.fail(key, "values must be within +-100000");
  return v;
}

Eigen::Vector3d vec3(const YAML::Node& parent, const std::string& key, const Context& ctx) {
  const YAML::Node n = parent[key];
  if (!n) ctx.fail(key, "is missing");
  return toVec3(n, key, ctx);
}

std::string stringOf(const YAML::Node& n, const std::string& key, const Context& ctx) {
  if (!n.IsScalar()) ctx.fail(key, "must be a string");
  return n.Scalar();
}

CapMode caps(const YAML::Node& parent, CapMode fallback, const Context& ctx) {
  const YAML::Node n = parent["caps"];
  if (!n) return fallback;
  const std::string s = stringOf(n, "caps", ctx);
  if (s == "true" || s == "both") return CapMode::kBoth;
  if (s == "false" || s == "none") return CapMode::kNone;
  if (s == "top" || s == "end") return CapMode::kTop;
  if (s == "bottom" || s == "start") return CapMode::kBottom;
  ctx.fail("caps", "must be true, false, top or bottom (got '" + s + "')");
}

Eigen::Isometry3d transform(const YAML::Node& obj, const Context& ctx) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const YAML::Node n = obj["transform"];
  if (!n) return t;
  requireMap(n, "transform", ctx);
  checkKeys(n, {"translation", "rpy_deg", "yaw_deg"}, ctx);
  if (n["translation"]) t.translation() = vec3(n, "translation", ctx);
  if (n["rpy_deg"] && n["yaw_deg"]) ctx.fail("yaw_deg", "cannot be given together with 'rpy_deg'");
  const double deg = M_PI / 180.0;
  if (n["rpy_deg"]) {
    const Eigen::Vector3d rpy = vec3(n, "rpy_deg", ctx) * deg;
    t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  } else if (n["yaw_deg"]) {
    t.linear() = Eigen::AngleAxisd(number(n, "yaw_deg", ctx) * deg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return t;
}

// Rotation taking +z onto the cylinder axis given as x|y|z or a vector.
Eigen::Matrix3d axisRotation(const YAML::Node& shape, const Context& ctx) {
  const YAML::Node n = shape["axis"];
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  if (n) {
    if (n.IsScalar()) {
      const std::string s = n.Scalar();
      if (s == "x") axis = Eigen::Vector3d::UnitX();
      else if (s == "y") axis = Eigen::Vector3d::UnitY();
      else if (s == "z") axis = Eigen::Vector3d::UnitZ();
      else ctx.fail("axis", "must be x, y, z or a list of 3 numbers (got '" + s + "')");
    } else {
      axis = toVec3(n, "axis", ctx);
      if (axis.norm() < 1e-9) ctx.fail("axis", "must not be the zero vector");
      axis.normalize();
    }
  }
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
}

const std::vector<std::string> kShapes = {"box", "cylinder", "sphere", "pipe", "torus", "elbow", "mesh"};

// Builds the object's mesh in its own frame.
IndexedMesh buildShape(const std::string& shape, const YAML::Node& s, const std::string& base_dir,
                       const TessellationParams& tess, const Context& ctx) {
  requireMap(s, shape, ctx);
  if (shape == "box") {
    checkKeys(s, {"size"}, ctx);
    const Eigen::Vector3d size = vec3(s, "size", ctx);
    if (!(size.minCoeff() > 0.0)) ctx.fail("size", "must be > 0 in every axis");
    return makeBox(size);
  }
  if (shape == "cylinder") {
    checkKeys(s, {"radius", "height", "caps", "axis"}, ctx);
    const double r = positive(s, "radius", ctx);
    const double h = positive(s, "height", ctx);
    IndexedMesh m = makeCylinder(r, h, caps(s, CapMode::kBoth, ctx), tess);
    const Eigen::Matrix3d rot = axisRotation(s, ctx);
    for (auto& v : m.vertices) v = rot * v;
    return m;
  }
  if (shape == "sphere") {
    checkKeys(s, {"radius"}, ctx);
    return makeSphere(positive(s, "radius", ctx), tess);
  }
  if (shape == "pipe") {
    checkKeys(s, {"radius", "points", "caps"}, ctx);
    const double r = positive(s, "radius", ctx);
    const YAML::Node pts = s["points"];
    if (!pts || !pts.IsSequence()) ctx.fail("points", "must be a list of [x, y, z] points");
    std::vector<Eigen::Vector3d> points;
    for (const auto& p : pts) points.push_back(toVec3(p, "points", ctx));
    try {
      return makePipe(r, points, caps(s, CapMode::kBoth, ctx), tess);
    } catch (const std::invalid_argument& e) {
      ctx.fail("points", e.what());
    }
  }
  if (shape == "torus" || shape == "elbow") {
    checkKeys(s, {"major_radius", "minor_radius", "sweep_deg", "caps"}, ctx);
    const double major = positive(s, "major_radius", ctx);
    const double minor = positive(s, "minor_radius", ctx);
    if (minor >= major) ctx.fail("minor_radius", "must be smaller than 'major_radius'");
    const double sweep = numberOr(s, "sweep_deg", shape == "torus" ? 360.0 : 90.0, ctx);
    if (!(sweep > 0.0 && sweep <= 360.0)) ctx.fail("sweep_deg", "must be in (0, 360]");
    return makeTorus(major, minor, sweep * M_PI / 180.0, caps(s, CapMode::kBoth, ctx), tess);
  }
  // mesh
  checkKeys(s, {"file", "scale"}, ctx);
  if (!s["file"]) ctx.fail("file", "is missing");
  const std::string file = stringOf(s["file"], "file", ctx);
  const std::filesystem::path path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file)
                                                                             : std::filesystem::path(base_dir) / file;
  if (!std::filesystem::is_regular_file(path)) ctx.fail("file", "names a missing mesh file '" + path.string() + "'");
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (const YAML::Node sc = s["scale"]) {
    scale = sc.IsSequence() ? toVec3(sc, "scale", ctx) : Eigen::Vector3d::Constant(toNumber(sc, "scale", ctx));
    if (!(scale.minCoeff() > 0.0)) ctx.fail("scale", "must be > 0 (mirroring would flip the normals)");
    if (scale.maxCoeff() > kMaxLength) ctx.fail("scale", "must be <= 100000");
  }
  IndexedMesh m;
  try {
    auto file_mesh = io::readMeshFile(path.string());
    m.vertices = std::move(file_mesh.vertices);
    m.triangles = std::move(file_mesh.triangles);
  } catch (const io::MeshFileError& e) {
    ctx.fail("file", std::string("could not be loaded: ") + e.what());
  }
  for (auto& v : m.vertices) v = v.cwiseProduct(scale);
  return m;
}

}  // namespace

std::vector<SemanticInfo> World::semantics() const {
  std::vector<SemanticInfo> out;
  for (const auto& o : objects)
    if (o.semantic_id > 0) out.push_back({o.semantic_id, o.semantic_class, o.name, o.area_m2});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

World parseWorld(const std::string& yaml_text, const std::string& source_name, const std::string& base_dir,
                 const TessellationParams& tess) {
  const Context file_ctx(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    file_ctx.fail("", "is not valid YAML: " + std::string(e.what()));
  }
  if (!root.IsMap()) file_ctx.fail("", "must contain a mapping with 'bounds', 'start' and 'objects'");
  checkKeys(root, {"name", "bounds", "start", "objects"}, file_ctx);

  World world;
  world.source = source_name;
  world.name = root["name"] ? stringOf(root["name"], "name", file_ctx)
                            : std::filesystem::path(source_name).stem().string();

  const YAML::Node bounds = root["bounds"];
  if (!bounds) file_ctx.fail("bounds", "is missing");
  requireMap(bounds, "bounds", file_ctx);
  checkKeys(bounds, {"min", "max"}, file_ctx);
  world.bounds = Eigen::AlignedBox3d(vec3(bounds, "min", file_ctx), vec3(bounds, "max", file_ctx));
  if (!(world.bounds.sizes().minCoeff() > 0.0)) file_ctx.fail("max", "must be greater than 'min' in every axis");

  const YAML::Node start = root["start"];
  if (!start) file_ctx.fail("start", "is missing");
  requireMap(start, "start", file_ctx);
  checkKeys(start, {"x", "y", "z", "yaw_deg"}, file_ctx);
  world.start = {number(start, "x", file_ctx), number(start, "y", file_ctx), number(start, "z", file_ctx),
                 wrapAngle(numberOr(start, "yaw_deg", 0.0, file_ctx) * M_PI / 180.0)};
  if (!world.bounds.contains(world.start.position())) file_ctx.fail("start", "must lie inside 'bounds'");

  const YAML::Node objects = root["objects"];
  if (!objects || !objects.IsSequence() || objects.size() == 0) file_ctx.fail("objects", "must be a non-empty list");
  std::map<int32_t, std::string> semantic_owner;
  std::set<std::string> names;
  size_t index = 0;
  for (const auto& obj : objects) {
    const std::string fallback_name = "#" + std::to_string(index);
    if (!obj.IsMap()) file_ctx.withObject(fallback_name).fail("", "must be a mapping");
    if (!obj["name"]) file_ctx.withObject(fallback_name).fail("name", "is missing");
    WorldObject wo;
    wo.name = stringOf(obj["name"], "name", file_ctx.withObject(fallback_name));
    const Context ctx = file_ctx.withObject(wo.name);
    if (wo.name.empty()) ctx.fail("name", "must not be empty");
    if (!names.insert(wo.name).second) ctx.fail("name", "is used by another object");
    std::set<std::string> allowed = {"name", "semantic", "class", "transform"};
    allowed.insert(kShapes.begin(), kShapes.end());
    checkKeys(obj, allowed, ctx);

    if (obj["semantic"]) {
      const double id = number(obj, "semantic", ctx);
      if (id != std::floor(id) || id <= 0.0 || id > 2147483647.0) ctx.fail("semantic", "must be an integer > 0");
      wo.semantic_id = static_cast<int32_t>(id);
      const auto [it, inserted] = semantic_owner.emplace(wo.semantic_id, wo.name);
      if (!inserted) ctx.fail("semantic", "id " + std::to_string(wo.semantic_id) + " is already used by object '" + it->second + "'");
    }
    if (obj["class"]) wo.semantic_class = stringOf(obj["class"], "class", ctx);

    std::string shape;
    for (const auto& s : kShapes)
      if (obj[s]) {
        if (!shape.empty()) ctx.fail(s, "is a second shape (object already has '" + shape + "')");
        shape = s;
      }
    if (shape.empty()) ctx.fail("", "needs one shape key: box, cylinder, sphere, pipe, torus, elbow or mesh");
    wo.shape = shape;

    const Eigen::Isometry3d pose = transform(obj, ctx);
    const IndexedMesh mesh = buildShape(shape, obj[shape], base_dir, tess, ctx);

    TriangleSoup& soup = world.soup;
    const auto v0 = static_cast<uint32_t>(soup.vertices.size());
    wo.first_triangle = static_cast<uint32_t>(soup.triangles.size());
    for (const auto& v : mesh.vertices) {
      soup.vertices.push_back(pose * v);
      wo.aabb.extend(soup.vertices.back());
    }
    for (const auto& t : mesh.triangles) {
      const std::array<uint32_t, 3> tri = {t[0] + v0, t[1] + v0, t[2] + v0};
      const double area = 0.5 * (soup.vertices[tri[1]] - soup.vertices[tri[0]])
                                    .cross(soup.vertices[tri[2]] - soup.vertices[tri[0]])
                                    .norm();
      if (area < 1e-12) continue;  // degenerate: no surface, no normal
      soup.triangles.push_back(tri);
      soup.triangle_object.push_back(static_cast<uint32_t>(index));
      soup.triangle_semantic.push_back(wo.semantic_id);
      wo.area_m2 += area;
    }
    wo.triangle_count = static_cast<uint32_t>(soup.triangles.size()) - wo.first_triangle;
    if (wo.triangle_count == 0) ctx.fail(shape, "produced no triangles");
    world.objects.push_back(std::move(wo));
    ++index;
  }
  return world;
}

World loadWorld(const std::string& path, const TessellationParams& tess) {
  std::ifstream in(path);
  if (!in) throw WorldError(path + ": cannot open world file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string base = std::filesystem::path(path).parent_path().string();
  return parseWorld(buf.str(), path, base.empty() ? "." : base, tess);
}

}  // namespace swap::sim
