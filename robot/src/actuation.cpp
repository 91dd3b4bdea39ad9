#include "catchsim/robot/actuation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace catchsim {

void ActuatorParams::fields(fields::Archive& a) {
  a.number("rate_hz", rate_hz, fields::closed(0.0, 1e5));
  a.integer("dead_cycles", dead_cycles, 0, 1000);
  a.number("time_constant", time_constant, fields::closed(0.0, 10.0));
  a.number("acceleration_cap", acceleration_cap, fields::closed(0.0, 1e6));
  a.number("velocity_cap", velocity_cap, fields::closed(0.0, 1e3), fields::Need::Optional);
  a.boolean("ramp_at_joint_limits", ramp_at_joint_limits, fields::Need::Optional);
  a.boolean("synchronised", synchronised, fields::Need::Optional);
  // Recordings made before it had the lag shape the command only.
  if (a.reading_whole()) lag_in_motor = false;
  a.boolean("lag_in_motor", lag_in_motor, fields::Need::Optional);
}

int ActuatorParams::steps_per_cycle(double dt, const std::string& where) const {
  if (rate_hz == 0.0) return 1;
  const double n = 1.0 / (rate_hz * dt);
  if (n < 0.5 || std::abs(n - std::round(n)) > 1e-6 * n)
    throw InputError(where + ".rate_hz: must divide the control rate (" + format_value(1.0 / dt) +
                         " Hz) into whole steps, got " + format_value(rate_hz),
                     where + ".rate_hz");
  return static_cast<int>(std::round(n));
}

void ActuationParams::fields(fields::Archive& a) {
  a.object("arm", arm);
  a.object("base", base);
}

void ActuationParams::validate(double dt) const {
  fields::validate(fields::of(*this), "actuation");
  (void)arm.steps_per_cycle(dt, "actuation.arm");
  (void)base.steps_per_cycle(dt, "actuation.base");
}

Actuation::Actuation(const ActuationParams& params, double dt, const RobotModel& model) : dt_(dt) {
  params.validate(dt);
  auto init = [&](Group& g, const ActuatorParams& p, int first, int count, const char* where) {
    g.p = p;
    g.first = first;
    g.count = count;
    g.cycle_steps = p.steps_per_cycle(dt, where);
    g.alpha = p.time_constant > 0.0 ? 1.0 - std::exp(-dt / p.time_constant) : 1.0;
    g.in_flight.assign(static_cast<std::size_t>(p.dead_cycles) + 1, JointVector::Zero());
    g.held = g.limited = g.out = JointVector::Zero();
    g.cap = g.slope = JointVector::Zero();
    for (int i = first; i < first + count; ++i) {
      const double own = model.limits(i).qdd_max;
      g.cap[i] = p.ramp_at_joint_limits ? (p.acceleration_cap > 0.0 ? std::min(p.acceleration_cap, own) : own)
                                        : p.acceleration_cap;
      g.slope[i] = g.cap[i];
    }
  };
  init(arm_, params.arm, 0, kArmDof, "actuation.arm");
  init(base_, params.base, kArmDof, kDof - kArmDof, "actuation.base");
}

JointVector Actuation::apply(long step, const JointVector& cmd) {
  JointVector to_motors = cmd;
  apply(arm_, step, cmd, to_motors);
  apply(base_, step, cmd, to_motors);
  return to_motors;
}

void Actuation::apply(Group& g, long step, const JointVector& cmd, JointVector& to_motors) const {
  // At each interface cycle the newest command is sampled and the one dead_cycles older takes
  // effect; between cycles the effective command is held.
  if (step % g.cycle_steps == 0) {
    std::rotate(g.in_flight.begin(), g.in_flight.begin() + 1, g.in_flight.end());
    g.in_flight.back() = cmd;
    g.held = g.in_flight.front();
    if (g.p.velocity_cap > 0.0)
      for (int i = g.first; i < g.first + g.count; ++i)
        g.held[i] = std::clamp(g.held[i], -g.p.velocity_cap, g.p.velocity_cap);
    if (g.p.synchronised) {
      // The slowest joint's time to its new command sets everyone's.
      double time = 0.0;
      for (int i = g.first; i < g.first + g.count; ++i)
        if (g.cap[i] > 0.0) time = std::max(time, std::abs(g.held[i] - g.limited[i]) / g.cap[i]);
      for (int i = g.first; i < g.first + g.count; ++i)
        g.slope[i] = time > 0.0 ? std::abs(g.held[i] - g.limited[i]) / time : g.cap[i];
    }
  }
  for (int i = g.first; i < g.first + g.count; ++i) {
    // Assigned outright where a stage is off, so that the ideal actuator passes cmd bit for bit.
    const double target = g.held[i];
    if (g.cap[i] > 0.0) {
      const double max_change = g.slope[i] * dt_;
      g.limited[i] += std::clamp(target - g.limited[i], -max_change, max_change);
    } else {
      g.limited[i] = target;
    }
    if (g.p.time_constant > 0.0)
      g.out[i] += g.alpha * (g.limited[i] - g.out[i]);
    else
      g.out[i] = g.limited[i];
    to_motors[i] = g.p.lag_in_motor ? g.limited[i] : g.out[i];
  }
}

JointVector Actuation::lagged() const {
  JointVector v;
  v.head<kArmDof>() = arm_.out.head<kArmDof>();
  v.tail<kDof - kArmDof>() = base_.out.tail<kDof - kArmDof>();
  return v;
}

JointVector Actuation::motor_time_constants() const {
  JointVector tau;
  for (const Group* g : {&arm_, &base_})
    for (int i = g->first; i < g->first + g->count; ++i) tau[i] = g->p.lag_in_motor ? g->p.time_constant : 0.0;
  return tau;
}

int Actuation::Group::delay(long step) const {
  const long to_next_cycle = (cycle_steps - step % cycle_steps) % cycle_steps;
  return static_cast<int>(to_next_cycle) + p.dead_cycles * cycle_steps;
}

ActuationForecast Actuation::forecast(long step, const JointVector& qd) const {
  ActuationForecast f;
  f.arm_steps = arm_.delay(step);
  f.base_steps = base_.delay(step);
  f.velocity = qd;
  // Commands sampled from now on act only after each group's horizon, so a zero command stands in
  // for them; each group runs ahead on its own, in a scratch copy that keeps its storage.
  JointVector unused;
  for (const auto& [own, steps] : {std::pair{&arm_, f.arm_steps}, std::pair{&base_, f.base_steps}}) {
    ahead_ = *own;
    for (int h = 0; h < steps; ++h) {
      apply(ahead_, step + h, JointVector::Zero(), unused);
      for (int i = own->first; i < own->first + own->count; ++i) {
        f.displacement[i] += ahead_.out[i] * dt_;
        f.velocity[i] = ahead_.out[i];
      }
    }
  }
  return f;
}

}  // namespace catchsim
