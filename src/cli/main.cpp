// ugvwatch: the command-line tool. Exit codes: 0 success, 1 runtime failure, 2 bad arguments.
#include <iostream>
#include <vector>

#include "subcommands.hpp"
#include "ugvwatch/common/logging.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ugvwatch: tools for the ugvwatch human-detection daemon", "ugvwatch"};
  app.require_subcommand(1);
  std::string log_level = "warn";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")->capture_default_str();

  using ugvwatch::cli::Runner;
  const std::vector<std::pair<CLI::App*, Runner>> commands = [&] {
    std::vector<std::pair<CLI::App*, Runner>> v;
    const auto add = [&](Runner (*registrar)(CLI::App&)) {
      const auto before = app.get_subcommands({}).size();
      auto runner = registrar(app);
      v.emplace_back(app.get_subcommands({})[before], std::move(runner));
    };
    add(ugvwatch::cli::add_scip_dump);
    add(ugvwatch::cli::add_sim);
    add(ugvwatch::cli::add_record);
    add(ugvwatch::cli::add_bench);
    add(ugvwatch::cli::add_listen);
    add(ugvwatch::cli::add_train_vision);
    add(ugvwatch::cli::add_train_laser);
    add(ugvwatch::cli::add_eval);
    add(ugvwatch::cli::add_calibrate_camera);
    add(ugvwatch::cli::add_calibrate_extrinsic);
    add(ugvwatch::cli::add_view);
    return v;
  }();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // prints the help of the subcommand that was asked about
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line naming what is wrong; --help has the rest.
    std::cerr << "ugvwatch: " << e.what() << "\n";
    return 2;
  }
  if (!ugvwatch::configure_logging(log_level)) {
    std::cerr << "ugvwatch: --log-level: unknown level '" << log_level << "'\n";
    return 2;
  }
  for (const auto& [sub, run] : commands) {
    if (sub->parsed()) return run();
  }
  return 2;
}
