// ltldiff/arm/collision.hpp — collision queries over the arm world's proxies with FCL 0.7
// (over libccd): every arm part, object shape and the table as an FCL object, one dynamic AABB
// tree (broad phase) over all of them, the colliding pairs named, and the minimum distance
// between two arms. The only header of ltldiff that includes FCL.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "ltldiff/arm/frame.hpp"
#include "ltldiff/arm/shape.hpp"
#include "ltldiff/error.hpp"

namespace ltldiff::arm {

enum class body_kind : std::uint8_t { arm, object, table };

// One FCL object: part `part` of arm or object `body` (the table has body 0, part 0).
struct body_part {
  body_kind kind = body_kind::table;
  int body = 0;
  int part = 0;
  friend bool operator==(const body_part&, const body_part&) = default;
};

// Two parts that overlap, in a fixed order (arms before objects before the table, then by
// body and part), so a query's answer does not depend on the broad phase's traversal.
struct collision_pair {
  body_part a, b;
  friend bool operator==(const collision_pair&, const collision_pair&) = default;
};

// The question "does this overlap count?", asked of every overlapping pair the broad phase finds
// (after the rule that an arm never collides with itself).
using collision_filter = std::function<bool(const body_part&, const body_part&)>;

// Invariant: objects_ holds one FCL object per part in the order arms (parts in order), objects
// (shapes in order), table; offsets_ index the first of each arm and object. Object shapes and
// the table are shrunk by `contact_margin` on every side, so resting, stacking and touching do
// not count: an object pair counts when the proxies overlap by more than twice the margin, an
// arm and an object (or the table) when by more than the margin; arms are kept at full size, so
// arm–arm overlaps and distances are exact.
class collision_world {
 public:
  // `arms[i]` are arm i's part shapes (their poses unused: set_arm_parts gives world poses),
  // `objects[j]` object j's shapes in the object's frame, `table` the table box in the world.
  collision_world(const std::vector<std::vector<shape>>& arms,
                  const std::vector<std::vector<shape>>& objects, const shape& table,
                  double contact_margin = 1e-3)
      : object_shapes_(objects), margin_(contact_margin) {
    if (!(contact_margin >= 0 && contact_margin < 0.01))
      throw error::create("ltldiff::arm::collision_world: contact margin must lie in [0, 0.01) m");
    for (std::size_t i = 0; i < arms.size(); ++i) {
      arm_offsets_.push_back(objects_.size());
      for (std::size_t k = 0; k < arms[i].size(); ++k)
        add(arms[i][k], 0, {body_kind::arm, int(i), int(k)});
      arm_managers_.push_back(std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>());
    }
    arm_offsets_.push_back(objects_.size());
    for (std::size_t j = 0; j < objects.size(); ++j) {
      object_offsets_.push_back(objects_.size());
      for (std::size_t k = 0; k < objects[j].size(); ++k)
        add(objects[j][k], margin_, {body_kind::object, int(j), int(k)});
    }
    object_offsets_.push_back(objects_.size());
    add(table, margin_, {body_kind::table, 0, 0});
    place(objects_.size() - 1, table.pose);
    // ids_ is complete: its addresses are stable from here on (the class does not move).
    for (std::size_t k = 0; k < objects_.size(); ++k) objects_[k]->setUserData(&ids_[k]);
    for (auto& o : objects_) all_.registerObject(o.get());
    for (std::size_t i = 0; i + 1 < arm_offsets_.size(); ++i)
      for (std::size_t k = arm_offsets_[i]; k < arm_offsets_[i + 1]; ++k)
        arm_managers_[i]->registerObject(objects_[k].get());
    all_.setup();
    for (auto& m : arm_managers_) m->setup();
  }
  collision_world(const collision_world&) = delete;
  collision_world& operator=(const collision_world&) = delete;
  collision_world(collision_world&&) = delete;
  collision_world& operator=(collision_world&&) = delete;

  [[nodiscard]] std::size_t arms() const noexcept { return arm_managers_.size(); }
  [[nodiscard]] std::size_t objects() const noexcept { return object_shapes_.size(); }
  [[nodiscard]] double contact_margin() const noexcept { return margin_; }

  // World poses of arm i's part shapes, one per part, in order.
  void set_arm_parts(std::size_t arm, std::span<const frame<>> world_poses) {
    if (arm >= arms())
      throw error::create("ltldiff::arm::collision_world: arm " + std::to_string(arm) + " of " +
                          std::to_string(arms()));
    const std::size_t first = arm_offsets_[arm], count = arm_offsets_[arm + 1] - first;
    if (world_poses.size() != count)
      throw dimension_error::create("ltldiff::arm::collision_world::set_arm_parts", "part poses",
                                    count, world_poses.size());
    for (std::size_t k = 0; k < count; ++k) place(first + k, world_poses[k]);
    dirty_ = true;
  }

  // The pose of object j's frame in the world (its shapes follow with their own poses).
  void set_object_pose(std::size_t object, const frame<>& pose) {
    if (object >= objects())
      throw error::create("ltldiff::arm::collision_world: object " + std::to_string(object) +
                          " of " + std::to_string(objects()));
    const std::size_t first = object_offsets_[object];
    for (std::size_t k = 0; k < object_shapes_[object].size(); ++k)
      place(first + k, pose * object_shapes_[object][k].pose);
    dirty_ = true;
  }

  // Every overlapping pair that `counts` (all of them without a filter), sorted.
  [[nodiscard]] std::vector<collision_pair> collisions(const collision_filter& counts = {}) const {
    refresh();
    collide_context context{&counts, {}};
    all_.collide(&context, &collide_callback);
    std::sort(context.pairs.begin(), context.pairs.end(), [](const auto& x, const auto& y) {
      return std::pair(key(x.a), key(x.b)) < std::pair(key(y.a), key(y.b));
    });
    return std::move(context.pairs);
  }

  // The smallest distance between any part of arm a and any part of arm b (m, exact for the
  // proxies); 0 when they touch or overlap.
  [[nodiscard]] double arm_distance(std::size_t a, std::size_t b) const {
    if (a >= arms() || b >= arms() || a == b)
      throw error::create(
          "ltldiff::arm::collision_world::arm_distance: needs two different arms "
          "of " +
          std::to_string(arms()));
    refresh();
    distance_context context;
    arm_managers_[a]->distance(arm_managers_[b].get(), &context, &distance_callback);
    return std::max(0.0, context.distance);
  }

 private:
  struct collide_context {
    const collision_filter* counts;
    std::vector<collision_pair> pairs;
  };
  struct distance_context {
    double distance = std::numeric_limits<double>::infinity();
  };

  static std::tuple<int, int, int> key(const body_part& p) { return {int(p.kind), p.body, p.part}; }

  void add(const shape& s, double shrink, body_part id) {
    std::shared_ptr<fcl::CollisionGeometryd> g;
    // Shrunk by `shrink` on every side (the erosion of the shape by a ball), never below half
    // its size: a box's edges and a cylinder's length lose 2 · shrink, radii shrink.
    const auto edge = [shrink](double v) { return std::max(v - 2 * shrink, v / 2); };
    switch (s.kind) {
      case shape_kind::box:
        g = std::make_shared<fcl::Boxd>(edge(s.size.x()), edge(s.size.y()), edge(s.size.z()));
        break;
      case shape_kind::cylinder:
        g = std::make_shared<fcl::Cylinderd>(std::max(s.radius - shrink, s.radius / 2),
                                             edge(s.length));
        break;
      case shape_kind::capsule:
        g = std::make_shared<fcl::Capsuled>(std::max(s.radius - shrink, s.radius / 2), s.length);
        break;
    }
    ids_.push_back(id);
    objects_.push_back(std::make_unique<fcl::CollisionObjectd>(g));
  }

  void place(std::size_t index, const frame<>& pose) {
    objects_[index]->setTransform(pose.rotation, pose.translation);
    objects_[index]->computeAABB();
  }

  void refresh() const {
    if (!dirty_) return;
    all_.update();
    for (auto& m : arm_managers_) m->update();
    dirty_ = false;
  }

  static const body_part& id_of(const fcl::CollisionObjectd* o) {
    return *static_cast<const body_part*>(o->getUserData());
  }

  static bool collide_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data) {
    auto& c = *static_cast<collide_context*>(data);
    body_part a = id_of(o1), b = id_of(o2);
    if (a.kind == body_kind::arm && b.kind == body_kind::arm && a.body == b.body) return false;
    if (key(b) < key(a)) std::swap(a, b);
    if (*c.counts && !(*c.counts)(a, b)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(o1, o2, request, result) > 0) c.pairs.push_back({a, b});
    return false;  // keep going: every pair is wanted
  }

  static bool distance_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data,
                                double& best) {
    auto& c = *static_cast<distance_context*>(data);
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    const double d = fcl::distance(o1, o2, request, result);
    c.distance = std::min(c.distance, std::max(0.0, d));
    best = c.distance;
    return c.distance <= 0;  // touching: nothing can be closer
  }

  std::vector<std::vector<shape>> object_shapes_;
  double margin_;
  std::vector<body_part> ids_;  // one per FCL object, its user data
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
  std::vector<std::size_t> arm_offsets_, object_offsets_;
  mutable fcl::DynamicAABBTreeCollisionManagerd all_;
  mutable std::vector<std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd>> arm_managers_;
  mutable bool dirty_ = true;
};

}  // namespace ltldiff::arm
