// The line model (components/line_model): personal space, the chain's spacing band, "is B the
// next in line after A", ordering, curved lines, bystanders, the join pose, config errors.
#include <catch2/catch.hpp>

#include <lineup/line_model/line_model.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

using namespace lineup::line;

namespace {

// The standard situation: the counter at the origin's east, the line forms toward -x.
const Pose2 kPos{0.0, 0.0, kPi};  // point of service; theta = direction of the line (west)

Person facing_counter(double x, double y, std::uint32_t id = 0) { return {{x, y, 0.0}, 1.0, id}; }

// A straight line of n people toward -x, each at `gap` behind the one ahead, facing the counter.
std::vector<Person> straight_line(int n, double gap) {
  std::vector<Person> v;
  for (int i = 0; i < n; ++i) v.push_back(facing_counter(-gap * i, 0.0, static_cast<std::uint32_t>(i + 1)));
  return v;
}

std::string ids(const std::vector<Person>& people, const OrderedLine& line) {
  std::string s;
  for (auto m : line.members) s += std::to_string(people[m].id) + " ";
  return s;
}

}  // namespace

TEST_CASE("personal space: the default table, mirrored, smooth and bounded by its knots", "[line_model]") {
  const PersonalSpace ps;
  CHECK(ps.radius_m(0.0) == Approx(0.65));
  CHECK(ps.radius_m(kPi / 4) == Approx(0.55));
  CHECK(ps.radius_m(kPi / 2) == Approx(0.45));
  CHECK(ps.radius_m(3 * kPi / 4) == Approx(0.40));
  CHECK(ps.radius_m(kPi) == Approx(0.40));
  CHECK(ps.radius_m(-kPi / 2) == Approx(0.45));        // left = right
  CHECK(ps.radius_m(2 * kPi + 0.3) == Approx(ps.radius_m(0.3)));  // periodic
  // Between the front and the front-diagonal: strictly between, and C1 (no kink at a knot).
  const double mid = ps.radius_m(kPi / 8);
  CHECK(mid < 0.65);
  CHECK(mid > 0.55);
  const double h = 1e-5;
  for (double knot : {kPi / 4, kPi / 2, 3 * kPi / 4}) {
    const double left = (ps.radius_m(knot) - ps.radius_m(knot - h)) / h;
    const double right = (ps.radius_m(knot + h) - ps.radius_m(knot)) / h;
    CHECK(left == Approx(right).margin(1e-3));
  }
  for (double a = -4.0; a < 4.0; a += 0.01) {
    CHECK(ps.radius_m(a) <= 0.65 + 1e-12);
    CHECK(ps.radius_m(a) >= 0.40 - 1e-12);
  }
  // radius toward a point: a person at the origin facing +x, a point behind them.
  CHECK(ps.radius_toward_m({0, 0, 0}, {-1, 0}) == Approx(0.40));
  CHECK(ps.radius_toward_m({0, 0, 0}, {0, 2}) == Approx(0.45));
}

TEST_CASE("chain spacing: closest max(rA, rB), farthest rA + rB, radii toward each other", "[line_model]") {
  const PersonalSpace ps;
  // B behind A, both facing the counter: A's back (0.40) and B's front (0.65).
  const Spacing s = chain_spacing(ps, {0, 0, 0}, {-1, 0, 0});
  CHECK(s.closest_m == Approx(0.65));
  CHECK(s.farthest_m == Approx(1.05));
  CHECK(s.mean_m() == Approx(0.85));
  // A turned backwards (faces B): A's front toward B; B's front too.
  const Spacing back = chain_spacing(ps, {0, 0, kPi}, {-1, 0, 0});
  CHECK(back.closest_m == Approx(0.65));
  CHECK(back.farthest_m == Approx(1.30));
  // Facing backwards, the last person makes the robot go further (paper, Section 3.2).
  CHECK(spacing_behind(ps, {0, 0, kPi}, kPi).mean_m() > spacing_behind(ps, {0, 0, 0}, kPi).mean_m());
  // B sideways: B's side toward A.
  const Spacing side = chain_spacing(ps, {0, 0, 0}, {-1, 0, kPi / 2});
  CHECK(side.closest_m == Approx(0.45));
  CHECK(side.farthest_m == Approx(0.85));
}

TEST_CASE("next in line: inside the band and along the line, else not", "[line_model]") {
  const PersonalSpace ps;
  const ChainRules rules;
  const Person a = facing_counter(0, 0);
  CHECK(next_in_line(ps, rules, a, facing_counter(-0.85, 0), kPi).in_line);
  CHECK(next_in_line(ps, rules, a, facing_counter(-1.05, 0), kPi).in_line);
  CHECK(next_in_line(ps, rules, a, facing_counter(-0.65, 0), kPi).in_line);
  const LinkCheck far = next_in_line(ps, rules, a, facing_counter(-1.60, 0), kPi);
  CHECK_FALSE(far.in_line);
  CHECK(far.why == "gap wider than the farthest spacing");
  CHECK_FALSE(next_in_line(ps, rules, a, facing_counter(-0.20, 0), kPi).in_line);  // inside A's space
  // Ahead of A (toward the counter), or far off the line's direction: not next.
  CHECK_FALSE(next_in_line(ps, rules, a, facing_counter(0.85, 0), kPi).in_line);
  CHECK(next_in_line(ps, rules, a, facing_counter(0, -0.85), kPi).why == "off the line's direction");
  // A bend of 30 degrees is still the line (curved lines).
  CHECK(next_in_line(ps, rules, a, {{-0.85 * std::cos(0.5), 0.85 * std::sin(0.5), -0.5}, 1.0, 0}, kPi).in_line);
}

TEST_CASE("next in line: a person off the axis who turns away is a bystander (not in paper mode)",
          "[line_model][bystander]") {
  const PersonalSpace ps;
  const Person a = facing_counter(0, 0);
  // 0.6 m behind A and 0.45 m off the axis, facing out, sideways: within the spacing band.
  const Person turned{{-0.6, -0.45, -kPi / 2}, 1.0, 7};
  const LinkCheck c = next_in_line(ps, ChainRules{}, a, turned, kPi);
  CHECK_FALSE(c.in_line);
  CHECK(c.why == "turned away from the line, off its axis");
  CHECK(next_in_line(ps, paper_rules(), a, turned, kPi).in_line);  // the paper has no such rule
  // On the axis, sideways people are in line (they chat; the sim has them).
  CHECK(next_in_line(ps, ChainRules{}, a, {{-0.7, 0.05, kPi / 2}, 1.0, 8}, kPi).in_line);
  // Orientation not trusted: not used against them.
  CHECK(next_in_line(ps, ChainRules{}, a, {{-0.6, -0.45, -kPi / 2}, 0.1, 9}, kPi).in_line);
}

TEST_CASE("order: from the point of service, whatever order the detections come in", "[line_model]") {
  const PersonalSpace ps;
  auto people = straight_line(4, 0.85);
  std::swap(people[0], people[3]);
  std::swap(people[1], people[2]);
  const OrderedLine line = order_line(ps, ChainRules{}, people, kPos);
  CHECK(ids(people, line) == "1 2 3 4 ");
  CHECK(line.others.empty());
  CHECK(line.gaps_m[0] == 0.0);
  CHECK(line.gaps_m[2] == Approx(0.85));
  // Nobody at the point of service: an empty line, everyone else is "other".
  std::vector<Person> away{facing_counter(-3.0, 0), facing_counter(-3.85, 0)};
  const OrderedLine none = order_line(ps, ChainRules{}, away, kPos);
  CHECK(none.empty());
  CHECK(none.others.size() == 2);
  // The head stepped up late (1.2 m out, along the line): still the head.
  std::vector<Person> late{facing_counter(-1.2, 0, 1), facing_counter(-2.05, 0, 2)};
  CHECK(ids(late, order_line(ps, ChainRules{}, late, kPos)) == "1 2 ");
}

TEST_CASE("order: the line ends at a gap wider than the farthest spacing", "[line_model]") {
  const PersonalSpace ps;
  auto people = straight_line(3, 0.9);
  people.push_back(facing_counter(-1.8 - 1.7, 0, 9));  // 1.7 m behind the third
  const OrderedLine line = order_line(ps, ChainRules{}, people, kPos);
  CHECK(ids(people, line) == "1 2 3 ");
  REQUIRE(line.others.size() == 1);
  CHECK(people[line.others[0]].id == 9);
}

TEST_CASE("order: bystanders beside the line are not in it, in either mode", "[line_model][bystander]") {
  const PersonalSpace ps;
  auto people = straight_line(3, 0.85);
  people.push_back({{-1.7, 2.0, -kPi / 2}, 1.0, 20});   // 2 m beside the last, facing the line
  people.push_back({{-0.4, -1.6, 0.0}, 1.0, 21});       // beside the first two
  for (const ChainRules& rules : {ChainRules{}, paper_rules()}) {
    const OrderedLine line = order_line(ps, rules, people, kPos);
    CHECK(ids(people, line) == "1 2 3 ");
    CHECK(line.others.size() == 2);
  }
}

TEST_CASE("curved line: ordered along the bend; the end's direction from the last two", "[line_model][curved]") {
  const PersonalSpace ps;
  // Bends right (seen from the counter) by 20 degrees per person, 0.85 m apart.
  std::vector<Person> people;
  Vec2 p{0, 0};
  double dir = kPi;
  for (int i = 0; i < 5; ++i) {
    people.push_back({{p.x_m, p.y_m, wrap_angle(dir + kPi)}, 1.0, static_cast<std::uint32_t>(i + 1)});
    dir += 20.0 * kPi / 180.0;  // toward the north when walking west: a right turn seen from the counter
    p = p + 0.85 * unit(dir);
  }
  std::vector<Person> shuffled{people[3], people[0], people[4], people[2], people[1]};
  const OrderedLine line = order_line(ps, ChainRules{}, shuffled, kPos);
  CHECK(ids(shuffled, line) == "1 2 3 4 5 ");
  const double end_dir = end_direction(shuffled, line, kPos);
  const double expect = heading(position(people[3].pose), position(people[4].pose));
  CHECK(end_dir == Approx(expect));
  // The join pose continues the local direction, facing the last person.
  const JoinPlan j = join_behind(ps, shuffled[line.members.back()], end_dir);
  const Vec2 last = position(people[4].pose);
  CHECK(norm(position(j.pose) - last) == Approx(j.spacing.mean_m()));
  CHECK(heading(last, position(j.pose)) == Approx(expect));
  CHECK(wrap_angle(j.pose.theta_rad - heading(position(j.pose), last)) == Approx(0.0).margin(1e-9));
}

TEST_CASE("join: the mean of closest and farthest behind the last person", "[line_model]") {
  const PersonalSpace ps;
  // Last person faces the counter: 0.40 back + 0.65 robot front -> 0.65..1.05, mean 0.85.
  const JoinPlan j = join_behind(ps, facing_counter(-1.7, 0.0), kPi);
  CHECK(j.pose.x_m == Approx(-2.55));
  CHECK(j.pose.y_m == Approx(0.0).margin(1e-12));
  CHECK(j.pose.theta_rad == Approx(0.0).margin(1e-12));
  CHECK(j.spacing.closest_m == Approx(0.65));
  CHECK(j.spacing.farthest_m == Approx(1.05));
  // The next person expected behind someone facing backwards stands further away.
  const Vec2 e_fwd = expected_next(ps, facing_counter(0, 0), kPi);
  const Vec2 e_back = expected_next(ps, {{0, 0, kPi}, 1.0, 0}, kPi);
  CHECK(e_fwd.x_m == Approx(-0.85));
  CHECK(e_back.x_m == Approx(-0.975));
  // A lone head at the point of service: the task's direction.
  std::vector<Person> one{facing_counter(0.05, 0.02)};
  CHECK(end_direction(one, order_line(ps, ChainRules{}, one, kPos), kPos) == Approx(kPi));
}

TEST_CASE("config: the shipped file holds the labelled defaults", "[line_model][config]") {
  const PersonalSpace file = load_personal_space(LINEUP_CONFIG_DIR "/personal_space.yaml");
  const PersonalSpace def;
  REQUIRE(file.knots().size() == def.knots().size());
  for (double a = 0.0; a <= kPi; a += 0.05) CHECK(file.radius_m(a) == Approx(def.radius_m(a)));
}

TEST_CASE("config: bad files are refused, naming the file and the key", "[line_model][config]") {
  auto error_of = [](const std::string& text) {
    try {
      parse_personal_space(text, "ps.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string ok_tail = "  - {direction_deg: 180, radius_m: 0.4}\n";
  CHECK(error_of("radii:\n  - {direction_deg: 0, radius_m: 0.6}\n" + ok_tail) == "(accepted)");
  CHECK(error_of("radius:\n  - {direction_deg: 0, radius_m: 0.6}\n") ==
        "ps.yaml: radius: unknown key (known: provenance, radii)");
  CHECK(error_of("provenance: x\n") == "ps.yaml: radii: missing (a list of {direction_deg, radius_m})");
  CHECK(error_of("radii:\n  - {direction_deg: 0, radius_m: -1}\n" + ok_tail) ==
        "ps.yaml: radii[0].radius_m: must be a number in (0, 5] (got -1)");
  CHECK(error_of("radii:\n  - {direction_deg: 0, radius_m: big}\n" + ok_tail) ==
        "ps.yaml: radii[0].radius_m: must be a number in (0, 5] (got 'big')");
  CHECK(error_of("radii:\n  - {direction_deg: 0, radius_m: 0.6, colour: red}\n" + ok_tail) ==
        "ps.yaml: radii[0].colour: unknown key (known: direction_deg, radius_m)");
  CHECK(error_of("radii:\n  - {direction_deg: 10, radius_m: 0.6}\n" + ok_tail) ==
        "ps.yaml: radii[0].direction_deg: the first entry must be the front, 0 (got 10)");
  CHECK(error_of("radii:\n  - {direction_deg: 0, radius_m: 0.6}\n  - {direction_deg: 90, radius_m: 0.5}\n") ==
        "ps.yaml: radii[1].direction_deg: the last entry must be the back, 180 (got 90)");
  CHECK(error_of("radii:\n  - {direction_deg: 0, radius_m: 0.6}\n  - {direction_deg: 0, radius_m: 0.5}\n" +
                 ok_tail) == "ps.yaml: radii[1].direction_deg: directions must increase strictly (got 0 after 0)");
  CHECK(error_of("radii:\n  - {direction_deg: 0, radius_m: 0.6}\n  - {direction_deg: 200, radius_m: 0.5}\n") ==
        "ps.yaml: radii[1].direction_deg: must be a number in [0, 180] (got 200)");
  CHECK(error_of("radii: [1, 2\n").find("ps.yaml: malformed YAML at line") == 0);
  CHECK(error_of("radii: {a: 1}\n") == "ps.yaml: radii: must be a list of {direction_deg, radius_m}");
  try {
    load_personal_space("/no/such/personal_space.yaml");
    FAIL("accepted a missing file");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "/no/such/personal_space.yaml: cannot open file");
  }
  CHECK_THROWS_AS(PersonalSpace(std::vector<RadiusKnot>{{0.0, 0.5}}), std::invalid_argument);
}
