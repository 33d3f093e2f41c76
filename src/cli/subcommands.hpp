// Each `ugvwatch` subcommand registers itself on the application and returns the exit code of its
// run. Subcommands are thin: they parse arguments and call the library.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace ugvwatch::cli {

using Runner = std::function<int()>;

// Registers a subcommand on `app`; the returned runner is called if the user chose it.
Runner add_scip_dump(CLI::App& app);
Runner add_sim(CLI::App& app);
Runner add_record(CLI::App& app);
Runner add_bench(CLI::App& app);
Runner add_listen(CLI::App& app);
Runner add_train_vision(CLI::App& app);
Runner add_train_laser(CLI::App& app);
Runner add_eval(CLI::App& app);
Runner add_calibrate_camera(CLI::App& app);
Runner add_calibrate_extrinsic(CLI::App& app);
Runner add_view(CLI::App& app);

}  // namespace ugvwatch::cli
