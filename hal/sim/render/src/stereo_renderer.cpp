#include "lineup/sim/render/stereo_renderer.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "geometry.hpp"
#include "lineup/sim/render/body_model.hpp"
#include "mip_texture.hpp"
#include "noise.hpp"
#include "texture.hpp"

namespace lineup::sim::render {

namespace detail {
namespace {

// ---------------------------------------------------------------------------------------------
// Lighting: a fixed overhead key light and a low fill light, both directional, plus ambient.
// Lambertian only, so a surface point has the same grey level in both cameras.
constexpr double kAmbient = 0.38;
constexpr double kKey = 0.55;
constexpr double kFill = 0.22;
const Vec3 kKeyDir = normalized({0.35, 0.25, 1.0});
const Vec3 kFillDir = normalized({-0.6, -0.8, 0.35});
constexpr float kExposure = 235.0f;  // grey level of albedo 1 under shade 1
constexpr float kBackgroundAlbedo = 0.25f;

inline float shade(const Vec3& n) {
  const double k = dot(n, kKeyDir);
  const double f = dot(n, kFillDir);
  return static_cast<float>(kAmbient + kKey * (k > 0.0 ? k : 0.0) + kFill * (f > 0.0 ? f : 0.0));
}

// Clothing and skin shades of one person, from its texture seed and id.
struct Clothing {
  std::uint32_t seed = 0;
  float skin = 0.5f;
  float hair = 0.2f;
  float shirt = 0.5f;
  float shirt2 = 0.2f;  // second colour of striped and checked shirts
  int pattern = 0;      // 0 noise, 1 stripes, 2 checks
  float period_m = 0.05f;
  float pants = 0.3f;
  float hat = 0.5f;
};

Clothing make_clothing(const BodyShape& body, std::uint32_t id) {
  Clothing c;
  c.seed = mix32(body.texture_seed * 0x9e3779b1u + mix32(id + 0x51ed270bu));
  auto u = [&c](std::uint32_t k) { return unit_float(mix32(c.seed + 0x632be5abu * (k + 1))); };
  c.skin = 0.35f + 0.40f * u(0);
  c.hair = 0.08f + 0.40f * u(1);
  c.shirt = 0.15f + 0.70f * u(2);
  // The second colour differs from the first by 0.25 .. 0.5.
  const float delta = 0.25f + 0.25f * u(3);
  c.shirt2 = c.shirt > 0.5f ? c.shirt - delta : c.shirt + delta;
  c.pattern = static_cast<int>(mix32(c.seed ^ 0xabcdef01u) % 3u);
  c.period_m = 0.03f + 0.05f * u(4);
  c.pants = 0.10f + 0.50f * u(5);
  c.hat = 0.10f + 0.80f * u(6);
  return c;
}

struct ScreenBounds {
  bool visible = false;
  int u0 = 0;
  int u1 = -1;
  int v0 = 0;
  int v1 = -1;
};

struct PersonGeom {
  std::uint32_t id = 0;
  std::uint64_t key = 0;  // hash of everything that shapes its pixels (id, pose, body)
  double cx = 0.0;
  double cy = 0.0;
  double fx = 1.0;  // facing
  double fy = 0.0;
  double bound_r = 0.0;
  double top_z = 0.0;
  std::array<VCylinder, 9> cyl{};
  int n_cyl = 0;
  Sphere head;
  BodyLayout layout;
  double head_r = 0.0;
  Clothing clothing;
  std::array<ScreenBounds, 2> screen;
};

struct BoxGeom {
  int index = 0;
  double cx = 0.0;
  double cy = 0.0;
  double c = 1.0;
  double s = 0.0;
  double hx = 0.0;
  double hy = 0.0;
  double h = 0.0;
  std::uint32_t seed = 0;
  std::array<ScreenBounds, 2> screen;
};

struct CameraPose {
  Vec3 o;
  std::array<double, 9> R{};  // R_WC, row-major
};

struct Hit {
  double t = kInf;
  Vec3 n;
  SurfaceKind kind = SurfaceKind::kNone;
  BodyPart part = BodyPart::kNone;
  int index = -1;
  bool x_face = false;
};

// First walls seen from one camera, tabulated over the horizontal direction of the rays.
// All rays of a camera start at the same point on the floor plan and, with no roll, the horizontal
// part of a ray's direction is q X + F (X the camera's horizontal right axis, F the horizontal
// forward axis) for one number q per pixel. Reference rays at q0 + i dq are cast once per frame.
// A pixel between two reference rays that hit the same wall face line in the same or adjacent
// cells hits that line too: the thin triangle between the two reference rays is narrower than
// 0.4 cells out to the far end of the map, so no wall cell can hide inside it. Rays between
// references that both leave the map without a hit meet no wall either. Other pixels (corners,
// grazing views) are cast exactly.
struct WallRef {
  bool hit = false;
  bool x_face = false;
  int line = 0;   // face line index: x = origin_x + line * res for x faces (else y)
  int along = 0;  // cell index along the line
};

struct WallTable {
  bool usable = false;
  double ox = 0.0, oy = 0.0;
  double Xx = 0.0, Xy = 0.0, Fx = 0.0, Fy = 0.0;
  double q0 = 0.0, inv_dq = 0.0;
  int n = 0;  // intervals; refs has n + 1 entries
  double map_ox = 0.0, map_oy = 0.0, res = 0.0;
  std::vector<WallRef> refs;
};

void check_body(const Person& p) {
  const BodyShape& b = p.body;
  auto bad = [&p](const char* field, double v) {
    throw std::invalid_argument("person " + std::to_string(p.id) + ": body." + field +
                                " out of range (got " + std::to_string(v) + ")");
  };
  if (!(b.height_m > 0.5 && b.height_m < 3.0)) bad("height_m", b.height_m);
  if (!(b.shoulder_width_m > 0.05 && b.shoulder_width_m < 1.5))
    bad("shoulder_width_m", b.shoulder_width_m);
  if (!(b.chest_depth_m > 0.05 && b.chest_depth_m < 1.5)) bad("chest_depth_m", b.chest_depth_m);
  if (!(b.head_radius_m > 0.03 && b.head_radius_m < 0.3)) bad("head_radius_m", b.head_radius_m);
  if (!(std::abs(b.head_forward_m) < 0.3)) bad("head_forward_m", b.head_forward_m);
  if (!(b.neck_radius_m > 0.01 && b.neck_radius_m < 0.3)) bad("neck_radius_m", b.neck_radius_m);
  if (!(b.neck_length_m >= 0.0 && b.neck_length_m < 0.5)) bad("neck_length_m", b.neck_length_m);
  if (!(b.leg_radius_m > 0.01 && b.leg_radius_m < 0.4)) bad("leg_radius_m", b.leg_radius_m);
  if (!(b.leg_separation_m >= 0.0 && b.leg_separation_m < 1.0))
    bad("leg_separation_m", b.leg_separation_m);
  if (!(b.arm_radius_m > 0.01 && b.arm_radius_m < 0.3)) bad("arm_radius_m", b.arm_radius_m);
  if (b.hat && !(b.hat_height_m >= 0.0 && b.hat_height_m < 1.0))
    bad("hat_height_m", b.hat_height_m);
  if (b.hat && !(b.hat_radius_m >= 0.0 && b.hat_radius_m < 0.6))
    bad("hat_radius_m", b.hat_radius_m);
  if (!std::isfinite(p.pose.x_m) || !std::isfinite(p.pose.y_m) ||
      !std::isfinite(p.pose.theta_rad)) {
    bad("pose", p.pose.x_m);
  }
}

// A hash of every input of a person's pixels; 0 is never returned (0 means "nobody").
std::uint64_t person_key(const Person& p) {
  const BodyShape& b = p.body;
  std::uint64_t h = mix64(0x5eedULL + p.id);
  auto add = [&h](double v) { h = mix64(h ^ std::bit_cast<std::uint64_t>(v)); };
  for (double v : {p.pose.x_m, p.pose.y_m, p.pose.theta_rad, b.height_m, b.shoulder_width_m,
                   b.chest_depth_m, b.head_radius_m, b.head_forward_m, b.neck_radius_m,
                   b.neck_length_m, b.leg_radius_m, b.leg_separation_m, b.arm_radius_m,
                   b.hat_height_m, b.hat_radius_m}) {
    add(v);
  }
  h = mix64(h ^ (static_cast<std::uint64_t>(b.texture_seed) << 1 | (b.hat ? 1u : 0u)));
  return h == 0 ? 1 : h;
}

PersonGeom make_person(const Person& p) {
  check_body(p);
  const BodyShape& b = p.body;
  PersonGeom g;
  g.id = p.id;
  g.key = person_key(p);
  g.cx = p.pose.x_m;
  g.cy = p.pose.y_m;
  g.fx = std::cos(p.pose.theta_rad);
  g.fy = std::sin(p.pose.theta_rad);
  g.layout = body_layout(b);
  const BodyLayout& l = g.layout;
  g.bound_r = l.bound_radius_m;
  g.top_z = l.top_z_m;
  g.head_r = b.head_radius_m;
  g.clothing = make_clothing(b, p.id);
  const double lx = -g.fy;  // the person's left
  const double ly = g.fx;
  auto at = [&](double fwd, double left) {
    return std::array<double, 2>{g.cx + fwd * g.fx + left * lx, g.cy + fwd * g.fy + left * ly};
  };
  int n = 0;
  for (double side : {0.5, -0.5}) {
    const auto q = at(0.0, side * b.leg_separation_m);
    g.cyl[n++] =
        VCylinder::circle(q[0], q[1], b.leg_radius_m, 0.0, l.hip_z_m + 0.02, BodyPart::kLeg);
  }
  VCylinder torso;
  torso.cx = g.cx;
  torso.cy = g.cy;
  torso.e1x = g.fx;
  torso.e1y = g.fy;
  torso.inv_a1 = 2.0 / b.chest_depth_m;
  torso.inv_a2 = 2.0 / b.shoulder_width_m;
  torso.z0 = l.hip_z_m;
  torso.z1 = l.shoulder_z_m;
  torso.part = BodyPart::kTorso;
  g.cyl[n++] = torso;
  for (double side : {1.0, -1.0}) {
    const auto q = at(0.0, side * l.arm_y_m);
    g.cyl[n++] = VCylinder::circle(q[0], q[1], b.arm_radius_m, l.hand_z_m, l.shoulder_z_m - 0.02,
                                   BodyPart::kArm);
  }
  {
    const auto q = at(l.neck_x_m, 0.0);
    g.cyl[n++] = VCylinder::circle(q[0], q[1], b.neck_radius_m, l.neck_bottom_z_m,
                                   l.head_center_z_m, BodyPart::kNeck);
  }
  const auto hc = at(l.head_center_x_m, 0.0);
  g.head.c = {hc[0], hc[1], l.head_center_z_m};
  g.head.r = b.head_radius_m;
  if (b.hat) {
    g.cyl[n++] = VCylinder::circle(hc[0], hc[1], l.hat_crown_radius_m, l.hat_bottom_z_m,
                                   l.hat_top_z_m, BodyPart::kHat);
    if (l.hat_brim_radius_m > 0.0) {
      g.cyl[n++] = VCylinder::circle(hc[0], hc[1], l.hat_brim_radius_m, l.hat_bottom_z_m,
                                     l.hat_bottom_z_m + 0.01, BodyPart::kHat);
    }
  }
  g.n_cyl = n;
  return g;
}

// Conservative screen rectangle of a set of world points (the corners of a bounding solid).
template <std::size_t N>
ScreenBounds project_bounds(const std::array<Vec3, N>& corners, const CameraPose& cam,
                            const CameraIntrinsics& k) {
  ScreenBounds s;
  double umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
  int behind = 0;
  bool straddles = false;
  for (const Vec3& p : corners) {
    const Vec3 q = p - cam.o;
    // p_C = R_WC^T (p_W - o)
    const double xc = cam.R[0] * q.x + cam.R[3] * q.y + cam.R[6] * q.z;
    const double yc = cam.R[1] * q.x + cam.R[4] * q.y + cam.R[7] * q.z;
    const double zc = cam.R[2] * q.x + cam.R[5] * q.y + cam.R[8] * q.z;
    if (zc < 0.02) {
      straddles = true;
      if (zc <= 0.0) ++behind;
      continue;
    }
    const double u = k.cx_px + k.fx_px * xc / zc;
    const double v = k.cy_px + k.fy_px * yc / zc;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
  }
  if (behind == static_cast<int>(N)) return s;  // entirely behind the camera
  if (straddles) {
    s.visible = true;
    s.u0 = 0;
    s.u1 = k.width_px - 1;
    s.v0 = 0;
    s.v1 = k.height_px - 1;
    return s;
  }
  s.u0 = std::max(0, static_cast<int>(std::floor(umin)) - 1);
  s.u1 = std::min(k.width_px - 1, static_cast<int>(std::ceil(umax)) + 1);
  s.v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 1);
  s.v1 = std::min(k.height_px - 1, static_cast<int>(std::ceil(vmax)) + 1);
  s.visible = s.u0 <= s.u1 && s.v0 <= s.v1;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Surface textures: albedo in [0, 1] at a point, footprint_m the pixel's size on the surface.

float box_albedo(const BoxGeom& b, const Vec3& p, const Vec3& n, float fp) {
  const double qx = p.x - b.cx;
  const double qy = p.y - b.cy;
  const float lx = static_cast<float>(b.c * qx + b.s * qy);
  const float ly = static_cast<float>(-b.s * qx + b.c * qy);
  const float z = static_cast<float>(p.z);
  const bool top = n.z > 0.5;
  const float base = top ? 0.70f : 0.45f;
  // Wood-like: noise stretched along the length.
  float a = base + 0.45f * (fbm3(lx * 0.25f, ly, z, 0.03f, 4, 0.7f, fp * 0.25f, b.seed) - 0.5f);
  a += 0.35f * (fbm3(lx, ly, z, 0.05f, 3, 0.7f, fp, b.seed ^ 0x77u) - 0.5f);
  // Kick plate.
  if (!top && z < 0.1f) a *= 0.5f;
  return clamp01(a);
}

float person_albedo(const PersonGeom& g, BodyPart part, const Vec3& p, float fp) {
  const Clothing& c = g.clothing;
  const double qx = p.x - g.cx;
  const double qy = p.y - g.cy;
  const float lx = static_cast<float>(qx * g.fx + qy * g.fy);   // forward
  const float ly = static_cast<float>(-qx * g.fy + qy * g.fx);  // left
  const float z = static_cast<float>(p.z);
  const BodyLayout& l = g.layout;
  auto fabric = [&](float base, std::uint32_t salt, float wavelength) {
    return base + 0.7f * (fbm3(lx, ly, z, wavelength, 3, 0.75f, fp, c.seed ^ salt) - 0.5f);
  };
  auto shirt = [&]() {
    float base = c.shirt;
    if (c.pattern == 1) {
      base = 0.5f * (c.shirt + c.shirt2) +
             0.5f * (c.shirt - c.shirt2) * stripes(lx + ly, c.period_m, fp);
    } else if (c.pattern == 2) {
      const float s = stripes(lx + ly, c.period_m, fp) * stripes(z, c.period_m, fp);
      base = 0.5f * (c.shirt + c.shirt2) + 0.5f * (c.shirt - c.shirt2) * s;
    }
    return fabric(base, 0x5417u, 0.05f);
  };
  auto skin = [&]() {
    return c.skin + 0.5f * (fbm3(lx, ly, z, 0.025f, 3, 0.7f, fp, c.seed ^ 0x5c17u) - 0.5f);
  };
  float a = 0.5f;
  switch (part) {
    case BodyPart::kLeg:
      a = z < 0.08f ? 0.12f + 0.3f * (fbm3(lx, ly, z, 0.03f, 2, 0.7f, fp, c.seed) - 0.5f)
                    : fabric(c.pants, 0x7a27u, 0.04f);
      break;
    case BodyPart::kTorso:
      a = z < l.waist_z_m ? fabric(c.pants, 0x7a27u, 0.04f) : shirt();
      break;
    case BodyPart::kArm:
      a = z < l.wrist_z_m ? skin() : shirt();
      break;
    case BodyPart::kNeck:
      a = skin();
      break;
    case BodyPart::kHead: {
      const float r = static_cast<float>(g.head_r);
      const float hx = lx - static_cast<float>(l.head_center_x_m);
      const float hz = z - static_cast<float>(l.head_center_z_m);
      const bool hair = hz > 0.35f * r || hx < -0.15f * r;
      if (hair) {
        a = c.hair + 0.6f * (fbm3(lx, ly, z, 0.02f, 3, 0.8f, fp, c.seed ^ 0x4a17u) - 0.5f);
      } else {
        a = skin();
        // Eyes and mouth on the face: a front cue and texture.
        const float w = band_weight(0.03f, fp);
        if (hx > 0.3f * r) {
          const float ey = std::abs(ly) - 0.35f * r;
          const float ez = hz - 0.12f * r;
          if (ey * ey + ez * ez < 0.02f * r * r) a = a * (1.0f - 0.7f * w);
          if (std::abs(ly) < 0.3f * r && hz > -0.55f * r && hz < -0.42f * r) a *= 1.0f - 0.4f * w;
        }
      }
      break;
    }
    case BodyPart::kHat:
      a = fabric(c.hat, 0x4a70u, 0.03f);
      if (z < l.hat_bottom_z_m + 0.03) a *= 0.6f;  // hat band
      break;
    case BodyPart::kNone:
      break;
  }
  return clamp01(a);
}

// ---------------------------------------------------------------------------------------------

struct Frame {
  const StaticScene* scene = nullptr;
  const std::vector<PersonGeom>* people = nullptr;
  const std::vector<BoxGeom>* boxes = nullptr;
  std::array<CameraPose, 2> cam;
  CameraIntrinsics k;
  int ss = 1;
  double max_depth_m = 30.0;
  float sigma = 0.0f;
  std::array<std::uint64_t, 2> stream{};
  const float* gauss = nullptr;
  StereoFrame* out = nullptr;
  std::array<const WallTable*, 2> walls{};
  const SceneTextures* textures = nullptr;
  struct BackgroundCache* background = nullptr;  // null: no cache
  bool has_map = false;
  std::array<Vec3, 2> step;       // each camera's x axis over the focal length
  const double* xcol = nullptr;     // xc of column u, subsample column sx: xcol[sx * width + u]
  const double* xcentre = nullptr;  // xc of the centre of column u
};

// What each pixel was given the last time it was traced, for one pair of camera poses: the grey
// level before noise and, for the left camera, depth and label, with the signature of the people
// among its candidates (0 for none: the static scene alone). A pixel's trace depends only on the
// camera, the static scene and those people, so a pixel whose candidates are the same people in
// the same order, none of them moved (same signature), is not traced again. While the robot and
// its head stand still (most of the time in line) only the pixels of people who moved, or whose
// bounds moved over them or away, are traced, and the images are bit-identical to rendering from
// scratch (the noise is added afresh to every frame).
struct BackgroundCache {
  std::uint64_t scene_id = 0;
  std::array<CameraPose, 2> cam{};
  std::array<std::vector<float>, 2> grey;
  std::array<std::vector<std::uint8_t>, 2> valid;
  std::array<std::vector<std::uint64_t>, 2> sig;
  std::vector<float> depth;
  std::vector<Label> label;
};

// What a ray meets by its vertical direction alone: the floor or ceiling (as the start of its
// hit), and the part of it inside the wall slab z in [0, wall_height] (t0 to min(t, b)). With no
// roll every ray of an image row has the same d.z (see RowRays), so this is computed once per
// row instead of once per pixel.
struct VerticalPart {
  Hit start;           // floor or ceiling, else nothing at max depth
  double t0 = 0.0;     // the ray enters the wall slab
  double b = 0.0;      // ... and leaves it at b (when !flat)
  bool flat = false;   // horizontal ray: inside the slab all along, or never (blocked)
  bool blocked = false;
};

// How a hit is shaded. Floor, ceiling and walls take their albedo from a baked texture: their
// grey level (before noise) is kExposure * baked->sample(sx, sy, fp) * shade, left to a pass of
// its own over the row (radiance(Shading)); every other hit has its grey level in `grey`.
struct Shading {
  const MipTexture* baked = nullptr;
  double sx = 0.0;
  double sy = 0.0;
  float fp = 0.0f;
  float shade = 0.0f;
  float grey = 0.0f;
};

struct RowScratch {
  std::vector<const PersonGeom*> people;
  std::vector<const BoxGeom*> boxes;
  std::vector<float> grey;  // grey levels of the row before noise
  std::vector<int> cuts;    // columns where the candidates change
  std::vector<std::uint8_t> todo;
  std::vector<std::uint8_t> chunk_todo;
  std::vector<Shading> shading;
  std::vector<Vec3> dirs;            // of the pixels' rays (one per pixel)
  std::vector<VerticalPart> vps;     // ... their vertical parts when not the row's
  std::vector<Hit> hits;
  std::vector<MipTexture::Lookup> lookups;
};

// Lambertian shade of the axis-aligned normals of floor, ceiling and walls, computed once: the
// same function of the same vectors, so the same floats as computing them per pixel.
const float kShadeUp = shade({0.0, 0.0, 1.0});
const float kShadeDown = shade({0.0, 0.0, -1.0});
const float kShadeWall[2][2] = {{shade({0.0, -1.0, 0.0}), shade({0.0, 1.0, 0.0})},   // y faces
                                {shade({-1.0, 0.0, 0.0}), shade({1.0, 0.0, 0.0})}};  // x faces

VerticalPart vertical_part(const Frame& f, const Vec3& o, double dz) {
  const SceneStyle& st = f.scene->style();
  VerticalPart vp;
  Hit& h = vp.start;
  h.t = f.max_depth_m;  // t is the depth along the optical axis
  if (dz < 0.0) {
    const double t = -o.z / dz;
    if (t > kMinT && t < h.t) {
      h.t = t;
      h.n = {0.0, 0.0, 1.0};
      h.kind = SurfaceKind::kFloor;
    }
  } else if (dz > 0.0 && st.ceiling) {
    const double t = (st.ceiling_height_m - o.z) / dz;
    if (t > kMinT && t < h.t) {
      h.t = t;
      h.n = {0.0, 0.0, -1.0};
      h.kind = SurfaceKind::kCeiling;
    }
  }
  const double wh = st.wall_height_m;
  if (std::abs(dz) < 1e-15) {
    vp.flat = true;
    vp.blocked = o.z < 0.0 || o.z > wh;
  } else {
    double a = -o.z / dz;
    double b = (wh - o.z) / dz;
    if (a > b) std::swap(a, b);
    vp.t0 = std::max(0.0, a);
    vp.b = b;
  }
  return vp;
}

// The nearest of floor, ceiling and the candidate people and boxes of the pixel along o + t d,
// given the ray's vertical part.
inline void trace_objects(const Frame& f, const RowScratch& cand, const Vec3& o, const Vec3& d,
                          const VerticalPart& vp, Hit& h) {
  h = vp.start;
  for (const PersonGeom* g : cand.people) {
    double ta = 0.0, tb = 0.0;
    if (!vertical_circle_span(g->cx, g->cy, g->bound_r, o, d, ta, tb)) continue;
    if (tb < kMinT || ta >= h.t) continue;
    ta = std::max(ta, 0.0);
    tb = std::min(tb, h.t);
    const double za = o.z + ta * d.z;
    const double zb = o.z + tb * d.z;
    const double zlo = std::min(za, zb);
    const double zhi = std::max(za, zb);
    if (zhi < 0.0 || zlo > g->top_z) continue;
    double t = 0.0;
    Vec3 n;
    for (int i = 0; i < g->n_cyl; ++i) {
      const VCylinder& c = g->cyl[i];
      if (c.z1 < zlo || c.z0 > zhi) continue;
      if (intersect(c, o, d, h.t, t, n)) {
        h.t = t;
        h.n = n;
        h.kind = SurfaceKind::kPerson;
        h.part = c.part;
        h.index = static_cast<int>(g - f.people->data());
      }
    }
    if (g->head.c.z + g->head.r >= zlo && g->head.c.z - g->head.r <= zhi &&
        intersect(g->head, o, d, h.t, t, n)) {
      h.t = t;
      h.n = n;
      h.kind = SurfaceKind::kPerson;
      h.part = BodyPart::kHead;
      h.index = static_cast<int>(g - f.people->data());
    }
  }
  for (const BoxGeom* b : cand.boxes) {
    // Slab test in the box frame.
    const double qx = o.x - b->cx;
    const double qy = o.y - b->cy;
    const double lo[3] = {b->c * qx + b->s * qy, -b->s * qx + b->c * qy, o.z};
    const double ld[3] = {b->c * d.x + b->s * d.y, -b->s * d.x + b->c * d.y, d.z};
    const double mn[3] = {-b->hx, -b->hy, 0.0};
    const double mx[3] = {b->hx, b->hy, b->h};
    double tin = -kInf, tout = kInf;
    int axis = -1;
    double sign = 0.0;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(ld[a]) < 1e-15) {
        if (lo[a] < mn[a] || lo[a] > mx[a]) miss = true;
        continue;
      }
      double t0 = (mn[a] - lo[a]) / ld[a];
      double t1 = (mx[a] - lo[a]) / ld[a];
      double s = -1.0;
      if (t0 > t1) {
        std::swap(t0, t1);
        s = 1.0;
      }
      if (t0 > tin) {
        tin = t0;
        axis = a;
        sign = s;
      }
      tout = std::min(tout, t1);
    }
    if (miss || axis < 0 || tin > tout || tin < kMinT || tin >= h.t) continue;
    h.t = tin;
    Vec3 nl{0.0, 0.0, 0.0};
    if (axis == 0) nl = {sign * b->c, sign * b->s, 0.0};
    if (axis == 1) nl = {-sign * b->s, sign * b->c, 0.0};
    if (axis == 2) nl = {0.0, 0.0, sign};
    h.n = nl;
    h.kind = SurfaceKind::kBox;
    h.index = b->index;
  }
}

// A wall nearer than the hit so far along o + t d replaces it.
// Inlined: run per pixel, its loop keeps the table's fields in registers.
[[gnu::always_inline]] inline void trace_walls(const Frame& f, const WallTable& table,
                                               const Vec3& o, const Vec3& d,
                                               const VerticalPart& vp, Hit& h) {
  if (f.has_map) {
    // The wall slab: march the part of the ray inside it, up to the nearest hit so far.
    const double t0 = vp.t0;
    const double t1 = vp.flat ? (vp.blocked ? -1.0 : h.t) : std::min(h.t, vp.b);
    if (t0 < t1) {
      WallHit w;
      bool known = false;
      if (table.usable && t0 == 0.0) {
        const double a = d.x * table.Xx + d.y * table.Xy;
        const double b = d.x * table.Fx + d.y * table.Fy;
        if (b > 1e-12) {
          const double fi = (a / b - table.q0) * table.inv_dq;
          if (fi >= 0.0 && fi < table.n) {
            const WallRef& ra = table.refs[static_cast<std::size_t>(fi)];
            const WallRef& rb = table.refs[static_cast<std::size_t>(fi) + 1];
            if (!ra.hit && !rb.hit) {
              known = true;
            } else if (ra.hit && rb.hit && ra.x_face == rb.x_face && ra.line == rb.line &&
                       std::abs(ra.along - rb.along) <= 1) {
              known = true;
              const double s = ra.x_face ? (table.map_ox + ra.line * table.res - o.x) / d.x
                                         : (table.map_oy + ra.line * table.res - o.y) / d.y;
              if (s > 0.0 && s < t1) {
                w.hit = true;
                w.distance_m = s;
                w.x_face = ra.x_face;
              }
            }
          }
        }
      }
      if (!known) w = f.scene->cast_walls(o.x + t0 * d.x, o.y + t0 * d.y, d.x, d.y, t1 - t0);
      if (w.hit && t0 + w.distance_m > kMinT) {
        h.t = t0 + w.distance_m;
        h.x_face = w.x_face;
        h.n = w.x_face ? Vec3{d.x > 0.0 ? -1.0 : 1.0, 0.0, 0.0}
                       : Vec3{0.0, d.y > 0.0 ? -1.0 : 1.0, 0.0};
        h.kind = SurfaceKind::kWall;
        h.part = BodyPart::kNone;
        h.index = -1;
      }
    }
  }
}

// The nearest hit along o + t d.
inline void trace(const Frame& f, const WallTable& table, const RowScratch& cand, const Vec3& o,
                  const Vec3& d, const VerticalPart& vp, Hit& h) {
  trace_objects(f, cand, o, d, vp, h);
  trace_walls(f, table, o, d, vp, h);
}

// dot(n, step) / dot(n, d) (0 when the ray grazes the surface). For the normals along an axis
// (floor, ceiling, walls) the dot products are exactly +-step.c and +-d.c (the other terms are
// +-0; a wall face's normal has its axis component nonzero in d), the same signs, so the quotient
// is exactly step.c / d.c; only when step.c is +-0 may its zero sign differ, which the footprint
// does not see (it squares it).
inline double footprint_slope(const Hit& h, const Vec3& d, const Vec3& step) {
  double dc = 0.0, sc = 0.0;
  switch (h.kind) {
    case SurfaceKind::kFloor:
    case SurfaceKind::kCeiling:
      dc = d.z;
      sc = step.z;
      break;
    case SurfaceKind::kWall:
      dc = h.x_face ? d.x : d.y;
      sc = h.x_face ? step.x : step.y;
      break;
    default:
      dc = 0.0;
      break;
  }
  if (dc == 0.0) {  // any other normal (or a zero component): the dot products
    const double nd = dot(h.n, d);
    const double ns = dot(h.n, step);
    return std::abs(nd) > 1e-12 ? ns / nd : 0.0;
  }
  return std::abs(dc) > 1e-12 ? sc / dc : 0.0;
}

// The shading of a hit seen along d from the camera; `step` is the camera's x axis over the focal
// length (how far a ray moves for one pixel to the right).
[[gnu::always_inline]] inline void shading(const Frame& f, const Hit& h, const CameraPose& cam,
                                           const Vec3& d, const Vec3& step, double inv_focal,
                                           Shading& s) {
  s.baked = nullptr;
  if (h.kind == SurfaceKind::kNone) {
    s.grey = kExposure * kBackgroundAlbedo * 0.8f;
    return;
  }
  const Vec3 p = cam.o + h.t * d;
  // Footprint of the pixel on the surface along the image rows (the direction in which the two
  // cameras' samples differ): how far the hit moves for a one-pixel step to the right. Never less
  // than the footprint across the ray.
  const Vec3 dp = h.t * (step - footprint_slope(h, d, step) * d);
  const double across = h.t * std::sqrt(dot(d, d)) * inv_focal;
  const float fp = static_cast<float>(std::min(std::max(norm(dp), across), 20.0 * across));
  const SceneTextures& tex = *f.textures;
  switch (h.kind) {
    case SurfaceKind::kFloor:
      s.baked = &tex.floor;
      s.sx = p.x;
      s.sy = p.y;
      s.shade = kShadeUp;
      break;
    case SurfaceKind::kCeiling:
      s.baked = &tex.ceiling;
      s.sx = p.x;
      s.sy = p.y;
      s.shade = kShadeDown;
      break;
    case SurfaceKind::kWall:
      // Faces across x run along y and vice versa; the two families are offset so that they differ.
      s.baked = &tex.wall;
      s.sx = h.x_face ? p.y : p.x + 1.37;
      s.sy = h.x_face ? p.z : p.z + 0.0;
      s.shade = kShadeWall[h.x_face ? 1 : 0][(h.x_face ? h.n.x : h.n.y) > 0.0 ? 1 : 0];
      break;
    case SurfaceKind::kBox: {
      float a = 0.5f;
      for (const BoxGeom& b : *f.boxes) {
        if (b.index == h.index) {
          a = box_albedo(b, p, h.n, fp);
          break;
        }
      }
      s.grey = kExposure * a * shade(h.n);
      break;
    }
    case SurfaceKind::kPerson:
      s.grey = kExposure *
               person_albedo((*f.people)[static_cast<std::size_t>(h.index)], h.part, p, fp) *
               shade(h.n);
      break;
    case SurfaceKind::kNone:
      break;
  }
  s.fp = fp;
}

// Grey level (before noise) of a shaded hit.
inline float radiance(const Shading& s) {
  return s.baked ? kExposure * s.baked->sample(s.sx, s.sy, s.fp) * s.shade : s.grey;
}

Label label_of(const Frame& f, const Hit& h) {
  switch (h.kind) {
    case SurfaceKind::kPerson:
      return make_label(h.kind, h.part, (*f.people)[static_cast<std::size_t>(h.index)].id);
    case SurfaceKind::kBox:
      return make_label(h.kind, BodyPart::kNone, static_cast<std::uint32_t>(h.index));
    default:
      return make_label(h.kind);
  }
}

// The rays of one image row: d = R (xc, yc, 1), evaluated as (R0 xc + R1 yc) + R2 per component
// exactly as per pixel, with R1 yc (and so on) computed once. With no roll R6 is exactly 0, so
// R6 xc is +-0 and d.z = (+-0 + R7 yc) + R8 is the same number for every pixel of the row unless it
// is zero (then it may be +0 or -0): `uniform_dz` tells, and the vertical part is shared.
struct RowRays {
  double ry[3] = {0.0, 0.0, 0.0};  // R1 yc, R4 yc, R7 yc
  bool uniform_dz = false;
  VerticalPart vp;
  Vec3 dir(const std::array<double, 9>& R, double xc) const {
    return {R[0] * xc + ry[0] + R[2], R[3] * xc + ry[1] + R[5], R[6] * xc + ry[2] + R[8]};
  }
};

RowRays row_rays(const Frame& f, const CameraPose& cp, double yc, double any_xc) {
  RowRays r;
  const auto& R = cp.R;
  r.ry[0] = R[1] * yc;
  r.ry[1] = R[4] * yc;
  r.ry[2] = R[7] * yc;
  const double dz = r.dir(R, any_xc).z;
  r.uniform_dz = R[6] == 0.0 && dz != 0.0;
  if (r.uniform_dz) r.vp = vertical_part(f, cp.o, dz);
  return r;
}

// One ray of the camera through (xc, the row's yc): its hit in h; returns its direction.
inline Vec3 trace_ray(const Frame& f, const WallTable& table, const RowScratch& cand,
                      const CameraPose& cp, const RowRays& rr, double xc, Hit& h) {
  const Vec3 d = rr.dir(cp.R, xc);
  if (rr.uniform_dz) {
    trace(f, table, cand, cp.o, d, rr.vp, h);
  } else {
    trace(f, table, cand, cp.o, d, vertical_part(f, cp.o, d.z), h);
  }
  return d;
}

// `row` collects the candidates of the row, `pix` those of a run of pixels (both reused, no
// allocation). Returns how many pixels were traced (the others came from the cache).
int render_row(const Frame& f, int cam, int v, RowScratch& row, RowScratch& pix) {
  const CameraIntrinsics& k = f.k;
  const int width = k.width_px;
  row.people.clear();
  for (const PersonGeom& g : *f.people) {
    const ScreenBounds& s = g.screen[cam];
    if (s.visible && v >= s.v0 && v <= s.v1) row.people.push_back(&g);
  }
  row.boxes.clear();
  for (const BoxGeom& b : *f.boxes) {
    const ScreenBounds& s = b.screen[cam];
    if (s.visible && v >= s.v0 && v <= s.v1) row.boxes.push_back(&b);
  }
  // The columns where the candidates of a pixel change: every run of pixels between two of them
  // has the same candidates, in the same order as per pixel.
  std::vector<int>& cuts = row.cuts;
  cuts.clear();
  cuts.push_back(0);
  cuts.push_back(width);
  for (const PersonGeom* g : row.people) {
    cuts.push_back(g->screen[cam].u0);
    cuts.push_back(g->screen[cam].u1 + 1);
  }
  for (const BoxGeom* b : row.boxes) {
    cuts.push_back(b->screen[cam].u0);
    cuts.push_back(b->screen[cam].u1 + 1);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  const CameraPose& cp = f.cam[cam];
  const WallTable& table = *f.walls[cam];
  const Vec3& step = f.step[cam];
  const double inv_f = 1.0 / k.fx_px;
  const int ss = f.ss;
  const double inv_ss = 1.0 / ss;
  const double* xcol = f.xcol;  // xc of column u, subsample sx at xcol[sx * width + u]
  Image8& img = cam == 0 ? f.out->left : f.out->right;
  std::uint8_t* grey_row = img.data.data() + static_cast<std::size_t>(v) * width;
  float* depth_row =
      cam == 0 ? f.out->depth.data.data() + static_cast<std::size_t>(v) * width : nullptr;
  Label* label_row =
      cam == 0 ? f.out->labels.data.data() + static_cast<std::size_t>(v) * width : nullptr;
  const std::uint64_t stream = f.stream[cam];
  BackgroundCache* bg = f.background;
  const std::size_t row0 = static_cast<std::size_t>(v) * width;
  std::array<RowRays, 4> sub_rows;  // one per subsample row
  for (int sy = 0; sy < ss; ++sy) {
    const double yc = (v + (sy + 0.5) * inv_ss - 0.5 - k.cy_px) * inv_f;
    sub_rows[static_cast<std::size_t>(sy)] = row_rays(f, cp, yc, xcol[0]);
  }
  RowRays centre_row;  // depth and label with supersampling: the pixel centre
  if (ss > 1 && cam == 0) centre_row = row_rays(f, cp, (v - k.cy_px) * inv_f, f.xcentre[0]);
  std::vector<std::uint8_t>& todo = row.todo;  // traced in this frame (not from the cache)
  todo.assign(static_cast<std::size_t>(width), 0);
  // The passes below work on chunks of kChunk pixels; chunk_todo: some pixel of it is traced.
  constexpr int kChunk = 64;
  std::vector<std::uint8_t>& chunk_todo = row.chunk_todo;
  chunk_todo.assign(static_cast<std::size_t>((width + kChunk - 1) / kChunk), 0);
  Hit h;
  int traced = 0;
  for (std::size_t run = 0; run + 1 < cuts.size(); ++run) {
    const int u_begin = cuts[run];
    const int u_end = std::min(cuts[run + 1], width);
    if (u_begin >= width) break;
    pix.people.clear();
    for (const PersonGeom* g : row.people) {
      if (u_begin >= g->screen[cam].u0 && u_begin <= g->screen[cam].u1) pix.people.push_back(g);
    }
    pix.boxes.clear();
    for (const BoxGeom* b : row.boxes) {
      if (u_begin >= b->screen[cam].u0 && u_begin <= b->screen[cam].u1) pix.boxes.push_back(b);
    }
    const bool no_objects = pix.people.empty() && pix.boxes.empty();
    std::uint64_t sig = 0;
    if (bg) {
      for (const PersonGeom* g : pix.people) sig = mix64(sig ^ g->key);
    }
    for (int u = u_begin; u < u_end; ++u) {
      const std::size_t idx = row0 + static_cast<std::size_t>(u);
      if (bg && bg->valid[cam][idx] && bg->sig[cam][idx] == sig) {
        row.grey[static_cast<std::size_t>(u)] = bg->grey[cam][idx];
        if (cam == 0) {
          depth_row[u] = bg->depth[idx];
          label_row[u] = bg->label[idx];
        }
        continue;
      }
      ++traced;
      todo[static_cast<std::size_t>(u)] = 1;
      chunk_todo[static_cast<std::size_t>(u / kChunk)] = 1;
      if (bg) {
        bg->valid[cam][idx] = 1;
        bg->sig[cam][idx] = sig;
      }
      Shading& sh = row.shading[static_cast<std::size_t>(u)];
      if (ss == 1) {
        // One ray per pixel: people and boxes now, the rest in passes over the row below.
        const std::size_t i = static_cast<std::size_t>(u);
        const RowRays& rr = sub_rows[0];
        const Vec3 d = rr.dir(cp.R, xcol[u]);
        row.dirs[i] = d;
        if (!rr.uniform_dz) row.vps[i] = vertical_part(f, cp.o, d.z);
        const VerticalPart& vp = rr.uniform_dz ? rr.vp : row.vps[i];
        if (no_objects) {
          row.hits[i] = vp.start;  // what trace_objects gives without candidates
        } else {
          trace_objects(f, pix, cp.o, d, vp, row.hits[i]);
        }
      } else {
        float sum = 0.0f;
        for (int sy = 0; sy < ss; ++sy) {
          const RowRays& rr = sub_rows[static_cast<std::size_t>(sy)];
          for (int sx = 0; sx < ss; ++sx) {
            const Vec3 d = trace_ray(f, table, pix, cp, rr, xcol[sx * width + u], h);
            shading(f, h, cp, d, step, inv_f, sh);
            sum += radiance(sh);
          }
        }
        sh.baked = nullptr;
        sh.grey = sum;
        if (cam == 0) {
          trace_ray(f, table, pix, cp, centre_row, f.xcentre[u], h);
          depth_row[u] = h.kind == SurfaceKind::kNone ? std::numeric_limits<float>::infinity()
                                                      : static_cast<float>(h.t);
          label_row[u] = label_of(f, h);
        }
      }
    }
  }
  // The rest of the work in passes over chunks of the row (small enough for their scratch to stay
  // in the first-level cache), each pass on every traced pixel of the chunk: their steps are long
  // chains of dependent operations, and in a short loop the processor works on the chains of
  // several pixels at once. With one ray per pixel: walls, then depth, label and shading; then
  // (for any number of rays) the baked textures.
  const RowRays& rr = sub_rows[0];
  for (int c0 = 0; c0 < width; c0 += kChunk) {
    if (!chunk_todo[static_cast<std::size_t>(c0 / kChunk)]) continue;  // all from the cache
    const int c1 = std::min(width, c0 + kChunk);
    if (ss == 1) {
      for (int u = c0; u < c1; ++u) {
        const std::size_t i = static_cast<std::size_t>(u);
        if (!todo[i]) continue;
        trace_walls(f, table, cp.o, row.dirs[i], rr.uniform_dz ? rr.vp : row.vps[i], row.hits[i]);
      }
      for (int u = c0; u < c1; ++u) {
        const std::size_t i = static_cast<std::size_t>(u);
        if (!todo[i]) continue;
        const Hit& hit = row.hits[i];
        shading(f, hit, cp, row.dirs[i], step, inv_f, row.shading[i]);
        if (cam == 0) {
          depth_row[u] = hit.kind == SurfaceKind::kNone ? std::numeric_limits<float>::infinity()
                                                        : static_cast<float>(hit.t);
          label_row[u] = label_of(f, hit);
        }
      }
    }
    for (int u = c0; u < c1; ++u) {
      const std::size_t i = static_cast<std::size_t>(u);
      const Shading& sh = row.shading[i];
      if (todo[i] && sh.baked) row.lookups[i] = sh.baked->where(sh.sx, sh.sy, sh.fp);
    }
    for (int u = c0; u < c1; ++u) {
      const std::size_t i = static_cast<std::size_t>(u);
      if (!todo[i]) continue;
      const Shading& sh = row.shading[i];
      // radiance(sh), its texture lookup done above. With one ray per pixel the sum of the
      // pixel's rays is 0 + its radiance, as per ray.
      float sum = 0.0f;
      sum += sh.baked ? kExposure * MipTexture::fetch(row.lookups[i]) * sh.shade : sh.grey;
      const float grey = sum * static_cast<float>(inv_ss * inv_ss);
      row.grey[i] = grey;
      if (bg) {
        const std::size_t idx = row0 + i;
        bg->grey[cam][idx] = grey;
        if (cam == 0) {
          bg->depth[idx] = depth_row[u];
          bg->label[idx] = label_row[u];
        }
      }
    }
  }
  // Image noise in a pass of its own: its table look-ups miss the cache, and with no other work
  // between them the processor overlaps many of them.
  if (f.sigma > 0.0f) {
    const auto p0 = static_cast<std::uint32_t>(v * width);
    for (int u = 0; u < width; ++u) {
      const float g = pixel_gaussian(f.gauss, stream, p0 + static_cast<std::uint32_t>(u));
      grey_row[u] = to_grey(row.grey[static_cast<std::size_t>(u)] + f.sigma * g);
    }
  } else {
    for (int u = 0; u < width; ++u) grey_row[u] = to_grey(row.grey[static_cast<std::size_t>(u)]);
  }
  return traced;
}

void build_wall_table(const StaticScene& scene, const CameraPose& cam, const CameraIntrinsics& k,
                      WallTable& t) {
  t.usable = false;
  if (!scene.has_map()) return;
  const Vec3& o = cam.o;
  if (o.z < 0.0 || o.z > scene.style().wall_height_m) return;
  const auto& R = cam.R;
  if (std::abs(R[6]) > 1e-9) return;  // the camera's x axis is not horizontal (roll)
  const double xl = std::hypot(R[0], R[3]);
  t.Xx = R[0] / xl;
  t.Xy = R[3] / xl;
  t.Fx = -t.Xy;
  t.Fy = t.Xx;
  t.ox = o.x;
  t.oy = o.y;
  double qmin = kInf, qmax = -kInf;
  for (double u : {-0.5, k.width_px - 0.5}) {
    for (double v : {-0.5, k.height_px - 0.5}) {
      const double xc = (u - k.cx_px) / k.fx_px;
      const double yc = (v - k.cy_px) / k.fy_px;
      const double dx = R[0] * xc + R[1] * yc + R[2];
      const double dy = R[3] * xc + R[4] * yc + R[5];
      const double a = dx * t.Xx + dy * t.Xy;
      const double b = dx * t.Fx + dy * t.Fy;
      if (b <= 1e-6) return;  // looking (nearly) straight down or up: cast every pixel
      qmin = std::min(qmin, a / b);
      qmax = std::max(qmax, a / b);
    }
  }
  t.map_ox = scene.origin_x_m();
  t.map_oy = scene.origin_y_m();
  t.res = scene.resolution_m();
  double dmax = 0.0;
  for (double x : {t.map_ox, t.map_ox + scene.width_cells() * t.res}) {
    for (double y : {t.map_oy, t.map_oy + scene.height_cells() * t.res}) {
      dmax = std::max(dmax, std::hypot(x - o.x, y - o.y));
    }
  }
  // Angular spacing dq cos^2 <= dq: the triangle between neighbours is < 0.4 cells wide.
  const double dq = 0.4 * t.res / std::max(dmax, t.res);
  t.q0 = qmin - dq;
  const double span = qmax + dq - t.q0;
  if (span / dq > 200000.0) return;
  t.n = static_cast<int>(std::ceil(span / dq));
  t.inv_dq = 1.0 / dq;
  t.refs.resize(static_cast<std::size_t>(t.n) + 1);
  for (int i = 0; i <= t.n; ++i) {
    const double q = t.q0 + i * dq;
    const double dx = q * t.Xx + t.Fx;
    const double dy = q * t.Xy + t.Fy;
    const WallHit w = scene.cast_walls(o.x, o.y, dx, dy, 2.0 * dmax / std::hypot(dx, dy) + 1.0);
    WallRef& r = t.refs[static_cast<std::size_t>(i)];
    r.hit = w.hit;
    if (w.hit) {
      const double px = o.x + w.distance_m * dx;
      const double py = o.y + w.distance_m * dy;
      r.x_face = w.x_face;
      const double gx = (px - t.map_ox) / t.res;
      const double gy = (py - t.map_oy) / t.res;
      r.line = static_cast<int>(std::lround(w.x_face ? gx : gy));
      r.along = static_cast<int>(std::floor(w.x_face ? gy : gx));
    }
  }
  t.usable = true;
}

}  // namespace
}  // namespace detail

struct StereoRenderer::Impl {
  StereoCameraConfig config;
  CameraIntrinsics k;
  std::vector<detail::PersonGeom> people;
  std::vector<detail::BoxGeom> boxes;
  std::array<detail::WallTable, 2> walls;
  detail::BackgroundCache background;
  std::vector<double> xcol;
  std::vector<double> xcentre;
};

StereoRenderer::StereoRenderer(StereoCameraConfig config) : impl_(std::make_unique<Impl>()) {
  config.validate();
  impl_->config = config;
  impl_->k = config.intrinsics();
  (void)detail::gaussian_table();
}

StereoRenderer::~StereoRenderer() = default;
StereoRenderer::StereoRenderer(StereoRenderer&&) noexcept = default;
StereoRenderer& StereoRenderer::operator=(StereoRenderer&&) noexcept = default;

const StereoCameraConfig& StereoRenderer::config() const { return impl_->config; }

StereoFrame StereoRenderer::render(const StaticScene& scene, std::span<const Person> people,
                                   const Pose2& X_WR, const HeadState& head,
                                   std::uint64_t frame_seed) {
  StereoFrame out;
  render(scene, people, X_WR, head, frame_seed, out);
  return out;
}

void StereoRenderer::render(const StaticScene& scene, std::span<const Person> people,
                            const Pose2& X_WR, const HeadState& head, std::uint64_t frame_seed,
                            StereoFrame& out) {
  using namespace detail;
  if (!std::isfinite(X_WR.x_m) || !std::isfinite(X_WR.y_m) || !std::isfinite(X_WR.theta_rad) ||
      !std::isfinite(head.pan_rad) || !std::isfinite(head.tilt_rad)) {
    throw std::invalid_argument("stereo render: robot pose and head angles must be finite");
  }
  const StereoCameraConfig& cfg = impl_->config;
  const CameraIntrinsics& k = impl_->k;
  out.left.resize(k.width_px, k.height_px);
  out.right.resize(k.width_px, k.height_px);
  out.depth.resize(k.width_px, k.height_px);
  out.labels.resize(k.width_px, k.height_px);
  out.intrinsics = k;
  out.baseline_m = cfg.baseline_m;
  out.X_WCL = left_camera_in_world(cfg.mount, cfg.baseline_m, X_WR, head);
  out.X_WCR = right_camera_in_world(cfg.mount, cfg.baseline_m, X_WR, head);

  Frame f;
  f.scene = &scene;
  f.k = k;
  f.ss = cfg.supersample;
  f.max_depth_m = cfg.max_depth_m;
  f.sigma = static_cast<float>(cfg.noise_sigma);
  f.gauss = gaussian_table();
  f.out = &out;
  const Transform3* poses[2] = {&out.X_WCL, &out.X_WCR};
  for (int c = 0; c < 2; ++c) {
    f.cam[c].o = poses[c]->translation_m;
    f.cam[c].R = poses[c]->rotation;
    f.stream[c] =
        mix64(cfg.noise_seed * 0x9e3779b97f4a7c15ull ^ mix64(frame_seed + 0x1234567ull * (c + 1)));
  }

  impl_->people.clear();
  for (const Person& p : people) {
    PersonGeom g = make_person(p);
    const double r = g.bound_r;
    std::array<Vec3, 8> corners;
    int i = 0;
    for (double z : {0.0, g.top_z}) {
      for (double sx : {-1.0, 1.0}) {
        for (double sy : {-1.0, 1.0}) corners[i++] = {g.cx + sx * r, g.cy + sy * r, z};
      }
    }
    for (int c = 0; c < 2; ++c) g.screen[c] = project_bounds(corners, f.cam[c], k);
    impl_->people.push_back(g);
  }
  impl_->boxes.clear();
  for (std::size_t bi = 0; bi < scene.boxes().size(); ++bi) {
    const Box& b = scene.boxes()[bi];
    BoxGeom g;
    g.index = static_cast<int>(bi);
    g.cx = b.pose.x_m;
    g.cy = b.pose.y_m;
    g.c = std::cos(b.pose.theta_rad);
    g.s = std::sin(b.pose.theta_rad);
    g.hx = 0.5 * b.length_m;
    g.hy = 0.5 * b.depth_m;
    g.h = b.height_m;
    g.seed = mix32(b.texture_seed + 0xb0b0b0b0u);
    std::array<Vec3, 8> corners;
    int i = 0;
    for (double z : {0.0, g.h}) {
      for (double sx : {-1.0, 1.0}) {
        for (double sy : {-1.0, 1.0}) {
          corners[i++] = {g.cx + sx * g.hx * g.c - sy * g.hy * g.s,
                          g.cy + sx * g.hx * g.s + sy * g.hy * g.c, z};
        }
      }
    }
    for (int c = 0; c < 2; ++c) g.screen[c] = project_bounds(corners, f.cam[c], k);
    impl_->boxes.push_back(g);
  }
  f.people = &impl_->people;
  f.boxes = &impl_->boxes;
  if (cfg.background_cache) {
    BackgroundCache& bg = impl_->background;
    const std::size_t n = static_cast<std::size_t>(k.width_px) * k.height_px;
    auto same = [](const CameraPose& a, const CameraPose& b) {
      return a.o.x == b.o.x && a.o.y == b.o.y && a.o.z == b.o.z && a.R == b.R;
    };
    if (bg.scene_id != scene.id_ || !same(bg.cam[0], f.cam[0]) || !same(bg.cam[1], f.cam[1]) ||
        bg.depth.size() != n) {
      bg.scene_id = scene.id_;
      bg.cam = f.cam;
      for (int c = 0; c < 2; ++c) {
        bg.grey[c].assign(n, 0.0f);
        bg.valid[c].assign(n, 0);
        bg.sig[c].assign(n, 0);
      }
      bg.depth.assign(n, 0.0f);
      bg.label.assign(n, Label{});
    }
    f.background = &bg;
  }
  f.textures = scene.textures_.get();
  f.has_map = scene.has_map();
  {
    // The x of every column's rays, as each pixel computed it.
    const double inv_f = 1.0 / k.fx_px;
    const double inv_ss = 1.0 / f.ss;
    impl_->xcol.resize(static_cast<std::size_t>(f.ss) * k.width_px);
    impl_->xcentre.resize(static_cast<std::size_t>(k.width_px));
    for (int u = 0; u < k.width_px; ++u) {
      for (int sx = 0; sx < f.ss; ++sx) {
        impl_->xcol[static_cast<std::size_t>(sx) * k.width_px + u] =
            (u + (sx + 0.5) * inv_ss - 0.5 - k.cx_px) * inv_f;
      }
      impl_->xcentre[static_cast<std::size_t>(u)] = (u - k.cx_px) * inv_f;
    }
    f.xcol = impl_->xcol.data();
    f.xcentre = impl_->xcentre.data();
    for (int c = 0; c < 2; ++c) {
      const auto& R = f.cam[c].R;
      f.step[c] = {R[0] * inv_f, R[3] * inv_f, R[6] * inv_f};
    }
  }
  for (int c = 0; c < 2; ++c) {
    build_wall_table(scene, f.cam[c], k, impl_->walls[c]);
    f.walls[c] = &impl_->walls[c];
  }

  // Rows of both cameras are handed out one at a time; every pixel depends only on its inputs, so
  // the result is the same for any number of threads.
  const int jobs = 2 * k.height_px;
  std::atomic<int> next{0};
  std::atomic<std::size_t> traced{0};
  auto work = [&]() {
    RowScratch row;
    RowScratch pix;
    for (RowScratch* s : {&row, &pix}) {
      s->people.reserve(impl_->people.size());
      s->boxes.reserve(impl_->boxes.size());
    }
    row.grey.resize(static_cast<std::size_t>(k.width_px));
    row.shading.resize(static_cast<std::size_t>(k.width_px));
    row.dirs.resize(static_cast<std::size_t>(k.width_px));
    row.vps.resize(static_cast<std::size_t>(k.width_px));
    row.hits.resize(static_cast<std::size_t>(k.width_px));
    row.lookups.resize(static_cast<std::size_t>(k.width_px));
    std::size_t n = 0;
    for (int j = next.fetch_add(1); j < jobs; j = next.fetch_add(1)) {
      n += static_cast<std::size_t>(render_row(f, j / k.height_px, j % k.height_px, row, pix));
    }
    traced.fetch_add(n);
  };
  const int n_threads = std::min(cfg.threads, jobs);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n_threads - 1));
  for (int t = 1; t < n_threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  out.traced_px = traced.load();
}

}  // namespace lineup::sim::render
