#include "acslam/sim/physics.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <ode/ode.h>

namespace acslam {
namespace sim {
namespace {

constexpr int kMaxContacts = 8;
constexpr double kClearance = 0.005;  // ground robot body floats this far above the floor

std::once_flag ode_once;

double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a < -M_PI) a += 2 * M_PI;
  return a;
}

}  // namespace

struct Physics::Agent {
  AgentType type = AgentType::Ground;
  dBodyID body = nullptr;
  dGeomID geom = nullptr;
  dJointID plane = nullptr;
  double cmd_v = 0, cmd_w = 0;
  double wp_x = 0, wp_y = 0, wp_speed = 0;
  bool has_wp = false, face_travel = true;
  double altitude = 0;
  int contacts = 0;
  double v = 0, w = 0;
};

struct Physics::Impl {
  dWorldID world = nullptr;
  // ODE's QuickStep reorders its constraint rows with ODE's one global random generator. Each
  // world keeps its own state of it (restored before, saved after every step), so a world's
  // motion does not depend on how many steps other worlds in the process took before. 0 is
  // ODE's initial seed: the first world of a process moves as it did before this was kept.
  unsigned long ode_rand = 0;
  dSpaceID static_space = nullptr;
  dSpaceID robot_space = nullptr;
  dJointGroupID contacts = nullptr;
  std::vector<dGeomID> static_geoms;
  std::vector<Physics::Agent*>* agents = nullptr;
};

std::vector<std::array<double, 4>> mergeWallCells(const WorldGeometry& g) {
  // Runs of solid cells per row, then runs with identical x-extent merged across rows.
  struct Run {
    int x0, x1, y0, y1;
  };
  std::vector<Run> done, open;
  for (int y = 0; y < g.height(); ++y) {
    std::vector<Run> row;
    for (int x = 0; x < g.width();) {
      if (!g.wallCell(x, y)) {
        ++x;
        continue;
      }
      int e = x;
      while (e + 1 < g.width() && g.wallCell(e + 1, y)) ++e;
      row.push_back({x, e, y, y});
      x = e + 1;
    }
    std::vector<Run> next;
    std::size_t j = 0;
    for (const Run& r : row) {
      bool extended = false;
      for (; j < open.size() && open[j].x0 <= r.x0; ++j) {
        if (open[j].x0 == r.x0 && open[j].x1 == r.x1) {
          Run o = open[j];
          o.y1 = y;
          next.push_back(o);
          extended = true;
          ++j;
          break;
        }
        done.push_back(open[j]);
      }
      if (!extended) next.push_back(r);
    }
    for (; j < open.size(); ++j) done.push_back(open[j]);
    open = next;
  }
  done.insert(done.end(), open.begin(), open.end());
  std::vector<std::array<double, 4>> out;
  const double r = g.resolution();
  for (const Run& k : done)
    out.push_back({g.originX() + k.x0 * r, g.originY() + k.y0 * r, g.originX() + (k.x1 + 1) * r,
                   g.originY() + (k.y1 + 1) * r});
  return out;
}

Physics::Physics(const WorldGeometry& g, const std::vector<RobotSpec>& robots, double step)
    : impl_(std::make_unique<Impl>()), dt_(step) {
  std::call_once(ode_once, [] { dInitODE2(0); });
  Impl& m = *impl_;
  m.world = dWorldCreate();
  dWorldSetGravity(m.world, 0, 0, 0);  // ground robots are planar, UAVs kinematic
  dWorldSetQuickStepNumIterations(m.world, 20);
  dWorldSetERP(m.world, 0.5);
  dWorldSetCFM(m.world, 1e-5);
  dWorldSetContactSurfaceLayer(m.world, 0.001);
  const Bounds b = g.bounds();
  dVector3 center = {0.5 * (b.min_x + b.max_x), 0.5 * (b.min_y + b.max_y), 0.5 * g.maxHeight(), 0};
  dVector3 extents = {b.max_x - b.min_x + 1, b.max_y - b.min_y + 1, g.maxHeight() + 1, 0};
  m.static_space = dQuadTreeSpaceCreate(nullptr, center, extents, 6);
  m.robot_space = dSimpleSpaceCreate(nullptr);
  m.contacts = dJointGroupCreate(0);
  for (const auto& r : mergeWallCells(g)) {
    dGeomID gm = dCreateBox(m.static_space, r[2] - r[0], r[3] - r[1], g.wallHeight());
    dGeomSetPosition(gm, 0.5 * (r[0] + r[2]), 0.5 * (r[1] + r[3]), 0.5 * g.wallHeight());
    m.static_geoms.push_back(gm);
  }
  for (const Box& bx : g.boxes()) {
    dGeomID gm = dCreateBox(m.static_space, bx.size[0], bx.size[1], bx.size[2]);
    dGeomSetPosition(gm, bx.center[0], bx.center[1], bx.center[2]);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, bx.yaw);
    dGeomSetRotation(gm, R);
    m.static_geoms.push_back(gm);
  }
  static_geoms_ = m.static_geoms.size();
  for (const RobotSpec& rs : robots) {
    auto a = std::make_unique<Agent>();
    a->type = rs.type;
    a->body = dBodyCreate(m.world);
    dMass mass;
    if (rs.type == AgentType::Ground) {
      dMassSetBoxTotal(&mass, 10.0, kGroundRobotSize, kGroundRobotSize, kGroundRobotHeight);
      dBodySetMass(a->body, &mass);
      dBodySetPosition(a->body, rs.pose.x, rs.pose.y, kClearance + 0.5 * kGroundRobotHeight);
      a->geom = dCreateBox(m.robot_space, kGroundRobotSize, kGroundRobotSize, kGroundRobotHeight);
      dGeomSetBody(a->geom, a->body);
      a->plane = dJointCreatePlane2D(m.world, nullptr);
      dJointAttach(a->plane, a->body, nullptr);
    } else {
      a->altitude = rs.altitude;
      dMassSetSphereTotal(&mass, 1.5, 0.3);
      dBodySetMass(a->body, &mass);
      dBodySetPosition(a->body, rs.pose.x, rs.pose.y, rs.altitude);
      dBodySetKinematic(a->body);
    }
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, rs.pose.yaw);
    dBodySetRotation(a->body, R);
    agents_.push_back(std::move(a));
  }
}

Physics::~Physics() {
  Impl& m = *impl_;
  dJointGroupDestroy(m.contacts);
  dSpaceDestroy(m.robot_space);
  dSpaceDestroy(m.static_space);
  dWorldDestroy(m.world);
}

void Physics::setCommand(std::size_t i, double v, double w) {
  Agent& a = *agents_.at(i);
  a.cmd_v = std::clamp(v, -kMaxLinearSpeed, kMaxLinearSpeed);
  a.cmd_w = std::clamp(w, -kMaxAngularSpeed, kMaxAngularSpeed);
}

void Physics::setWaypoint(std::size_t i, double x, double y, double speed, bool face_travel) {
  Agent& a = *agents_.at(i);
  a.face_travel = face_travel;
  a.wp_x = x;
  a.wp_y = y;
  a.wp_speed = speed;
  a.has_wp = true;
}

bool Physics::waypointReached(std::size_t i, double tol) const {
  const Agent& a = *agents_.at(i);
  const dReal* p = dBodyGetPosition(a.body);
  return !a.has_wp || std::hypot(a.wp_x - p[0], a.wp_y - p[1]) <= tol;
}

namespace {
double bodyYaw(dBodyID b) {
  const dReal* R = dBodyGetRotation(b);  // row-major 3x4
  return std::atan2(R[4], R[0]);
}
}  // namespace

void Physics::advance() {
  Impl& m = *impl_;
  // Commands -> velocities.
  for (auto& ap : agents_) {
    Agent& a = *ap;
    const double yaw = bodyYaw(a.body);
    if (a.type == AgentType::Ground) {
      dBodySetLinearVel(a.body, a.cmd_v * std::cos(yaw), a.cmd_v * std::sin(yaw), 0);
      dBodySetAngularVel(a.body, 0, 0, a.cmd_w);
    } else {
      const dReal* p = dBodyGetPosition(a.body);
      double vx = 0, vy = 0, w = 0;
      if (a.has_wp) {
        const double dx = a.wp_x - p[0], dy = a.wp_y - p[1], d = std::hypot(dx, dy);
        if (d > 1e-6) {
          const double sp = std::min(a.wp_speed, d / dt_);
          vx = sp * dx / d;
          vy = sp * dy / d;
          if (d > 0.05 && a.face_travel) w = std::clamp(wrap(std::atan2(dy, dx) - yaw) / dt_, -kMaxAngularSpeed, kMaxAngularSpeed);
        }
      }
      dBodySetLinearVel(a.body, vx, vy, (a.altitude - p[2]) / dt_);
      dBodySetAngularVel(a.body, 0, 0, w);
    }
    a.contacts = 0;
  }
  // Collisions of each ground robot with the static solids and with the other robots.
  struct Ctx {
    Impl* m;
    Agent* agent;
  };
  auto near = [](void* data, dGeomID o1, dGeomID o2) {
    Ctx* c = static_cast<Ctx*>(data);
    dContact contact[kMaxContacts];
    const int n = dCollide(o1, o2, kMaxContacts, &contact[0].geom, sizeof(dContact));
    dBodyID b1 = dGeomGetBody(o1), b2 = dGeomGetBody(o2);
    for (int i = 0; i < n; ++i) {
      contact[i].surface.mode = dContactSoftERP | dContactSoftCFM;
      contact[i].surface.mu = 0.0;  // frictionless walls: a robot slides along, never sticks
      contact[i].surface.soft_erp = 0.8;
      contact[i].surface.soft_cfm = 1e-5;
      dJointID j = dJointCreateContact(c->m->world, c->m->contacts, &contact[i]);
      dJointAttach(j, b1, b2);
    }
    c->agent->contacts += n;
  };
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& a = *agents_[i];
    if (a.type != AgentType::Ground) continue;
    Ctx ctx{&m, &a};
    dSpaceCollide2(a.geom, reinterpret_cast<dGeomID>(m.static_space), &ctx, near);
    for (std::size_t j = i + 1; j < agents_.size(); ++j)
      if (agents_[j]->type == AgentType::Ground) near(&ctx, a.geom, agents_[j]->geom);
  }
  dRandSetSeed(m.ode_rand);
  dWorldQuickStep(m.world, dt_);
  m.ode_rand = dRandGetSeed();
  dJointGroupEmpty(m.contacts);
  // Keep planar bodies exactly planar (Plane2D drifts slowly in roll/pitch).
  for (auto& ap : agents_) {
    Agent& a = *ap;
    const dReal* lv = dBodyGetLinearVel(a.body);
    const dReal* av = dBodyGetAngularVel(a.body);
    const double yaw = bodyYaw(a.body);
    a.v = lv[0] * std::cos(yaw) + lv[1] * std::sin(yaw);
    a.w = av[2];
    if (a.type == AgentType::Ground) {
      dMatrix3 R;
      dRFromAxisAndAngle(R, 0, 0, 1, yaw);
      dBodySetRotation(a.body, R);
      const dReal* p = dBodyGetPosition(a.body);
      dBodySetPosition(a.body, p[0], p[1], kClearance + 0.5 * kGroundRobotHeight);
    }
  }
}

BodyState Physics::state(std::size_t i) const {
  const Agent& a = *agents_.at(i);
  const dReal* p = dBodyGetPosition(a.body);
  BodyState s;
  s.x = p[0];
  s.y = p[1];
  s.z = a.type == AgentType::Ground ? 0.0 : p[2];
  s.yaw = bodyYaw(a.body);
  s.v = a.v;
  s.w = a.w;
  return s;
}

int Physics::contacts(std::size_t i) const { return agents_.at(i)->contacts; }

}  // namespace sim
}  // namespace acslam
