#include "rmpc/control/rmpc_controller.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rmpc/control/arm_envelope.h"
#include "rmpc/control/arm_footprint.h"
#include "rmpc/control/bearing_bounds.h"
#include "rmpc/control/object_sector.h"
#include "rmpc/control/phase.h"
#include "rmpc/control/radial_box.h"
#include "rmpc/model/arm_kinematics.h"

namespace rmpc::control {
namespace {

using Joints = model::Joints<double>;

// The closed loop's solver options: the tuned linear solver, and a tolerance that does not chase
// the last digits of the |u| terms. The constraints still hold to Ipopt's constr_viol_tol
// (1e-4 m or rad), three orders below the margins about the objects.
solver::IpoptOptions closed_loop_options() {
  return solver::IpoptOptions::tuned().set("tol", 1e-4);
}

// The receding horizon's warm starts (docs/decisions.md, "The closed loop's warm starts"): from
// the previous plan shifted, at mu_init 1e-5, the barrier parameter a solve at tol 1e-4 ends at
// (tol / 10), so a start at the solution needs no barrier steps. A problem whose constraints or
// initial state moved since is started pushed 1e-2 off its bounds, so that a constraint that
// came or tightened does not stall the interior point method near the old active set; one that
// did not is started at the shifted plan itself.
solver::IpoptOptions moved_warm_start() {
  return solver::IpoptOptions::warm_start(1e-2, 1e-5);
}
solver::IpoptOptions near_warm_start() {
  return solver::IpoptOptions::warm_start(1e-6, 1e-5);
}

// After a turn of the progress reference by more than kFarTurn (rad) since the last solve, the
// whole plan's base rotation moves and the old multipliers mislead: the shifted plan's primal
// alone, with Ipopt's own multipliers, at a barrier parameter between the cold and the warm ones.
solver::IpoptOptions turned_start() {
  return solver::IpoptOptions().set("warm_start_init_point", "no").set("mu_init", 1e-2);
}
constexpr double kFarTurn = 0.5;
// Parameters and states that differ by no more than this are the same (rad or m).
constexpr double kSame = 1e-9;

// Phases in which the task only moves the arm from one place to another: the RMPC carries them
// on (by tracking theta); picking and placing wait for the way to clear.
bool transit(Phase p) {
  return p == Phase::kApproach || p == Phase::kTransfer || p == Phase::kReturn;
}

// How far outside an object's edge the arm may reach and still count as inside it, tucked in
// about the base (m).
constexpr double kTuckedIn = 0.05;

// What the disks may ask of the arm by a stage: what it reaches at this share of its rate
// bounds, and this room (m) beyond, so that the interior point method has an interior to move in
// rather than one pose at full rate.
constexpr double kReachRate = 0.8;
constexpr double kReachRoom = 0.02;

// The share of its gap to the plan a rejoin closes per sample where the rate bounds allow: at 1
// the gap would close in one sample, which a plant lagging its command overshoots into a limit
// cycle about the plan.
constexpr double kRejoinShare = 0.5;

// Poses at which a sample's motion is checked against the objects at the base.
constexpr int kSweepSteps = 10;

// An object's axis `ahead` seconds after its measurement.
Eigen::Vector2d predicted(const ObjectMeasurement& o, double ahead) {
  return o.position + o.velocity * ahead;
}

}  // namespace

RmpcController::RmpcController(const config::ArmConfig& arm, NominalTrajectory trajectory,
                               solver::SolverPackage package, const RmpcSettings& settings)
    : arm_(arm),
      trajectory_(std::move(trajectory)),
      solver_(std::move(package),
              closed_loop_options().set("linear_solver",
                                        std::string(ipopt_name(settings.linear_solver))),
              moved_warm_start()),
      settings_(settings),
      horizon_(solver_.package().horizon()),
      layout_(layout_of(solver_.package())),
      tracker_(arm.delta_v, arm.dt, kGuardCapacity, settings.track_objects) {
  const auto& pkg = solver_.package();
  near_set_ = solver_.add_warm_options(near_warm_start());
  turned_set_ = solver_.add_warm_options(turned_start());
  if (const std::string problem = settings_.problem(); !problem.empty())
    throw std::invalid_argument("RmpcController: " + problem);
  if (settings_.guard) guard_.emplace(*settings_.guard, kGuardCapacity);
  predictions_.reserve(kGuardCapacity * static_cast<std::size_t>(horizon_));
  at_base_.reserve(kGuardCapacity);
  // The budget also bounds Ipopt itself, so an overrun ends at it.
  if (settings_.budget == SolveBudget::kWallClock)
    solver_.set_time_limit(settings_.solve_budget_ms);
  else
    solver_.set_iteration_limit(settings_.solve_budget_iterations);
  const ArmEnvelope envelope = arm_envelope(arm_);
  lift_limit_ = envelope.lift_limit;
  retract_radius_ = envelope.retract_radius;
  // The waiting pose's radii: home's, never inside what the arm can retract into.
  const model::ArmPoints<double> home =
      model::arm_points<double>(arm_.links, trajectory_.waypoints().home);
  wait_in_ = std::max({retract_radius_, home.p2.head<2>().norm(), home.p3.head<2>().norm()});
  wait_out_ = std::max(retract_radius_, home.p4.head<2>().norm());
  // Sized once; assess() fills them every sample.
  for (auto* stage : {&z_req_, &r_in_, &r_out_, &theta_lo_, &theta_hi_})
    stage->assign(static_cast<std::size_t>(horizon_), 0.0);
  params_.assign(static_cast<std::size_t>(pkg.n_p()), 0.0);
  previous_params_.assign(params_.size(), 0.0);
  boxes_.assign(static_cast<std::size_t>(horizon_), RadialBox{});
  plan_x_.assign(static_cast<std::size_t>(horizon_), Joints::Zero());
  plan_u_.assign(static_cast<std::size_t>(horizon_), Joints::Zero());
  plan_ee_.assign(static_cast<std::size_t>(horizon_), model::Vec3<double>::Zero());
  prepare_solver();
}

double& RmpcController::param(const solver::LayoutBlock& b, int k, int i) {
  return params_[static_cast<std::size_t>(b.at(k, i))];
}

void RmpcController::prepare_solver() {
  // The problem without objects, from the trajectory's start: its sparsity pattern is every
  // problem's, so the first takeover's solve needs no first-time setup.
  const Layout& l = layout_;
  const Joints x0 = trajectory_.x(0.0);
  for (int i = 0; i < 4; ++i) param(l.x0, 0, i) = x0[i];
  param(l.theta_ref, 0) = trajectory_.x(horizon_ * arm_.dt)[3];
  for (int k = 0; k < horizon_; ++k) {
    param(l.z_req, k) = arm_.z_min;
    param(l.r_in, k) = param(l.r_out, k) = arm_.reach_tightened();
    param(l.theta_lo, k) = arm_.joint_bounds.theta.lower;
    param(l.theta_hi, k) = arm_.joint_bounds.theta.upper;
  }
  solver_.prepare(params_);
}

RmpcController::Layout RmpcController::layout_of(const solver::SolverPackage& pkg) {
  auto need = [&](char vector, const char* name, int size, bool per_stage) {
    try {
      const solver::LayoutBlock& b = vector == 'w' ? pkg.w_block(name) : pkg.p_block(name);
      if (b.size != size || b.per_stage() != per_stage)
        throw std::invalid_argument(fmt::format("its {} block '{}' has {} value{} {}, not {} {}",
                                                vector, name, b.size, b.size == 1 ? "" : "s",
                                                b.per_stage() ? "per stage" : "once", size,
                                                per_stage ? "per stage" : "once"));
      return b;
    } catch (const std::exception& e) {
      throw std::invalid_argument(
          fmt::format("RmpcController: package '{}' is not a whole-arm-rmpc package: {}",
                      pkg.name(), e.what()));
    }
  };
  return {need('w', "u", 4, true),       need('w', "x", 4, true),
          need('p', "x0", 4, false),     need('p', "theta_ref", 1, false),
          need('p', "z_req", 1, true),   need('p', "R_in", 1, true),
          need('p', "R_out", 1, true),   need('p', "theta_lo", 1, true),
          need('p', "theta_hi", 1, true)};
}

int RmpcController::cycles_done() const {
  const int cycles = trajectory_.cycles();
  return done_ ? cycles : std::min(trajectory_.cycles_completed(s_), cycles - 1);
}

Joints RmpcController::clamp(Joints u, const Joints& x) const {
  // Within the rate bounds, and such that the next state stays within the joint bounds (Ipopt's
  // solutions may overstep a bound by its bound relaxation, about 1e-8).
  const auto lo = arm_.rate_bounds.lower(), hi = arm_.rate_bounds.upper();
  const auto x_lo = arm_.joint_bounds.lower(), x_hi = arm_.joint_bounds.upper();
  for (int i = 0; i < 4; ++i) {
    const double u_lo = std::max(lo[i], std::min(0.0, (x_lo[i] - x[i]) / arm_.dt));
    const double u_hi = std::min(hi[i], std::max(0.0, (x_hi[i] - x[i]) / arm_.dt));
    u[i] = std::clamp(u[i], u_lo, u_hi);
  }
  return u;
}

double RmpcController::reach(const ObjectMeasurement& o, double ahead) const {
  const double a = o.acceleration;
  return a > 0.0 ? o.velocity_bound * ahead + 0.5 * a * ahead * ahead : o.velocity_bound * ahead;
}

double RmpcController::grown(const ObjectMeasurement& o, double ahead) const {
  return o.radius + settings_.link_radius + settings_.margin + reach(o, ahead);
}

bool RmpcController::rejoin_clear(const Measurement& m, double s) const {
  // The rejoin's own law (rejoin_input) rolled out over the horizon from where the arm is:
  // the path converging to the plan, not only the plan, must keep clear of every prediction.
  Joints x = m.x;
  for (int i = 1; i <= horizon_; ++i) {
    x += arm_.dt * rejoin_input(x, s);
    s = std::min(s + settings_.rejoin_speed * arm_.dt, trajectory_.duration());
    const model::ArmPoints<double> pts = model::arm_points<double>(arm_.links, x);
    for (const ObjectMeasurement& o : m.objects) {
      const double ahead = o.age + i * arm_.dt;
      const double top = o.height + arm_.delta_z + settings_.link_radius + settings_.margin;
      if (!links_clear(pts, predicted(o, ahead), grown(o, ahead), top)) return false;
    }
  }
  return true;
}

const RadialBox& RmpcController::reachable(const Joints& x, std::size_t k) {
  if (!boxes_ready_)
    for (std::size_t i = 0; i < boxes_.size(); ++i)
      boxes_[i] = RadialBox::reachable(arm_, x, kReachRate * static_cast<double>(i + 1) * arm_.dt);
  boxes_ready_ = true;
  return boxes_[k];
}

// NOLINTNEXTLINE(readability-function-size): one pass over the objects, each threat in turn
RmpcController::Threat RmpcController::assess(const Measurement& m) {
  Threat t;
  const double r_eff = arm_.reach_tightened();
  std::fill(z_req_.begin(), z_req_.end(), arm_.z_min);
  std::fill(r_in_.begin(), r_in_.end(), r_eff);
  std::fill(r_out_.begin(), r_out_.end(), r_eff);
  std::fill(theta_lo_.begin(), theta_lo_.end(), arm_.joint_bounds.theta.lower);
  std::fill(theta_hi_.begin(), theta_hi_.end(), arm_.joint_bounds.theta.upper);
  const double dt = arm_.dt;
  const model::ArmPoints<double> now = model::arm_points<double>(arm_.links, m.x);
  const Eigen::Vector2d p4_now = now.p4.head<2>();
  // Where the arm is: the radius of L1 and L2 (P2, P3) and of P4, the height of L3 (P3, P4).
  const double in_now = std::max(now.p2.head<2>().norm(), now.p3.head<2>().norm());
  const double out_now = p4_now.norm();
  const double low_now = std::min(now.p3.z(), now.p4.z());
  const double theta_now = m.x[3];
  boxes_ready_ = false;
  d_min_ = std::numeric_limits<double>::infinity();
  predictions_.clear();
  at_base_.clear();
  holder_ = ClockHolder{};
  double deepest = 0.0;  // the holder's d_arm - grow
  for (const ObjectMeasurement& o : m.objects) {
    const double z_over = o.height + arm_.delta_z + settings_.height_margin;
    // Fly over it or retract from it, whichever asks less of the arm from where it is now (the
    // lift to clear its top, or the pull inside its inner edge); flying only where P3 can lift
    // high enough, and never when the arm is inside the edge already (it then passes in front
    // of the object). Decided per object at each sample, for all the stages alike
    // (docs/decisions.md, "Fly over or retract: whichever asks less").
    const double edge_now =
        std::max(retract_radius_, predicted(o, o.age + dt).norm() - grown(o, o.age + dt));
    const double retract_need = std::max(0.0, std::max(in_now, out_now) - edge_now);
    const double fly_need = std::max({0.0, in_now - edge_now, z_over - low_now});
    const bool fly = z_over <= lift_limit_ - settings_.lift_reserve && retract_need > kTuckedIn &&
                     fly_need <= retract_need;
    // The way theta turns out of the object's sector (-1 down, +1 up), when the arm is inside it
    // at the first stage and not ready for it; 0 otherwise.
    int escape = 0, escape_behind = 0;  // the same behind the base
    bool at_base = false;
    for (int i = 1; i <= horizon_; ++i) {
      const double ahead = o.age + i * dt;
      const Eigen::Vector2d p = predicted(o, ahead);
      predictions_.push_back(PredictedDisc{o.id, i, p, reach(o, ahead)});
      d_min_ = std::min(d_min_, (p - p4_now).norm());
      // Its inner edge seen from the base.
      const double grow = grown(o, ahead);
      const double inner = p.norm() - grow;
      if (inner < retract_radius_ && i * dt <= settings_.stop_horizon) t.stop = true;
      if (inner < retract_radius_ && !at_base) {
        at_base = true;
        at_base_.push_back(&o);
      }

      // Algorithm 1's test: does it touch the nominal plan's links, or the arm where it is now
      // (off the plan after the RMPC: over an object, a rejoin must not come down onto it)?
      const double d_arm = std::min(
          footprint_distance(model::arm_points<double>(arm_.links, trajectory_.x(s_ + i * dt)), p)
              .distance,
          footprint_distance(now, p).distance);
      if (d_arm < grow) t.any = true;
      if (d_arm < grow + settings_.watch_distance) t.watch = true;
      if (d_arm - grow < deepest) {
        deepest = d_arm - grow;
        holder_ = ClockHolder{o.id, predicted(o, o.age), grown(o, o.age)};
      }
      if (inner >= r_eff) continue;  // beyond the arm's reach

      // X_r at this stage. What the arm must do to have this object in its vertical plane:
      // retract inside its edge, or (flying over) keep L1 and L2 inside it and lift L3 above it.
      const std::size_t k = static_cast<std::size_t>(i - 1);
      const double edge = std::max(inner, retract_radius_);
      const double moved = settings_.retract_speed * i * dt;  // what it can do by this stage
      const RadialBox& box = reachable(m.x, k);
      const bool ready = fly ? in_now - moved <= edge && low_now + moved >= z_over &&
                                   box.least_inner() + kReachRoom <= edge
                             : std::max(in_now, out_now) - moved <= edge &&
                                   box.holds(edge - kReachRoom, edge - kReachRoom);
      // Until it can be ready, the arm must not turn into the object's sector (where the arm's
      // plane passes within `grow` of its axis): from outside it theta stays on its side, and
      // where the sector grows over the arm's bearing at a later stage theta turns no deeper.
      // With the arm inside the sector at the first stage already (the object in its plane, as
      // when it walks out from the base along the arm), no stage's retraction or lift can be
      // relied on: theta turns away from the side the object is on at that stage, to the
      // sector's edge as far as the base's rate allows, at every stage inside the sector. The
      // same holds behind the base, for the stretch of the plane the links can reach there by
      // this stage at full rates (the disks bound the links' radius on both sides alike, so
      // leaning L1 back towards an object is kept clear only by the bearing); an object whose
      // reach covers the base axis has every bearing in its sector already.
      if (!ready) {
        const model::Interval& rate = arm_.rate_bounds.theta;
        const model::Interval& bearing = arm_.joint_bounds.theta;
        const auto keep_out = [&](const ObjectSector& sector, int& side) {
          if (sector.empty()) return;
          const double ahead_angle = sector.ahead(theta_now);
          const double half = sector.half;
          const bool inside = std::abs(ahead_angle) < half;
          if (i == 1 && inside) side = ahead_angle >= 0.0 ? -1 : 1;
          if (inside && side < 0)
            theta_hi_[k] = std::min(
                theta_hi_[k], std::max(bearing.lower, theta_now + std::max(ahead_angle - half,
                                                                           rate.lower * i * dt)));
          else if (inside && side > 0)
            theta_lo_[k] = std::max(
                theta_lo_[k], std::min(bearing.upper, theta_now + std::min(ahead_angle + half,
                                                                           rate.upper * i * dt)));
          else if (ahead_angle >= 0.0)
            theta_hi_[k] = std::min(theta_hi_[k], theta_now + std::max(0.0, ahead_angle - half));
          else
            theta_lo_[k] = std::max(theta_lo_[k], theta_now + std::min(0.0, ahead_angle + half));
        };
        keep_out(ObjectSector::of(p, grow), escape);
        if (grow < p.norm())
          keep_out(
              ObjectSector::of(-p, grow, RadialBox::reachable(arm_, m.x, i * dt).farthest_behind()),
              escape_behind);
      }

      // Where the plan puts the arm's plane over it (either side of the base, within reach),
      // the disks and floors hold; no more retraction is asked for than the arm can make.
      const double theta = have_plan_ ? plan_x_[std::min(k + static_cast<std::size_t>(plan_age_),
                                                         static_cast<std::size_t>(horizon_ - 1))][3]
                                      : trajectory_.x(s_ + i * dt)[3];
      const Eigen::Vector2d reach = arm_.r_arm * Eigen::Vector2d(std::cos(theta), std::sin(theta));
      if (segment_distance(p, -reach, reach).distance >= grow) continue;
      r_in_[k] = std::min(r_in_[k], std::max(edge, in_now - moved));
      if (fly)
        z_req_[k] = std::max(z_req_[k], z_over);
      else
        r_out_[k] = std::min(r_out_[k], std::max(edge, out_now - moved));
    }
    // The next sample's test reaches one stage further: there, a takeover is on its way.
    if (settings_.background_solves && !t.watch) {
      const double ahead = o.age + (horizon_ + 1) * dt;
      const Eigen::Vector2d p = predicted(o, ahead);
      const model::ArmPoints<double> plan =
          model::arm_points<double>(arm_.links, trajectory_.x(s_ + (horizon_ + 1) * dt));
      if (footprint_distance(plan, p).distance < grown(o, ahead) + settings_.watch_distance)
        t.watch = true;
    }
  }
  // A station blocked (at the last sample): the disks shrink towards home's radii as fast as the
  // arm retracts (and rmpc_command turns it to home's bearing if the object is on the station);
  // every object's constraints stay.
  if (watch_.blocked())
    for (std::size_t k = 0; k < static_cast<std::size_t>(horizon_); ++k) {
      const double moved = settings_.retract_speed * static_cast<double>(k + 1) * dt;
      r_in_[k] = std::min(r_in_[k], std::max(wait_in_, in_now - moved));
      r_out_[k] = std::min(r_out_[k], std::max(wait_out_, out_now - moved));
    }
  // No disk asks for less than the arm can reach by its stage (with room for the interior point
  // method to move in); where that is more than an object's edge, the arm is not ready for it
  // above, and its bearing keeps out of the object's sector (docs/decisions.md, "No stage asks
  // for more than the arm can reach").
  if (boxes_ready_ || watch_.blocked())
    for (std::size_t k = 0; k < static_cast<std::size_t>(horizon_); ++k) {
      const RadialBox& box = reachable(m.x, k);
      r_in_[k] = std::max(r_in_[k], box.least_inner() + kReachRoom);
      r_out_[k] = std::max(r_out_[k], box.least_outer(r_in_[k] - 0.5 * kReachRoom) + kReachRoom);
    }
  // Nor do the objects' bearing bounds together leave a stage no bearing the base can reach.
  BearingBounds{arm_.rate_bounds.theta, arm_.joint_bounds.theta, dt}.make_reachable(
      theta_lo_, theta_hi_, theta_now);
  return t;
}

Joints RmpcController::nominal_input(const Joints& x, double s, double factor) const {
  return clamp(factor * trajectory_.u(s) + settings_.tracking_gain * (trajectory_.x(s) - x), x);
}

Joints RmpcController::rejoin_input(const Joints& x, double s) const {
  // Along the plan to where it is at the next sample, and half the gap to it closed per sample,
  // as far as the rate bounds reach: far off, each joint closes its gap at its rate bound; near
  // the plan the gap halves per sample (a tracking gain's tail shrinks by a smaller factor, which
  // the end of the task waits out at the final state).
  const double next = std::min(s + settings_.rejoin_speed * arm_.dt, trajectory_.duration());
  const Joints along = (trajectory_.x(next) - trajectory_.x(s)) / arm_.dt;
  return clamp(along + kRejoinShare / arm_.dt * (trajectory_.x(s) - x), x);
}

Command RmpcController::nominal_command(const Joints& x, double factor) {
  Command cmd;
  cmd.u = nominal_input(x, s_, factor);
  s_ = std::min(s_ + factor * arm_.dt, trajectory_.duration());
  return cmd;
}

void RmpcController::set_parameters(const Measurement& m) {
  const Layout& l = layout_;
  for (int i = 0; i < 4; ++i) param(l.x0, 0, i) = m.x[i];
  // Progress, the base rotation ahead; blocked by an object on the station, home's bearing.
  const std::optional<Blockage>& blocked = watch_.blocked();
  param(l.theta_ref, 0) = blocked && blocked->on_station
                              ? trajectory_.waypoints().home[3]
                              : trajectory_.x(s_ + horizon_ * arm_.dt)[3];
  for (int k = 0; k < horizon_; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    param(l.z_req, k) = z_req_[uk];
    param(l.r_in, k) = r_in_[uk];
    param(l.r_out, k) = r_out_[uk];
    param(l.theta_lo, k) = theta_lo_[uk];
    param(l.theta_hi, k) = theta_hi_[uk];
  }
}

bool RmpcController::over_budget(const solver::SolveSummary& s) const {
  return settings_.budget == SolveBudget::kWallClock
             ? s.out_of_time || s.wall_ms > settings_.solve_budget_ms
             : s.out_of_iterations || s.iterations > settings_.solve_budget_iterations;
}

void RmpcController::solve_in_background(const Measurement& m, Command& cmd) {
  // The problem the next sample's takeover would pose, as far as this sample knows it: from where
  // this sample's command takes the arm, each stage's constraints those assess() found for one
  // sample later (the last repeated). A takeover then starts from its solution unshifted. A good
  // solution becomes the next solve's warm start, and nothing else: not the plan a fallback or
  // assess() reads (have_plan_, plan_x_), not the command, not the injected faults' count.
  set_parameters(m);
  const Layout& l = layout_;
  for (int i = 0; i < 4; ++i) param(l.x0, 0, i) = m.x[i] + arm_.dt * cmd.u[i];
  for (const solver::LayoutBlock* b : {&l.z_req, &l.r_in, &l.r_out, &l.theta_lo, &l.theta_hi})
    for (int k = 0; k + 1 < horizon_; ++k) param(*b, k) = param(*b, k + 1);
  const solver::SolveSummary s = solve(false, 1);
  cmd.background = {true, s.wall_ms, s.cpu_ms, s.iterations};
  if (!s.success || over_budget(s)) return;
  previous_ = solver_.solution();
  previous_params_ = params_;
  since_solve_ = 0;
  ahead_ = 1;
}

Command RmpcController::rmpc_command(const Measurement& m) {
  Command cmd;
  cmd.mode = Mode::kRmpc;
  const int n = horizon_;
  const Layout& l = layout_;
  set_parameters(m);
  ++solves_;
  const auto every = [&](int k) { return k > 0 && solves_ % k == 0; };
  const bool injected_failure = every(settings_.inject_failure_every);
  const bool injected_slow = !injected_failure && every(settings_.inject_slow_every);
  const solver::SolveSummary s = solve(injected_failure, 0);
  cmd.solved = !injected_failure;
  cmd.solve_ms = s.wall_ms;
  cmd.solve_cpu_ms = s.cpu_ms;
  cmd.iterations = s.iterations;
  const bool over = injected_slow || over_budget(s);
  if (s.success && !over) {
    previous_ = solver_.solution();
    previous_params_ = params_;
    ahead_ = 0;
    const auto& w = previous_.w;
    auto joints = [&](const solver::LayoutBlock& b, int k) {
      return Joints(
          w[static_cast<std::size_t>(b.at(k, 0))], w[static_cast<std::size_t>(b.at(k, 1))],
          w[static_cast<std::size_t>(b.at(k, 2))], w[static_cast<std::size_t>(b.at(k, 3))]);
    };
    for (int k = 0; k < n; ++k) {
      plan_u_[static_cast<std::size_t>(k)] = joints(l.u, k);
      plan_x_[static_cast<std::size_t>(k)] = joints(l.x, k);
    }
    have_plan_ = true;
    plan_age_ = 0;
    since_solve_ = 0;
    cmd.u = clamp(plan_u_[0], m.x);
    for (int k = 0; k < n; ++k)
      plan_ee_[static_cast<std::size_t>(k)] =
          model::end_effector<double>(arm_.links, plan_x_[static_cast<std::size_t>(k)]);
    cmd.plan = plan_ee_;
  } else {
    // The safe action: the previous plan's next input while it lasts, else a stop.
    cmd.fallback = true;
    cmd.cause = injected_failure                              ? FallbackCause::kInjected
                : injected_slow                               ? FallbackCause::kInjectedSlow
                : !over                                       ? FallbackCause::kSolveFailed
                : settings_.budget == SolveBudget::kWallClock ? FallbackCause::kOverTime
                                                              : FallbackCause::kOverIterations;
    ++fallbacks_;
    if (have_plan_ && plan_age_ + 1 < n) {
      ++plan_age_;
      cmd.u = clamp(plan_u_[static_cast<std::size_t>(plan_age_)], m.x);
    } else {
      cmd.u = Joints::Zero();
      have_plan_ = false;
    }
  }
  // The phase clock: on through the transit phases; through descending and lifting as far as
  // the arm has got along the plan (never past a pick or a place, which the nominal mode does).
  if (transit(trajectory_.phase(s_)))
    s_ = std::min(s_ + arm_.dt, trajectory_.duration());
  else
    s_ = std::max(s_, rejoin_point(m.x));
  return cmd;
}

RmpcController::Start RmpcController::start_for(int shift) const {
  // Warm-started from the last solution while it is recent: also across a short rejoin, so that
  // coming back into the RMPC does not cost a cold solve.
  if (since_solve_ < 1 || shift < 0 || shift > settings_.warm_start_age || shift >= horizon_)
    return Start::kCold;
  const Layout& l = layout_;
  const auto& was = previous_params_;
  auto at = [](const std::vector<double>& v, int i) { return v[static_cast<std::size_t>(i)]; };
  if (std::abs(at(params_, l.theta_ref.at(0)) - at(was, l.theta_ref.at(0))) > kFarTurn)
    return Start::kTurned;
  // The shifted plan starts at x_shift (x0 itself unshifted); stage k's constraints were stage
  // k + shift's, and the stages past the old horizon repeat its last.
  for (int i = 0; i < 4; ++i)
    if (std::abs(at(params_, l.x0.at(0, i)) -
                 (shift == 0 ? at(was, l.x0.at(0, i)) : at(previous_.w, l.x.at(shift - 1, i)))) >
        kSame)
      return Start::kMoved;
  for (const solver::LayoutBlock* b : {&l.z_req, &l.r_in, &l.r_out, &l.theta_lo, &l.theta_hi})
    for (int k = 0; k < horizon_; ++k)
      if (std::abs(at(params_, b->at(k)) - at(was, b->at(std::min(k + shift, horizon_ - 1)))) >
          kSame)
        return Start::kMoved;
  return Start::kNear;
}

solver::SolveSummary RmpcController::solve(bool injected_failure, int lead) {
  if (injected_failure) return {};
  // The stages between the last solution's problem and this one: the samples since, less the
  // one that problem was posed ahead of its own sample, plus the one this is posed ahead.
  const int shift = since_solve_ - ahead_ + lead;
  const Start start = start_for(shift);
  if (start == Start::kCold) return solver_.solve(params_);
  if (shift == 0) {
    warm_start_ = previous_;
  } else {
    // The stages past the old horizon hold still (u = 0), so their dynamics hold too.
    solver::NlpSolver::shift(previous_, solver_.package(), warm_start_, shift);
    for (int k = horizon_ - shift; k < horizon_; ++k)
      for (int i = 0; i < 4; ++i) warm_start_.w[static_cast<std::size_t>(layout_.u.at(k, i))] = 0.0;
  }
  const int set = start == Start::kNear    ? near_set_
                  : start == Start::kMoved ? moved_set_
                                           : turned_set_;
  return solver_.solve(params_, warm_start_, set);
}

double RmpcController::window_end() const {
  // A window ahead of the phase clock, but never past a pick or a place: a rejoin must not skip
  // the task's work.
  double end = std::min(s_ + settings_.rejoin_window, trajectory_.duration());
  for (double t = s_; t < end; t += arm_.dt)
    if (const Phase p = trajectory_.phase(t); p == Phase::kPick || p == Phase::kPlace) {
      end = t;
      break;
    }
  return end;
}

double RmpcController::rejoin_point(const Joints& x) const {
  // The nearest point from where the RMPC took over to the window's end.
  return trajectory_.nearest_ahead(x, s_switch_, window_end() - s_switch_);
}

double RmpcController::rejoin_target(const Joints& x) const {
  // The latest phase time of the window, up to where its transit ends (the task's vertical
  // moves at the stations are not cut short), from which the rejoin law, rolled out from x, is
  // back on the plan within the horizon and by that end: the task then ends soonest, its clock
  // running on through the rejoin. The nearest point (rejoin_point) where it is later.
  double end = window_end();
  for (double t = s_; t < end; t += arm_.dt)
    if (!transit(trajectory_.phase(t))) {
      end = t;
      break;
    }
  const double nearest = rejoin_point(x);
  const double f = settings_.rejoin_speed;
  const int first = static_cast<int>(std::ceil((std::max(s_switch_, nearest) - kSame) / arm_.dt));
  for (int k = static_cast<int>(std::floor((end + kSame) / arm_.dt)); k >= first; --k) {
    const double target = std::max(k * arm_.dt, nearest);
    double s = target;
    Joints at = x;
    for (int i = 0; i <= horizon_ && s <= end + kSame; ++i) {
      if ((trajectory_.x(s) - at).lpNorm<Eigen::Infinity>() <= settings_.rejoin_tolerance)
        return target;
      at += arm_.dt * rejoin_input(at, s);
      s = std::min(s + f * arm_.dt, trajectory_.duration());
    }
  }
  return nearest;
}

Command RmpcController::step(const Measurement& m) {
  Command cmd = sample(m);
  if (!done_) cmd.blocked = watch_.update(trajectory_, m.t, s_, holder_);
  return cmd;
}

Command RmpcController::sample(const Measurement& m) {
  if (done_ ||
      (s_ >= trajectory_.duration() &&
       (m.x - trajectory_.final_state()).lpNorm<Eigen::Infinity>() <= settings_.done_tolerance)) {
    done_ = true;
    return Command{};
  }
  Command cmd;
  const Measurement& checked = guard_ ? guard_->filter(m) : m;
  if (const StopCause cause = guard_ ? guard_->stop() : StopCause::kNone;
      cause != StopCause::kNone) {
    predictions_.clear();
    holder_ = ClockHolder{};
    if (since_solve_ >= 0) ++since_solve_;
    cmd = stop(cause);
  } else {
    cmd = decide(tracker_.update(checked));
  }
  if (guard_) cmd.guard_events = guard_->events();
  cmd.predictions = predictions_;
  return cmd;
}

Command RmpcController::stop(StopCause cause) {
  // Stopping off the nominal plan leaves it here: the rejoin searches from this phase on, not
  // from an earlier takeover, where the periodic plan passes the same pose a cycle before.
  if (state_ == State::kNominal) s_switch_ = s_;
  state_ = State::kStopped;
  stop_cause_ = cause;
  have_plan_ = false;
  Command cmd;
  cmd.mode = Mode::kStopped;
  cmd.stop_cause = cause;
  return cmd;
}

bool RmpcController::sweep_clear(const Joints& x, const Joints& u) const {
  // Over [t, t + dt] the ideal arm moves x + tau u, and stands still from t + dt once the next
  // sample stops it. Checked at kSweepSteps poses, each against the object's reach at the end of
  // its slice: between two poses a point of the footprint moves at most v_arm h (its radius
  // times |u_theta| plus the links' lengths times their rates bound its speed, horizontally and
  // vertically), and the prediction's axis |v| h.
  const model::LinkLengths& l = arm_.links;
  const double v_arm = (l.l1 + l.l2 + l.l3) * std::abs(u[3]) + l.l1 * std::abs(u[0]) +
                       l.l2 * std::abs(u[1]) + l.l3 * std::abs(u[2]);
  const double h = arm_.dt / kSweepSteps;
  for (int j = 0; j < kSweepSteps; ++j) {
    const model::ArmPoints<double> pts =
        model::arm_points<double>(arm_.links, Joints(x + j * h * u));
    for (const ObjectMeasurement* o : at_base_) {
      const double ahead = o->age + j * h;
      const double pad = (v_arm + o->velocity.norm()) * h;
      const double top = o->height + arm_.delta_z + settings_.link_radius + settings_.margin + pad;
      if (!links_clear(pts, predicted(*o, ahead), grown(*o, ahead + h) + pad, top)) return false;
    }
  }
  return true;
}

Command RmpcController::decide(const Measurement& m) {
  if (since_solve_ >= 0) ++since_solve_;
  const Threat threat = assess(m);
  if (threat.stop) return stop(StopCause::kObjectAtBase);
  const State state = state_;
  const double s = s_;
  Command cmd = command(m, threat);
  if (cmd.u.isZero() || sweep_clear(m.x, cmd.u)) {
    if (settings_.background_solves && threat.watch &&
        (cmd.mode == Mode::kNominal || cmd.mode == Mode::kRejoin))
      solve_in_background(m, cmd);
    return cmd;
  }
  // The protective stop: this command could bring the arm into reach of an object it cannot
  // retract from before the next sample could stop it. The arm stands; the phase clock and the
  // state stay where they were (a solve that ran, or failed, is reported; its plan is not used).
  state_ = state;
  s_ = s;
  Command halt = stop(StopCause::kObjectAtBase);
  halt.fallback = cmd.fallback;
  halt.cause = cmd.cause;
  halt.solved = cmd.solved;
  halt.solve_ms = cmd.solve_ms;
  halt.solve_cpu_ms = cmd.solve_cpu_ms;
  halt.iterations = cmd.iterations;
  halt.plan = cmd.plan;
  return halt;
}

Command RmpcController::command(const Measurement& m, const Threat& threat) {
  if (threat.any) {
    if (state_ != State::kRmpc) {
      if (state_ != State::kRejoin) s_switch_ = s_;
      state_ = State::kRmpc;
      have_plan_ = false;
    }
    clear_count_ = 0;
    return rmpc_command(m);
  }
  switch (state_) {
    case State::kRmpc:
    case State::kStopped:
      // Stay put on the last plan until the way has been clear for a while.
      if (++clear_count_ < settings_.clear_samples && state_ == State::kRmpc)
        return rmpc_command(m);
      // Rejoin once the way back to the plan is clear too; until then stay on the RMPC's plan,
      // or stopped.
      if (const double s = rejoin_target(m.x); rejoin_clear(m, s)) {
        s_ = s;
      } else if (const double nearest = rejoin_point(m.x); rejoin_clear(m, nearest)) {
        s_ = nearest;
      } else if (state_ == State::kRmpc) {
        return rmpc_command(m);
      } else {
        Command cmd;
        cmd.mode = Mode::kStopped;
        cmd.stop_cause = stop_cause_;
        return cmd;
      }
      state_ = State::kRejoin;
      have_plan_ = false;
      [[fallthrough]];
    case State::kRejoin: {
      if (!rejoin_clear(m, s_)) {
        state_ = State::kRmpc;
        have_plan_ = false;
        clear_count_ = 0;
        return rmpc_command(m);
      }
      // Back on the plan: the nominal mode from here, but at the task's end the rejoin closes
      // its gap to the final state itself (done_tolerance, finer than rejoin_tolerance).
      if (s_ < trajectory_.duration() &&
          (trajectory_.x(s_) - m.x).lpNorm<Eigen::Infinity>() <= settings_.rejoin_tolerance) {
        state_ = State::kNominal;
        return nominal_command(m.x, 1.0);
      }
      Command cmd;
      cmd.mode = Mode::kRejoin;
      cmd.u = rejoin_input(m.x, s_);
      s_ = std::min(s_ + settings_.rejoin_speed * arm_.dt, trajectory_.duration());
      return cmd;
    }
    case State::kNominal:
      break;
  }
  return nominal_command(m.x, 1.0);
}

}  // namespace rmpc::control
