#include "stand_in_line/sim/world.h"

#include <cmath>
#include <stdexcept>

#include <btBulletCollisionCommon.h>
#include <Eigen/Geometry>

namespace stand_in_line::sim {

struct World::Object {
  std::vector<btScalar> vertices;  // x, y, z per vertex [m], object frame
  std::vector<int> indices;        // three per triangle
  std::unique_ptr<btTriangleIndexVertexArray> mesh;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  std::unique_ptr<btCollisionObject> object;
};

namespace {

constexpr double kFloorHalfExtent = 100.0;  // [m]

TriangleMesh BoxMesh(const Eigen::Vector3d& size) {
  TriangleMesh mesh;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                               (i & 4) ? h.z() : -h.z());
  }
  // Two triangles per face (winding is irrelevant: rays hit both sides).
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh.triangles.push_back({f[0], f[1], f[2]});
    mesh.triangles.push_back({f[0], f[2], f[3]});
  }
  return mesh;
}

btVector3 ToBt(const Eigen::Vector3d& v) {
  return {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())};
}
Eigen::Vector3d FromBt(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

World::World()
    : configuration_(std::make_unique<btDefaultCollisionConfiguration>()),
      dispatcher_(std::make_unique<btCollisionDispatcher>(configuration_.get())),
      broadphase_(std::make_unique<btDbvtBroadphase>()),
      world_(std::make_unique<btCollisionWorld>(dispatcher_.get(), broadphase_.get(),
                                                configuration_.get())) {
  TriangleMesh floor;
  const double e = kFloorHalfExtent;
  floor.vertices = {{-e, -e, 0.0}, {e, -e, 0.0}, {e, e, 0.0}, {-e, e, 0.0}};
  floor.triangles = {{0, 1, 2}, {0, 2, 3}};
  AddObject(floor, Material::kFloor, -1, Eigen::Vector3d::Zero(), 0.0);
}

World::~World() {
  // Objects leave the world before their shapes are destroyed.
  for (auto& o : objects_) world_->removeCollisionObject(o->object.get());
}

void World::AddObject(const TriangleMesh& mesh, Material material, int person,
                      const Eigen::Vector3d& position, double yaw) {
  auto o = std::make_unique<Object>();
  for (const auto& v : mesh.vertices) {
    o->vertices.insert(o->vertices.end(), {btScalar(v.x()), btScalar(v.y()), btScalar(v.z())});
  }
  for (const auto& t : mesh.triangles) o->indices.insert(o->indices.end(), {t[0], t[1], t[2]});
  o->mesh = std::make_unique<btTriangleIndexVertexArray>(
      static_cast<int>(mesh.triangles.size()), o->indices.data(), 3 * static_cast<int>(sizeof(int)),
      static_cast<int>(mesh.vertices.size()), o->vertices.data(),
      3 * static_cast<int>(sizeof(btScalar)));
  o->shape = std::make_unique<btBvhTriangleMeshShape>(o->mesh.get(), true);
  o->shape->setMargin(0.0);
  o->object = std::make_unique<btCollisionObject>();
  o->object->setCollisionShape(o->shape.get());
  o->object->setUserIndex(static_cast<int>(material));
  o->object->setUserIndex2(person);
  Place(o.get(), position, yaw);
  world_->addCollisionObject(o->object.get());
  if (person >= 0) person_objects_[person].push_back(o.get());
  objects_.push_back(std::move(o));
}

void World::Place(Object* object, const Eigen::Vector3d& position, double yaw) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(ToBt(position));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), btScalar(yaw)));
  object->object->setWorldTransform(t);
}

std::unique_ptr<World> World::Clone() const {
  auto copy = std::make_unique<World>();
  for (const auto& p : people_) copy->AddPerson(p);
  for (const auto& b : boxes_) copy->AddBox(b);
  return copy;
}

int World::AddPerson(const PersonSpec& spec) {
  BodyModel body = BuildBody(spec);
  const int index = NumPeople();
  people_.push_back(spec);
  person_objects_.emplace_back();
  for (const auto& part : body.parts) {
    AddObject(part.mesh, part.material, index, Eigen::Vector3d(spec.x, spec.y, 0.0), spec.facing);
  }
  bodies_.push_back(std::move(body));
  return index;
}

void World::AddBox(const BoxSpec& box) {
  if (!(box.size.minCoeff() > 0.0)) throw std::invalid_argument("box size must be > 0");
  AddObject(BoxMesh(box.size), Material::kBox, -1, box.center, box.yaw);
  boxes_.push_back(box);
}

void World::SetPersonPose(int index, double x, double y, double facing) {
  if (index < 0 || index >= NumPeople()) throw std::out_of_range("no such person");
  people_[index].x = x;
  people_[index].y = y;
  people_[index].facing = facing;
  for (Object* o : person_objects_[index]) {
    Place(o, Eigen::Vector3d(x, y, 0.0), facing);
    world_->updateSingleAabb(o->object.get());
  }
}

const PersonSpec& World::Person(int index) const { return people_.at(index); }
const BodyModel& World::Body(int index) const { return bodies_.at(index); }

std::optional<RayHit> World::RayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const btVector3 a = ToBt(from);
  const btVector3 b = ToBt(to);
  btCollisionWorld::ClosestRayResultCallback callback(a, b);
  world_->rayTest(a, b, callback);
  if (!callback.hasHit()) return std::nullopt;
  RayHit hit;
  hit.point = FromBt(callback.m_hitPointWorld);
  hit.normal = FromBt(callback.m_hitNormalWorld).normalized();
  const Eigen::Vector3d dir = to - from;
  if (hit.normal.dot(dir) > 0.0) hit.normal = -hit.normal;
  const btCollisionObject* object = callback.m_collisionObject;
  hit.local_point = FromBt(object->getWorldTransform().inverse() * callback.m_hitPointWorld);
  hit.distance = (hit.point - from).norm();
  hit.material = static_cast<Material>(object->getUserIndex());
  hit.person = object->getUserIndex2();
  return hit;
}

std::vector<perception::DetectedPerson> World::Truth() const {
  std::vector<perception::DetectedPerson> truth;
  for (int i = 0; i < NumPeople(); ++i) {
    const PersonSpec& p = people_[i];
    const BodyLandmarks& lm = bodies_[i].landmarks;
    perception::DetectedPerson d;
    d.x = p.x;
    d.y = p.y;
    d.facing = perception::WrapAngle(p.facing);
    d.head_height = lm.head_top_m;
    d.chest_height = lm.chest_m;
    d.neck_height = lm.neck_m;
    d.nose_height = 0.5 * (lm.head_top_m + lm.neck_m);
    d.points = 0;
    // The major (shoulder-to-shoulder) axis is the person's y axis.
    d.ellipse_theta = std::fmod(d.facing + 0.5 * M_PI + 2.0 * M_PI, M_PI);
    d.head_x = p.x + lm.head_center.x() * std::cos(p.facing);
    d.head_y = p.y + lm.head_center.x() * std::sin(p.facing);
    truth.push_back(d);
  }
  return truth;
}

}  // namespace stand_in_line::sim
