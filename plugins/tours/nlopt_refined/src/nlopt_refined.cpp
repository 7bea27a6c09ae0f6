// `nlopt_refined`: solves with a base tour solver, then, when the problem
// carries a ViewRefinement, keeps the base's order and moves the visited
// configurations to shorten the tour.
//
// Refinement is block coordinate descent: sweeps along the tour, and at each
// movable node a 3D minimisation, over its body position, of the two legs it
// touches with its neighbours held where they are. The tour cost is a sum of
// legs, so this is the exact change of the whole tour's cost, and accepting
// only improvements makes the cost fall monotonically. A block of three
// variables costs two `travel` calls and one `place` per evaluation, where a
// joint search over all 3n positions would pay n legs per evaluation and need
// far more evaluations to converge.
//
// Each 3D search is NLopt's LN_SBPLX (Rowan's Subplex, Nelder-Mead on
// subspaces) inside the trust box of max_move_m around the node's original
// position. The constraints (`place`) are a black-box yes/no: range,
// incidence, line of sight, free space. Infeasible points and blocked legs
// simply evaluate to +infinity, which Subplex, being derivative-free and
// built for discontinuous objectives, tolerates; COBYLA would need the
// constraints as smooth functions, and BOBYQA's quadratic models break on
// such jumps. The best point each search evaluated is taken (it came from
// `place`, so it meets the node's constraints, and its legs are finite), and
// only when it beats the current legs; otherwise the node stays where it is.
#include <nlopt.h>

#include <algorithm>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "surfscout/sdk/interfaces/tour_solver.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "surfscout/sdk/tour.hpp"

namespace surfscout {
namespace {

struct RefineOptions {
  double max_move_m = 0;
  double initial_step_m = 0;
  double xtol_m = 0;
  long long max_evaluations = 0;  // per node and sweep
  long long max_sweeps = 0;
  double min_sweep_gain = 0;  // relative
};

/// The refinement of one tour: its configurations, leg costs and the 3D
/// searches. Leg k joins tour positions k and k + 1 (the last one wraps round
/// when the tour is closed).
class Refiner {
 public:
  Refiner(const TourProblem& problem, const std::vector<int>& order, const RefineOptions& options,
          TourBudget& budget)
      : problem_(problem),
        refinement_(*problem.refinement),
        order_(order),
        options_(options),
        budget_(budget),
        size_(static_cast<int>(order.size())) {
    for (int node : order_) q_.push_back(refinement_.configurations[node]);
    moved_.assign(size_, false);
    const int legs = problem.closed ? (size_ >= 2 ? size_ : 0) : std::max(0, size_ - 1);
    for (int k = 0; k < legs; ++k) {
      leg_.push_back(problem.cost(order_[k], order_[(k + 1) % size_]));
    }
  }

  double cost() const {
    double total = 0;
    for (double c : leg_) total += c;
    return total;
  }
  const std::vector<Pose4>& configurations() const { return q_; }
  int numMoved() const { return static_cast<int>(std::count(moved_.begin(), moved_.end(), true)); }
  long long evaluations() const { return evaluations_; }

  /// One pass over the movable positions; false when the budget ran out.
  bool sweep() {
    for (int k = 0; k < size_; ++k) {
      if (budget_.expired()) return false;
      const int node = order_[k];
      if (node == problem_.start || node == problem_.end) continue;
      if (prevLeg(k) < 0 && nextLeg(k) < 0) continue;
      improve(k);
    }
    return !budget_.hasExpired();
  }

 private:
  int prevLeg(int k) const {
    if (k > 0) return k - 1;
    return problem_.closed && size_ >= 2 ? size_ - 1 : -1;
  }
  int nextLeg(int k) const { return k < static_cast<int>(leg_.size()) ? k : -1; }

  double travel(const Pose4& a, const Pose4& b) const {
    const double c = refinement_.travel(a, b);
    return c >= 0 ? c : kInf;  // NaN and negative costs are unusable legs
  }

  /// The legs of position k with configuration q there, neighbours as they are.
  double legsWith(int k, const Pose4& q) const {
    double total = 0;
    if (prevLeg(k) >= 0) total += travel(q_[(k + size_ - 1) % size_], q);
    if (nextLeg(k) >= 0) total += travel(q, q_[(k + 1) % size_]);
    return total;
  }

  struct Search {
    Refiner* self;
    int k;
    nlopt_opt opt;
    double best = kInf;
    std::optional<Pose4> best_q;
  };

  static double objective(unsigned, const double* x, double*, void* data) {
    auto& s = *static_cast<Search*>(data);
    Refiner& r = *s.self;
    if (r.budget_.expired()) {
      nlopt_force_stop(s.opt);
      return kInf;
    }
    ++r.evaluations_;
    const std::optional<Pose4> q = r.refinement_.place(r.order_[s.k], Vec3(x[0], x[1], x[2]));
    if (!q) return kInf;
    const double value = r.legsWith(s.k, *q);
    if (value < s.best) {
      s.best = value;
      s.best_q = q;
    }
    return value;
  }

  void improve(int k) {
    const int node = order_[k];
    const Vec3& origin = refinement_.configurations[node].p_W;
    double lower[3];
    double upper[3];
    double x[3];
    for (int i = 0; i < 3; ++i) {
      lower[i] = origin[i] - options_.max_move_m;
      upper[i] = origin[i] + options_.max_move_m;
      x[i] = std::clamp(q_[k].p_W[i], lower[i], upper[i]);
    }
    const std::unique_ptr<nlopt_opt_s, decltype(&nlopt_destroy)> opt(
        nlopt_create(NLOPT_LN_SBPLX, 3), &nlopt_destroy);
    Search search{this, k, opt.get(), kInf, std::nullopt};
    nlopt_set_min_objective(opt.get(), &Refiner::objective, &search);
    nlopt_set_lower_bounds(opt.get(), lower);
    nlopt_set_upper_bounds(opt.get(), upper);
    nlopt_set_initial_step1(opt.get(), options_.initial_step_m);
    nlopt_set_xtol_abs1(opt.get(), options_.xtol_m);
    nlopt_set_maxeval(opt.get(), static_cast<int>(options_.max_evaluations));
    double value = kInf;
    // The outcome code is not needed: every stop (converged, evaluation limit,
    // forced at the deadline, round-off) leaves the best point in `search`.
    nlopt_optimize(opt.get(), x, &value);

    const int prev = prevLeg(k);
    const int next = nextLeg(k);
    const double current = (prev >= 0 ? leg_[prev] : 0.0) + (next >= 0 ? leg_[next] : 0.0);
    if (!search.best_q || !(search.best < current - improvementTolerance(cost()))) return;
    q_[k] = *search.best_q;
    moved_[k] = true;
    if (prev >= 0) leg_[prev] = travel(q_[(k + size_ - 1) % size_], q_[k]);
    if (next >= 0) leg_[next] = travel(q_[k], q_[(k + 1) % size_]);
  }

  const TourProblem& problem_;
  const ViewRefinement& refinement_;
  const std::vector<int>& order_;
  const RefineOptions& options_;
  TourBudget& budget_;
  int size_;
  std::vector<Pose4> q_;     // per tour position
  std::vector<bool> moved_;  // per tour position
  std::vector<double> leg_;
  long long evaluations_ = 0;
};

std::optional<std::string> checkRefinement(const TourProblem& problem) {
  const ViewRefinement& r = *problem.refinement;
  if (static_cast<int>(r.configurations.size()) != problem.num_nodes) {
    return "refinement.configurations has " + std::to_string(r.configurations.size()) +
           " entries for " + std::to_string(problem.num_nodes) + " nodes: one per node";
  }
  if (!r.place || !r.travel) return std::string("refinement needs both place and travel");
  return std::nullopt;
}

class NloptRefinedSolver final : public TourSolver {
 public:
  NloptRefinedSolver(const ParamSet& params, const Registry& registry)
      : lifecycle_("nlopt_refined"),
        base_(registry.create<TourSolver>(params.getPlugin("base"))),
        options_{params.getDouble("max_move_m"), params.getDouble("initial_step_m"),
                 params.getDouble("xtol_m"),     params.getInt("max_evaluations"),
                 params.getInt("max_sweeps"),    params.getDouble("min_sweep_gain")},
        base_name_(params.getPlugin("base").type) {}

  void setup(const Rng& rng) override {
    lifecycle_.requireNotSetUp("setup");
    base_->setup(rng);
    lifecycle_.markSetUp();
  }

  TourResult solve(const TourProblem& problem, double budget_s) override {
    lifecycle_.requireSetUp("solve");
    TourBudget budget(budget_s);
    if (problem.refinement) {
      if (auto error = checkRefinement(problem)) {
        TourResult invalid;
        invalid.status = TourStatus::kInvalid;
        invalid.message = *error;
        return invalid;
      }
    }
    TourResult result = base_->solve(problem, budget_s);
    const std::string base_message =
        base_name_ + (result.message.empty() ? "" : ": " + result.message);
    if (result.status == TourStatus::kInvalid) {
      result.message = base_message;
      return result;
    }
    if (!problem.refinement) {
      result.message = base_message + "; no refinement data, base tour unchanged";
      return result;
    }
    // The base may ignore the refinement: start from its plain tour either way.
    result.refined.clear();
    result.cost = tourCost(problem, result.order);

    Refiner refiner(problem, result.order, options_, budget);
    const double before = refiner.cost();
    long long sweeps = 0;
    bool finished = false;
    while (sweeps < options_.max_sweeps && !budget.expired()) {
      const double start = refiner.cost();
      const bool completed = refiner.sweep();
      ++sweeps;
      if (!completed) break;
      if (start - refiner.cost() <= options_.min_sweep_gain * start) {
        finished = true;
        break;
      }
    }
    finished = finished || (sweeps == options_.max_sweeps && !budget.hasExpired());
    result.refined = refiner.configurations();
    result.cost = refiner.cost();
    if (!finished || result.status == TourStatus::kTimeout) {
      result.status = TourStatus::kTimeout;
    } else if (refiner.numMoved() > 0) {
      result.status = TourStatus::kSolved;
    }
    std::ostringstream message;
    message << base_message << "; moved " << refiner.numMoved() << " of " << result.order.size()
            << " configurations in " << sweeps << " sweeps (" << refiner.evaluations()
            << " evaluations): cost " << before << " -> " << result.cost;
    if (before > 0) {
      message << " (" << std::fixed << std::setprecision(1)
              << 100.0 * (before - result.cost) / before << "% shorter)";
    }
    if (!finished) message << "; wall-clock budget of " << budget_s << " s ran out";
    result.message = message.str();
    return result;
  }

 private:
  Lifecycle lifecycle_;
  std::unique_ptr<TourSolver> base_;
  RefineOptions options_;
  std::string base_name_;
};

}  // namespace
}  // namespace surfscout

SURFSCOUT_PLUGIN(registry) {
  surfscout::ParamSpecs specs;
  specs.plugin("base", "tour_solver", "gtsp_two_opt",
               "Tour solver whose tour is refined (it fixes the order and the node per cluster)");
  specs.real("max_move_m", 2.0, 0.01, 100.0, "m",
             "Half-width of the box around its original position that a configuration may move "
             "in (trust region)");
  specs.real("initial_step_m", 0.5, 1e-6, 100.0, "m", "First simplex step of each 3D search");
  specs.real("xtol_m", 0.01, 1e-9, 10.0, "m",
             "A 3D search stops when a step changes every coordinate by less than this");
  specs.integer("max_evaluations", 60, 1, 1e7, "",
                "Objective evaluations per node and sweep (each one place() and two travel() "
                "calls)");
  specs.integer("max_sweeps", 8, 1, 1e6, "", "Passes of coordinate descent along the tour");
  specs.real("min_sweep_gain", 1e-3, 0.0, 1.0, "",
             "Stop when a sweep shortens the tour by less than this fraction");
  registry.add<surfscout::TourSolver>(
      "nlopt_refined",
      "Refines a base solver's tour (default gtsp_two_opt) by moving the visited configurations "
      "within their constraints (TourProblem::refinement): coordinate descent, NLopt LN_SBPLX "
      "per configuration",
      specs, [](const surfscout::ParamSet& p, const surfscout::Registry& r) {
        return std::make_unique<surfscout::NloptRefinedSolver>(p, r);
      });
}
