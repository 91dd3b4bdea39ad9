#pragma once
/// The replay file's JSON messages, each with its field list: what the recorder writes on
/// /catchsim/observation, /catchsim/estimate, /catchsim/plan and /catchsim/outcome (a TrialSummary), and how every
/// reader of a replay (verification, --info, thumbnails, plots) reads it back, strictly. A JSON null
/// stands for an absent optional field (a plan without a solution has no q_f).

#include "catchsim/planners/ball.hpp"
#include "catchsim/replays/replay.hpp"
#include "catchsim/robot/fields.hpp"
#include "catchsim/sim/trial.hpp"

#include <string>
#include <vector>

namespace catchsim {

struct ObservationMessage {
  double t_measured = 0.0, t_available = 0.0;  ///< s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< measured position in the world, m
  void fields(fields::Archive& a);
};

struct EstimateMessage {
  double t = 0.0, t_state = 0.0;  ///< when it was made, and the time its state holds at, s
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  double var_p = 0.0, var_v = 0.0, k_drag = 0.0;
  bool has_fit = false;
  BallParabola fit;  ///< the parabola a planner called at t gets
  void fields(fields::Archive& a);
};

struct PlanMessage {
  double t = 0.0;  ///< the planner was called at t, s
  std::string status;
  JointVector q_f = JointVector::Zero();  ///< when status is "success"
  double t_f = 0.0, cost = 0.0;           ///< likewise
  double compute_ms = 0.0;
  int grid_samples = 0, evaluated_samples = 0, ik_solutions = 0, feasible_samples = 0, evaluations = 0;
  bool accepted = false;
  double t_active = 0.0;
  void fields(fields::Archive& a);
};

/// Every message of one channel, read strictly: InputError naming the file, channel and message.
template <class Message>
std::vector<std::pair<double, Message>> read_messages(const replay::Replay& r, replay::Topic topic) {
  std::vector<std::pair<double, Message>> out;
  const auto& list = r.of(topic);
  for (std::size_t i = 0; i < list.size(); ++i) {
    Message m;
    fields::from_json(list[i].second, r.path + ": " + replay::topic_name(topic) + " message " + std::to_string(i), m);
    out.emplace_back(list[i].first, m);
  }
  return out;
}

/// The recorded outcome (/catchsim/outcome), or nothing when the file (cut short) holds none.
std::optional<TrialSummary> recorded_outcome(const replay::Replay& r);

}  // namespace catchsim
