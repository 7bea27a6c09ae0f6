#include "surfscout/sdk/interfaces/planner.hpp"
#include "surfscout/sdk/interfaces/sampler.hpp"
#include "surfscout/sdk/interfaces/tour_solver.hpp"

namespace surfscout {

const char* toString(SampleStatus status) {
  switch (status) {
    case SampleStatus::kOk:
      return "ok";
    case SampleStatus::kNoSample:
      return "no_sample";
    case SampleStatus::kTimeout:
      return "timeout";
  }
  return "?";
}

const char* toString(TourStatus status) {
  switch (status) {
    case TourStatus::kOptimal:
      return "optimal";
    case TourStatus::kSolved:
      return "solved";
    case TourStatus::kTimeout:
      return "timeout";
    case TourStatus::kInvalid:
      return "invalid";
  }
  return "?";
}

const char* toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kPath:
      return "path";
    case PlanStatus::kDone:
      return "done";
    case PlanStatus::kFailed:
      return "failed";
  }
  return "?";
}

}  // namespace surfscout
