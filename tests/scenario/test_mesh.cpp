// Robot meshes: the loader (Assimp) on the shipped OBJ and STL files and on bad files, and the
// `shape: mesh` field of a scenario (path resolution, located errors).
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "bfsim/scenario/mesh.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "support.hpp"

using namespace bfsim;
namespace fs = std::filesystem;

namespace {

using test::error_of;

std::string mesh_file(const std::string& name) { return test::source_path("assets/meshes/" + name); }

// test::kBase (2-D, L1 L2 F1) with F1 given `extra` fields (a flow-map fragment).
std::string with_f1(const std::string& extra) {
  return test::edit(test::kBase, "target: [0, -4]}", "target: [0, -4], " + extra + "}");
}

}  // namespace

TEST_CASE("load_mesh reads the shipped ground robot (OBJ) with its triangles and bounds", "[mesh]") {
  const TriangleMesh m = load_mesh(mesh_file("ground_robot.obj"));
  // tools/make_meshes.py: chassis and mast boxes (12 triangles each), four 12-gon wheels (48 each).
  CHECK(m.triangles.size() == 2 * 12 + 4 * 48);
  CHECK(m.vertices.size() == 2 * 8 + 4 * 26);
  // Assimp reads single precision: the file's values to ~1e-7 relative.
  CHECK((m.lower() - Eigen::Vector3d(-0.2, -0.2, -0.1)).norm() < 1e-7);
  CHECK((m.upper() - Eigen::Vector3d(0.2, 0.2, 0.13)).norm() < 1e-7);
  CHECK(m.bounding_radius(3) == Approx(0.27748873851).epsilon(1e-6));
  CHECK(m.bounding_radius(2) == Approx(0.27586228448).epsilon(1e-6));
  for (const auto& t : m.triangles) {
    for (std::uint32_t k : t) CHECK(k < m.vertices.size());
  }
}

TEST_CASE("the STL quadrotor is the OBJ quadrotor scaled by 1.6", "[mesh]") {
  const TriangleMesh obj = load_mesh(mesh_file("quadrotor.obj"));
  const TriangleMesh stl = load_mesh(mesh_file("quadrotor_large.stl"));
  CHECK(stl.triangles.size() == obj.triangles.size());
  CHECK(obj.triangles.size() == 4 * 8 + 4 * (4 * 12 + 4 * 16 + 4 * 8));  // hub; per arm boxes, rotor, motor
  // 354 points written, 4 shared (a motor's top centre is its rotor's bottom centre).
  CHECK(obj.vertices.size() == 350);
  CHECK(stl.vertices.size() == obj.vertices.size());  // STL repeats vertices per facet: welded
  CHECK((stl.lower() - 1.6 * obj.lower()).norm() < 1e-6);
  CHECK((stl.upper() - 1.6 * obj.upper()).norm() < 1e-6);
  CHECK(stl.bounding_radius(3) == Approx(1.6 * obj.bounding_radius(3)).epsilon(1e-6));
  // The cache gives the same object for the same path.
  CHECK(load_mesh_cached(mesh_file("quadrotor.obj")) == load_mesh_cached(mesh_file("quadrotor.obj")));
}

TEST_CASE("bad mesh files are MeshErrors with a reason", "[mesh]") {
  test::TempDir dir;
  auto reason = [](const std::string& path) -> std::string {
    try {
      load_mesh(path);
    } catch (const MeshError& e) {
      return e.what();
    }
    return "(loaded)";
  };
  CHECK_THAT(reason((dir.path() / "nope.obj").string()), Catch::Contains("no such file"));
  fs::create_directory(dir.path() / "dir.obj");
  CHECK_THAT(reason((dir.path() / "dir.obj").string()), Catch::Contains("not a regular file"));
  CHECK_THAT(reason(dir.write("m.ply", "ply\n").string()), Catch::Contains("expected an .obj or .stl file"));
  CHECK_THAT(reason(dir.write("empty.obj", "").string()), Catch::Contains("empty"));
  CHECK_THAT(reason(dir.write("text.obj", "hello world\nthis is not a mesh\n").string()),
             Catch::Contains("no triangles") || Catch::Contains("not a readable obj mesh"));
  CHECK_THAT(reason(dir.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").string()), Catch::Contains("flat"));
  CHECK_THAT(reason(dir.write("far.obj", "v 0 0 0\nv 2000 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n").string()),
             Catch::Contains("1000 m"));
  CHECK_THAT(reason(dir.write("bad.stl", "solid x\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0\n").string()),
             Catch::Contains("stl"));
}

TEST_CASE("shape: mesh reads a mesh relative to the scenario file and sizes the body by it", "[mesh][scenario]") {
  test::TempDir dir;
  fs::create_directories(dir.path() / "scen" / "m");
  fs::copy_file(mesh_file("ground_robot.obj"), dir.path() / "scen" / "m" / "rover.obj");
  const fs::path file = dir.write("scen/team.yaml", with_f1("shape: mesh, mesh: m/rover.obj"));
  const Scenario sc = load_scenario(file.string());
  const RobotSpec& f1 = sc.robots[2];
  REQUIRE(f1.mesh);
  CHECK(fs::path(*f1.mesh).is_absolute());
  CHECK(fs::equivalent(*f1.mesh, dir.path() / "scen" / "m" / "rover.obj"));
  CHECK(sc.shape_of(2) == Shape::mesh);
  CHECK(sc.bounding_radius(2) == Approx(0.27586228448).epsilon(1e-6));  // d = 2: in the plane
  CHECK(sc.radius_of(2) == sc.bounding_radius(2));
  CHECK_FALSE(sc.uniform_bodies());
}

TEST_CASE("bad mesh fields are one located line", "[mesh][scenario]") {
  test::TempDir dir;
  const std::string garbage = dir.write("garbage.obj", "this is\nnot a mesh\n").string();
  // F1 is on line 18 of test::kBase.
  CHECK_THAT(error_of(with_f1("shape: mesh, mesh: no/such.obj")),
             Catch::StartsWith("s.yaml:18:") && Catch::Contains(": robots.F1.mesh: 'no/such.obj': no such file"));
  CHECK_THAT(error_of(with_f1("shape: mesh, mesh: " + garbage)),
             Catch::StartsWith("s.yaml:18:") && Catch::Contains("robots.F1.mesh: '") &&
                 (Catch::Contains("no triangles") || Catch::Contains("not a readable obj mesh")));
  CHECK_THAT(error_of(with_f1("shape: mesh")), Catch::Contains("robots.F1.shape: shape: mesh needs a mesh file"));
  CHECK_THAT(error_of(with_f1("mesh: " + mesh_file("quadrotor.obj"))),
             Catch::Contains("robots.F1.mesh: a mesh file is for shape: mesh"));
  CHECK_THAT(error_of(with_f1("shape: mesh, radius: 0.3, mesh: " + mesh_file("quadrotor.obj"))),
             Catch::Contains("robots.F1.radius: a mesh has its own size"));
  CHECK_THAT(error_of(with_f1("shape: mesh, mesh: [a, b]")), Catch::Contains("robots.F1.mesh: expected text"));
  CHECK_THAT(error_of(with_f1("shape: blob")), Catch::Contains("expected sphere, cylinder, box or mesh, got 'blob'"));
  // Through --set: the argument is the location.
  try {
    parse_scenario(test::kBase, "s.yaml", {{"robots.F1.shape=mesh"}, {"robots.F1.mesh=missing.stl"}});
    FAIL("accepted a missing mesh");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::StartsWith("--set 'robots.F1.mesh=missing.stl':1:") &&
                                          Catch::Contains("robots.F1.mesh: 'missing.stl': no such file"));
  }
}

TEST_CASE("mesh starts closer than their bounding radii are refused", "[mesh][scenario]") {
  // Two ground robots (0.276 m in the plane each) 0.5 m apart overlap.
  const std::string m = mesh_file("ground_robot.obj");
  std::string y = with_f1("shape: mesh, mesh: " + m);
  y = test::edit(y, "{name: L1, role: leader, start: [0, 0]}", "{name: L1, role: leader, start: [0.5, -3.5], shape: mesh, mesh: " + m + "}");
  y = test::edit(y, "start: [0.5, -3.5], target", "start: [0.5, -3.0], target");
  CHECK_THAT(error_of(y), Catch::Contains("robots.F1.start") && Catch::Contains("sum of their bounding radii, 0.5517245"));
}

namespace {

// An OBJ cube of half-edge h about the body origin.
std::string cube_obj(const std::string& h) {
  std::string s;
  for (const char* x : {"-", ""}) {
    for (const char* y : {"-", ""}) {
      for (const char* z : {"-", ""}) s += std::string("v ") + x + h + " " + y + h + " " + z + h + "\n";
    }
  }
  return s + "f 1 2 4 3\nf 5 7 8 6\nf 1 5 6 2\nf 3 4 8 7\nf 1 3 7 5\nf 2 6 8 4\n";
}

}  // namespace

TEST_CASE("regression: a mesh file rewritten on disk is read again", "[mesh]") {
  test::TempDir dir;
  const std::string path = dir.write("cube.obj", cube_obj("0.2")).string();
  const auto first = load_mesh_cached(path);
  CHECK(first->upper().x() == Approx(0.2));
  CHECK(load_mesh_cached(path) == first);  // unchanged: the same object
  // Written in place (same inode), another size: read again.
  { std::ofstream(path, std::ios::trunc) << cube_obj("0.55"); }
  const auto bigger = load_mesh_cached(path);
  CHECK(bigger->upper().x() == Approx(0.55));
  // Rewritten at once with as many bytes: the stamps may not have moved, the content did.
  REQUIRE(cube_obj("0.3").size() == cube_obj("0.2").size());
  { std::ofstream(path, std::ios::trunc) << cube_obj("0.2"); }
  CHECK(load_mesh_cached(path)->upper().x() == Approx(0.2));
  { std::ofstream(path, std::ios::trunc) << cube_obj("0.3"); }
  CHECK(load_mesh_cached(path)->upper().x() == Approx(0.3));
  // Through a scenario: the body's size is the new file's.
  const std::string yaml = with_f1("shape: mesh, mesh: '" + path + "'");
  CHECK(parse_scenario(yaml, "s.yaml").bounding_radius(2)  /* F1 */ == Approx(0.3 * std::sqrt(2.0)));
  // A file replaced by another (a new inode, as editors save) at the same path: read again.
  fs::remove(path);
  dir.write("cube.obj", cube_obj("0.4"));
  CHECK(load_mesh_cached(path)->upper().x() == Approx(0.4));
}
