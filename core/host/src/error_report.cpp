#include "surfscout/host/error_report.hpp"

#include "surfscout/host/plugin_failure.hpp"
#include "surfscout/sdk/errors.hpp"

namespace surfscout {

ErrorReport describeError(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {kExitBadInput, e.kind().empty() ? e.what() : e.kind() + ": " + e.what(), e.what()};
  } catch (const MisuseError& e) {
    return {kExitRunFailed, std::string("plugin failure: ") + e.what(), e.what()};
  } catch (const PluginFailure& e) {
    return {kExitRunFailed, std::string("plugin failure: ") + e.what(), e.what()};
  } catch (const std::exception& e) {
    return {kExitRunFailed, std::string("error: ") + e.what(), e.what()};
  } catch (...) {
    const std::string detail = "an exception that is not a std::exception (thrown by a plugin?)";
    return {kExitRunFailed, "error: " + detail, detail};
  }
}

int reportCommandError(const std::string& prefix, const std::exception_ptr& error,
                       std::ostream& err) {
  const ErrorReport report = describeError(error);
  err << prefix << ": " << report.detail << "\n";
  return report.exit_code;
}

bool isInputError(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError&) {
    return true;
  } catch (...) {
    return false;
  }
}

}  // namespace surfscout
