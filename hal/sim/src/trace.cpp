#include "lineup/sim/trace.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>

#include "lineup/sim/world.hpp"

namespace lineup::sim {

void Trace::record(const World& world) {
  if (samples.empty()) {
    scenario = world.scenario().name;
    robot_radius_m = world.robot().params().radius_m;
  }
  TraceSample s;
  s.time_ns = world.time_ns();
  const RobotState r = world.robot_state();
  s.robot_pose = r.pose;
  s.odometry = world.odometry();
  s.v_mps = r.v_mps;
  s.omega_rad_s = r.omega_rad_s;
  s.bump_bits = r.bump_bits;
  s.robot_line_index = r.line_index;
  s.cup_in_holder = r.cup_in_holder;
  s.people = world.people();
  samples.push_back(std::move(s));
}

namespace {

void put(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

void put(std::string& out, long long v) { out += std::to_string(v); }

const char* role_name(Role r) {
  switch (r) {
    case Role::kInLine: return "in_line";
    case Role::kBystander: return "bystander";
    case Role::kAttendant: return "attendant";
    case Role::kWalking: return "walking";
  }
  return "?";
}

}  // namespace

std::string trace_csv(const Trace& trace) {
  std::string out =
      "t_s,entity,id,x_m,y_m,theta_rad,role,line_index,v_mps,omega_rad_s,bump_bits,odom_x_m,odom_y_m,odom_theta_rad,"
      "cup_in_holder,height_m\n";
  for (const TraceSample& s : trace.samples) {
    std::string t;
    put(t, static_cast<double>(s.time_ns) * 1e-9);
    out += t + ",robot,0,";
    put(out, s.robot_pose.x_m);
    out += ',';
    put(out, s.robot_pose.y_m);
    out += ',';
    put(out, s.robot_pose.theta_rad);
    out += ",robot,";
    put(out, static_cast<long long>(s.robot_line_index));
    out += ',';
    put(out, s.v_mps);
    out += ',';
    put(out, s.omega_rad_s);
    out += ',';
    put(out, static_cast<long long>(s.bump_bits));
    out += ',';
    put(out, s.odometry.pose.x_m);
    out += ',';
    put(out, s.odometry.pose.y_m);
    out += ',';
    put(out, s.odometry.pose.theta_rad);
    out += s.cup_in_holder ? ",1,\n" : ",0,\n";
    for (const Person& p : s.people) {
      out += t + ",person,";
      put(out, static_cast<long long>(p.id));
      out += ',';
      put(out, p.pose.x_m);
      out += ',';
      put(out, p.pose.y_m);
      out += ',';
      put(out, p.pose.theta_rad);
      out += ',';
      out += role_name(p.role);
      out += ',';
      put(out, static_cast<long long>(p.line_index));
      out += ",,,,,,,,";
      put(out, p.body.height_m);
      out += '\n';
    }
  }
  return out;
}

void write_trace_csv(const Trace& trace, const std::filesystem::path& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  const std::string csv = trace_csv(trace);
  out.write(csv.data(), static_cast<std::streamsize>(csv.size()));
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace lineup::sim
