// Whole missions against a fake world: a planner, a vehicle and a mesher that reveal semantics as
// exploration goes on, with and without faults.
#include "mission_test_support.hpp"

namespace {

struct FakeSemantic {
  sv::SemanticId id;
  sv::Vec3 centroid;
  std::uint32_t holes;
  int revealed_after_explorations;  // exploration segments flown before it is seen
  double share = 0.0;
  std::uint32_t faces = 80;
  bool visible = false;
};

struct Faults {
  double planner_error = 0.0;     // probability of a failure status
  double planner_silence = 0.0;   // probability of never answering
  double vehicle_reject = 0.0;    // probability of rejecting a path
  double heartbeat_drop = 0.0;    // probability per second of a heartbeat drop
  double drop_duration_max_s = 0.0;
};

struct WorldResult {
  Mode final_mode = Mode::kIdle;
  double end_time_s = 0.0;
  sv::MissionStatus status;
  std::vector<sv::ModeChange> timeline;
  std::vector<std::pair<Behaviour, sv::SemanticId>> requests;
  int outstanding_violations = 0;
  sv::Vec3 robot;
};

class FakeWorld {
 public:
  FakeWorld(sv::Params params, std::vector<FakeSemantic> semantics, int explorations, Faults faults,
            unsigned seed)
      : params_(params), m_(params), semantics_(std::move(semantics)), explorations_left_(explorations),
        faults_(faults), rng_(seed) {}

  static double dist(const sv::Vec3& a, const sv::Vec3& b) {
    return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
  }

  WorldResult run(double max_time_s) {
    const double dt = 0.1;
    for (Service s : {Service::kPlanner, Service::kMapping, Service::kVehicle}) handle(m_.onHeartbeat(t_, s, Liveness::kAlive));
    handle(m_.onRobotPosition(t_, robot_));
    handle(m_.onCommand(t_, Command::kStart));
    while (t_ < max_time_s && m_.mode() != Mode::kDone && m_.mode() != Mode::kAborted) {
      t_ += dt;
      stepVehicle(dt);
      handle(m_.onRobotPosition(t_, robot_));
      if (pending_plan_ && t_ >= pending_plan_->due) answerPlan();
      if (std::fmod(t_ + 1e-9, 1.0) < dt) oncePerSecond();
      handle(m_.tick(t_));
    }
    WorldResult r;
    r.final_mode = m_.mode();
    r.end_time_s = t_;
    r.status = m_.status();
    r.timeline = m_.timeline();
    r.requests = requests_;
    r.outstanding_violations = outstanding_violations_;
    r.robot = robot_;
    return r;
  }

 private:
  struct PendingPlan {
    sv::PlanRequest request;
    double due;
    double sent;
    bool silent;
  };
  struct Flight {
    std::uint64_t id;
    sv::Vec3 target;
    Behaviour behaviour;
    sv::SemanticId semantic;
    bool reject;
  };

  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }

  void handle(const sv::StepResult& r) {
    for (const sv::Action& a : r.actions) {
      switch (a.kind) {
        case Kind::kRequestPlan: {
          // A second request while one is unanswered and not yet timed out breaks the contract.
          const std::optional<double> unanswered =
              pending_plan_ ? std::optional<double>(pending_plan_->sent) : silent_since_;
          if (unanswered && t_ - *unanswered < params_.planner_timeout_s - 1e-9) ++outstanding_violations_;
          silent_since_.reset();
          requests_.emplace_back(a.plan.behaviour, a.plan.semantic);
          pending_plan_ = PendingPlan{a.plan, t_ + 0.5, t_, chance(faults_.planner_silence)};
          break;
        }
        case Kind::kSendPath: {
          auto it = planned_.find(a.path_id);
          ASSERT_NE(it, planned_.end()) << "path of an unknown plan";
          flight_ = it->second;
          flight_->reject = chance(faults_.vehicle_reject);
          break;
        }
        case Kind::kRetraceHome: flight_ = Flight{a.path_id, home_, Behaviour::kReturnHome, 0, chance(faults_.vehicle_reject)}; break;
        case Kind::kHold: flight_.reset(); break;
        case Kind::kMissionDone:
        case Kind::kMissionAborted: flight_.reset(); break;
      }
    }
  }

  sv::Vec3 frontier(int k) const {
    const double a = 0.9 * k;
    return {15.0 * std::cos(a), 10.0 * std::sin(a), 2.0};
  }

  FakeSemantic* semantic(sv::SemanticId id) {
    for (auto& s : semantics_) {
      if (s.id == id) return &s;
    }
    return nullptr;
  }

  void answerPlan() {
    PendingPlan p = *pending_plan_;
    pending_plan_.reset();
    if (p.silent || !planner_up_) {
      silent_since_ = p.sent;  // never answered: the supervisor must wait for its timeout
      return;
    }
    sv::PlanResult r;
    r.request_id = p.request.request_id;
    r.compute_time_s = 0.5;
    if (chance(faults_.planner_error)) {
      const PlanStatus errors[] = {PlanStatus::kNoPath, PlanStatus::kTimedOut, PlanStatus::kMapNotReady,
                                   PlanStatus::kInvalid};
      r.status = errors[std::uniform_int_distribution<int>(0, 3)(rng_)];
      handle(m_.onPlanResult(t_, r));
      return;
    }
    std::optional<sv::Vec3> target;
    switch (p.request.behaviour) {
      case Behaviour::kExploration:
        if (explorations_left_ > 0) target = frontier(explorations_flown_);
        break;
      case Behaviour::kHoleCoverage: {
        FakeSemantic* s = semantic(p.request.semantic);
        if (s && s->holes > 0) target = sv::Vec3{s->centroid.x + 3, s->centroid.y, s->centroid.z};
        break;
      }
      case Behaviour::kInspection: {
        FakeSemantic* s = semantic(p.request.semantic);
        if (s && s->share < 0.98) target = sv::Vec3{s->centroid.x - 3, s->centroid.y, s->centroid.z};
        break;
      }
      case Behaviour::kReturnHome: target = home_; break;
    }
    if (!target) {
      r.status = PlanStatus::kNoGain;
    } else {
      r.status = PlanStatus::kFound;
      r.path_cost_s = dist(robot_, *target) / kSpeed + 1.0;
      planned_[r.request_id] = Flight{r.request_id, *target, p.request.behaviour, p.request.semantic, false};
    }
    handle(m_.onPlanResult(t_, r));
  }

  void stepVehicle(double dt) {
    if (!flight_) return;
    if (flight_->reject) {
      const std::uint64_t id = flight_->id;
      flight_.reset();
      handle(m_.onPathProgress(t_, id, PathProgress::kRejected));
      return;
    }
    const double d = dist(robot_, flight_->target);
    const double step = kSpeed * dt;
    if (d > step) {
      robot_.x += (flight_->target.x - robot_.x) * step / d;
      robot_.y += (flight_->target.y - robot_.y) * step / d;
      robot_.z += (flight_->target.z - robot_.z) * step / d;
      return;
    }
    robot_ = flight_->target;
    const Flight f = *flight_;
    flight_.reset();
    onArrival(f);
    handle(m_.onPathProgress(t_, f.id, PathProgress::kArrived));
  }

  void onArrival(const Flight& f) {
    switch (f.behaviour) {
      case Behaviour::kExploration:
        ++explorations_flown_;
        --explorations_left_;
        for (auto& s : semantics_) {
          if (!s.visible && explorations_flown_ >= s.revealed_after_explorations) {
            s.visible = true;
            s.share = 0.2;
          }
        }
        break;
      case Behaviour::kHoleCoverage:
        if (FakeSemantic* s = semantic(f.semantic); s && s->holes > 0) {
          --s->holes;
          s->faces += 10;
        }
        break;
      case Behaviour::kInspection:
        if (FakeSemantic* s = semantic(f.semantic)) s->share = 0.99;
        break;
      case Behaviour::kReturnHome: break;
    }
    publishSemantics();
  }

  void publishSemantics() {
    for (const auto& s : semantics_) {
      if (s.visible) handle(m_.onSemanticUpdate(t_, {s.id, s.centroid, s.holes, s.share, s.faces}));
    }
  }

  void oncePerSecond() {
    publishSemantics();
    handle(m_.onTimeToHomeEstimate(t_, dist(robot_, home_) * 1.3 / kSpeed));
    // Heartbeat faults: one service at a time drops for a random duration.
    if (drop_until_ && t_ >= *drop_until_) {
      if (dropped_ == Service::kPlanner) planner_up_ = true;
      handle(m_.onHeartbeat(t_, dropped_, Liveness::kAlive));
      drop_until_.reset();
    } else if (!drop_until_ && chance(faults_.heartbeat_drop)) {
      dropped_ = static_cast<Service>(std::uniform_int_distribution<int>(0, 2)(rng_));
      drop_until_ = t_ + std::uniform_real_distribution<double>(0.5, faults_.drop_duration_max_s)(rng_);
      if (dropped_ == Service::kPlanner) planner_up_ = false;
      handle(m_.onHeartbeat(t_, dropped_, Liveness::kLost));
    }
  }

  static constexpr double kSpeed = 2.0;  // [m/s]
  sv::Params params_;
  sv::MissionStateMachine m_;
  std::vector<FakeSemantic> semantics_;
  int explorations_left_;
  int explorations_flown_ = 0;
  Faults faults_;
  std::mt19937 rng_;
  double t_ = 0.0;
  sv::Vec3 home_{0, 0, 1};
  sv::Vec3 robot_{0, 0, 1};
  std::optional<PendingPlan> pending_plan_;
  std::optional<double> silent_since_;
  std::map<std::uint64_t, Flight> planned_;
  std::optional<Flight> flight_;
  std::vector<std::pair<Behaviour, sv::SemanticId>> requests_;
  int outstanding_violations_ = 0;
  bool planner_up_ = true;
  Service dropped_ = Service::kPlanner;
  std::optional<double> drop_until_;
};

std::vector<FakeSemantic> threeSemantics() {
  return {
      {1, {12, 2, 1}, 2, 1},   // near, seen early, two holes
      {2, {-14, 6, 3}, 0, 3},  // no holes: straight to inspection
      {3, {6, -9, 2}, 1, 5},   // seen late, while semantic work has already been done once
  };
}

sv::Params worldParams() {
  sv::Params p;
  p.exploration_time_s = 20.0;
  p.hole_coverage_time_s = 60.0;
  p.mission_time_budget_s = 1850.0;
  return p;
}

TEST(WholeMission, ThreeSemanticsRunToDone) {
  FakeWorld world(worldParams(), threeSemantics(), 8, Faults{}, 1);
  const WorldResult r = world.run(1850.0);
  ASSERT_EQ(r.final_mode, Mode::kDone) << r.status.detail;
  EXPECT_EQ(r.outstanding_violations, 0);
  EXPECT_LT(r.end_time_s, 1850.0);
  EXPECT_NE(r.status.end_reason.find("nothing left"), std::string::npos) << r.status.end_reason;
  EXPECT_LE(FakeWorld::dist(r.robot, {0, 0, 1}), worldParams().home_radius_m + 1e-9);
  ASSERT_EQ(r.status.semantics.size(), 3u);
  for (const auto& s : r.status.semantics) {
    EXPECT_EQ(s.phase, SemanticPhase::kInspected) << s.id << ": " << s.last_reason;
    EXPECT_GT(s.inspection_time_s, 0.0) << s.id;
  }
  EXPECT_GT(r.status.semantics[0].hole_coverage_time_s, 0.0);
  EXPECT_DOUBLE_EQ(r.status.semantics[1].hole_coverage_time_s, 0.0);  // had no holes
  EXPECT_GT(r.status.semantics[2].hole_coverage_time_s, 0.0);

  // Behaviour order: S1 holes, then inspection, later S3's holes after more exploration.
  std::vector<std::pair<Mode, sv::SemanticId>> modes;
  for (const auto& c : r.timeline) modes.emplace_back(c.mode, c.semantic);
  ASSERT_GE(modes.size(), 6u);
  EXPECT_EQ(modes.front(), std::make_pair(Mode::kExploration, sv::SemanticId{0}));
  EXPECT_EQ(modes[1], std::make_pair(Mode::kHoleCoverage, sv::SemanticId{1}));
  EXPECT_EQ(modes[2], std::make_pair(Mode::kInspection, sv::SemanticId{1}));
  EXPECT_EQ(modes[modes.size() - 2].first, Mode::kReturnHome);
  EXPECT_EQ(modes.back().first, Mode::kDone);
  auto first = [&](Mode m, sv::SemanticId id) {
    return std::find(modes.begin(), modes.end(), std::make_pair(m, id)) - modes.begin();
  };
  EXPECT_LT(first(Mode::kInspection, 1), first(Mode::kHoleCoverage, 3));
  EXPECT_LT(first(Mode::kHoleCoverage, 3), first(Mode::kInspection, 3));
  for (const auto& [behaviour, id] : r.requests) {
    if (behaviour == Behaviour::kHoleCoverage) {
      EXPECT_NE(id, 2) << "S2 has no holes";
    }
  }
}

TEST(WholeMission, TightBudgetReturnsHomeInTime) {
  sv::Params p = worldParams();
  p.mission_time_budget_s = 120.0;
  p.return_home_reserve_s = 15.0;
  FakeWorld world(p, threeSemantics(), 50, Faults{}, 2);
  const WorldResult r = world.run(400.0);
  ASSERT_EQ(r.final_mode, Mode::kDone) << r.status.detail;
  EXPECT_NE(r.status.end_reason.find("time budget"), std::string::npos) << r.status.end_reason;
  EXPECT_LE(r.end_time_s, p.mission_time_budget_s);
  EXPECT_EQ(r.outstanding_violations, 0);
}

// Hostile worlds: random planner errors and silences, rejected paths, heartbeat drops (some longer
// than the hold timeout). The mission must always end, within budget, never with two requests out.
TEST(WholeMission, SurvivesRandomFaults) {
  int done = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    Faults f;
    f.planner_error = 0.15;
    f.planner_silence = 0.05;
    f.vehicle_reject = 0.08;
    f.heartbeat_drop = 0.01;
    f.drop_duration_max_s = 14.0;
    FakeWorld world(worldParams(), threeSemantics(), 8, f, seed);
    const WorldResult r = world.run(3000.0);
    EXPECT_TRUE(r.final_mode == Mode::kDone || r.final_mode == Mode::kAborted)
        << "seed " << seed << ": " << r.status.detail;
    EXPECT_LE(r.end_time_s, worldParams().mission_time_budget_s) << "seed " << seed;
    EXPECT_EQ(r.outstanding_violations, 0) << "seed " << seed;
    EXPECT_EQ(r.status.counters.rejected_inputs, r.status.counters.stale_results) << "seed " << seed;
    done += r.final_mode == Mode::kDone;
  }
  EXPECT_GE(done, 30);  // aborts need three rejected fallbacks in a row: rare
}

}  // namespace
