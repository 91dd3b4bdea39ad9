#include "catchsim/sim/surfaces.hpp"

#include "catchsim/robot/types.hpp"

#include <algorithm>
#include <set>
#include <utility>

namespace catchsim {

double SurfaceContact::restitution_at(double approach_speed) const {
  return std::clamp(restitution + restitution_slope * (approach_speed - reference_speed), 0.0, 1.0);
}

void SurfaceContact::validate(const std::string& where) const {
  const double at_rest = restitution - restitution_slope * reference_speed;
  const double at_max = restitution + restitution_slope * (kMaxApproachSpeed - reference_speed);
  if (at_rest <= 1.0 && at_max <= 1.0) return;
  const double from = reference_speed + (1.0 - restitution) / restitution_slope;
  throw InputError(where + ".restitution_slope: " + format_value(restitution_slope) +
                   " per m/s takes the restitution past 1 at approach speeds " +
                   (restitution_slope > 0.0 ? "above " : "below ") + format_value(from) +
                       " m/s: a bounce there would gain energy",
                   where + ".restitution_slope");
}

void SurfaceContact::fields(fields::Archive& a) {
  a.text("material", material);
  a.number("restitution", restitution, fields::closed(0.0, 1.0));
  a.number("reference_speed", reference_speed, fields::above_up_to(0.0, 100.0));
  a.number("restitution_slope", restitution_slope, fields::closed(-1.0, 1.0));
  a.number("friction", friction, fields::closed(0.0, 10.0));
}

SurfaceContact product_rule(double ball_restitution, double ball_friction, double body_restitution,
                            double body_friction) {
  SurfaceContact s;
  s.restitution = ball_restitution * body_restitution;
  s.friction = std::min(ball_friction * body_friction, 10.0);
  return s;
}

void ContactPair::fields(fields::Archive& a) {
  a.text("ball", ball);
  a.text("surface", surface);
  // The pair's own properties sit beside its names; the table gives both materials.
  a.number("restitution", contact.restitution, fields::closed(0.0, 1.0));
  a.number("reference_speed", contact.reference_speed, fields::above_up_to(0.0, 100.0));
  a.number("restitution_slope", contact.restitution_slope, fields::closed(-1.0, 1.0));
  a.number("friction", contact.friction, fields::closed(0.0, 10.0));
  a.text("source", source);
  contact.material = surface;
}

void PairTable::fields(fields::Archive& a) {
  a.text("comment", comment, fields::Need::Optional);
  a.objects("pairs", pairs, 1, 10000);
}

SurfaceContact PairTable::find(const std::string& ball_material, const std::string& surface_material) const {
  for (const ContactPair& p : pairs)
    if (p.ball == ball_material && p.surface == surface_material) return p.contact;
  std::set<std::string> surfaces;
  for (const ContactPair& p : pairs)
    if (p.ball == ball_material) surfaces.insert(p.surface);
  std::string known;
  for (const std::string& s : surfaces) known += (known.empty() ? "" : ", ") + s;
  throw InputError(path + ": no pair for the ball material '" + ball_material + "' on the surface '" +
                   surface_material + "'" +
                   (known.empty() ? " (the table has no pair for that ball at all)" : " (it has: " + known + ")"));
}

PairTable load_pair_table(const std::string& path) {
  PairTable t;
  fields::from_json(fields::read_file(path, "contact pair table", 1u << 20), path, t);
  t.path = path;
  std::set<std::pair<std::string, std::string>> seen;
  for (std::size_t i = 0; i < t.pairs.size(); ++i) {
    const ContactPair& p = t.pairs[i];
    const std::string where = path + ": pairs[" + std::to_string(i) + "]";
    if (p.ball.empty() || p.surface.empty()) throw InputError(where + ": ball and surface must name materials");
    if (!seen.insert({p.ball, p.surface}).second)
      throw InputError(where + ": the pair " + p.ball + " on " + p.surface + " is listed twice");
    p.contact.validate(where);
  }
  return t;
}

}  // namespace catchsim
