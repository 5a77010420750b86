// Validation of the scene's bodies: fields, shapes, and where a body may lie.
#include <algorithm>
#include <cmath>
#include <regex>
#include <set>

#include "scene_detail.hpp"

namespace mitralsph::scene_detail {
namespace {

const Range kPositive = Range().above(0.0);

// How far a clamp (and the clamped part of an elastic body) may reach beyond a wall side: the
// wall's particle layers, a kernel support deep.
constexpr Real kWallLayers = 4.0;

std::string describePoint(const Vec2& p) {
  return std::string("[") + describe(p.x()) + ", " + describe(p.y()) + "]";
}

std::string describeBox(const Vec2& lo, const Vec2& hi) {
  return std::string("[") + describe(lo.x()) + ", " + describe(hi.x()) + "] x [" +
         describe(lo.y()) + ", " + describe(hi.y()) + "]";
}

Real cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Closed segments ab and cd share a point.
bool segmentsTouch(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d, Real eps) {
  const auto side = [eps](const Vec2& p, const Vec2& q, const Vec2& r) {
    const Real o = cross(q - p, r - p);
    return o > eps ? 1 : (o < -eps ? -1 : 0);
  };
  const auto onSegment = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return r.x() >= std::min(p.x(), q.x()) && r.x() <= std::max(p.x(), q.x()) &&
           r.y() >= std::min(p.y(), q.y()) && r.y() <= std::max(p.y(), q.y());
  };
  const int o1 = side(a, b, c), o2 = side(a, b, d), o3 = side(c, d, a), o4 = side(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // a proper crossing
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
         (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
}

void checkPolygon(JsonChecker& check, const std::vector<Vec2>& pts, const std::string& pointer) {
  const std::size_t n = pts.size();
  Vec2 lo = pts[0], hi = pts[0];
  Real twice_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(pts[i]);
    hi = hi.cwiseMax(pts[i]);
    twice_area += cross(pts[i], pts[(i + 1) % n]);
  }
  const Real size = (hi - lo).maxCoeff();
  const Real eps = 1e-12 * size * size;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = pts[i], &b = pts[(i + 1) % n];
    if ((b - a).norm() <= 1e-12 * size) {
      check.report(pointer, "degenerate",
                   "the polygon repeats the point " + describePoint(a) + " (points " +
                       std::to_string(i) + " and " + std::to_string((i + 1) % n) + ")");
      return;
    }
  }
  // All points on one line (a symmetric bow tie also has zero area, but it is reported below
  // as self-intersecting).
  bool collinear = true;
  for (std::size_t i = 1; i < n; ++i) {
    collinear = collinear && std::abs(cross(pts[1] - pts[0], pts[i] - pts[0])) <= eps;
  }
  if (collinear) {
    check.report(pointer, "degenerate",
                 "the polygon's points lie on one line: it encloses no area");
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = pts[i], &b = pts[(i + 1) % n];
    // The next edge shares b; it crosses back over this one only when it folds onto it.
    const Vec2& c = pts[(i + 2) % n];
    if (std::abs(cross(b - a, c - b)) <= eps && (b - a).dot(c - b) < 0.0) {
      check.report(pointer, "self_intersecting",
                   "the polygon folds back on itself at point " + std::to_string((i + 1) % n) +
                       " " + describePoint(b));
      return;
    }
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through point 0
      if (segmentsTouch(a, b, pts[j], pts[(j + 1) % n], eps)) {
        check.report(pointer, "self_intersecting",
                     "the polygon's edges " + std::to_string(i) + " and " + std::to_string(j) +
                         " cross (edge k runs from point k to the next)");
        return;
      }
    }
  }
  if (!(std::abs(twice_area) > eps)) {
    check.report(pointer, "degenerate", "the polygon encloses no area");
  }
}

// Twice the largest inscribed radius: the number of particle rows a shape can hold is about
// thickness / dx.
Real thickness(const Shape& s) {
  switch (s.type) {
    case Shape::Type::rectangle:
      return (s.max - s.min).minCoeff();
    case Shape::Type::circle:
      return 2.0 * s.radius;
    case Shape::Type::polygon: {
      Vec2 lo, hi;
      s.bounds(lo, hi);
      constexpr int kSamples = 128;
      const Vec2 step = (hi - lo) / kSamples;
      Real inner = 0.0;
      for (int i = 0; i <= kSamples; ++i) {
        for (int j = 0; j <= kSamples; ++j) {
          inner = std::max(inner, -s.signedDistance(lo + Vec2(i * step.x(), j * step.y())));
        }
      }
      // The sampled maximum may miss the true one by half a sample diagonal.
      return 2.0 * (inner + 0.5 * step.norm());
    }
  }
  return 0.0;
}

// Calls f at the points of a grid of about `spacing` over [lo, hi] (at most 513 per axis)
// until f returns true; returns whether it did.
template <class F>
bool anyGridPoint(const Vec2& lo, const Vec2& hi, Real spacing, F f) {
  const Vec2 extent = (hi - lo).cwiseMax(Vec2::Zero());
  // Clamped in floating point before the cast: a shape of 1e300 m (or one whose extent
  // overflows to inf) gives a count no int holds, and converting that is undefined.
  const auto count = [spacing](Real e) {
    const Real n = std::ceil(e / spacing);
    return n >= 512.0 ? 512 : (n >= 1.0 ? static_cast<int>(n) : 1);
  };
  const int nx = count(extent.x()), ny = count(extent.y());
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      if (f(Vec2(lo.x() + extent.x() * i / nx, lo.y() + extent.y() * j / ny))) return true;
    }
  }
  return false;
}

bool boxInside(const Vec2& lo, const Vec2& hi, const Vec2& outer_lo, const Vec2& outer_hi,
               Real tol) {
  return (lo.array() >= outer_lo.array() - tol).all() &&
         (hi.array() <= outer_hi.array() + tol).all();
}

struct BodyFields {
  std::optional<std::string> kind;
  std::optional<Shape> shape, clamp;
  Real dx = 0.0;  // the body's particle spacing, 0 when unknown
};

// Every part of a body lies in the domain, except its clamp and the part of an elastic body
// inside its clamp, which may reach into the wall layers of a wall side.
void checkPlacement(JsonChecker& check, const std::string& pointer, const BodyFields& body,
                    const SceneFacts& facts) {
  const Real L = *facts.length, H = *facts.height, dx = *facts.dx;
  const Real tol = 1e-9 * std::max(L, H);
  const Vec2 d_lo(0.0, 0.0), d_hi(L, H);
  const auto layers = [&](std::size_t side) {
    return facts.side_types[side] == "wall" ? kWallLayers * dx : 0.0;
  };
  const Vec2 e_lo(-layers(0), -layers(2)), e_hi(L + layers(1), H + layers(3));
  const std::string domain = describeBox(d_lo, d_hi);
  const std::string reach = "a clamp may reach at most 4 dx = " + describe(kWallLayers * dx) +
                            " beyond a wall side, and not beyond other sides";
  Vec2 lo, hi;
  if (body.clamp) {
    body.clamp->bounds(lo, hi);
    if (!boxInside(lo, hi, e_lo, e_hi, tol)) {
      check.report(pointer + "/clamp", "inside_domain",
                   "the clamp spans " + describeBox(lo, hi) + ", outside the domain " + domain +
                       "; " + reach);
    }
  }
  const Shape& shape = *body.shape;
  shape.bounds(lo, hi);
  if (boxInside(lo, hi, d_lo, d_hi, tol)) return;
  const std::string spans =
      "the body spans " + describeBox(lo, hi) + ", outside the domain " + domain;
  if (!body.clamp) {
    check.report(pointer + "/shape", "inside_domain",
                 spans + (body.kind == "elastic"
                              ? "; only the part inside its clamp may reach into a wall side"
                              : ""));
    return;
  }
  const Real spacing = 0.25 * std::min(body.dx > 0.0 ? body.dx : dx, dx);
  const bool escapes = anyGridPoint(lo, hi, spacing, [&](const Vec2& p) {
    if (shape.signedDistance(p) > tol) return false;
    const bool in_domain =
        (p.array() >= d_lo.array() - tol).all() && (p.array() <= d_hi.array() + tol).all();
    if (in_domain) return false;
    const bool in_layers =
        (p.array() >= e_lo.array() - tol).all() && (p.array() <= e_hi.array() + tol).all();
    return !in_layers || body.clamp->signedDistance(p) > tol;
  });
  if (escapes) {
    check.report(pointer + "/shape", "inside_domain",
                 spans + "; only the part inside its clamp may leave the domain, and " + reach);
  }
}

void checkMaterial(JsonChecker& check, const json& m, const std::string& pointer) {
  if (!check.object(
          m, pointer,
          {"density", "shear_modulus", "poisson_ratio", "artificial_stress", "formulation"})) {
    return;
  }
  check.number(m, pointer, "density", Presence::optional, kPositive);
  check.number(m, pointer, "shear_modulus", Presence::optional, kPositive);
  check.number(m, pointer, "poisson_ratio", Presence::optional, Range().above(-1.0).atMost(0.5));
  check.number(m, pointer, "artificial_stress", Presence::optional, Range().atLeast(0.0));
  check.enumeration(m, pointer, "formulation", {"updated_lagrangian", "total_lagrangian"},
                    Presence::optional);
}

void checkName(JsonChecker& check, const json& body, const std::string& pointer,
               std::set<std::string>& names) {
  const auto name = check.string(body, pointer, "name", Presence::required);
  if (!name) return;
  // Names become HDF5 group names (/bodies/NAME); a leading '.' would allow "." and "..".
  static const std::regex kPattern("^[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}$");
  if (!std::regex_match(*name, kPattern)) {
    check.report(pointer + "/name", "pattern",
                 "name must be 1 to 64 letters, digits, '_', '.' or '-', not starting with '.' "
                 "or '-', got " +
                     describe(json(*name)));
  } else if (!names.insert(*name).second) {
    check.report(pointer + "/name", "unique",
                 "body names must be unique; \"" + *name + "\" is used twice");
  }
}

void checkBody(JsonChecker& check, const json& body, const std::string& pointer,
               const SceneFacts& facts, std::set<std::string>& names) {
  if (!check.object(body, pointer, {"name", "kind", "shape", "material", "clamp", "dx"})) return;
  checkName(check, body, pointer, names);
  BodyFields fields;
  fields.kind = check.enumeration(body, pointer, "kind", {"wall", "elastic"}, Presence::required);
  if (const json* shape = check.member(body, pointer, "shape", Presence::required)) {
    fields.shape = checkShape(check, *shape, pointer + "/shape");
  }
  const auto body_dx = check.number(body, pointer, "dx", Presence::optional, kPositive);
  fields.dx = body_dx ? *body_dx : (facts.dx ? *facts.dx : 0.0);

  for (const char* key : {"material", "clamp"}) {
    const json* v = check.member(body, pointer, key, Presence::optional);
    if (!v || !fields.kind) continue;
    const std::string at = pointer + "/" + key;
    if (*fields.kind != "elastic") {
      check.report(at, "elastic_only",
                   std::string(key) + " is for elastic bodies; this body's kind is \"" +
                       *fields.kind + "\"");
    } else if (key[0] == 'm') {
      checkMaterial(check, *v, at);
    } else {
      fields.clamp = checkShape(check, *v, at);
    }
  }

  if (fields.shape && fields.dx > 0.0 && thickness(*fields.shape) < fields.dx * (1.0 - 1e-9)) {
    check.report(pointer + "/shape", "body_too_thin",
                 "the body is " + describeApprox(thickness(*fields.shape)) +
                     " thick at its thickest, less than one particle spacing dx = " +
                     describe(fields.dx) + "; make it thicker or give the body a smaller dx");
  }
  if (fields.shape && fields.clamp) {
    Vec2 lo_a, hi_a, lo_b, hi_b;
    fields.shape->bounds(lo_a, hi_a);
    fields.clamp->bounds(lo_b, hi_b);
    const Real spacing = 0.25 * (fields.dx > 0.0 ? fields.dx : (hi_a - lo_a).maxCoeff());
    const bool overlap = anyGridPoint(
        lo_a.cwiseMax(lo_b), hi_a.cwiseMin(hi_b), spacing,
        [&](const Vec2& p) { return fields.shape->contains(p) && fields.clamp->contains(p); });
    if (!overlap) {
      check.report(pointer + "/clamp", "clamp_misses_body",
                   "the clamp does not overlap the body's shape, so it would hold nothing");
    }
  }
  if (fields.shape && facts.length && facts.height && facts.dx) {
    checkPlacement(check, pointer, fields, facts);
  }
}

}  // namespace

std::optional<Shape> checkShape(JsonChecker& check, const json& v, const std::string& pointer) {
  if (!v.is_object()) {
    check.object(v, pointer, {});
    return std::nullopt;
  }
  const auto type =
      check.enumeration(v, pointer, "type", {"rectangle", "circle", "polygon"}, Presence::required);
  if (!type) return std::nullopt;
  const std::size_t before = check.problemCount();
  if (*type == "rectangle") {
    check.object(v, pointer, {"type", "min", "max"});
    const auto lo = check.point(v, pointer, "min", Presence::required);
    const auto hi = check.point(v, pointer, "max", Presence::required);
    if (lo && hi && !(lo->array() < hi->array()).all()) {
      check.report(pointer + "/max", "min_below_max",
                   "a rectangle's max " + describePoint(*hi) + " must exceed its min " +
                       describePoint(*lo) + " in both x and y");
    }
  } else if (*type == "circle") {
    check.object(v, pointer, {"type", "center", "radius"});
    check.point(v, pointer, "center", Presence::required);
    check.number(v, pointer, "radius", Presence::required, kPositive);
  } else {
    check.object(v, pointer, {"type", "points"});
    const json* pts = check.member(v, pointer, "points", Presence::required);
    if (pts && !pts->is_array()) {
      check.report(pointer + "/points", "type",
                   "points must be a list of [x, y], got " + describe(*pts));
    } else if (pts) {
      std::vector<Vec2> points;
      for (std::size_t i = 0; i < pts->size(); ++i) {
        if (auto p = check.pointValue((*pts)[i], childPointer(pointer + "/points", i))) {
          points.push_back(*p);
        }
      }
      if (pts->size() < 3) {
        check.report(pointer + "/points", "minItems",
                     "a polygon needs at least 3 points, got " + std::to_string(pts->size()));
      } else if (points.size() == pts->size()) {
        checkPolygon(check, points, pointer + "/points");
      }
    }
  }
  if (check.problemCount() != before) return std::nullopt;
  return shapeFromJson(v);
}

void validateBodies(JsonChecker& check, const json& filled, const SceneFacts& facts) {
  const json* bodies = check.member(filled, "", "bodies", Presence::optional);
  if (!bodies) return;
  if (!bodies->is_array()) {
    check.report("/bodies", "type", "bodies must be a list, got " + describe(*bodies));
    return;
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < bodies->size(); ++i) {
    checkBody(check, (*bodies)[i], childPointer("/bodies", i), facts, names);
  }
}

}  // namespace mitralsph::scene_detail
