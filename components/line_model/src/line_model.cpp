#include "lineup/line_model/line_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lineup::line {
namespace {

// The pose used for spacing: a person whose orientation is not trusted is taken to face
// `assumed_rad` (the one ahead, as people in line usually do).
Pose2 effective(const Person& p, const ChainRules& rules, double assumed_rad) {
  if (p.orientation_confidence >= rules.min_orientation_confidence) return p.pose;
  return {p.pose.x_m, p.pose.y_m, assumed_rad};
}

}  // namespace

Spacing chain_spacing(const PersonalSpace& ps, const Pose2& ahead, const Pose2& behind) {
  const double r_a = ps.radius_toward_m(ahead, position(behind));
  const double r_b = ps.radius_toward_m(behind, position(ahead));
  return {std::max(r_a, r_b), r_a + r_b};
}

Spacing spacing_behind(const PersonalSpace& ps, const Pose2& ahead, double direction_rad,
                       double facing_offset_rad) {
  const double r_a = ps.radius_m(direction_rad - ahead.theta_rad);
  const double r_b = ps.radius_m(-facing_offset_rad);
  return {std::max(r_a, r_b), r_a + r_b};
}

ChainRules paper_rules() {
  ChainRules r;
  r.use_orientation = false;
  return r;
}

LinkCheck next_in_line(const PersonalSpace& ps, const ChainRules& rules, const Person& a,
                       const Person& b, double direction_rad) {
  LinkCheck c;
  const Vec2 pa = position(a.pose), pb = position(b.pose);
  c.gap_m = norm(pb - pa);
  if (c.gap_m < 1e-6) {
    c.why = "at the same place";
    return c;
  }
  const double ab = heading(pa, pb);
  const Pose2 ea = effective(a, rules, wrap_angle(direction_rad + kPi));
  const Pose2 eb = effective(b, rules, wrap_angle(ab + kPi));
  c.spacing = chain_spacing(ps, ea, eb);
  c.bend_rad = std::abs(wrap_angle(ab - direction_rad));
  if (c.bend_rad > rules.max_bend_rad) {
    c.why = "off the line's direction";
    return c;
  }
  if (c.gap_m < c.spacing.closest_m - rules.spacing_tolerance_m) {
    c.why = "closer than the closest spacing";
    return c;
  }
  if (c.gap_m > c.spacing.farthest_m + rules.spacing_tolerance_m) {
    c.why = "gap wider than the farthest spacing";
    return c;
  }
  if (rules.use_orientation && b.orientation_confidence >= rules.min_orientation_confidence) {
    // Angle between B's facing and the line's axis (0: along it, either way; pi/2: across).
    const double off = std::abs(wrap_angle(b.pose.theta_rad - direction_rad));
    const double off_axis = std::min(off, kPi - off);
    const double lateral = std::abs(cross(unit(direction_rad), pb - pa));
    if (off_axis > rules.max_facing_off_axis_rad && lateral > rules.max_offset_turned_m) {
      c.why = "turned away from the line, off its axis";
      return c;
    }
  }
  c.in_line = true;
  const double band = std::max(0.05, c.spacing.farthest_m - c.spacing.closest_m);
  c.score = -std::abs(c.gap_m - c.spacing.mean_m()) / band - c.bend_rad;
  return c;
}

OrderedLine order_line(const PersonalSpace& ps, const ChainRules& rules,
                       std::span<const Person> people, const Pose2& point_of_service) {
  OrderedLine line;
  std::vector<bool> used(people.size(), false);
  const Vec2 pos = position(point_of_service);
  const double dir0 = point_of_service.theta_rad;

  // The head: at the point of service, or the nearest one along the line within head_search_m.
  std::optional<std::size_t> head;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < people.size(); ++i) {
    const Vec2 p = position(people[i].pose);
    const double d = norm(p - pos);
    const bool at_counter = d <= rules.head_radius_m;
    const bool along = d <= rules.head_search_m &&
                       std::abs(wrap_angle(heading(pos, p) - dir0)) <= rules.max_bend_rad;
    if ((at_counter || along) && d < best) {
      best = d;
      head = i;
    }
  }
  if (head) {
    line.members.push_back(*head);
    line.gaps_m.push_back(0.0);
    used[*head] = true;
    for (;;) {
      double dir = dir0;
      if (line.members.size() >= 2) {
        dir = heading(position(people[line.members[line.members.size() - 2]].pose),
                      position(people[line.members.back()].pose));
      }
      const Person& last = people[line.members.back()];
      std::optional<std::size_t> next;
      LinkCheck best_link;
      for (std::size_t i = 0; i < people.size(); ++i) {
        if (used[i]) continue;
        const LinkCheck c = next_in_line(ps, rules, last, people[i], dir);
        if (c.in_line && (!next || c.score > best_link.score)) {
          next = i;
          best_link = c;
        }
      }
      if (!next) break;
      line.members.push_back(*next);
      line.gaps_m.push_back(best_link.gap_m);
      used[*next] = true;
    }
  }
  for (std::size_t i = 0; i < people.size(); ++i) {
    if (!used[i]) line.others.push_back(i);
  }
  return line;
}

double end_direction(std::span<const Person> people, const OrderedLine& line,
                     const Pose2& point_of_service) {
  const std::size_t n = line.members.size();
  if (n >= 2) {
    return heading(position(people[line.members[n - 2]].pose),
                   position(people[line.members[n - 1]].pose));
  }
  if (n == 1) {
    const Vec2 head = position(people[line.members[0]].pose);
    const Vec2 pos = position(point_of_service);
    // A head well away from the point of service shows where the line goes; near it, noise does.
    if (norm(head - pos) > 0.5) return heading(pos, head);
  }
  return point_of_service.theta_rad;
}

Vec2 expected_next(const PersonalSpace& ps, const Person& last, double direction_rad) {
  const Spacing s = spacing_behind(ps, last.pose, direction_rad);
  return position(last.pose) + s.mean_m() * unit(direction_rad);
}

JoinPlan join_behind(const PersonalSpace& ps, const Person& last, double direction_rad,
                     double fraction) {
  JoinPlan j;
  j.direction_rad = wrap_angle(direction_rad);
  j.spacing = spacing_behind(ps, last.pose, direction_rad);
  const Vec2 p = position(last.pose) + j.spacing.at(fraction) * unit(direction_rad);
  j.pose = {p.x_m, p.y_m, wrap_angle(direction_rad + kPi)};
  return j;
}

}  // namespace lineup::line
