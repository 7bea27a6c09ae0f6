#pragma once
// Calls into plugins, named. An exception out of a plugin call that is
// neither bad input nor SDK misuse (surfscout/sdk/errors.hpp) becomes a
// PluginFailure naming the config slot, the plugin and the call, since a bare
// what() does not say which of seven plugins failed.

#include <stdexcept>
#include <string>
#include <utility>

#include "surfscout/sdk/errors.hpp"

namespace surfscout {

/// "planner 'sbe': plan() threw: ...": a plugin failed; exit code 3.
class PluginFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs `f`, one call into a plugin. InputError, MisuseError and PluginFailure
/// pass through unchanged (their messages name their source already); any
/// other exception becomes a PluginFailure naming `name()`, e.g.
/// "planner 'sbe': plan()". The name is built only on failure: some of these
/// calls run on every motion step.
template <class Name, class F>
decltype(auto) callPlugin(Name&& name, F&& f) {
  try {
    return std::forward<F>(f)();
  } catch (const InputError&) {
    throw;
  } catch (const MisuseError&) {
    throw;
  } catch (const PluginFailure&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginFailure(name() + " threw: " + e.what());
  } catch (...) {
    throw PluginFailure(name() + " threw an exception that is not a std::exception");
  }
}

}  // namespace surfscout
