// Plans one catch through catchsim's installed package: the robot from the installed assets, a
// ball that reaches the start catch point 0.8 s from now, the paper's discrete search; and reads
// the installed sample recording through catchsim::recordings.
#include <catchsim/planners/planner.hpp>
#include <catchsim/recordings/recording.hpp>
#include <catchsim/robot/kinematics.hpp>
#include <catchsim/robot/robot_model.hpp>

#include <cstdio>

int main() {
  const catchsim::RobotModel model = catchsim::load_robot_model(CATCHSIM_ROBOT);
  const Eigen::Vector3d p_WE = catchsim::forward_kinematics(model, model.q_start).p_WE;
  const Eigen::Vector3d p0 = p_WE + Eigen::Vector3d(2.0, 2.0, 0.3);
  const double T = 0.8;
  Eigen::Vector3d v = (p_WE - p0) / T;
  v.z() += 0.5 * catchsim::kGravity * T;
  catchsim::CatchProblem problem;
  problem.ball = catchsim::BallParabola::ballistic(p0, v);
  problem.q0 = model.q_start;
  const catchsim::PlanResult plan = catchsim::make_planner("ds", model)->plan(problem);
  const catchsim::CatchVerification check = catchsim::verify_catch(model, problem, plan.q_f, plan.t_f);
  // An implicit double-to-int conversion: this builds only while catchsim keeps its -Wconversion
  // and -Werror to itself.
  int microseconds = plan.stats.compute_ms * 1000;
  std::printf("plan: %s, t_f %.3f s, cost %.4f, %d us; verified: %s\n", catchsim::to_string(plan.status), plan.t_f,
              plan.cost, microseconds, check.ok ? "yes" : check.failure.c_str());
  const catchsim::Recording recording = catchsim::read_recording_csv(CATCHSIM_RECORDING, catchsim::RecordingFrame{});
  std::printf("recording: %zu samples\n", recording.samples.size());
  return plan.status == catchsim::PlanStatus::Success && check.ok && !recording.samples.empty() ? 0 : 1;
}
