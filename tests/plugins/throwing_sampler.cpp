#include <chrono>
#include <stdexcept>
#include <thread>

#include "surfscout/sdk/plugin_api.hpp"
#include "test_sampler.hpp"

namespace {

// Samplers with the bugs a plugin may have: the factory reads a parameter it
// did not declare, the constructor throws, grow() throws a std::exception or
// something else, returns a kOk or a kTimeout tree without nodes, or never
// returns.
enum class Fault {
  kReadsUndeclared,
  kThrowsInConstructor,
  kThrowsStd,
  kThrowsInt,
  kNoRoot,
  kNoRootTimeout,
  kNeverReturns
};

class FaultySampler : public surfscout::test::RootOnlySampler {
 public:
  explicit FaultySampler(Fault fault) : fault_(fault) {
    if (fault_ == Fault::kThrowsInConstructor)
      throw std::runtime_error("probe constructor failure");
  }
  surfscout::SampleTree grow(const surfscout::SampleRequest&) override {
    if (fault_ == Fault::kThrowsStd) throw std::runtime_error("probe grow failure");
    if (fault_ == Fault::kThrowsInt) throw 42;
    while (fault_ == Fault::kNeverReturns) std::this_thread::sleep_for(std::chrono::seconds(1));
    surfscout::SampleTree tree;
    tree.status =
        fault_ == Fault::kNoRoot ? surfscout::SampleStatus::kOk : surfscout::SampleStatus::kTimeout;
    return tree;
  }

 private:
  Fault fault_;
};

}  // namespace

SURFSCOUT_PLUGIN(registry) {
  for (const auto& [name, fault] :
       {std::pair{"test_undeclared_reading_sampler", Fault::kReadsUndeclared},
        std::pair{"test_constructor_throwing_sampler", Fault::kThrowsInConstructor},
        std::pair{"test_throwing_sampler", Fault::kThrowsStd},
        std::pair{"test_int_throwing_sampler", Fault::kThrowsInt},
        std::pair{"test_rootless_sampler", Fault::kNoRoot},
        std::pair{"test_rootless_timeout_sampler", Fault::kNoRootTimeout},
        std::pair{"test_hanging_sampler", Fault::kNeverReturns}}) {
    registry.add<surfscout::Sampler>(name, "a faulty sampler", surfscout::ParamSpecs(),
                                     [fault](const surfscout::ParamSet& params) {
                                       if (fault == Fault::kReadsUndeclared)
                                         params.getDouble("stepm");
                                       return std::make_unique<FaultySampler>(fault);
                                     });
  }
}
