#pragma once

// The simulator's Bullet collision world: the floor, static boxes (walls, counters) and people
// made of body-part meshes. All coordinates are in the scene (robot) frame (REP-103): origin on
// the floor under the left camera's optical centre, x forward, y left, z up [m].
//
// Every collision object carries its material in its user index and its person's index in its
// user index 2 (-1 for boxes and the floor). Shapes are exact triangle meshes with zero collision
// margin, so a ray hits the modelled surface itself (facets stay within 0.3 mm of the ideal
// ellipse, cylinder and sphere).

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "stand_in_line/perception/person.h"
#include "stand_in_line/sim/body.h"

class btCollisionWorld;
class btDbvtBroadphase;
class btDefaultCollisionConfiguration;
class btCollisionDispatcher;

namespace stand_in_line::sim {

// A static box, e.g. a wall or a counter.
struct BoxSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    // [m] full extents along the box's axes
  double yaw = 0.0;                                  // [rad] about +z
  Material material = Material::kBox;                // kBox (walls, counters) or kCup
};

struct RayHit {
  Eigen::Vector3d point;        // [m] scene frame
  Eigen::Vector3d normal;       // unit, scene frame, pointing back against the ray
  Eigen::Vector3d local_point;  // [m] in the hit object's frame (person frame for body parts)
  double distance = 0.0;        // [m] from the ray's start
  Material material = Material::kFloor;
  int person = -1;  // index of the person hit, -1 for boxes and the floor
};

class World {
 public:
  // An empty world with the floor (the plane z = 0, 200 m x 200 m).
  World();
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // A new world with the same people (in their current poses) and boxes.
  std::unique_ptr<World> Clone() const;

  // Adds a person at spec's pose; returns their index (0, 1, ... in order of adding).
  // Throws std::invalid_argument for body dimensions out of range (see BuildBody).
  int AddPerson(const PersonSpec& spec);
  void AddBox(const BoxSpec& box);

  // Moves person `index` to torso centre (x, y) [m] with facing [rad]. Throws std::out_of_range.
  void SetPersonPose(int index, double x, double y, double facing);

  int NumPeople() const { return static_cast<int>(people_.size()); }
  const PersonSpec& Person(int index) const;  // current pose included
  const BodyModel& Body(int index) const;     // person frame
  const std::vector<BoxSpec>& Boxes() const { return boxes_; }

  // The first surface along the segment from -> to [m], or nullopt. Not safe to call from
  // several threads at once (Bullet's broadphase keeps a shared traversal stack).
  std::optional<RayHit> RayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;
  // The same, with the people for whom `transparent(person index)` is true not there (the
  // judge measures its distance to a bystander through the person ahead). An empty function:
  // nobody is transparent.
  std::optional<RayHit> RayCast(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                const std::function<bool(int)>& transparent) const;

  // The people as the detector should report them: torso centre, facing wrapped to (-pi, pi],
  // head_height = highest point of the person, chest_height = neck - 0.20 m, points = 0.
  std::vector<perception::DetectedPerson> Truth() const;

 private:
  struct Object;  // one collision object with its mesh storage and shape
  void AddObject(const TriangleMesh& mesh, Material material, int person,
                 const Eigen::Vector3d& position, double yaw);
  static void Place(Object* object, const Eigen::Vector3d& position, double yaw);

  std::unique_ptr<btDefaultCollisionConfiguration> configuration_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btCollisionWorld> world_;
  std::vector<std::unique_ptr<Object>> objects_;
  std::vector<PersonSpec> people_;
  std::vector<BodyModel> bodies_;
  std::vector<std::vector<Object*>> person_objects_;  // non-owning, into objects_
  std::vector<BoxSpec> boxes_;
  struct Bounds {
    double radius;  // [m] of a vertical cylinder about the person's origin holding the body
    double top;     // [m]
  };
  std::vector<Bounds> bounds_;  // per person
  struct BoxFrame {
    Eigen::Vector3d center, half;
    double c, s;             // cos and sin of the yaw
    Eigen::Vector3d lo, hi;  // axis-aligned bounds in the scene frame
    Material material;
  };
  std::vector<BoxFrame> box_frames_;  // per box, for the exact ray test
};

}  // namespace stand_in_line::sim
