#include "stand_in_line/sim/world.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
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
  double radius = 0.0, top = 0.0;
  for (const auto& part : body.parts) {
    for (const auto& v : part.mesh.vertices) {
      radius = std::max(radius, std::hypot(v.x(), v.y()));
      top = std::max(top, v.z());
    }
  }
  bounds_.push_back({radius + 0.01, top + 0.01});
  person_objects_.emplace_back();
  for (const auto& part : body.parts) {
    AddObject(part.mesh, part.material, index, Eigen::Vector3d(spec.x, spec.y, 0.0), spec.facing);
  }
  bodies_.push_back(std::move(body));
  return index;
}

void World::AddBox(const BoxSpec& box) {
  if (!(box.size.minCoeff() > 0.0)) throw std::invalid_argument("box size must be > 0");
  AddObject(BoxMesh(box.size), box.material, -1, box.center, box.yaw);
  boxes_.push_back(box);
  BoxFrame f{box.center, 0.5 * box.size, std::cos(box.yaw), std::sin(box.yaw), {},
             {},         box.material};
  const double ex = std::abs(f.c) * f.half.x() + std::abs(f.s) * f.half.y();
  const double ey = std::abs(f.s) * f.half.x() + std::abs(f.c) * f.half.y();
  const Eigen::Vector3d extent(ex + 1e-9, ey + 1e-9, f.half.z() + 1e-9);
  f.lo = box.center - extent;
  f.hi = box.center + extent;
  box_frames_.push_back(f);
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
  return RayCast(from, to, {});
}

std::optional<RayHit> World::RayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                     const std::function<bool(int)>& transparent) const {
  // Most rays of the renderer and the range sensors end on the floor or a wall, which are
  // planes and boxes: those are intersected exactly here, and Bullet's ray test (the triangle
  // meshes of the bodies) runs only for rays that pass through a person's bounding cylinder.
  // Measured on a 320 x 240 pair of the foyer: ~4x fewer Bullet ray tests.
  const Eigen::Vector3d d = to - from;
  const double length = d.norm();
  if (!(length > 0.0)) return std::nullopt;
  const Eigen::Vector3d u = d / length;
  std::optional<RayHit> best;
  const auto consider = [&](double t, const Eigen::Vector3d& normal, const Eigen::Vector3d& local,
                            Material material) {
    if (t < 0.0 || t > length || (best && t >= best->distance)) return;
    RayHit h;
    h.point = from + t * u;
    h.normal = normal.dot(u) > 0.0 ? -normal : normal;
    h.local_point = local;
    h.distance = t;
    h.material = material;
    h.person = -1;
    best = h;
  };
  if (std::abs(u.z()) > 1e-12) {
    const double t = -from.z() / u.z();
    const Eigen::Vector3d p = from + t * u;
    if (std::abs(p.x()) <= kFloorHalfExtent && std::abs(p.y()) <= kFloorHalfExtent) {
      consider(t, Eigen::Vector3d::UnitZ(), Eigen::Vector3d(p.x(), p.y(), 0.0), Material::kFloor);
      if (best) best->point.z() = 0.0;  // on the plane exactly (from + t u is a rounding off it)
    }
  }
  // A box is tested exactly only if the ray crosses its axis-aligned bounds: first the
  // segment's own bounds must overlap them (six comparisons; most walls are far from a short
  // ray, e.g. sonar), then a slab test with the reciprocal direction (multiplications instead of
  // the exact test's divisions in the box's turned frame) with a margin far above rounding, so
  // that only boxes the exact test below would miss are skipped.
  const Eigen::Vector3d end_point = from + length * u;
  const Eigen::Vector3d seg_lo = from.cwiseMin(end_point), seg_hi = from.cwiseMax(end_point);
  const Eigen::Vector3d inv(1.0 / u.x(), 1.0 / u.y(), 1.0 / u.z());
  const auto crosses_bounds = [&](const BoxFrame& box) {
    if ((seg_hi.array() < box.lo.array()).any() || (seg_lo.array() > box.hi.array()).any()) {
      return false;
    }
    double t_lo = 0.0, t_hi = length;
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(inv[i])) continue;  // parallel: the segment's bounds covered it
      double t1 = (box.lo[i] - from[i]) * inv[i], t2 = (box.hi[i] - from[i]) * inv[i];
      if (t1 > t2) std::swap(t1, t2);
      t_lo = std::max(t_lo, t1);
      t_hi = std::min(t_hi, t2);
    }
    return t_lo <= t_hi + 1e-6;
  };
  for (const BoxFrame& box : box_frames_) {
    if (!crosses_bounds(box)) continue;
    // Slab test in the box's frame (turned by its yaw about +z).
    const Eigen::Vector3d o = from - box.center;
    const Eigen::Vector3d p(box.c * o.x() + box.s * o.y(), -box.s * o.x() + box.c * o.y(), o.z());
    const Eigen::Vector3d q(box.c * u.x() + box.s * u.y(), -box.s * u.x() + box.c * u.y(), u.z());
    const Eigen::Vector3d& h = box.half;
    double t_in = -std::numeric_limits<double>::infinity();
    double t_out = std::numeric_limits<double>::infinity();
    int axis_in = -1, axis_out = -1;
    bool miss = false;
    for (int i = 0; i < 3 && !miss; ++i) {
      if (std::abs(q[i]) < 1e-12) {
        miss = std::abs(p[i]) > h[i];
        continue;
      }
      double t1 = (-h[i] - p[i]) / q[i], t2 = (h[i] - p[i]) / q[i];
      if (t1 > t2) std::swap(t1, t2);
      if (t1 > t_in) {
        t_in = t1;
        axis_in = i;
      }
      if (t2 < t_out) {
        t_out = t2;
        axis_out = i;
      }
      miss = t_in > t_out || t_out < 0.0 || t_in > length;
    }
    if (miss) continue;
    // From outside: the entry face; from inside (the mesh is hollow): the exit face.
    const bool inside = t_in < 0.0;
    const double t = inside ? t_out : t_in;
    const int axis = inside ? axis_out : axis_in;
    if (axis < 0) continue;
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = 1.0;
    const Eigen::Vector3d world_n(box.c * n.x() - box.s * n.y(), box.s * n.x() + box.c * n.y(),
                                  n.z());
    consider(t, world_n, p + t * q, box.material);
  }
  // Does the ray pass through a person's bounding cylinder before the nearest floor or wall?
  const double reach = best ? best->distance + 1e-3 : length;
  bool person = false;
  for (size_t i = 0; i < people_.size() && !person; ++i) {
    if (transparent && transparent(static_cast<int>(i))) continue;
    const Eigen::Vector2d c(people_[i].x, people_[i].y);
    const Eigen::Vector2d o = from.head<2>() - c;
    const Eigen::Vector2d w = u.head<2>();
    const double rr = bounds_[i].radius * bounds_[i].radius;
    double t0 = 0.0, t1 = reach;
    const double a = w.squaredNorm();
    if (a < 1e-18) {
      if (o.squaredNorm() > rr) continue;  // vertical ray outside the cylinder
    } else {
      const double b = o.dot(w), cc = o.squaredNorm() - rr;
      const double disc = b * b - a * cc;
      if (disc < 0.0) continue;
      const double sq = std::sqrt(disc);
      t0 = std::max(t0, (-b - sq) / a);
      t1 = std::min(t1, (-b + sq) / a);
      if (t0 > t1) continue;
    }
    // ... and within its height, somewhere on that stretch.
    const double z0 = from.z() + t0 * u.z(), z1 = from.z() + t1 * u.z();
    if (std::max(z0, z1) < 0.0 || std::min(z0, z1) > bounds_[i].top) continue;
    person = true;
  }
  if (!person) return best;
  const Eigen::Vector3d end = from + std::min(length, reach) * u;
  const btVector3 a = ToBt(from);
  const btVector3 b = ToBt(end);
  // Bullet's closest hit, skipping the transparent people's body parts.
  struct Callback : btCollisionWorld::ClosestRayResultCallback {
    Callback(const btVector3& a, const btVector3& b, const std::function<bool(int)>& transparent)
        : ClosestRayResultCallback(a, b), transparent_(transparent) {}
    bool needsCollision(btBroadphaseProxy* proxy) const override {
      if (!ClosestRayResultCallback::needsCollision(proxy)) return false;
      if (!transparent_) return true;
      const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
      const int p = object->getUserIndex2();
      return p < 0 || !transparent_(p);
    }
    const std::function<bool(int)>& transparent_;
  };
  Callback callback(a, b, transparent);
  world_->rayTest(a, b, callback);
  if (!callback.hasHit()) return best;
  RayHit hit;
  hit.point = FromBt(callback.m_hitPointWorld);
  hit.normal = FromBt(callback.m_hitNormalWorld).normalized();
  if (hit.normal.dot(u) > 0.0) hit.normal = -hit.normal;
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
    d.facing = WrapAngle(p.facing);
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
