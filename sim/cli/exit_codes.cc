#include "sim/cli/exit_codes.h"

#include <new>
#include <stdexcept>
#include <string>

#include "sim/core/errors.h"

namespace gearsim::cli {
namespace {

int InternalFailure(std::ostream& err, const std::string& what) {
  err << "internal error: " << what
      << "\nThis is a bug in gearsim, not a problem with your input: please report it with the "
         "command line that caused it.\n";
  return kExitInternalError;
}

}  // namespace

int RunGuarded(const std::function<int()>& command, std::ostream& err) {
  try {
    return command();
  } catch (const ConfigError& e) {
    err << "error: " << e.what() << "\n";
    return kExitConfigError;
  } catch (const UnfinishedError& e) {
    err << (e.interrupted() ? "interrupted: " : "error: ") << e.what() << "\n";
    return e.interrupted() ? kExitInterrupted : kExitUnfinished;
  } catch (const SimulationError& e) {
    err << "simulation failed: " << e.what() << "\n";
    return kExitSimulationError;
  } catch (const std::logic_error& e) {  // InternalError among them
    return InternalFailure(err, e.what());
  } catch (const std::bad_alloc&) {
    return InternalFailure(err, "out of memory (std::bad_alloc)");
  } catch (const std::runtime_error& e) {  // an output that cannot be written, no OpenGL
    err << "error: " << e.what() << "\n";
    return kExitConfigError;
  } catch (const std::exception& e) {
    return InternalFailure(err, e.what());
  } catch (...) {
    return InternalFailure(err, "an exception of unknown type");
  }
}

}  // namespace gearsim::cli
