// The protobuf encoding of an export (src/app/foxglove_proto.cpp): each schema's
// FileDescriptorSet stands alone (it builds in an empty pool, imports first), carries Foxglove's
// published field numbers, and a JSON message of the export re-encodes to a protobuf message with
// the same values, read back through reflection.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>

#include "app/base64.hpp"
#include "app/foxglove_proto.hpp"
#include "app/foxglove_scene.hpp"
#include "bfsim/io/metric_columns.hpp"
#include "support.hpp"

namespace pb = google::protobuf;
using nlohmann::json;

namespace {

// The FileDescriptorSet of `name` built into `pool` on its own: fails if an import is missing or
// comes after the file that uses it.
const pb::Descriptor* build(pb::DescriptorPool& pool, const std::string& set_bytes, const std::string& name,
                            std::vector<std::string>* files = nullptr) {
  pb::FileDescriptorSet set;
  REQUIRE(set.ParseFromString(set_bytes));
  for (const pb::FileDescriptorProto& f : set.file()) {
    if (files) files->push_back(f.name());
    REQUIRE(pool.BuildFile(f) != nullptr);
  }
  return pool.FindMessageTypeByName(name);
}

// Schema `name` of bfsim's set, built into `pool`: its message type, which must be there and be
// declared by the set's last file, `proto_file` (the files before it are its imports, in `files`).
const pb::Descriptor* schema(pb::DescriptorPool& pool, const std::string& name, const std::string& proto_file,
                             std::vector<std::string>& files) {
  const bfsim::foxglove::ProtobufSchemas schemas;
  const pb::Descriptor* d = build(pool, schemas.descriptor_set(name), name, &files);
  REQUIRE(d != nullptr);
  CHECK(files.back() == proto_file);
  return d;
}

int number(const pb::Descriptor* d, const char* field) {
  const pb::FieldDescriptor* f = d->FindFieldByName(field);
  return f ? f->number() : -1;
}

// A leader and a spherical follower.
bfsim::Scenario two_robots() {
  return bfsim::parse_scenario(
      "name: t\ndimension: 2\nduration: 2\n"
      "controller: {law: finite_time, a: 1, b: 2, h: 3, T: 5, tick: 0.01}\n"
      "collision: {gamma: 0.5, radius: 0.2}\ngraph: {edges: [[L1, F1]]}\nrobots:\n"
      "  - {name: L1, role: leader, start: [0, 0]}\n"
      "  - {name: F1, role: follower, start: [2, -3], target: [2, -2], shape: sphere, radius: 0.25}\n",
      "t.yaml");
}

}  // namespace

TEST_CASE("foxglove protobuf: descriptor sets stand alone with Foxglove's field numbers", "[app][mcap]") {
  const bfsim::foxglove::ProtobufSchemas schemas;
  pb::DescriptorPool pool;
  std::vector<std::string> files;
  const pb::Descriptor* update = schema(pool, "foxglove.SceneUpdate", "foxglove/SceneUpdate.proto", files);
  CHECK(std::set<std::string>(files.begin(), files.end()).count("google/protobuf/timestamp.proto") == 1);
  CHECK(files.size() == std::set<std::string>(files.begin(), files.end()).size());  // each file once
  CHECK(number(update, "deletions") == 1);
  CHECK(number(update, "entities") == 2);
  const pb::Descriptor* entity = pool.FindMessageTypeByName("foxglove.SceneEntity");
  REQUIRE(entity != nullptr);
  CHECK(number(entity, "timestamp") == 1);
  CHECK(number(entity, "lifetime") == 4);
  CHECK(number(entity, "metadata") == 6);
  CHECK(number(entity, "cubes") == 8);
  CHECK(number(entity, "spheres") == 9);
  CHECK(number(entity, "cylinders") == 10);
  CHECK(number(entity, "lines") == 11);
  CHECK(number(entity, "models") == 14);
  const pb::Descriptor* line = pool.FindMessageTypeByName("foxglove.LinePrimitive");
  REQUIRE(line != nullptr);
  CHECK(number(line, "points") == 5);
  CHECK(number(line, "colors") == 7);
  CHECK(line->FindFieldByName("indices")->type() == pb::FieldDescriptor::TYPE_FIXED32);
  CHECK(line->FindEnumTypeByName("Type")->FindValueByName("LINE_LIST")->number() == 2);
  CHECK(number(pool.FindMessageTypeByName("foxglove.CylinderPrimitive"), "color") == 5);
  CHECK(pool.FindMessageTypeByName("foxglove.FrameTransform") == nullptr);  // not reached from SceneUpdate

  pb::DescriptorPool pool2;
  const pb::Descriptor* tf = build(pool2, schemas.descriptor_set("foxglove.FrameTransforms"), "foxglove.FrameTransforms");
  REQUIRE(tf != nullptr);
  const pb::Descriptor* one = pool2.FindMessageTypeByName("foxglove.FrameTransform");
  CHECK(number(one, "parent_frame_id") == 2);
  CHECK(number(one, "child_frame_id") == 3);
  CHECK(number(one, "translation") == 4);
  CHECK(number(one, "rotation") == 5);
  CHECK(number(pool2.FindMessageTypeByName("foxglove.Quaternion"), "w") == 4);
  CHECK_THROWS_AS(schemas.descriptor_set("foxglove.Nothing"), std::logic_error);
}

TEST_CASE("foxglove protobuf: a JSON message of the export re-encoded, the same values", "[app][mcap]") {
  const bfsim::Scenario sc = two_robots();
  const bfsim::foxglove::ProtobufSchemas schemas;
  pb::DescriptorPool pool;
  const pb::Descriptor* d = build(pool, schemas.descriptor_set("foxglove.SceneUpdate"), "foxglove.SceneUpdate");
  pb::DynamicMessageFactory factory(&pool);
  std::unique_ptr<pb::Message> m(factory.GetPrototype(d)->New());
  const json robots = bfsim::foxglove::robots_update(sc, 1.25, {{0.5, 0.25, 0}, {2, -3.125, 0}}, {});
  REQUIRE(m->ParseFromString(schemas.encode("foxglove.SceneUpdate", robots)));
  const pb::Reflection* r = m->GetReflection();
  REQUIRE(r->FieldSize(*m, d->FindFieldByName("entities")) == 2);
  const pb::Message& f1 = r->GetRepeatedMessage(*m, d->FindFieldByName("entities"), 1);
  const pb::Descriptor* e = f1.GetDescriptor();
  CHECK(f1.GetReflection()->GetString(f1, e->FindFieldByName("id")) == "F1");
  const pb::Message& ts = f1.GetReflection()->GetMessage(f1, e->FindFieldByName("timestamp"));
  CHECK(ts.GetReflection()->GetInt64(ts, ts.GetDescriptor()->FindFieldByName("seconds")) == 1);
  CHECK(ts.GetReflection()->GetInt32(ts, ts.GetDescriptor()->FindFieldByName("nanos")) == 250000000);
  REQUIRE(f1.GetReflection()->FieldSize(f1, e->FindFieldByName("spheres")) == 1);
  const pb::Message& sphere = f1.GetReflection()->GetRepeatedMessage(f1, e->FindFieldByName("spheres"), 0);
  const pb::Message& pose = sphere.GetReflection()->GetMessage(sphere, sphere.GetDescriptor()->FindFieldByName("pose"));
  const pb::Message& pos = pose.GetReflection()->GetMessage(pose, pose.GetDescriptor()->FindFieldByName("position"));
  CHECK(pos.GetReflection()->GetDouble(pos, pos.GetDescriptor()->FindFieldByName("y")) == -3.125);
  // The line list's type is the enum value LINE_LIST.
  const json graph = bfsim::foxglove::graph_update(sc, 0, {{0, 0, 0}, {2, -3, 0}});
  std::unique_ptr<pb::Message> g(factory.GetPrototype(d)->New());
  REQUIRE(g->ParseFromString(schemas.encode("foxglove.SceneUpdate", graph)));
  const pb::Message& ge = g->GetReflection()->GetRepeatedMessage(*g, d->FindFieldByName("entities"), 0);
  const pb::Message& gl = ge.GetReflection()->GetRepeatedMessage(ge, ge.GetDescriptor()->FindFieldByName("lines"), 0);
  CHECK(gl.GetReflection()->GetEnumValue(gl, gl.GetDescriptor()->FindFieldByName("type")) == 2);
  CHECK(gl.GetReflection()->FieldSize(gl, gl.GetDescriptor()->FindFieldByName("points")) == 2);
  // A key that is no field of the schema is a programming error, not a silent drop.
  CHECK_THROWS_AS(schemas.encode("foxglove.SceneUpdate", json{{"entitys", json::array()}}), std::logic_error);
}

TEST_CASE("foxglove protobuf: a point cloud with Foxglove's field numbers, its data the raw bytes", "[app][mcap]") {
  const bfsim::Scenario sc = two_robots();
  const bfsim::foxglove::ProtobufSchemas schemas;
  pb::DescriptorPool pool;
  std::vector<std::string> files;
  const pb::Descriptor* d = schema(pool, "foxglove.PointCloud", "foxglove/PointCloud.proto", files);
  CHECK(number(d, "timestamp") == 1);
  CHECK(number(d, "frame_id") == 2);
  CHECK(number(d, "pose") == 3);
  CHECK(number(d, "point_stride") == 4);
  CHECK(number(d, "fields") == 5);
  CHECK(number(d, "data") == 6);
  CHECK(d->FindFieldByName("point_stride")->type() == pb::FieldDescriptor::TYPE_FIXED32);
  CHECK(d->FindFieldByName("data")->type() == pb::FieldDescriptor::TYPE_BYTES);
  const pb::Descriptor* field = pool.FindMessageTypeByName("foxglove.PackedElementField");
  REQUIRE(field != nullptr);
  CHECK(number(field, "name") == 1);
  CHECK(number(field, "offset") == 2);
  CHECK(number(field, "type") == 3);
  CHECK(field->FindEnumTypeByName("NumericType")->FindValueByName("FLOAT64")->number() == 8);
  CHECK(field->FindEnumTypeByName("NumericType")->FindValueByName("UINT8")->number() == 1);

  const json cloud = bfsim::foxglove::robot_points(sc, 0.5, {{0.5, 0.25, 0}, {2, -3.125, 0}});
  pb::DynamicMessageFactory factory(&pool);
  std::unique_ptr<pb::Message> m(factory.GetPrototype(d)->New());
  REQUIRE(m->ParseFromString(schemas.encode("foxglove.PointCloud", cloud)));
  const pb::Reflection* r = m->GetReflection();
  // The JSON's base64 string is decoded: the protobuf field holds the 28-byte points themselves.
  const std::string data = r->GetString(*m, d->FindFieldByName("data"));
  CHECK(data.size() == 2 * 28);
  CHECK(data == bfsim::base64_decode(cloud["data"].get<std::string>()));
  CHECK(r->GetUInt32(*m, d->FindFieldByName("point_stride")) == 28);
  REQUIRE(r->FieldSize(*m, d->FindFieldByName("fields")) == 7);
  const pb::Message& z = r->GetRepeatedMessage(*m, d->FindFieldByName("fields"), 2);
  CHECK(z.GetReflection()->GetString(z, field->FindFieldByName("name")) == "z");
  CHECK(z.GetReflection()->GetUInt32(z, field->FindFieldByName("offset")) == 16);
  CHECK(z.GetReflection()->GetEnumValue(z, field->FindFieldByName("type")) == 8);
  // Text that is not base64 in a bytes field is refused.
  json bad = cloud;
  bad["data"] = "not base64!";
  CHECK_THROWS_AS(schemas.encode("foxglove.PointCloud", bad), std::logic_error);
}

TEST_CASE("foxglove protobuf: bfsim.Metrics keeps each present column, zeros and NaN included", "[app][mcap]") {
  const bfsim::foxglove::ProtobufSchemas schemas;
  pb::DescriptorPool pool;
  const pb::Descriptor* d = build(pool, schemas.descriptor_set("bfsim.Metrics"), "bfsim.Metrics");
  REQUIRE(d != nullptr);
  CHECK(number(d, "t") == 1);
  CHECK(number(d, "error") == 2 + static_cast<int>(bfsim::metric_column_index("error")));
  CHECK(d->field_count() == 1 + static_cast<int>(bfsim::metric_columns().size()));
  pb::DynamicMessageFactory factory(&pool);
  std::unique_ptr<pb::Message> m(factory.GetPrototype(d)->New());
  REQUIRE(m->ParseFromString(schemas.encode("bfsim.Metrics", json{{"t", 0.0}, {"error", 0.0}, {"min_separation", nullptr}})));
  const pb::Reflection* r = m->GetReflection();
  CHECK(r->HasField(*m, d->FindFieldByName("t")));  // proto2: a zero is kept
  CHECK(r->HasField(*m, d->FindFieldByName("error")));
  CHECK(!r->HasField(*m, d->FindFieldByName("min_clearance")));  // a column the row lacks stays absent
  CHECK(std::isnan(r->GetDouble(*m, d->FindFieldByName("min_separation"))));
}
