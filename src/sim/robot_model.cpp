#include "stand_in_line/sim/robot_model.h"

#include <cmath>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <urdf_parser/urdf_parser.h>

#include "stand_in_line/common/options.h"

namespace stand_in_line::sim {
namespace {

Eigen::Isometry3d ToEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return t;
}

class UrdfReader {
 public:
  explicit UrdfReader(const std::string& path) : path_(path) {
    if (!std::ifstream(path)) Fail("cannot open the URDF file");
    model_ = urdf::parseURDFFile(path);
    if (!model_) Fail("not a valid URDF (urdfdom could not parse it)");
    if (!model_->getRoot() || model_->getRoot()->name != "base_link") {
      Fail("the root link must be base_link");
    }
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(path_ + ": " + what);
  }

  urdf::LinkConstSharedPtr Link(const std::string& name) const {
    auto link = model_->getLink(name);
    if (!link) Fail("missing link '" + name + "'");
    return link;
  }

  bool HasLink(const std::string& name) const { return model_->getLink(name) != nullptr; }

  // The link's frame in `ancestor`, with every joint on the way at position zero.
  Eigen::Isometry3d InFrameOf(const std::string& name, const std::string& ancestor) const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    auto link = Link(name);
    while (link->name != ancestor) {
      if (!link->parent_joint) Fail("link '" + name + "' is not below '" + ancestor + "'");
      t = ToEigen(link->parent_joint->parent_to_joint_origin_transform) * t;
      link = Link(link->parent_joint->parent_link_name);
    }
    return t;
  }

  // A revolute joint from `parent` to `child` with limits.
  urdf::JointConstSharedPtr Revolute(const std::string& name, const std::string& parent,
                                     const std::string& child) const {
    auto joint = model_->getJoint(name);
    if (!joint) Fail("missing joint '" + name + "'");
    if (joint->type != urdf::Joint::REVOLUTE) Fail("joint '" + name + "' must be revolute");
    if (joint->parent_link_name != parent || joint->child_link_name != child) {
      Fail("joint '" + name + "' must connect " + parent + " -> " + child);
    }
    if (!joint->limits || !(joint->limits->lower < joint->limits->upper)) {
      Fail("joint '" + name + "' needs limits with lower < upper");
    }
    return joint;
  }

  // base_link's cylinder radius, from its collision geometry (else its visual).
  double BaseRadius() const {
    auto base = Link("base_link");
    urdf::GeometrySharedPtr geometry;
    if (base->collision) {
      geometry = base->collision->geometry;
    } else if (base->visual) {
      geometry = base->visual->geometry;
    }
    if (!geometry) Fail("base_link has no collision or visual geometry");
    if (geometry->type != urdf::Geometry::CYLINDER) Fail("base_link's geometry must be a cylinder");
    const double radius = std::dynamic_pointer_cast<urdf::Cylinder>(geometry)->radius;
    if (!(radius > 0.0)) Fail("base_link's cylinder radius must be > 0");
    return radius;
  }

  SensorMount Mount(const std::string& name) const {
    const Eigen::Isometry3d t = InFrameOf(name, "base_link");
    SensorMount mount;
    mount.link = name;
    mount.position = t.translation();
    mount.yaw = std::atan2(t.linear()(1, 0), t.linear()(0, 0));
    return mount;
  }

 private:
  std::string path_;
  urdf::ModelInterfaceSharedPtr model_;
};

JointLimits Limits(const urdf::JointConstSharedPtr& joint) {
  return {joint->limits->lower, joint->limits->upper};
}

Eigen::Vector3d Axis(const urdf::JointConstSharedPtr& joint) {
  return Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
}

}  // namespace

RangeSensorOptions LoadRangeSensorOptions(const std::string& yaml_path) {
  RangeSensorOptions o;
  auto root = OptionReader::FromFile(yaml_path);
  auto sonar = root.Child("sonar");
  sonar.Get("cone_deg", &o.sonar.cone_deg);
  sonar.Get("rays_per_beam", &o.sonar.rays_per_beam);
  sonar.Get("max_range_m", &o.sonar.max_range_m);
  sonar.Get("noise_sigma_m", &o.sonar.noise_sigma_m);
  sonar.Finish();
  auto laser = root.Child("laser");
  laser.Get("fov_deg", &o.laser.fov_deg);
  laser.Get("beams", &o.laser.beams);
  laser.Get("max_range_m", &o.laser.max_range_m);
  laser.Get("noise_sigma_m", &o.laser.noise_sigma_m);
  laser.Finish();
  root.Finish();

  const std::string s = root.KeyPath("sonar");
  const std::string l = root.KeyPath("laser");
  RequireInRange(o.sonar.cone_deg, 0.0, 180.0, s, "cone_deg");
  RequireOption(o.sonar.rays_per_beam >= 1, s, "rays_per_beam", "must be >= 1",
                o.sonar.rays_per_beam);
  RequirePositive(o.sonar.max_range_m, s, "max_range_m");
  RequireNonNegative(o.sonar.noise_sigma_m, s, "noise_sigma_m");
  RequireOption(o.laser.fov_deg > 0.0 && o.laser.fov_deg < 360.0, l, "fov_deg",
                "must be in (0, 360)", o.laser.fov_deg);
  RequireOption(o.laser.beams >= 2, l, "beams", "must be >= 2", o.laser.beams);
  RequirePositive(o.laser.max_range_m, l, "max_range_m");
  RequireNonNegative(o.laser.noise_sigma_m, l, "noise_sigma_m");
  return o;
}

RobotModel RobotModel::Load(const std::string& urdf_path, const std::string& sensors_yaml_path) {
  const UrdfReader urdf(urdf_path);
  RobotModel m;
  m.base_radius_ = urdf.BaseRadius();
  urdf.Link("bumper");
  urdf.Link("cup_holder");
  for (int i = 0; urdf.HasLink("sonar_" + std::to_string(i)); ++i) {
    m.sonars_.push_back(urdf.Mount("sonar_" + std::to_string(i)));
  }
  if (m.sonars_.empty()) urdf.Fail("missing link 'sonar_0' (the sonar ring)");
  m.laser_ = urdf.Mount("laser");

  const auto pan = urdf.Revolute("pan_joint", "base_link", "pan_link");
  const auto tilt = urdf.Revolute("tilt_joint", "pan_link", "tilt_link");
  m.pan_origin_ = ToEigen(pan->parent_to_joint_origin_transform);
  m.pan_axis_ = Axis(pan);
  m.pan_limits_ = Limits(pan);
  m.tilt_origin_ = ToEigen(tilt->parent_to_joint_origin_transform);
  m.tilt_axis_ = Axis(tilt);
  m.tilt_limits_ = Limits(tilt);
  m.left_in_tilt_ = urdf.InFrameOf("camera_left", "tilt_link");
  m.right_in_tilt_ = urdf.InFrameOf("camera_right", "tilt_link");
  m.cup_holder_ = urdf.InFrameOf("cup_holder", "base_link");

  m.sensor_options_ = LoadRangeSensorOptions(sensors_yaml_path);
  return m;
}

Eigen::Isometry3d RobotModel::Head(double pan, double tilt) const {
  if (pan < pan_limits_.lower || pan > pan_limits_.upper) {
    throw std::out_of_range("pan " + std::to_string(pan) + " rad is outside the joint limits");
  }
  if (tilt < tilt_limits_.lower || tilt > tilt_limits_.upper) {
    throw std::out_of_range("tilt " + std::to_string(tilt) + " rad is outside the joint limits");
  }
  return pan_origin_ * Eigen::AngleAxisd(pan, pan_axis_) * tilt_origin_ *
         Eigen::AngleAxisd(tilt, tilt_axis_);
}

Eigen::Isometry3d RobotModel::CameraLeft(double pan, double tilt) const {
  return Head(pan, tilt) * left_in_tilt_;
}

Eigen::Isometry3d RobotModel::CameraRight(double pan, double tilt) const {
  return Head(pan, tilt) * right_in_tilt_;
}

}  // namespace stand_in_line::sim
