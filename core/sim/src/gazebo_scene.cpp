// Gazebo worlds and models as scenes: SDFormat parsed by libsdformat, each
// visual's geometry placed in the world frame. The ground truth is what a
// camera sees, so visuals are read and collisions ignored.
#include <sdf/Box.hh>
#include <sdf/Console.hh>
#include <sdf/Cylinder.hh>
#include <sdf/Geometry.hh>
#include <sdf/Link.hh>
#include <sdf/Mesh.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Root.hh>
#include <sdf/Sphere.hh>
#include <sdf/Visual.hh>
#include <sdf/World.hh>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <sstream>

#include "scene_meshes.hpp"
#include "surfscout/sdk/errors.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;

constexpr const char* kModelScheme = "model://";
constexpr const char* kFileScheme = "file://";
/// Segments around a cylinder or a sphere's latitude: under 1 % of the area
/// is lost to the chords.
constexpr int kRoundSegments = 32;
/// SDFormat files are descriptions, not data: anything larger is not one.
constexpr std::uintmax_t kMaxSdfBytes = 16u << 20;

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

Eigen::Isometry3d toEigen(const ignition::math::Pose3d& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vec3(pose.Pos().X(), pose.Pos().Y(), pose.Pos().Z());
  const ignition::math::Quaterniond& q = pose.Rot();
  X.linear() = Eigen::Quaterniond(q.W(), q.X(), q.Y(), q.Z()).normalized().toRotationMatrix();
  return X;
}

std::string firstError(const sdf::Errors& errors) {
  const sdf::Error& e = errors.front();
  std::ostringstream text;
  if (e.FilePath()) text << *e.FilePath() << (e.LineNumber() ? ":" : "");
  if (e.LineNumber()) text << *e.LineNumber();
  if (e.FilePath() || e.LineNumber()) text << ": ";
  text << e.Message();
  if (errors.size() > 1) text << " (and " << errors.size() - 1 << " more)";
  return text.str();
}

/// Where model://NAME/... is looked for: the scene file's folder and its
/// parent (a model folder's siblings), then GAZEBO_MODEL_PATH's folders.
/// Gazebo's own defaults (~/.gazebo/models, the system's model folder) are
/// not searched: a scene names where its models are.
class ModelPaths {
 public:
  explicit ModelPaths(const fs::path& scene_file) {
    const fs::path folder = fs::absolute(scene_file).parent_path();
    folders_ = {folder, folder.parent_path()};
    if (const char* env = std::getenv("GAZEBO_MODEL_PATH")) {
      std::stringstream list(env);
      for (std::string entry; std::getline(list, entry, ':');)
        if (!entry.empty()) folders_.emplace_back(entry);
    }
  }

  /// The file or folder a model:// URI names, or nullopt.
  std::optional<fs::path> find(const std::string& uri) const {
    const std::string rest = uri.substr(std::string(kModelScheme).size());
    std::error_code error;
    for (const fs::path& folder : folders_) {
      if (fs::exists(folder / rest, error)) return folder / rest;
    }
    return std::nullopt;
  }

  std::string searched() const {
    std::string list;
    for (const fs::path& folder : folders_) list += (list.empty() ? "" : ", ") + folder.string();
    return list;
  }

 private:
  std::vector<fs::path> folders_;
};

void addBox(RawMesh& out, const Eigen::Isometry3d& X, const Vec3& size) {
  RawMesh box;
  for (int k = 0; k < 8; ++k) {
    box.vertices.emplace_back((k & 1 ? 0.5 : -0.5), (k & 2 ? 0.5 : -0.5), (k & 4 ? 0.5 : -0.5));
  }
  box.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  out.append(box, X, size);
}

/// A closed cylinder along z, centred on the origin.
void addCylinder(RawMesh& out, const Eigen::Isometry3d& X, double radius_m, double length_m) {
  RawMesh c;
  c.vertices = {Vec3(0, 0, -0.5 * length_m), Vec3(0, 0, 0.5 * length_m)};
  for (int k = 0; k < kRoundSegments; ++k) {
    const double a = 2 * std::numbers::pi * k / kRoundSegments;
    const Vec3 rim(radius_m * std::cos(a), radius_m * std::sin(a), 0);
    c.vertices.push_back(rim - Vec3(0, 0, 0.5 * length_m));
    c.vertices.push_back(rim + Vec3(0, 0, 0.5 * length_m));
  }
  for (int k = 0; k < kRoundSegments; ++k) {
    const int lo = 2 + 2 * k, hi = lo + 1;
    const int next_lo = 2 + 2 * ((k + 1) % kRoundSegments), next_hi = next_lo + 1;
    c.triangles.push_back({0, next_lo, lo});
    c.triangles.push_back({1, hi, next_hi});
    c.triangles.push_back({lo, next_lo, hi});
    c.triangles.push_back({hi, next_lo, next_hi});
  }
  out.append(c, X, Vec3::Ones());
}

/// A latitude-longitude sphere centred on the origin.
void addSphere(RawMesh& out, const Eigen::Isometry3d& X, double radius_m) {
  RawMesh s;
  const int rings = kRoundSegments / 2;
  for (int i = 0; i <= rings; ++i) {
    const double polar = std::numbers::pi * i / rings;
    for (int k = 0; k < kRoundSegments; ++k) {
      const double a = 2 * std::numbers::pi * k / kRoundSegments;
      s.vertices.emplace_back(radius_m * std::sin(polar) * std::cos(a),
                              radius_m * std::sin(polar) * std::sin(a), radius_m * std::cos(polar));
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int k = 0; k < kRoundSegments; ++k) {
      const int a = i * kRoundSegments + k, b = i * kRoundSegments + (k + 1) % kRoundSegments;
      const int c = a + kRoundSegments, d = b + kRoundSegments;
      s.triangles.push_back({a, c, b});  // degenerate at the poles; cleanMesh drops them
      s.triangles.push_back({b, c, d});
    }
  }
  out.append(s, X, Vec3::Ones());
}

/// Walks the models of a world or a model file and gathers their visuals.
class VisualCollector {
 public:
  VisualCollector(const fs::path& scene_file, std::string where)
      : scene_file_(scene_file), paths_(scene_file), where_(std::move(where)) {}

  void model(const sdf::Model& model, const Eigen::Isometry3d& X_W_M, const std::string& name) {
    for (uint64_t k = 0; k < model.ModelCount(); ++k) {
      const sdf::Model& child = *model.ModelByIndex(k);
      const std::string child_name = name + "::" + child.Name();
      this->model(child, X_W_M * resolved(child.SemanticPose(), "model '" + child_name + "'"),
                  child_name);
    }
    for (uint64_t k = 0; k < model.LinkCount(); ++k) {
      const sdf::Link& link = *model.LinkByIndex(k);
      const std::string link_name = "model '" + name + "', link '" + link.Name() + "'";
      const Eigen::Isometry3d X_W_L = X_W_M * resolved(link.SemanticPose(), link_name);
      for (uint64_t v = 0; v < link.VisualCount(); ++v) {
        const sdf::Visual& visual = *link.VisualByIndex(v);
        const std::string visual_name = link_name + ", visual '" + visual.Name() + "'";
        this->visual(visual, X_W_L * resolved(visual.SemanticPose(), visual_name), visual_name);
      }
    }
  }

  RawMesh take() { return std::move(mesh_); }

 private:
  Eigen::Isometry3d resolved(const sdf::SemanticPose& pose, const std::string& what) const {
    ignition::math::Pose3d X;
    const sdf::Errors errors = pose.Resolve(X);
    if (!errors.empty()) fail(what + ": its pose cannot be resolved: " + firstError(errors));
    return toEigen(X);
  }

  void visual(const sdf::Visual& visual, const Eigen::Isometry3d& X_W_V, const std::string& name) {
    const sdf::Geometry& geometry = *visual.Geom();
    switch (geometry.Type()) {
      case sdf::GeometryType::MESH:
        return mesh(*geometry.MeshShape(), X_W_V, name);
      case sdf::GeometryType::BOX: {
        const ignition::math::Vector3d size = geometry.BoxShape()->Size();
        return addBox(mesh_, X_W_V, Vec3(size.X(), size.Y(), size.Z()));
      }
      case sdf::GeometryType::CYLINDER:
        return addCylinder(mesh_, X_W_V, geometry.CylinderShape()->Radius(),
                           geometry.CylinderShape()->Length());
      case sdf::GeometryType::SPHERE:
        return addSphere(mesh_, X_W_V, geometry.SphereShape()->Radius());
      default:
        fail(name +
             ": only mesh, box, cylinder and sphere geometry can be a scene's structure "
             "(a ground plane is the box's floor: leave it out of the world)");
    }
  }

  void mesh(const sdf::Mesh& shape, const Eigen::Isometry3d& X_W_V, const std::string& name) {
    const std::string uri = shape.Uri();
    if (!shape.Submesh().empty())
      fail(name + ": submeshes ('" + shape.Submesh() + "') are not read");
    fs::path file;
    if (uri.starts_with(kModelScheme)) {
      const std::optional<fs::path> found = paths_.find(uri);
      if (!found)
        fail(name + ": mesh '" + uri + "' not found (looked in " + paths_.searched() + ")");
      file = *found;
    } else if (uri.starts_with(kFileScheme)) {
      file = uri.substr(std::string(kFileScheme).size());
    } else if (uri.find("://") != std::string::npos) {
      fail(name + ": mesh '" + uri + "': only model://, file:// and relative paths are read");
    } else {
      const fs::path defined_in =
          shape.FilePath().empty() ? scene_file_ : fs::path(shape.FilePath());
      file = defined_in.parent_path() / uri;
    }
    const ignition::math::Vector3d scale = shape.Scale();
    const Vec3 scale_xyz(scale.X(), scale.Y(), scale.Z());
    if (!scale_xyz.allFinite() || (scale_xyz.array() <= 0).any()) {
      fail(name + ": mesh scale " + std::to_string(scale.X()) + " " + std::to_string(scale.Y()) +
           " " + std::to_string(scale.Z()) + " must be positive");
    }
    mesh_.append(readMeshFile(file, where_ + ": " + name + ": mesh '" + uri + "'"), X_W_V,
                 scale_xyz);
  }

  [[noreturn]] void fail(const std::string& what) const { throw SceneError(where_ + ": " + what); }

  fs::path scene_file_;
  ModelPaths paths_;
  std::string where_;
  RawMesh mesh_;
};

fs::path sdfFileOf(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error) ? path / "model.sdf" : path;
}

}  // namespace

bool isGazeboScene(const fs::path& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) return fs::exists(path / "model.sdf", error);
  const std::string extension = lowercase(path.extension().string());
  return extension == ".world" || extension == ".sdf";
}

RawMesh readGazeboScene(const fs::path& path, const std::string& where) {
  const fs::path file = sdfFileOf(path);
  std::error_code error;
  if (!fs::is_regular_file(file, error))
    throw SceneError(where + ": " + file.string() + " is not a file");
  const std::uintmax_t bytes = fs::file_size(file, error);
  if (error) throw SceneError(where + ": " + file.string() + ": " + error.message());
  if (bytes > kMaxSdfBytes) {
    throw SceneError(where + ": " + file.string() + " is over " +
                     std::to_string(kMaxSdfBytes >> 20) + " MiB, too large for an SDFormat file");
  }
  const ModelPaths paths(file);
  sdf::ParserConfig config;
  // <include> URIs: found as the meshes are, or left unresolved (an error).
  config.SetFindCallback([&paths](const std::string& uri) {
    if (!uri.starts_with(kModelScheme)) return std::string();
    const std::optional<fs::path> found = paths.find(uri);
    return found ? found->string() : std::string();
  });
  // Its errors come back in sdf::Errors, named in the SceneError; the console
  // copy would only repeat them out of context.
  sdf::Console::Instance()->SetQuiet(true);
  sdf::Root root;
  const sdf::Errors errors = root.Load(file.string(), config);
  if (!errors.empty()) throw SceneError(where + ": cannot read it: " + firstError(errors));
  VisualCollector collector(file, where);
  if (root.Model() != nullptr) {
    collector.model(*root.Model(), toEigen(root.Model()->RawPose()), root.Model()->Name());
  }
  for (uint64_t w = 0; w < root.WorldCount(); ++w) {
    const sdf::World& world = *root.WorldByIndex(w);
    for (uint64_t k = 0; k < world.ModelCount(); ++k) {
      const sdf::Model& model = *world.ModelByIndex(k);
      ignition::math::Pose3d X_W_M;
      const sdf::Errors pose_errors = model.SemanticPose().Resolve(X_W_M);
      if (!pose_errors.empty()) {
        throw SceneError(where + ": model '" + model.Name() +
                         "': its pose cannot be resolved: " + firstError(pose_errors));
      }
      collector.model(model, toEigen(X_W_M), model.Name());
    }
  }
  RawMesh mesh = collector.take();
  if (mesh.triangles.empty()) throw SceneError(where + ": no model with a visual geometry in it");
  return mesh;
}

}  // namespace surfscout
