// asmesh: command-line front end of the asmesh library (public C API only).
//
// One file per subcommand (info.cpp, generate.cpp, convert.cpp); each
// registers itself on the CLI11 app and runs as the subcommand's callback.
// Every failure ends here as one line on stderr and a non-zero exit status:
// 1 for input the library refused, 2 for a bad command line (docs/cli.md).
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "common.hpp"

namespace {

void log_to_stderr(int32_t level, const char* message, void* /*user_data*/) {
  static const char* const names[] = {"error", "warning", "info", "debug"};
  const char* name = (level >= 0 && level <= 3) ? names[level] : "log";
  std::fprintf(stderr, "asmesh: [%s] %s\n", name, message);
}

std::string version_text() {
  std::string text = std::string("asmesh ") + asm_version_string();
  if (asm_version() != ASM_VERSION)
    text += " (this tool was built against " + std::string(ASM_VERSION_STRING) + ")";
  return text;
}

int report(const std::string& message, int exit_code) {
  std::cerr << "asmesh: error: " << asmcli::one_line(message) << std::endl;
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"asmesh: adaptive meshes on closed surfaces (Cristini, Blawzdziewicz & "
               "Loewenberg 2001): inspect, generate and convert mesh files.",
               "asmesh"};
  app.set_version_flag("--version", version_text(), "Print the library's run-time version");
  int verbosity = 0;
  app.add_flag("-v,--verbose", verbosity,
               "Print the library's log messages on stderr (-v warnings, -vv info, -vvv debug)");
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();  // show defaults in --help
  app.footer(
      "Exit status: 0 success, 1 bad input or file (one line on stderr names it), "
      "2 bad command line.\nRun 'asmesh SUBCOMMAND --help' for a subcommand's options.\n");

  asmcli::register_info(app);
  asmcli::register_generate(app);
  asmcli::register_convert(app);
  asmcli::register_simulate(app);
  asmcli::register_remesh(app);

  // The log callback must be in place before the subcommand's callback runs.
  app.parse_complete_callback([&] {
    if (verbosity > 0)
      asm_set_log_callback(log_to_stderr, verbosity >= 3 ? ASM_LOG_DEBUG : verbosity, nullptr);
  });

  try {
    app.parse(argc, argv);
  } catch (const asmcli::CommandError& e) {
    return report(e.what(), e.get_exit_code());
  } catch (const CLI::Error& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::string where = "asmesh";
    for (const CLI::App* sub : app.get_subcommands()) where += " " + sub->get_name();
    std::string message = e.what();
    if (app.get_subcommands().empty()) {
      // CLI11 says "A subcommand is required" for a misspelt one too.
      for (int i = 1; i < argc; ++i) {
        if (argv[i][0] == '-') continue;
        std::string known;
        for (const CLI::App* sub : app.get_subcommands(std::function<bool(CLI::App*)>()))
          known += (known.empty() ? "" : ", ") + sub->get_name();
        message = "'" + std::string(argv[i]) + "' is not a subcommand (" + known + ")";
        break;
      }
    }
    return report(message + " (see '" + where + " --help')", asmcli::kExitUsage);
  } catch (const std::bad_alloc&) {
    return report("out of memory", asmcli::kExitFailure);
  } catch (const std::exception& e) {
    return report(e.what(), asmcli::kExitFailure);
  }
  return asmcli::kExitOk;
}
