#include "surfscout/host/error_report.hpp"

#include "surfscout/host/plugin_failure.hpp"
#include "surfscout/sdk/errors.hpp"

namespace surfscout {

ErrorReport describeError(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {kExitBadInput, e.kind(), e.what()};
  } catch (const MisuseError& e) {
    return {kExitRunFailed, "plugin failure", e.what()};
  } catch (const PluginFailure& e) {
    return {kExitRunFailed, "plugin failure", e.what()};
  } catch (const std::exception& e) {
    return {kExitRunFailed, "error", e.what()};
  } catch (...) {
    return {kExitRunFailed, "error",
            "an exception that is not a std::exception (thrown by a plugin?)"};
  }
}

int reportCommandError(const std::string& prefix, const std::exception_ptr& error,
                       std::ostream& err) {
  const ErrorReport report = describeError(error);
  err << prefix << ": " << report.detail << "\n";
  return report.exit_code;
}

}  // namespace surfscout
