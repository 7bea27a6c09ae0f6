#include "surfscout/host/error_report.hpp"

#include "surfscout/host/plugin_failure.hpp"
#include "surfscout/sdk/errors.hpp"

namespace surfscout {

ErrorReport describeError(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const InputError& e) {
    return {kExitBadInput, e.kind().empty() ? e.what() : e.kind() + ": " + e.what()};
  } catch (const MisuseError& e) {
    return {kExitRunFailed, std::string("plugin failure: ") + e.what()};
  } catch (const PluginFailure& e) {
    return {kExitRunFailed, std::string("plugin failure: ") + e.what()};
  } catch (const std::exception& e) {
    return {kExitRunFailed, std::string("error: ") + e.what()};
  } catch (...) {
    return {kExitRunFailed,
            "error: an exception that is not a std::exception (thrown by a plugin?)"};
  }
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
